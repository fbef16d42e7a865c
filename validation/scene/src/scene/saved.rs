//! `format_version` and `[[contacts]]`: the saved contact history that makes a packing file a
//! scene which resumes exactly (docs/files.md, "Packing files").
//!
//! A file with `format_version = 2` is a saved state: its particle velocities are the
//! half-step values `V^{-dT/2}` of the next step, and its contacts are the spring history of
//! the last step taken (thesis sign: force on `i`, compression `f_n < 0`), loaded with
//! [`dem_kernel::Simulation::load_history`] instead of being restarted from the overlaps.

use dem_kernel::contact::SpringHistory;
use dem_kernel::memory::drain_from_end;
use dem_kernel::{SavedContacts, Vec2};

use super::error::{Key, SceneError};
use super::file::{ContactFile, SceneFile};

/// The packing-file format version this build reads and writes. Version 2 added the
/// required `particle_count` and `contact_count`; version 1 files (without them) are refused.
pub const FORMAT_VERSION: i64 = 2;

/// Whether `file` is a saved state: `format_version` is [`FORMAT_VERSION`] and its counts match
/// the entries the file holds (checked before anything else, so a file cut short is reported
/// as such). A plain scene (no version) may not carry contacts or counts.
pub(super) fn is_saved_state(file: &SceneFile) -> Result<bool, SceneError> {
    let version = match file.format_version {
        None => return plain_scene(file).map(|()| false),
        Some(v) => v,
    };
    let key = Key::top("format_version");
    if version < FORMAT_VERSION && version > 0 {
        return Err(key.error(format!(
            "{version} is an older packing format without particle_count and contact_count, \
             so a file cut short cannot be told from a whole one; regenerate the file (`dem \
             slopes --packings-only` for packings/), or add both counts and set \
             format_version = {FORMAT_VERSION}"
        )));
    }
    if version != FORMAT_VERSION {
        return Err(key.error(format!(
            "this build reads format_version = {FORMAT_VERSION}, got {version}"
        )));
    }
    count(
        "particle_count",
        file.particle_count,
        file.particles.len(),
        "particles",
    )?;
    count(
        "contact_count",
        file.contact_count,
        file.contacts.len(),
        "contacts",
    )?;
    listed_tables(file)?;
    Ok(true)
}

/// The single tables a saved state holds after its entries (`[slope]`, `[settle]`,
/// `[body_force]`), each once.
const TABLES: [&str; 3] = ["slope", "settle", "body_force"];

/// `tables`, where given, against the single tables the file holds: a table it lists but the
/// file lacks was cut off (the counts cover only the entries before it), and one it holds but
/// does not list was added by hand. Files without the key (packings, older scene files) are
/// not checked.
fn listed_tables(file: &SceneFile) -> Result<(), SceneError> {
    let Some(listed) = &file.tables else {
        return Ok(());
    };
    let key = Key::top("tables");
    if let Some(unknown) = listed.iter().find(|t| !TABLES.contains(&t.as_str())) {
        return Err(key.error(format!(
            "{unknown:?} is not a table of a scene file (one of {TABLES:?})"
        )));
    }
    let held = [
        file.slope.is_some(),
        file.settle.is_some(),
        file.body_force.is_some(),
    ];
    for (name, held) in TABLES.iter().zip(held) {
        match (listed.iter().any(|t| t == name), held) {
            (true, false) => {
                return Err(key.error(format!(
                    "the file says it holds a [{name}] table but has none: it was cut short \
                     or edited; regenerate it"
                )))
            }
            (false, true) => {
                return Err(key.error(format!(
                    "the file holds a [{name}] table it does not list; add \"{name}\" to \
                     tables if the edit was deliberate"
                )))
            }
            _ => {}
        }
    }
    Ok(())
}

/// A file without `format_version`: no saved-state key may be given.
fn plain_scene(file: &SceneFile) -> Result<(), SceneError> {
    let given = [
        ("contacts", !file.contacts.is_empty()),
        ("particle_count", file.particle_count.is_some()),
        ("contact_count", file.contact_count.is_some()),
        ("tables", file.tables.is_some()),
    ];
    match given.iter().find(|(_, given)| *given) {
        None => Ok(()),
        Some((name, _)) => Err(Key::top(name).error(format!(
            "belongs to a saved state, which needs format_version = {FORMAT_VERSION} at the \
             top of the file"
        ))),
    }
}

/// `given` (the `name` key) against the `actual` number of `[[table]]` entries.
fn count(name: &str, given: Option<i64>, actual: usize, table: &str) -> Result<(), SceneError> {
    let key = Key::top(name);
    match given {
        None => Err(key.error(format!(
            "is required with format_version = {FORMAT_VERSION}: the number of [[{table}]] \
             entries, so that a file cut short is refused"
        ))),
        Some(n) if usize::try_from(n) == Ok(actual) => Ok(()),
        Some(n) => Err(key.error(format!(
            "the file says {n} [[{table}]] entries but holds {actual}: it was cut short or \
             edited; regenerate it, or correct the count if the edit was deliberate"
        ))),
    }
}

