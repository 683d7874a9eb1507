//! A parsed structured file: every block of a byte slice, zero-copy, in a flat arena.

use std::ops::Range;

use std::io::{Seek, Write};
use std::sync::Arc;

use super::header::{SizeField, Width};
use super::tag::{GroupKind, Tag};
use super::walk::{self, Chunk, Flow, GroupEnd, GroupStart, Visitor, WalkOptions};
use super::writer::Writer;
use crate::error::{Diagnostic, Severity};

/// Index of a node in its [`Document`].
pub type NodeId = u32;

/// A block of the file.
#[derive(Debug, Clone)]
pub struct Node {
    pub tag: Tag,
    /// Offset of the block header.
    pub offset: u64,
    /// Bytes 4..8 of a 64-bit header.
    pub reserved: [u8; 4],
    /// The size field as interpreted.
    pub size_field: SizeField,
    /// The size field's raw value.
    pub raw_size: u64,
    pub depth: u32,
    pub parent: Option<NodeId>,
    /// Offset of the block after this one (past padding).
    pub next: u64,
    /// `GEND` (groups) or `EOVC` (fifo chunks) marker bytes.
    pub marker: Option<Range<u64>>,
    pub body: Body,
}

/// What a node holds.
#[derive(Debug, Clone)]
pub enum Body {
    Group {
        kind: GroupKind,
        align: u8,
        type_tag: Tag,
        /// From the first child to the end of the last one.
        content: Range<u64>,
        children: Vec<NodeId>,
    },
    Chunk {
        /// The data bytes.
        data: Range<u64>,
        /// Alignment inherited from the enclosing group.
        align: u8,
        /// Padding after the data (and marker).
        pad: Range<u64>,
    },
}

/// The block structure of a file without its bytes: shareable (`Arc`) so that bindings
/// can keep it beside the bytes they own and rebuild a [`Document`] view cheaply.
#[derive(Debug, Clone)]
pub struct Structure {
    width: Width,
    nodes: Vec<Node>,
    roots: Vec<NodeId>,
    warnings: Vec<Diagnostic>,
    source_len: usize,
}

/// A whole parsed file. Cheap to build: one node record per block, data is borrowed.
#[derive(Debug, Clone)]
pub struct Document<'a> {
    data: &'a [u8],
    s: Arc<Structure>,
}

/// Parses a structured file strictly: the first error-level problem is an error; warnings
/// (such as known-benign padding quirks) are kept in [`Document::warnings`].
pub fn parse(data: &[u8]) -> crate::Result<Document<'_>> {
    parse_with(data, &WalkOptions::default())
}

/// [`parse`] with options (forced width, depth limit).
pub fn parse_with<'a>(data: &'a [u8], options: &WalkOptions) -> crate::Result<Document<'a>> {
    let mut builder = Builder {
        nodes: Vec::new(),
        roots: Vec::new(),
        open: Vec::new(),
        warnings: Vec::new(),
        error: None,
    };
    let walked = walk::walk(data, options, &mut builder);
    if let Some(d) = builder.error {
        return Err(crate::Error::format(
            d.location.offset,
            "a well-formed IFF structure",
            d.message,
        ));
    }
    debug_assert!(!walked.stopped);
    Ok(Document {
        data,
        s: Arc::new(Structure {
            width: walked.width,
            nodes: builder.nodes,
            roots: builder.roots,
            warnings: builder.warnings,
            source_len: data.len(),
        }),
    })
}

struct Builder {
    nodes: Vec<Node>,
    roots: Vec<NodeId>,
    open: Vec<NodeId>,
    warnings: Vec<Diagnostic>,
    error: Option<Diagnostic>,
}

impl Builder {
    fn add(&mut self, node: Node) -> NodeId {
        let id = self.nodes.len() as NodeId;
        match self.open.last() {
            Some(&parent) => {
                if let Body::Group { children, .. } = &mut self.nodes[parent as usize].body {
                    children.push(id);
                }
            }
            None => self.roots.push(id),
        }
        self.nodes.push(node);
        id
    }
}

