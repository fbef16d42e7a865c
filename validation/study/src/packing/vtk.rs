//! ParaView-readable output: one legacy VTK file (ASCII `POLYDATA`) per frame, the particles as
//! vertices with `radius` (m) and `velocity` (m/s) point data; ParaView's "Glyph" filter with
//! sphere glyphs scaled by `radius` draws the disks. A series `name_0000.vtk`, ... loads as a
//! time series.

use std::fmt::Write;

use dem_kernel::Vec2;

/// One frame as a legacy VTK POLYDATA document. `t` goes into the header line.
pub fn polydata(t: f64, pos: &[Vec2], radius: &[f64], vel: &[Vec2]) -> String {
    let n = pos.len();
    let mut s = format!(
        "# vtk DataFile Version 3.0\nDEM packing, t = {t:?} s\nASCII\nDATASET POLYDATA\nPOINTS {n} double\n"
    );
    for p in pos {
        let _ = writeln!(s, "{:?} {:?} 0", p.x, p.y);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(
        s,
        "POINT_DATA {n}\nSCALARS radius double 1\nLOOKUP_TABLE default"
    );
    for r in radius {
        let _ = writeln!(s, "{r:?}");
    }
    let _ = writeln!(s, "VECTORS velocity double");
    for v in vel {
        let _ = writeln!(s, "{:?} {:?} 0", v.x, v.y);
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_counts_and_data() {
        let s = polydata(
            0.5,
            &[Vec2::new(0.1, 0.2)],
            &[0.01],
            &[Vec2::new(0.0, -1.0)],
        );
        assert!(s.starts_with("# vtk DataFile Version 3.0\n"));
        assert!(s.contains("POINTS 1 double\n0.1 0.2 0\n"));
        assert!(s.contains("VERTICES 1 2\n1 0\n"));
        assert!(s.contains("SCALARS radius double 1\nLOOKUP_TABLE default\n0.01\n"));
        assert!(s.contains("VECTORS velocity double\n0.0 -1.0 0\n"));
    }
}
