//! The schema's JSON format (see `data/schema/README.md`), as serde reads it: the one
//! reading of the format, used for user files at run time and for the shipped file at build
//! time (`build.rs` includes this file and writes the shipped types as static tables).
//! serde and serde_json only.

use std::collections::BTreeMap;

use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FileJson {
    pub format: u32,
    #[serde(default)]
    pub source: Option<String>,
    pub types: serde_json::Map<String, serde_json::Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TypeJson {
    /// `Some(Null)` for `"parent": null` (the root), `None` when the key is absent.
    #[serde(default, deserialize_with = "present")]
    pub parent: Option<serde_json::Value>,
    #[serde(default, rename = "abstract")]
    pub is_abstract: Option<bool>,
    #[serde(default)]
    pub plugin: Option<String>,
    #[serde(default)]
    pub attributes: Option<Vec<AttrJson>>,
}

fn present<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<Option<serde_json::Value>, D::Error> {
    serde_json::Value::deserialize(d).map(Some)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct AttrJson {
    pub long: String,
    pub short: String,
    #[serde(rename = "type")]
    pub type_name: String,
    #[serde(default)]
    pub unit: Option<String>,
    #[serde(default)]
    pub multi: Option<bool>,
    #[serde(default)]
    pub parent: Option<String>,
    #[serde(default)]
    pub children: Option<Vec<String>>,
    #[serde(default)]
    pub default: Option<serde_json::Value>,
    #[serde(default, rename = "enum")]
    pub enum_names: Option<BTreeMap<String, String>>,
    #[serde(default)]
    pub keyable: Option<bool>,
    #[serde(default)]
    pub storable: Option<bool>,
    #[serde(default)]
    pub readable: Option<bool>,
    #[serde(default)]
    pub writable: Option<bool>,
    #[serde(default)]
    pub used_as_color: Option<bool>,
    #[serde(default)]
    pub used_as_filename: Option<bool>,
}

/// A default as the file writes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RawDefault<'a> {
    /// Absent or `null`.
    None,
    Bool(bool),
    /// A number: its integer value when it has one (serde_json's `as_i64`), and its double.
    Number {
        int: Option<i64>,
        float: f64,
    },
    Str(&'a str),
}

impl AttrJson {
    /// The default as written, or the JSON value that is not a possible default.
    pub fn raw_default(&self) -> Result<RawDefault<'_>, &serde_json::Value> {
        Ok(match &self.default {
            None | Some(serde_json::Value::Null) => RawDefault::None,
            Some(serde_json::Value::Bool(b)) => RawDefault::Bool(*b),
            Some(serde_json::Value::Number(n)) => RawDefault::Number {
                int: n.as_i64(),
                float: n.as_f64().unwrap_or(0.0),
            },
            Some(serde_json::Value::String(s)) => RawDefault::Str(s),
            Some(other) => return Err(other),
        })
    }

    /// The enum entries as written (index text, label), in the map's order.
    pub fn enum_pairs(&self) -> Vec<(&str, &str)> {
        self.enum_names
            .iter()
            .flatten()
            .map(|(i, l)| (i.as_str(), l.as_str()))
            .collect()
    }
}
