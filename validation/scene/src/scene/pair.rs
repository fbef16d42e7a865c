//! A 2-vector of a scene file as written (`gravity`, a wall's `point` and `normal`, a
//! contact's `n`), kept unchecked until the validator reads it.

use serde::{Deserialize, Deserializer};

/// A 2-vector as written, unchecked, so that the validator ([`super::error::Key::vector`])
/// can name the key when the length or an element is wrong. (Serde's `[f64; 2]` reads the
/// first two elements and silently drops the rest.) Its `Debug` shows the TOML values, the
/// same for either form.
pub(super) enum Pair {
    /// Two finite numbers written as plain decimal floats, as the packing-file reader takes
    /// them ([`super::bulk`]; any other form goes to the TOML parser). 16 bytes in place of two
    /// TOML values on the heap (about 100 bytes more per contact of a packing).
    Plain([f64; 2]),
    /// The TOML array's values.
    Values(Vec<toml::Value>),
}

impl Pair {
    /// The values as TOML values (a [`Pair::Plain`]'s as the TOML parser reads them).
    pub fn values(&self) -> std::borrow::Cow<'_, [toml::Value]> {
        match self {
            Pair::Plain(xy) => {
                std::borrow::Cow::Owned(xy.iter().map(|&x| toml::Value::Float(x)).collect())
            }
            Pair::Values(values) => std::borrow::Cow::Borrowed(values),
        }
    }
}

impl std::fmt::Debug for Pair {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_tuple("Pair").field(&self.values()).finish()
    }
}

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        Vec::deserialize(deserializer).map(Pair::Values)
    }
}
