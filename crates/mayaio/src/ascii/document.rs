//! A whole Maya ASCII file: the source bytes (a buffer or a memory map), one compact record
//! per statement, and the edits made since reading. Everything between statements (header
//! comments, whitespace, the footer) is trivia that stays in the source bytes, so writing an
//! unchanged document gives back the exact input.

use crate::diagnostic::Code;
use std::collections::HashMap;
use std::io::Write;
use std::ops::Range;

use super::codepage::CodePage;
use super::command::Command;
use super::format::{Stmt, Style, Value};
use super::header::Header;
use super::parse::{self, Parsed};
use super::record::{self, Record, ScanOutput, ARENA, DELETED, INCOMPLETE, REPLACED};
use super::scan::{self, Scan};
use crate::error::{Diagnostic, Location, Severity};
use crate::io::Data;

/// A statement's identity. Original statements are numbered in file order from 0; new ones
/// get the next free numbers. Ids never change and are never reused, whatever is edited.
pub type StatementId = u32;

const NONE: u32 = u32::MAX;

/// How lines end in a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Newline {
    Lf,
    CrLf,
}

impl Newline {
    pub fn bytes(self) -> &'static [u8] {
        match self {
            Newline::Lf => b"\n",
            Newline::CrLf => b"\r\n",
        }
    }

    /// The style of the first line break in `data` (LF when there is none).
    pub fn detect(data: &[u8]) -> Newline {
        match memchr::memchr(b'\n', data) {
            Some(i) if i > 0 && data[i - 1] == b'\r' => Newline::CrLf,
            _ => Newline::Lf,
        }
    }
}

/// How to read.
#[derive(Debug, Clone, Default)]
pub struct ReadOptions {
    /// Keep going past a broken end of file (unterminated string or comment, missing `;`):
    /// the broken tail is kept as an incomplete statement and reported in
    /// [`Document::problems`] instead of failing.
    pub lenient: bool,
    /// Threads for the statement scan: 1 is sequential, 0 chooses (all cores for inputs of
    /// 32 MiB and more).
    pub threads: usize,
}

#[derive(Debug, Clone, Copy)]
struct Replacement {
    start: usize,
    len: usize,
    command: Command,
}

/// Document order once statements were inserted: a doubly linked list over ids.
#[derive(Debug, Clone)]
struct Order {
    next: Vec<u32>,
    prev: Vec<u32>,
    head: u32,
    tail: u32,
}

/// A Maya ASCII document.
pub struct Document {
    source: Data,
    name: Option<String>,
    records: Vec<Record>,
    original: usize,
    /// Ids of original createNode/select statements, ascending.
    nodes: Vec<u32>,
    /// Where the trailing trivia starts (past the last original statement).
    tail: usize,
    arena: Vec<u8>,
    replaced: HashMap<u32, Replacement>,
    order: Option<Order>,
    edits: u64,
    live: usize,
    header: Header,
    /// The code page of [`Document::header`]'s codeset, found once: the loader asks for it
    /// per statement, and only the version line of the header is ever edited.
    code_page: CodePage,
    /// The header comments as edited (the version line), replacing the preamble.
    preamble_edit: Option<Vec<u8>>,
    newline: Newline,
    problems: Vec<Diagnostic>,
}

impl std::fmt::Debug for Document {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Document")
            .field("name", &self.name)
            .field("bytes", &self.source.len())
            .field("statements", &self.live)
            .field("edits", &self.edits)
            .finish()
    }
}

/// Line and 1-based column of `offset` in `data`, given the line of a known earlier point.
pub(crate) fn line_col(data: &[u8], offset: usize) -> (u32, u32) {
    let offset = offset.min(data.len());
    let before = &data[..offset];
    let line = scan::count_newlines(before) + 1;
    let col = match memchr::memrchr(b'\n', before) {
        Some(nl) => offset - nl,
        None => offset + 1,
    };
    (
        line.min(u32::MAX as usize) as u32,
        col.min(u32::MAX as usize) as u32,
    )
}

fn column_at(data: &[u8], offset: usize) -> u32 {
    let offset = offset.min(data.len());
    let col = match memchr::memrchr(b'\n', &data[..offset]) {
        Some(nl) => offset - nl,
        None => offset + 1,
    };
    col.min(u32::MAX as usize) as u32
}

/// Splits a gap of trivia into the part that stays when the statement after it is deleted
/// (comments, blank lines) and the part that belongs to the statement (its line break and
/// indentation). The split is always in the whitespace after the last comment, so nothing
/// inserted at it can land inside a comment.
fn split_gap(gap: &[u8]) -> (&[u8], &[u8]) {
    let ws_start = gap
        .iter()
        .rposition(|b| !b.is_ascii_whitespace())
        .map_or(0, |i| i + 1);
    let cut = match memchr::memrchr(b'\n', &gap[ws_start..]) {
        Some(i) => {
            let nl = ws_start + i;
            if nl > ws_start && gap[nl - 1] == b'\r' {
                nl - 1
            } else {
                nl
            }
        }
        None => ws_start,
    };
    gap.split_at(cut)
}

