//! The pair detector of the packing, slope and benchmark runs: Munjiza's NBS behind a Verlet
//! skin ([`dem_kernel::skin`]), whose results are bitwise those of NBS alone.
//!
//! On packing (j) in the slope study (dt = 1e-4 s) NBS every step was about 6 % of a step;
//! behind the skin it is rebuilt only after some disk moved 0.4 mm.

use dem_kernel::skin::Skin;
use dem_kernel::Nbs;

/// Verlet skin, m (LAMMPS `neighbor 0.001 bin` in `../shared/lammps/in.dem2d`; a fifth of the
/// smallest radius of the Table 4-1 disks).
pub const SKIN: f64 = 0.001;

/// The detector type.
pub type Detector = Skin<Nbs>;

/// A fresh detector.
pub fn detector() -> Detector {
    Skin::new(Nbs::new(), SKIN)
}
