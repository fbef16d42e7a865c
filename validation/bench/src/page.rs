//! The table of `dem bench` and the scaling page `reports/scaling.md`.

use dem_pages::markdown::Table;
use dem_pages::page::{Page, Section};
use dem_pages::plot::{Legend, LinePlot, Scale, Series, Style};

use super::lammps::LammpsTiming;
use super::user_path::UserPath;
use super::SizeResult;

/// Everything one `dem bench` run measured.
#[derive(Clone, Debug)]
pub struct Results {
    /// Small scenes: name and ns per step.
    pub small: Vec<(&'static str, f64)>,
    /// Packing sizes with the LAMMPS timing of the same packing where run.
    pub sizes: Vec<(SizeResult, Option<LammpsTiming>)>,
    /// `dem run` of each size's packing file, one thread and the bench's thread count
    /// (where run): the user's path.
    pub user: Vec<(usize, Option<UserPath>, Option<UserPath>)>,
    /// Whether `lmp` was found.
    pub lammps: bool,
    /// `/proc/loadavg` at the start (1, 5, 15 minutes).
    pub load: Option<String>,
}

/// The first three fields of `/proc/loadavg`.
pub fn load_average() -> Option<String> {
    let s = std::fs::read_to_string("/proc/loadavg").ok()?;
    Some(s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
}

fn f1(x: f64) -> String {
    format!("{x:.1}")
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("–".into(), |x| format!("{x:.digits$}"))
}

/// One progress line.
pub fn row_text(r: &SizeResult, l: Option<&LammpsTiming>) -> String {
    format!(
        "  n = {:>8}: {:>6.1} ns/particle-step (detect {:.1} [NBS call {:.1}], forces {:.1}, \
         integrate {:.1}); {} threads {}; {} B/particle; LAMMPS {}",
        r.n,
        r.total,
        r.detection,
        r.nbs_call,
        r.forces,
        r.integration,
        r.multi.map_or(1, |m| m.0),
        opt(r.multi.map(|m| m.1), 1),
        opt(r.bytes_per_particle, 0),
        opt(l.map(|l| l.ns_per_particle_step()), 1),
    )
}

/// The main table (Markdown).
pub fn table(res: &Results) -> String {
    let threads = res
        .sizes
        .iter()
        .find_map(|(r, _)| r.multi.map(|m| m.0))
        .unwrap_or(2);
    let mut t = Table::new(&[
        "n".to_string(),
        "contacts/disk".into(),
        "ns/particle-step, 1 thread".into(),
        "detection".into(),
        "(NBS call without skin)".into(),
        "contact forces".into(),
        "integration".into(),
        format!("{threads} threads"),
        "speed-up".into(),
        "bytes/particle (peak RSS / n)".into(),
        "LAMMPS 1 rank".into(),
        "LAMMPS / ours".into(),
    ]);
    for (r, l) in &res.sizes {
        let lmp = l.map(|l| l.ns_per_particle_step());
        t.row(vec![
            r.n.to_string(),
            format!("{:.2}", r.contacts_per_particle),
            f1(r.total),
            f1(r.detection),
            f1(r.nbs_call),
            f1(r.forces),
            f1(r.integration),
            opt(r.multi.map(|m| m.1), 1),
            opt(r.multi.map(|m| r.total / m.1), 2),
            opt(r.bytes_per_particle, 0),
            if res.lammps {
                opt(lmp, 1)
            } else {
                "not installed".into()
            },
            opt(lmp.map(|l| l / r.total), 1),
        ]);
    }
    let mut s = t.render();
    if !res.user.is_empty() {
        s.push('\n');
        s.push_str(&user_table(res));
    }
    let mut small = Table::new(&["small scene", "ns/step"]);
    for (name, ns) in &res.small {
        small.row(vec![name.to_string(), f1(*ns)]);
    }
    s.push('\n');
    s.push_str(&small.render());
    s
}

/// Where the bytes of the bench composition's state go: each part's heap bytes in use per
/// particle ([`dem_kernel::HeapBytes`]), all parts in use and reserved, beside the peak
/// resident set (Markdown).
pub fn memory_table(res: &Results) -> String {
    let mut t = Table::new(&[
        "n",
        "particles",
        "force sums",
        "contact histories",
        "detection (skin, NBS)",
        "ledger and other",
        "state in use",
        "state reserved",
        "peak RSS",
        "peak RSS - state in use",
    ]);
    for (r, _) in &res.sizes {
        let per = |b: usize| b as f64 / r.n as f64;
        let (h, all) = (&r.heap, r.heap.total());
        t.row(vec![
            r.n.to_string(),
            f1(per(h.particles.used)),
            f1(per(h.force_sums.used)),
            f1(per(h.contacts.used)),
            f1(per(h.detection.used)),
            f1(per((h.ledger + h.other).used)),
            f1(per(all.used)),
            f1(per(all.reserved)),
            opt(r.bytes_per_particle, 0),
            opt(r.bytes_per_particle.map(|b| b - per(all.used)), 0),
        ]);
    }
    t.render()
}

/// The user's path beside the bench's own composition and LAMMPS (Markdown).
pub fn user_table(res: &Results) -> String {
    let mut t = Table::new(&[
        "n",
        "steps",
        "runs",
        "`dem run`, 1 thread: summary's wall_clock_s per particle-step, ns",
        "the whole process, ns",
        "bench composition, ns",
        "dem run / bench",
        "`dem run --threads`, ns",
        "speed-up",
        "LAMMPS / dem run",
        "`dem run` peak RSS, bytes/particle",
    ]);
    for (n, one, many) in &res.user {
        let bench = at(res, *n);
        let lmp = bench.and_then(|(_, l)| l.map(|l| l.ns_per_particle_step()));
        t.row(vec![
            n.to_string(),
            one.map_or("–".into(), |u| u.steps.to_string()),
            one.map_or("–".into(), |u| u.rounds.to_string()),
            opt(one.map(|u| u.run_ns), 1),
            opt(one.map(|u| u.process_ns), 1),
            opt(bench.map(|(r, _)| r.total), 1),
            opt(one.zip(bench).map(|(u, (r, _))| u.run_ns / r.total), 2),
            many.map_or("–".into(), |m| {
                format!("{:.1} ({} threads)", m.run_ns, m.threads)
            }),
            opt(one.zip(*many).map(|(o, m)| o.run_ns / m.run_ns), 2),
            opt(one.zip(lmp).map(|(u, l)| l / u.run_ns), 1),
            opt(one.and_then(|u| u.peak_bytes), 0),
        ]);
    }
    t.render()
}

/// The user's path at `n`, one thread.
fn user_at(res: &Results, n: usize) -> Option<UserPath> {
    res.user.iter().find(|u| u.0 == n).and_then(|u| u.1)
}

fn at(res: &Results, n: usize) -> Option<&(SizeResult, Option<LammpsTiming>)> {
    res.sizes.iter().find(|(r, _)| r.n == n)
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "met"
    } else {
        "not met"
    }
}

/// The targets of issue 6 beside the measured figures.
pub fn targets(res: &Results) -> String {
    let mut t = Table::new(&["target", "measured", ""]);
    if let Some(u) = user_at(res, 100_000) {
        t.row(vec![
            "`dem run` of the packing file, 1 thread, n = 10^5: <= 30 ns/particle-step \
             (summary.json's wall_clock_s)"
                .into(),
            format!("{:.1}", u.run_ns),
            verdict(u.run_ns <= 30.0).into(),
        ]);
    }
    if let Some((r, _)) = at(res, 100_000) {
        t.row(vec![
            "the bench's own composition (no ledger, no guard, no output), 1 thread, n = 10^5: \
             <= 30 ns/particle-step"
                .into(),
            format!("{:.1}", r.total),
            verdict(r.total <= 30.0).into(),
        ]);
        let in_range: Vec<f64> = res
            .sizes
            .iter()
            .filter(|(r, _)| (1_000..=1_000_000).contains(&r.n))
            .map(|(r, _)| r.total)
            .collect();
        let (lo, hi) = in_range
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(a, b), &x| (a.min(x), b.max(x)));
        t.row(vec![
            "within 1.5x of the n = 10^5 figure from 10^3 to 10^6".into(),
            format!("{:.2}x .. {:.2}x", lo / r.total, hi / r.total),
            verdict(hi <= 1.5 * r.total && lo >= r.total / 1.5).into(),
        ]);
    }
    for n in [10_000, 100_000, 1_000_000] {
        if let Some((r, l)) = at(res, n) {
            // Through `dem run` where it was run, else the bench's composition (said so).
            let (ours, which) = user_at(res, n).map_or((r.total, "the bench's composition"), |u| {
                (u.run_ns, "`dem run`")
            });
            let (m, ok) = match l {
                Some(l) => {
                    let ratio = l.ns_per_particle_step() / ours;
                    (format!("{ratio:.1}x"), verdict(ratio >= 5.0))
                }
                None => ("LAMMPS not run".into(), "–"),
            };
            t.row(vec![
                format!("at least 5x faster than LAMMPS one rank, n = {n} ({which})"),
                m,
                ok.into(),
            ]);
        }
    }
    for (n, one, many) in &res.user {
        if let (Some(o), Some(m), true) = (one, many, *n >= 100_000) {
            let s = o.run_ns / m.run_ns;
            t.row(vec![
                format!(
                    "`dem run --threads {}` >= 1.7x one thread, n = {n}",
                    m.threads
                ),
                format!("{s:.2}x"),
                verdict(s >= 1.7).into(),
            ]);
        }
    }
    for (r, _) in res.sizes.iter().filter(|(r, _)| r.n >= 100_000) {
        if let Some((k, ns)) = r.multi {
            let s = r.total / ns;
            t.row(vec![
                format!("{k} threads >= 1.7x one thread, n = {}", r.n),
                format!("{s:.2}x"),
                verdict(s >= 1.7).into(),
            ]);
        }
    }
    if let Some((r, _)) = at(res, 1_000_000) {
        if let Some(b) = r.bytes_per_particle {
            t.row(vec![
                "<= 200 bytes per particle at n = 10^6 (peak RSS / n), the bench's composition"
                    .into(),
                format!("{b:.0}"),
                verdict(b <= 200.0).into(),
            ]);
        }
    }
    // Through `dem run` at the largest size it was run at: the file read and parsed too.
    if let Some((n, b)) = res
        .user
        .iter()
        .filter_map(|(n, one, _)| one.and_then(|u| u.peak_bytes).map(|b| (*n, b)))
        .next_back()
    {
        let (label, ok) = if n == 1_000_000 {
            ("n = 10^6".to_string(), verdict(b <= 200.0))
        } else {
            (format!("n = {n}, the largest run (`--run-max`)"), "–")
        };
        t.row(vec![
            format!("<= 200 bytes per particle, `dem run` of the packing file ({label})"),
            format!("{b:.0}"),
            ok.into(),
        ]);
    }
    if let Some((_, ns)) = res.small.first() {
        t.row(vec![
            "single disk on a wall < 10 ns/step".into(),
            f1(*ns),
            verdict(*ns < 10.0).into(),
        ]);
    }
    t.render()
}

