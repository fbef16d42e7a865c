//! Packing files: a saved [`PackingState`] as a scene file (TOML) with `format_version = 2`,
//! the counts `particle_count` and `contact_count` (a file cut short is refused) and a
//! `[[contacts]]` table, so `dem run packing.toml` and [`from_toml`] both resume it exactly.
//! Every key is documented in docs/files.md ("Packing files").
//!
//! Numbers are written with Rust's shortest round-trip formatting, so reading a file back
//! gives the same bits; masses and moments of inertia are recomputed from radius, density and
//! mass model by the same expressions, hence also bit-identical. Wall normals are written as
//! stored (unit length); the reader normalises them again, which is exact for the axis-aligned
//! walls of the settling box.

use std::fmt::Write;

use dem_kernel::contact::SpringHistory;
use dem_kernel::{MassModel, Material, Named, NormalLaw, SchemeOptions, Vec2, Wall};

use super::state::PackingState;
use crate::scene::{Scene, SceneError, FORMAT_VERSION};

/// A number in shortest round-trip form (valid TOML: `0.1`, `1e-7`, `-0.0`).
pub fn num(x: f64) -> String {
    format!("{x:?}")
}

fn pair(v: Vec2) -> String {
    format!("[{}, {}]", num(v.x), num(v.y))
}

/// Whole multiple of `dt` near `target` (the run length and output interval of the file as a
/// scene; the scene reader needs whole numbers of steps).
fn whole(target: f64, dt: f64) -> f64 {
    dem_kernel::interval_steps(target, dt) as f64 * dt
}

/// What a scene file written from a packing state says beyond the state itself: the run of its
/// `[time]` table and its scheme, the sliding split, and tables appended after the contacts.
#[derive(Clone, Copy, Debug)]
pub struct SceneExtras<'a> {
    /// `time.t_end`, s (a whole number of the state's dt).
    pub t_end: f64,
    /// `time.output_every`, s (a whole number of the state's dt).
    pub output_every: f64,
    /// `time.scheme`, written when given.
    pub scheme: Option<&'a str>,
    /// The scheme options as `[time]` keys ([`option_keys`]), written when given.
    pub options: Option<SchemeOptions>,
    /// `material.sliding`, written when given.
    pub sliding: Option<&'a str>,
    /// Text appended after the last contact (e.g. a `[slope]` table).
    pub tail: &'a str,
}

impl SceneExtras<'_> {
    /// A packing file's: 1 s run, output every 0.01 s (both rounded to whole steps), the
    /// scene defaults otherwise, nothing appended.
    pub fn packing(dt: f64) -> Self {
        SceneExtras {
            t_end: whole(1.0, dt),
            output_every: whole(0.01, dt),
            scheme: None,
            options: None,
            sliding: None,
            tail: "",
        }
    }
}

/// The `[time]` lines that give a scene the scheme options `o`: each of `start`,
/// `tangential_history`, `onset` and `damping` that differs from the thesis's reading, by its
/// name (none for the thesis's scheme).
pub fn option_keys(o: SchemeOptions) -> String {
    let t = SchemeOptions::thesis();
    let mut s = String::new();
    let mut key = |name: &str, differs: bool, value: &str| {
        if differs {
            let _ = writeln!(s, "{name} = \"{value}\"");
        }
    };
    key("start", o.start != t.start, o.start.name());
    key(
        "tangential_history",
        o.history != t.history,
        o.history.name(),
    );
    key("onset", o.onset != t.onset, o.onset.name());
    key("damping", o.damping != t.damping, o.damping.name());
    s
}

/// The `[material]` table of `m` (every key, numbers in shortest round-trip form, so the
/// scene's material is `m` to the bit; `normal_law` when not the default), with `sliding` when
/// given.
pub fn material_table(m: &Material, sliding: Option<&str>) -> String {
    let mut s = String::from("[material]\n");
    for (k, v) in [
        ("density", m.density),
        ("kn", m.kn),
        ("kt", m.kt),
        ("friction_angle_deg", m.friction_angle_deg),
        ("cohesion", m.cohesion),
        ("beta", m.beta),
        ("alpha", m.alpha),
    ] {
        let _ = writeln!(s, "{k} = {}", num(v));
    }
    match m.mass_model {
        MassModel::Sphere => {
            let _ = writeln!(s, "mass_model = \"sphere\"");
        }
        MassModel::Disk { thickness } => {
            let _ = writeln!(s, "mass_model = \"disk\"\nthickness = {}", num(thickness));
        }
    }
    if m.normal_law != NormalLaw::default() {
        let _ = writeln!(s, "normal_law = \"{}\"", m.normal_law.name());
    }
    if let Some(sliding) = sliding {
        let _ = writeln!(s, "sliding = \"{sliding}\"");
    }
    s
}

