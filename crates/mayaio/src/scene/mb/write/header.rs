//! The two `HEAD` groups of a written `.mb`, as Maya 2014-2018 writes them (every pair
//! and every 64-bit corpus `.mb`):
//!
//! - the first: `VERS` (the version, no NUL), `UVER` `MADE` (`undef`), `CHNG` (the last
//!   saved date, no NUL), `ICON` `INFO` `OBJN` (`undef`), `INCL` (the 6 bytes `undef(`:
//!   every corpus file has this byte after `undef`), `LUNI` `TUNI` `AUNI` (the
//!   `currentUnit` short names, no NUL), `TDUR` (`141120000`, the ticks a second of time
//!   values, since Maya 2016: the 2014/2015 saves have none), one `FINF` per `fileInfo`
//!   (key NUL value NUL), then one `PLUG` per `requires` of a plug-in (below);
//! - the closing one: `OBJN` (the number of created nodes as decimal text, no NUL),
//!   `INCL` (`undef(`), `BCSZ` (u32 68).
//!
//! `PLUG`: plug-in NUL, version NUL, the `-nodeType`/`-dataType` flags as MEL text with a
//! leading space (empty when there are none) NUL, then per `-nodeType` its name NUL and its
//! 4-byte type id (`mtoa`'s `aiOptions` `00 11 5c 00`).

use crate::iff::Tag;
use crate::units::Units;

use super::blocks::Blocks;
use super::report::WriteReport;
use crate::binary::TypeIds;

/// What the header is made of.
pub struct HeaderIn<'a> {
    pub version: &'a str,
    pub last_modified: Option<&'a str>,
    pub units: &'a Units,
    pub file_info: &'a [(Vec<u8>, Vec<u8>)],
    pub requires: &'a [Requires],
}

/// One `requires` of a plug-in.
#[derive(Debug, Clone)]
pub struct Requires {
    pub plugin: Vec<u8>,
    pub version: Vec<u8>,
    pub node_types: Vec<String>,
    pub data_types: Vec<String>,
    /// The line of the statement (for the report).
    pub line: u32,
}

/// `INCL` as every corpus `.mb` has it.
const INCL: &[u8] = b"undef(";

/// The Maya version as a number (`2018`, `2016 Extension 2` -> 2016); 0 when it has none.
pub fn year(version: &str) -> u32 {
    let digits: String = version.chars().take_while(|c| c.is_ascii_digit()).collect();
    digits.parse().unwrap_or(0)
}

/// Writes the first `HEAD` group.
pub fn write_head(b: &mut Blocks, h: &HeaderIn<'_>, types: &TypeIds, report: &mut WriteReport) {
    let t = |s: &[u8; 4]| Tag::new(s);
    b.open(false, t(b"HEAD"));
    b.chunk(t(b"VERS"), h.version.as_bytes());
    b.chunk(t(b"UVER"), b"undef");
    b.chunk(t(b"MADE"), b"undef");
    b.chunk(t(b"CHNG"), h.last_modified.unwrap_or("undef").as_bytes());
    b.chunk(t(b"ICON"), b"undef");
    b.chunk(t(b"INFO"), b"undef");
    b.chunk(t(b"OBJN"), b"undef");
    b.chunk(t(b"INCL"), INCL);
    b.chunk(t(b"LUNI"), h.units.linear.name().as_bytes());
    b.chunk(t(b"TUNI"), h.units.time.name().as_bytes());
    b.chunk(t(b"AUNI"), h.units.angular.name().as_bytes());
    if year(h.version) >= 2016 {
        b.chunk(t(b"TDUR"), b"141120000");
    }
    for (k, v) in h.file_info {
        let mut d = Vec::with_capacity(k.len() + v.len() + 2);
        d.extend_from_slice(k);
        d.push(0);
        d.extend_from_slice(v);
        d.push(0);
        b.chunk(t(b"FINF"), &d);
        report.file_info += 1;
    }
    for r in h.requires {
        let nul = |s: &str| s.contains('\0');
        if r.plugin.contains(&0)
            || r.version.contains(&0)
            || r.node_types.iter().any(|n| nul(n))
            || r.data_types.iter().any(|n| nul(n))
        {
            report.skip(
                "requires",
                format!("{} (line {})", String::from_utf8_lossy(&r.plugin), r.line),
                "a plug-in, version or type name with a NUL byte",
            );
            continue;
        }
        b.chunk(t(b"PLUG"), &plug(r, types, report));
        report.requires += 1;
    }
    b.close();
}

/// A `PLUG` chunk's data.
fn plug(r: &Requires, types: &TypeIds, report: &mut WriteReport) -> Vec<u8> {
    let mut d = Vec::new();
    d.extend_from_slice(&r.plugin);
    d.push(0);
    d.extend_from_slice(&r.version);
    d.push(0);
    for n in &r.node_types {
        d.extend_from_slice(format!(" -nodeType \"{n}\"").as_bytes());
    }
    for n in &r.data_types {
        d.extend_from_slice(format!(" -dataType \"{n}\"").as_bytes());
    }
    d.push(0);
    for n in &r.node_types {
        match types.id(n) {
            Some(id) => {
                d.extend_from_slice(n.as_bytes());
                d.push(0);
                d.extend_from_slice(&id.0);
            }
            None => report.skip(
                "requires -nodeType id",
                format!("{n} (line {})", r.line),
                "the node type's id is not in the type id table: the name is in the PLUG text, its id record is not written",
            ),
        }
    }
    if !r.data_types.is_empty() {
        report.skip(
            "requires -dataType id",
            format!("{} (line {})", r.data_types.join(" "), r.line),
            "the id records of -dataType are not confirmed on any corpus file: the names are in the PLUG text only",
        );
    }
    d
}

/// Writes the closing `HEAD` group (`created`: the number of created nodes).
pub fn write_tail(b: &mut Blocks, created: usize) {
    let t = |s: &[u8; 4]| Tag::new(s);
    b.open(false, t(b"HEAD"));
    b.chunk(t(b"OBJN"), created.to_string().as_bytes());
    b.chunk(t(b"INCL"), INCL);
    b.chunk(t(b"BCSZ"), &68u32.to_be_bytes());
    b.close();
}
