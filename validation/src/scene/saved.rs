//! `format_version` and `[[contacts]]`: the saved contact history that makes a packing file a
//! scene which resumes exactly (README, "Packing files").
//!
//! A file with `format_version = 1` is a saved state: its particle velocities are the
//! half-step values `V^{-dT/2}` of the next step, and its contacts are the spring history of
//! the last step taken (thesis sign: force on `i`, compression `f_n < 0`), loaded with
//! [`dem_kernel::Simulation::load_history`] instead of being restarted from the overlaps.

use dem_kernel::contact::SpringHistory;
use dem_kernel::Vec2;

use super::error::{Key, SceneError};
use super::file::ContactFile;

/// The packing-file format version this build reads and writes.
pub const FORMAT_VERSION: i64 = 1;

/// A saved contact history, each list sorted by its key without duplicates.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SavedHistory {
    /// `(i, j, history)`, `i < j`, sorted by `(i, j)`.
    pub pairs: Vec<(usize, usize, SpringHistory)>,
    /// `(wall, particle, history)`, sorted by `(wall, particle)`.
    pub walls: Vec<(usize, usize, SpringHistory)>,
}

/// Validates `format_version` and the contacts: `Some` for a packing file (version 1), `None`
/// for a plain scene (no version, no contacts).
pub(super) fn saved_history(
    version: Option<i64>,
    contacts: &[ContactFile],
    particles: usize,
    walls: usize,
) -> Result<Option<SavedHistory>, SceneError> {
    match version {
        None if contacts.is_empty() => return Ok(None),
        None => {
            return Err(Key::top("contacts").error(format!(
                "a contact history needs format_version = {FORMAT_VERSION} at the top of the file"
            )))
        }
        Some(FORMAT_VERSION) => {}
        Some(v) => {
            return Err(Key::top("format_version").error(format!(
                "this build reads format_version = {FORMAT_VERSION}, got {v}"
            )))
        }
    }
    let mut saved = SavedHistory::default();
    for (k, c) in contacts.iter().enumerate() {
        let key = |name| Key::entry("contacts", k, name);
        let f_n = key("f_n").finite(c.f_n)?;
        let f_t = key("f_t").finite(c.f_t)?;
        let n = key("n").vector(c.n)?;
        if (n.norm() - 1.0).abs() > 1e-9 {
            return Err(key("n").error(format!("must be a unit vector, has length {}", n.norm())));
        }
        let h = SpringHistory {
            f_n,
            f_t,
            n: Vec2::new(n.x, n.y),
        };
        if c.i >= particles {
            return Err(key("i").error(format!("no particle {} ({particles} particles)", c.i)));
        }
        match (c.j, c.wall) {
            (Some(j), None) if c.i < j && j < particles => saved.pairs.push((c.i, j, h)),
            (Some(j), None) => {
                return Err(key("j").error(format!(
                    "must satisfy i < j < {particles}, got i = {}, j = {j}",
                    c.i
                )))
            }
            (None, Some(w)) if w < walls => saved.walls.push((w, c.i, h)),
            (None, Some(w)) => {
                return Err(key("wall").error(format!("no wall {w} ({walls} walls)")))
            }
            _ => return Err(key("").error("needs exactly one of `j` (a pair) and `wall`")),
        }
    }
    for list in [&mut saved.pairs, &mut saved.walls] {
        list.sort_by_key(|&(a, b, _)| (a, b));
        if let Some(w) = list
            .windows(2)
            .find(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
        {
            return Err(Key::top("contacts")
                .error(format!("contact ({}, {}) is listed twice", w[0].0, w[0].1)));
        }
    }
    Ok(Some(saved))
}
