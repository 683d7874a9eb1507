//! The structure of a Maya binary scene: header, nodes, selections, connections,
//! relationships, each with the byte offsets of its chunks. Built in one pass of the
//! generic walker ([`crate::iff::walk()`]); no value is decoded here.

use crate::diagnostic::Code;
use std::ops::Range;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Diagnostic, Error, Location, Result, Severity};
use crate::iff::header::RawHeader;
use crate::iff::walk::{self, Chunk, Flow, GroupEnd, GroupStart, Visitor, WalkOptions};
use crate::iff::{Tag, Width};

use super::type_ids::TypeIds;
use super::value::ChunkKind;

/// What a node group is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum NodeKind {
    /// `createNode`: a `CREA` chunk.
    Created,
    /// `select -ne`: a `SLCT` chunk naming an existing (default) node.
    Selected,
}

/// One node group (`createNode` or `select -ne`) and its attribute chunks.
///
/// Kept small (56 bytes, one per node of the file): the name, parent and UUID are read
/// from the `CREA` / `SLCT` chunk's bytes when asked for ([`MbNode::name`],
/// [`MbNode::parent`], [`MbNode::uuid_text`]), not held apart.
#[derive(Debug, Clone)]
pub struct MbNode<'a> {
    /// Offset of the group header.
    pub offset: u64,
    /// One past the group's last byte (before any padding).
    pub end: u64,
    /// Indices into [`MbFile::chunk_offsets`] of this node's attribute chunks.
    pub chunks: Range<u32>,
    /// `CREA`: the chunk's data after the flags byte (name NUL [parent NUL] [16-byte
    /// UUID]); `SLCT`: the name.
    head: &'a [u8],
    /// Bytes of the name at the start of `head`.
    name_len: u32,
    /// Offset of the `CREA` / `SLCT` chunk from [`MbNode::offset`] (0: not read yet).
    head_at: u32,
    /// The group type: the node type id (`SLCT` for selections).
    pub type_id: Tag,
    pub kind: NodeKind,
    /// The `CREA` flags byte (0 for selections): bit 0 = `-s` (shared), see
    /// [`MbNode::shared`].
    pub flags: u8,
}

impl<'a> MbNode<'a> {
    /// A node group at `offset` whose `CREA` / `SLCT` chunk is not read yet.
    fn open(kind: NodeKind, offset: u64, end: u64, type_id: Tag, chunks: u32) -> MbNode<'a> {
        MbNode {
            offset,
            end,
            chunks: chunks..chunks,
            head: &[],
            name_len: 0,
            head_at: 0,
            type_id,
            kind,
            flags: 0,
        }
    }

    /// The same node over a copy of its head bytes (`head`: [`MbNode::head_bytes`]).
    pub(crate) fn with_head<'b>(&self, head: &'b [u8]) -> MbNode<'b> {
        MbNode {
            offset: self.offset,
            end: self.end,
            chunks: self.chunks.clone(),
            head,
            name_len: self.name_len,
            head_at: self.head_at,
            type_id: self.type_id,
            kind: self.kind,
            flags: self.flags,
        }
    }

    /// The bytes the name, parent and UUID are read from (see [`MbNode::with_head`]).
    pub(crate) fn head_bytes(&self) -> &'a [u8] {
        self.head
    }

    /// `createNode -s`: a shared node, created once across references.
    pub fn shared(&self) -> bool {
        self.kind == NodeKind::Created && self.flags & 0x01 != 0
    }

    /// The node's name as written (`-n`; for a selection, the selected node).
    pub fn name(&self) -> &'a [u8] {
        self.head.get(..self.name_len as usize).unwrap_or_default()
    }

    /// The parent as written (`-p`), for created nodes that have one.
    pub fn parent(&self) -> Option<&'a [u8]> {
        if self.kind != NodeKind::Created {
            return None;
        }
        let tail = self.tail();
        let tail = match self.uuid_bytes() {
            Some(_) => tail.get(..tail.len() - 16).unwrap_or_default(),
            None => tail,
        };
        (!tail.is_empty()).then(|| trim_nul(tail))
    }

    /// The 16 stored bytes of the UUID (Maya 2016 and later; four little-endian words).
    pub fn uuid_bytes(&self) -> Option<&'a [u8]> {
        if self.kind != NodeKind::Created {
            return None;
        }
        let tail = self.tail();
        // Since Maya 2016 the last 16 bytes are the UUID: after the parent's NUL, or alone
        // when flag 0x80 says the node has no parent.
        let has = match tail.len() {
            16 => self.flags & 0x80 != 0,
            n if n > 16 => tail.get(n - 17) == Some(&0),
            _ => false,
        };
        if has {
            tail.get(tail.len() - 16..)
        } else {
            None
        }
    }

    /// True when the node has a UUID.
    pub fn has_uuid(&self) -> bool {
        self.uuid_bytes().is_some()
    }

    /// The UUID as Maya prints it (`rename -uid`), Maya 2016 and later.
    pub fn uuid_text(&self) -> Option<String> {
        self.uuid_bytes().map(uuid_text)
    }

    /// Offset of the `CREA` / `SLCT` chunk.
    pub fn head_chunk(&self) -> u64 {
        self.offset + u64::from(self.head_at)
    }

    /// The name as text (names are ASCII in practice; other bytes decode as Latin-1).
    pub fn name_text(&self) -> String {
        latin1(self.name())
    }

    pub fn parent_text(&self) -> Option<String> {
        self.parent().map(latin1)
    }

    /// `head` after the name and its NUL.
    fn tail(&self) -> &'a [u8] {
        self.head
            .get(self.name_len as usize + 1..)
            .unwrap_or_default()
    }
}

