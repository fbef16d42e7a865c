//! LAMMPS side of the timing study: reading and writing `atom_style sphere` data files (the
//! settled packing in `bench-data/`), tiling a packing side by side as
//! `gen_packing.py replicate` does, and running `lmp` on the same packing when it is installed.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One disk of a data file: diameter, density, centre, velocity and spin (LAMMPS `wz`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DataDisk {
    /// Diameter, m.
    pub diameter: f64,
    /// Density, kg/m^3 (LAMMPS gives the sphere mass `pi d^3 rho / 6` when the diameter is set
    /// first, as in `read_data`; our `MassModel::Sphere` gives the same mass).
    pub density: f64,
    /// Centre x, m.
    pub x: f64,
    /// Centre y, m.
    pub y: f64,
    /// Velocity x, m/s.
    pub vx: f64,
    /// Velocity y, m/s.
    pub vy: f64,
    /// Angular velocity about z, rad/s, counter-clockwise.
    pub wz: f64,
}

/// A 2D packing as held in a LAMMPS data file, disks in file order.
#[derive(Clone, Debug, PartialEq)]
pub struct DataFile {
    /// The disks in the order of the Atoms section (their ids are not kept: our index is the
    /// line order).
    pub disks: Vec<DataDisk>,
    /// `ylo yhi` of the box, m.
    pub y_range: (f64, f64),
}

/// Why a data file could not be read.
#[derive(Debug)]
pub struct DataError(pub String);

impl std::fmt::Display for DataError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for DataError {}

fn num(s: Option<&str>, what: &str, line: usize) -> Result<f64, DataError> {
    s.and_then(|s| s.parse().ok())
        .ok_or_else(|| DataError(format!("line {line}: bad or missing {what}")))
}

impl DataFile {
    /// Parses the Atoms (`id type diameter density x y z ...`) and, if present, Velocities
    /// (`id vx vy vz wx wy wz`) sections. Velocities are matched to atoms by id.
    pub fn parse(text: &str) -> Result<Self, DataError> {
        #[derive(PartialEq)]
        enum Part {
            Header,
            Atoms,
            Velocities,
            Other,
        }
        let mut part = Part::Header;
        let mut disks = Vec::new();
        let mut ids = Vec::new();
        let mut velocities = Vec::new();
        let mut y_range = (0.0, 0.0);
        for (k, raw) in text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            let ln = k + 1;
            if line.is_empty() {
                continue;
            }
            if line.ends_with("ylo yhi") {
                let mut w = line.split_whitespace();
                y_range = (num(w.next(), "ylo", ln)?, num(w.next(), "yhi", ln)?);
                continue;
            }
            let first = line.split_whitespace().next().unwrap_or("");
            if first.starts_with(|c: char| c.is_ascii_alphabetic()) {
                part = match first {
                    "Atoms" => Part::Atoms,
                    "Velocities" => Part::Velocities,
                    _ => Part::Other,
                };
                continue;
            }
            if part == Part::Header || part == Part::Other {
                continue;
            }
            let mut w = line.split_whitespace();
            let id: u64 = w.next().and_then(|s| s.parse().ok()).unwrap_or(0);
            match part {
                Part::Atoms => {
                    let _type = w.next();
                    let diameter = num(w.next(), "diameter", ln)?;
                    let density = num(w.next(), "density", ln)?;
                    let x = num(w.next(), "x", ln)?;
                    let y = num(w.next(), "y", ln)?;
                    ids.push(id);
                    disks.push(DataDisk {
                        diameter,
                        density,
                        x,
                        y,
                        vx: 0.0,
                        vy: 0.0,
                        wz: 0.0,
                    });
                }
                Part::Velocities => {
                    let vx = num(w.next(), "vx", ln)?;
                    let vy = num(w.next(), "vy", ln)?;
                    let (_, _, _) = (w.next(), w.next(), w.next());
                    let wz = num(w.next(), "wz", ln)?;
                    velocities.push((id, vx, vy, wz));
                }
                _ => {}
            }
        }
        if disks.is_empty() {
            return Err(DataError("no Atoms section".into()));
        }
        let mut index: Vec<(u64, usize)> = ids.iter().copied().zip(0..).collect();
        index.sort_unstable();
        for (id, vx, vy, wz) in velocities {
            let k = index
                .binary_search_by_key(&id, |&(i, _)| i)
                .map_err(|_| DataError(format!("velocity of unknown atom {id}")))?;
            let d = &mut disks[index[k].1];
            (d.vx, d.vy, d.wz) = (vx, vy, wz);
        }
        Ok(DataFile { disks, y_range })
    }

    /// Reads and parses a data file.
    pub fn read(path: &Path) -> Result<Self, DataError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| DataError(format!("reading {}: {e}", path.display())))?;
        Self::parse(&text)
    }

    /// Number of disks.
    pub fn len(&self) -> usize {
        self.disks.len()
    }

    /// Whether there are no disks.
    pub fn is_empty(&self) -> bool {
        self.disks.is_empty()
    }
}