impl<'a> Visitor<'a> for Builder {
    fn group_start(&mut self, g: &GroupStart) -> Flow {
        let id = self.add(Node {
            tag: g.header.tag,
            offset: g.header.offset,
            reserved: g.header.reserved,
            size_field: g.header.size,
            raw_size: g.header.raw_size,
            depth: g.depth,
            parent: self.open.last().copied(),
            next: 0,
            marker: None,
            body: Body::Group {
                kind: g.kind,
                align: g.align,
                type_tag: g.type_tag,
                content: g.content_offset..g.content_offset,
                children: Vec::new(),
            },
        });
        self.open.push(id);
        Flow::Continue
    }

    fn group_end(&mut self, g: &GroupEnd) -> Flow {
        if let Some(id) = self.open.pop() {
            let node = &mut self.nodes[id as usize];
            node.next = g.next;
            node.marker = g.marker.clone();
            if let Body::Group { content, .. } = &mut node.body {
                content.end = g.content_end;
            }
        }
        Flow::Continue
    }

    fn chunk(&mut self, c: &Chunk<'a>) -> Flow {
        self.add(Node {
            tag: c.header.tag,
            offset: c.header.offset,
            reserved: c.header.reserved,
            size_field: c.header.size,
            raw_size: c.header.raw_size,
            depth: c.depth,
            parent: self.open.last().copied(),
            next: c.next,
            marker: c.marker.clone(),
            body: Body::Chunk {
                data: c.data_offset..c.data_offset + c.data.len() as u64,
                align: c.align,
                pad: c.pad.clone(),
            },
        });
        Flow::Continue
    }

    fn problem(&mut self, d: Diagnostic) -> Flow {
        if d.severity == Severity::Error {
            self.error = Some(d);
            Flow::Stop
        } else {
            self.warnings.push(d);
            Flow::Continue
        }
    }
}

/// A node together with its document, for convenient navigation.
#[derive(Clone, Copy)]
pub struct NodeRef<'d, 'a> {
    doc: &'d Document<'a>,
    id: NodeId,
}

impl<'a> Document<'a> {
    /// The structure, to keep beside the bytes (see [`Document::with_structure`]).
    pub fn structure(&self) -> Arc<Structure> {
        self.s.clone()
    }

    /// Rebuilds a view from bytes and the structure parsed from those same bytes; refuses
    /// bytes of another length.
    pub fn with_structure(data: &'a [u8], s: Arc<Structure>) -> crate::Result<Self> {
        if data.len() != s.source_len {
            return Err(crate::Error::Invalid(format!(
                "structure was parsed from {} bytes, not {}",
                s.source_len,
                data.len()
            )));
        }
        Ok(Document { data, s })
    }

    /// The bytes the document was parsed from.
    pub fn bytes(&self) -> &'a [u8] {
        self.data
    }

    pub fn width(&self) -> Width {
        self.s.width
    }

    /// Warnings found while parsing.
    pub fn warnings(&self) -> &[Diagnostic] {
        &self.s.warnings
    }

    /// Every node, in file order (parents before children).
    pub fn nodes(&self) -> &[Node] {
        &self.s.nodes
    }

    pub fn len(&self) -> usize {
        self.s.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.s.nodes.is_empty()
    }

    pub fn node(&self, id: NodeId) -> NodeRef<'_, 'a> {
        NodeRef { doc: self, id }
    }

    /// The top-level blocks (usually one FORM; nCache files have several).
    pub fn roots(&self) -> impl Iterator<Item = NodeRef<'_, 'a>> + '_ {
        self.s.roots.iter().map(move |&id| self.node(id))
    }

    /// Every node in file order.
    pub fn iter(&self) -> impl Iterator<Item = NodeRef<'_, 'a>> + '_ {
        (0..self.s.nodes.len() as NodeId).map(move |id| self.node(id))
    }

    /// Finds a node by a path of `/`-separated steps. Each step names a chunk tag or a
    /// group's tag or type, optionally with a 0-based `[index]` among the siblings it
    /// matches: `CIMG/TBHD`, `CIMG/TBMP/RGBA[3]`, `Maya/HEAD/VERS`, `MYCH[2]/DBLA`.
    pub fn find_path(&self, path: &str) -> crate::Result<NodeRef<'_, 'a>> {
        let mut candidates: Vec<NodeId> = self.s.roots.clone();
        let mut found: Option<NodeId> = None;
        for step in path.split('/').filter(|s| !s.is_empty()) {
            let (name, index) = parse_step(step)?;
            let matching: Vec<NodeId> = candidates
                .iter()
                .copied()
                .filter(|&id| self.node(id).matches(name))
                .collect();
            let Some(&id) = matching.get(index) else {
                return Err(crate::Error::Invalid(format!(
                    "no block matches step '{step}' of '{path}' ({} candidates named {name})",
                    matching.len()
                )));
            };
            found = Some(id);
            candidates = self.node(id).child_ids().to_vec();
        }
        found
            .map(|id| self.node(id))
            .ok_or_else(|| crate::Error::Invalid(format!("empty block path '{path}'")))
    }
}