/// One curve of a figure against n: its label and its value at a size (`None`: not drawn).
type Curve<'a> = (
    &'a str,
    &'a dyn Fn(&SizeResult, Option<&LammpsTiming>) -> Option<f64>,
);

/// ns per particle-step against n (log axis) of the curves `series`, on the y axis and
/// legend given.
fn per_n_figure(
    res: &Results,
    title: &str,
    series: &[Curve],
    (y_scale, legend): (Scale, Legend),
) -> String {
    let series = series
        .iter()
        .map(|(label, f)| Series {
            label: label.to_string(),
            points: res
                .sizes
                .iter()
                .filter_map(|(r, l)| f(r, l.as_ref()).map(|y| (r.n as f64, y)))
                .collect(),
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    LinePlot {
        title: title.into(),
        x_label: "n (disks)".into(),
        y_label: "ns per particle-step".into(),
        x_scale: Scale::Log,
        y_scale,
        series,
    }
    .to_svg_styled(&Style {
        legend,
        markers: true,
        ..Style::default()
    })
}

/// The cost of a step against n: `dem run`, the bench's composition on one and more threads,
/// LAMMPS.
pub fn scaling_figure(res: &Results) -> String {
    let threads = res.sizes.iter().find_map(|(r, _)| r.multi.map(|m| m.0));
    let many = format!("bench composition, {} threads", threads.unwrap_or(2));
    per_n_figure(
        res,
        "Cost of one step on dense settled packings",
        &[
            ("dem run of the packing file, 1 thread", &|r, _| {
                user_at(res, r.n).map(|u| u.run_ns)
            }),
            ("bench composition, 1 thread", &|r, _| Some(r.total)),
            (&many, &|r, _| r.multi.map(|m| m.1)),
            ("LAMMPS, 1 rank", &|_, l| {
                l.map(|l| l.ns_per_particle_step())
            }),
        ],
        (Scale::LinearFromZero, Legend::Auto),
    )
}

/// The bench composition's step split into its phases against n.
pub fn phases_figure(res: &Results) -> String {
    per_n_figure(
        res,
        "Where a step of the bench composition goes",
        &[
            ("contact forces", &|r, _| Some(r.forces)),
            ("integration", &|r, _| Some(r.integration)),
            ("detection (skin tests and rebuilds)", &|r, _| {
                (r.detection > 0.0).then_some(r.detection)
            }),
        ],
        // On a linear axis, as shares of the step: forces along the top, the rest along the
        // bottom, the legend in the empty middle.
        (Scale::LinearFromZero, Legend::MiddleRight),
    )
}

pub fn page(res: &Results, prov: &dem_pages::page::Provenance) -> Page {
    let mut s = Section::new("Measured");
    s.push(&format!(
        "Medians of repeated batches of about 2·10^6 particle-steps each, on this machine \
         ({} cores; load average at the start {}: the cores are shared, so the figures are \
         noisy). Scene: the settled 10^4-disk Table 4-1 packing of `bench-data/` \
         (radii 5-10 mm, sphere mass, K_n = 200 N/m, K_t = 20 N/m, phi = 35 deg, beta = 0.15 s, \
         alpha = 3 /s, dt = {} s, floor and two side walls, gravity), cropped to the disks \
         nearest the left wall for n < 10^4 and tiled side by side {} m apart for n > 10^4. \
         Composition: NBS behind a {} mm Verlet skin, Coulomb friction, no ledger. The split \
         is measured inside the step with a clock per phase. Build: {}.",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        res.load.as_deref().unwrap_or("unknown"),
        super::DT,
        super::TILE_GAP,
        dem_scene::detection::SKIN * 1e3,
        build_features(),
    ));
    s.push(&table(res));
    s.push(
        "The second table is the user's path: each packing written as a packing file (the \
         state above with the contacts started from its overlaps) and run by `dem run` for the \
         steps its column gives, one output at the end, the medians of the runs its column \
         gives (one thread and the threads of the thread column alternated), timed by its \
         `summary.json` \
         (`wall_clock_s`: from the start of `dem run` to its summary, i.e. reading and \
         validating the file, the scene's stability prediction, set-up, the steps with the \
         energy guard's ledger and the output) and as a whole process (its start and exit \
         too). It differs from the bench's composition by the guard's ledger and check and by \
         the energy-consistent sliding split of scenes (`DissipativeCoulomb`).",
    );
    if !res.lammps {
        s.push("LAMMPS (`lmp`) was not installed: its column is skipped.");
    } else {
        s.push(
            "LAMMPS: `in.dem2d` of `bench-data/` on the same packing written out by our \
             code (`pair_style gran/hooke/history`, `dimension 2`, one rank, same dt, masses and \
             springs, neighbour skin 1 mm, no global damping), timed by its own \"Loop time\" \
             after 5 warm-up steps, in the same run.",
        );
    }
    s.push(&format!(
        "Where the bytes go, per particle: what the one-thread simulation's state uses on the \
         heap after its timed steps, by part (`Simulation::heap_bytes`: each buffer's length; \
         the reserved column counts capacities, growth reserve included, which the resident \
         set counts only where written), beside the peak resident set of the first table. \
         Particles: positions, velocities, orientations, spins, radii, masses, inertias \
         ({particle} bytes); force sums: force and torque ({point} bytes); contact histories: \
         a key and a spring history ({contact} bytes) per contact; detection: the skin's \
         candidate list ({pair} bytes per candidate pair), its reference positions and grown \
         radii ({point}), and NBS's arrays of its last build. The difference to the peak is \
         the process (code, the allocator, the fixed few MB), what the sizes measured before \
         it in the same process left resident (the allocator's per-thread arenas of their \
         two-thread runs), scratch cleared after use, and what building the packing and its \
         first contacts held at its peak.\n\n{}",
        memory_table(res),
        particle = 2 * size_of::<dem_kernel::Vec2>() + 5 * size_of::<f64>(),
        point = size_of::<dem_kernel::Vec2>() + size_of::<f64>(),
        contact = size_of::<u64>() + size_of::<dem_kernel::contact::SpringHistory>(),
        pair = size_of::<(u32, u32)>(),
    ));
    s.figure(
        "figures/scaling_packing.svg",
        "ns per particle-step against n (log n, linear ns from 0): dem run, the bench \
         composition, LAMMPS",
        scaling_figure(res),
    );
    s.figure(
        "figures/scaling_phases.svg",
        "The bench composition's step split into phases (log n, linear ns)",
        phases_figure(res),
    );
    let mut t = Section::new("Targets of issue 14");
    t.push(&targets(res));
    t.push(&notes());
    let intro = "Cost of one time step: dense settled packings from 350 to 10^6 disks, the \
                 speed-up from threads (bitwise-identical results), memory per particle, and \
                 LAMMPS on the same packing where installed.";
    let mut markdown = format!(
        "# Timestep cost and scaling\n\nGenerated by `{}` at revision `{}`. Do not edit by \
         hand.\n\n{intro}\n\n",
        prov.command, prov.revision
    );
    let mut figures = Vec::new();
    for sec in [s, t] {
        markdown.push_str(&sec.markdown);
        figures.extend(sec.figures);
    }
    Page {
        file: "scaling.md".into(),
        markdown,
        figures,
    }
}

/// What the code of this run was built for: the vector extensions the compiler could use.
fn build_features() -> String {
    let has = |yes: bool| if yes { "with" } else { "without" };
    format!(
        "{} AVX2, {} FMA (`.cargo/config.toml` builds for the CPU that builds; LAMMPS is \
         Debian's portable build)",
        has(cfg!(target_feature = "avx2")),
        has(cfg!(target_feature = "fma")),
    )
}

/// The notes under the targets: what the kernel does for speed, and what the memory and
/// LAMMPS columns include.
fn notes() -> String {
    format!(
        "What the kernel does for speed, each bitwise neutral (`tests/determinism.rs` \
hashes the state after N steps with all pairs, NBS, NBS behind the skin, on 1, 2 and 3 threads, \
against the hash recorded before this work):\n\n\
- Verlet skin over NBS (`dem_kernel::Skin`): the candidate list is built for radii grown by half \
the skin and kept until a particle moved {rebuild} skin; the contact loop still filters by overlap. \
Detection drops from one NBS call per step (the column \"NBS call without skin\") to the \
displacement test (the \"detection\" column); the settled packings never rebuild.\n\
- The skin lends its list to the step instead of copying it (`PairDetector::lend`).\n\
- The contact store merges each step's sorted contacts into its one list in place (an unread old \
entry in the way of a new contact waits in a short queue) instead of building a second list (the \
bytes/particle column measures the result).\n\
- Threads (`Builder::threads`): the particles are cut into ranges, each holding the candidates \
whose first disk lies in it; a worker resolves each range's contacts, then sums into its own \
particles the reactions of earlier ranges' contacts and then its own contacts, in candidate \
order, so each force is summed in the serial order; below 4096 candidates the pass stays on one \
thread. From 8192 particles the same pool runs the velocity update and the position step by \
ranges of particles (no particle reads another's state there). The skin's displacement test, the \
energy ledger's sums and the guard are serial. On this shared two-core machine the second core \
is rarely free, so the multi-thread column measures contention as much as the code.\n\
- Walls behind the skin: each wall keeps the disks within r + s/2 of it at the skin's last build \
(`PairDetector::kept_since`) instead of testing every disk every step.\n\
- Built for the CPU that builds it (`.cargo/config.toml`: `-C target-cpu=native`): the \
compiler may use AVX2's three-operand and wider instructions. The bits stay a portable build's: \
Rust never fuses a multiply and an add into an FMA on its own and never reorders a floating-point \
sum, and every test passes unchanged with it, the determinism hashes and the stored study run \
reproduced to the last bit included. Set `RUSTFLAGS` (empty for a portable binary) to override.\n\
- Packing files read by a fast path for their `[[particles]]` and `[[contacts]]` (the writer's \
plain form, streamed a line at a time so the text is never held whole; anything else is read \
whole and parsed by the TOML parser as before). The user's path's `wall_clock_s` includes the \
reading: its clock starts before the file is opened (on pages before 2026-12-24 it started \
after the reading).\n\
- `dem run` of a packing file holds each large list once: the entries as written are converted \
and freed (the `[[contacts]]` drained from their end into the saved history, shrinking as they \
go), the simulation is built with the saved history (`Builder::history`: the contacts of t = 0 \
are counted, not stored) and the history is drained into the contact store the same way; the \
scene's particles are moved into the simulation, not copied (what needs them at t = 0, the \
warnings and the suggested time step, reads the stability prediction made once before the \
run). The peak of a large packing is then that prediction (its contact network, {link} bytes per \
contact, beside the file's particles and saved history), a little above the steady state of the \
steps.\n\n\
Memory is peak resident set size over n and includes the process's fixed few MB (which dominates \
for small n). LAMMPS differs in physics that do not change its cost: its damping is gamma times \
the effective mass, and it has no global damping.",
        link = size_of::<dem_scene::limits::network::Link>(),
        rebuild = dem_kernel::skin::REBUILD_FRACTION,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn size(n: usize, total: f64) -> SizeResult {
        SizeResult {
            n,
            contacts_per_particle: 2.4,
            total,
            detection: 1.0,
            forces: total - 6.0,
            integration: 5.0,
            multi: None,
            bytes_per_particle: Some(1000.0),
            heap: dem_kernel::HeapBytes {
                particles: dem_kernel::Bytes {
                    used: 72 * n,
                    reserved: 90 * n,
                },
                ..Default::default()
            },
            rebuilds: (1, 10),
            nbs_call: 100.0,
        }
    }

    /// The 10^5 target is judged on `dem run`'s figure, not the bench's composition, and the
    /// user's path table sets the two side by side.
    #[test]
    fn the_target_reads_the_users_path() {
        let user = |run_ns| UserPath {
            steps: 1000,
            threads: 1,
            rounds: 3,
            run_ns,
            process_ns: run_ns + 10.0,
            peak_bytes: Some(500.0),
        };
        let res = Results {
            small: Vec::new(),
            sizes: vec![(size(100_000, 25.0), None)],
            user: vec![(100_000, Some(user(120.0)), None)],
            lammps: false,
            load: None,
        };
        let targets = targets(&res);
        let row = |needle: &str| {
            targets
                .lines()
                .find(|l| l.contains(needle))
                .unwrap_or_else(|| panic!("{needle} in {targets}"))
                .to_string()
        };
        assert!(row("`dem run` of the packing file").ends_with("| 120.0 | not met |"));
        assert!(row("the bench's own composition").ends_with("| 25.0 | met |"));
        assert!(row("LAMMPS one rank, n = 100000 (`dem run`)").contains("LAMMPS not run"));
        // The memory target through `dem run` is judged only at 10^6; below, it is shown.
        let memory = row("<= 200 bytes per particle, `dem run`");
        assert!(memory.contains("n = 100000, the largest run"), "{memory}");
        assert!(memory.ends_with("| 500 | – |"), "{memory}");
        let table = user_table(&res);
        assert!(
            table.contains("| 100000 | 1000 | 3 | 120.0 | 130.0 | 25.0 | 4.80 |"),
            "{table}"
        );
        assert!(table.trim_end().ends_with("| 500 |"), "{table}");
        let at_million = Results {
            user: vec![(1_000_000, Some(user(120.0)), None)],
            ..res
        };
        let memory = super::targets(&at_million)
            .lines()
            .find(|l| l.contains("<= 200 bytes per particle, `dem run`"))
            .map(str::to_string);
        assert!(
            memory.is_some_and(|m| m.contains("(n = 10^6)") && m.ends_with("| 500 | not met |"))
        );
    }

    /// The bytes table gives each part per particle, the state in use and reserved, and the
    /// peak less the state in use.
    #[test]
    fn the_bytes_table_reads_per_particle() {
        let mut r = size(1000, 50.0);
        r.heap.contacts = dem_kernel::Bytes {
            used: 96_000,
            reserved: 128_000,
        };
        let res = Results {
            small: Vec::new(),
            sizes: vec![(r, None)],
            user: Vec::new(),
            lammps: false,
            load: None,
        };
        let table = memory_table(&res);
        assert!(
            table.contains("| 1000 | 72.0 | 0.0 | 96.0 | 0.0 | 0.0 | 168.0 | 218.0 | 1000 | 832 |"),
            "{table}"
        );
    }
}
