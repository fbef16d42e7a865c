//! `--vtk`: a ParaView time series of a run, `vtk/run.pvd` and one XML PolyData file per output
//! time, `vtk/run_NNNNNN.vtp` (VTK's "VTK File Formats", XML PolyData and the PVD collection).
//!
//! Each frame holds the particles as vertices with point data `radius` (m), `velocity` (m/s,
//! z = 0), `omega` (rad/s) and `contact_force` (N, the sum of the contact spring force
//! magnitudes on the particle: force chains), the intact reinforcement springs of a `[slope]`
//! scene as lines between their particles, and the walls as lines: each wall drawn as the
//! segment of its surface line that spans the particles' bounding box of that frame, grown by
//! its diagonal. In ParaView: open `run.pvd`, then Filters > Glyph, glyph type Sphere, scale
//! array `radius`, scale factor 2 (a glyph's size is its diameter).

use std::fmt::Write as _;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use dem_kernel::{Vec2, Wall};
use dem_scene::run::Frame;

/// Writes the frames of one run into a directory and the collection file at the end.
pub struct VtkSeries {
    dir: PathBuf,
    radius: Vec<f64>,
    walls: Vec<Wall>,
    written: Vec<(f64, String)>,
}

impl VtkSeries {
    /// Creates `dir` for a run of particles with these radii between these walls.
    pub fn create(dir: &Path, radius: &[f64], walls: &[Wall]) -> io::Result<Self> {
        fs::create_dir_all(dir)?;
        Ok(VtkSeries {
            dir: dir.to_path_buf(),
            radius: radius.to_vec(),
            walls: walls.to_vec(),
            written: Vec::new(),
        })
    }

    /// Writes the frame file of one output time.
    pub fn frame(&mut self, f: &Frame) -> io::Result<()> {
        let name = format!("run_{:06}.vtp", self.written.len());
        fs::write(self.dir.join(&name), polydata(f, &self.radius, &self.walls))?;
        self.written.push((f.t, name));
        Ok(())
    }

    /// Writes `run.pvd`, the collection of the frames written.
    pub fn finish(self) -> io::Result<()> {
        fs::write(self.dir.join("run.pvd"), collection(&self.written))
    }
}

