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
use std::hash::BuildHasher;

use rustc_hash::FxHashMap;

use crate::ascii::format::{Doubles, Stmt, Style, Token, Value as Arg};
use crate::ascii::header::Header;
use crate::ascii::text::Ties;
use crate::ascii::value::write::{reads_plug_path, set_attr_token_into};
use crate::ascii::value::write::{Drain, DrainFn};
use crate::ascii::value::{ByteSink, PlugPath, StmtSink, WriteOptions};
use crate::error::{Diagnostic, Location, Result, Severity};
use crate::schema::{AttrDef, Schema};
use crate::value::plug::{Index, Segment};
use crate::value::Value;

use super::compound::{Merge, Merged};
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
    /// Per skip that repeats (what, why): its one problem and the ones like it
    /// ([`ConvertReport::skip_each`]).
    #[serde(skip)]
    repeats: FxHashMap<(String, String), Repeat>,
}

/// A skip's one problem (index `at`) and the others like it: how many in all, the first
/// few of their names.
#[derive(Debug, Clone)]
struct Repeat {
    at: usize,
    count: usize,
    names: Vec<String>,
}

/// Names a repeated skip's problem gives besides its first.
const NAMED: usize = 8;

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

    /// `what` not written for `who` (a node or a plug) because `why`: one problem per
    /// `(what, why)`, at its first, that counts the others and names the first few of
    /// them ([`ConvertReport::finish`]), rather than one message per node.
    fn skip_each(&mut self, what: String, offset: u64, who: String, why: String) {
        match self.skipped.get_mut(&what) {
            Some(n) => *n += 1,
            None => {
                self.skipped.insert(what.clone(), 1);
            }
        }
        let key = (what, why);
        if let Some(r) = self.repeats.get_mut(&key) {
            r.count += 1;
            if r.names.len() < NAMED {
                r.names.push(who);
            }
            return;
        }
        let at = self.problems.len();
        if at >= 1000 {
            return;
        }
        self.problems.push(Diagnostic::new(
            Severity::Warning,
            Code::MbNotConverted,
            Location::at(offset),
            format!("{who}: {}", key.1),
        ));
        let names = Vec::new();
        self.repeats.insert(
            key,
            Repeat {
                at,
                count: 1,
                names,
            },
        );
    }

    /// The report with each repeated skip's problem saying how many there are and naming
    /// the first few after it.
    fn finish(mut self) -> ConvertReport {
        for (_, r) in std::mem::take(&mut self.repeats) {
            let Some(p) = self.problems.get_mut(r.at).filter(|_| r.count > 1) else {
                continue;
            };
            let more = if r.count - 1 > r.names.len() {
                ", ..."
            } else {
                ""
            };
            p.message = format!(
                "{}; {} in all (the first here; then {}{more})",
                p.message,
                r.count,
                r.names.join(", ")
            );
        }
        self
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
    /// The file's doubles' spelling (`style.doubles` but for f32 values).
    doubles: Doubles,
    drain: Option<&'d mut DrainFn<'d>>,
}

impl Out<'_> {
    fn new(bytes: Vec<u8>) -> Self {
        Out {
            bytes,
            style: Style::default(),
            doubles: Doubles::Shortest,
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
/// path (names only: `vclr.vfcl.vfcr` for every `vclr[i].vfcl[j].vfcr`). Chunks mostly
/// come in the same order of paths (node after node of a type, element after element of
/// a multi), so each path remembers the one that followed it last: the next chunk's path
/// is compared with that one before any hash.
#[derive(Default)]
struct Definitions<'s> {
    /// The entry of each path.
    map: FxHashMap<Box<[u8]>, u32>,
    entries: Vec<DefEntry<'s>>,
    /// The paths of the entries, one after the other.
    names: Vec<u8>,
    /// The entry of the node's previous chunk; `None` at the start of a node.
    prev: Option<u32>,
    /// The entry that came first in the last node.
    first: Option<u32>,
}

struct DefEntry<'s> {
    names: std::ops::Range<usize>,
    def: Option<&'s AttrDef>,
    /// The entry that followed this one last.
    next: Option<u32>,
}

impl<'s> Definitions<'s> {
    /// The definitions of the node type `type_name` in `all`, at the start of a node.
    /// Keyed by the type's name, not the group's type id: every `select -ne` node's group
    /// is `SLCT`, whatever its type (`time1`, `renderPartition` ...).
    fn of<'d, 't>(
        all: &'d mut FxHashMap<Option<&'t str>, Self>,
        type_name: Option<&'t str>,
    ) -> &'d mut Self {
        let d = all.entry(type_name).or_default();
        d.prev = None;
        d
    }

    /// The entry after the previous chunk's, if its path is `names`.
    fn foreseen(&self, names: &[u8]) -> Option<u32> {
        let i = match self.prev {
            Some(p) => self.entries.get(p as usize)?.next?,
            None => self.first?,
        };
        let e = self.entries.get(i as usize)?;
        super::bytes::eq(self.names.get(e.names.clone())?, names).then_some(i)
    }
}