/// A packing of width `width` (walls at x = 0 and x = width) tiled `copies` times side by side,
/// `gap` apart, as `gen_packing.py replicate`: copy `c` is shifted by `c (width + gap)` and
/// keeps the file order, copies one after the other. Lazy, so a 10^6-disk tiling never exists
/// as a list. Returns the disks and the width of the tiling.
pub fn tiled(
    base: &DataFile,
    width: f64,
    copies: usize,
    gap: f64,
) -> (impl Iterator<Item = DataDisk> + '_, f64) {
    let it = (0..copies).flat_map(move |c| {
        let shift = c as f64 * (width + gap);
        base.disks.iter().map(move |d| DataDisk {
            x: d.x + shift,
            ..*d
        })
    });
    (
        it,
        copies as f64 * width + (copies.saturating_sub(1)) as f64 * gap,
    )
}

/// Writes disks as a LAMMPS `atom_style sphere` data file (ids 1..n in our order), with
/// velocities, in the box `-0.01 .. width + 0.01` by `y_range` (the format of `gen_packing.py`).
pub fn write_data(
    path: &Path,
    disks: impl Iterator<Item = DataDisk>,
    n: usize,
    width: f64,
    y_range: (f64, f64),
) -> std::io::Result<()> {
    use std::io::Write;
    let file = std::fs::File::create(path)?;
    let mut out = std::io::BufWriter::new(file);
    writeln!(
        out,
        "LAMMPS data file: 2D disks, wall_x {width:.9}, written by dem bench\n\n{n} atoms\n1 atom types\n"
    )?;
    writeln!(out, "{:.9} {:.9} xlo xhi", -0.01, width + 0.01)?;
    writeln!(out, "{:.9} {:.9} ylo yhi", y_range.0, y_range.1)?;
    writeln!(out, "-0.01 0.01 zlo zhi\n\nAtoms # sphere\n")?;
    let mut vel = String::new();
    for (k, d) in disks.enumerate() {
        // `{:e}` is the shortest representation that reads back to the same f64.
        writeln!(
            out,
            "{} 1 {:e} {:e} {:e} {:e} 0.0",
            k + 1,
            d.diameter,
            d.density,
            d.x,
            d.y
        )?;
        let _ = writeln!(vel, "{} {:e} {:e} 0 0 0 {:e}", k + 1, d.vx, d.vy, d.wz);
    }
    writeln!(out, "\nVelocities\n\n{vel}")?;
    out.flush()
}

/// The `lmp` binary on the PATH, if any.
pub fn lmp_binary() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join("lmp"))
        .find(|p| p.is_file())
}

/// What one LAMMPS run measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LammpsTiming {
    /// "Loop time" of the timed run, s.
    pub loop_seconds: f64,
    /// Steps of the timed run.
    pub steps: usize,
    /// Atoms.
    pub atoms: usize,
}

impl LammpsTiming {
    /// Nanoseconds per particle-step.
    pub fn ns_per_particle_step(&self) -> f64 {
        self.loop_seconds * 1e9 / (self.steps as f64 * self.atoms as f64)
    }
}

/// Parameters of a LAMMPS run of `in.dem2d` (variables of that input).
#[derive(Clone, Debug, PartialEq)]
pub struct LammpsRun {
    /// The input script (`in.dem2d`).
    pub input: PathBuf,
    /// The data file.
    pub data: PathBuf,
    /// Right wall x, m.
    pub width: f64,
    /// Contact damping constant beta, s.
    pub beta: f64,
    /// Time step, s.
    pub dt: f64,
    /// Untimed warm-up steps.
    pub warm: usize,
    /// Timed steps.
    pub steps: usize,
}

