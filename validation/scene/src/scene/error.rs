//! Why a scene file was rejected, and the small checks that name the offending key.

use std::fmt;

use dem_kernel::Vec2;

use super::pair::Pair;

/// A rejected scene file. The message names the key (`material.kn`) or the particle
/// (`particles[3].r`) concerned.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneError {
    /// Not TOML, or not the schema: syntax, unknown keys, wrong types, missing `particles`.
    /// The message is the TOML parser's, which quotes the offending line.
    Syntax(String),
    /// Well-formed but invalid values.
    Invalid {
        /// The key or entry concerned, e.g. `particles[3].r` or `walls[0]`.
        key: String,
        /// What is wrong with it.
        problem: String,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let text = match self {
            SceneError::Syntax(message) => message.clone(),
            SceneError::Invalid { key, problem } => format!("{key}: {problem}"),
        };
        for (k, line) in text.split('\n').enumerate() {
            if k > 0 {
                f.write_str("\n")?;
            }
            write_clipped(f, line)?;
        }
        Ok(())
    }
}

/// The most characters of one line of an error message: the parser quotes the offending line
/// and the checks echo the value, which once put a 50 MB line (and 309-digit numbers) on the
/// terminal.
pub const MAX_ECHOED: usize = 1000;

/// `line`, cut after [`MAX_ECHOED`] characters with a note of how much was left out.
fn write_clipped(f: &mut fmt::Formatter<'_>, line: &str) -> fmt::Result {
    match line.char_indices().nth(MAX_ECHOED) {
        None => f.write_str(line),
        Some((at, _)) => write!(f, "{}... ({} more bytes)", &line[..at], line.len() - at),
    }
}

impl std::error::Error for SceneError {}

/// A key of the scene file: `name`, `table.name` or `table[index].name`. Cheap to build; the
/// string is only formatted when an error is reported.
#[derive(Clone, Copy, Debug)]
pub(super) struct Key<'a> {
    table: &'a str,
    index: Option<usize>,
    name: &'a str,
}

impl<'a> Key<'a> {
    /// A top-level key.
    pub fn top(name: &'a str) -> Self {
        Key {
            table: "",
            index: None,
            name,
        }
    }

    /// A key of a table, `table.name`.
    pub fn of(table: &'a str, name: &'a str) -> Self {
        Key {
            table,
            index: None,
            name,
        }
    }

    /// A key of an entry of an array of tables, `table[index].name` (`table[index]` when `name`
    /// is empty).
    pub fn entry(table: &'a str, index: usize, name: &'a str) -> Self {
        Key {
            table,
            index: Some(index),
            name,
        }
    }

    /// The error `key: problem`.
    pub fn error(self, problem: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            key: self.to_string(),
            problem: problem.into(),
        }
    }

    /// `v` if it is finite.
    pub fn finite(self, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(self.error(format!("must be a finite number, got {v:?}")))
        }
    }

    /// `v` if it is finite and > 0.
    pub fn positive(self, v: f64) -> Result<f64, SceneError> {
        if self.finite(v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.error(format!("must be > 0, got {v:?}")))
        }
    }

    /// `v` if it is finite and >= 0.
    pub fn non_negative(self, v: f64) -> Result<f64, SceneError> {
        if self.finite(v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.error(format!("must be >= 0, got {v:?}")))
        }
    }

    /// The vector written as `v` if it is exactly two finite numbers (integers accepted).
    pub fn vector(self, v: &Pair) -> Result<Vec2, SceneError> {
        if let Pair::Plain([x, y]) = *v {
            // Finite by construction (`bulk`); checked again all the same.
            if x.is_finite() && y.is_finite() {
                return Ok(Vec2::new(x, y));
            }
        }
        let values = v.values();
        let written = || {
            let items: Vec<String> = values.iter().map(shown).collect();
            format!("[{}]", items.join(", "))
        };
        if values.len() != 2 {
            return Err(self.error(format!(
                "expected 2 numbers, got {}: {}",
                values.len(),
                written()
            )));
        }
        let mut xy = [0.0; 2];
        for (c, value) in xy.iter_mut().zip(values.iter()) {
            *c = number(value).ok_or_else(|| {
                self.error(format!(
                    "expected 2 numbers, got {} ({} is a {})",
                    written(),
                    shown(value),
                    value.type_str()
                ))
            })?;
        }
        if xy.iter().all(|c| c.is_finite()) {
            Ok(Vec2::new(xy[0], xy[1]))
        } else {
            Err(self.error(format!("must be finite, got {}", written())))
        }
    }
}

/// The 1-based line and column (in characters) of byte `offset` of `bytes`; the bytes before
/// `offset` on its line are read as UTF-8, an invalid byte counting as one column.
pub(super) fn line_column(bytes: &[u8], offset: usize) -> (usize, usize) {
    let before = &bytes[..offset.min(bytes.len())];
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |p| p + 1);
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let column = 1 + String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count();
    (line, column)
}

/// `value` as written in TOML, floats in Rust's shortest round-trip form (`1e308`).
fn shown(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) if x.is_nan() => "nan".to_string(),
        toml::Value::Float(x) if x.is_infinite() => {
            format!("{}inf", if *x < 0.0 { "-" } else { "" })
        }
        toml::Value::Float(x) => format!("{x:?}"),
        other => other.to_string(),
    }
}

/// A TOML number as f64 (an integer converted), `None` for any other value.
fn number(value: &toml::Value) -> Option<f64> {
    match value {
        toml::Value::Float(x) => Some(*x),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl fmt::Display for Key<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sep = if self.table.is_empty() || self.name.is_empty() {
            ""
        } else {
            "."
        };
        write!(f, "{}", self.table)?;
        if let Some(i) = self.index {
            write!(f, "[{i}]")?;
        }
        write!(f, "{sep}{}", self.name)
    }
}