fn definition<'s>(
    defs: &mut Definitions<'s>,
    names: &[u8],
    ctx: &ValueContext<'s>,
) -> Option<&'s AttrDef> {
    if let Some(i) = defs.foreseen(names) {
        defs.prev = Some(i);
        return defs.entries.get(i as usize).and_then(|e| e.def);
    }
    let i = match defs.map.get(names) {
        Some(&i) => i,
        None => {
            let def = ctx
                .node_type
                .zip(std::str::from_utf8(names).ok())
                .and_then(|(t, n)| ctx.schema.attribute(t, n));
            let i = defs.entries.len() as u32;
            let start = defs.names.len();
            defs.names.extend_from_slice(names);
            defs.entries.push(DefEntry {
                names: start..defs.names.len(),
                def,
                next: None,
            });
            defs.map.insert(names.into(), i);
            i
        }
    };
    match defs.prev.and_then(|p| defs.entries.get_mut(p as usize)) {
        Some(p) => p.next = Some(i),
        None => defs.first = Some(i),
    }
    defs.prev = Some(i);
    defs.entries.get(i as usize).and_then(|e| e.def)
}

/// How [`chunk_plug`] read an attribute chunk's plug.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PlugRead {
    /// As Maya writes plugs (names of ASCII letters, digits and `_`, up to 3 decimal
    /// indices or ranges a segment, no leading zeros): the chunk's own text is the text
    /// [`PlugPath::write_attribute_path`] writes for its path. The path is built only
    /// when asked for.
    Canonical,
    /// Anything else [`PlugPath::parse`] takes: the path is built.
    Parsed,
}

/// The plug of an attribute chunk: how it read, and its names without indices
/// (`vclr.vfcl.vfcr` for `vclr[3].vfcl[0].vfcr`, made in `names`; the plug itself when
/// it has no indices). Its path goes into `path` (its segments reused) when `build` is
/// set or the plug is not [`PlugRead::Canonical`] (a canonical plug's path is otherwise
/// left as it was). One pass over the bytes of what Maya writes (`t`,
/// `vclr[3].vfcl[0].vfcr`, `uvst[0].uvsp[0:32]`); anything else goes through
/// [`PlugPath::parse`]. `None` when the plug does not parse.
pub(crate) fn chunk_plug<'n>(
    plug: &'n [u8],
    names: &'n mut Vec<u8>,
    path: &mut PlugPath,
    build: bool,
) -> Option<(PlugRead, &'n [u8])> {
    let segments = if build {
        path.node = None;
        Some(&mut path.segments)
    } else {
        None
    };
    match fast_plug(plug, names, segments) {
        Some((false, _)) => return Some((PlugRead::Canonical, plug)),
        Some((true, n)) => return Some((PlugRead::Canonical, names.get(..n)?)),
        None => {}
    }
    names.clear();
    let text = std::str::from_utf8(plug).ok()?;
    *path = PlugPath::parse(&format!(".{text}")).ok()?;
    for (i, s) in path.segments.iter().enumerate() {
        if i > 0 {
            names.push(b'.');
        }
        names.extend_from_slice(s.name.as_bytes());
    }
    Some((PlugRead::Parsed, names))
}

/// Whether `plug` is [`PlugRead::Canonical`] (`None` when not) and has indices, and the
/// length of its names joined by `.` at the start of `buf` (grown to the plug's length).
pub(super) fn canonical_names(plug: &[u8], buf: &mut Vec<u8>) -> Option<(bool, usize)> {
    fast_plug(plug, buf, None)
}

/// Bytes of attribute names in Maya's plugs: ASCII letters, digits and `_`.
static NAME_BYTE: [bool; 256] = {
    let mut t = [false; 256];
    let mut i = 0;
    while i < 256 {
        let b = i as u8;
        t[i] = b.is_ascii_alphanumeric() || b == b'_';
        i += 1;
    }
    t
};