/// Text of name bytes: UTF-8, or Latin-1 when they are not UTF-8.
pub fn latin1(b: &[u8]) -> String {
    match std::str::from_utf8(b) {
        Ok(s) => s.to_string(),
        Err(_) => b.iter().map(|&c| c as char).collect(),
    }
}

/// One attribute chunk of a node: `plug NUL, flags, payload`.
#[derive(Debug, Clone, Copy)]
pub struct AttrChunk<'a> {
    /// Offset of the chunk header.
    pub offset: u64,
    pub tag: Tag,
    /// The plug as written (`t`, `uvst[0].uvsp[0:32]`); for `ATTR` chunks the
    /// definition's type code.
    pub plug: &'a [u8],
    /// Bit 0x01 locked, 0x04 keyable, 0x08 the multi's size is written, 0x10 in the
    /// channel box, 0x20 a value is written (see the module docs).
    pub flags: u8,
    pub payload: &'a [u8],
    /// File offset of the payload.
    pub payload_offset: u64,
}

impl<'a> AttrChunk<'a> {
    pub fn kind(&self) -> ChunkKind {
        ChunkKind::of(self.tag)
    }

    pub fn plug_text(&self) -> String {
        latin1(self.plug)
    }

    pub fn locked(&self) -> bool {
        self.flags & 0x01 != 0
    }

    pub fn keyable(&self) -> bool {
        self.flags & 0x04 != 0
    }

    pub fn channel_box(&self) -> bool {
        self.flags & 0x10 != 0
    }
}

/// `connectAttr src dst [-na]` (a `CWFL` chunk).
#[derive(Debug, Clone)]
pub struct Connection<'a> {
    pub offset: u64,
    /// Bit 0: `-na` (next available).
    pub flags: u8,
    pub source: &'a [u8],
    pub destination: &'a [u8],
}

impl Connection<'_> {
    pub fn next_available(&self) -> bool {
        self.flags & 0x01 != 0
    }
}

/// `relationship "name" node plugs...` (a `RELA` chunk).
#[derive(Debug, Clone)]
pub struct Relationship<'a> {
    pub offset: u64,
    pub name: &'a [u8],
    pub node: &'a [u8],
    pub plugs: Vec<&'a [u8]>,
}

/// An extra DAG parent (`parent -add`): a `PRNT` chunk in a `PING` group.
#[derive(Debug, Clone)]
pub struct Instance<'a> {
    pub offset: u64,
    /// The `PRNT` flags byte as written.
    pub flags: u8,
    /// The instanced node, by DAG path (`|pCube1|pCubeShape1`).
    pub child: &'a [u8],
    /// The additional parent.
    pub parent: &'a [u8],
}

/// The header group (`HEAD`) and the closing one.
#[derive(Debug, Clone, Default)]
pub struct Header<'a> {
    /// Every header chunk in file order: tag, payload, offset of the chunk.
    pub chunks: Vec<(Tag, &'a [u8], u64)>,
    /// Offset of the `HEAD` group's header (0 when the file has none).
    pub offset: u64,
}

impl<'a> Header<'a> {
    /// The text of the first chunk `tag` (without its NUL).
    pub fn text(&self, tag: &[u8; 4]) -> Option<&'a [u8]> {
        self.chunks
            .iter()
            .find(|c| &c.0 .0 == tag)
            .map(|c| trim_nul(c.1))
    }

    /// `VERS`: the Maya version that saved the file (`2018`, `2016 Extension 2`).
    pub fn version(&self) -> Option<String> {
        self.text(b"VERS").map(latin1)
    }

    /// `fileInfo` pairs (`FINF`: key NUL value NUL).
    pub fn file_info(&self) -> Vec<(&'a [u8], &'a [u8])> {
        self.chunks
            .iter()
            .filter(|c| &c.0 .0 == b"FINF")
            .map(|c| split_pair(c.1))
            .collect()
    }

    /// `requires` records (`PLUG`: plug-in NUL version NUL [flags as MEL text NUL]).
    pub fn requires(&self) -> Vec<Requires<'a>> {
        self.chunks
            .iter()
            .filter(|c| &c.0 .0 == b"PLUG")
            .map(|c| {
                let mut parts = c.1.split(|&b| b == 0);
                let plugin = parts.next().unwrap_or_default();
                let version = parts.next().unwrap_or_default();
                let flags = parts.next().unwrap_or_default();
                Requires {
                    plugin,
                    version,
                    flags,
                }
            })
            .collect()
    }

    /// The linear, angular and time units (`LUNI`, `AUNI`, `TUNI`) as written.
    pub fn units(&self) -> Units<'a> {
        (self.text(b"LUNI"), self.text(b"AUNI"), self.text(b"TUNI"))
    }
}

