//! Maya's node-name syntax: DAG paths (`|a|b`, `a|b`), namespaces (`ns:b`, `:b`), plugs
//! (`node.attr[3].child`), and the glob patterns `ls` accepts (`*`, `?`).
//!
//! Names are bytes in the file's code page; nothing here decodes them.

/// The names (and so the types) of the nodes every Maya scene has, shared by the .mb
/// reader (`select -ne :time1` chunks) and the scene model.
pub mod defaults;

/// A node name as written, split into its DAG components.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NamePath<'a> {
    /// True for `|a|b`: the first component sits directly under the world.
    pub absolute: bool,
    /// Components from the top down, each without a leading root-namespace `:`.
    pub components: Vec<&'a [u8]>,
}

impl<'a> NamePath<'a> {
    /// Splits a name (`|a|b`, `a|b`, `ns:b`, `:b`, `|:a|:b`). None for an empty name or an
    /// empty component (`a||b`, `a|`).
    pub fn parse(name: &'a [u8]) -> Option<NamePath<'a>> {
        let (absolute, body) = match name.strip_prefix(b"|") {
            Some(rest) => (true, rest),
            None => (false, name),
        };
        let mut components = Vec::with_capacity(4);
        for c in body.split(|&b| b == b'|') {
            let c = strip_root_namespace(c);
            if c.is_empty() {
                return None;
            }
            components.push(c);
        }
        Some(NamePath {
            absolute,
            components,
        })
    }

    /// The last component (the node's own name).
    pub fn leaf(&self) -> &'a [u8] {
        self.components.last().copied().unwrap_or_default()
    }
}

/// `:a` and `:ns:a` name the root namespace explicitly; Maya stores such nodes as `a` and
/// `ns:a`.
pub fn strip_root_namespace(name: &[u8]) -> &[u8] {
    name.strip_prefix(b":").unwrap_or(name)
}

/// The last component of a DAG path (`|a|b` -> `b`).
pub fn leaf(name: &[u8]) -> &[u8] {
    strip_root_namespace(name.rsplit(|&b| b == b'|').next().unwrap_or(name))
}

/// The namespace of a leaf name (`ns:sub:b` -> `ns:sub`), empty for the root namespace.
pub fn namespace(leaf: &[u8]) -> &[u8] {
    let leaf = strip_root_namespace(leaf);
    match leaf.iter().rposition(|&b| b == b':') {
        Some(i) => &leaf[..i],
        None => &[],
    }
}

/// The name without its namespace (`ns:sub:b` -> `b`).
pub fn base_name(leaf: &[u8]) -> &[u8] {
    let leaf = strip_root_namespace(leaf);
    match leaf.iter().rposition(|&b| b == b':') {
        Some(i) => &leaf[i + 1..],
        None => leaf,
    }
}

/// Splits a plug (`|a|b.t`, `b.uvst[0].uvsp`) into its node part and attribute part
/// (without the dot). Node names never hold a dot, so the first dot separates them. A
/// relative plug (`.t`) has an empty node part.
pub fn split_plug(plug: &[u8]) -> (&[u8], &[u8]) {
    match memchr::memchr(b'.', plug) {
        Some(i) => (&plug[..i], &plug[i + 1..]),
        None => (plug, &[]),
    }
}

/// True when `name` is a name Maya accepts for a new node: letters, digits and `_`, not
/// starting with a digit, optionally in namespaces (`ns:name`), each part non-empty.
pub fn is_valid_node_name(name: &[u8]) -> bool {
    let name = strip_root_namespace(name);
    !name.is_empty()
        && name.split(|&b| b == b':').all(|part| {
            part.first()
                .is_some_and(|b| b.is_ascii_alphabetic() || *b == b'_')
                && part.iter().all(|b| b.is_ascii_alphanumeric() || *b == b'_')
        })
}

/// True when `name` is a namespace Maya accepts (`ns`, `a:b`; a leading `:` is the root).
pub fn is_valid_namespace(name: &[u8]) -> bool {
    is_valid_node_name(name)
}

/// Applies a reference namespace to every component of a name (`|a|b` -> `|ns:a|ns:b`).
pub fn with_namespace(name: &[u8], ns: &[u8]) -> Vec<u8> {
    map_components(name, |c, out| {
        out.extend_from_slice(ns);
        out.push(b':');
        out.extend_from_slice(c);
    })
}

/// Applies an old-style renaming prefix to every component (`|a|b` -> `|p_a|p_b`).
pub fn with_prefix(name: &[u8], prefix: &[u8]) -> Vec<u8> {
    map_components(name, |c, out| {
        out.extend_from_slice(prefix);
        out.push(b'_');
        out.extend_from_slice(c);
    })
}

fn map_components(name: &[u8], mut f: impl FnMut(&[u8], &mut Vec<u8>)) -> Vec<u8> {
    let mut out = Vec::with_capacity(name.len() + 16);
    for (i, c) in name.split(|&b| b == b'|').enumerate() {
        if i > 0 {
            out.push(b'|');
        }
        if !c.is_empty() {
            f(strip_root_namespace(c), &mut out);
        }
    }
    out
}

/// Replaces namespace `old` by `new` at the start of a leaf name (`old:a` -> `new:a`,
/// `old:sub:a` -> `new:sub:a`). None when the name is not in `old` or below it.
pub fn renamespace(leaf: &[u8], old: &[u8], new: &[u8]) -> Option<Vec<u8>> {
    let leaf = strip_root_namespace(leaf);
    let rest = leaf.strip_prefix(old)?.strip_prefix(b":")?;
    let mut out = Vec::with_capacity(new.len() + 1 + rest.len());
    out.extend_from_slice(new);
    out.push(b':');
    out.extend_from_slice(rest);
    Some(out)
}

