//! The nodes met so far, by full path (`|grp|a`; a DG node's path is its name), each
//! written or not, and the dynamic attributes of each that have no `ATTR` chunk: what the
//! statements that name a node (`createNode -p`, `select -ne`, `connectAttr`) are checked
//! against. A name is resolved as Maya does: a full path (`|b|a`) names one node, a
//! partial one (`a`, `b|a`) the node whose path ends with it.

use std::collections::HashMap;

/// `|:grp|:a` -> `|grp|a`, `:time1` -> `time1` (the root namespace dropped).
pub fn normalize(name: &[u8]) -> Vec<u8> {
    let parts: Vec<&[u8]> = name
        .split(|&b| b == b'|')
        .map(|p| p.strip_prefix(b":").unwrap_or(p))
        .collect();
    parts.join(&b'|')
}

/// The node part of a plug (`|grp|a.t[0]` -> `|grp|a`).
pub fn plug_node(plug: &[u8]) -> &[u8] {
    plug.split(|&b| b == b'.').next().unwrap_or_default()
}

/// The attribute names of a plug's attribute path (`a.uvst[0].uvsp` -> `uvst`, `uvsp`;
/// without a node: `.t` / `t`).
pub fn attr_names(path: &[u8]) -> Vec<&[u8]> {
    path.split(|&b| b == b'.')
        .filter(|p| !p.is_empty())
        .map(|p| p.split(|&b| b == b'[').next().unwrap_or_default())
        .collect()
}

#[derive(Debug, Default)]
pub struct Names {
    /// leaf name -> (full path, written)
    by_leaf: HashMap<Vec<u8>, Vec<(Vec<u8>, bool)>>,
    /// full path -> names (long and short) of its dynamic attributes not written
    unwritten_attrs: HashMap<Vec<u8>, Vec<String>>,
}

fn leaf(full: &[u8]) -> &[u8] {
    full.rsplit(|&b| b == b'|').next().unwrap_or_default()
}

impl Names {
    /// Notes a node met (its full path, normalised).
    pub fn add(&mut self, full: Vec<u8>, written: bool) {
        let l = leaf(&full).to_vec();
        let list = self.by_leaf.entry(l).or_default();
        match list.iter_mut().find(|(f, _)| *f == full) {
            Some(e) => e.1 = written,
            None => list.push((full, written)),
        }
    }

    /// The node `name` refers to: its full path and whether it was written; `None` for a
    /// node no `createNode` made (a default node such as `:time1`). Of several nodes a
    /// partial path fits, a written one.
    pub fn resolve(&self, name: &[u8]) -> Option<(&[u8], bool)> {
        let name = normalize(name);
        let list = self.by_leaf.get(leaf(&name))?;
        let fits = |full: &[u8]| {
            if name.first() == Some(&b'|') {
                full == name.as_slice()
            } else {
                full == name.as_slice()
                    || (full.ends_with(&name)
                        && full.len() > name.len()
                        && full.get(full.len() - name.len() - 1) == Some(&b'|'))
            }
        };
        let mut found: Option<(&[u8], bool)> = None;
        for (full, written) in list {
            if fits(full) && found.is_none_or(|(_, w)| !w) {
                found = Some((full.as_slice(), *written));
            }
        }
        found
    }

    /// True when `name` is a node met and not written.
    pub fn is_not_written(&self, name: &[u8]) -> bool {
        self.resolve(name).is_some_and(|(_, w)| !w)
    }

    /// The key of `name` for [`Names::unwritten_attr`]: its full path when known.
    pub fn key(&self, name: &[u8]) -> Vec<u8> {
        match self.resolve(name) {
            Some((full, _)) => full.to_vec(),
            None => normalize(name),
        }
    }

    /// Notes attribute names (long, short) of node `key` that have no `ATTR` chunk.
    pub fn add_unwritten_attr(&mut self, key: &[u8], names: [&str; 2]) {
        let list = self.unwritten_attrs.entry(key.to_vec()).or_default();
        for n in names {
            if !n.is_empty() && !list.iter().any(|x| x == n) {
                list.push(n.to_string());
            }
        }
    }

    /// The first attribute of `path` (a plug's attribute part) that node `key` has no
    /// `ATTR` chunk for.
    pub fn unwritten_attr(&self, key: &[u8], path: &[u8]) -> Option<String> {
        let list = self.unwritten_attrs.get(key)?;
        attr_names(path)
            .into_iter()
            .find_map(|n| list.iter().find(|x| x.as_bytes() == n).cloned())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn full_paths_keep_nodes_of_one_leaf_apart() {
        let mut n = Names::default();
        n.add(b"|b".to_vec(), true);
        n.add(b"|b|a".to_vec(), true);
        n.add(b"|c".to_vec(), true);
        n.add(b"|c|a".to_vec(), false);
        assert!(n.is_not_written(b"|c|a"));
        assert!(n.is_not_written(b"c|a"));
        assert!(!n.is_not_written(b"|b|a"));
        assert!(!n.is_not_written(b"b|a"));
        assert!(!n.is_not_written(b"time1"));
        assert_eq!(n.key(b":time1"), b"time1");
        n.add_unwritten_attr(b"|b|a", ["fooBar", "fb"]);
        assert_eq!(n.unwritten_attr(b"|b|a", b"fb[0].x"), Some("fb".into()));
        assert_eq!(n.unwritten_attr(b"|b|a", b"t"), None);
    }
}
