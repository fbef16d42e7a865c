//! `--plot`: a look at a run without ParaView, `DIR/last_frame.svg` (the particles of the last
//! output time drawn to scale, shaded by speed, with the walls) and `DIR/kinetic_energy.svg`
//! (translational plus rotational kinetic energy of the output frames against time, log axis).

use std::fmt::Write as _;

use dem_kernel::{Particles, Vec2, Wall};
use dem_pages::plot::{LinePlot, Scale, Series};
use dem_scene::run::Frame;

use super::vtk::wall_segments;

/// Width of the drawing of the last frame, px (the height follows the particles' extent).
const WIDTH_PX: f64 = 800.0;

/// Collects what the plots need while a run goes.
pub struct RunPlots {
    mass: Vec<f64>,
    inertia: Vec<f64>,
    energy: Vec<(f64, f64)>,
    last: Option<Frame>,
}

impl RunPlots {
    /// For a run of these particles (their masses and moments of inertia).
    pub fn new(particles: &Particles) -> Self {
        RunPlots {
            mass: particles.mass.clone(),
            inertia: particles.inertia.clone(),
            energy: Vec::new(),
            last: None,
        }
    }

    /// Records one output frame.
    pub fn frame(&mut self, f: &Frame) {
        let k: f64 = (0..f.pos.len())
            .map(|i| {
                0.5 * (self.mass[i] * f.vel[i].norm_squared()
                    + self.inertia[i] * f.omega[i].powi(2))
            })
            .sum();
        self.energy.push((f.t, k));
        match &mut self.last {
            Some(last) => last.clone_from(f),
            None => self.last = Some(f.clone()),
        }
    }

    /// The two SVG documents: the last frame and the kinetic energy against time.
    pub fn render(&self, radius: &[f64], walls: &[Wall]) -> (String, String) {
        let frame = self
            .last
            .as_ref()
            .map_or_else(String::new, |f| frame_svg(f, radius, walls));
        let plot = LinePlot {
            title: "Kinetic energy at the output times".into(),
            x_label: "t (s)".into(),
            y_label: "kinetic energy (J)".into(),
            x_scale: Scale::Linear,
            // Settling runs lose decades of kinetic energy; zero values are left out.
            y_scale: Scale::Log,
            series: vec![Series {
                label: "translational + rotational".into(),
                points: self.energy.clone(),
            }],
        };
        (frame, plot.to_svg())
    }
}

/// The particles of one frame to scale (grey, darker the faster relative to the fastest), the
/// walls as black lines, y up.
fn frame_svg(f: &Frame, radius: &[f64], walls: &[Wall]) -> String {
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for (p, r) in f.pos.iter().zip(radius) {
        lo = lo.inf(&(p - Vec2::repeat(*r)));
        hi = hi.sup(&(p + Vec2::repeat(*r)));
    }
    let pad = 0.05 * (hi - lo).norm().max(1e-6);
    let (lo, hi) = (lo - Vec2::repeat(pad), hi + Vec2::repeat(pad));
    let scale = WIDTH_PX / (hi.x - lo.x);
    let height = (hi.y - lo.y) * scale;
    let px = |p: Vec2| ((p.x - lo.x) * scale, (hi.y - p.y) * scale);
    let fastest = f.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{WIDTH_PX:.0}\" height=\"{height:.0}\" \
         viewBox=\"0 0 {WIDTH_PX:.0} {height:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n\
         <text x=\"8\" y=\"18\" font-family=\"sans-serif\" font-size=\"14\">t = {} s; darker = faster \
         (fastest {fastest:.3e} m/s)</text>\n",
        f.t
    );
    for (i, p) in f.pos.iter().enumerate() {
        let (x, y) = px(*p);
        let shade = if fastest > 0.0 {
            (220.0 - 180.0 * f.vel[i].norm() / fastest) as u8
        } else {
            200
        };
        let _ = writeln!(
            s,
            "<circle cx=\"{x:.2}\" cy=\"{y:.2}\" r=\"{:.2}\" fill=\"rgb({shade},{shade},{shade})\" \
             stroke=\"#333\" stroke-width=\"0.4\"/>",
            radius[i] * scale
        );
    }
    for (a, b) in wall_segments(&f.pos, walls) {
        let ((x1, y1), (x2, y2)) = (px(a), px(b));
        let _ = writeln!(
            s,
            "<line x1=\"{x1:.1}\" y1=\"{y1:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\" stroke=\"black\" \
             stroke-width=\"2\"/>"
        );
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use dem_kernel::MassModel;

    #[test]
    fn energy_per_frame_and_a_drawing_of_the_last() {
        let mut particles = Particles::new();
        particles.push(
            Vec2::zeros(),
            Vec2::zeros(),
            0.0,
            0.01,
            1000.0,
            MassModel::Sphere,
        );
        let mut plots = RunPlots::new(&particles);
        let mut f = Frame {
            step: 0,
            t: 0.0,
            pos: vec![Vec2::new(0.0, 0.01)],
            vel: vec![Vec2::new(3.0, 4.0)],
            theta: vec![0.0],
            omega: vec![2.0],
            contact_force: vec![0.0],
            springs: Vec::new(),
        };
        plots.frame(&f);
        f.t = 0.5;
        f.pos[0].x = 0.02;
        plots.frame(&f);
        let m = particles.mass[0];
        let k = 0.5 * (m * 25.0 + particles.inertia[0] * 4.0);
        assert_eq!(plots.energy, vec![(0.0, k), (0.5, k)]);
        let floor = Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap();
        let (frame, energy) = plots.render(&particles.radius, &[floor]);
        assert!(frame.contains("t = 0.5 s"));
        assert_eq!(frame.matches("<circle").count(), 1);
        assert_eq!(frame.matches("<line").count(), 1);
        assert!(energy.contains("Kinetic energy"));
    }
}
