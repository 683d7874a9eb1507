//! Numeric compounds of multi elements as Maya's `.ma` writes them: one plug.
//!
//! A `.mb` stores the children of a `float3`/`double3` compound under a multi element as a
//! chunk per child (`vclr[0].vfcl[3].vfcr`, `vfcg`, `vfcb`; `tg[0].totx`, `totz`), and
//! leaves out a child at its default (`tg[0].toty` of a constraint whose offset has no Y).
//! Maya's `.ma` of the same scene writes the compound as one statement with every child,
//! the left-out ones at their default: `setAttr ".vclr[0].vfcl[3].frgb" -type "float3"
//! 0.28569999 0.28569999 0.28569999 ;`, `setAttr ".tg[0].tot" -type "double3" 8.42 0
//! -3.99e-15 ;`. Found from the twins (`corpus/mb-pairs`, rig_example_02: 7,472 `.frgb`,
//! 24 `.tot`, 22 `.tor`, 2 layeredShader `.cs[i].t`, each child chunk of a numeric
//! compound under an index written as its parent; the children of unindexed compounds,
//! `.tx` ..., stay the twins' own statements).
//!
//! [`Merge::run`] hands each chunk of a node on, or in place of a run of such children one
//! chunk of the parent's layout (`FLT3`/`DBL3`, the children's values in the schema's
//! order), so that every emitter of [`super::convert`] (the text, the plan of its
//! statements, the direct load's values) makes one statement of it.

use std::rc::Rc;

use rustc_hash::FxHashMap;

use crate::iff::Tag;
use crate::schema::{AttrKind, DefaultValue, Schema, UnitKind};

use super::bytes;
use super::file::AttrChunk;

/// A child's short and long names.
type ChildNames = (Box<[u8]>, Box<[u8]>);

/// A numeric compound whose children come as chunks of their own.
#[derive(Debug, Clone)]
struct Parent {
    /// The parent's short name (the merged chunk's last segment).
    short: Box<[u8]>,
    /// Its children's short and long names, in the schema's order.
    children: Vec<ChildNames>,
    /// Each child's value when its chunk is left out (the schema's default, in file units).
    defaults: Vec<f64>,
    /// `float3` (an f32 per child) or `double3`.
    floats: bool,
}

/// The children of one node's chunks merged into their parents' plugs; buffers reused.
#[derive(Default)]
pub(crate) struct Merge {
    /// Per node type and attribute path without indices (`vclr.vfcl.vfcr`): the compound
    /// the leaf is a child of, and the child's position in it.
    known: FxHashMap<Box<str>, FxHashMap<Box<[u8]>, Child>>,
    names: Vec<u8>,
    plug: Vec<u8>,
    payload: Vec<u8>,
    /// Chunks written as part of another's statement (the children after the first of a
    /// merged compound), for the report's count of values written.
    pub(crate) absorbed: usize,
}

/// Whether [`Merge::run`] hands on a chunk it made of children chunks: one of the
/// parent's layout (`FLT3`/`DBL3`, as many numbers as children) whose plug is canonical
/// ([`super::convert::PlugRead::Canonical`]) and names a numeric compound of the schema:
/// one `setAttr` statement whatever the emitter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Merged {
    /// A chunk of the file.
    No,
    /// A chunk made of children chunks.
    Yes,
}

/// A leaf's compound and its position in it (`None`: not a child of a merged compound).
type Child = Option<(usize, Rc<Parent>)>;

/// Whether a chunk may be a child of a compound under an index: one `DBLE` double
/// whose plug ends with a name (that it has an index is seen as its names are read:
/// [`Merge::child`]; a chunk after a first child starts with the first's indexed prefix).
fn candidate(c: &AttrChunk<'_>) -> bool {
    &c.tag.0 == b"DBLE" && c.payload.len() == 8 && c.plug.last().is_some_and(|&b| b != b']')
}

/// The compound `names`' leaf is a child of, if it is a `float3`/`double3` of numeric
/// children, and the child's position.
fn parent_of(schema: &Schema, node_type: &str, names: &[u8]) -> Option<(usize, Parent)> {
    let path = std::str::from_utf8(names).ok()?;
    let child = schema.attribute(node_type, path)?;
    let parent = schema.attribute(node_type, child.parent.as_deref()?)?;
    let floats = match parent.type_name.as_str() {
        "float3" => true,
        "double3" => false,
        _ => return None,
    };
    let kids = schema.children(node_type, parent);
    if kids.len() != 3 || kids.iter().any(|k| k.kind != AttrKind::Float) {
        return None;
    }
    let at = kids.iter().position(|k| k.long == child.long)?;
    let mut defaults = Vec::with_capacity(3);
    for k in &kids {
        let d = match k.default {
            None => 0.0,
            Some(DefaultValue::Float(x)) => x,
            Some(DefaultValue::Int(i)) => i as f64,
            Some(_) => return None,
        };
        // A default in the UI's unit would need converting: only zero is taken as is.
        if d != 0.0 && k.unit != UnitKind::None {
            return None;
        }
        defaults.push(d);
    }
    Some((
        at,
        Parent {
            short: parent.short.as_bytes().into(),
            children: kids
                .iter()
                .map(|k| (k.short.as_bytes().into(), k.long.as_bytes().into()))
                .collect(),
            defaults,
            floats,
        },
    ))
}

