//! Maya binary to Maya ASCII: the same scene as `.ma` text in Maya's section order and
//! statement style, written straight from the parsed chunks into one buffer — header,
//! `requires`, `currentUnit`, `fileInfo`, every node block (`createNode`/`select -ne`, its
//! `rename -uid`, `addAttr` and `setAttr` lines), `parent -add` instances, script nodes,
//! `connectAttr`, `relationship`, the footer. Statements are rendered by the library's one
//! statement writer ([`crate::ascii::format::StmtWriter`]) and values by its one setAttr
//! renderer ([`crate::ascii::value::set_attr_into`]); nothing is formatted and parsed again.
//! What `.ma` cannot carry from the file, or what the reader keeps opaque, is listed in the
//! [`ConvertReport`], never dropped silently.

use crate::diagnostic::Code;
use std::collections::BTreeMap;

use rustc_hash::FxHashMap;

use crate::ascii::format::{Stmt, Style, Token, Value as Arg};
use crate::ascii::header::Header;
use crate::ascii::value::write::{Drain, DrainFn};
use crate::ascii::value::{set_attr_into, ByteSink, PlugPath, StmtSink, WriteOptions};
use crate::error::{Diagnostic, Location, Result, Severity};
use crate::schema::{AttrDef, Schema};
use crate::value::plug::{Index, Segment};
use crate::value::Value;

use super::file::{AttrChunk, MbFile, NodeKind};
use super::type_ids::TypeIds;
use super::value::{self, ValueContext};

/// What a conversion wrote and what it could not.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct ConvertReport {
    pub nodes: usize,
    pub values: usize,
    pub connections: usize,
    /// Chunks not written, by tag (geometry and plug-in data kept opaque by the reader,
    /// `addAttr` definitions), with counts.
    pub skipped: BTreeMap<String, usize>,
    /// Every problem, located in the .mb.
    pub problems: Vec<Diagnostic>,
}

impl ConvertReport {
    /// True when everything in the file was written.
    pub fn is_complete(&self) -> bool {
        self.skipped.is_empty() && self.problems.is_empty()
    }

    fn skip(&mut self, what: String, offset: u64, message: String) {
        *self.skipped.entry(what).or_default() += 1;
        if self.problems.len() < 1000 {
            self.problems.push(Diagnostic::new(
                Severity::Warning,
                Code::MbNotConverted,
                Location::at(offset),
                message,
            ));
        }
    }
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The `.ma` text being written: statements in Maya's style, one per line, node members
/// indented by a tab; handed to `drain` (when there is one: [`to_ma_into`]) between
/// statements whenever it holds [`FLUSH_AT`] bytes or more.
struct Out<'d> {
    bytes: Vec<u8>,
    style: Style,
    drain: Option<&'d mut DrainFn<'d>>,
}

impl Out<'_> {
    fn new(bytes: Vec<u8>) -> Self {
        Out {
            bytes,
            style: Style::default(),
            drain: None,
        }
    }

    /// A statement sink over the text, each statement after `indent`, draining it.
    fn sink(&mut self, indent: &'static [u8]) -> ByteSink<'_, '_> {
        let drain = self
            .drain
            .as_deref_mut()
            .map(|to| Drain { at: FLUSH_AT, to });
        ByteSink::new(&mut self.bytes, &self.style, indent).draining(drain)
    }

    /// Hands the text on when it holds `at` bytes or more.
    fn drain_at(&mut self, at: usize) {
        if let Some(d) = &mut self.drain {
            if self.bytes.len() >= at {
                d(&mut self.bytes);
            }
        }
    }

    fn stmt(&mut self, s: &Stmt) {
        s.write_into(&mut self.bytes, &self.style);
        self.bytes.push(b'\n');
    }

    fn member(&mut self, s: &Stmt) {
        self.bytes.push(b'\t');
        self.stmt(s);
    }
}

