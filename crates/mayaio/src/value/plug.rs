//! Plug paths as setAttr and connectAttr write them: an optional node name, then dotted
//! attribute names, each with optional indices: `.t`, `.tx`, `pCube1.t`,
//! `.uvst[0].uvsp[0:249]`, `|grp|cube.wm[0]`, `.cv[3][2]`, `.fc[*]`.

use std::fmt;

/// One index of a multi attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Index {
    /// `[i]`.
    Single(u64),
    /// `[i:j]`, inclusive (Maya writes `first:last`).
    Range(u64, u64),
    /// `[*]`: every element (queries only; never in files Maya writes).
    All,
}

impl Index {
    /// How many elements the index covers (`None` for `[*]`).
    #[allow(clippy::len_without_is_empty)] // an index always covers at least one element
    pub fn len(&self) -> Option<u64> {
        match *self {
            Index::Single(_) => Some(1),
            Index::Range(a, b) => Some(b - a + 1),
            Index::All => None,
        }
    }

    /// True for `[i:j]` (a range, even of one element) and `[*]`.
    pub fn is_range(&self) -> bool {
        !matches!(self, Index::Single(_))
    }

    /// First and last index (inclusive).
    pub fn bounds(&self) -> Option<(u64, u64)> {
        match *self {
            Index::Single(i) => Some((i, i)),
            Index::Range(a, b) => Some((a, b)),
            Index::All => None,
        }
    }

    /// The indices, in order.
    pub fn iter(&self) -> impl Iterator<Item = u64> {
        let (a, b) = self.bounds().unwrap_or((1, 0));
        a..=b
    }

    /// True when this index covers element `i`.
    pub fn contains(&self, i: u64) -> bool {
        match *self {
            Index::Single(x) => x == i,
            Index::Range(a, b) => (a..=b).contains(&i),
            Index::All => true,
        }
    }
}

impl fmt::Display for Index {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Index::Single(i) => write!(f, "[{i}]"),
            Index::Range(a, b) => write!(f, "[{a}:{b}]"),
            Index::All => f.write_str("[*]"),
        }
    }
}

/// One attribute name with its indices (`uvsp[0:249]`, `cv[3][2]`).
#[derive(Debug, Clone, PartialEq, Eq, Hash, serde::Serialize)]
pub struct Segment {
    pub name: String,
    pub indices: Vec<Index>,
}

impl Segment {
    /// The last index, if any.
    pub fn index(&self) -> Option<Index> {
        self.indices.last().copied()
    }
}

/// A parsed plug path.
#[derive(Debug, Clone, Default, PartialEq, Eq, Hash, serde::Serialize)]
pub struct PlugPath {
    /// The node part (`pCube1`, `|grp|cube`, `ns:node`), `None` for `.attr` plugs that act
    /// on the current node.
    pub node: Option<String>,
    pub segments: Vec<Segment>,
}

/// Why a plug path did not parse: the byte offset in the path and what was wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlugError {
    pub offset: usize,
    pub expected: &'static str,
    pub found: String,
}

impl fmt::Display for PlugError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "byte {}: expected {}, found {}",
            self.offset, self.expected, self.found
        )
    }
}

impl std::error::Error for PlugError {}

/// Most indices a path may carry (a bound against hostile input; Maya uses at most 3).
const MAX_INDICES: usize = 16;

fn parse_u64(s: &str) -> Option<u64> {
    if s.is_empty() || !s.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    s.parse().ok()
}

impl PlugPath {
    /// Parses `.t`, `node.t[0]`, `.uvst[0].uvsp[0:249]`. A path without a dot names a
    /// node only when `node_only` — see `PlugPath::parse_node_or_plug`; here it is an
    /// attribute name (`t` is `.t`).
    pub fn parse(text: &str) -> Result<PlugPath, PlugError> {
        let (node, attrs, base) = match text.strip_prefix('.') {
            Some(rest) => (None, rest, 1),
            None => match split_node(text) {
                Some((n, rest, at)) => (Some(n.to_string()), rest, at),
                None => (None, text, 0),
            },
        };
        if attrs.is_empty() {
            return Err(PlugError {
                offset: base,
                expected: "an attribute name",
                found: "end of plug".into(),
            });
        }
        let mut segments = Vec::new();
        let mut offset = base;
        let mut total_indices = 0;
        for part in split_segments(attrs) {
            let seg = parse_segment(part, offset)?;
            total_indices += seg.indices.len();
            if total_indices > MAX_INDICES {
                return Err(PlugError {
                    offset,
                    expected: "at most 16 indices in a plug",
                    found: "more".into(),
                });
            }
            segments.push(seg);
            offset += part.len() + 1;
        }
        Ok(PlugPath { node, segments })
    }