impl Document {
    /// Reads a document from bytes with default options (strict, parallel when large).
    pub fn parse(data: impl Into<Data>) -> crate::Result<Document> {
        Document::parse_with(data, &ReadOptions::default())
    }

    /// Reads a document from bytes, keeping a broken tail (see [`ReadOptions::lenient`]).
    pub fn parse_lenient(data: impl Into<Data>) -> crate::Result<Document> {
        Document::parse_with(
            data,
            &ReadOptions {
                lenient: true,
                ..ReadOptions::default()
            },
        )
    }

    /// Reads a document from bytes.
    pub fn parse_with(data: impl Into<Data>, options: &ReadOptions) -> crate::Result<Document> {
        let source: Data = data.into();
        let threads = match options.threads {
            0 if source.len() >= 32 << 20 => rayon::current_num_threads(),
            0 => 1,
            n => n,
        };
        // The header comments come first: their code page decides how strings are read.
        let cp =
            CodePage::of_encoding(Header::parse(&source[..source.len().min(1 << 16)]).encoding());
        let scanned = if threads > 1 {
            super::parallel::scan(&source, threads, cp)
        } else {
            record::scan_range(&source, 0, source.len(), 1, cp)
        };
        // A file that shrank under its memory map was scanned on zeros: an error.
        source.check()?;
        Document::from_scan(source, scanned, options.lenient)
    }

    fn from_scan(source: Data, scanned: ScanOutput, lenient: bool) -> crate::Result<Document> {
        if let Some(at) = scanned.too_large {
            let (line, col) = line_col(&source, at);
            return Err(crate::Error::Unsupported {
                location: Location::text(at as u64, line, col),
                what: "a statement longer than 4 GiB or past 1 TiB into the file".into(),
            });
        }
        let mut problems = Vec::new();
        if let Some(p) = scanned.problem {
            let (line, col) = line_col(&source, p.at);
            let location = Location::text(p.at as u64, line, col);
            if !lenient {
                return Err(crate::Error::format_at(
                    location,
                    p.problem.expected(),
                    "end of input",
                ));
            }
            problems.push(Diagnostic::new(
                Severity::Error,
                Code::UnexpectedEnd,
                location,
                format!("expected {}, found end of input", p.problem.expected()),
            ));
        }
        let first = scanned.records.first().map_or(scanned.end, Record::start);
        let header = Header::parse(&source[..first.min(source.len())]);
        let newline = Newline::detect(&source[..source.len().min(1 << 16)]);
        let original = scanned.records.len();
        Ok(Document {
            name: None,
            records: scanned.records,
            original,
            nodes: scanned.nodes,
            tail: scanned.end,
            arena: Vec::new(),
            replaced: HashMap::new(),
            order: None,
            edits: 0,
            live: original,
            code_page: CodePage::of_encoding(header.encoding()),
            header,
            preamble_edit: None,
            newline,
            problems,
            source,
        })
    }

    /// How many statements set the current node (createNode, select): what sizes a
    /// table of node names.
    pub(crate) fn node_statement_count(&self) -> usize {
        self.nodes.len()
    }

    /// Names the document's source (used in error locations).
    pub fn with_name(mut self, name: impl Into<String>) -> Self {
        let name = name.into();
        for p in &mut self.problems {
            if p.location.source.is_none() {
                p.location.source = Some(name.clone());
            }
        }
        self.name = Some(name);
        self
    }

