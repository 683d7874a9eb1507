//! Statements of a file of any size in constant memory: a buffer that holds the statement
//! being read (it grows only for a statement longer than itself), the same scanner as the
//! whole-document reader, and the trivia between statements so that a copier can rebuild
//! the exact input.

use std::io::Read;

use super::codepage::CodePage;
use super::command::Command;
use super::scan::{self, Scan};
use crate::error::Location;

/// Default buffer size.
const BUFFER: usize = 1 << 20;

/// One statement read from a stream, borrowed from the reader's buffer.
#[derive(Debug, Clone, Copy)]
pub struct StreamStatement<'a> {
    /// Whitespace and comments between the previous statement and this one.
    pub leading: &'a [u8],
    /// The statement's bytes, command word to `;`.
    pub text: &'a [u8],
    /// Offset of the statement's first byte in the (decompressed) input.
    pub offset: u64,
    /// 1-based line of the statement's first byte.
    pub line: u64,
    pub command: Command,
    /// The text of the createNode or select statement that sets the current node for this
    /// statement (the statement itself for a createNode or select).
    pub context: Option<&'a [u8]>,
    /// Position in the input, counting from 0.
    pub index: u64,
}

impl StreamStatement<'_> {
    /// An owned copy.
    pub fn to_owned(&self) -> OwnedStatement {
        OwnedStatement {
            leading: self.leading.to_vec(),
            text: self.text.to_vec(),
            offset: self.offset,
            line: self.line,
            command: self.command,
            context: self.context.map(<[u8]>::to_vec),
            index: self.index,
        }
    }
}

/// An owned [`StreamStatement`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OwnedStatement {
    pub leading: Vec<u8>,
    pub text: Vec<u8>,
    pub offset: u64,
    pub line: u64,
    pub command: Command,
    pub context: Option<Vec<u8>>,
    pub index: u64,
}

/// Reads statements one at a time from any [`Read`].
pub struct StatementReader<R> {
    reader: R,
    name: Option<String>,
    buf: Vec<u8>,
    /// Unconsumed data starts here (just past the last statement given out).
    start: usize,
    filled: usize,
    eof: bool,
    /// Input offset of `buf[0]`.
    base: u64,
    /// Line number at `buf[start]`.
    line: u64,
    max_statement: usize,
    context: Vec<u8>,
    has_context: bool,
    index: u64,
    finished: bool,
    /// The code page the header names, once the first bytes are in (see
    /// [`StatementReader::code_page`]).
    code_page: Option<CodePage>,
    encoding: &'static encoding_rs::Encoding,
}

impl StatementReader<Box<dyn Read + Send>> {
    /// Opens a logical name for streaming (`.gz` / `.Z` decompressed on the fly).
    pub fn open(name: &str) -> crate::Result<Self> {
        Self::open_with(&crate::io::Opener::new(), name)
    }

    /// [`StatementReader::open`] with an opener (search paths, permissions).
    pub fn open_with(opener: &crate::io::Opener, name: &str) -> crate::Result<Self> {
        let reader = opener.reader(name)?;
        Ok(StatementReader::new(reader).with_name(name))
    }
}

impl<R: Read> StatementReader<R> {
    pub fn new(reader: R) -> Self {
        StatementReader {
            reader,
            name: None,
            buf: Vec::new(),
            start: 0,
            filled: 0,
            eof: false,
            base: 0,
            line: 1,
            max_statement: usize::MAX,
            context: Vec::new(),
            has_context: false,
            index: 0,
            finished: false,
            code_page: None,
            encoding: encoding_rs::UTF_8,
        }
    }

    /// Reads the first bytes if none are read yet, so that [`StatementReader::encoding`]
    /// and [`StatementReader::code_page`] know the header before the first statement.
    pub fn read_header(&mut self) -> crate::Result<()> {
        if self.code_page.is_none() {
            if self.filled == 0 && !self.eof {
                self.refill()?;
            }
            self.note_header();
        }
        Ok(())
    }

    /// Where the first statement's scan starts, once the header is read: a UTF-8
    /// byte-order mark before the header is trivia (the first leading). Out of the
    /// per-statement path.
    #[cold]
    #[inline(never)]
    fn before_first(&mut self) -> usize {
        if self.code_page.is_none() && (self.filled > 0 || self.eof) {
            self.note_header();
        }
        match (self.base, self.start) {
            (0, 0) if self.buf[..self.filled].starts_with(crate::detect::BOM) => {
                crate::detect::BOM.len()
            }
            _ => self.start,
        }
    }