fn parse_step(step: &str) -> crate::Result<(&str, usize)> {
    match step.split_once('[') {
        None => Ok((step, 0)),
        Some((name, rest)) => {
            let idx = rest
                .strip_suffix(']')
                .and_then(|n| n.parse::<usize>().ok())
                .ok_or_else(|| crate::Error::Invalid(format!("bad index in path step '{step}'")))?;
            Ok((name, idx))
        }
    }
}

impl<'d, 'a> NodeRef<'d, 'a> {
    pub fn id(&self) -> NodeId {
        self.id
    }

    pub fn raw(&self) -> &'d Node {
        &self.doc.s.nodes[self.id as usize]
    }

    pub fn document(&self) -> &'d Document<'a> {
        self.doc
    }

    pub fn tag(&self) -> Tag {
        self.raw().tag
    }

    pub fn offset(&self) -> u64 {
        self.raw().offset
    }

    pub fn depth(&self) -> u32 {
        self.raw().depth
    }

    pub fn is_group(&self) -> bool {
        matches!(self.raw().body, Body::Group { .. })
    }

    pub fn group_kind(&self) -> Option<GroupKind> {
        match &self.raw().body {
            Body::Group { kind, .. } => Some(*kind),
            Body::Chunk { .. } => None,
        }
    }

    /// A group's type (`CIMG`, `TBMP`, `Maya`); `None` for chunks.
    pub fn type_tag(&self) -> Option<Tag> {
        match &self.raw().body {
            Body::Group { type_tag, .. } => Some(*type_tag),
            Body::Chunk { .. } => None,
        }
    }

    /// A group's own alignment, or the alignment a chunk inherits.
    pub fn align(&self) -> u8 {
        match &self.raw().body {
            Body::Group { align, .. } | Body::Chunk { align, .. } => *align,
        }
    }

    /// The size the header declares, or for unknown sizes the size the block turned out
    /// to have (type and children for groups; data for chunks).
    pub fn size(&self) -> u64 {
        let n = self.raw();
        if let SizeField::Known(s) = n.size_field {
            return s;
        }
        match &n.body {
            Body::Group { content, .. } => {
                n.marker.as_ref().map_or(content.end, |m| m.end) - (content.start - 4)
            }
            Body::Chunk { data, .. } => data.end - data.start,
        }
    }

    /// A chunk's data (empty for groups).
    pub fn data(&self) -> &'a [u8] {
        match &self.raw().body {
            Body::Chunk { data, .. } => &self.doc.data[data.start as usize..data.end as usize],
            Body::Group { .. } => &[],
        }
    }

    /// Offset of a chunk's data, or of a group's first child.
    pub fn data_offset(&self) -> u64 {
        match &self.raw().body {
            Body::Chunk { data, .. } => data.start,
            Body::Group { content, .. } => content.start,
        }
    }

    /// The whole block's bytes, header to padding.
    pub fn block_bytes(&self) -> &'a [u8] {
        let n = self.raw();
        &self.doc.data[n.offset as usize..n.next as usize]
    }

    pub fn parent(&self) -> Option<NodeRef<'d, 'a>> {
        self.raw().parent.map(|p| self.doc.node(p))
    }

    fn child_ids(&self) -> &'d [NodeId] {
        match &self.raw().body {
            Body::Group { children, .. } => children,
            Body::Chunk { .. } => &[],
        }
    }

    pub fn children(&self) -> impl Iterator<Item = NodeRef<'d, 'a>> + 'd {
        let doc = self.doc;
        self.child_ids().iter().map(move |&id| doc.node(id))
    }

    /// True when a path step `name` names this node: its tag, or a group's type.
    pub fn matches(&self, name: &str) -> bool {
        let t = Tag::parse(name);
        t == Some(self.tag()) || (t.is_some() && t == self.type_tag())
    }

    /// The first child chunk or group with this tag (or group type).
    pub fn find(&self, tag: Tag) -> Option<NodeRef<'d, 'a>> {
        self.children()
            .find(|c| c.tag() == tag || c.type_tag() == Some(tag))
    }

    /// Every child with this tag (or group type).
    pub fn find_all(&self, tag: Tag) -> impl Iterator<Item = NodeRef<'d, 'a>> + 'd {
        self.children()
            .filter(move |c| c.tag() == tag || c.type_tag() == Some(tag))
    }

    /// The path of this node in [`Document::find_path`] syntax.
    pub fn path(&self) -> String {
        let mut steps = Vec::new();
        let mut cur = Some(*self);
        while let Some(n) = cur {
            let name = n.type_tag().unwrap_or(n.tag());
            let siblings: Vec<NodeRef> = match n.parent() {
                Some(p) => p.children().collect(),
                None => n.doc.roots().collect(),
            };
            let index = siblings
                .iter()
                .take_while(|s| s.id != n.id)
                .filter(|s| s.tag() == name || s.type_tag() == Some(name))
                .count();
            let text = name.text();
            steps.push(if index == 0 {
                text
            } else {
                format!("{text}[{index}]")
            });
            cur = n.parent();
        }
        steps.reverse();
        steps.join("/")
    }
}