    /// The source name given with [`Document::with_name`] (the path, for [`super::read`]).
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// The bytes as read.
    pub fn source(&self) -> &[u8] {
        &self.source
    }

    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The encoding of strings, from the `//Codeset:` header.
    pub fn encoding(&self) -> &'static encoding_rs::Encoding {
        self.header.encoding()
    }

    /// How the code page groups bytes into characters (strings of the double-byte code
    /// pages are read per character; see [`super::codepage`]).
    pub fn code_page(&self) -> CodePage {
        self.code_page
    }

    pub fn newline(&self) -> Newline {
        self.newline
    }

    /// The writing style for new statements in this document (its line breaks).
    pub fn style(&self) -> Style {
        Style {
            newline: self.newline.bytes().to_vec(),
            code_page: self.code_page(),
            ..Style::default()
        }
    }

    /// Problems met while reading leniently.
    pub fn problems(&self) -> &[Diagnostic] {
        &self.problems
    }

    /// Number of statements (deleted ones excluded).
    pub fn len(&self) -> usize {
        self.live
    }

    pub fn is_empty(&self) -> bool {
        self.live == 0
    }

    /// Number of ids handed out (original statements plus inserted ones, deleted included).
    pub fn id_count(&self) -> usize {
        self.records.len()
    }

    /// True when something was edited since reading.
    pub fn is_modified(&self) -> bool {
        self.edits > 0
    }

    /// The statement with this id (None for unknown or deleted ids).
    pub fn get(&self, id: StatementId) -> Option<Statement<'_>> {
        let rec = self.records.get(id as usize)?;
        (!rec.has(DELETED)).then_some(Statement { doc: self, id })
    }

    /// Statements in document order.
    pub fn statements(&self) -> Statements<'_> {
        let next = match &self.order {
            Some(o) => o.head,
            None if self.records.is_empty() => NONE,
            None => 0,
        };
        Statements { doc: self, next }
    }

    /// Statement ids in document order.
    pub fn ids(&self) -> Vec<StatementId> {
        self.statements().map(|s| s.id).collect()
    }

    /// The header comments and anything else before the first statement (as edited).
    pub fn preamble(&self) -> &[u8] {
        if let Some(p) = &self.preamble_edit {
            return p;
        }
        let first = self.records.first().map_or(self.tail, Record::start);
        split_gap(&self.source[..first.min(self.tail)]).0
    }

    /// Sets the version of the `//Maya ASCII <version> scene` header line; false (and
    /// nothing changed) when the file has no such line or already says so.
    pub fn set_header_version(&mut self, version: &str) -> bool {
        if self.header.version.as_deref() == Some(version) {
            return false;
        }
        let preamble = self.preamble().to_vec();
        let mut out = Vec::with_capacity(preamble.len() + version.len());
        let mut done = false;
        for (i, line) in preamble.split(|&b| b == b'\n').enumerate() {
            if i > 0 {
                out.push(b'\n');
            }
            let body = line.strip_suffix(b"\r").unwrap_or(line);
            if !done && body.starts_with(b"//Maya ASCII ") {
                out.extend_from_slice(format!("//Maya ASCII {version} scene").as_bytes());
                if body.len() < line.len() {
                    out.push(b'\r');
                }
                done = true;
            } else {
                out.extend_from_slice(line);
            }
        }
        if !done {
            return false;
        }
        self.preamble_edit = Some(out);
        self.header.version = Some(version.to_string());
        self.edits += 1;
        true
    }

    /// Everything after the last original statement (the `// End of` footer, if any).
    pub fn trailing_trivia(&self) -> &[u8] {
        &self.source[self.tail.min(self.source.len())..]
    }

    fn following(&self, id: u32) -> u32 {
        match &self.order {
            Some(o) => o.next.get(id as usize).copied().unwrap_or(NONE),
            None if (id as usize + 1) < self.records.len() => id + 1,
            None => NONE,
        }
    }

    fn preceding(&self, id: u32) -> u32 {
        match &self.order {
            Some(o) => o.prev.get(id as usize).copied().unwrap_or(NONE),
            None if id == 0 => NONE,
            None => id - 1,
        }
    }

    fn command_of(&self, id: u32) -> Command {
        match self.records.get(id as usize) {
            Some(r) if r.has(REPLACED) => self
                .replaced
                .get(&id)
                .map_or(Command::Other, |rep| rep.command),
            Some(r) => r.command(),
            None => Command::Other,
        }
    }

    fn text_of(&self, id: u32) -> &[u8] {
        let Some(rec) = self.records.get(id as usize) else {
            return &[];
        };
        if rec.has(REPLACED) {
            if let Some(rep) = self.replaced.get(&id) {
                return &self.arena[rep.start..rep.start + rep.len];
            }
        }
        let bytes: &[u8] = if rec.has(ARENA) {
            &self.arena
        } else {
            &self.source
        };
        bytes.get(rec.start()..rec.end()).unwrap_or_default()
    }

    /// The original gap before original statement `id`.
    fn gap_before(&self, id: u32) -> &[u8] {
        let id = id as usize;
        if id >= self.original {
            return &[];
        }
        let prev_end = if id == 0 {
            0
        } else {
            self.records[id - 1].end()
        };
        &self.source[prev_end..self.records[id].start()]
    }

    /// The statement that sets the current node for `id`: the nearest createNode or select
    /// before it (itself, for a createNode or select).
    fn context_of(&self, id: u32) -> Option<u32> {
        if self.edits == 0 && (id as usize) < self.original {
            let i = self.nodes.partition_point(|&n| n <= id);
            return i.checked_sub(1).map(|i| self.nodes[i]);
        }
        let mut cur = id;
        while cur != NONE {
            let rec = self.records.get(cur as usize)?;
            if !rec.has(DELETED) && self.command_of(cur).sets_current_node() {
                return Some(cur);
            }
            cur = self.preceding(cur);
        }
        None
    }

    // ----- edits -----

    /// Checks that `text` is exactly one complete statement (surrounding whitespace is
    /// dropped) and stores it in the arena.
    fn store(&mut self, text: &[u8]) -> crate::Result<(usize, usize, Command)> {
        let cp = self.code_page();
        let (start, end) = match scan::next_in(text, 0, true, cp) {
            Scan::Statement { start, end, .. } => (start, end),
            Scan::Broken { problem, at, .. } => {
                let (line, col) = line_col(text, at);
                return Err(crate::Error::format_at(
                    Location::text(at as u64, line, col),
                    problem.expected(),
                    "end of the new statement",
                )
                .with_source("new statement"));
            }
            _ => {
                return Err(crate::Error::Invalid(
                    "the new statement text is empty".into(),
                ))
            }
        };
        if !text[..start].iter().all(u8::is_ascii_whitespace)
            || !text[end..].iter().all(u8::is_ascii_whitespace)
        {
            return Err(crate::Error::Invalid(
                "the new statement text must be exactly one statement (found more, or comments)"
                    .into(),
            ));
        }
        let body = &text[start..end];
        if let Err(e) = parse::parse_in(body, cp) {
            let (line, col) = line_col(body, e.offset);
            return Err(crate::Error::format_at(
                Location::text(e.offset as u64, line, col),
                e.expected,
                e.found,
            )
            .with_source("new statement"));
        }
        let command = scan::command_at(body, 0);
        let at = self.arena.len();
        self.arena.extend_from_slice(body);
        Ok((at, body.len(), command))
    }

    fn live_record(&self, id: StatementId) -> crate::Result<Record> {
        match self.records.get(id as usize) {
            Some(r) if !r.has(DELETED) => Ok(*r),
            Some(_) => Err(crate::Error::Invalid(format!("statement {id} was deleted"))),
            None => Err(crate::Error::Invalid(format!("there is no statement {id}"))),
        }
    }

    /// Replaces a statement's text (exactly one statement); the id stays.
    pub fn replace(&mut self, id: StatementId, text: impl AsRef<[u8]>) -> crate::Result<()> {
        self.live_record(id)?;
        let (start, len, command) = self.store(text.as_ref())?;
        let rec = &mut self.records[id as usize];
        if rec.has(ARENA) {
            *rec = Record::new(start, len, 0, command, ARENA).ok_or_else(too_big)?;
        } else {
            rec.set(REPLACED);
            self.replaced.insert(
                id,
                Replacement {
                    start,
                    len,
                    command,
                },
            );
        }
        self.edits += 1;
        Ok(())
    }

    /// Replaces a statement with one written in Maya's style.
    pub fn replace_with(&mut self, id: StatementId, stmt: &Stmt) -> crate::Result<()> {
        let text = stmt.to_bytes(&self.style());
        self.replace(id, text)
    }

    /// Sets a statement's positional arguments, keeping its command and flags (flags that
    /// followed argument `i` still follow the new argument `i`); the statement is rewritten
    /// in Maya's style.
    pub fn set_args(&mut self, id: StatementId, args: &[Value]) -> crate::Result<()> {
        let stmt = {
            let s = self
                .get(id)
                .ok_or_else(|| crate::Error::Invalid(format!("there is no statement {id}")))?;
            let parsed = s.parse()?;
            rebuild_with_args(&parsed, args)
        };
        self.replace_with(id, &stmt)
    }

    /// Deletes a statement (its comments before it stay).
    pub fn delete(&mut self, id: StatementId) -> crate::Result<()> {
        self.live_record(id)?;
        self.records[id as usize].set(DELETED);
        self.live -= 1;
        self.edits += 1;
        Ok(())
    }

    fn order_mut(&mut self) -> &mut Order {
        let n = self.records.len() as u32;
        self.order.get_or_insert_with(|| Order {
            next: (0..n)
                .map(|i| if i + 1 == n { NONE } else { i + 1 })
                .collect(),
            prev: (0..n).map(|i| if i == 0 { NONE } else { i - 1 }).collect(),
            head: if n == 0 { NONE } else { 0 },
            tail: if n == 0 { NONE } else { n - 1 },
        })
    }

    fn new_record(&mut self, text: &[u8]) -> crate::Result<u32> {
        if self.records.len() >= NONE as usize - 1 {
            return Err(crate::Error::Invalid("too many statements".into()));
        }
        let (start, len, command) = self.store(text)?;
        let record = Record::new(start, len, 0, command, ARENA).ok_or_else(too_big)?;
        // The order must be made over the existing ids before the new one exists.
        self.order_mut();
        let id = self.records.len() as u32;
        self.records.push(record);
        let order = self.order.as_mut().expect("order was just created");
        order.next.push(NONE);
        order.prev.push(NONE);
        self.live += 1;
        self.edits += 1;
        Ok(id)
    }

    /// Inserts a statement after `anchor`; returns its id.
    pub fn insert_after(
        &mut self,
        anchor: StatementId,
        text: impl AsRef<[u8]>,
    ) -> crate::Result<StatementId> {
        self.insert_beside(anchor, text.as_ref(), true)
    }

    /// Inserts a statement before `anchor`; returns its id.
    pub fn insert_before(
        &mut self,
        anchor: StatementId,
        text: impl AsRef<[u8]>,
    ) -> crate::Result<StatementId> {
        self.insert_beside(anchor, text.as_ref(), false)
    }

    /// Links a new statement in next to `anchor`: after it, or (the mirror image, `next`
    /// and `prev` and `tail` and `head` swapped) before it.
    fn insert_beside(
        &mut self,
        anchor: StatementId,
        text: &[u8],
        after: bool,
    ) -> crate::Result<StatementId> {
        self.live_record(anchor)?;
        let id = self.new_record(text)?;
        let order = self.order.as_mut().expect("new_record creates the order");
        let (ahead, behind, end) = if after {
            (&mut order.next, &mut order.prev, &mut order.tail)
        } else {
            (&mut order.prev, &mut order.next, &mut order.head)
        };
        let beyond = ahead[anchor as usize];
        ahead[anchor as usize] = id;
        behind[id as usize] = anchor;
        ahead[id as usize] = beyond;
        if beyond == NONE {
            *end = id;
        } else {
            behind[beyond as usize] = id;
        }
        Ok(id)
    }

    /// Appends a statement after the last one (before the footer); returns its id.
    pub fn push(&mut self, text: impl AsRef<[u8]>) -> crate::Result<StatementId> {
        let id = self.new_record(text.as_ref())?;
        let order = self.order.as_mut().expect("new_record creates the order");
        let last = order.tail;
        order.prev[id as usize] = last;
        if last == NONE {
            order.head = id;
        } else {
            order.next[last as usize] = id;
        }
        order.tail = id;
        Ok(id)
    }

    /// Inserts a statement written in Maya's style after `anchor`.
    pub fn insert_stmt_after(
        &mut self,
        anchor: StatementId,
        stmt: &Stmt,
    ) -> crate::Result<StatementId> {
        let text = stmt.to_bytes(&self.style());
        self.insert_after(anchor, text)
    }

    // ----- writing -----

    /// Writes the document. Untouched statements and all trivia are copied byte for byte;
    /// an unchanged document is written as the exact bytes it was read from.
    pub fn write_to(&self, w: &mut impl Write) -> std::io::Result<()> {
        if self.edits == 0 {
            return w.write_all(&self.source);
        }
        let src: &[u8] = &self.source;
        let first = if self.original > 0 {
            self.records[0].start()
        } else {
            self.tail
        };
        let (preamble, first_attached) = split_gap(&src[..first.min(self.tail)]);
        w.write_all(self.preamble_edit.as_deref().unwrap_or(preamble))?;
        let newline = self.newline.bytes();
        let mut cur = match &self.order {
            Some(o) => o.head,
            None if self.records.is_empty() => NONE,
            None => 0,
        };
        while cur != NONE {
            let rec = self.records[cur as usize];
            if rec.has(ARENA) {
                if !rec.has(DELETED) {
                    w.write_all(newline)?;
                    if self.command_of(cur).acts_on_current_node() {
                        w.write_all(b"\t")?;
                    }
                    w.write_all(self.text_of(cur))?;
                }
            } else {
                let gap = if cur == 0 {
                    first_attached
                } else {
                    self.gap_before(cur)
                };
                if rec.has(DELETED) {
                    if cur != 0 {
                        w.write_all(split_gap(gap).0)?;
                    }
                } else {
                    w.write_all(gap)?;
                    w.write_all(self.text_of(cur))?;
                }
            }
            cur = self.following(cur);
        }
        w.write_all(&src[self.tail.min(src.len())..])
    }

    /// The document's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.source.len() + self.arena.len() + 64);
        // Writing into a Vec cannot fail.
        let _ = self.write_to(&mut out);
        out
    }

    /// Writes the document to a logical name atomically (`.gz` names are compressed).
    pub fn write(&self, name: &str) -> crate::Result<()> {
        let mut out = crate::io::create(name)?;
        self.write_to(&mut out)
            .map_err(|e| crate::Error::io(name, e))?;
        out.commit()
    }
}