/// Whether `plug` is [`PlugRead::Canonical`] (`None` when not) and has indices, and the
/// length of its names joined by `.` written at the start of `names` (a buffer grown to the
/// plug's length, never shrunk: each name byte is one store, no push or copy call on these
/// short plugs; without indices the names are the plug itself, which the caller returns),
/// and, with `segments`, its segments written over them.
fn fast_plug(
    plug: &[u8],
    names: &mut Vec<u8>,
    mut segments: Option<&mut Vec<Segment>>,
) -> Option<(bool, usize)> {
    if names.len() < plug.len() {
        names.resize(plug.len(), 0);
    }
    // At most `plug.len()` bytes are written: the names are the plug without its indices.
    let out = names.get_mut(..plug.len())?;
    let mut indexed = false;
    let mut n = 0;
    let mut i = 0;
    let mut k = 0;
    loop {
        let start = i;
        while let Some(&b) = plug.get(i).filter(|&&b| NAME_BYTE[usize::from(b)]) {
            if let Some(o) = out.get_mut(k) {
                *o = b;
            }
            k += 1;
            i += 1;
        }
        if i == start {
            return None;
        }
        let mut seg = None;
        if let Some(segs) = segments.as_deref_mut() {
            if n == segs.len() {
                segs.push(Segment {
                    name: String::new(),
                    indices: Vec::new(),
                });
            }
            if let Some(s) = segs.get_mut(n) {
                s.name.clear();
                // ASCII: checked by NAME_BYTE.
                let name = plug.get(start..i).unwrap_or_default();
                s.name
                    .push_str(std::str::from_utf8(name).unwrap_or_default());
                s.indices.clear();
                seg = Some(s);
            }
        }
        let mut count = 0;
        while plug.get(i) == Some(&b'[') {
            if count == 3 {
                return None;
            }
            indexed = true;
            let a = number(plug, &mut i)?;
            let index = match plug.get(i) {
                Some(b':') => match number(plug, &mut i) {
                    Some(b) if a <= b => Index::Range(a, b),
                    _ => return None,
                },
                _ => Index::Single(a),
            };
            if plug.get(i) != Some(&b']') {
                return None;
            }
            i += 1;
            if let Some(s) = seg.as_deref_mut() {
                s.indices.push(index);
            }
            count += 1;
        }
        n += 1;
        match plug.get(i) {
            None => break,
            Some(b'.') => {
                if let Some(o) = out.get_mut(k) {
                    *o = b'.';
                }
                k += 1;
                i += 1;
            }
            Some(_) => return None,
        }
    }
    if let Some(segs) = segments {
        segs.truncate(n);
    }
    Some((indexed, k))
}