impl std::fmt::Debug for NodeRef<'_, '_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "NodeRef({} {} @{})", self.id, self.tag(), self.offset())
    }
}

impl Document<'_> {
    /// True when some block has an unknown size (a fifo or unfinished file).
    pub fn has_unknown_sizes(&self) -> bool {
        self.s.nodes.iter().any(|n| n.size_field.known().is_none())
    }

    /// Writes every block through `w`. Group sizes of known-size groups are recomputed by
    /// the writer (back-patched on seekable outputs); header reserved bytes, padding and
    /// end markers are copied, so a well-formed file comes back byte for byte.
    pub fn write_to<W: Write + Seek>(&self, w: &mut Writer<W>) -> crate::Result<()> {
        for &root in &self.s.roots {
            self.write_node(root, w)?;
        }
        Ok(())
    }

    fn write_node<W: Write + Seek>(&self, id: NodeId, w: &mut Writer<W>) -> crate::Result<()> {
        let n = &self.s.nodes[id as usize];
        w.set_reserved(n.reserved);
        let bytes = |r: &Range<u64>| &self.data[r.start as usize..r.end as usize];
        match &n.body {
            Body::Group {
                type_tag,
                children,
                content,
                ..
            } => {
                let body_end = n.marker.as_ref().map_or(content.end, |m| m.end);
                w.set_padding_verbatim(bytes(&(body_end..n.next.max(body_end))));
                match (n.size_field, w.is_fifo()) {
                    (SizeField::Known(size), true) => {
                        w.begin_group_sized(n.tag, *type_tag, size)?
                    }
                    (SizeField::Known(_), false) => w.begin_group(n.tag, *type_tag)?,
                    (special, _) => {
                        w.set_unknown_size(special, n.raw_size);
                        w.begin_group(n.tag, *type_tag)?
                    }
                }
                for &child in children {
                    self.write_node(child, w)?;
                }
                match &n.marker {
                    Some(m) => w.end_group_with_marker(bytes(m)),
                    None => w.end_group(),
                }
            }
            Body::Chunk { data, pad, .. } => {
                w.set_padding_verbatim(bytes(pad));
                match &n.marker {
                    Some(m) => {
                        w.set_unknown_size(n.size_field, n.raw_size);
                        w.begin_chunk(n.tag)?;
                        w.write(bytes(data))?;
                        w.end_chunk_with_marker(bytes(m))
                    }
                    None => w.chunk(n.tag, bytes(data)),
                }
            }
        }
    }

    /// The document re-written: through a seekable memory writer, or a fifo writer when
    /// the file has blocks of unknown size.
    pub fn to_bytes(&self) -> crate::Result<Vec<u8>> {
        if self.has_unknown_sizes() {
            let mut w = Writer::fifo(Vec::new(), self.s.width);
            self.write_to(&mut w)?;
            Ok(w.finish()?.0)
        } else {
            let mut w = Writer::memory(self.s.width);
            self.write_to(&mut w)?;
            w.into_bytes()
        }
    }
}