/// One `requires` statement of the header.
#[derive(Debug, Clone, Copy)]
pub struct Requires<'a> {
    pub plugin: &'a [u8],
    pub version: &'a [u8],
    /// `-nodeType "a" -dataType "b"` as MEL text (empty before Maya 2014).
    pub flags: &'a [u8],
}

impl Requires<'_> {
    /// The `-nodeType` names.
    pub fn node_types(&self) -> Vec<String> {
        quoted_after(self.flags, b"-nodeType")
    }

    /// The `-dataType` names.
    pub fn data_types(&self) -> Vec<String> {
        quoted_after(self.flags, b"-dataType")
    }
}

fn quoted_after(text: &[u8], flag: &[u8]) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = memchr::memmem::find(rest, flag) {
        rest = &rest[i + flag.len()..];
        let Some(q) = rest.iter().position(|&b| b == b'"') else {
            break;
        };
        let after = &rest[q + 1..];
        let Some(e) = after.iter().position(|&b| b == b'"') else {
            break;
        };
        out.push(latin1(&after[..e]));
        rest = &after[e..];
    }
    out
}

fn trim_nul(b: &[u8]) -> &[u8] {
    match memchr::memchr(0, b) {
        Some(i) => &b[..i],
        None => b,
    }
}

fn split_pair(b: &[u8]) -> (&[u8], &[u8]) {
    match memchr::memchr(0, b) {
        Some(i) => (&b[..i], trim_nul(&b[i + 1..])),
        None => (b, &[]),
    }
}

/// The offsets of a file's attribute chunks: 32-bit in files below 4 GiB, 64-bit above.
#[derive(Debug, Clone)]
pub enum ChunkOffsets {
    Narrow(Vec<u32>),
    Wide(Vec<u64>),
}

impl ChunkOffsets {
    /// Empty, of the width a file of `len` bytes needs.
    fn for_file(len: usize) -> ChunkOffsets {
        if u32::try_from(len).is_ok() {
            ChunkOffsets::Narrow(Vec::new())
        } else {
            ChunkOffsets::Wide(Vec::new())
        }
    }

