//! Maya ASCII scenes (.ma): a lossless, streaming, fast reader and writer.
//!
//! Layers, each a module with one job:
//! - [`scan`]: finds statement boundaries with `memchr` (strings, comments, braces, `;`);
//! - `record`: one 16-byte record per statement (span, command, line) made by one pass;
//! - `parallel`: the same pass on all cores, cut at guessed statement starts and checked;
//! - [`lexer`] and [`parse`](mod@parse): tokens with spans, then flags (by each command's arity table,
//!   [`command`]) and positional arguments, parsed lazily per statement;
//! - [`text`]: string escapes, Maya's number spelling, booleans; [`header`]: the header
//!   comments and the codeset (decoded with `encoding_rs`); [`codepage`]: where characters
//!   end in the double-byte code pages (932, 936, 949, 950), so that escapes are read per
//!   character;
//! - [`document`]: the whole file with trivia, stable statement ids, edits, the writer that
//!   copies untouched bytes; [`format`](mod@format): new statements in Maya's style; [`build`]: a new
//!   file in the prescribed section order;
//! - [`stream`]: statements of a file of any size in constant memory;
//! - [`check`](mod@check): the validator.
//!
//! `write(read(f)) == f` byte for byte for every file, CRLF, code pages and `.ma.gz`
//! included. Nothing here ever executes scene code: foreign statements are opaque bytes.

pub mod build;
pub mod check;
pub mod codepage;
pub mod command;
pub mod document;
pub(crate) mod edit;
pub mod format;
pub mod header;
pub mod lexer;
pub(crate) mod light;
pub(crate) mod parallel;
pub mod parse;
pub(crate) mod record;
pub mod scan;
pub mod stream;
pub mod text;
pub mod value;

pub use build::SceneBuilder;
pub use check::{check, check_bytes, CheckReport};
pub use codepage::CodePage;
pub use command::{Command, FlagSpec};
pub use document::{Document, Newline, ReadOptions, Statement, StatementId, Statements};
/// The encoding type of [`Document::encoding`] (re-exported so callers need no `encoding_rs`).
pub use encoding_rs::Encoding;
pub use format::{Part, Stmt, StmtWriter, Style, Value};
pub use header::{encoding_for_codeset, Header};
pub use lexer::{Lexer, Token, TokenKind};
pub use parse::{Arg, ArgKind, Flag, Parsed};
// The attribute schema moved below this layer (`crate::schema`); its old path keeps working.
pub use crate::schema;
pub use stream::{OwnedStatement, StatementReader, StreamStatement};

impl From<Vec<u8>> for crate::io::Data {
    fn from(v: Vec<u8>) -> Self {
        crate::io::Data::Owned(v)
    }
}

/// Reads a .ma file (any logical name; `.gz` / `.Z` decompressed by content) strictly.
pub fn read(name: &str) -> crate::Result<Document> {
    read_with(&crate::io::Opener::new(), name, &ReadOptions::default())
}

/// [`read`] with an opener and options.
pub fn read_with(
    opener: &crate::io::Opener,
    name: &str,
    options: &ReadOptions,
) -> crate::Result<Document> {
    let data = opener.read(name)?;
    Document::parse_with(data, options)
        .map(|d| d.with_name(name))
        .map_err(|e| e.with_source(name))
}

/// Parses bytes strictly.
pub fn parse(bytes: impl Into<crate::io::Data>) -> crate::Result<Document> {
    Document::parse(bytes)
}
