//! The rule pack: family signatures and sinks as data (`data/audit_rules.toml`, plus studio
//! files in the same format), compiled into one multi-pattern matcher.

use aho_corasick::{AhoCorasick, AhoCorasickBuilder, AhoCorasickKind, MatchKind};
use serde::Deserialize;

use crate::error::{Error, Result};

/// The rule pack shipped in the crate.
pub const BUILTIN: &str = include_str!("../../data/audit_rules.toml");

#[derive(Debug, Clone, Deserialize)]
pub struct Family {
    pub id: String,
    pub name: String,
    #[serde(default)]
    pub nodes: Vec<String>,
    #[serde(default)]
    pub strings: Vec<String>,
    #[serde(default)]
    pub attributes: Vec<String>,
    #[serde(default = "two")]
    pub min_strings: usize,
    /// File names the family leaves on a machine (for `--maya-env`).
    #[serde(default)]
    pub persistence: Vec<String>,
}

fn two() -> usize {
    2
}

#[derive(Debug, Clone, Deserialize)]
pub struct Sink {
    pub id: String,
    pub pattern: String,
    pub what: String,
    /// `dangerous` or `info`.
    pub level: String,
    #[serde(default)]
    pub strong: bool,
}

impl Sink {
    pub fn dangerous(&self) -> bool {
        self.level == "dangerous"
    }
}

#[derive(Debug, Clone, Default, Deserialize)]
struct Fragments {
    #[serde(default)]
    attributes: Vec<String>,
}

#[derive(Debug, Clone, Deserialize)]
struct PackFile {
    #[serde(default)]
    version: Option<String>,
    #[serde(default)]
    family: Vec<Family>,
    #[serde(default)]
    sink: Vec<Sink>,
    #[serde(default)]
    fragments: Fragments,
}

/// What one pattern of the matcher stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Pattern {
    /// `families[f].strings[s]`.
    FamilyString(usize, usize),
    /// `sinks[i]`.
    Sink(usize),
}

/// Compiled rules, shared: a clone (every audited file takes one) copies a pointer, not
/// the families, sinks and matcher. Reads go through to [`Rules`].
#[derive(Debug, Clone)]
pub struct RulePack(std::sync::Arc<Rules>);

impl std::ops::Deref for RulePack {
    type Target = Rules;

    fn deref(&self) -> &Rules {
        &self.0
    }
}

/// What a [`RulePack`] holds.
#[derive(Debug)]
pub struct Rules {
    /// Versions of the packs merged (built-in first).
    pub versions: Vec<String>,
    pub families: Vec<Family>,
    pub sinks: Vec<Sink>,
    pub fragment_attributes: Vec<String>,
    patterns: Vec<Pattern>,
    matcher: AhoCorasick,
    /// The longest pattern, for matching across chunk boundaries.
    pub longest: usize,
}

impl RulePack {
    /// The built-in pack.
    pub fn builtin() -> RulePack {
        // Compiled once per process (a batch worker audits thousands of files); a clone
        // shares it. The shipped pack is tested; a broken one is a build defect, reported
        // on use.
        static PACK: std::sync::OnceLock<RulePack> = std::sync::OnceLock::new();
        PACK.get_or_init(|| {
            RulePack::from_sources(&[("builtin", BUILTIN)]).unwrap_or_else(|_| RulePack::empty())
        })
        .clone()
    }

    fn empty() -> RulePack {
        RulePack::compile(Vec::new(), Vec::new(), Vec::new(), Vec::new())
    }

    /// The built-in pack plus studio rule files.
    pub fn with_files(files: &[std::path::PathBuf]) -> Result<RulePack> {
        if files.is_empty() {
            return Ok(RulePack::builtin());
        }
        let mut texts = vec![("builtin".to_string(), BUILTIN.to_string())];
        for f in files {
            let text =
                std::fs::read_to_string(f).map_err(|e| Error::io(f.display().to_string(), e))?;
            texts.push((f.display().to_string(), text));
        }
        let refs: Vec<(&str, &str)> = texts
            .iter()
            .map(|(a, b)| (a.as_str(), b.as_str()))
            .collect();
        RulePack::from_sources(&refs)
    }

