#!/usr/bin/env bash
# The slope study of `dem slopes` (thesis 5.2) on a Slurm cluster: an array job of SHARDS
# shards, each running `dem slopes --shard i/SHARDS` into its own study directory, and a merge
# job, started only once every shard has succeeded, that assembles the report with
# `dem slopes --merge` (docs/command-line.md, "Running the study on several machines").
#
# Run it from the repository root on the login node, on a file system the compute nodes share:
#
#   cargo build --release
#   examples/slurm_study.sh                 # 8 shards, report in reports/
#   SHARDS=16 CPUS=2 examples/slurm_study.sh
#   QUICK=1 SHARDS=2 examples/slurm_study.sh  # the quick study, report in $STUDY/merged/report/
#
# Settings (environment): SHARDS (8), CPUS per shard (4), TIME per shard (02:00:00), DEM (the
# binary, target/release/dem), STUDY (the directory of the shards' study directories and logs,
# slopes-shards), QUICK (set: --quick). The packing files must be in packings/ before the
# shards start (the committed ones, or `dem slopes --packings-only`): shards that made them
# each would race on the same directory. A stopped shard resumes from its checkpoints when the
# array task is run again (`sbatch --array=K ...`, or this script: finished runs are kept).
#
# Inside the array job Slurm runs this same file, with SLURM_ARRAY_TASK_ID set (0-based).
#SBATCH --job-name=dem-slopes
set -euo pipefail

shards=${SHARDS:-8}
dem=${DEM:-target/release/dem}
study=${STUDY:-slopes-shards}
quick=()
if [[ -n ${QUICK:-} ]]; then
    quick=(--quick)
fi

if [[ -n ${SLURM_ARRAY_TASK_ID:-} ]]; then
    # One shard: run indices i - 1 modulo SHARDS of the study's run list.
    i=$((SLURM_ARRAY_TASK_ID + 1))
    exec "$dem" slopes "${quick[@]}" --shard "$i/$shards" \
        --threads "${SLURM_CPUS_PER_TASK:-1}" --study-out "$study/shard-$i"
fi

if [[ ! -x $dem ]]; then
    echo "slurm_study.sh: $dem not found: run cargo build --release first (or set DEM)" >&2
    exit 2
fi
needed=(packing_a packing_j)
if [[ -z ${QUICK:-} ]]; then
    needed=(packing_{a..j} packing_j_bf025 packing_j_bf057)
fi
for p in "${needed[@]}"; do
    if [[ ! -f packings/$p.toml ]]; then
        echo "slurm_study.sh: packings/$p.toml missing: run $dem slopes --packings-only first" >&2
        exit 2
    fi
done

mkdir -p "$study/logs"
array=$(sbatch --parsable --array="0-$((shards - 1))" --cpus-per-task="${CPUS:-4}" \
    --time="${TIME:-02:00:00}" --output="$study/logs/shard-%a.out" \
    --export="ALL,SHARDS=$shards,DEM=$dem,STUDY=$study,QUICK=${QUICK:-}" "$0")
array=${array%%;*} # --parsable prints "jobid" or "jobid;cluster"
dirs=()
for ((i = 1; i <= shards; i++)); do
    dirs+=("$study/shard-$i")
done
merge=$(sbatch --parsable --dependency="afterok:$array" --job-name=dem-slopes-merge \
    --cpus-per-task=1 --time=00:30:00 --output="$study/logs/merge.out" \
    --wrap="$(printf '%q ' "$dem" slopes "${quick[@]}" --merge "${dirs[@]}" \
        --study-out "$study/merged")")
merge=${merge%%;*}
echo "submitted shards as job $array, the merge as job $merge (logs in $study/logs/)"
