//! The registry of path-bearing attributes per node type, as data
//! (`crates/mayaio/data/path_attributes.toml`, extensible by user files in the same format).

use std::collections::HashMap;

use crate::{Error, Result};

const BUILTIN: &str = include_str!("../../../data/path_attributes.toml");

/// An attribute by both of its names.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct AttrName {
    pub long: String,
    pub short: String,
}

impl AttrName {
    fn parse(text: &str) -> AttrName {
        match text.split_once(':') {
            Some((l, s)) => AttrName {
                long: l.trim().to_string(),
                short: s.trim().to_string(),
            },
            None => AttrName {
                long: text.trim().to_string(),
                short: text.trim().to_string(),
            },
        }
    }

    /// True when `name` (as a setAttr writes it) is this attribute.
    pub fn is(&self, name: &[u8]) -> bool {
        name == self.long.as_bytes() || name == self.short.as_bytes()
    }
}

/// `<dir>/<name><extension>` files (cacheFile).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Join {
    pub dir: AttrName,
    pub name: AttrName,
    pub extension: String,
}

/// What the registry says about one node type.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct TypeEntry {
    pub node_type: String,
    pub kind: String,
    pub attributes: Vec<AttrName>,
    pub frames: Option<AttrName>,
    pub tiling: Option<AttrName>,
    pub sidecars: bool,
    pub directory: bool,
    pub join: Option<Join>,
    pub source: Option<String>,
    /// The type's 4-byte ids in Maya binary files (`RTFT` for file), for `.mb` nodes whose
    /// id the binary layer's type table does not name.
    pub type_ids: Vec<String>,
    /// Long names of attributes whose short name no source confirms (the entry's short
    /// spelling is a guess; `source` says why).
    pub short_unconfirmed: Vec<String>,
}

impl TypeEntry {
    /// The path attribute a setAttr name is, if any.
    pub fn attribute(&self, name: &[u8]) -> Option<&AttrName> {
        self.attributes.iter().find(|a| a.is(name))
    }
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct FileEntry {
    kind: String,
    #[serde(default)]
    attributes: Vec<String>,
    frames: Option<String>,
    tiling: Option<String>,
    #[serde(default)]
    sidecars: bool,
    #[serde(default)]
    directory: bool,
    join: Option<Vec<String>>,
    source: Option<String>,
    #[serde(default)]
    type_ids: Vec<String>,
    #[serde(default)]
    short_unconfirmed: Vec<String>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RegistryFile {
    #[serde(default)]
    types: std::collections::BTreeMap<String, FileEntry>,
}

/// Node types and their path attributes.
#[derive(Debug, Clone, Default)]
pub struct Registry {
    entries: Vec<TypeEntry>,
    by_type: HashMap<String, usize>,
}

impl Registry {
    /// The registry shipped with the library.
    pub fn builtin() -> Registry {
        let mut r = Registry::default();
        // The shipped file is tested; an error here is a build defect, reported as empty.
        if let Err(e) = r.add_toml(BUILTIN, "path_attributes.toml") {
            debug_assert!(false, "{e}");
        }
        r
    }

    /// Adds (or replaces) the types of a registry file's text.
    pub fn add_toml(&mut self, text: &str, name: &str) -> Result<()> {
        let file: RegistryFile = toml::from_str(text)
            .map_err(|e| Error::Invalid(format!("{name}: not a path-attribute registry: {e}")))?;
        for (node_type, e) in file.types {
            let join = match e.join {
                None => None,
                Some(parts) => match parts.as_slice() {
                    [dir, n, ext] => Some(Join {
                        dir: AttrName::parse(dir),
                        name: AttrName::parse(n),
                        extension: ext.clone(),
                    }),
                    _ => {
                        return Err(Error::Invalid(format!(
                            "{name}: types.{node_type}.join is [dir attribute, name attribute, extension]"
                        )))
                    }
                },
            };
            let mut attributes: Vec<AttrName> =
                e.attributes.iter().map(|a| AttrName::parse(a)).collect();
            if let Some(j) = &join {
                // The directory attribute is a path; the name attribute is read, not mapped.
                if !attributes.iter().any(|a| a.long == j.dir.long) {
                    attributes.push(j.dir.clone());
                }
            }
            if let Some(stale) = e
                .short_unconfirmed
                .iter()
                .find(|u| !attributes.iter().any(|a| a.long == **u))
            {
                return Err(Error::Invalid(format!(
                    "{name}: types.{node_type}.short_unconfirmed names {stale:?}, not one of its attributes' long names"
                )));
            }
            let entry = TypeEntry {
                node_type: node_type.clone(),
                kind: e.kind,
                attributes,
                frames: e.frames.as_deref().map(AttrName::parse),
                tiling: e.tiling.as_deref().map(AttrName::parse),
                sidecars: e.sidecars,
                directory: e.directory,
                join,
                source: e.source,
                type_ids: e.type_ids,
                short_unconfirmed: e.short_unconfirmed,
            };
            match self.by_type.get(&node_type) {
                Some(&i) => self.entries[i] = entry,
                None => {
                    self.by_type.insert(node_type, self.entries.len());
                    self.entries.push(entry);
                }
            }
        }
        Ok(())
    }

    /// Adds a registry file from disk.
    pub fn add_file(&mut self, path: &std::path::Path) -> Result<()> {
        let text =
            std::fs::read_to_string(path).map_err(|e| Error::io(path.display().to_string(), e))?;
        self.add_toml(&text, &path.display().to_string())
    }

    /// The entry of a node type.
    pub fn get(&self, node_type: &str) -> Option<&TypeEntry> {
        self.by_type.get(node_type).map(|&i| &self.entries[i])
    }

    /// The entry index of a node type (bytes as written).
    pub(crate) fn index_of(&self, node_type: &[u8]) -> Option<usize> {
        std::str::from_utf8(node_type)
            .ok()
            .and_then(|t| self.by_type.get(t).copied())
    }

    pub(crate) fn entry(&self, i: usize) -> &TypeEntry {
        &self.entries[i]
    }

    /// The entry whose `.mb` type id is `id` (4 bytes, as written in the file).
    pub fn by_type_id(&self, id: &[u8]) -> Option<&TypeEntry> {
        self.entries
            .iter()
            .find(|e| e.type_ids.iter().any(|t| t.as_bytes() == id))
    }

    /// Every entry, in file order.
    pub fn entries(&self) -> &[TypeEntry] {
        &self.entries
    }

    /// True when some entry has an attribute spelled `name` (reference edits name the
    /// attribute but not the node's type).
    pub fn any_attribute(&self, name: &[u8]) -> Option<&TypeEntry> {
        self.entries.iter().find(|e| e.attribute(name).is_some())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_registry_parses_and_user_files_extend_it() {
        let mut r = Registry::builtin();
        assert!(r.entries().len() >= 20);
        let file = r.get("file").unwrap();
        assert!(file.attribute(b"ftn").is_some() && file.attribute(b"fileTextureName").is_some());
        assert!(r.get("cacheFile").unwrap().join.is_some());
        r.add_toml(
            "[types.myProxy]\nkind = \"proxy\"\nattributes = [\"proxyPath:pp\"]\n",
            "user.toml",
        )
        .unwrap();
        assert_eq!(r.get("myProxy").unwrap().attributes[0].short, "pp");
        assert!(r.add_toml("[types.x]\nkind = 1\n", "bad.toml").is_err());
        assert!(r
            .add_toml("[types.x]\nkind = \"a\"\nbogus = 1\n", "bad.toml")
            .is_err());
    }
}