impl Merge {
    /// The compound `c` is a child of under an index, and the child's position; `known`
    /// is the node type's memo (looked up once a node, not once a chunk).
    fn child(
        names: &mut Vec<u8>,
        known: &mut FxHashMap<Box<[u8]>, Child>,
        schema: &Schema,
        node_type: &str,
        c: &AttrChunk<'_>,
    ) -> Child {
        if !candidate(c) {
            return None;
        }
        // Only a plug as Maya writes them (`PlugRead::Canonical`) is merged: the merged
        // chunk's plug (its prefix and the parent's name) is then one too, which the
        // counting emitter relies on (`Merged::Yes`).
        let (indexed, n) = super::convert::canonical_names(c.plug, names)?;
        if !indexed {
            return None;
        }
        let names = names.get(..n)?;
        if let Some(k) = known.get(names) {
            return k.clone();
        }
        let found = parent_of(schema, node_type, names).map(|(at, p)| (at, Rc::new(p)));
        known.insert(names.into(), found.clone());
        found
    }

    /// Hands each of `chunks` (one node's, in file order) to `each`, a run of children of
    /// a compound under one index as one chunk of the parent's plug and layout. A run is
    /// the children of one parent plug in the schema's order (each at most once), with the
    /// same flags; anything else ends it.
    pub(crate) fn run<'a>(
        &mut self,
        schema: &Schema,
        node_type: Option<&str>,
        chunks: impl Iterator<Item = AttrChunk<'a>>,
        mut each: impl FnMut(&AttrChunk<'_>, Option<&AttrChunk<'_>>, Merged),
    ) {
        let mut chunks = chunks.peekable();
        // The node type's memo, taken out for the node's chunks and put back after.
        let mut known = node_type.map(|t| (t, self.known.remove(t).unwrap_or_default()));
        while let Some(c) = chunks.next() {
            // A multi's size with the one range that sets it: one statement.
            if let Some(range) = chunks.next_if(|n| sized_range(&c, n)) {
                each(&range, Some(&c), Merged::No);
                continue;
            }
            let found = known
                .as_mut()
                .and_then(|(t, k)| Self::child(&mut self.names, k, schema, t, &c));
            let Some((at, parent)) = found else {
                each(&c, None, Merged::No);
                continue;
            };
            let prefix =
                prefix_of(c.plug, &parent.children[at]).filter(|p| !names_parent(p, &parent.short));
            let Some(prefix) = prefix else {
                each(&c, None, Merged::No);
                continue;
            };
            let mut values = parent.defaults.clone();
            values[at] = f64::from_be_bytes(c.payload.try_into().unwrap_or_default());
            let mut last = at;
            // The children taken after `c` (3 children: at most 2).
            let mut taken: [Option<AttrChunk<'a>>; 2] = [None, None];
            let mut n_taken = 0;
            while let Some(n) = chunks.peek().filter(|_| n_taken < taken.len()) {
                let next = (n.flags == c.flags && candidate(n))
                    .then(|| bytes::strip_prefix(n.plug, prefix))
                    .flatten()
                    .and_then(|leaf| {
                        parent
                            .children
                            .iter()
                            .position(|(s, l)| bytes::eq(s, leaf) || bytes::eq(l, leaf))
                    })
                    .filter(|&i| i > last);
                let Some(i) = next else { break };
                values[i] = f64::from_be_bytes(n.payload.try_into().unwrap_or_default());
                last = i;
                taken[n_taken] = chunks.next();
                n_taken += 1;
            }
            // An f32 compound's children are f32s widened: anything else stays as it is.
            if parent.floats && values.iter().any(|&x| f64::from(x as f32) != x) {
                each(&c, None, Merged::No);
                for t in taken.iter().flatten() {
                    each(t, None, Merged::No);
                }
                continue;
            }
            self.plug.clear();
            self.plug.extend_from_slice(prefix);
            self.plug.extend_from_slice(&parent.short);
            self.payload.clear();
            for &x in &values {
                if parent.floats {
                    self.payload.extend_from_slice(&(x as f32).to_be_bytes());
                } else {
                    self.payload.extend_from_slice(&x.to_be_bytes());
                }
            }
            let merged = AttrChunk {
                offset: c.offset,
                tag: Tag(if parent.floats { *b"FLT3" } else { *b"DBL3" }),
                plug: &self.plug,
                flags: c.flags,
                payload: &self.payload,
                payload_offset: c.payload_offset,
            };
            self.absorbed += n_taken;
            each(&merged, None, Merged::Yes);
        }
        if let Some((t, k)) = known {
            self.known.insert(t.into(), k);
        }
    }
}

/// Numbers Maya's `.ma` writes in one statement of an element range (more are split into
/// statements of this many, the size on a statement of its own before them).
const STATEMENT_NUMBERS: usize = 500;

