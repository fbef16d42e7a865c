//! `reports/stability.md`: predicted against measured stability limits, the rules of thumb, and
//! the cost of the energy guard. Every number is computed here.

use std::ops::ControlFlow;
use std::time::Instant;

use dem_kernel::{Ledger, NoLedger};

use super::measure::{measure, Case, CollisionCase, Measured, PackingCase, Params};
use super::packing::Packing;
use dem_pages::markdown::{sig, Table};
use dem_pages::page::{assemble, Page, Provenance, Section};
use dem_pages::plot::{LinePlot, Scale, Series};
use dem_pages::timing;
use dem_scene::limits::closed_form::lagged_dashpot_limit;
use dem_scene::limits::guard::{EnergyGuard, CHECK_EVERY};
use dem_scene::limits::predict::SAFETY_FACTOR;
use dem_scene::run_loop::{self, advance};

/// The measured cases: (scene, parameters).
fn cases(packing: &Packing, stiff: &Packing) -> Vec<(&'static str, Params, Box<dyn Case>)> {
    let mut v: Vec<(&'static str, Params, Box<dyn Case>)> = Vec::new();
    let wall = [
        Params::new(0.0, 0.0, 200.0, 1.0),
        Params::new(0.001, 0.0, 200.0, 1.0),
        Params::new(0.01, 0.0, 200.0, 1.0),
        Params::new(0.15, 0.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 1.0),
        Params::new(0.0, 500.0, 200.0, 1.0),
        Params::new(0.0, 0.0, 20000.0, 1.0),
        Params::new(0.15, 3.0, 20000.0, 1.0),
    ];
    for q in wall {
        v.push(("wall", q, Box::new(super::measure::WallCase(q))));
    }
    let collision = [
        Params::new(0.0, 0.0, 200.0, 1.0),
        Params::new(0.01, 0.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 0.5),
        Params::new(0.15, 3.0, 200.0, 2.0),
        Params::new(0.01, 0.0, 200.0, 0.5),
        Params::new(0.15, 3.0, 20000.0, 1.0),
    ];
    for q in collision {
        v.push(("collision", q, Box::new(CollisionCase(q))));
    }
    for q in [
        Params::new(0.0005, 0.0, 200.0, 1.0),
        Params::new(0.002, 0.0, 200.0, 1.0),
        Params::new(0.15, 0.0, 200.0, 1.0),
        Params::new(0.15, 3.0, 200.0, 1.0),
    ] {
        v.push((
            "packing",
            q,
            Box::new(PackingCase {
                packing: packing.clone(),
                params: q,
            }),
        ));
    }
    let q = Params::new(0.015, 3.0, 20000.0, 1.0);
    v.push((
        "packing",
        q,
        Box::new(PackingCase {
            packing: stiff.clone(),
            params: q,
        }),
    ));
    v
}

/// The settled packings of the page: 100 disks with K_n = 200 and 2e4 N/m.
fn packings() -> (Packing, Packing) {
    (
        Packing::settle(10, 10, 200.0),
        Packing::settle(10, 10, 20000.0),
    )
}

fn measured_section() -> Section {
    let (soft, stiff) = packings();
    let mut s = Section::new("Predicted against measured limits");
    s.push(&format!(
        "Measured by bisection on dt ({} halvings in log dt) with a fixed simulated time of \
         1000 predicted limits; *blown up* = the kernel stopped the run, or the amplitude \
         criterion of `validation/verify/src/stability/measure.rs` (energy envelope for the wall and \
         the packing, restitution for the collision). The wall disk rests at its static overlap \
         with a 1 um/s kick; the collision is thesis 5.1.2 (1 cm/s, second disk radius = ratio x \
         7.5 mm); the packing is {} disks (radii 5-10 mm) settled in a box ({} disk and {} wall \
         contacts at K_n = 200 N/m), kicked with 1 um/s. K_t = K_n/10; sphere mass. Rule of thumb \
         = 2 sqrt(m_min/K_n).",
        super::measure::HALVINGS,
        soft.setup.particles.len(),
        soft.contacts.pairs.len(),
        soft.contacts.walls.len()
    ));
    let mut t = Table::new(&[
        "scene",
        "beta (s)",
        "alpha (1/s)",
        "K_n (N/m)",
        "ratio",
        "omega (rad/s)",
        "zeta_dashpot",
        "predicted (s)",
        "measured (s)",
        "measured/predicted",
        "2 sqrt(m_min/K_n) (s)",
        "predicted/rule",
    ]);
    let mut points: Vec<(&str, f64, f64)> = Vec::new();
    for (scene, q, case) in cases(&soft, &stiff) {
        let m: Measured = measure(case.as_ref());
        let l = &m.predicted;
        let rule = rule_of_thumb(scene, q, &soft, &stiff);
        let measured = m.limit();
        if let Some(x) = measured {
            points.push((scene, l.zeta_dashpot, x * l.omega / 2.0));
        }
        t.row(vec![
            scene.into(),
            format!("{}", q.beta),
            format!("{}", q.alpha),
            format!("{}", q.kn),
            format!("{}", q.radius_ratio),
            sig(l.omega, 4),
            sig(l.zeta_dashpot, 3),
            sig(l.max_dt, 5),
            measured.map_or("none up to 16x".into(), |x| sig(x, 5)),
            measured.map_or("-".into(), |x| format!("{:.4}", x / l.max_dt)),
            sig(rule, 4),
            format!("{:.4}", l.max_dt / rule),
        ]);
    }
    s.push(&t.render());
    let theory: Vec<(f64, f64)> = (0..=60)
        .map(|k| {
            let zeta = 10f64.powf(-3.0 + k as f64 * 0.1);
            (zeta, lagged_dashpot_limit(1.0, zeta) / 2.0)
        })
        .collect();
    let mut series = vec![Series {
        label: "predicted (sqrt(1 + zeta^2) - zeta)".into(),
        points: theory,
    }];
    for scene in ["wall", "collision", "packing"] {
        let mut pts: Vec<(f64, f64)> = points
            .iter()
            .filter(|x| x.0 == scene && x.1 > 0.0)
            .map(|x| (x.1, x.2))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        series.push(Series {
            label: format!("measured, {scene}"),
            points: pts,
        });
    }
    let plot = LinePlot {
        title: "Stable step in units of 2/omega against the dashpot's damping ratio".into(),
        x_label: "zeta = beta omega / 2".into(),
        y_label: "dt_max omega / 2".into(),
        x_scale: Scale::Log,
        y_scale: Scale::Log,
        series,
    };
    s.figure(
        "figures/stability_limits.svg",
        "Measured limits (points joined per scene) on the predicted curve",
        plot.to_svg(),
    );
    s.push(
        "Not measured: an undamped packing, or one with global damping only. Released from a \
         settled state with the contact dashpots switched off, the packing creeps (Coulomb \
         slips release gravitational energy), so its kinetic-energy envelope grows at any dt \
         and the envelope criterion cannot separate stable from unstable.",
    );
    s
}

/// `2 sqrt(m_min / K_n)` for the case's lightest disk.
fn rule_of_thumb(scene: &str, q: Params, soft: &Packing, stiff: &Packing) -> f64 {
    let m = dem_kernel::Material::table_4_1();
    let mass = |r: f64| m.mass_model.mass(r, m.density);
    let m_min = match scene {
        "packing" => {
            let pk = if q.kn > 1000.0 { stiff } else { soft };
            pk.setup
                .particles
                .mass
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
        }
        "collision" => mass(0.0075 * q.radius_ratio.min(1.0)),
        _ => mass(0.0075),
    };
    2.0 * (m_min / q.kn).sqrt()
}

fn thesis_section() -> Section {
    let (soft, _) = packings();
    let mut s = Section::new("Table 4-1's damping binds the step");
    let net = soft.network();
    let l = dem_scene::limits::predict::network_limit(&net, 0.15, 3.0, dem_kernel::Damping::Lagged);
    let spring =
        dem_scene::limits::predict::network_limit(&net, 0.0, 3.0, dem_kernel::Damping::Lagged);
    let q = dem_oracles::thesis_quotes::TIME_STEP;
    s.push(&format!(
        "For the settled 100-disk packing with Table 4-1's K_n = 200 N/m, beta = 0.15 s, \
         alpha = 3/s: top mode omega = {} rad/s, zeta_dashpot = beta omega/2 = {}; predicted \
         limit {} s, against {} s for the springs alone (beta = 0): the dashpot lowers it by \
         {:.0}x. The thesis's dt = {} s (quoted) is {:.3} of the prediction, a margin of {:.1}. \
         The global-damping accuracy limit 2/alpha = {} s is far away. `summary.json`'s \
         `suggested_dt` is {SAFETY_FACTOR} x the predicted limit.",
        sig(l.omega, 4),
        sig(l.zeta_dashpot, 3),
        sig(l.max_dt, 4),
        sig(spring.max_dt, 4),
        spring.max_dt / l.max_dt,
        sig(q, 2),
        q / l.max_dt,
        l.max_dt / q,
        sig(2.0 / 3.0, 3)
    ));
    s
}

fn guard_section() -> Section {
    let (soft, _) = packings();
    let mut s = Section::new("Cost of the energy guard");
    let steps = 20_000u64;
    let mut setup = soft.setup.clone();
    setup.dt = 1e-5;
    let measure = |ledger: bool| {
        let clock = Instant::now();
        if ledger {
            let mut sim = soft.simulation(setup.clone(), Ledger::default());
            let mut guard = EnergyGuard::new(&sim, 700.0);
            advance(&mut sim, steps, |sim| {
                assert!(
                    guard.check(sim).is_none(),
                    "the settled packing loses energy"
                );
                ControlFlow::<()>::Continue(())
            })
            .expect("stable");
        } else {
            let mut sim = soft.simulation(setup.clone(), NoLedger);
            run_loop::steps(&mut sim, steps).expect("stable");
        }
        clock.elapsed().as_secs_f64() / steps as f64
    };
    let time = |ledger: bool| {
        let key = format!("stability/guard/100 disks/ledger {ledger}");
        timing::seconds(&key, || Some(measure(ledger))).expect("a measurement is stored")
    };
    let (plain, guarded) = (time(false), time(true));
    s.push(&format!(
        "The guard (`validation/scene/src/limits/guard.rs`) needs the kernel's `Ledger`, which \
         works every step, and checks `E = K + S - W_body - C` (C: the stored energy the \
         projected history gained on turned normals) every {CHECK_EVERY} steps (O(n + contacts)). On the 100-disk packing: {:.2} us per step without, {:.2} us with ledger \
         and guard ({:+.0} %). {}.",
        plain * 1e6,
        guarded * 1e6,
        100.0 * (guarded / plain - 1.0),
        timing::PROVENANCE
    ));
    s
}

/// The stability page.
pub fn stability_page(prov: &Provenance, tick: &(dyn Fn() + Sync)) -> Page {
    assemble(
        "stability.md",
        "Stability of the explicit scheme: predicted and measured limits",
        INTRO,
        prov,
        vec![
            Box::new(thesis_section),
            Box::new(measured_section),
            Box::new(guard_section),
        ],
        tick,
    )
}

const INTRO: &str = "Closed forms (derived in `validation/scene/src/limits/closed_form.rs` and \
checked against the eigenvalues of the oracle's one-step matrix): undamped dt < 2/omega; with \
the dashpot read at the lagged half-step velocity dt < (2/omega)(sqrt(1 + zeta^2) - zeta), \
zeta = beta omega/2 the dashpot's damping ratio; global damping is centred and does not move \
the limit, but its factor (1 - alpha dt/2)/(1 + alpha dt/2) is negative for alpha dt > 2 \
(bounded, wrong: the velocity flips sign every step), an accuracy limit. For a scene or \
packing the linearised contact network (normal and tangential springs, (x, y, theta) per disk, \
walls fixed) has Rayleigh damping C = alpha M + beta K, so each mode is an independent copy of \
the 1-DOF recurrence and the limit is that of the top mode (`predict.rs`).";