/// The `.pvd` collection: one `DataSet` per frame with its time.
fn collection(frames: &[(f64, String)]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (t, file) in frames {
        let _ = writeln!(
            s,
            "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    s.push_str("  </Collection>\n</VTKFile>\n");
    s
}

/// The end points of each wall's drawn segment (module doc).
pub(super) fn wall_segments(pos: &[Vec2], walls: &[Wall]) -> Vec<(Vec2, Vec2)> {
    let (mut lo, mut hi) = (Vec2::repeat(f64::INFINITY), Vec2::repeat(f64::NEG_INFINITY));
    for p in pos {
        lo = lo.inf(p);
        hi = hi.sup(p);
    }
    if pos.is_empty() {
        (lo, hi) = (Vec2::zeros(), Vec2::zeros());
    }
    let centre = (lo + hi) * 0.5;
    let reach = (hi - lo).norm().max(1e-3) * 1.5;
    walls
        .iter()
        .map(|w| {
            let along = Vec2::new(-w.normal.y, w.normal.x);
            // The point of the wall line nearest the box centre.
            let foot = centre - w.normal * (centre - w.point).dot(&w.normal);
            (foot - along * reach, foot + along * reach)
        })
        .collect()
}

/// Appends an ASCII `DataArray` of `components` numbers per entry.
fn data_array(s: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>) {
    let _ = write!(
        s,
        "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">\n         "
    );
    for v in values {
        let _ = write!(s, " {v}");
    }
    s.push_str("\n        </DataArray>\n");
}

/// Appends an ASCII `Int64` `DataArray`.
fn index_array(s: &mut String, name: &str, values: impl Iterator<Item = usize>) {
    let _ = write!(
        s,
        "        <DataArray type=\"Int64\" Name=\"{name}\" format=\"ascii\">\n         "
    );
    for v in values {
        let _ = write!(s, " {v}");
    }
    s.push_str("\n        </DataArray>\n");
}

/// One frame as an XML PolyData document: the particles as vertices (points 0..n), the walls
/// as lines (two more points each), then the intact reinforcement springs as lines between
/// their particles; cell data `kind` is 0 for a particle, 1 for a wall, 2 for a spring.
fn polydata(f: &Frame, radius: &[f64], walls: &[Wall]) -> String {
    let n = f.pos.len();
    let segments = wall_segments(&f.pos, walls);
    let points = n + 2 * segments.len();
    let lines = segments.len() + f.springs.len();
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <PolyData>\n",
    );
    let _ = writeln!(
        s,
        "    <Piece NumberOfPoints=\"{points}\" NumberOfVerts=\"{n}\" NumberOfLines=\"{lines}\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    s.push_str("      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
    // Wall points carry zeros (radius 0 draws no glyph).
    let extra = points - n;
    let pad = |v: &[f64]| -> Vec<f64> {
        v.iter()
            .copied()
            .chain(std::iter::repeat_n(0.0, extra))
            .collect()
    };
    data_array(&mut s, "radius", 1, pad(radius).into_iter());
    data_array(
        &mut s,
        "velocity",
        3,
        f.vel
            .iter()
            .flat_map(|v| [v.x, v.y, 0.0])
            .chain(std::iter::repeat_n(0.0, 3 * (points - n))),
    );
    data_array(&mut s, "omega", 1, pad(&f.omega).into_iter());
    data_array(
        &mut s,
        "contact_force",
        1,
        pad(&f.contact_force).into_iter(),
    );
    s.push_str("      </PointData>\n      <CellData Scalars=\"kind\">\n");
    let kinds = std::iter::repeat_n(0.0, n)
        .chain(std::iter::repeat_n(1.0, segments.len()))
        .chain(std::iter::repeat_n(2.0, f.springs.len()));
    data_array(&mut s, "kind", 1, kinds);
    s.push_str("      </CellData>\n      <Points>\n");
    data_array(
        &mut s,
        "Points",
        3,
        f.pos
            .iter()
            .copied()
            .chain(segments.iter().flat_map(|&(a, b)| [a, b]))
            .flat_map(|p| [p.x, p.y, 0.0]),
    );
    s.push_str("      </Points>\n      <Verts>\n");
    index_array(&mut s, "connectivity", 0..n);
    index_array(&mut s, "offsets", 1..=n);
    s.push_str("      </Verts>\n      <Lines>\n");
    index_array(
        &mut s,
        "connectivity",
        (n..points).chain(f.springs.iter().flat_map(|&(i, j)| [i, j])),
    );
    index_array(&mut s, "offsets", (1..=lines).map(|k| 2 * k));
    s.push_str("      </Lines>\n    </Piece>\n  </PolyData>\n</VTKFile>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame() -> Frame {
        Frame {
            step: 10,
            t: 0.01,
            pos: vec![Vec2::new(0.0, 0.01), Vec2::new(0.02, 0.01)],
            vel: vec![Vec2::new(1.0, -2.0), Vec2::zeros()],
            theta: vec![0.0; 2],
            omega: vec![3.0, 0.0],
            contact_force: vec![0.5, 0.25],
            springs: vec![(0, 1)],
        }
    }

    #[test]
    fn a_frame_has_particles_as_vertices_walls_and_springs_as_lines() {
        let floor = Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap();
        let s = polydata(&frame(), &[0.01, 0.005], &[floor]);
        assert!(s.contains("NumberOfPoints=\"4\" NumberOfVerts=\"2\" NumberOfLines=\"2\""));
        assert!(s.contains("Name=\"radius\" NumberOfComponents=\"1\" format=\"ascii\">\n          0.01 0.005 0 0\n"));
        assert!(s.contains("Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n          1 -2 0 0 0 0 0 0 0 0 0 0\n"));
        assert!(s.contains("Name=\"contact_force\" NumberOfComponents=\"1\" format=\"ascii\">\n          0.5 0.25 0 0\n"));
        assert!(s.contains("Name=\"offsets\" format=\"ascii\">\n          1 2\n"));
        // The floor's two points, then the spring between particles 0 and 1.
        assert!(s.contains("Name=\"connectivity\" format=\"ascii\">\n          2 3 0 1\n"));
        assert!(s.contains("Name=\"offsets\" format=\"ascii\">\n          2 4\n"));
        assert!(s.contains(
            "Name=\"kind\" NumberOfComponents=\"1\" format=\"ascii\">\n          0 0 1 2\n"
        ));
        // The floor's segment lies on y = 0 and spans the particles.
        let (a, b) = wall_segments(&frame().pos, &[floor])[0];
        assert_eq!((a.y, b.y), (0.0, 0.0));
        assert!(a.x.min(b.x) < 0.0 && a.x.max(b.x) > 0.02);
    }

    #[test]
    fn the_collection_lists_each_frame_with_its_time() {
        let s = collection(&[
            (0.0, "run_000000.vtp".into()),
            (0.05, "run_000001.vtp".into()),
        ]);
        assert!(
            s.contains("<DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"run_000000.vtp\"/>")
        );
        assert!(s.contains(
            "<DataSet timestep=\"0.05\" group=\"\" part=\"0\" file=\"run_000001.vtp\"/>"
        ));
    }
}
