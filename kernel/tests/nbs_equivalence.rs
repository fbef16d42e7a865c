//! The Munjiza-NBS detector (thesis 4.2; Munjiza & Andrews 1998, IJNME 43:131-149) finds
//! exactly the overlapping pairs that the all-pairs reference finds, over random polydisperse
//! scenes, and a simulation driven by it is bitwise identical to one driven by all pairs.

use dem_kernel::contact::store::SpringHistory;
use dem_kernel::{
    AllPairs, Coulomb, Material, Nbs, PairDetector, Particles, SchemeOptions, Setup, Simulation,
    Skin, Vec2, Wall,
};
use proptest::prelude::*;

/// SplitMix64: scenes are built from one proptest-chosen seed.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

#[derive(Clone, Copy, Debug)]
enum Radii {
    /// U(r, r * spread).
    Uniform { spread: f64 },
    /// Large disks `r` and small ones `r / ratio`, a fraction `small` of them small.
    Bimodal { ratio: f64, small: f64 },
}

#[derive(Clone, Copy, Debug)]
enum Layout {
    /// Uniform in a box of the given aspect ratio (width / height).
    Uniform { aspect: f64 },
    /// Uniform, with a fraction of the centres snapped to multiples of the detector's cell
    /// size (or of the largest diameter) so that they lie on cell borders.
    Snapped { aspect: f64, fraction: f64 },
    /// A few tight clusters in a large box.
    Clusters { count: usize },
    /// Every centre in one row of cells.
    Row,
}

#[derive(Clone, Debug)]
struct Scene {
    pos: Vec<Vec2>,
    radius: Vec<f64>,
}

fn scene(n: usize, radii: Radii, layout: Layout, density: f64, seed: u64) -> Scene {
    let mut rng = Rng(seed);
    let r0 = 0.005;
    let radius: Vec<f64> = (0..n)
        .map(|_| match radii {
            Radii::Uniform { spread } => rng.range(r0, r0 * spread),
            Radii::Bimodal { ratio, small } => {
                if rng.unit() < small {
                    r0 / ratio
                } else {
                    r0
                }
            }
        })
        .collect();
    let r_max = radius.iter().fold(0.0f64, |m, &r| m.max(r));
    let area: f64 = radius.iter().map(|r| std::f64::consts::PI * r * r).sum();
    // Box area = particle area / packing density.
    let box_area = area / density;
    let cell = 2.0 * (r_max * (1.0 + 1e-6));
    let mut pos = Vec::with_capacity(n);
    let origin = Vec2::new(rng.range(-1e3, 1e3), rng.range(-1e3, 1e3));
    match layout {
        Layout::Uniform { aspect } | Layout::Snapped { aspect, .. } => {
            let h = (box_area / aspect).sqrt();
            let w = h * aspect;
            let fraction = match layout {
                Layout::Snapped { fraction, .. } => fraction,
                _ => 0.0,
            };
            for k in 0..n {
                let mut p = Vec2::new(rng.range(0.0, w), rng.range(0.0, h));
                if k == 0 && fraction > 0.0 {
                    p = Vec2::zeros(); // the box corner, so multiples of `cell` are borders
                } else if rng.unit() < fraction {
                    let step = if rng.unit() < 0.7 { cell } else { 2.0 * r_max };
                    p = Vec2::new((p.x / step).round() * step, (p.y / step).round() * step);
                }
                pos.push(p);
            }
        }
        Layout::Clusters { count } => {
            let side = box_area.sqrt() * 10.0;
            let centres: Vec<Vec2> = (0..count)
                .map(|_| Vec2::new(rng.range(0.0, side), rng.range(0.0, side)))
                .collect();
            let spread = (box_area / count as f64).sqrt();
            for _ in 0..n {
                let c = centres[rng.below(count)];
                pos.push(c + Vec2::new(rng.range(0.0, spread), rng.range(0.0, spread)));
            }
        }
        Layout::Row => {
            let w = box_area / (0.5 * r_max);
            for _ in 0..n {
                pos.push(Vec2::new(rng.range(0.0, w), rng.range(0.0, 0.5 * r_max)));
            }
        }
    }
    // Shift (exact for the snapped points only when origin is 0; keep it for the others).
    if !matches!(layout, Layout::Snapped { .. }) {
        for p in &mut pos {
            *p += origin;
        }
    }
    Scene { pos, radius }
}