/// The attribute definitions of one node type's plugs, looked up once per attribute
/// path (names only: `vclr.vfcl.vfcr` for every `vclr[i].vfcl[j].vfcr`).
type Definitions<'s> = FxHashMap<Box<[u8]>, Option<&'s AttrDef>>;

fn definition<'s>(
    defs: &mut Definitions<'s>,
    names: &[u8],
    ctx: &ValueContext<'s>,
) -> Option<&'s AttrDef> {
    if let Some(d) = defs.get(names) {
        return *d;
    }
    let d = ctx
        .node_type
        .zip(std::str::from_utf8(names).ok())
        .and_then(|(t, n)| ctx.schema.attribute(t, n));
    defs.insert(names.into(), d);
    d
}

/// The plug of an attribute chunk as a path into `path` (its segments reused), and its
/// names without indices into `names`. One pass over the bytes of what Maya writes (`t`,
/// `vclr[3].vfcl[0].vfcr`, `uvst[0].uvsp[0:32]`); anything else goes through
/// [`PlugPath::parse`]. False when the plug does not parse.
fn chunk_plug(plug: &[u8], names: &mut Vec<u8>, path: &mut PlugPath) -> bool {
    names.clear();
    path.node = None;
    let Ok(plug) = std::str::from_utf8(plug) else {
        return false;
    };
    if fast_plug(plug, names, &mut path.segments) {
        return true;
    }
    names.clear();
    let Ok(p) = PlugPath::parse(&format!(".{plug}")) else {
        return false;
    };
    *path = p;
    for (i, s) in path.segments.iter().enumerate() {
        if i > 0 {
            names.push(b'.');
        }
        names.extend_from_slice(s.name.as_bytes());
    }
    true
}

/// The segments of a plug as Maya writes it (names of ASCII letters, digits and `_`, up to
/// 3 decimal indices or ranges each), written over `segments`, and its names joined by `.`
/// appended to `names`; false for anything else (both then hold a part of it).
fn fast_plug(plug: &str, names: &mut Vec<u8>, segments: &mut Vec<Segment>) -> bool {
    let mut n = 0;
    let mut rest = plug;
    loop {
        let end = rest
            .bytes()
            .position(|b| !(b.is_ascii_alphanumeric() || b == b'_'))
            .unwrap_or(rest.len());
        // Split at an ASCII byte: a character boundary.
        let (name, tail) = rest.split_at(end);
        let mut tail = tail.as_bytes();
        if name.is_empty() {
            return false;
        }
        if n > 0 {
            names.push(b'.');
        }
        names.extend_from_slice(name.as_bytes());
        if n == segments.len() {
            segments.push(Segment {
                name: String::new(),
                indices: Vec::new(),
            });
        }
        let Some(seg) = segments.get_mut(n) else {
            return false;
        };
        seg.name.clear();
        seg.name.push_str(name);
        seg.indices.clear();
        while let Some(r) = tail.strip_prefix(b"[") {
            let Some(close) = r.iter().position(|&b| b == b']') else {
                return false;
            };
            let (inner, after) = r.split_at(close);
            let index = match inner.iter().position(|&b| b == b':') {
                Some(c) => match (number(&inner[..c]), number(&inner[c + 1..])) {
                    (Some(a), Some(b)) if a <= b => Index::Range(a, b),
                    _ => return false,
                },
                None => match number(inner) {
                    Some(i) => Index::Single(i),
                    None => return false,
                },
            };
            if seg.indices.len() == 3 {
                return false;
            }
            seg.indices.push(index);
            tail = after.get(1..).unwrap_or_default();
        }
        n += 1;
        match tail.split_first() {
            None => break,
            // After the ASCII `.`: a character boundary.
            Some((b'.', _)) => rest = rest.get(rest.len() - tail.len() + 1..).unwrap_or_default(),
            Some(_) => return false,
        }
    }
    segments.truncate(n);
    true
}