/// Runs `lmp` (one rank, `gran/hooke/history`) in a scratch directory and reads the "Loop time"
/// of the last run from its log.
pub fn run_lammps(lmp: &Path, run: &LammpsRun, scratch: &Path) -> Result<LammpsTiming, String> {
    std::fs::create_dir_all(scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;
    let mut cmd = Command::new(lmp);
    cmd.current_dir(scratch).arg("-in").arg(&run.input).args([
        "-log",
        "log.lammps",
        "-screen",
        "none",
    ]);
    let vars: [(&str, String); 10] = [
        ("data", run.data.display().to_string()),
        ("W", format!("{:e}", run.width)),
        ("beta", format!("{:e}", run.beta)),
        ("dt", format!("{:e}", run.dt)),
        ("style", "hist".into()),
        ("nwarm", run.warm.to_string()),
        ("nrun", run.steps.to_string()),
        ("visc", "0".into()),
        ("write", "0".into()),
        ("out", "none".into()),
    ];
    for (k, v) in &vars {
        cmd.arg("-var").arg(k).arg(v);
    }
    let out = cmd
        .env("OMP_NUM_THREADS", "1")
        .output()
        .map_err(|e| format!("running {}: {e}", lmp.display()))?;
    let log = std::fs::read_to_string(scratch.join("log.lammps")).unwrap_or_default();
    if !out.status.success() {
        let tail: String = log.lines().rev().take(5).collect::<Vec<_>>().join(" | ");
        return Err(format!("lmp failed ({}): {tail}", out.status));
    }
    parse_loop_time(&log).ok_or_else(|| "no Loop time in log.lammps".into())
}

/// The last `Loop time of T on P procs for S steps with A atoms` line of a LAMMPS log.
pub fn parse_loop_time(log: &str) -> Option<LammpsTiming> {
    let line = log.lines().rev().find(|l| l.starts_with("Loop time of"))?;
    let w: Vec<&str> = line.split_whitespace().collect();
    // Loop time of T on P procs for S steps with A atoms
    Some(LammpsTiming {
        loop_seconds: w.get(3)?.parse().ok()?,
        steps: w.get(8)?.parse().ok()?,
        atoms: w.get(11)?.parse().ok()?,
    })
}

/// A one-line summary of a LAMMPS timing for logs.
pub fn describe(t: &LammpsTiming) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "{} atoms x {} steps in {:.3} s",
        t.atoms, t.steps, t.loop_seconds
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    const SAMPLE: &str = "LAMMPS data file\n\n2 atoms\n1 atom types\n\n-0.01 1.0 xlo xhi\n\
-0.01 0.5 ylo yhi\n-0.01 0.01 zlo zhi\n\nAtoms # sphere\n\n7 1 0.01 2560 0.1 0.2 0 0 0 0\n\
3 1 0.02 2560.5 0.3 0.4 0 0 0 0\n\nVelocities\n\n3 1.5 -2.5 0 0 0 4.0\n7 0 -1 0 0 0 0\n";

    #[test]
    fn parses_atoms_and_matches_velocities_by_id() {
        let d = DataFile::parse(SAMPLE).unwrap();
        assert_eq!(d.len(), 2);
        assert_eq!(d.y_range, (-0.01, 0.5));
        assert_eq!((d.disks[0].x, d.disks[0].vy), (0.1, -1.0));
        assert_eq!(
            (d.disks[1].density, d.disks[1].vx, d.disks[1].wz),
            (2560.5, 1.5, 4.0)
        );
    }

    #[test]
    fn tiling_shifts_copies_and_writing_reads_back_exactly() {
        let d = DataFile::parse(SAMPLE).unwrap();
        let (it, w) = tiled(&d, 1.0, 3, 0.02);
        let all: Vec<_> = it.collect();
        assert_eq!(all.len(), 6);
        assert_eq!(w, 3.0 + 2.0 * 0.02);
        assert_eq!(all[5].x, 0.3 + 2.0 * 1.02);
        let path = std::env::temp_dir().join(format!("dem-bench-{}.data", std::process::id()));
        write_data(&path, all.iter().copied(), all.len(), w, d.y_range).unwrap();
        let back = DataFile::read(&path).unwrap();
        std::fs::remove_file(&path).ok();
        assert_eq!(back.disks, all);
    }

    #[test]
    fn reads_the_loop_time() {
        let log = "x\nLoop time of 2.5 on 1 procs for 200 steps with 10000 atoms\n\nmore";
        let t = parse_loop_time(log).unwrap();
        assert_eq!((t.loop_seconds, t.steps, t.atoms), (2.5, 200, 10000));
        assert!((t.ns_per_particle_step() - 1250.0).abs() < 1e-9);
    }
}
