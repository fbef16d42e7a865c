//! The small scenes whose single step `dem bench` and `benches/timestep.rs` time, as scene
//! files: the thesis's 7.5 mm validation disk (section 5.1.1) resting on a floor, Table 4-1's
//! density and K_n, frictionless, `beta = 0.01` s, no global damping, the thesis scheme at
//! dT = 1e-5 s; and the same with a second disk stacked on the first, so that one pair
//! contact lasts.

use dem_kernel::Setup;

use dem_scene::scene::Scene;

/// The disk on the floor.
pub const DISK_ON_WALL: &str = "\
gravity = [0.0, -9.81]
[material]
friction_angle_deg = 0.0
beta = 0.01
alpha = 0.0
[time]
dt = 1e-5
t_end = 0.01
output_every = 0.01
[[walls]]
point = [0.0, 0.0]
normal = [0.0, 1.0]
[[particles]]
x = 0.0
y = 0.0075
r = 0.0075
";

/// The second disk, one diameter above the first's top.
const STACKED: &str = "\
[[particles]]
x = 0.0
y = 0.0225
r = 0.0075
";

fn setup(text: &str) -> Setup {
    Scene::from_toml_str(text)
        .expect("the bench's small scenes are valid")
        .setup()
        .clone()
}

/// The kernel's setup of [`DISK_ON_WALL`].
pub fn disk_on_wall() -> Setup {
    setup(DISK_ON_WALL)
}

/// The kernel's setup of [`DISK_ON_WALL`] with a second disk stacked on the first.
pub fn stacked_pair() -> Setup {
    setup(&format!("{DISK_ON_WALL}{STACKED}"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_kernel::{MassModel, Vec2};

    /// The scenes are what their doc says: a frictionless sphere-mass disk of 7.5 mm
    /// touching the floor (and one more above it), Table 4-1's density and stiffness.
    #[test]
    fn the_small_scenes_are_the_validation_disk_on_a_floor() {
        let one = disk_on_wall();
        assert_eq!(one.particles.len(), 1);
        assert_eq!(one.particles.pos[0], Vec2::new(0.0, 0.0075));
        assert_eq!(one.walls.len(), 1);
        assert_eq!(one.gravity, Vec2::new(0.0, -9.81));
        let m = one.material;
        let table = dem_kernel::Material::table_4_1();
        assert_eq!((m.density, m.kn), (table.density, table.kn));
        assert_eq!((m.friction_angle_deg, m.beta, m.alpha), (0.0, 0.01, 0.0));
        assert_eq!(m.mass_model, MassModel::Sphere);
        assert_eq!(one.dt, 1e-5);
        let two = stacked_pair();
        assert_eq!(two.particles.len(), 2);
        assert_eq!(two.particles.pos[1].y - two.particles.pos[0].y, 0.015);
    }
}
