//! A known key in the wrong table (`dt` at the top level or in `[material]`): the parser's
//! "unknown field `dt`, expected one of ..." lists the wrong table's keys, so the error is
//! replaced by one that says where the key belongs.
//!
//! The key lists are the serde structures' own field names ([`fields_of`]), so they cannot
//! drift from what the parser accepts.

use serde::de::{self, Deserialize, Deserializer, Visitor};

use super::error::{line_column, SceneError};
use super::file::{ContactFile, MaterialFile, ParticleFile, SceneFile, WallFile};
use super::settle_table::{BodyForceFile, SettleFile};
use super::slope_table::SlopeTable;
use super::time::TimeFile;

/// A table of the scene file and the keys it accepts.
pub(super) struct Place {
    /// The table's name (`""` for the top level).
    pub name: &'static str,
    /// Whether it is an array of tables (`[[walls]]`).
    pub array: bool,
    /// Its keys.
    pub keys: &'static [&'static str],
}

impl Place {
    /// Where the table is, as a phrase: `at the top level`, `in [time]`, `in [[walls]]`.
    pub fn location(&self) -> String {
        match (self.name, self.array) {
            ("", _) => "at the top level".to_string(),
            (name, false) => format!("in [{name}]"),
            (name, true) => format!("in [[{name}]]"),
        }
    }
}

/// Every table of the scene file, in the order of docs/files.md ("Scene files").
pub(super) fn places() -> [Place; 9] {
    let place = |name, array, keys| Place { name, array, keys };
    [
        place("", false, fields_of::<SceneFile>()),
        place("material", false, fields_of::<MaterialFile>()),
        place("time", false, fields_of::<TimeFile>()),
        place("walls", true, fields_of::<WallFile>()),
        place("particles", true, fields_of::<ParticleFile>()),
        place("contacts", true, fields_of::<ContactFile>()),
        place("slope", false, fields_of::<SlopeTable>()),
        place("settle", false, fields_of::<SettleFile>()),
        place("body_force", false, fields_of::<BodyForceFile>()),
    ]
}

/// The better error for a parser `error` on `text` that is an unknown field known in another
/// table; `None` for any other error (the parser's message stands).
pub(super) fn misplaced_key(text: &str, error: &toml::de::Error) -> Option<SceneError> {
    let message = error.message();
    let name = message.strip_prefix("unknown field `")?.split('`').next()?;
    let places = places();
    let homes: Vec<&Place> = places.iter().filter(|p| p.keys.contains(&name)).collect();
    if homes.is_empty() {
        return None;
    }
    let table: toml::Table = text.parse().ok()?;
    let (found, key) = places
        .iter()
        .filter(|p| !p.keys.contains(&name))
        .find_map(|p| placed_in(&table, p, name).map(|key| (p, key)))?;
    let at = error.span().map_or(String::new(), |span| {
        let (line, column) = line_column(text.as_bytes(), span.start);
        format!(" (line {line}, column {column})")
    });
    let hint = if homes.iter().any(|p| p.name.is_empty()) {
        "; top-level keys go before the first table header"
    } else {
        ""
    };
    let homes: Vec<String> = homes.iter().map(|p| p.location()).collect();
    Some(SceneError::Invalid {
        key,
        problem: format!(
            "`{name}` belongs {}, not {}{at}{hint}",
            homes.join(" or "),
            found.location()
        ),
    })
}

/// The key path (`material.dt`, `walls[1].r`) of `name` where `place` holds it in `table`.
fn placed_in(table: &toml::Table, place: &Place, name: &str) -> Option<String> {
    if place.name.is_empty() {
        return table.contains_key(name).then(|| name.to_string());
    }
    match table.get(place.name)? {
        toml::Value::Table(t) if !place.array => t
            .contains_key(name)
            .then(|| format!("{}.{name}", place.name)),
        toml::Value::Array(entries) if place.array => {
            entries.iter().enumerate().find_map(|(k, e)| {
                e.as_table()?
                    .contains_key(name)
                    .then(|| format!("{}[{k}].{name}", place.name))
            })
        }
        _ => None,
    }
}

/// The field names a derived `Deserialize` struct accepts: the list its `deserialize` hands to
/// [`Deserializer::deserialize_struct`], caught by a deserializer that reads nothing.
pub(super) fn fields_of<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    let mut fields: &'static [&'static str] = &[];
    let _ = T::deserialize(FieldNames(&mut fields));
    fields
}

/// The deserializer of [`fields_of`]: records the struct's field list and fails.
struct FieldNames<'a>(&'a mut &'static [&'static str]);

impl<'de> Deserializer<'de> for FieldNames<'_> {
    type Error = de::value::Error;

    fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Self::Error> {
        Err(de::Error::custom("not a struct"))
    }

    fn deserialize_struct<V: Visitor<'de>>(
        self,
        _name: &'static str,
        fields: &'static [&'static str],
        _visitor: V,
    ) -> Result<V::Value, Self::Error> {
        *self.0 = fields;
        Err(de::Error::custom("field names read"))
    }

    serde::forward_to_deserialize_any! {
        bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string bytes byte_buf
        option unit unit_struct newtype_struct seq tuple tuple_struct map enum identifier
        ignored_any
    }
}