/// A decimal index as Maya writes it (digits, no leading zero, at most 19 of them: what
/// u64 holds for sure) after the byte at `*at` (`[` or `:`); `*at` is moved past it.
/// One pass over the digits, the checks after it.
fn number(b: &[u8], at: &mut usize) -> Option<u64> {
    let start = *at + 1;
    let mut i = start;
    let mut n = 0u64;
    while let Some(d) = b.get(i).map(|&c| c.wrapping_sub(b'0')).filter(|&d| d < 10) {
        // Wraps only past 19 digits, refused below.
        n = n.wrapping_mul(10).wrapping_add(u64::from(d));
        i += 1;
    }
    let digits = i - start;
    if digits == 0 || digits > 19 || (digits > 1 && b.get(start) == Some(&b'0')) {
        return None;
    }
    *at = i;
    Some(n)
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

/// `mayaio convert scene.mb scene.ma` and Python's `mayaio.convert` of a `.mb`: the Maya
/// binary scene `input` (`.mb`, `.mb.gz`, any name the opener reads) written as the Maya
/// ASCII scene `output`, atomically (the text goes to a temporary file beside `output` as
/// it is made and replaces `output` only when whole). Refuses an `output` that is the input
/// and an input that is not a Maya binary scene ([`crate::Error::Invalid`]). What could not
/// be written is in the report ([`ConvertReport::is_complete`]).
pub fn convert_file(
    opener: &crate::io::Opener,
    input: &str,
    output: &str,
) -> Result<ConvertReport> {
    crate::io::ensure_not_input(input, output)?;
    // Mapped whatever its size, so that the pages the one pass is done with can go
    // (`MbFile::parse_once`).
    let data = opener.clone().mmap_threshold(0).read(input)?;
    if !super::is_mb(&data) {
        return Err(crate::Error::Invalid(format!(
            "{input} is not a Maya binary scene: convert writes .ma from .mb"
        )));
    }
    let mb = MbFile::parse_once(&data).map_err(|e| e.with_source(input))?;
    let name = std::path::Path::new(output)
        .file_name()
        .map_or_else(|| output.to_string(), |n| n.to_string_lossy().into_owned());
    let mut out = opener.create(output)?;
    let report = to_ma_into(&mb, &name, Schema::builtin(), TypeIds::builtin(), &mut out)?;
    out.commit()?;
    Ok(report)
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

/// How the Maya that saved `file` rounds an exact tie at a double's 17th digit (see
/// [`Ties`]): away from zero on Windows before Maya 2022 (seen in 2018 and 2020 saves),
/// to even otherwise (Linux and macOS saves of 2015-2026, Windows from 2022).
fn ties_of(file: &MbFile<'_>) -> Ties {
    let windows = file
        .header
        .file_info()
        .iter()
        .any(|(k, v)| *k == b"osv" && v.windows(7).any(|w| w == b"Windows"));
    let year = file.header.text(b"VERS").and_then(|v| {
        let digits = v.get(..4)?;
        std::str::from_utf8(digits).ok()?.parse::<u32>().ok()
    });
    match year {
        Some(y) if windows && y < 2022 => Ties::Up,
        _ => Ties::Even,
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
    out.doubles = Doubles::Maya(ties_of(file));
    out.style.doubles = out.doubles;
    out.style.maya_layout = true;
    // Script nodes go after every other node, in their own section.
    let mut scripts = Out::new(Vec::new());
    scripts.doubles = out.doubles;
    scripts.style.doubles = out.doubles;
    scripts.style.maya_layout = true;
    let mut defs: FxHashMap<Option<&str>, Definitions<'_>> = FxHashMap::default();
    let mut scratch = Scratch::default();
    let mut merge = Merge::default();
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
                s.flag("n", &[Token::Str(node.name())]);
                if let Some(p) = node.parent() {
                    s.flag("p", &[Token::Str(p)]);
                }
                s.end();
                if let Some(u) = &node.uuid_text() {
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
                        .arg(Arg::Word(text(node.name()))),
                );
            }
        }
        report.nodes += 1;
        let ctx = value_context(schema, type_name, &units, ticks);
        let defs = Definitions::of(&mut defs, type_name);
        merge.run(schema, type_name, file.chunks(node), |c, size, merged| {
            let w = if script { &mut scripts } else { &mut *out };
            node_value(
                w,
                &mut report,
                defs,
                &mut scratch,
                node,
                c,
                size,
                merged,
                &ctx,
            );
            out.drain_at(FLUSH_AT);
        });
    }
    report.values += merge.absorbed;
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
    report.finish()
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
            report.skip_each(
                format!("node type {}", node.type_id.hex()),
                node.offset,
                node.name_text(),
                format!(
                    "type id {} is not in the type table: written as an unknown node",
                    super::type_ids::describe(node.type_id, types)
                ),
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
    let mut defs: FxHashMap<Option<&str>, Definitions<'_>> = FxHashMap::default();
    let mut scratch = Scratch::default();
    let mut merge = Merge::default();
    for node in &file.nodes {
        let type_name = file.type_name(node, types);
        if node.kind == NodeKind::Created {
            created_type(&mut report, node, type_name, types);
        }
        report.nodes += 1;
        let ctx = value_context(schema, type_name, &units, ticks);
        let defs = Definitions::of(&mut defs, type_name);
        merge.run(schema, type_name, file.chunks(node), |c, size, merged| {
            node_value(
                &mut count,
                &mut report,
                defs,
                &mut scratch,
                node,
                c,
                size,
                merged,
                &ctx,
            );
        });
        ends.push(count.members.len() as u32);
    }
    report.values += merge.absorbed;
    report.connections = file.connections.len();
    skip_other_groups(file, &mut report);
    (count.members, ends, report.finish())
}

/// One node's attribute chunks (`chunks`, in file order) sent to `w` with [`to_ma`]'s own
/// decisions (what the scene's values of a `.mb` are read from, with no `.ma` text:
/// `scene/mb/values.rs`); `type_name`, `units` and `ticks` as the file gives them.
pub(crate) fn emit_node<'a, W: Emit>(
    w: &mut W,
    node: &super::MbNode<'_>,
    chunks: impl Iterator<Item = AttrChunk<'a>>,
    type_name: Option<&str>,
    units: &crate::units::Units,
    ticks: Option<u64>,
) -> ConvertReport {
    let mut report = ConvertReport::default();
    let ctx = value_context(Schema::builtin(), type_name, units, ticks);
    let mut defs = Definitions::default();
    let mut scratch = Scratch::default();
    let mut merge = Merge::default();
    merge.run(ctx.schema, type_name, chunks, |c, size, merged| {
        w.chunk(size.map_or(c.offset, |s| s.offset));
        node_value(
            w,
            &mut report,
            &mut defs,
            &mut scratch,
            node,
            c,
            size,
            merged,
            &ctx,
        );
    });
    report.values += merge.absorbed;
    report.finish()
}