fn too_big() -> crate::Error {
    crate::Error::Invalid("statement too large".into())
}

/// A statement with new positional arguments, flags kept verbatim at their positions.
fn rebuild_with_args(parsed: &Parsed<'_>, args: &[Value]) -> Stmt {
    let mut stmt = Stmt::new(String::from_utf8_lossy(parsed.word).into_owned());
    let mut flags = parsed.flags.iter().peekable();
    for (i, value) in args.iter().enumerate() {
        while let Some(f) = flags.next_if(|f| f.position <= i) {
            stmt = push_raw_flag(stmt, parsed, f);
        }
        stmt = stmt.arg(value.clone());
    }
    for f in flags {
        stmt = push_raw_flag(stmt, parsed, f);
    }
    stmt
}

fn push_raw_flag(stmt: Stmt, parsed: &Parsed<'_>, f: &parse::Flag<'_>) -> Stmt {
    let values: Vec<Value> = parsed
        .args_of(f)
        .iter()
        .map(|a| Value::Raw(a.raw.to_vec()))
        .collect();
    stmt.flag(&String::from_utf8_lossy(f.name), values)
}

/// Statements in document order.
pub struct Statements<'d> {
    doc: &'d Document,
    next: u32,
}

impl<'d> Iterator for Statements<'d> {
    type Item = Statement<'d>;

