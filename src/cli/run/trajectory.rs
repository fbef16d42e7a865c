//! `trajectory.csv` (docs/files.md, "Run outputs"): header `t,id,x,y,vx,vy,omega,theta`, one row
//! per particle per output time, in time then id order. Numbers are printed with Rust's `{}`
//! for f64, the shortest text that reads back to the same number; `t` is (step number) x dT.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use dem_scene::run::Frame;

/// Streams frames into a trajectory file.
pub struct TrajectoryWriter {
    out: BufWriter<File>,
}

impl TrajectoryWriter {
    /// Creates the file and writes the header.
    pub fn create(path: &Path) -> io::Result<Self> {
        let mut out = BufWriter::new(File::create(path)?);
        writeln!(out, "t,id,x,y,vx,vy,omega,theta")?;
        Ok(TrajectoryWriter { out })
    }

    /// Appends the rows of one frame.
    pub fn frame(&mut self, f: &Frame) -> io::Result<()> {
        for id in 0..f.pos.len() {
            let (p, v) = (f.pos[id], f.vel[id]);
            writeln!(
                self.out,
                "{},{id},{},{},{},{},{},{}",
                f.t, p.x, p.y, v.x, v.y, f.omega[id], f.theta[id]
            )?;
        }
        Ok(())
    }

    /// Flushes and closes the file.
    pub fn finish(mut self) -> io::Result<()> {
        self.out.flush()?;
        self.out.get_ref().sync_all()
    }
}