/// Where [`node_value`] sends a chunk's statements: written ([`Out`]), only counted, or
/// kept as values ([`emit_node`]).
pub(crate) trait Emit {
    /// The statement sink of a node's members.
    type Sink<'a>: StmtSink
    where
        Self: 'a;
    /// What the decoder makes of a value for this emitter: the value, or only whether and
    /// to what it decodes ([`value::Checked`]), by the same decisions.
    type Value: value::Make;
    /// Whether every chunk's plug path is built ([`chunk_plug`]); the counting emitter
    /// builds one only for a value it renders.
    const PATHS: bool;
    /// Whether statements are only counted (nothing rendered, no value kept): a chunk
    /// known to make one statement is then not read ([`Merged::Yes`]).
    const COUNTS: bool = false;
    /// The sink and the style its statements are rendered in.
    fn sink(&mut self) -> (Self::Sink<'_>, &Style);
    /// Whether the next values' doubles are an f32's digits read back (`FLT2`/`FLT3`,
    /// meshes: the shortest form) or the file's doubles (Maya's `%.17g`).
    fn f32_digits(&mut self, _yes: bool) {}
    /// The attribute chunk at `offset` comes next.
    fn chunk(&mut self, _offset: u64) {}
    /// A decoded value of `plug` with its flags: true when taken as it is (nothing is
    /// then rendered), false to have it rendered into [`Emit::sink`].
    fn value(&mut self, _plug: &PlugPath, _v: &Value, _opts: &WriteOptions) -> bool {
        false
    }
    /// A whole statement of the node's block (`s`: made when it is written).
    fn member(&mut self, kind: Member, s: impl FnOnce() -> Stmt);
    /// The definition an `addAttr` member makes (before its [`Emit::member`]), as the
    /// `.ma` reader makes it of the statement.
    fn definition(&mut self, _def: &AttrDef) {}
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
    // Built only for a value whose statements read it (`write::reads_plug_path`): the
    // chunk's own text is the plug's text.
    const PATHS: bool = false;

    fn f32_digits(&mut self, yes: bool) {
        self.style.doubles = if yes { Doubles::Shortest } else { self.doubles };
    }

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
    const PATHS: bool = false;
    const COUNTS: bool = true;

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
/// without indices, its text (as the path writes it, and as the chunk spells it).
#[derive(Default)]
struct Scratch {
    plug: PlugPath,
    names: Vec<u8>,
    text: String,
    own: Vec<u8>,
    dynamic: Dynamic,
    sized: SizedMultis,
}

/// The multis of the current node given a size statement (`setAttr -s 2 ".wl[0].w"`):
/// Maya's `.ma` writes one space, not two, between an element of one of them and its
/// values (`setAttr ".wl[0].w[2]" 0.56;`, where `setAttr ".wl[25].w[12]"  1;` has no size
/// statement before it: 1,379 and 3,834 statements of the corpus `.ma` files, none
/// otherwise).
#[derive(Default)]
struct SizedMultis {
    /// The offset of the node they belong to.
    node: u64,
    /// The plugs' bytes, one after another (no allocation a plug).
    bytes: Vec<u8>,
    /// Ranges of `bytes`, by the hash of their text (seeded: the plugs come from files).
    plugs: hashbrown::HashTable<(usize, usize)>,
    hasher: hashbrown::DefaultHashBuilder,
}

impl SizedMultis {
    fn add(&mut self, node: &super::MbNode<'_>, plug: &[u8]) {
        if self.node != node.offset {
            self.node = node.offset;
            self.bytes.clear();
            self.plugs.clear();
        }
        let h = self.hasher.hash_one(plug);
        if self.find(h, plug) {
            return;
        }
        let start = self.bytes.len();
        self.bytes.extend_from_slice(plug);
        let Self {
            bytes,
            plugs,
            hasher,
            ..
        } = self;
        plugs.insert_unique(h, (start, bytes.len()), |&(a, b)| {
            hasher.hash_one(bytes.get(a..b).unwrap_or_default())
        });
    }

    /// Whether `plug` (of hash `h`) is one of the sized multis.
    fn find(&self, h: u64, plug: &[u8]) -> bool {
        let bytes = &self.bytes;
        self.plugs
            .find(h, |&(a, b)| bytes.get(a..b) == Some(plug))
            .is_some()
    }

    /// Whether `plug` is one element (`wl[0].w[2]`) of a multi given a size statement in
    /// `node`.
    fn element_of_sized(&self, node: &super::MbNode<'_>, plug: &[u8]) -> bool {
        if self.node != node.offset || self.plugs.is_empty() || !plug.ends_with(b"]") {
            return false;
        }
        match plug.iter().rposition(|&b| b == b'[') {
            Some(i) => {
                !plug[i..].contains(&b':')
                    && self.find(self.hasher.hash_one(&plug[..i]), &plug[..i])
            }
            None => false,
        }
    }
}

/// Whether Maya's `.ma` writes the value with one space after its plug whatever the
/// plug: bools (`setAttr ".ac[0]" yes;`, `setAttr -s 22 ".g[0:21]" yes no`: every bool of
/// the corpus `.ma` files).
fn bool_values(v: &Value) -> bool {
    match v {
        Value::Bool(_) => true,
        Value::Elements(e) => {
            !e.columns.is_empty()
                && e.columns
                    .iter()
                    .all(|c| c.kind == crate::value::ColumnKind::Bool)
        }
        _ => false,
    }
}

/// `setAttr -s N ".plug"` of a size chunk `c` (its plug as the file spells it), noted as
/// sized for the node's elements.
fn size_statement<W: Emit>(
    w: &mut W,
    sized: &mut SizedMultis,
    node: &super::MbNode<'_>,
    c: &AttrChunk<'_>,
    def: Option<&AttrDef>,
    read: PlugRead,
    own: &mut Vec<u8>,
) {
    let (mut sink, _) = w.sink();
    sink.begin("setAttr");
    let size = value::size(c);
    if let Some(n) = size {
        sink.flag("s", &[Token::Int(i64::from(n))]);
        sized.add(node, c.plug);
    }
    let flags = flag_options(c, def, size.is_some());
    if let Some(l) = flags.lock {
        sink.flag("l", &[Token::Bool(l)]);
    }
    if let Some(k) = flags.keyable {
        sink.flag("k", &[Token::Bool(k)]);
    }
    if sink.tokens() {
        sink.arg(own_plug(c, read, own));
    } else {
        sink.arg(Token::Str(b""));
    }
    sink.end();
}

/// The definitions of the current node's own `addAttr` chunks, which type its values
/// where the schema has no definition.
#[derive(Default)]
struct Dynamic {
    /// The offset of the node they belong to.
    node: u64,
    defs: Vec<AttrDef>,
    /// Whether `defs` have their children linked (once, at the first look-up after a
    /// definition came: what linking after every definition gives).
    linked: bool,
}

impl Dynamic {
    /// Adds a definition of `node` (the ones of another node before it are dropped).
    fn push(&mut self, node: &super::MbNode<'_>, def: AttrDef) {
        if self.node != node.offset {
            self.node = node.offset;
            self.defs.clear();
        }
        self.defs.push(def);
        self.linked = false;
    }

    /// The definition of a chunk's attribute path (`names`, no indices): its last name.
    fn find(&mut self, node: &super::MbNode<'_>, names: &[u8]) -> Option<&AttrDef> {
        if self.node != node.offset || self.defs.is_empty() {
            return None;
        }
        if !self.linked {
            crate::value::link_children(&mut self.defs);
            self.linked = true;
        }
        let leaf = names.rsplit(|&b| b == b'.').next()?;
        let leaf = std::str::from_utf8(leaf).ok()?;
        self.defs.iter().find(|d| d.is_named(leaf))
    }
}

/// The `-l`/`-k` flags of a chunk's statement as Maya writes them: `-l on` for a locked
/// plug; `-k` only on the plug of a whole attribute (Maya writes none on an element or a
/// child, `.w[0]`, `.tg[0].tot`), of a single number (none on a compound parent such as
/// `.t`, whose children carry it, nor on a string), not beside `-s` (`sized`), when the
/// chunk's keyable bit differs from the attribute's default: the schema's, `off` for a
/// dynamic (`addAttr`) one whatever its `-k` (the twins write `addAttr -k true` and then
/// `setAttr -k on`); none for an attribute of no known definition. (No `.ma` of the
/// corpus has a `-k` where these rules write none.)
fn flag_options(c: &AttrChunk<'_>, def: Option<&AttrDef>, sized: bool) -> WriteOptions {
    use crate::schema::AttrKind as K;
    let mut opts = WriteOptions::default();
    if c.locked() {
        opts.lock = Some(true);
    }
    let default = def
        .filter(|d| matches!(d.kind, K::Bool | K::Int | K::Enum | K::Float))
        .map(|d| d.keyable && !d.dynamic);
    // The plug is scanned only when the bit differs (most chunks: it does not).
    let differs = default.is_some_and(|k| k != c.keyable());
    if differs && !sized && !c.plug.iter().any(|&b| b == b'[' || b == b'.') {
        opts.keyable = Some(c.keyable());
    }
    opts
}

/// An `ATTR` chunk as its `addAttr` statement, its definition kept for the node's values.
fn add_attr<W: Emit>(
    w: &mut W,
    report: &mut ConvertReport,
    dynamic: &mut Dynamic,
    node: &super::MbNode<'_>,
    c: &AttrChunk<'_>,
) {
    let data = super::edit::attr_data(c.plug, c.flags, c.payload);
    let Some(a) = super::attr_def::parse(&data) else {
        let why = format!(
            "an addAttr definition (class {:?}) of a layout the reader does not know: not written",
            String::from_utf8_lossy(data.get(..4).unwrap_or_default())
        );
        report.skip_each("addAttr".into(), c.offset, node.name_text(), why);
        return;
    };
    // The definition the `.ma` reader makes of the statement, typed with no text made.
    if let Some(def) = a.definition() {
        w.definition(&def);
        dynamic.push(node, def);
    }
    // The statement is made only where it is written.
    w.member(Member::AddAttr, || a.to_stmt());
    report.values += 1;
}

/// The plug's text token of a chunk's statement: `.` and the chunk's own text (`own`),
/// as it is ([`Token::Plain`]) when `read` is [`PlugRead::Canonical`].
fn own_plug<'t>(c: &AttrChunk<'_>, read: PlugRead, own: &'t mut Vec<u8>) -> Token<'t> {
    own.clear();
    own.push(b'.');
    own.extend_from_slice(c.plug);
    match read {
        PlugRead::Canonical => Token::Plain(own),
        PlugRead::Parsed => Token::Str(own),
    }
}

/// One attribute chunk of a node as its `addAttr` or `setAttr` line(s); `size`: the size
/// chunk of its multi that came just before it, written as the statement's `-s` (see
/// [`super::compound::Merge::run`]).
#[allow(clippy::too_many_arguments)]
fn node_value<'s, W: Emit>(
    w: &mut W,
    report: &mut ConvertReport,
    defs: &mut Definitions<'s>,
    scratch: &mut Scratch,
    node: &super::MbNode<'_>,
    c: &AttrChunk<'_>,
    size: Option<&AttrChunk<'_>>,
    merged: Merged,
    ctx: &ValueContext<'s>,
) {
    // A merged compound (canonical plug, the schema's numeric compound: one statement,
    // `Merged::Yes`): nothing to read for an emitter that only counts statements.
    if W::COUNTS && merged == Merged::Yes {
        let (mut sink, _) = w.sink();
        sink.begin("setAttr");
        sink.end();
        report.values += 1;
        return;
    }
    let Scratch {
        plug,
        names,
        text: plug_text,
        own,
        dynamic,
        sized,
    } = scratch;
    // An `ATTR` chunk's data starts with the class, not a plug (and has no NUL after it
    // in files up to Maya 2012).
    if c.kind() == value::ChunkKind::Definition {
        add_attr(w, report, dynamic, node, c);
        return;
    }
    let Some((read, names)) = chunk_plug(c.plug, names, plug, W::PATHS) else {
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
    // An f32's digits (`FLT2`, `FLT3`, meshes) are its shortest form; other doubles are
    // the file's own, spelled `%.17g`.
    let kind = c.kind();
    let f32_digits =
        &c.tag.0 == b"MESH" || matches!(kind, value::ChunkKind::Float2 | value::ChunkKind::Float3);
    w.f32_digits(f32_digits);
    // A mesh shape's data writes several plugs (`.vt`, `.ed`, `.fc` ...): binary/mesh.rs.
    if &c.tag.0 == b"MESH" {
        let (mut sink, style) = w.sink();
        let at = || format!("{}.{}", node.name_text(), c.plug_text());
        match super::mesh::write_into(c, ctx.units.linear, &mut sink, style) {
            Ok(left) => {
                report.values += 1;
                if let Some((offset, why)) = left {
                    let what = format!("{}: {why}: not written", at());
                    report.skip("mesh normals".into(), offset, what);
                }
            }
            Err((offset, why)) => {
                report.skip(
                    "mesh".into(),
                    offset,
                    format!("{}: {why}: not written", at()),
                );
            }
        }
        return;
    }
    let def = definition(defs, names, ctx).or_else(|| dynamic.find(node, names));
    // The multi's size goes on the value's statement only when the value is one of
    // numbers; else its own statement comes first, as the chunk alone gives it.
    let size = size.and_then(|s| {
        let n = value::size(s)?;
        let numbers = matches!(
            value::decode_into::<value::Checked>(c, def, ctx),
            Ok(Some(value::Checked::Layout))
        );
        if numbers {
            sized.add(node, s.plug);
            // Written as the statement's `-s`.
            report.values += 1;
            Some(n)
        } else {
            size_statement(w, sized, node, s, None, read, own);
            report.values += 1;
            None
        }
    });
    let mut opts = flag_options(c, def, size.is_some());
    opts.size = size.map(u64::from);
    opts.single_space = sized.element_of_sized(node, c.plug);
    match value::decode_into::<W::Value>(c, def, ctx) {
        Ok(None) => {
            // `setAttr -s N ".plug"`, the plug as the file spells it.
            size_statement(w, sized, node, c, def, read, own);
            report.values += 1;
        }
        Ok(Some(v)) => match value::Make::opaque_type(&v) {
            Some(what) => {
                let what = what.to_string();
                let why = format!("{what} data is not decoded yet: not written");
                let who = format!("{}.{}", node.name_text(), c.plug_text());
                report.skip_each(what, c.offset, who, why);
            }
            None => {
                if let Some(v) = W::built(&v) {
                    opts.single_space |= bool_values(v);
                    if w.value(plug, v, &opts) {
                        report.values += 1;
                        return;
                    }
                }
                let (mut sink, style) = w.sink();
                // The plug's text only shows in the statement; it changes no count. A
                // canonical chunk plug's own text is its path's; any other is respelled.
                let text = if !sink.tokens() {
                    Token::Str(b"")
                } else if read == PlugRead::Canonical {
                    own_plug(c, read, own)
                } else {
                    plug_text.clear();
                    plug_text.push('.');
                    let _ = plug.write_attribute_path(plug_text);
                    Token::Str(plug_text.as_bytes())
                };
                match W::built(&v) {
                    Some(v) => {
                        if !W::PATHS && read == PlugRead::Canonical && reads_plug_path(v) {
                            // Not built by the first read: the renderer needs it.
                            chunk_plug(c.plug, &mut Vec::new(), plug, true);
                        }
                        set_attr_token_into(&mut sink, plug, text, v, &opts, style)
                    }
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

    /// A skip that repeats node after node is one problem that counts and names them;
    /// every one is counted in `skipped`.
    #[test]
    fn repeated_skips_are_one_counted_problem() {
        let mut r = ConvertReport::default();
        for i in 0..12 {
            let why = "SECR data is not decoded yet: not written".to_string();
            r.skip_each("SECR".into(), 100 + i, format!("n{i}.s"), why);
        }
        r.skip_each("SECR".into(), 7, "m.s".into(), "another reason".into());
        let r = r.finish();
        assert_eq!(r.skipped.get("SECR"), Some(&13));
        assert_eq!(r.problems.len(), 2);
        let m = &r.problems[0].message;
        assert!(m.starts_with("n0.s: SECR data is not decoded yet"), "{m}");
        assert!(m.contains("12 in all") && m.contains("n1.s, n2.s") && m.ends_with(", ...)"));
        assert!(!m.contains("n9.s"), "{m}");
        assert_eq!(r.problems[1].message, "m.s: another reason");
    }

    #[test]
    fn chunk_plugs_are_the_paths_the_parser_gives() {
        let mut names = Vec::new();
        for (plug, want, canonical) in [
            ("t", "t", true),
            ("vclr[3].vfcl[0].vfcr", "vclr.vfcl.vfcr", true),
            ("uvst[0].uvsp[0:32]", "uvst.uvsp", true),
            ("cv[3][2]", "cv", true),
            ("wl[0:4].w", "wl.w", true),
            ("a[10][0][105]", "a", true),
            ("a[1][2][3][4]", "a", false),
            ("a[01].b", "a.b", false),
            ("a[*]", "a", false),
        ] {
            let parsed = PlugPath::parse(&format!(".{plug}")).unwrap();
            for build in [true, false] {
                let mut p = PlugPath::default();
                let want_read = if canonical {
                    PlugRead::Canonical
                } else {
                    PlugRead::Parsed
                };
                let read = chunk_plug(plug.as_bytes(), &mut names, &mut p, build);
                assert_eq!(read, Some((want_read, want.as_bytes())), "{plug}");
                if build || !canonical {
                    assert_eq!(p, parsed, "{plug}");
                } else {
                    assert_eq!(p, PlugPath::default(), "{plug}: not built");
                }
            }
            if canonical {
                // The chunk's own text is the path's text.
                assert_eq!(parsed.attribute_path(), plug);
            }
        }
        // Segments reused from a longer plug are cut back.
        let mut p = PlugPath::parse(".a[1].b[2].c").unwrap();
        chunk_plug(b"x[3]", &mut names, &mut p, true);
        assert_eq!(p, PlugPath::parse(".x[3]").unwrap());
        for bad in [
            "",
            "a..b",
            "a.",
            ".a",
            "a[2:1]",
            "a[x]",
            "a b",
            "a[1",
            "a[]",
            "a[1:]",
            "a[99999999999999999999]",
        ] {
            let mut p = PlugPath::default();
            let read = chunk_plug(bad.as_bytes(), &mut names, &mut p, false);
            assert!(read.is_none(), "{bad:?}");
        }
        assert!(chunk_plug(b"a\xffb", &mut names, &mut PlugPath::default(), true).is_none());
    }
}