    fn note_header(&mut self) {
        // The header comments are at the very start and well inside one buffer.
        let header = super::header::Header::parse(&self.buf[..self.filled]);
        self.encoding = header.encoding();
        self.code_page = Some(CodePage::of_encoding(self.encoding));
    }

    /// The encoding the header's `//Codeset:` names (UTF-8 until the first bytes are read,
    /// and when it names none): decode statement text with it, as [`super::Document`] does.
    pub fn encoding(&self) -> &'static encoding_rs::Encoding {
        self.encoding
    }

    /// How the file's code page groups bytes into characters (from its `//Codeset:`
    /// header; single-byte until the first bytes are read). Strings are scanned in it.
    pub fn code_page(&self) -> CodePage {
        self.code_page.unwrap_or_default()
    }

    /// Names the source for error locations.
    pub fn with_name(mut self, name: &str) -> Self {
        self.name = Some(name.to_string());
        self
    }

    /// Fails instead of buffering a statement longer than `bytes` (default: no limit; the
    /// buffer then grows to the longest statement of the input).
    pub fn max_statement(mut self, bytes: usize) -> Self {
        self.max_statement = bytes.max(1024);
        self
    }

    fn io_error(&self, e: std::io::Error) -> crate::Error {
        crate::Error::io(self.name.clone().unwrap_or_else(|| "<stream>".into()), e)
    }

    fn located(&self, at: usize, expected: &str, found: &str) -> crate::Error {
        // The line of `at`: the line at `start` plus the breaks in between.
        let at = at.min(self.filled);
        let lo = self.start.min(at);
        let line = self.line + scan::count_newlines(&self.buf[lo..at]) as u64;
        let col = match memchr::memrchr(b'\n', &self.buf[..at]) {
            Some(nl) => Some(at - nl),
            None if self.base == 0 => Some(at + 1),
            // The line started before the buffer: the column is not known any more.
            None => None,
        };
        let mut loc = Location::text(self.base + at as u64, line.min(u32::MAX as u64) as u32, 0);
        loc.column = col.map(|c| c.min(u32::MAX as usize) as u32);
        let e = crate::Error::format_at(loc, expected, found);
        match &self.name {
            Some(n) => e.with_source(n),
            None => e,
        }
    }

    /// Moves unconsumed bytes to the front and reads until the buffer is full or the input
    /// ends; grows the buffer when one statement fills it.
    fn refill(&mut self) -> crate::Result<()> {
        if self.start > 0 {
            self.buf.copy_within(self.start..self.filled, 0);
            self.base += self.start as u64;
            self.filled -= self.start;
            self.start = 0;
        }
        if self.buf.is_empty() {
            self.buf.resize(BUFFER, 0);
        } else if self.filled == self.buf.len() {
            if self.buf.len() >= self.max_statement {
                return Err(self.located(
                    0,
                    "a statement shorter than the reader's limit",
                    &format!("more than {} bytes without an end", self.max_statement),
                ));
            }
            let grown = self
                .buf
                .len()
                .saturating_mul(2)
                .min(self.max_statement.max(BUFFER));
            self.buf.resize(grown, 0);
        }
        while self.filled < self.buf.len() {
            match self.reader.read(&mut self.buf[self.filled..]) {
                Ok(0) => {
                    self.eof = true;
                    break;
                }
                Ok(n) => self.filled += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(self.io_error(e)),
            }
        }
        Ok(())
    }

    /// The next statement, or `None` at the end of the input (then [`Self::trailing`]
    /// holds the trivia after the last statement). A broken end of input (unterminated
    /// string or comment, missing `;`) is an error located in the input.
    pub fn next_statement(&mut self) -> crate::Result<Option<StreamStatement<'_>>> {
        if self.finished {
            return Ok(None);
        }
        loop {
            // Until the first statement: the header's code page, and a byte-order mark.
            let from = if self.index == 0 {
                self.before_first()
            } else {
                self.start
            };
            let cp = self.code_page();
            let data = &self.buf[..self.filled];
            match scan::next_in(data, from, self.eof, cp) {
                Scan::Statement {
                    start,
                    end,
                    gap_lines,
                    lines,
                } => {
                    let line = self.line + gap_lines as u64;
                    let text = &data[start..end];
                    let command = scan::command_at(text, 0);
                    if command.sets_current_node() {
                        self.context.clear();
                        self.context.extend_from_slice(text);
                        self.has_context = true;
                    }
                    let leading_start = self.start;
                    self.line = line + lines as u64;
                    self.start = end;
                    let index = self.index;
                    self.index += 1;
                    let data = &self.buf[..self.filled];
                    return Ok(Some(StreamStatement {
                        leading: &data[leading_start..start],
                        text: &data[start..end],
                        offset: self.base + start as u64,
                        line,
                        command,
                        context: self.has_context.then_some(self.context.as_slice()),
                        index,
                    }));
                }
                Scan::End if self.eof => {
                    self.finished = true;
                    return Ok(None);
                }
                Scan::End | Scan::NeedMore { .. } => {
                    if self.eof {
                        self.finished = true;
                        return Ok(None);
                    }
                    self.refill()?;
                }
                Scan::Broken { problem, at, .. } => {
                    self.finished = true;
                    return Err(self.located(at, problem.expected(), "end of input"));
                }
            }
        }
    }

    /// After the last statement: the whitespace and comments that end the input.
    pub fn trailing(&self) -> &[u8] {
        if self.finished {
            &self.buf[self.start..self.filled]
        } else {
            &[]
        }
    }

    /// Statements read so far.
    pub fn count(&self) -> u64 {
        self.index
    }

    /// An iterator of owned statements.
    pub fn into_owned_iter(self) -> OwnedStatements<R> {
        OwnedStatements { reader: self }
    }
}