    /// Packs from (name, TOML text), merged in order.
    pub fn from_sources(sources: &[(&str, &str)]) -> Result<RulePack> {
        let mut versions = Vec::new();
        let mut families: Vec<Family> = Vec::new();
        let mut sinks = Vec::new();
        let mut fragments = Vec::new();
        for (name, text) in sources {
            let pack: PackFile = toml::from_str(text)
                .map_err(|e| Error::Invalid(format!("rule file {name}: {e}")))?;
            versions.push(format!(
                "{name}:{}",
                pack.version.unwrap_or_else(|| "?".into())
            ));
            for f in pack.family {
                if f.strings.iter().any(String::is_empty) || f.id.is_empty() {
                    return Err(Error::Invalid(format!(
                        "rule file {name}: family '{}' has an empty id or string",
                        f.id
                    )));
                }
                families.push(f);
            }
            for s in pack.sink {
                if s.pattern.is_empty() {
                    return Err(Error::Invalid(format!(
                        "rule file {name}: sink '{}' has an empty pattern",
                        s.id
                    )));
                }
                sinks.push(s);
            }
            fragments.extend(pack.fragments.attributes);
        }
        Ok(RulePack::compile(versions, families, sinks, fragments))
    }

    fn compile(
        versions: Vec<String>,
        families: Vec<Family>,
        sinks: Vec<Sink>,
        fragment_attributes: Vec<String>,
    ) -> RulePack {
        let mut patterns = Vec::new();
        let mut texts: Vec<&str> = Vec::new();
        for (fi, f) in families.iter().enumerate() {
            for (si, s) in f.strings.iter().enumerate() {
                patterns.push(Pattern::FamilyString(fi, si));
                texts.push(s);
            }
        }
        for (i, s) in sinks.iter().enumerate() {
            patterns.push(Pattern::Sink(i));
            texts.push(&s.pattern);
        }
        let longest = texts.iter().map(|t| t.len()).max().unwrap_or(1);
        // A full DFA: one table step per byte in the overlapping search every string value
        // goes through (the automaton is built once per process; the pack is small).
        let matcher = AhoCorasickBuilder::new()
            .ascii_case_insensitive(true)
            .match_kind(MatchKind::Standard)
            .kind(Some(AhoCorasickKind::DFA))
            .build(&texts)
            .or_else(|_| AhoCorasick::new(Vec::<&str>::new()));
        let matcher = match matcher {
            Ok(m) => m,
            // Building an empty automaton cannot fail; keep a typed fallback anyway.
            Err(_) => return RulePack::empty(),
        };
        RulePack(std::sync::Arc::new(Rules {
            versions,
            families,
            sinks,
            fragment_attributes,
            patterns,
            matcher,
            longest,
        }))
    }
}

impl Rules {
    /// The patterns found in `text`, with the offset of each first hit.
    pub fn scan(&self, text: &[u8], hits: &mut Hits) {
        for m in self.matcher.find_overlapping_iter(text) {
            if let Some(&p) = self.patterns.get(m.pattern().as_usize()) {
                hits.add(p, m.start() as u64);
            }
        }
    }

    /// Whether a node name (last namespace / path segment) is one of `family`'s.
    pub fn node_matches(&self, family: &Family, node: &str) -> bool {
        let last = last_segment(node);
        family.nodes.iter().any(|pat| glob_match(pat, last))
    }

    /// Families whose attribute names include `attr`.
    pub fn attribute_families(&self, attr: &str) -> Vec<usize> {
        self.families
            .iter()
            .enumerate()
            .filter(|(_, f)| f.attributes.iter().any(|a| a.eq_ignore_ascii_case(attr)))
            .map(|(i, _)| i)
            .collect()
    }