/// Rewrites namespace `old` to `new` inside any text that holds names (a plug, a DAG path,
/// a MEL command line in a reference edit): at every position where a name starts (the
/// text's start, or after a byte that cannot be part of a name or namespace) and `old:`
/// follows. Returns None when nothing changed.
pub fn renamespace_text(text: &[u8], old: &[u8], new: &[u8]) -> Option<Vec<u8>> {
    if old.is_empty() {
        return None;
    }
    replace_where(text, old, new, |at| {
        let starts_name = at == 0 || {
            let prev = text[at - 1];
            // `:old:` directly after the root marker counts; `x:old:` is a nested namespace.
            let root_marker =
                prev == b':' && (at == 1 || !is_name_byte(text[at - 2]) && text[at - 2] != b':');
            root_marker || (!is_name_byte(prev) && prev != b':')
        };
        starts_name && text.get(at + old.len()) == Some(&b':')
    })
}

/// `text` with `new` in place of each occurrence of `old` that starts at an offset `at`
/// where `replace(at)` holds (an occurrence overlapping one replaced before it is left
/// alone); None when none is replaced.
pub(crate) fn replace_where(
    text: &[u8],
    old: &[u8],
    new: &[u8],
    mut replace: impl FnMut(usize) -> bool,
) -> Option<Vec<u8>> {
    let mut out: Option<Vec<u8>> = None;
    let mut copied = 0;
    let mut i = 0;
    while let Some(k) = memchr::memmem::find(&text[i..], old) {
        let at = i + k;
        if at >= copied && replace(at) {
            let o = out.get_or_insert_with(|| Vec::with_capacity(text.len() + 16));
            o.extend_from_slice(&text[copied..at]);
            o.extend_from_slice(new);
            copied = at + old.len();
        }
        i = at + 1;
    }
    let mut o = out?;
    o.extend_from_slice(&text[copied..]);
    Some(o)
}

/// Bytes that can be part of a node name or namespace.
pub fn is_name_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_' || b >= 0x80
}

/// Shell-style glob over bytes: `*` any run, `?` one byte, everything else literal.
pub fn glob_match(pattern: &[u8], text: &[u8]) -> bool {
    let (mut p, mut t) = (0usize, 0usize);
    let mut star: Option<(usize, usize)> = None;
    while t < text.len() {
        match pattern.get(p) {
            Some(b'*') => {
                star = Some((p, t));
                p += 1;
            }
            Some(&c) if c == b'?' || c == text[t] => {
                p += 1;
                t += 1;
            }
            _ => match star {
                Some((sp, st)) => {
                    p = sp + 1;
                    t = st + 1;
                    star = Some((sp, st + 1));
                }
                None => return false,
            },
        }
    }
    pattern[p.min(pattern.len())..].iter().all(|&c| c == b'*')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_and_namespaces() {
        let p = NamePath::parse(b"|a|ns:b").unwrap();
        assert!(p.absolute);
        assert_eq!(p.components, vec![&b"a"[..], b"ns:b"]);
        let p = NamePath::parse(b":time1").unwrap();
        assert!(!p.absolute);
        assert_eq!(p.leaf(), b"time1");
        assert!(NamePath::parse(b"a||b").is_none());
        assert!(NamePath::parse(b"").is_none());
        assert_eq!(leaf(b"|a|ns:b"), b"ns:b");
        assert_eq!(namespace(b"ns:sub:b"), b"ns:sub");
        assert_eq!(base_name(b":ns:b"), b"b");
        assert_eq!(
            split_plug(b"|a|b.uvst[0].uvsp"),
            (&b"|a|b"[..], &b"uvst[0].uvsp"[..])
        );
        assert_eq!(split_plug(b".t"), (&b""[..], &b"t"[..]));
        assert_eq!(with_namespace(b"|a|b", b"ns"), b"|ns:a|ns:b");
        assert_eq!(with_prefix(b"sun", b"solar"), b"solar_sun");
        assert_eq!(
            renamespace(b"old:sub:a", b"old", b"new").unwrap(),
            b"new:sub:a"
        );
        assert!(renamespace(b"older:a", b"old", b"new").is_none());
    }

    #[test]
    fn namespace_rewrites_in_text() {
        let t = b"2 \"|old:a|old:b\" \"visibility\" \" 1\" x:old:c :old:d older:e";
        let out = renamespace_text(t, b"old", b"new").unwrap();
        assert_eq!(
            out,
            b"2 \"|new:a|new:b\" \"visibility\" \" 1\" x:old:c :new:d older:e".to_vec()
        );
        assert!(renamespace_text(b"bold:a", b"old", b"new").is_none());
    }

    #[test]
    fn validity_and_globs() {
        assert!(is_valid_node_name(b"pCube1"));
        assert!(is_valid_node_name(b"ns:_a1"));
        assert!(!is_valid_node_name(b"1a"));
        assert!(!is_valid_node_name(b"a b"));
        assert!(!is_valid_node_name(b"a|b"));
        assert!(!is_valid_node_name(b"ns:"));
        assert!(glob_match(b"pCube*", b"pCube12"));
        assert!(glob_match(b"*Shape?", b"pCubeShape1"));
        assert!(!glob_match(b"*Shape", b"pCubeShape1"));
        assert!(glob_match(b"*", b""));
        assert!(glob_match(b"a*b*c", b"aXXbYYc"));
    }
}