    pub fn len(&self) -> usize {
        match self {
            ChunkOffsets::Narrow(v) => v.len(),
            ChunkOffsets::Wide(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Offset `i`.
    pub fn get(&self, i: usize) -> Option<u64> {
        match self {
            ChunkOffsets::Narrow(v) => v.get(i).map(|&o| u64::from(o)),
            ChunkOffsets::Wide(v) => v.get(i).copied(),
        }
    }

    /// The offsets of indices `range` (those that exist).
    pub fn range(&self, range: Range<u32>) -> impl Iterator<Item = u64> + '_ {
        range.filter_map(move |i| self.get(i as usize))
    }

    /// Appends `offset` (below the file's length, so it fits the width), growing as
    /// [`grow`] does (`total`: the file's length).
    fn push(&mut self, offset: u64, total: u64) {
        match self {
            ChunkOffsets::Narrow(v) => {
                grow(v, offset, 0, total);
                v.push(offset as u32);
            }
            ChunkOffsets::Wide(v) => {
                grow(v, offset, 0, total);
                v.push(offset);
            }
        }
    }

    fn shrink_to_fit(&mut self) {
        match self {
            ChunkOffsets::Narrow(v) => v.shrink_to_fit(),
            ChunkOffsets::Wide(v) => v.shrink_to_fit(),
        }
    }
}

/// Makes room in a full `v` for the count its density so far projects for the part it
/// is filled from (`at` of `[from, total)` read), by at least a quarter: no doubling past
/// what the bytes present hold. Every element takes at least 8 of those bytes, so the
/// projection is bounded by them.
fn grow<T>(v: &mut Vec<T>, at: u64, from: u64, total: u64) {
    if v.len() < v.capacity() {
        return;
    }
    grow_full(v, at, from, total);
}

#[cold]
#[inline(never)]
fn grow_full<T>(v: &mut Vec<T>, at: u64, from: u64, total: u64) {
    let len = v.len() as u64;
    let done = at.saturating_sub(from).max(1);
    let projected = len.saturating_mul(total.saturating_sub(from)) / done;
    let extra = projected.saturating_sub(len).max(len / 4).max(16);
    v.reserve_exact(usize::try_from(extra).unwrap_or(16));
}

/// How far a one-pass reader ([`MbFile::parse_once`]) has let go of the file's pages.
#[derive(Debug, Default)]
struct Behind {
    on: bool,
    upto: AtomicU64,
}

/// The pages of at least this many bytes are let go of at once (a `madvise` call each:
/// 16 a MB, so the file's pages resident behind the reader stay below 64 KiB).
const RELEASE_STEP: u64 = 64 << 10;

/// Each release starts this far before where the last one ended, so that the page the
/// last one ended in (not wholly behind it then) goes too, for pages up to 64 KiB.
const RELEASE_OVERLAP: u64 = 64 << 10;

impl Behind {
    /// The reader is past `at`: the pages before it go (see [`crate::io::mmap::release`]),
    /// from a little before where the last release ended: each page is let go of about
    /// once, not the whole front of the file again at every step.
    fn pass(&self, data: &[u8], at: u64) {
        let upto = self.upto.load(Ordering::Relaxed);
        if !self.on || at < upto.saturating_add(RELEASE_STEP) {
            return;
        }
        self.upto.store(at, Ordering::Relaxed);
        let end = usize::try_from(at).unwrap_or(usize::MAX).min(data.len());
        let from = usize::try_from(upto.saturating_sub(RELEASE_OVERLAP)).unwrap_or(end);
        crate::io::mmap::release(data.get(from.min(end)..end).unwrap_or_default());
    }
}

impl Clone for Behind {
    fn clone(&self) -> Behind {
        Behind {
            on: self.on,
            upto: AtomicU64::new(self.upto.load(Ordering::Relaxed)),
        }
    }
}

/// A parsed Maya binary scene: structure and offsets over borrowed bytes.
#[derive(Debug, Clone)]
pub struct MbFile<'a> {
    data: &'a [u8],
    width: Width,
    pub header: Header<'a>,
    /// The closing `HEAD` group's chunks (`OBJN`, `INCL`, `BCSZ`).
    pub trailer: Header<'a>,
    pub nodes: Vec<MbNode<'a>>,
    /// Offsets of the attribute chunks of every node, node after node.
    pub chunk_offsets: ChunkOffsets,
    pub connections: Vec<Connection<'a>>,
    pub relationships: Vec<Relationship<'a>>,
    /// `parent -add` instances (`FOR* PING` groups with a `PRNT` chunk).
    pub instances: Vec<Instance<'a>>,
    /// Top-level groups and chunks the reader does not interpret, kept by offset:
    /// (offset, tag, group type).
    pub other: Vec<(u64, Tag, Option<Tag>)>,
    /// Things the reader met and could not interpret (unknown node type ids, chunks it
    /// does not know), located; never errors.
    pub problems: Vec<Diagnostic>,
    behind: Behind,
}

impl<'a> MbFile<'a> {
    /// Parses a Maya binary scene (already decompressed). Structural problems (a size
    /// past its parent, a truncated header, a chunk outside a node) are located errors.
    pub fn parse(data: &'a [u8]) -> Result<MbFile<'a>> {
        MbFile::parse_with(data, TypeIds::builtin())
    }

    /// [`MbFile::parse`] for a reader that goes through the file once, front to back
    /// (`mayaio convert`): when `data` is a guarded mapping ([`crate::io::Opener`]), the
    /// file's pages behind the parse, and behind [`MbFile::chunks`] of later nodes, are let
    /// go of as it goes ([`crate::io::mmap::release`]), so that the file's pages resident
    /// at once stay a window, not the file. The bytes read are the same.
    pub fn parse_once(data: &'a [u8]) -> Result<MbFile<'a>> {
        MbFile::parse_inner(data, TypeIds::builtin(), true)
    }

    /// [`MbFile::parse`] with a node type table (to report unknown ids).
    pub fn parse_with(data: &'a [u8], types: &TypeIds) -> Result<MbFile<'a>> {
        MbFile::parse_inner(data, types, false)
    }

    fn parse_inner(data: &'a [u8], types: &TypeIds, once: bool) -> Result<MbFile<'a>> {
        if !super::is_mb(data) {
            return Err(Error::format(
                0,
                "a Maya binary scene (FOR4/FOR8 group of type Maya)",
                crate::error::describe_bytes(data.get(..20).unwrap_or(data)),
            ));
        }
        let mut b = Builder {
            file: MbFile {
                data,
                width: Width::Bits32,
                header: Header::default(),
                trailer: Header::default(),
                nodes: Vec::new(),
                chunk_offsets: ChunkOffsets::for_file(data.len()),
                connections: Vec::new(),
                relationships: Vec::new(),
                instances: Vec::new(),
                other: Vec::new(),
                problems: Vec::new(),
                behind: Behind {
                    on: once,
                    upto: AtomicU64::new(0),
                },
            },
            first_connection: None,
            unknown: Default::default(),
            stack: Vec::new(),
            seen_head: false,
            error: None,
            types,
        };
        let walked = walk::walk(data, &WalkOptions::default(), &mut b);
        if let Some(e) = b.error {
            return Err(e);
        }
        b.count_unknown();
        let mut file = b.file;
        file.width = walked.width;
        file.nodes.shrink_to_fit();
        file.chunk_offsets.shrink_to_fit();
        file.connections.shrink_to_fit();
        file.relationships.shrink_to_fit();
        file.instances.shrink_to_fit();
        file.other.shrink_to_fit();
        file.problems.shrink_to_fit();
        // The reader of the nodes starts again from the front: the pages of the parse's
        // last step go too.
        file.behind.pass(data, u64::MAX);
        file.behind.upto.store(0, Ordering::Relaxed);
        if let Some(open) = file.nodes.last() {
            if open.chunks.end < file.chunk_offsets.len() as u32 {
                // Cannot happen: every chunk is assigned to the open node.
                return Err(Error::format(open.offset, "a node group", "stray chunks"));
            }
        }
        Ok(file)
    }

    pub fn bytes(&self) -> &'a [u8] {
        self.data
    }

    pub fn width(&self) -> Width {
        self.width
    }

    /// Ticks a second of the file's 64-bit time values (`TDUR`, `141120000` as Maya
    /// writes it); `None` when the header has none (time values are then 32-bit ticks).
    pub fn ticks_per_second(&self) -> Option<u64> {
        let t = self.header.text(b"TDUR")?;
        std::str::from_utf8(t).ok()?.trim().parse().ok()
    }

    /// The units the file's values are in (`LUNI`, `AUNI`, `TUNI`; Maya's defaults for
    /// any that is missing or unknown).
    pub fn units(&self) -> crate::units::Units {
        use crate::units::{AngularUnit, LinearUnit, TimeUnit, Units};
        let (l, a, t) = self.header.units();
        let d = Units::default();
        let s = |b: Option<&[u8]>| b.map(latin1).unwrap_or_default();
        Units {
            linear: LinearUnit::parse(&s(l)).unwrap_or(d.linear),
            angular: AngularUnit::parse(&s(a)).unwrap_or(d.angular),
            time: TimeUnit::parse(&s(t)).unwrap_or(d.time),
        }
    }

    /// True for 64-bit (`FOR8`, Maya 2014 and later) files.
    pub fn is_64_bit(&self) -> bool {
        self.width == Width::Bits64
    }

    /// The attribute chunks of a node.
    pub fn chunks<'s>(&'s self, node: &'s MbNode<'a>) -> impl Iterator<Item = AttrChunk<'a>> + 's {
        self.behind.pass(self.data, node.offset);
        self.chunk_offsets
            .range(node.chunks.clone())
            .filter_map(move |off| self.chunk_at(off))
    }

    /// The attribute chunk whose header is at `offset`.
    pub fn chunk_at(&self, offset: u64) -> Option<AttrChunk<'a>> {
        attr_chunk_at(self.data, self.width, offset)
    }

    /// Node by name (first match).
    pub fn node(&self, name: &str) -> Option<&MbNode<'a>> {
        self.nodes.iter().find(|n| n.name() == name.as_bytes())
    }