/// A decimal index as Maya writes it (digits only).
fn number(b: &[u8]) -> Option<u64> {
    if b.is_empty() || b.len() > 19 || !b.iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(b.iter().fold(0u64, |n, &d| n * 10 + u64::from(d - b'0')))
}

/// Converts a parsed `.mb` to `.ma` bytes named `name` (the `//Name:` line).
pub fn to_ma(
    file: &MbFile<'_>,
    name: &str,
    schema: &Schema,
    types: &TypeIds,
) -> Result<(Vec<u8>, ConvertReport)> {
    // The .ma is about the size of the .mb (numbers as text, no chunk headers). Reserving
    // more costs resident memory (2 MB more at twice the file, huge pages), growing once
    // is a cheap remap.
    // Kept whole: nothing to hand on before the end.
    let mut out = Out::new(Vec::with_capacity(file.bytes().len() + 4096));
    let report = convert(file, name, schema, types, &mut out);
    Ok((out.bytes, report))
}

/// Bytes of `.ma` text gathered before they go to the writer of [`to_ma_into`] (the
/// buffer of [`crate::io::Output`]'s file: a piece this size is written through).
const FLUSH_AT: usize = 64 * 1024;

/// [`to_ma`] written to `writer` as it is made (a file: [`crate::io::Output`]), in
/// pieces of about `FLUSH_AT` bytes (never inside a statement), so the whole text, or a
/// whole mesh's, is never held.
pub fn to_ma_into<W: std::io::Write + ?Sized>(
    file: &MbFile<'_>,
    name: &str,
    schema: &Schema,
    types: &TypeIds,
    writer: &mut W,
) -> Result<ConvertReport> {
    // The first write error; nothing is written after it.
    let mut failed = None;
    let mut write = |b: &mut Vec<u8>| {
        if failed.is_none() {
            failed = writer.write_all(b).err();
        }
        b.clear();
    };
    let mut out = Out::new(Vec::with_capacity(FLUSH_AT + FLUSH_AT / 4));
    out.drain = Some(&mut write);
    let report = convert(file, name, schema, types, &mut out);
    out.drain_at(0);
    drop(out);
    match failed {
        Some(e) => Err(crate::Error::io(name, e)),
        None => Ok(report),
    }
}

/// What [`to_ma`] and [`to_ma_into`] share: the text made into `out` (and drained from
/// it, see [`Out`]).
fn convert(
    file: &MbFile<'_>,
    name: &str,
    schema: &Schema,
    types: &TypeIds,
    out: &mut Out<'_>,
) -> ConvertReport {
    let mut report = ConvertReport::default();
    write_head(file, name, out);
    let units = file.units();
    let ticks = file.ticks_per_second();
    // Script nodes go after every other node, in their own section.
    let mut scripts = Out::new(Vec::new());
    let mut defs: FxHashMap<u32, Definitions<'_>> = FxHashMap::default();
    let mut scratch = Scratch::default();
    for node in &file.nodes {
        let type_name = file.type_name(node, types);
        let script = type_name == Some("script");
        let w = if script { &mut scripts } else { &mut *out };
        match node.kind {
            NodeKind::Created => {
                let t = created_type(&mut report, node, type_name, types);
                let mut s = w.sink(b"");
                s.begin("createNode");
                s.arg(Token::Word(t));
                if node.shared() {
                    s.flag("s", &[]);
                }
                s.flag("n", &[Token::Str(node.name)]);
                if let Some(p) = node.parent {
                    s.flag("p", &[Token::Str(p)]);
                }
                s.end();
                if let Some(u) = &node.uuid {
                    let mut s = w.sink(b"\t");
                    s.begin("rename");
                    s.flag("uid", &[Token::Str(u.as_bytes())]);
                    s.end();
                }
            }
            NodeKind::Selected => {
                w.stmt(
                    &Stmt::new("select")
                        .switch("ne")
                        .arg(Arg::Word(text(node.name))),
                );
            }
        }
        report.nodes += 1;
        let ctx = value_context(schema, type_name, &units, ticks);
        let defs = defs.entry(u32::from_be_bytes(node.type_id.0)).or_default();
        for c in file.chunks(node) {
            let w = if script { &mut scripts } else { &mut *out };
            node_value(w, &mut report, defs, &mut scratch, node, &c, &ctx);
            out.drain_at(FLUSH_AT);
        }
    }
    for i in &file.instances {
        out.stmt(
            &Stmt::new("parent")
                .switch("s")
                .switch("nc")
                .switch("r")
                .switch("add")
                .arg(Arg::Str(i.child.to_vec()))
                .arg(Arg::Str(i.parent.to_vec())),
        );
    }
    out.drain_at(0);
    out.bytes.extend_from_slice(&scripts.bytes);
    drop(scripts);
    out.drain_at(0);
    let mut sink = out.sink(b"");
    for c in &file.connections {
        sink.begin("connectAttr");
        sink.arg(Token::Str(c.source));
        sink.arg(Token::Str(c.destination));
        if c.next_available() {
            sink.flag("na", &[]);
        }
        sink.end();
        report.connections += 1;
    }
    for r in &file.relationships {
        let mut s = Stmt::new("relationship")
            .arg(Arg::Str(r.name.to_vec()))
            .arg(Arg::Str(r.node.to_vec()));
        for p in &r.plugs {
            s = s.arg(Arg::Str(p.to_vec()));
        }
        out.stmt(&s);
        out.drain_at(FLUSH_AT);
    }
    skip_other_groups(file, &mut report);
    out.bytes
        .extend_from_slice(format!("// End of {name}\n").as_bytes());
    report
}