/// A plain scene (no `format_version`: it starts at t = 0, its contacts from their overlaps)
/// of disks `(centre, radius)` at rest between `walls`, with `material` and `gravity`
/// written to the bit ([`material_table`]), `time` the lines of its `[time]` table and
/// `tables` further tables (e.g. `[settle]`), after `comment` lines.
pub fn scene_at_rest(
    disks: &[(Vec2, f64)],
    walls: &[Wall],
    (material, gravity): (&Material, Vec2),
    (time, tables): (&str, &str),
    comment: &str,
) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let _ = writeln!(s, "gravity = {}\n", pair(gravity));
    s.push_str(&material_table(material, None));
    let _ = writeln!(s, "\n[time]\n{time}");
    s.push_str(tables);
    for w in walls {
        let _ = writeln!(
            s,
            "\n[[walls]]\npoint = {}\nnormal = {}",
            pair(w.point),
            pair(w.normal)
        );
    }
    for (c, r) in disks {
        let _ = writeln!(
            s,
            "\n[[particles]]\nx = {}\ny = {}\nr = {}",
            num(c.x),
            num(c.y),
            num(*r)
        );
    }
    s
}

/// Writes the packing file. `comment` lines (what the packing is, how it was made) go at the
/// top as TOML comments.
pub fn to_toml(state: &PackingState, comment: &str) -> String {
    to_toml_with(state, comment, &SceneExtras::packing(state.dt))
}

/// The names of the single tables (`[slope]`) that `tail` opens, in order: what the header's
/// `tables` lists, so that a file cut before them is refused like one cut in its entries.
fn tail_tables(tail: &str) -> Vec<&str> {
    tail.lines()
        .filter_map(|l| l.trim().strip_prefix('[')?.strip_suffix(']'))
        .filter(|name| !name.starts_with('['))
        .collect()
}

/// Writes the state as a scene file with the given extras ([`to_toml`] for a packing file).
pub fn to_toml_with(state: &PackingState, comment: &str, extras: &SceneExtras) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let m = &state.material;
    let _ = writeln!(s, "format_version = {FORMAT_VERSION}");
    let _ = writeln!(s, "particle_count = {}", state.particles.len());
    let contacts = state.contacts.len();
    let _ = writeln!(s, "contact_count = {contacts}");
    let tables = tail_tables(extras.tail);
    if !tables.is_empty() {
        let names: Vec<String> = tables.iter().map(|t| format!("\"{t}\"")).collect();
        let _ = writeln!(s, "tables = [{}]", names.join(", "));
    }
    let _ = writeln!(s, "gravity = {}\n", pair(state.gravity));
    s.push_str(&material_table(m, extras.sliding));
    let _ = writeln!(
        s,
        "\n[time]\ndt = {}\nt_end = {}\noutput_every = {}",
        num(state.dt),
        num(extras.t_end),
        num(extras.output_every)
    );
    if let Some(scheme) = extras.scheme {
        let _ = writeln!(s, "scheme = \"{scheme}\"");
    }
    if let Some(options) = extras.options {
        s.push_str(&option_keys(options));
    }
    for w in &state.walls {
        let _ = writeln!(
            s,
            "\n[[walls]]\npoint = {}\nnormal = {}",
            pair(w.point),
            pair(w.normal)
        );
    }
    let p = &state.particles;
    for i in 0..p.len() {
        let _ = writeln!(
            s,
            "\n[[particles]]\nx = {}\ny = {}\nr = {}\nvx = {}\nvy = {}\nomega = {}\ntheta = {}",
            num(p.pos[i].x),
            num(p.pos[i].y),
            num(p.radius[i]),
            num(p.vel[i].x),
            num(p.vel[i].y),
            num(p.omega[i]),
            num(p.theta[i])
        );
    }
    let contact = |s: &mut String, first: &str, h: &SpringHistory| {
        let _ = writeln!(
            s,
            "\n[[contacts]]\n{first}\nf_n = {}\nf_t = {}\nn = {}",
            num(h.f_n),
            num(h.f_t),
            pair(h.n)
        );
    };
    for (i, j, h) in &state.contacts.pairs {
        contact(&mut s, &format!("i = {i}\nj = {j}"), h);
    }
    for (w, i, h) in &state.contacts.walls {
        contact(&mut s, &format!("i = {i}\nwall = {w}"), h);
    }
    s.push_str(extras.tail);
    s
}

/// Reads a packing file back (validated as a scene). A scene without `format_version` is not
/// a packing file and is rejected.
pub fn from_toml(text: &str) -> Result<PackingState, SceneError> {
    let scene = Scene::from_toml_str(text)?;
    saved_state(&scene).ok_or_else(|| SceneError::Invalid {
        key: "format_version".into(),
        problem: format!("missing: a packing file starts with format_version = {FORMAT_VERSION}"),
    })
}

/// The saved state of a scene read from a packing file (`None` for a plain scene).
pub fn saved_state(scene: &Scene) -> Option<PackingState> {
    let saved = scene.saved_history()?;
    let setup = scene.setup();
    Some(PackingState {
        particles: setup.particles.clone(),
        walls: setup.walls.clone(),
        material: setup.material,
        gravity: setup.gravity,
        dt: setup.dt,
        contacts: saved.clone(),
    })
}