    /// The node type name of a node: its type id's, or for a selection of one of Maya's
    /// default nodes (`select -ne :time1`) that node's type; `None` for unknown ids and
    /// other selections.
    pub fn type_name<'t>(&self, node: &MbNode<'_>, types: &'t TypeIds) -> Option<&'t str> {
        match node.kind {
            NodeKind::Created => types.name(node.type_id),
            NodeKind::Selected => {
                let name = node.name();
                let name = name.strip_prefix(b":").unwrap_or(name);
                crate::names::defaults::default_node_type(name)
            }
        }
    }
}

/// The attribute chunk whose header is at `offset` of `bytes` (a file of `width`).
pub(crate) fn attr_chunk_at(bytes: &[u8], width: Width, offset: u64) -> Option<AttrChunk<'_>> {
    let raw = RawHeader::read(bytes, usize::try_from(offset).ok()?, width)?;
    let start = offset as usize + width.header_len();
    let end = start.checked_add(usize::try_from(raw.raw_size).ok()?)?;
    let data = bytes.get(start..end)?;
    Some(split_attr_data(raw.tag, offset, start as u64, data))
}

/// Splits an attribute chunk's data into plug, flags and payload (`offset`: the chunk
/// header's, `data_offset`: the data's).
pub fn split_attr_data(tag: Tag, offset: u64, data_offset: u64, data: &[u8]) -> AttrChunk<'_> {
    let nul = super::bytes::first_nul(data);
    let (plug, flags, payload, poff) = match nul {
        Some(i) if i + 1 < data.len() => (&data[..i], data[i + 1], &data[i + 2..], i + 2),
        Some(i) => (&data[..i], 0, &data[i + 1..], i + 1),
        None => (data, 0, &data[data.len()..], data.len()),
    };
    AttrChunk {
        offset,
        tag,
        plug,
        flags,
        payload,
        payload_offset: data_offset + poff as u64,
    }
}

struct Frame {
    type_tag: Tag,
    node: Option<usize>,
}

struct Builder<'a, 't> {
    file: MbFile<'a>,
    /// Offset of the first connection chunk (connections are projected from there).
    first_connection: Option<u64>,
    /// Per unknown node type id: its problem's index and how many nodes have it.
    unknown: rustc_hash::FxHashMap<Tag, (usize, u32)>,
    stack: Vec<Frame>,
    seen_head: bool,
    error: Option<Error>,
    types: &'t TypeIds,
}