    /// Whether `attr` holds a fragment of a split payload.
    pub fn is_fragment_attribute(&self, attr: &str) -> bool {
        self.fragment_attributes
            .iter()
            .any(|a| a.eq_ignore_ascii_case(attr))
    }
}

/// The last segment of a node name: after the last `|` and the last `:`.
pub fn last_segment(name: &str) -> &str {
    let after_path = name.rsplit('|').next().unwrap_or(name);
    after_path.rsplit(':').next().unwrap_or(after_path)
}

/// `*` anywhere in `pat` matches any run of characters; otherwise exact (ASCII case kept).
pub fn glob_match(pat: &str, text: &str) -> bool {
    match pat.split_once('*') {
        None => pat == text,
        Some((head, tail)) => {
            text.len() >= head.len()
                && text.starts_with(head)
                && glob_tail(tail, &text[head.len()..])
        }
    }
}

fn glob_tail(pat: &str, text: &str) -> bool {
    match pat.split_once('*') {
        None => text.ends_with(pat),
        Some((mid, rest)) => match text.find(mid) {
            Some(i) => glob_tail(rest, &text[i + mid.len()..]),
            None => false,
        },
    }
}

/// Patterns found, each with its first offset (in the text it was found in).
#[derive(Debug, Clone, Default)]
pub struct Hits {
    pub found: Vec<(Pattern, u64)>,
}

impl Hits {
    pub fn add(&mut self, p: Pattern, at: u64) {
        if !self.found.iter().any(|(q, _)| *q == p) {
            self.found.push((p, at));
        }
    }

    pub fn extend(&mut self, other: &Hits) {
        for &(p, at) in &other.found {
            self.add(p, at);
        }
    }

    pub fn is_empty(&self) -> bool {
        self.found.is_empty()
    }

    pub fn sinks(&self) -> impl Iterator<Item = usize> + '_ {
        self.found.iter().filter_map(|(p, _)| match p {
            Pattern::Sink(i) => Some(*i),
            _ => None,
        })
    }

    pub fn family_strings(&self) -> impl Iterator<Item = (usize, usize, u64)> + '_ {
        self.found.iter().filter_map(|(p, at)| match p {
            Pattern::FamilyString(f, s) => Some((*f, *s, *at)),
            _ => None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_pack_parses_and_matches() {
        let pack = RulePack::from_sources(&[("builtin", BUILTIN)]).unwrap();
        assert!(pack.families.len() >= 4);
        assert!(pack.sinks.len() >= 10);
        let mut hits = Hits::default();
        pack.scan(b"x = PETRI_DISH_PATH; exec(y)", &mut hits);
        assert!(hits.family_strings().count() >= 1);
        assert!(hits.sinks().count() >= 1);
        let v = &pack.families[0];
        assert!(pack.node_matches(v, "ns:other:vaccine_gene"));
        assert!(!pack.node_matches(v, "vaccine_gene2"));
        let m = pack
            .families
            .iter()
            .find(|f| f.id == "maya_secure_system")
            .unwrap();
        assert!(pack.node_matches(m, "codeChunk12"));
    }

    #[test]
    fn globs() {
        assert!(glob_match("a*c", "abbc"));
        assert!(glob_match("*", ""));
        assert!(!glob_match("a*c", "ab"));
        assert!(glob_match("a*b*c", "a1b2c"));
    }

    #[test]
    fn studio_rules_merge_and_bad_files_fail() {
        let studio = "version = \"s1\"\n[[family]]\nid = \"x\"\nname = \"X\"\nstrings = [\"zzmarker\"]\nmin_strings = 1\n";
        let pack = RulePack::from_sources(&[("builtin", BUILTIN), ("studio", studio)]).unwrap();
        assert!(pack.families.iter().any(|f| f.id == "x"));
        assert!(RulePack::from_sources(&[("bad", "[[family]]\nid = 3")]).is_err());
    }
}