/// The `.ma` text before the first node: the header comments, `requires`, `currentUnit`,
/// `fileInfo` (the scene's direct loader reads these statements as the `.ma` reader does).
pub(crate) fn head_text(file: &MbFile<'_>, name: &str) -> Vec<u8> {
    let mut out = Out::new(Vec::new());
    write_head(file, name, &mut out);
    out.bytes
}

fn write_head(file: &MbFile<'_>, name: &str, out: &mut Out<'_>) {
    let version = file.header.version().unwrap_or_else(|| "2018".into());
    let header = Header {
        version: Some(version.clone()),
        name: Some(name.to_string()),
        last_modified: file.header.text(b"CHNG").map(text),
        codeset: Some("UTF-8".to_string()),
        has_signature: true,
    };
    out.bytes.extend_from_slice(&header.to_lines(b"\n"));
    out.bytes.push(b'\n');
    out.stmt(
        &Stmt::new("requires")
            .arg(Arg::Word("maya".into()))
            .arg(version.as_str()),
    );
    for r in file.header.requires() {
        out.bytes.extend_from_slice(b"requires ");
        if !r.flags.is_empty() {
            out.bytes.extend_from_slice(r.flags.trim_ascii());
            out.bytes.push(b' ');
        }
        crate::ascii::text::quote_into(r.plugin, &mut out.bytes);
        out.bytes.push(b' ');
        crate::ascii::text::quote_into(r.version, &mut out.bytes);
        out.bytes.extend_from_slice(b";\n");
    }
    let units = file.units();
    out.stmt(
        &Stmt::new("currentUnit")
            .flag("l", [Arg::Word(long_linear(units.linear).into())])
            .flag("a", [Arg::Word(long_angular(units.angular).into())])
            .flag("t", [Arg::Word(units.time.name().to_string())]),
    );
    for (k, v) in file.header.file_info() {
        out.stmt(
            &Stmt::new("fileInfo")
                .arg(Arg::Str(k.to_vec()))
                .arg(Arg::Str(v.to_vec())),
        );
    }
}

/// The type a created node is written with: its name, or `unknown` (reported) for a type
/// id the table does not know.
fn created_type<'t>(
    report: &mut ConvertReport,
    node: &super::MbNode<'_>,
    type_name: Option<&'t str>,
    types: &TypeIds,
) -> &'t str {
    match type_name {
        Some(t) => t,
        None => {
            report.skip(
                format!("node type {}", node.type_id.hex()),
                node.offset,
                format!("node {} has type id {} that the type table does not know: written as an unknown node", node.name_text(), super::type_ids::describe(node.type_id, types)),
            );
            "unknown"
        }
    }
}