impl<'a> Builder<'a, '_> {
    fn warn(&mut self, code: Code, offset: u64, msg: String) {
        if self.file.problems.len() < 1000 {
            self.file.problems.push(Diagnostic::new(
                Severity::Warning,
                code,
                Location::at(offset),
                msg,
            ));
        }
    }

    /// A node of type id `t`, which the table does not know: one problem per id, at its
    /// first node, counting the others ([`Builder::count_unknown`]).
    fn unknown_type(&mut self, t: Tag, offset: u64) {
        if let Some((_, n)) = self.unknown.get_mut(&t) {
            *n += 1;
            return;
        }
        let at = self.file.problems.len();
        let shown = super::type_ids::describe(t, self.types);
        self.warn(
            Code::MbUnknownTypeId,
            offset,
            format!("node type id {shown} is not in the type table; the node is kept as unknown"),
        );
        if self.file.problems.len() > at {
            self.unknown.insert(t, (at, 1));
        }
    }

    /// Each unknown type id's problem says how many nodes have the id.
    fn count_unknown(&mut self) {
        for (&t, &(at, n)) in &self.unknown {
            if n < 2 {
                continue;
            }
            if let Some(p) = self.file.problems.get_mut(at) {
                let shown = super::type_ids::describe(t, self.types);
                p.message = format!(
                    "node type id {shown} is not in the type table; its {n} nodes (the first here) are kept as unknown"
                );
            }
        }
    }

    fn fail(&mut self, offset: u64, expected: &str, found: String) -> Flow {
        self.error = Some(Error::format(offset, expected.to_string(), found));
        Flow::Stop
    }

    /// `CREA`: flags, name NUL, [parent NUL], [16-byte UUID].
    fn crea(&mut self, c: &Chunk<'a>, node: usize) -> Flow {
        let d = c.data;
        let Some((&flags, rest)) = d.split_first() else {
            return self.fail(
                c.data_offset,
                "CREA flags and a node name",
                "an empty CREA chunk".into(),
            );
        };
        let Some(n) = memchr::memchr(0, rest) else {
            return self.fail(
                c.data_offset + 1,
                "a NUL-terminated node name",
                "no NUL".into(),
            );
        };
        self.head(node, c, rest, n, flags)
    }

    /// Node `node`'s head chunk `c` read: `head` holds the name (`name_len` bytes) and,
    /// for `CREA`, what follows it.
    fn head(
        &mut self,
        node: usize,
        c: &Chunk<'a>,
        head: &'a [u8],
        name_len: usize,
        flags: u8,
    ) -> Flow {
        let Some(n) = self.file.nodes.get_mut(node) else {
            return Flow::Continue;
        };
        let (Ok(name_len), Ok(head_at)) = (
            u32::try_from(name_len),
            u32::try_from(c.header.offset.saturating_sub(n.offset)),
        ) else {
            let at = c.header.offset;
            return self.fail(at, "a node name below 4 GiB", "a larger one".into());
        };
        n.flags = flags;
        n.head = head;
        n.name_len = name_len;
        n.head_at = head_at;
        Flow::Continue
    }

    fn connection(&mut self, c: &Chunk<'a>) {
        let d = c.data;
        match &c.header.tag.0 {
            b"CWFL" => {
                let Some((&flags, rest)) = d.split_first() else {
                    self.warn(
                        Code::MbBadConnection,
                        c.header.offset,
                        "empty CWFL chunk".into(),
                    );
                    return;
                };
                let (src, dst) = split_pair(rest);
                if src.is_empty() || dst.is_empty() {
                    self.warn(
                        Code::MbBadConnection,
                        c.header.offset,
                        "CWFL without source and destination".into(),
                    );
                    return;
                }
                let at = c.header.offset;
                let from = *self.first_connection.get_or_insert(at);
                let total = self.file.data.len() as u64;
                grow(&mut self.file.connections, at, from, total);
                self.file.connections.push(Connection {
                    offset: c.header.offset,
                    flags,
                    source: src,
                    destination: dst,
                });
            }
            b"RELA" => match parse_rela(d) {
                Some((name, node, plugs)) => self.file.relationships.push(Relationship {
                    offset: c.header.offset,
                    name,
                    node,
                    plugs,
                }),
                None => self.warn(
                    Code::MbBadRelationship,
                    c.header.offset,
                    "RELA chunk that does not parse".into(),
                ),
            },
            _ => {
                let t = c.header.tag;
                self.warn(
                    Code::MbUnknownChunk,
                    c.header.offset,
                    format!("chunk {t} in a connection group"),
                );
            }
        }
    }
}

/// `name NUL node NUL count u32 plug NUL ...`: the relationship name, the node, a
/// big-endian count and that many plugs.
fn parse_rela(d: &[u8]) -> Option<Rela<'_>> {
    let n = d.iter().position(|&b| b == 0)?;
    let name = &d[..n];
    let rest = d.get(n + 1..)?;
    let m = rest.iter().position(|&b| b == 0)?;
    let node = &rest[..m];
    let rest = rest.get(m + 1..)?;
    let count = u32::from_be_bytes(rest.get(..4)?.try_into().ok()?) as usize;
    let mut plugs = Vec::with_capacity(count.min(rest.len()));
    let mut r = &rest[4..];
    for _ in 0..count {
        let e = r.iter().position(|&b| b == 0).unwrap_or(r.len());
        if e == 0 && r.is_empty() {
            return None;
        }
        plugs.push(&r[..e]);
        r = r.get(e + 1..).unwrap_or_default();
    }
    Some((name, node, plugs))
}