    /// The attribute segments without the node (`t.tx`).
    pub fn attribute_path(&self) -> String {
        let mut s = String::new();
        let _ = self.write_attribute_path(&mut s);
        s
    }

    /// Writes [`Self::attribute_path`] into `w` (indices through `itoa`, nothing allocated).
    pub fn write_attribute_path<W: fmt::Write>(&self, w: &mut W) -> fmt::Result {
        for (i, seg) in self.segments.iter().enumerate() {
            if i > 0 {
                w.write_char('.')?;
            }
            w.write_str(&seg.name)?;
            for ix in &seg.indices {
                let mut n = itoa::Buffer::new();
                match *ix {
                    Index::Single(i) => {
                        w.write_char('[')?;
                        w.write_str(n.format(i))?;
                    }
                    Index::Range(a, b) => {
                        w.write_char('[')?;
                        w.write_str(n.format(a))?;
                        w.write_char(':')?;
                        w.write_str(n.format(b))?;
                    }
                    Index::All => w.write_str("[*")?,
                }
                w.write_char(']')?;
            }
        }
        Ok(())
    }

    /// The names only, indices dropped (`uvst.uvsp`): what the schema resolves.
    pub fn names(&self) -> String {
        self.segments
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join(".")
    }

    /// The last attribute name (`uvsp` for `.uvst[0].uvsp[0:3]`).
    pub fn leaf(&self) -> &str {
        self.segments.last().map_or("", |s| s.name.as_str())
    }

    /// The last segment's last index.
    pub fn last_index(&self) -> Option<Index> {
        self.segments.last().and_then(Segment::index)
    }

    /// True when any segment carries a range (`[i:j]` or `[*]`): the statement then sets
    /// several elements.
    pub fn has_range(&self) -> bool {
        self.segments
            .iter()
            .any(|s| s.indices.iter().any(Index::is_range))
    }

    /// How many plugs the path stands for (the product of its ranges; `None` with `[*]`).
    pub fn element_count(&self) -> Option<u64> {
        let mut n: u64 = 1;
        for s in &self.segments {
            for i in &s.indices {
                n = n.checked_mul(i.len()?)?;
            }
        }
        Some(n)
    }

    /// Every concrete plug the path stands for, in Maya's order (last index fastest).
    /// `None` for `[*]` or more than `limit` plugs.
    pub fn expand(&self, limit: usize) -> Option<Vec<PlugPath>> {
        if self.element_count()? > limit as u64 {
            return None;
        }
        let mut out = vec![PlugPath {
            node: self.node.clone(),
            segments: Vec::with_capacity(self.segments.len()),
        }];
        for seg in &self.segments {
            let mut choices: Vec<Vec<Index>> = vec![Vec::new()];
            for ix in &seg.indices {
                let mut next = Vec::new();
                for c in &choices {
                    for i in ix.iter() {
                        let mut v = c.clone();
                        v.push(Index::Single(i));
                        next.push(v);
                    }
                }
                choices = next;
            }
            let mut grown = Vec::with_capacity(out.len() * choices.len());
            for p in &out {
                for c in &choices {
                    let mut q = p.clone();
                    q.segments.push(Segment {
                        name: seg.name.clone(),
                        indices: c.clone(),
                    });
                    grown.push(q);
                }
            }
            out = grown;
        }
        Some(out)
    }

    /// The same path with the last index replaced (or added).
    pub fn with_last_index(&self, index: Index) -> PlugPath {
        let mut p = self.clone();
        if let Some(seg) = p.segments.last_mut() {
            match seg.indices.last_mut() {
                Some(last) => *last = index,
                None => seg.indices.push(index),
            }
        }
        p
    }

    /// The same path without the last index (`.uvst[0].uvsp` for `.uvst[0].uvsp[0:3]`):
    /// what the chunks of one big array share.
    pub fn without_last_index(&self) -> PlugPath {
        let mut p = self.clone();
        if let Some(seg) = p.segments.last_mut() {
            seg.indices.pop();
        }
        p
    }
}

/// Splits `node.attr...` at the first dot outside brackets, keeping DAG paths and
/// namespaces in the node part.
fn split_node(text: &str) -> Option<(&str, &str, usize)> {
    let mut depth = 0i32;
    for (i, b) in text.bytes().enumerate() {
        match b {
            b'[' => depth += 1,
            b']' => depth -= 1,
            b'.' if depth == 0 => return Some((&text[..i], &text[i + 1..], i + 1)),
            _ => {}
        }
    }
    None
}