fn value_context<'s>(
    schema: &'s Schema,
    node_type: Option<&'s str>,
    units: &'s crate::units::Units,
    ticks: Option<u64>,
) -> ValueContext<'s> {
    ValueContext {
        schema,
        node_type,
        units,
        encoding: encoding_rs::UTF_8,
        ticks,
    }
}

/// Top-level blocks the reader does not interpret (instance `PING` groups aside): reported.
fn skip_other_groups(file: &MbFile<'_>, report: &mut ConvertReport) {
    for &(offset, tag, gtype) in &file.other {
        if gtype.is_some_and(|t| &t.0 == b"PING") {
            continue;
        }
        report.skip(
            format!("group {}", gtype.map_or(tag.text(), |t| t.text())),
            offset,
            "a top-level block the reader does not interpret: not written".into(),
        );
    }
}

/// What a statement of a node's block in the `.ma` form is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Member {
    /// `addAttr` (a dynamic attribute definition).
    AddAttr,
    /// `setAttr`.
    SetAttr,
}

/// The statements the `.ma` form gives each node, found by the same decisions as
/// [`to_ma`] without writing any text: the members of every node in `file.nodes` order
/// (`ends[i]` is where node `i`'s end in `members`), and the same report [`to_ma`] gives.
pub(crate) fn plan(
    file: &MbFile<'_>,
    schema: &Schema,
    types: &TypeIds,
) -> (Vec<Member>, Vec<u32>, ConvertReport) {
    let mut report = ConvertReport::default();
    let units = file.units();
    let ticks = file.ticks_per_second();
    let mut count = Count {
        members: Vec::with_capacity(file.chunk_offsets.len()),
        style: Style::default(),
    };
    let mut ends = Vec::with_capacity(file.nodes.len());
    let mut defs: FxHashMap<u32, Definitions<'_>> = FxHashMap::default();
    let mut scratch = Scratch::default();
    for node in &file.nodes {
        let type_name = file.type_name(node, types);
        if node.kind == NodeKind::Created {
            created_type(&mut report, node, type_name, types);
        }
        report.nodes += 1;
        let ctx = value_context(schema, type_name, &units, ticks);
        let defs = defs.entry(u32::from_be_bytes(node.type_id.0)).or_default();
        for c in file.chunks(node) {
            node_value(&mut count, &mut report, defs, &mut scratch, node, &c, &ctx);
        }
        ends.push(count.members.len() as u32);
    }
    report.connections = file.connections.len();
    skip_other_groups(file, &mut report);
    (count.members, ends, report)
}

/// Where [`node_value`] sends a chunk's statements: written ([`Out`]) or only counted.
trait Emit {
    /// The statement sink of a node's members.
    type Sink<'a>: StmtSink
    where
        Self: 'a;
    /// What the decoder makes of a value for this emitter: the value, or only whether and
    /// to what it decodes ([`value::Checked`]), by the same decisions.
    type Value: value::Make;
    /// The sink and the style its statements are rendered in.
    fn sink(&mut self) -> (Self::Sink<'_>, &Style);
    /// A whole statement of the node's block (`s`: made when it is written).
    fn member(&mut self, kind: Member, s: impl FnOnce() -> Stmt);
    /// The value to render of what the decoder made; `None` for a value of the decoder's
    /// own layouts that was not built (counting: one statement, see [`Count`]).
    fn built(v: &Self::Value) -> Option<&Value>;
}

impl Emit for Out<'_> {
    type Sink<'a>
        = ByteSink<'a, 'a>
    where
        Self: 'a;
    type Value = Value;

