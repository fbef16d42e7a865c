//! A small test and benchmark scene: `n` disks of radii 5-10 mm (Table 4-1 material) in rows
//! of six, dropped into a 12 cm wide box, with alternating sideways velocities, so contacts
//! form, slide and end. The scene of `dem run`'s detection crossover bench
//! (`benches/run_detection.rs`) and of the run layer's tests.

use std::fmt::Write;

/// The scene file text of a heap of `n` disks run for `t_end` seconds at `dt`, output every
/// `output_every`.
pub fn heap_scene(n: usize, dt: f64, t_end: f64, output_every: f64) -> String {
    let mut s = format!(
        "[time]\ndt = {dt:e}\nt_end = {t_end:e}\noutput_every = {output_every:e}\n\
         [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\
         [[walls]]\npoint = [0.0, 0.0]\nnormal = [1.0, 0.0]\n\
         [[walls]]\npoint = [0.12, 0.0]\nnormal = [-1.0, 0.0]\n"
    );
    for k in 0..n {
        let (row, col) = (k / 6, k % 6);
        let r = 0.005 + 0.005 * ((k * 7919) % 11) as f64 / 10.0;
        let _ = write!(
            s,
            "[[particles]]\nx = {}\ny = {}\nr = {r}\nvx = {}\n",
            0.011 + 0.0195 * col as f64 + 0.001 * (row % 2) as f64,
            0.011 + 0.0195 * row as f64,
            0.05 * (k % 3) as f64 - 0.05,
        );
    }
    s
}