/// Iterator of [`OwnedStatement`]s (allocates per statement; use
/// [`StatementReader::next_statement`] for zero-copy reading).
pub struct OwnedStatements<R> {
    reader: StatementReader<R>,
}

impl<R> OwnedStatements<R> {
    /// The reader, to get at [`StatementReader::trailing`] after the end.
    pub fn reader(&self) -> &StatementReader<R> {
        &self.reader
    }
}

impl<R: Read> Iterator for OwnedStatements<R> {
    type Item = crate::Result<OwnedStatement>;

    fn next(&mut self) -> Option<Self::Item> {
        match self.reader.next_statement() {
            Ok(Some(s)) => Some(Ok(s.to_owned())),
            Ok(None) => None,
            Err(e) => Some(Err(e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A reader that hands out at most `step` bytes per call.
    struct Trickle<'a> {
        data: &'a [u8],
        step: usize,
    }

    impl Read for Trickle<'_> {
        fn read(&mut self, out: &mut [u8]) -> std::io::Result<usize> {
            let n = self.step.min(out.len()).min(self.data.len());
            out[..n].copy_from_slice(&self.data[..n]);
            self.data = &self.data[n..];
            Ok(n)
        }
    }

    fn rebuild(data: &[u8], step: usize) -> (Vec<u8>, Vec<OwnedStatement>) {
        let mut r = StatementReader::new(Trickle { data, step });
        let mut out = Vec::new();
        let mut all = Vec::new();
        while let Some(s) = r.next_statement().unwrap() {
            out.extend_from_slice(s.leading);
            out.extend_from_slice(s.text);
            all.push(s.to_owned());
        }
        out.extend_from_slice(r.trailing());
        (out, all)
    }

    #[test]
    fn copies_the_input_exactly_across_buffer_boundaries() {
        let mut data = b"//Maya ASCII 2024 scene\n".to_vec();
        for i in 0..40_000 {
            data.extend_from_slice(
                format!("createNode transform -n \"n{i}\";\n\tsetAttr \".t\" -type \"double3\" {i} 0 0 ;\n// c {i}\n").as_bytes(),
            );
        }
        // One statement far bigger than the buffer.
        data.extend_from_slice(b"setAttr \".big\" -type \"string\" \"");
        data.extend_from_slice(&vec![b'x'; 3 * BUFFER + 17]);
        data.extend_from_slice(b"\";\n// End of x.ma\n");
        for step in [7, 4096, 1 << 20] {
            let (out, all) = rebuild(&data, step);
            assert_eq!(out, data);
            assert_eq!(all.len(), 80_001);
            assert_eq!(all[1].line, 3);
            assert_eq!(
                all[1].context.as_deref(),
                Some(&b"createNode transform -n \"n0\";"[..])
            );
            assert_eq!(all[80_000].command, Command::SetAttr);
        }
    }

    #[test]
    fn broken_input_is_located_and_limits_hold() {
        let data = b"setAttr \".a\" 1;\nsetAttr \".b\" \"open\n";
        let mut r = StatementReader::new(&data[..]).with_name("x.ma");
        assert!(r.next_statement().unwrap().is_some());
        let e = r.next_statement().unwrap_err().to_string();
        assert!(e.contains("x.ma:2:14"), "{e}");
        assert!(r.next_statement().unwrap().is_none());

        let big = vec![b'a'; 5 << 20];
        let mut r = StatementReader::new(&big[..]).max_statement(2 << 20);
        assert!(r.next_statement().is_err());
    }
}