    fn sink(&mut self) -> (ByteSink<'_, '_>, &Style) {
        let drain = self
            .drain
            .as_deref_mut()
            .map(|to| Drain { at: FLUSH_AT, to });
        (
            ByteSink::new(&mut self.bytes, &self.style, b"\t").draining(drain),
            &self.style,
        )
    }

    fn member(&mut self, _: Member, s: impl FnOnce() -> Stmt) {
        Out::member(self, &s());
    }

    fn built(v: &Value) -> Option<&Value> {
        Some(v)
    }
}

/// Statement kinds in order, nothing written and no value built.
struct Count {
    members: Vec<Member>,
    style: Style,
}

impl Emit for Count {
    type Sink<'a> = Kinds<'a>;
    type Value = value::Checked;

    fn sink(&mut self) -> (Kinds<'_>, &Style) {
        (Kinds(&mut self.members), &self.style)
    }

    fn member(&mut self, kind: Member, _: impl FnOnce() -> Stmt) {
        self.members.push(kind);
    }

    /// Values of the decoder's own layouts (scalars, compounds, arrays, strings, matrices,
    /// aliases) are not built: `set_attr_into` writes each as one statement, the count
    /// node_value gives them (tests/mb_direct_load.rs checks every statement id against
    /// `to_ma`'s). Values another reader made (geometry) are counted by the renderer.
    fn built(v: &value::Checked) -> Option<&Value> {
        match v {
            value::Checked::Made(v) => Some(v),
            value::Checked::Layout | value::Checked::Opaque(_) => None,
        }
    }
}

/// A statement sink that only notes one `setAttr` per statement, and takes no tokens
/// (the renderer makes no text for it).
struct Kinds<'m>(&'m mut Vec<Member>);

