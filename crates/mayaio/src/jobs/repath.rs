//! Repath: the path values the dependency registry knows (and reference paths, their
//! preload records and reference edits) rewritten by the one path-mapping engine
//! ([`PathRules`]); every other byte stays as it was.
//!
//! - `.ma` / `.ma.gz`: the values found by the statement scan ([`super::deps::scan`]) are
//!   spliced into their statements through the document's edit layer (the argument is
//!   re-quoted in the file's code page; a reference edit's fragment is rebuilt around its
//!   string). "Review" values (path-like strings on attributes the registry does not know)
//!   are listed, never changed.
//! - `.mb`: registry attributes of registry node types, through the binary layer's
//!   byte-exact string edits ([`crate::binary::set`]), and the file references (`FREF` /
//!   `FRDI` records, [`crate::binary::refs`]: the path replaced, the record's other bytes
//!   kept), the paths inside their reference edits (`REFE`), and the entries of the
//!   header's `INCL` chunks that name a repathed reference.

use std::collections::BTreeMap;
use std::ops::Range;

use sha2::Digest;

use super::deps::registry::Registry;
use super::deps::report::PathPlace;
use super::deps::scan::{self, fragment_path, Origin};
use crate::ascii::{Document, ReadOptions};
use crate::scene::resolve::PathRules;
use crate::{Error, Result};

/// One replacement inside a statement: the argument's byte range and its new bytes.
type Splice = (Range<usize>, Vec<u8>);

/// One value changed.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Change {
    /// Node, attribute, kind, origin and line of the value (deps' fields).
    #[serde(flatten)]
    pub place: PathPlace,
    pub before: String,
    pub after: String,
}

/// A value listed for review, not changed.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct ReviewItem {
    pub node: String,
    pub node_type: Option<String>,
    pub plug: String,
    pub line: u32,
    pub value: String,
    /// What the rules would make of it (not applied).
    pub would_be: Option<String>,
}

/// What repath did (or would do) to one file.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct RepathReport {
    pub file: String,
    /// `ma` or `mb`.
    pub format: String,
    pub changes: Vec<Change>,
    /// Path values no rule applies to.
    pub unchanged: usize,
    pub review: Vec<ReviewItem>,
    pub sha256_before: String,
    pub sha256_after: String,
    /// `.mb`: entries of the header's `INCL` chunks (the file's reference list) rewritten
    /// with the references they name.
    pub include_entries: usize,
    /// Things not handled, said once each.
    pub warnings: Vec<String>,
}

/// Lower-case hex SHA-256 of bytes.
pub fn sha256_hex(bytes: &[u8]) -> String {
    crate::batch::hex(&sha2::Sha256::digest(bytes))
}

/// Rewrites the registry's path values of a `.ma` document in place.
pub fn repath_document(
    doc: &mut Document,
    rules: &PathRules,
    registry: &Registry,
    report: &mut RepathReport,
) -> Result<()> {
    let found = scan::scan(doc, registry);
    for (line, m) in &found.problems {
        report
            .warnings
            .push(format!("line {line}: not read ({m}), not repathed"));
    }
    let enc = doc.encoding();
    let cp = doc.code_page();
    // Statement -> (argument range, new bytes).
    let mut edits: BTreeMap<u32, Vec<Splice>> = BTreeMap::new();
    for f in &found.found {
        let mapped = rules.apply(&f.written);
        if f.origin == Origin::Review {
            report.review.push(ReviewItem {
                node: f.node.clone(),
                node_type: f.node_type.clone(),
                plug: f.plug.clone(),
                line: f.line,
                value: f.written.clone(),
                would_be: mapped,
            });
            continue;
        }
        let Some(after) = mapped.filter(|m| *m != f.written) else {
            report.unchanged += 1;
            continue;
        };
        let (encoded, _, unmappable) = enc.encode(&after);
        if unmappable {
            return Err(Error::Invalid(format!(
                "line {}: {after:?} cannot be written in the file's code page ({})",
                f.line,
                enc.name()
            )));
        }
        let Some(stmt) = doc.get(f.site.statement) else {
            continue;
        };
        let parsed = stmt.parse()?;
        let Some(arg) = parsed.args.get(f.site.arg) else {
            continue;
        };
        let new_text = if f.site.fragment {
            let fragment = arg.bytes();
            let Some((range, _)) = fragment_path(&fragment) else {
                continue;
            };
            let mut inner = fragment[..range.start].to_vec();
            inner.extend_from_slice(&crate::ascii::text::quote_in(&encoded, cp));
            inner.extend_from_slice(&fragment[range.end..]);
            crate::ascii::text::quote_in(&inner, cp)
        } else {
            crate::ascii::text::quote_in(&encoded, cp)
        };
        edits
            .entry(f.site.statement)
            .or_default()
            .push((arg.span.clone(), new_text));
        report.changes.push(Change {
            place: PathPlace::of(f),
            before: f.written.clone(),
            after,
        });
    }
    for (id, splices) in edits {
        crate::ascii::edit::splice(doc, id, splices)?;
    }
    Ok(())
}

