#!/usr/bin/env bash
# The slope study of `dem slopes` (thesis 5.2) as SHARDS shards run by GNU parallel, each
# `dem slopes --shard i/SHARDS` into its own study directory, then `dem slopes --merge` of
# them all once every shard has succeeded (docs/command-line.md, "Running the study on several machines").
#
# Run it from the repository root:
#
#   cargo build --release
#   examples/parallel_study.sh              # 4 shards, one thread each, report in reports/
#   SHARDS=8 THREADS=2 examples/parallel_study.sh
#   QUICK=1 SHARDS=2 examples/parallel_study.sh  # the quick study, report in $STUDY/merged/report/
#
# Settings (environment): SHARDS (4), THREADS per shard (1), DEM (target/release/dem), STUDY
# (the directory of the shards' study directories, slopes-shards), QUICK (set: --quick),
# HOSTS (a GNU parallel --sshlogin list such as `8/node1,8/node2`, to spread the shards over
# machines that share this directory). The packing files must be in packings/ before the
# shards start. Run it again after a failure: finished runs are kept, stopped ones resume from
# their checkpoints.
set -euo pipefail

shards=${SHARDS:-4}
dem=${DEM:-target/release/dem}
study=${STUDY:-slopes-shards}
quick=()
if [[ -n ${QUICK:-} ]]; then
    quick=(--quick)
fi
hosts=()
if [[ -n ${HOSTS:-} ]]; then
    hosts=(--sshlogin "$HOSTS" --workdir "$PWD")
fi

parallel "${hosts[@]}" --halt now,fail=1 --line-buffer --tag \
    "$dem" slopes "${quick[@]}" --shard "{}/$shards" --threads "${THREADS:-1}" \
    --study-out "$study/shard-{}" ::: $(seq 1 "$shards")
dirs=()
for ((i = 1; i <= shards; i++)); do
    dirs+=("$study/shard-$i")
done
"$dem" slopes "${quick[@]}" --merge "${dirs[@]}" --study-out "$study/merged"