/// The reference: all pairs, kept when `d^2 < (r_i + r_j)^2` with the arithmetic of
/// `ContactGeometry::disks`.
fn overlapping(det: &mut impl PairDetector, s: &Scene) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    det.candidates(&s.pos, &s.radius, &mut out);
    out.retain(|&(i, j)| {
        let (i, j) = (i as usize, j as usize);
        let dx = s.pos[j] - s.pos[i];
        let reach = s.radius[i] + s.radius[j];
        dx.norm_squared() < reach * reach
    });
    out
}

fn radii_strategy() -> impl Strategy<Value = Radii> {
    prop_oneof![
        (1.0f64..3.0).prop_map(|spread| Radii::Uniform { spread }),
        (1.0f64..100.0, 0.0f64..1.0).prop_map(|(ratio, small)| Radii::Bimodal { ratio, small }),
        (0.0f64..1.0).prop_map(|small| Radii::Bimodal {
            ratio: 100.0,
            small
        }),
    ]
}

fn layout_strategy() -> impl Strategy<Value = Layout> {
    let aspect = prop_oneof![0.02f64..0.5, 0.5f64..2.0, 2.0f64..50.0];
    prop_oneof![
        aspect.clone().prop_map(|aspect| Layout::Uniform { aspect }),
        (aspect, 0.1f64..1.0).prop_map(|(aspect, fraction)| Layout::Snapped { aspect, fraction }),
        (1usize..6).prop_map(|count| Layout::Clusters { count }),
        Just(Layout::Row),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn nbs_finds_exactly_the_overlapping_pairs(
        n in 1usize..300,
        radii in radii_strategy(),
        layout in layout_strategy(),
        density in prop_oneof![0.05f64..0.5, 0.5f64..1.2],
        seed in any::<u64>(),
    ) {
        let s = scene(n, radii, layout, density, seed);
        let mut nbs = Nbs::new();
        let mut found = Vec::new();
        nbs.candidates(&s.pos, &s.radius, &mut found);
        prop_assert!(found.windows(2).all(|w| w[0] < w[1]), "not strictly increasing");
        prop_assert!(found.iter().all(|&(i, j)| i < j));
        let found_filtered = overlapping(&mut Nbs::new(), &s);
        prop_assert_eq!(&found_filtered, &found, "Nbs output is exactly the overlaps");
        prop_assert_eq!(found, overlapping(&mut AllPairs, &s));
        // Reuse of one detector across scenes gives the same answer.
        let again = scene(n / 2 + 1, radii, layout, density, seed ^ 1);
        let mut out2 = Vec::new();
        nbs.candidates(&again.pos, &again.radius, &mut out2);
        prop_assert_eq!(out2, overlapping(&mut AllPairs, &again));
    }
}

/// About 50 frictional disks (U(5, 10) mm) packed with overlaps above a floor between two side
/// walls, settling under gravity.
fn settling_setup() -> Setup {
    // Table 4-1's beta = 0.15 s makes the dashpot bind the explicit step near 1e-5 s; with
    // dt = 1e-4 s the scene needs a smaller beta to stay stable (the guard rails stop it else).
    let material = Material {
        beta: 0.01,
        ..Material::table_4_1()
    };
    let mut rng = Rng(42);
    let mut particles = Particles::new();
    for k in 0..50 {
        let (col, row) = (k % 10, k / 10);
        let r = rng.range(0.005, 0.010);
        let x = 0.011 + col as f64 * 0.0185 + rng.range(-0.001, 0.001);
        let y = 0.011 + row as f64 * 0.0175 + rng.range(-0.001, 0.001);
        let v = Vec2::new(rng.range(-0.05, 0.05), rng.range(-0.05, 0.05));
        particles.push(
            Vec2::new(x, y),
            v,
            rng.range(-1.0, 1.0),
            r,
            material.density,
            material.mass_model,
        );
    }
    let walls = vec![
        Wall::new(Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0)).unwrap(),
        Wall::new(Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)).unwrap(),
        Wall::new(Vec2::new(0.19, 0.0), Vec2::new(-1.0, 0.0)).unwrap(),
    ];
    Setup {
        particles,
        walls,
        material,
        gravity: Vec2::new(0.0, -9.81),
        dt: 1e-4,
        options: SchemeOptions::default(),
    }
}