/// Whether `size` is a size-only `FLGS` chunk of a multi (`setAttr -s 7 ".dli"`) and
/// `next` the chunk of one range of it (`dli[1:6]`) of numbers that make one statement:
/// then Maya's `.ma` writes the two as one, `setAttr -s 7 ".dli[1:6]"  3 4 1 7 2 5;`
/// (every such pair of the twins: nurbsCurve `.cp` 8, `.dli` 2, dagPose `.g` 1,
/// skinCluster `.wl[i].w[a:b]` 1; the longer `.uvst[0].uvsp`, `.pt` keep their size
/// statement before the chunks).
fn sized_range(size: &AttrChunk<'_>, next: &AttrChunk<'_>) -> bool {
    if &size.tag.0 != b"FLGS" || size.flags & 0x08 == 0 || size.payload.len() != 4 {
        return false;
    }
    let Some(index) = bytes::strip_prefix(next.plug, size.plug)
        .and_then(|r| r.strip_prefix(b"["))
        .and_then(|r| r.strip_suffix(b"]"))
    else {
        return false;
    };
    let mut bounds = index.splitn(2, |&b| b == b':').map(|d| {
        std::str::from_utf8(d)
            .ok()
            .filter(|d| d.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|d| d.parse::<u64>().ok())
    });
    let (Some(Some(a)), Some(Some(b))) = (bounds.next(), bounds.next()) else {
        return false;
    };
    let Some(count) = b
        .checked_sub(a)
        .and_then(|n| usize::try_from(n).ok()?.checked_add(1))
    else {
        return false;
    };
    let (bytes, width) = match &next.tag.0 {
        b"DBLE" => (8, None),
        b"DBL2" => (8, Some(2)),
        b"DBL3" => (8, Some(3)),
        b"FLT2" => (4, Some(2)),
        b"FLT3" => (4, Some(3)),
        _ => return false,
    };
    let numbers = next.payload.len() / bytes;
    if !next.payload.len().is_multiple_of(bytes) || !numbers.is_multiple_of(count) || numbers == 0 {
        return false;
    }
    width.is_none_or(|w| numbers == w * count) && numbers <= STATEMENT_NUMBERS
}

/// The plug before the child's name (`vclr[0].vfcl[3].` of `vclr[0].vfcl[3].vfcr`), when
/// the plug ends with the child's short or long name after a `.`.
fn prefix_of<'p>(plug: &'p [u8], (short, long): &(Box<[u8]>, Box<[u8]>)) -> Option<&'p [u8]> {
    let rest = bytes::strip_suffix(plug, short).or_else(|| bytes::strip_suffix(plug, long))?;
    rest.ends_with(b".").then_some(rest)
}

/// Whether the plug before a child's name already ends with its parent (`tot.` of
/// `tg[0].tot.totx`, not Maya's spelling): then the child is no leaf to merge.
fn names_parent(prefix: &[u8], parent: &[u8]) -> bool {
    prefix
        .strip_suffix(b".")
        .and_then(|p| bytes::strip_suffix(p, parent))
        .is_some_and(|p| p.is_empty() || p.ends_with(b"."))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `Merge::run` hands on for `DBLE` chunks of these plugs on a mesh: each chunk's
    /// tag, plug and whether it was made of children.
    fn handed(plugs: &[&[u8]]) -> Vec<(Vec<u8>, String, Merged)> {
        let x = 0.5f64.to_be_bytes();
        let chunks = plugs.iter().map(|p| AttrChunk {
            offset: 0,
            tag: Tag(*b"DBLE"),
            plug: p,
            flags: 0,
            payload: &x,
            payload_offset: 0,
        });
        let mut out = Vec::new();
        Merge::default().run(Schema::builtin(), Some("mesh"), chunks, |c, _, merged| {
            out.push((
                c.tag.0.to_vec(),
                String::from_utf8_lossy(c.plug).into(),
                merged,
            ))
        });
        out
    }

    #[test]
    fn children_merge_only_under_a_canonical_plug() {
        let got = handed(&[
            b"vclr[0].vfcl[3].vfcr",
            b"vclr[0].vfcl[3].vfcg",
            b"vclr[0].vfcl[3].vfcb",
        ]);
        let want = (
            b"FLT3".to_vec(),
            "vclr[0].vfcl[3].frgb".to_string(),
            Merged::Yes,
        );
        assert_eq!(got, [want]);
        // A plug Maya does not write (a leading zero): the chunks as they are, none merged.
        let got = handed(&[b"vclr[01].vfcl[3].vfcr", b"vclr[01].vfcl[3].vfcg"]);
        assert_eq!(got.len(), 2, "{got:?}");
        assert!(
            got.iter().all(|(t, _, m)| t == b"DBLE" && *m == Merged::No),
            "{got:?}"
        );
        // No index: no compound under one.
        let got = handed(&[b"vfcr"]);
        assert_eq!(got, [(b"DBLE".to_vec(), "vfcr".to_string(), Merged::No)]);
    }
}
