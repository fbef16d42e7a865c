//! Why a scene file was rejected, and the small checks that name the offending key.

use std::fmt;

use dem_kernel::Vec2;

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
        match self {
            SceneError::Syntax(message) => write!(f, "{message}"),
            SceneError::Invalid { key, problem } => write!(f, "{key}: {problem}"),
        }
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
            Err(self.error(format!("must be a finite number, got {v}")))
        }
    }

    /// `v` if it is finite and > 0.
    pub fn positive(self, v: f64) -> Result<f64, SceneError> {
        if self.finite(v)? > 0.0 {
            Ok(v)
        } else {
            Err(self.error(format!("must be > 0, got {v}")))
        }
    }

    /// `v` if it is finite and >= 0.
    pub fn non_negative(self, v: f64) -> Result<f64, SceneError> {
        if self.finite(v)? >= 0.0 {
            Ok(v)
        } else {
            Err(self.error(format!("must be >= 0, got {v}")))
        }
    }

    /// `v` as a vector if both components are finite.
    pub fn vector(self, v: [f64; 2]) -> Result<Vec2, SceneError> {
        if v.iter().all(|c| c.is_finite()) {
            Ok(Vec2::new(v[0], v[1]))
        } else {
            Err(self.error(format!("must be finite, got [{}, {}]", v[0], v[1])))
        }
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