/// The saved contacts of a saved state (see [`is_saved_state`]), validated against the
/// particle and wall counts; the first bad entry in file order is the one named. `contacts`
/// is taken from its end and gives its memory back as it empties (shrunk every eighth), so
/// the entries as written and the validated history are not held whole at once (about 240 and
/// 120 bytes per disk of a dense packing).
pub(super) fn saved_history(
    contacts: &mut Vec<ContactFile>,
    particles: usize,
    walls: usize,
) -> Result<SavedContacts, SceneError> {
    let mut saved = SavedContacts::default();
    let drained = drain_from_end(contacts, |k, c| {
        match saved_contact(k, &c, particles, walls)? {
            Saved::Pair(i, j, h) => saved.pairs.push((i, j, h)),
            Saved::Wall(w, i, h) => saved.walls.push((w, i, h)),
        }
        Ok(())
    });
    if let Err(e) = drained {
        // An earlier entry's error comes first (those are still in `contacts`).
        return Err((contacts.iter().enumerate())
            .find_map(|(k, c)| saved_contact(k, c, particles, walls).err())
            .unwrap_or(e));
    }
    saved.pairs.reverse();
    saved.walls.reverse();
    for list in [&mut saved.pairs, &mut saved.walls] {
        // In place (the keys are unique once the check below passes, so the order is the
        // stable sort's): a stable sort's buffer of half the list was part of the peak memory
        // of reading a large packing file.
        list.sort_unstable_by_key(|&(a, b, _)| (a, b));
        if let Some(w) = list
            .windows(2)
            .find(|w| (w[0].0, w[0].1) == (w[1].0, w[1].1))
        {
            return Err(Key::top("contacts")
                .error(format!("contact ({}, {}) is listed twice", w[0].0, w[0].1)));
        }
    }
    Ok(saved)
}

/// One validated saved contact: a pair `(i, j, history)` or a wall contact `(wall, i, history)`.
enum Saved {
    Pair(usize, usize, SpringHistory),
    Wall(usize, usize, SpringHistory),
}

/// Entry `k` of `[[contacts]]`, validated against the particle and wall counts.
fn saved_contact(
    k: usize,
    c: &ContactFile,
    particles: usize,
    walls: usize,
) -> Result<Saved, SceneError> {
    let key = |name| Key::entry("contacts", k, name);
    let f_n = key("f_n").finite(c.f_n)?;
    let f_t = key("f_t").finite(c.f_t)?;
    let n = key("n").vector(&c.n)?;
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
    match (c.j.get(), c.wall.get()) {
        (Some(j), None) if c.i < j && j < particles => Ok(Saved::Pair(c.i, j, h)),
        (Some(j), None) => Err(key("j").error(format!(
            "must satisfy i < j < {particles}, got i = {}, j = {j}",
            c.i
        ))),
        (None, Some(w)) if w < walls => Ok(Saved::Wall(w, c.i, h)),
        (None, Some(w)) => Err(key("wall").error(format!("no wall {w} ({walls} walls)"))),
        _ => Err(key("").error("needs exactly one of `j` (a pair) and `wall`")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::pair::Pair;

    fn pair(i: usize, j: usize) -> ContactFile {
        ContactFile {
            i,
            j: Some(j).into(),
            wall: None.into(),
            f_n: -1.0,
            f_t: 0.0,
            n: Pair::Plain([1.0, 0.0]),
        }
    }

    /// An entry as read is 64 bytes (a 10^6-disk packing file holds 2.4 million while it is
    /// read), and its optional indices read as the `Option`s they stand for.
    #[test]
    fn an_entry_is_compact_and_its_indices_read_as_options() {
        assert!(std::mem::size_of::<ContactFile>() <= 64);
        let c: ContactFile =
            toml::from_str("i = 3\nwall = 1\nf_n = 0.0\nf_t = 0.0\nn = [1, 0]").expect("an entry");
        assert_eq!((c.i, c.j.get(), c.wall.get()), (3, None, Some(1)));
        assert_eq!(format!("{:?}", c.j), "None");
        assert_eq!(format!("{:?}", c.wall), "Some(1)");
    }

    /// Read from the end, the history comes out in file order, every entry taken; of two bad
    /// entries the first in file order is named, and so is a lone bad one.
    #[test]
    fn the_history_keeps_file_order_and_names_the_first_bad_entry() {
        let mut good: Vec<ContactFile> = (0..5).map(|k| pair(k, k + 1)).collect();
        let saved = saved_history(&mut good, 6, 0).unwrap();
        assert!(good.is_empty());
        let keys: Vec<_> = saved.pairs.iter().map(|&(i, j, _)| (i, j)).collect();
        assert_eq!(keys, (0..5).map(|k| (k, k + 1)).collect::<Vec<_>>());

        let named = |mut contacts: Vec<ContactFile>| {
            saved_history(&mut contacts, 6, 0).unwrap_err().to_string()
        };
        let mut two_bad: Vec<ContactFile> = (0..5).map(|k| pair(k, k + 1)).collect();
        two_bad[1].i = 9;
        two_bad[3].j = Some(0).into();
        let first = named(two_bad);
        assert!(first.contains("contacts[1].i"), "{first}");
        let mut one_bad: Vec<ContactFile> = (0..5).map(|k| pair(k, k + 1)).collect();
        one_bad[3].j = Some(0).into();
        let only = named(one_bad);
        assert!(only.contains("contacts[3].j"), "{only}");
    }
}