/// Maya's UUID text from its 16 stored bytes (four little-endian 32-bit words).
pub fn uuid_text(u: &[u8]) -> String {
    let w = |i: usize| u32::from_le_bytes([u[i], u[i + 1], u[i + 2], u[i + 3]]);
    let (a, b, c, d) = (w(0), w(4), w(8), w(12));
    format!(
        "{:08X}-{:04X}-{:04X}-{:04X}-{:04X}{:08X}",
        a,
        b >> 16,
        b & 0xffff,
        c >> 16,
        c & 0xffff,
        d
    )
}

impl<'a> Visitor<'a> for Builder<'a, '_> {
    fn group_start(&mut self, g: &GroupStart) -> Flow {
        let depth = self.stack.len();
        let mut node = None;
        if depth == 1 {
            let t = g.type_tag;
            if &t.0 == b"HEAD" {
                // First HEAD is the header, a later one the trailer.
                if self.seen_head {
                    self.file.trailer.offset = g.header.offset;
                } else {
                    self.file.header.offset = g.header.offset;
                }
            } else if &t.0 != b"CONS" && g.kind == crate::iff::GroupKind::Form {
                let kind = if &t.0 == b"SLCT" {
                    NodeKind::Selected
                } else {
                    NodeKind::Created
                };
                if kind == NodeKind::Created && self.types.get(t).is_none() {
                    self.unknown_type(t, g.header.offset);
                }
                let start = self.file.chunk_offsets.len() as u32;
                let total = self.file.data.len() as u64;
                grow(&mut self.file.nodes, g.header.offset, 0, total);
                self.file.nodes.push(MbNode::open(
                    kind,
                    g.header.offset,
                    g.declared_end.unwrap_or(g.content_offset),
                    t,
                    start,
                ));
                node = Some(self.file.nodes.len() - 1);
            } else if &t.0 != b"CONS" {
                self.file
                    .other
                    .push((g.header.offset, g.header.tag, Some(t)));
            }
        } else if depth == 0 && &g.type_tag.0 != b"Maya" {
            return self.fail(g.header.offset, "a Maya group", g.type_tag.text());
        }
        self.stack.push(Frame {
            type_tag: g.type_tag,
            node,
        });
        Flow::Continue
    }

    fn group_end(&mut self, g: &GroupEnd) -> Flow {
        if let Some(f) = self.stack.pop() {
            if &f.type_tag.0 == b"HEAD" && self.stack.len() == 1 {
                self.seen_head = true;
            }
            if self.stack.len() == 1 {
                self.file.behind.pass(self.file.data, g.start.header.offset);
            }
            if let Some(n) = f.node {
                if self.file.nodes[n].head_at == 0 {
                    let what = if self.file.nodes[n].kind == NodeKind::Selected {
                        "SLCT"
                    } else {
                        "CREA"
                    };
                    return self.fail(
                        g.start.header.offset,
                        &format!("a node group starting with {what}"),
                        "a group without it".into(),
                    );
                }
            }
        }
        Flow::Continue
    }

    fn chunk(&mut self, c: &Chunk<'a>) -> Flow {
        // Most chunks are attribute chunks of a node whose head is read: that path is kept
        // short (every other chunk: [`Builder::other_chunk`]).
        if let [_, Frame { node: Some(n), .. }] = self.stack[..] {
            if let Some(node) = self.file.nodes.get_mut(n).filter(|n| n.head_at != 0) {
                let total = self.file.data.len() as u64;
                self.file.chunk_offsets.push(c.header.offset, total);
                node.chunks.end = self.file.chunk_offsets.len() as u32;
                return Flow::Continue;
            }
        }
        self.other_chunk(c)
    }

    fn problem(&mut self, d: Diagnostic) -> Flow {
        if d.severity == Severity::Error {
            self.error = Some(Error::format(
                d.location.offset,
                "a well-formed Maya binary structure",
                d.message,
            ));
            Flow::Stop
        } else {
            self.file.problems.push(d);
            Flow::Continue
        }
    }
}

