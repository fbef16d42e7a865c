//! The perturbation of a run's initial centres (the ensembles' copies): every coordinate
//! moved by `amplitude * u`, `u` uniform in [-1, 1) from a generator seeded with `seed`, in
//! particle order. One function, for the run ([`crate::slope::spec::Perturbation`]) and for
//! the scene check that the moved disks are still in place.

use dem_kernel::Vec2;
use rand::{Rng, SeedableRng};

/// Moves the centres `pos` by the perturbation of `seed` and `amplitude` (module doc).
pub fn displace(seed: u64, amplitude: f64, pos: &mut [Vec2]) {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
    for x in pos {
        x.x += amplitude * rng.gen_range(-1.0..1.0);
        x.y += amplitude * rng.gen_range(-1.0..1.0);
    }
}