impl StmtSink for Kinds<'_> {
    fn begin(&mut self, _: &str) {
        self.0.push(Member::SetAttr);
    }
    fn flag(&mut self, _: &str, _: &[Token<'_>]) {}
    fn arg(&mut self, _: Token<'_>) {}
    fn end(&mut self) {}
    fn tokens(&self) -> bool {
        false
    }
}

/// Buffers reused from one attribute chunk to the next: the plug as a path, its names
/// without indices, its text.
#[derive(Default)]
struct Scratch {
    plug: PlugPath,
    names: Vec<u8>,
    text: String,
}

/// One attribute chunk of a node as its `addAttr` or `setAttr` line(s).
fn node_value<'s, W: Emit>(
    w: &mut W,
    report: &mut ConvertReport,
    defs: &mut Definitions<'s>,
    scratch: &mut Scratch,
    node: &super::MbNode<'_>,
    c: &AttrChunk<'_>,
    ctx: &ValueContext<'s>,
) {
    let Scratch {
        plug,
        names,
        text: plug_text,
    } = scratch;
    if !chunk_plug(c.plug, names, plug) {
        report.skip(
            c.tag.text(),
            c.offset,
            format!(
                "{}: plug {:?} does not parse",
                node.name_text(),
                c.plug_text()
            ),
        );
        return;
    };
    if c.kind() == value::ChunkKind::Definition {
        let data = super::edit::attr_data(c.plug, c.flags, c.payload);
        match super::attr_def::parse(&data) {
            Some(a) => {
                w.member(Member::AddAttr, || a.to_stmt());
                report.values += 1;
            }
            None => report.skip(
                "addAttr".into(),
                c.offset,
                format!(
                    "{}: an addAttr definition of class {:?} that the reader does not know: not written",
                    node.name_text(),
                    c.plug_text()
                ),
            ),
        }
        return;
    }
    // A mesh shape's data writes several plugs (`.vt`, `.ed`, `.fc` ...): binary/mesh.rs.
    if &c.tag.0 == b"MESH" {
        let (mut sink, style) = w.sink();
        match super::mesh::write_into(c, ctx.units.linear, &mut sink, style) {
            Ok(()) => report.values += 1,
            Err((offset, why)) => {
                let at = format!("{}.{}", node.name_text(), c.plug_text());
                report.skip("mesh".into(), offset, format!("{at}: {why}: not written"));
            }
        }
        return;
    }
    let def = definition(defs, names, ctx);
    let mut opts = WriteOptions::default();
    if c.locked() {
        opts.lock = Some(true);
    }
    let default_keyable = def.is_some_and(|d| d.keyable);
    if c.keyable() != default_keyable && def.is_some() {
        opts.keyable = Some(c.keyable());
    }
    match value::decode_into::<W::Value>(c, def, ctx) {
        Ok(None) => {
            // `setAttr -s N ".plug"`, the plug as the file spells it.
            let (mut sink, _) = w.sink();
            sink.begin("setAttr");
            if let Some(n) = value::size(c) {
                sink.flag("s", &[Token::Int(i64::from(n))]);
            }
            plug_text.clear();
            if sink.tokens() {
                plug_text.push('.');
                // UTF-8: checked by `chunk_plug`.
                plug_text.push_str(std::str::from_utf8(c.plug).unwrap_or_default());
            }
            sink.arg(Token::Str(plug_text.as_bytes()));
            sink.end();
            report.values += 1;
        }
        Ok(Some(v)) => match value::Make::opaque_type(&v) {
            Some(what) => {
                let what = what.to_string();
                report.skip(
                    what.clone(),
                    c.offset,
                    format!(
                        "{}.{}: {what} data is not decoded yet: not written",
                        node.name_text(),
                        c.plug_text()
                    ),
                );
            }
            None => {
                let (mut sink, style) = w.sink();
                plug_text.clear();
                // The plug's text only shows in the statement; it changes no count.
                if sink.tokens() {
                    plug_text.push('.');
                    let _ = plug.write_attribute_path(plug_text);
                }
                match W::built(&v) {
                    Some(v) => set_attr_into(&mut sink, plug, plug_text, v, &opts, style),
                    // Not built (counting): one statement, see `Count::built`.
                    None => {
                        sink.begin("setAttr");
                        sink.end();
                    }
                }
                report.values += 1;
            }
        },
        Err(e) => report.skip(
            c.tag.text(),
            c.offset,
            format!("{}.{}: {e}", node.name_text(), c.plug_text()),
        ),
    }
}

fn long_linear(u: crate::units::LinearUnit) -> &'static str {
    use crate::units::LinearUnit as L;
    match u {
        L::Millimeter => "millimeter",
        L::Centimeter => "centimeter",
        L::Meter => "meter",
        L::Kilometer => "kilometer",
        L::Inch => "inch",
        L::Foot => "foot",
        L::Yard => "yard",
        L::Mile => "mile",
    }
}

fn long_angular(u: crate::units::AngularUnit) -> &'static str {
    use crate::units::AngularUnit as A;
    match u {
        A::Radian => "radian",
        A::Degree => "degree",
        A::Minute => "angMinute",
        A::Second => "angSecond",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn chunk_plugs_are_the_paths_the_parser_gives() {
        let mut names = Vec::new();
        for (plug, want) in [
            ("t", "t"),
            ("vclr[3].vfcl[0].vfcr", "vclr.vfcl.vfcr"),
            ("uvst[0].uvsp[0:32]", "uvst.uvsp"),
            ("cv[3][2]", "cv"),
            ("wl[0:4].w", "wl.w"),
            ("a[1][2][3][4]", "a"),
        ] {
            let mut p = PlugPath::default();
            assert!(chunk_plug(plug.as_bytes(), &mut names, &mut p), "{plug}");
            assert_eq!(p, PlugPath::parse(&format!(".{plug}")).unwrap(), "{plug}");
            assert_eq!(names, want.as_bytes(), "{plug}");
        }
        for bad in ["", "a..b", "a[2:1]", "a[x]", "a b", "a[1"] {
            let mut p = PlugPath::default();
            assert!(!chunk_plug(bad.as_bytes(), &mut names, &mut p), "{bad:?}");
        }
    }
}