    fn next(&mut self) -> Option<Statement<'d>> {
        while self.next != NONE {
            let id = self.next;
            self.next = self.doc.following(id);
            if !self.doc.records[id as usize].has(DELETED) {
                return Some(Statement { doc: self.doc, id });
            }
        }
        None
    }
}

/// A view of one statement of a [`Document`]. Cheap to copy; everything beyond the command
/// is computed from the statement's bytes when asked.
#[derive(Clone, Copy)]
pub struct Statement<'d> {
    doc: &'d Document,
    id: StatementId,
}

impl std::fmt::Debug for Statement<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Statement")
            .field("id", &self.id)
            .field("command", &self.command())
            .field("text", &String::from_utf8_lossy(self.text()))
            .finish()
    }
}

impl<'d> Statement<'d> {
    pub fn id(&self) -> StatementId {
        self.id
    }

    pub fn document(&self) -> &'d Document {
        self.doc
    }

    fn record(&self) -> Record {
        self.doc.records[self.id as usize]
    }

    pub fn command(&self) -> Command {
        self.doc.command_of(self.id)
    }

    /// The command word as written (`setAttr`, or a foreign word such as `python`).
    pub fn word(&self) -> &'d [u8] {
        scan::command_word(self.text(), 0)
    }

    /// The statement's bytes, from its command word to its `;`.
    pub fn text(&self) -> &'d [u8] {
        self.doc.text_of(self.id)
    }

    /// Byte range in the source, for statements read from it and not replaced.
    pub fn span(&self) -> Option<Range<u64>> {
        let r = self.record();
        (!r.has(ARENA) && !r.has(REPLACED)).then(|| r.start() as u64..r.end() as u64)
    }

    /// Byte range in the source where this statement was read (also after replacement).
    pub fn original_span(&self) -> Option<Range<u64>> {
        let r = self.record();
        (!r.has(ARENA)).then(|| r.start() as u64..r.end() as u64)
    }

    /// 1-based line where the statement starts in the source (None for new statements).
    pub fn line(&self) -> Option<u32> {
        let r = self.record();
        (!r.has(ARENA)).then_some(r.line())
    }

    /// 1-based column (in bytes) where the statement starts in the source.
    pub fn column(&self) -> Option<u32> {
        let r = self.record();
        (!r.has(ARENA)).then(|| column_at(&self.doc.source, r.start()))
    }

    /// Where the statement is, for messages.
    pub fn location(&self) -> Location {
        let r = self.record();
        let mut loc = if r.has(ARENA) {
            Location::at(r.start() as u64)
        } else {
            Location::text(
                r.start() as u64,
                r.line(),
                column_at(&self.doc.source, r.start()),
            )
        };
        loc.source = Some(match (r.has(ARENA), &self.doc.name) {
            (true, _) => format!("new statement {}", self.id),
            (false, Some(n)) => n.clone(),
            (false, None) => "<input>".into(),
        });
        loc
    }

    /// True when the input ended before this statement's `;` (lenient reads only).
    pub fn is_complete(&self) -> bool {
        !self.record().has(INCOMPLETE) || self.record().has(REPLACED)
    }

    /// True for statements inserted since reading.
    pub fn is_new(&self) -> bool {
        self.record().has(ARENA)
    }

    /// True for statements replaced since reading.
    pub fn is_replaced(&self) -> bool {
        self.record().has(REPLACED)
    }

    /// The whitespace and comments between the previous statement and this one, as they
    /// will be written.
    pub fn leading_trivia(&self) -> Vec<u8> {
        let r = self.record();
        if r.has(ARENA) {
            let mut t = self.doc.newline.bytes().to_vec();
            if self.command().acts_on_current_node() {
                t.push(b'\t');
            }
            return t;
        }
        self.doc.gap_before(self.id).to_vec()
    }

    /// The tokens of the statement (significant ones only), strings read in the file's
    /// code page.
    pub fn tokens(&self) -> super::lexer::Lexer<'d> {
        super::lexer::Lexer::new(self.text()).with_code_page(self.doc.code_page())
    }

    /// Parses command, flags and arguments (strings in the file's code page); errors are
    /// located in the source.
    pub fn parse(&self) -> crate::Result<Parsed<'d>> {
        let text = self.text();
        parse::parse_in(text, self.doc.code_page()).map_err(|e| {
            let loc = self.location_of(e.offset);
            crate::Error::format_at(loc, e.expected, e.found)
        })
    }

    /// [`Statement::parse`] keeping only the first `keep` positional arguments, and their
    /// total count (see [`parse::parse_capped`]).
    pub fn parse_capped(&self, keep: usize) -> crate::Result<(Parsed<'d>, usize)> {
        let mut parsed = Parsed::empty(self.text());
        let total = self.parse_capped_into(keep, &mut parsed)?;
        Ok((parsed, total))
    }

    /// [`Statement::parse_capped`] into a reused `parsed` (see
    /// [`parse::parse_capped_into`]); returns the positional count.
    pub fn parse_capped_into(&self, keep: usize, parsed: &mut Parsed<'d>) -> crate::Result<usize> {
        self.parse_capped_into_in(keep, self.doc.code_page(), parsed)
    }

    /// [`Statement::parse_capped_into`] in code page `cp`, the document's
    /// ([`Document::code_page`]) looked up once by a caller that parses every statement.
    pub fn parse_capped_into_in(
        &self,
        keep: usize,
        cp: CodePage,
        parsed: &mut Parsed<'d>,
    ) -> crate::Result<usize> {
        let text = self.text();
        parse::parse_capped_into(text, keep, cp, parsed).map_err(|e| {
            let loc = self.location_of(e.offset);
            crate::Error::format_at(loc, e.expected, e.found)
        })
    }

    /// The location of byte `offset` of the statement's text.
    pub fn location_of(&self, offset: usize) -> Location {
        let mut loc = self.location();
        let text = self.text();
        let offset = offset.min(text.len());
        loc.offset += offset as u64;
        if let (Some(line), Some(col)) = (loc.line, loc.column) {
            let before = &text[..offset];
            let newlines = scan::count_newlines(before) as u32;
            loc.line = Some(line.saturating_add(newlines));
            loc.column = Some(match memchr::memrchr(b'\n', before) {
                Some(nl) => (offset - nl) as u32,
                None => col.saturating_add(offset as u32),
            });
        }
        loc
    }

    /// The createNode or select statement whose node this statement acts on (the nearest
    /// one before it; the statement itself for a createNode or select).
    pub fn node_context(&self) -> Option<Statement<'d>> {
        self.doc
            .context_of(self.id)
            .map(|id| Statement { doc: self.doc, id })
    }

    /// For a createNode, the `-n` name; for a select, its first object; for any other
    /// statement, the name of its context's node.
    pub fn node_name(&self) -> Option<Vec<u8>> {
        match self.command() {
            Command::CreateNode => {
                let p = self.parse().ok()?;
                p.flag_value("n").map(|a| a.bytes().into_owned())
            }
            Command::Select => {
                let p = self.parse().ok()?;
                p.args.first().map(|a| a.bytes().into_owned())
            }
            _ => self.node_context()?.node_name(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCENE: &[u8] = b"//Maya ASCII 2024 scene\n//Name: t.ma\n//Codeset: UTF-8\nrequires maya \"2024\";\n// nodes\ncreateNode transform -n \"a\";\n\tsetAttr \".t\" -type \"double3\" 1 2 3 ;\n\tsetAttr \".v\" no;\ncreateNode mesh -n \"aShape\" -p \"a\";\n\tsetAttr \".x\" 1;\nconnectAttr \"a.t\" \"aShape.x\";\n// End of t.ma\n";

    #[test]
    fn unchanged_documents_write_their_input() {
        let doc = Document::parse(SCENE.to_vec()).unwrap();
        assert_eq!(doc.len(), 7);
        assert_eq!(doc.to_bytes(), SCENE);
        assert_eq!(doc.header().version.as_deref(), Some("2024"));
        assert_eq!(doc.trailing_trivia(), b"\n// End of t.ma\n");
        assert!(doc.preamble().starts_with(b"//Maya ASCII 2024 scene"));
        let s = doc.get(2).unwrap();
        assert_eq!(s.command(), Command::SetAttr);
        assert_eq!(s.line(), Some(7));
        assert_eq!(s.column(), Some(2));
        assert_eq!(s.node_context().unwrap().id(), 1);
        assert_eq!(s.node_name().as_deref(), Some(&b"a"[..]));
        assert_eq!(
            doc.get(5).unwrap().node_name().as_deref(),
            Some(&b"aShape"[..])
        );
        assert_eq!(doc.get(0).unwrap().node_context().map(|s| s.id()), None);
    }

    #[test]
    fn edits_change_only_what_they_touch() {
        let mut doc = Document::parse(SCENE.to_vec()).unwrap();
        doc.set_args(2, &[".t".into(), 4.0.into(), 5.5.into(), 6.0.into()])
            .unwrap();
        let out = doc.to_bytes();
        let want = String::from_utf8_lossy(SCENE).replace(
            "setAttr \".t\" -type \"double3\" 1 2 3 ;",
            "setAttr \".t\" -type \"double3\" 4 5.5 6 ;",
        );
        assert_eq!(String::from_utf8_lossy(&out), want);

        let new = doc.insert_after(3, "setAttr \".w\" yes;").unwrap();
        assert_eq!(new, 7);
        doc.delete(6).unwrap();
        let before = doc.insert_before(0, "fileInfo \"a\" \"b\";").unwrap();
        let out = String::from_utf8(doc.to_bytes()).unwrap();
        assert!(out.starts_with("//Maya ASCII 2024 scene\n//Name: t.ma\n//Codeset: UTF-8\nfileInfo \"a\" \"b\";\nrequires"), "{out}");
        assert!(
            out.contains("\tsetAttr \".v\" no;\n\tsetAttr \".w\" yes;\ncreateNode mesh"),
            "{out}"
        );
        assert!(
            out.ends_with("\tsetAttr \".x\" 1;\n// End of t.ma\n"),
            "{out}"
        );
        assert_eq!(
            doc.get(new).unwrap().node_name().as_deref(),
            Some(&b"a"[..])
        );
        assert!(doc.get(6).is_none());
        assert_eq!(doc.ids()[0], before);
        // The result re-reads with the same statements.
        let again = Document::parse(out.into_bytes()).unwrap();
        let a: Vec<Vec<u8>> = doc.statements().map(|s| s.text().to_vec()).collect();
        let b: Vec<Vec<u8>> = again.statements().map(|s| s.text().to_vec()).collect();
        assert_eq!(a, b);
    }

    #[test]
    fn deleting_keeps_comments_and_bad_text_is_refused() {
        let mut doc = Document::parse(SCENE.to_vec()).unwrap();
        doc.delete(1).unwrap();
        let out = String::from_utf8(doc.to_bytes()).unwrap();
        assert!(
            out.contains("requires maya \"2024\";\n// nodes\n\tsetAttr \".t\""),
            "{out}"
        );
        assert!(doc.replace(0, "a; b;").is_err());
        assert!(doc.replace(0, "setAttr \"x").is_err());
        assert!(doc.replace(0, "").is_err());
        assert!(doc.replace(1, "setAttr \".a\" 1;").is_err());
        assert!(doc.insert_after(99, "setAttr \".a\" 1;").is_err());
        doc.replace(0, "  requires maya \"2025\";\n").unwrap();
        assert!(String::from_utf8(doc.to_bytes())
            .unwrap()
            .contains("\nrequires maya \"2025\";\n// nodes"));
    }

    #[test]
    fn inserts_never_land_inside_comments() {
        let text = b"//Maya ASCII\n/* a\nb */ setAttr \".a\" 1;\n/* c\n*/\tsetAttr \".b\" 2;";
        let mut doc = Document::parse(text.to_vec()).unwrap();
        doc.insert_before(0, "requires maya \"2024\";").unwrap();
        doc.insert_before(1, "setAttr \".c\" 3;").unwrap();
        let out = doc.to_bytes();
        let again = Document::parse(out.clone()).unwrap();
        let texts: Vec<&[u8]> = again.statements().map(|s| s.text()).collect();
        assert_eq!(texts.len(), 4, "{}", String::from_utf8_lossy(&out));
        assert_eq!(
            split_gap(b"\n/* a\nb */ "),
            (&b"\n/* a\nb */"[..], &b" "[..])
        );
        assert_eq!(split_gap(b"// c\r\n\t"), (&b"// c"[..], &b"\r\n\t"[..]));
        assert_eq!(split_gap(b"\n\n\t"), (&b"\n"[..], &b"\n\t"[..]));
        doc.delete(1).unwrap();
        let again = Document::parse(doc.to_bytes()).unwrap();
        let texts: Vec<&[u8]> = again.statements().map(|s| s.text()).collect();
        assert_eq!(
            texts,
            vec![
                &b"requires maya \"2024\";"[..],
                b"setAttr \".a\" 1;",
                b"setAttr \".c\" 3;"
            ]
        );
    }

    #[test]
    fn crlf_and_broken_tails() {
        let crlf = String::from_utf8_lossy(SCENE)
            .replace('\n', "\r\n")
            .into_bytes();
        let mut doc = Document::parse(crlf.clone()).unwrap();
        assert_eq!(doc.newline(), Newline::CrLf);
        assert_eq!(doc.to_bytes(), crlf);
        doc.push("connectAttr \"a.v\" \"aShape.v\";").unwrap();
        let out = doc.to_bytes();
        assert!(out.ends_with(b"\r\nconnectAttr \"a.v\" \"aShape.v\";\r\n// End of t.ma\r\n"));

        let broken = b"//Maya ASCII 2024 scene\nsetAttr \".a\" \"open".to_vec();
        let e = Document::parse(broken.clone()).unwrap_err().to_string();
        assert!(e.contains("2:14"), "{e}");
        let doc = Document::parse_lenient(broken.clone()).unwrap();
        assert_eq!(doc.problems().len(), 1);
        assert!(!doc.get(0).unwrap().is_complete());
        assert_eq!(doc.to_bytes(), broken);
    }
}