fn split_segments(attrs: &str) -> impl Iterator<Item = &str> {
    let mut depth = 0i32;
    let mut start = 0;
    let bytes = attrs.as_bytes();
    let mut parts = Vec::new();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'[' => depth += 1,
            b']' => depth -= 1,
            b'.' if depth == 0 => {
                parts.push(&attrs[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&attrs[start..]);
    parts.into_iter()
}

fn parse_segment(part: &str, offset: usize) -> Result<Segment, PlugError> {
    let name_end = part.find('[').unwrap_or(part.len());
    let name = &part[..name_end];
    let valid_name =
        !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
    if !valid_name {
        return Err(PlugError {
            offset,
            expected: "an attribute name (letters, digits, '_')",
            found: crate::error::describe_bytes(name.as_bytes()),
        });
    }
    let mut indices = Vec::new();
    let mut rest = &part[name_end..];
    let mut at = offset + name_end;
    while !rest.is_empty() {
        let close = match (rest.strip_prefix('['), rest.find(']')) {
            (Some(_), Some(c)) => c,
            _ => {
                return Err(PlugError {
                    offset: at,
                    expected: "'[index]'",
                    found: crate::error::describe_bytes(rest.as_bytes()),
                })
            }
        };
        let inner = &rest[1..close];
        let index = if inner == "*" {
            Index::All
        } else if let Some((a, b)) = inner.split_once(':') {
            match (parse_u64(a), parse_u64(b)) {
                (Some(a), Some(b)) if a <= b => Index::Range(a, b),
                (Some(_), Some(_)) => {
                    return Err(PlugError {
                        offset: at + 1,
                        expected: "a range first:last with first <= last",
                        found: inner.to_string(),
                    })
                }
                _ => {
                    return Err(PlugError {
                        offset: at + 1,
                        expected: "an index range first:last",
                        found: inner.to_string(),
                    })
                }
            }
        } else {
            match parse_u64(inner) {
                Some(i) => Index::Single(i),
                None => {
                    return Err(PlugError {
                        offset: at + 1,
                        expected: "a non-negative index",
                        found: crate::error::describe_bytes(inner.as_bytes()),
                    })
                }
            }
        };
        indices.push(index);
        at += close + 1;
        rest = &rest[close + 1..];
    }
    Ok(Segment {
        name: name.to_string(),
        indices,
    })
}

impl fmt::Display for PlugPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(n) = &self.node {
            f.write_str(n)?;
        }
        f.write_str(".")?;
        self.write_attribute_path(f)
    }
}

impl std::str::FromStr for PlugPath {
    type Err = PlugError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        PlugPath::parse(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_what_maya_writes() {
        let p = PlugPath::parse(".uvst[0].uvsp[0:249]").unwrap();
        assert_eq!(p.node, None);
        assert_eq!(p.segments.len(), 2);
        assert_eq!(p.segments[0].indices, vec![Index::Single(0)]);
        assert_eq!(p.last_index(), Some(Index::Range(0, 249)));
        assert_eq!(p.element_count(), Some(250));
        assert_eq!(p.names(), "uvst.uvsp");
        assert_eq!(p.to_string(), ".uvst[0].uvsp[0:249]");
        assert_eq!(p.without_last_index().to_string(), ".uvst[0].uvsp");

        let p = PlugPath::parse("|grp|ns:cube.wm[0]").unwrap();
        assert_eq!(p.node.as_deref(), Some("|grp|ns:cube"));
        assert_eq!(p.leaf(), "wm");
        let p = PlugPath::parse("t").unwrap();
        assert_eq!((p.node.clone(), p.leaf()), (None, "t"));
        let p = PlugPath::parse(".cv[3][2]").unwrap();
        assert_eq!(p.segments[0].indices.len(), 2);
        assert!(PlugPath::parse(".fc[*]").unwrap().element_count().is_none());

        let e = PlugPath::parse(".vt[3:1]").unwrap_err();
        assert_eq!(e.offset, 4);
        assert!(PlugPath::parse(".vt[-1]").is_err());
        assert!(PlugPath::parse(".vt[1").is_err());
        assert!(PlugPath::parse(".").is_err());
        assert!(PlugPath::parse(".a..b").is_err());
        assert!(PlugPath::parse(".a b").is_err());
    }

    #[test]
    fn expands_ranges_in_order() {
        let p = PlugPath::parse(".a[0:1].b[2:3]").unwrap();
        let all: Vec<String> = p
            .expand(10)
            .unwrap()
            .iter()
            .map(|q| q.to_string())
            .collect();
        assert_eq!(
            all,
            [".a[0].b[2]", ".a[0].b[3]", ".a[1].b[2]", ".a[1].b[3]"]
        );
        assert!(p.expand(3).is_none());
        assert!(PlugPath::parse(".vt[0:99999999999]")
            .unwrap()
            .expand(1000)
            .is_none());
    }
}