impl<'a> Builder<'a, '_> {
    /// A chunk that is not an attribute chunk of a node whose head is read.
    #[inline(never)]
    fn other_chunk(&mut self, c: &Chunk<'a>) -> Flow {
        let depth = self.stack.len();
        let frame = self.stack.last().map(|f| (f.type_tag, f.node));
        match (depth, frame) {
            (2, Some((t, None))) if &t.0 == b"HEAD" => {
                let target = if self.seen_head {
                    &mut self.file.trailer
                } else {
                    &mut self.file.header
                };
                target.chunks.push((c.header.tag, c.data, c.header.offset));
            }
            (2, Some((_, Some(n)))) => {
                let node = &self.file.nodes[n];
                if node.head_at == 0 {
                    let tag = c.header.tag;
                    match (node.kind, &tag.0) {
                        (NodeKind::Created, b"CREA") => return self.crea(c, n),
                        (NodeKind::Selected, b"SLCT") => {
                            let nm = trim_nul(c.data);
                            return self.head(n, c, nm, nm.len(), 0);
                        }
                        _ => {
                            // Not a node: a `parent -add` group (PING/PRNT) or one the
                            // reader does not know; kept by offset.
                            let group = self.file.nodes.pop().map_or(0, |g| g.offset);
                            let gtype = self.stack.last().map(|f| f.type_tag);
                            if let Some(f) = self.stack.last_mut() {
                                f.node = None;
                            }
                            if &tag.0 == b"PRNT" {
                                let mut parts =
                                    c.data.get(1..).unwrap_or_default().split(|&b| b == 0);
                                let child = parts.next().unwrap_or_default();
                                let parent = parts.next().unwrap_or_default();
                                self.file.instances.push(Instance {
                                    offset: c.header.offset,
                                    flags: c.data.first().copied().unwrap_or(0),
                                    child,
                                    parent,
                                });
                            } else {
                                self.warn(
                                    Code::MbUnknownGroup,
                                    group,
                                    format!(
                                        "group {} starting with chunk {tag}: kept, not interpreted",
                                        gtype.map(|t| t.text()).unwrap_or_default()
                                    ),
                                );
                            }
                            self.file.other.push((group, Tag::new(b"FOR4"), gtype));
                            return Flow::Continue;
                        }
                    }
                }
                let total = self.file.data.len() as u64;
                self.file.chunk_offsets.push(c.header.offset, total);
                self.file.nodes[n].chunks.end = self.file.chunk_offsets.len() as u32;
            }
            (3, Some((t, None))) if &t.0 == b"CONN" => self.connection(c),
            (2, Some((t, None))) if &t.0 == b"PING" => {}
            (1, _) => self.file.other.push((c.header.offset, c.header.tag, None)),
            _ => {
                let t = c.header.tag;
                self.warn(
                    Code::MbUnknownChunk,
                    c.header.offset,
                    format!("chunk {t} where the reader expects none"),
                );
            }
        }
        Flow::Continue
    }
}

/// The linear, angular and time units (`LUNI`, `AUNI`, `TUNI`) as written.
pub type Units<'a> = (Option<&'a [u8]>, Option<&'a [u8]>, Option<&'a [u8]>);

/// A relationship record: its name, the node and the plugs.
type Rela<'a> = (&'a [u8], &'a [u8], Vec<&'a [u8]>);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uuid_words_are_little_endian() {
        let b = [
            0x00, 0x79, 0xfa, 0xba, 0xb9, 0x9a, 0, 0, 0x2d, 0x4e, 0xa9, 0x5a, 0x29, 0x02, 0, 0,
        ];
        assert_eq!(uuid_text(&b), "BAFA7900-0000-9AB9-5AA9-4E2D00000229");
    }

    /// One `MbNode` a node of the file, kept whole until the end of a conversion: its
    /// size is most of `mayaio convert`'s heap on files of many small nodes (issue 11,
    /// "peak memory <= 1.5x the file"; 96 bytes and a UUID string before).
    #[test]
    fn a_node_takes_at_most_56_bytes() {
        assert!(std::mem::size_of::<MbNode<'_>>() <= 56);
    }

    #[test]
    fn name_parent_and_uuid_are_read_from_the_crea_bytes() {
        let uuid = [
            0x00, 0x79, 0xfa, 0xba, 0xb9, 0x9a, 0, 0, 0x2d, 0x4e, 0xa9, 0x5a, 0x29, 0x02, 0, 0,
        ];
        let t = Tag::new(b"TRNS");
        let node = |head: &'static [u8], name_len: u32, flags: u8| MbNode {
            head,
            name_len,
            head_at: 12,
            flags,
            ..MbNode::open(NodeKind::Created, 100, 200, t, 0)
        };
        let mut both = b"pCube1\0group1\0".to_vec();
        both.extend_from_slice(&uuid);
        let both: &'static [u8] = Box::leak(both.into_boxed_slice());
        let n = node(both, 6, 0);
        assert_eq!(n.name(), b"pCube1");
        assert_eq!(n.parent(), Some(&b"group1"[..]));
        assert_eq!(
            n.uuid_text().as_deref(),
            Some("BAFA7900-0000-9AB9-5AA9-4E2D00000229")
        );
        assert_eq!(n.head_chunk(), 112);
        let mut alone = b"persp\0".to_vec();
        alone.extend_from_slice(&uuid);
        let alone: &'static [u8] = Box::leak(alone.into_boxed_slice());
        let n = node(alone, 5, 0x80);
        assert_eq!((n.name(), n.parent()), (&b"persp"[..], None));
        assert!(n.has_uuid());
        // Without flag 0x80, 16 bytes after the name are a parent, not a UUID.
        let n = node(alone, 5, 0);
        assert!(!n.has_uuid());
        let n = node(b"top\0", 3, 0);
        assert_eq!(
            (n.name(), n.parent(), n.has_uuid()),
            (&b"top"[..], None, false)
        );
    }
}
