//! Reports of Maya ASCII files read as statements: `mayaio stats --json` (statements per
//! command, sizes, header), `mayaio check --json` records, `mayaio grep --json` matches.

use std::collections::BTreeMap;
use std::io::Read;

use serde::Serialize;

use crate::ascii::StatementReader;
use crate::error::Diagnostic;

/// One file of `mayaio check --json` (any kind of file).
#[derive(Debug, Clone, Serialize)]
pub struct CheckRecord {
    pub file: String,
    /// `Maya ASCII`, `Maya IFF image`, ... (the detected kind).
    pub kind: &'static str,
    pub valid: bool,
    /// Statements (Maya ASCII) or blocks (IFF).
    pub statements: u64,
    pub version: Option<String>,
    pub codeset: Option<String>,
    pub problems: Vec<Diagnostic>,
    /// Findings of `--rules` (absent without it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rules: Option<Vec<crate::jobs::rules::Finding>>,
}

/// A statement `mayaio grep --json` matched.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct GrepMatch {
    pub file: String,
    pub line: u64,
    pub offset: u64,
    pub command: String,
    /// The statement, decoded from the file's code page.
    pub text: String,
}

/// Statements of one command word and their bytes.
#[derive(Debug, Clone, Default, Serialize)]
pub struct CommandStats {
    pub statements: u64,
    pub bytes: u64,
}

/// `mayaio stats --json`.
#[derive(Debug, Clone, Serialize)]
pub struct Stats {
    pub file: String,
    pub version: Option<String>,
    pub name: Option<String>,
    pub last_modified: Option<String>,
    pub codeset: Option<String>,
    pub bytes: u64,
    pub lines: u64,
    pub statements: u64,
    pub commands: BTreeMap<String, CommandStats>,
    /// Statements outside the Maya ASCII grammar, by command word.
    pub foreign: BTreeMap<String, u64>,
    pub node_types: BTreeMap<String, u64>,
    pub references: u64,
    pub largest_statement: Option<Largest>,
}

/// The largest statement.
#[derive(Debug, Clone, Serialize)]
pub struct Largest {
    pub bytes: u64,
    pub line: u64,
    pub command: String,
}

/// The first positional argument of a statement, unquoted (strings read per character of
/// the file's code page).
fn first_arg(text: &[u8], cp: crate::ascii::CodePage) -> Option<Vec<u8>> {
    let p = crate::ascii::parse::parse_in(text, cp).ok()?;
    p.args.first().map(|a| a.bytes().into_owned())
}

impl Stats {
    /// Streams `reader` (named `file`) statement by statement: what `mayaio stats` says.
    pub fn read<R: Read>(reader: &mut StatementReader<R>, file: &str) -> crate::Result<Stats> {
        let mut stats = Stats {
            file: file.to_string(),
            version: None,
            name: None,
            last_modified: None,
            codeset: None,
            bytes: 0,
            lines: 1,
            statements: 0,
            commands: BTreeMap::new(),
            foreign: BTreeMap::new(),
            node_types: BTreeMap::new(),
            references: 0,
            largest_statement: None,
        };
        let mut header_seen = false;
        let mut cp = crate::ascii::CodePage::SingleByte;
        let mut end = 0u64;
        let mut last_line = 1u64;
        while let Some(s) = reader.next_statement()? {
            if !header_seen {
                let h = crate::ascii::Header::parse(s.leading);
                cp = crate::ascii::CodePage::of_encoding(h.encoding());
                stats.version = h.version;
                stats.name = h.name;
                stats.last_modified = h.last_modified;
                stats.codeset = h.codeset;
                header_seen = true;
            }
            let len = s.text.len() as u64;
            let word = match s.command {
                crate::ascii::Command::Other => {
                    String::from_utf8_lossy(crate::ascii::scan::command_word(s.text, 0))
                        .into_owned()
                }
                c => c.name().to_string(),
            };
            if s.command == crate::ascii::Command::Other {
                *stats.foreign.entry(word.clone()).or_default() += 1;
            }
            let entry = stats.commands.entry(word.clone()).or_default();
            entry.statements += 1;
            entry.bytes += len;
            match s.command {
                crate::ascii::Command::CreateNode => {
                    if let Some(t) = first_arg(s.text, cp) {
                        *stats
                            .node_types
                            .entry(String::from_utf8_lossy(&t).into_owned())
                            .or_default() += 1;
                    }
                }
                crate::ascii::Command::File if s.text.windows(4).any(|w| w == b" -r ") => {
                    stats.references += 1
                }
                _ => {}
            }
            if stats
                .largest_statement
                .as_ref()
                .is_none_or(|l| len > l.bytes)
            {
                stats.largest_statement = Some(Largest {
                    bytes: len,
                    line: s.line,
                    command: word,
                });
            }
            stats.statements += 1;
            end = s.offset + len;
            last_line = s.line + crate::ascii::scan::count_newlines(s.text) as u64;
        }
        let trailing = reader.trailing();
        stats.bytes = end + trailing.len() as u64;
        // Lines as `wc -l` counts them, plus an unterminated last line.
        let newlines = last_line - 1 + crate::ascii::scan::count_newlines(trailing) as u64;
        let unterminated = stats.bytes > 0 && !trailing.ends_with(b"\n");
        stats.lines = newlines + u64::from(unterminated);
        Ok(stats)
    }
}