/// Repaths a scene's bytes (`.ma` text, decompressed `.ma.gz`, or `.mb`); returns the new
/// bytes (equal to the input when nothing changed) and the report.
pub fn repath_bytes(
    data: crate::io::Data,
    name: &str,
    rules: &PathRules,
    registry: &Registry,
) -> Result<(Vec<u8>, RepathReport)> {
    let mut report = RepathReport {
        file: name.to_string(),
        ..RepathReport::default()
    };
    let (out, before, after) = if crate::binary::is_mb(&data) {
        report.format = "mb".into();
        let out = repath_mb(&data, rules, registry, &mut report)?;
        let (before, after) = hash_pair(&data, &out);
        (out, before, after)
    } else {
        report.format = "ma".into();
        let mut doc =
            Document::parse_with(data, &ReadOptions::default()).map_err(|e| e.with_source(name))?;
        repath_document(&mut doc, rules, registry, &mut report)?;
        let out = doc.to_bytes();
        let (before, after) = hash_pair(doc.source(), &out);
        (out, before, after)
    };
    report.sha256_before = before;
    report.sha256_after = after;
    Ok((out, report))
}

/// The SHA-256 of the input and of the output, the two hashed at once on two threads (the
/// hashes are most of a large scene's repath time); one hash when the bytes are equal.
fn hash_pair(input: &[u8], output: &[u8]) -> (String, String) {
    if input == output {
        let h = sha256_hex(input);
        return (h.clone(), h);
    }
    std::thread::scope(|s| {
        let before = s.spawn(|| sha256_hex(input));
        let after = sha256_hex(output);
        // A hashing thread cannot fail; were it to, hash here instead.
        let before = before.join().unwrap_or_else(|_| sha256_hex(input));
        (before, after)
    })
}