/// What a run against all pairs saw: the most pair contacts at once, the pair contacts with a
/// tangential force summed over the steps, the (wall, disk) pairs that touched.
struct Seen {
    max_pairs: usize,
    tangential: usize,
    wall_contacts: std::collections::BTreeSet<(usize, usize)>,
}

/// Runs the settling scene 2000 steps with `detector` and with all pairs, asserting after
/// every step the same particle states, pair histories and wall histories to the bit; returns
/// what it saw and the detector.
fn bitwise_against_all_pairs<D: PairDetector + Clone>(detector: D, label: &str) -> (Seen, D) {
    fn state(p: &Particles) -> Vec<u64> {
        (0..p.len())
            .flat_map(|i| {
                [
                    p.pos[i].x, p.pos[i].y, p.vel[i].x, p.vel[i].y, p.omega[i], p.theta[i],
                ]
                .map(f64::to_bits)
            })
            .collect()
    }
    fn bits((a, b, h): (usize, usize, &SpringHistory)) -> (usize, usize, u64, u64) {
        (a, b, h.f_n.to_bits(), h.f_t.to_bits())
    }
    let setup = settling_setup();
    let mut a = Simulation::builder(setup.clone())
        .detector(detector)
        .law(Coulomb)
        .build();
    let mut b = Simulation::builder(setup)
        .detector(AllPairs)
        .law(Coulomb)
        .build();
    assert_eq!(a.initial_contacts(), b.initial_contacts());
    assert!(a.initial_contacts() > 0);
    let mut seen = Seen {
        max_pairs: 0,
        tangential: 0,
        wall_contacts: Default::default(),
    };
    for step in 0..2000 {
        a.step().unwrap();
        b.step().unwrap();
        let at = format!("{label}, after step {step}");
        assert_eq!(
            state(a.particles()),
            state(b.particles()),
            "particle states differ {at}"
        );
        let pairs: Vec<_> = a.pair_contacts().map(bits).collect();
        let others: Vec<_> = b.pair_contacts().map(bits).collect();
        assert_eq!(pairs, others, "pair histories differ {at}");
        let walls: Vec<_> = a.wall_contact_list().map(bits).collect();
        let others: Vec<_> = b.wall_contact_list().map(bits).collect();
        assert_eq!(walls, others, "wall histories differ {at}");
        seen.max_pairs = seen.max_pairs.max(pairs.len());
        seen.tangential += pairs.iter().filter(|c| f64::from_bits(c.3) != 0.0).count();
        seen.wall_contacts.extend(walls.iter().map(|c| (c.0, c.1)));
    }
    (seen, a.detector().clone())
}

#[test]
fn simulation_with_nbs_is_bitwise_identical_to_all_pairs() {
    let (seen, _) = bitwise_against_all_pairs(Nbs::default(), "NBS");
    assert!(
        seen.max_pairs > 20,
        "the scene has lasting contacts ({})",
        seen.max_pairs
    );
    assert!(seen.tangential > 0, "tangential history was exercised");
}

/// Behind a skin the pair list and each wall's candidates are kept between rebuilds; the run
/// is bitwise the one with every pair and every disk examined every step, wall contacts
/// included, while disks fall onto the floor and sides (skins of 5 and 1 mm: lists kept for
/// several steps, and for a few).
#[test]
fn simulation_behind_a_skin_is_bitwise_identical_to_all_pairs() {
    for skin in [5e-3, 1e-3] {
        let label = format!("skin {skin} m");
        let (seen, detector) = bitwise_against_all_pairs(Skin::new(Nbs::default(), skin), &label);
        let (builds, calls) = detector.builds_and_calls();
        assert!(
            builds > 1 && builds < calls / 2,
            "{label}: {builds} builds in {calls} steps"
        );
        assert!(
            seen.wall_contacts.len() > 10,
            "disks came onto the walls: {:?}",
            seen.wall_contacts
        );
    }
}
