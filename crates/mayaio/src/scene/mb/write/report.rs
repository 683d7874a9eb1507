//! What a `.ma` -> `.mb` write did and did not carry: counts of what was written, and per
//! kind of thing left out, how many and the first few names (never dropped silently).

use std::collections::BTreeMap;

/// How many of the first names of a skipped kind are kept.
const NAMES_KEPT: usize = 5;

/// One kind of statement or value the `.mb` writer left out.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct Skipped {
    pub count: usize,
    /// The first few places (`node.plug`, statement line), in file order.
    pub first: Vec<String>,
    /// Why, as said for the first one.
    pub why: String,
}

/// The report of [`super::ma_to_mb`].
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct WriteReport {
    /// The Maya version written in `VERS` (from the `.ma` header).
    pub version: String,
    /// `FOR8` (Maya 2014 and later) or `FOR4`.
    pub width: &'static str,
    pub nodes: usize,
    pub selections: usize,
    pub values: usize,
    pub definitions: usize,
    pub connections: usize,
    pub relationships: usize,
    pub requires: usize,
    pub file_info: usize,
    /// What was not written, by kind.
    pub skipped: BTreeMap<String, Skipped>,
    /// Facts about the output a user should know that lose nothing (e.g. a version that
    /// Maya wrote as `FOR4` written as `FOR8`).
    pub notes: Vec<String>,
}

impl WriteReport {
    /// Records one `what` not written, at `place`.
    pub fn skip(&mut self, what: &str, place: impl Into<String>, why: impl Into<String>) {
        let s = self.skipped.entry(what.to_string()).or_default();
        s.count += 1;
        if s.first.len() < NAMES_KEPT {
            s.first.push(place.into());
        }
        if s.why.is_empty() {
            s.why = why.into();
        }
    }

    /// True when everything in the input was written.
    pub fn is_complete(&self) -> bool {
        self.skipped.is_empty()
    }

    /// How many things were left out, all kinds together.
    pub fn skipped_total(&self) -> usize {
        self.skipped.values().map(|s| s.count).sum()
    }

    /// One line per skipped kind: `N x kind (why): first, names`.
    pub fn lines(&self) -> Vec<String> {
        self.skipped
            .iter()
            .map(|(what, s)| {
                format!(
                    "{} x {what} not written ({}): {}{}",
                    s.count,
                    s.why,
                    s.first.join(", "),
                    if s.count > s.first.len() { ", ..." } else { "" }
                )
            })
            .collect()
    }
}