/// `.mb`: registry attributes through the binary layer's string edits.
fn repath_mb(
    data: &[u8],
    rules: &PathRules,
    registry: &Registry,
    report: &mut RepathReport,
) -> Result<Vec<u8>> {
    use crate::binary::value::{decode, ValueContext};
    use crate::value::{Text, Value};
    let mb = crate::binary::MbFile::parse(data)?;
    let types = crate::binary::TypeIds::builtin();
    let units = mb.units();
    let schema = crate::schema::Schema::builtin();
    let mut edits = crate::binary::Edits::new();
    // File references: the FREF / FRDI records, the path alone replaced in each.
    let (refs, problems) = crate::binary::refs::references(data)?;
    for p in problems {
        report.warnings.push(format!("{p}, not repathed"));
    }
    let (ref_edits, changed) = crate::binary::refs::repath(&refs, |r| {
        let before = std::str::from_utf8(r.path_bytes()).ok()?;
        rules.apply(before).map(String::into_bytes)
    })?;
    let mapped: std::collections::BTreeSet<usize> = changed.iter().map(|(i, _)| *i).collect();
    for (i, r) in refs.iter().enumerate() {
        if !mapped.contains(&i) {
            if std::str::from_utf8(r.path_bytes()).is_err() {
                report.warnings.push(format!(
                    "byte {}: a reference path that is not UTF-8: not repathed",
                    r.chunk
                ));
            }
            report.unchanged += 1;
        }
    }
    edits.list.extend(ref_edits.list);
    // The INCL chunks of the header and the closing group list the references' paths:
    // the entries of the changed ones follow them.
    let moved: Vec<(&[u8], &[u8])> = changed
        .iter()
        .map(|(i, after)| (refs[*i].path_bytes(), after.as_slice()))
        .collect();
    let incl = crate::binary::refs::include_edits(
        mb.header.chunks.iter().chain(&mb.trailer.chunks).copied(),
        &moved,
    );
    report.warnings.extend(incl.warnings);
    report.include_entries = incl.entries;
    edits.list.extend(incl.edits.list);
    for (i, after) in changed {
        let f = super::deps::mb_reference_found(&refs[i]);
        report.changes.push(Change {
            place: PathPlace {
                line: 0,
                ..PathPlace::of(&f)
            },
            before: f.written,
            after: String::from_utf8_lossy(&after).into_owned(),
        });
    }
    // Reference edits: the path inside each setAttr edit's value text.
    for re in crate::binary::refs::reference_edits(&mb) {
        if let Some(w) = super::deps::mb_ref_edits_stopped(&re) {
            report.warnings.push(format!("{w}: those are not repathed"));
        }
        let mut parts: Vec<(Range<usize>, Vec<u8>)> = Vec::new();
        for (e, node, attr, fragment) in re.set_attrs() {
            let Some(ep) = scan::edit_path(registry, attr, fragment) else {
                continue;
            };
            let Ok(before) = std::str::from_utf8(&ep.path) else {
                report.warnings.push(format!(
                    "byte {}: a reference edit path that is not UTF-8: not repathed",
                    re.chunk
                ));
                continue;
            };
            if before.is_empty() {
                continue;
            }
            let Some(after) = rules.apply(before).filter(|a| a != before) else {
                report.unchanged += 1;
                continue;
            };
            let mut value = fragment[..ep.range.start].to_vec();
            value.extend_from_slice(&crate::ascii::text::quote(after.as_bytes()));
            value.extend_from_slice(&fragment[ep.range.end..]);
            parts.push((e.strings[2].clone(), value));
            let f = ep.found(
                scan::Site::NONE,
                crate::binary::file::latin1(node),
                attr,
                before.to_string(),
                0,
                &crate::binary::file::latin1(re.node),
            );
            report.changes.push(Change {
                place: PathPlace::of(&f),
                before: f.written,
                after,
            });
        }
        if !parts.is_empty() {
            let parts: Vec<(Range<usize>, &[u8])> = parts
                .iter()
                .map(|(r, v)| (r.clone(), v.as_slice()))
                .collect();
            edits.push(re.replace_edit(&parts)?);
        }
    }
    for node in &mb.nodes {
        let type_name = mb.type_name(node, types);
        let entry = match type_name.and_then(|t| registry.get(t)) {
            Some(e) => e,
            None => match registry.by_type_id(&node.type_id.0) {
                Some(e) if type_name.is_none() => e,
                _ => continue,
            },
        };
        let type_name = type_name.unwrap_or(entry.node_type.as_str());
        let vctx = ValueContext::new(schema, Some(type_name), &units);
        for c in mb.chunks(node) {
            let plug = c.plug;
            let leaf = plug.rsplit(|&b| b == b'.').next().unwrap_or(plug);
            let leaf = leaf.split(|&b| b == b'[').next().unwrap_or(leaf);
            let Some(attr) = entry.attribute(leaf) else {
                continue;
            };
            let value = match decode(&c, &vctx) {
                Ok(Some(v)) => v,
                _ => continue,
            };
            let mut changes = Vec::new();
            let mut map = |t: &Text| -> Text {
                let before = t.text().into_owned();
                match rules.apply(&before).filter(|a| *a != before) {
                    Some(after) => {
                        let bytes = after.as_bytes().to_vec();
                        changes.push((before, after));
                        Text::new(bytes, t.encoding)
                    }
                    None => t.clone(),
                }
            };
            let new_value = match &value {
                Value::String(t) if !t.bytes.is_empty() => Value::String(map(t)),
                Value::StringArray(v) => Value::StringArray(v.iter().map(&mut map).collect()),
                _ => continue,
            };
            if changes.is_empty() {
                report.unchanged += 1;
                continue;
            }
            let plug_text = String::from_utf8_lossy(plug).into_owned();
            let (e, _) = crate::binary::set::set_value(&mb, node, &plug_text, &new_value, &vctx)?;
            edits.list.extend(e.list);
            for (before, after) in changes {
                report.changes.push(Change {
                    place: PathPlace {
                        node: node.name_text(),
                        node_type: Some(type_name.to_string()),
                        attr: attr.long.clone(),
                        plug: plug_text.clone(),
                        kind: entry.kind.clone(),
                        origin: Origin::Attribute,
                        line: 0,
                    },
                    before,
                    after,
                });
            }
        }
    }
    if edits.list.is_empty() {
        return Ok(data.to_vec());
    }
    let out = edits.apply(data)?;
    // The edited file must read back, with as many reference records.
    crate::binary::MbFile::parse(&out)?;
    if crate::binary::refs::references(&out)?.0.len() != refs.len() {
        return Err(Error::Invalid(
            "the repathed .mb does not read back with its reference records: nothing written"
                .into(),
        ));
    }
    Ok(out)
}

/// One line of `--log FILE` (JSON lines): a change with the file's hashes.
#[derive(Debug, Clone, serde::Serialize)]
pub struct LogLine<'a> {
    pub file: &'a str,
    pub output: &'a str,
    pub node: &'a str,
    pub attr: &'a str,
    pub plug: &'a str,
    pub line: u32,
    pub before: &'a str,
    pub after: &'a str,
    pub sha256_before: &'a str,
    pub sha256_after: &'a str,
}

impl RepathReport {
    /// The `--log` lines of this report (`output`: where the bytes went, or "" for a
    /// report only).
    pub fn log_lines<'a>(&'a self, output: &'a str) -> Vec<LogLine<'a>> {
        self.changes
            .iter()
            .map(|c| LogLine {
                file: &self.file,
                output,
                node: &c.place.node,
                attr: &c.place.attr,
                plug: &c.place.plug,
                line: c.place.line,
                before: &c.before,
                after: &c.after,
                sha256_before: &self.sha256_before,
                sha256_after: &self.sha256_after,
            })
            .collect()
    }
}
