//! Tables chosen by their `kind = "…"` key, read so that an error names the key it is about.
//!
//! serde's `#[serde(tag = "kind")]` buffers a table before it knows the variant, and an error in
//! the buffered table (`seed = 1.5`, a wrong-length `kp`) loses the key's name: the message can
//! only point at the table's header. Here the table is read as a TOML table, its `kind` taken
//! out, and the rest read as the externally tagged `{kind = {…}}` through toml's own value
//! deserializer, whose errors name the key (`in `seed``). [`crate::error::located`] then points the
//! message at the key's line. The enums keep serde's default (external) tagging and name these
//! functions in `#[serde(deserialize_with = …)]`.

use serde::de::{DeserializeOwned, Error};
use serde::{Deserialize, Deserializer};

/// One `kind`-tagged table.
pub fn one<'de, D: Deserializer<'de>, T: DeserializeOwned>(d: D) -> Result<T, D::Error> {
    from_table(toml::Table::deserialize(d)?)
}

/// An optional `kind`-tagged table.
pub fn optional<'de, D: Deserializer<'de>, T: DeserializeOwned>(
    d: D,
) -> Result<Option<T>, D::Error> {
    Option::<toml::Table>::deserialize(d)?
        .map(from_table)
        .transpose()
}

/// An array of `kind`-tagged tables (`[[edge.burrs]]`); an error names the entry's index.
pub fn many<'de, D: Deserializer<'de>, T: DeserializeOwned>(d: D) -> Result<Vec<T>, D::Error> {
    Vec::<toml::Table>::deserialize(d)?
        .into_iter()
        .enumerate()
        .map(|(i, t)| from_table(t).map_err(|e: D::Error| D::Error::custom(format!("[{i}]: {e}"))))
        .collect()
}

fn from_table<T: DeserializeOwned, E: Error>(mut table: toml::Table) -> Result<T, E> {
    let kind = match table.remove("kind") {
        Some(toml::Value::String(kind)) => kind,
        Some(other) => {
            return Err(E::custom(format!(
                "`kind` must be a string, not {}\nin `kind`",
                match other.type_str() {
                    t @ ("integer" | "array") => format!("an {t}"),
                    t => format!("a {t}"),
                }
            )))
        }
        None => return Err(E::missing_field("kind")),
    };
    let mut outer = toml::Table::new();
    outer.insert(kind, toml::Value::Table(table));
    // toml's message names the key (`message\nin `key``); error::located reads it.
    T::deserialize(toml::Value::Table(outer)).map_err(|e| E::custom(e.to_string().trim_end()))
}
