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
use std::io::Write;
use std::ops::Range;

use sha2::Digest;

use super::deps::registry::Registry;
use super::deps::report::PathPlace;
use super::deps::scan::{self, fragment_path, Origin};
use crate::ascii::{CodePage, Document, ReadOptions, StatementId};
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
    /// SHA-256 of the input and of the output (lower-case hex); empty when
    /// [`repath_scene`] was told not to hash (nothing shows them).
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
    crate::io::hex(&sha2::Sha256::digest(bytes))
}

/// Rewrites the registry's path values of a `.ma` document in place.
pub fn repath_document(
    doc: &mut Document,
    rules: &PathRules,
    registry: &Registry,
    report: &mut RepathReport,
) -> Result<()> {
    let found = scan::scan(doc, registry);
    apply_found(doc, &found, rules, report)
}

/// The splices of what the scan found, applied to the document.
fn apply_found(
    doc: &mut Document,
    found: &scan::Scan,
    rules: &PathRules,
    report: &mut RepathReport,
) -> Result<()> {
    problems_found(found, report);
    // Statement -> (argument range, new bytes).
    let mut edits: BTreeMap<u32, Vec<Splice>> = BTreeMap::new();
    for f in &found.found {
        if let Some((id, splice)) = splice_of(doc, f, rules, report)? {
            edits.entry(id).or_default().push(splice);
        }
    }
    for (id, splices) in edits {
        crate::ascii::edit::splice(doc, id, splices)?;
    }
    Ok(())
}

/// The statements the scan could not read, as warnings.
fn problems_found(found: &scan::Scan, report: &mut RepathReport) {
    for (line, m) in &found.problems {
        report
            .warnings
            .push(format!("line {line}: not read ({m}), not repathed"));
    }
}

/// What one value the scan found becomes, said in the report (listed for review, left as
/// it was, or changed); for a change, its statement and the splice into the statement's
/// text.
fn splice_of(
    doc: &Document,
    f: &scan::Found,
    rules: &PathRules,
    report: &mut RepathReport,
) -> Result<Option<(StatementId, Splice)>> {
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
        return Ok(None);
    }
    let Some(after) = mapped.filter(|m| *m != f.written) else {
        report.unchanged += 1;
        return Ok(None);
    };
    let enc = doc.encoding();
    let cp = doc.code_page();
    let (encoded, _, unmappable) = enc.encode(&after);
    if unmappable {
        return Err(Error::Invalid(format!(
            "line {}: {after:?} cannot be written in the file's code page ({})",
            f.line,
            enc.name()
        )));
    }
    let Some(stmt) = doc.get(f.site.statement) else {
        return Ok(None);
    };
    let parsed = stmt.parse()?;
    let Some(arg) = parsed.args.get(f.site.arg) else {
        return Ok(None);
    };
    let new_text = if f.site.fragment {
        let fragment = arg.bytes();
        let Some((range, _)) = fragment_path(&fragment, cp) else {
            return Ok(None);
        };
        let mut inner = fragment[..range.start].to_vec();
        inner.extend_from_slice(&crate::ascii::text::quote_in(&encoded, cp));
        inner.extend_from_slice(&fragment[range.end..]);
        crate::ascii::text::quote_in(&inner, cp)
    } else {
        crate::ascii::text::quote_in(&encoded, cp)
    };
    report.changes.push(Change {
        place: PathPlace::of(f),
        before: f.written.clone(),
        after,
    });
    Ok(Some((f.site.statement, (arg.span.clone(), new_text))))
}

/// Repaths a scene into `out` and commits it; with `only_if_changed` (`--in-place`), only
/// when a value changed (the output is dropped otherwise). A `.ma` is written by a second
/// thread while its statements are scanned ([`crate::io::Output::write_spliced`]: each
/// statement once the scan has passed it), so that the write, its hashes when asked for,
/// and most of its flush to disk overlap the scan; a `.mb` is edited, then written. Same
/// bytes and report as [`repath_scene`] with [`Repathed::commit`].
pub fn repath_into(
    data: crate::io::Data,
    name: &str,
    rules: &PathRules,
    registry: &Registry,
    hashes: bool,
    out: crate::io::Output,
    only_if_changed: bool,
) -> Result<RepathReport> {
    if crate::binary::is_mb(&data) {
        let (scene, mut report) = repath_scene(data, name, rules, registry, hashes)?;
        if only_if_changed && report.changes.is_empty() {
            scene
                .finish(None, &mut report)
                .map_err(|e| Error::io(name, e))?;
        } else {
            scene.commit(out, &mut report)?;
        }
        return Ok(report);
    }
    let mut report = RepathReport {
        file: name.to_string(),
        format: "ma".into(),
        ..RepathReport::default()
    };
    let doc =
        Document::parse_with(data, &ReadOptions::default()).map_err(|e| e.with_source(name))?;
    let source = doc.source();
    let options = crate::io::SpliceOptions {
        hashes,
        only_if_changed,
    };
    let (found, pending) = out.write_spliced(source, options, |splicer| {
        let mut failed = None;
        let mut done = 0;
        let found = scan::scan_each(&doc, registry, &Default::default(), &mut |scan, next| {
            for f in scan.found.get(done..).unwrap_or_default() {
                let at = splice_of(&doc, f, rules, &mut report).and_then(|s| match s {
                    Some((id, (range, bytes))) => {
                        let start = doc
                            .get(id)
                            .and_then(|s| s.original_span())
                            .map_or(0, |r| r.start as usize);
                        splicer.replace(start + range.start..start + range.end, bytes)
                    }
                    None => Ok(()),
                });
                if let Err(e) = at {
                    failed = Some(e);
                    return false;
                }
            }
            done = scan.found.len();
            if let Some(span) = next.and_then(|s| s.original_span()) {
                splicer.copy_to(span.start as usize);
            }
            true
        });
        failed.map_or(Ok(found), Err)
    })?;
    // The input is no longer read: unmapped before the commit, so that `--in-place`
    // frees the replaced input beside the commit's directory flush, not after it.
    drop(doc);
    let done = pending.commit()?;
    problems_found(&found, &mut report);
    if let (true, Some(before)) = (hashes, done.source_sha256) {
        // Nothing written: the output would be the input.
        report.sha256_after = done.output_sha256.unwrap_or_else(|| before.clone());
        report.sha256_before = before;
    }
    Ok(report)
}

/// Repaths a scene's bytes (`.ma` text, decompressed `.ma.gz`, or `.mb`); returns the new
/// bytes (equal to the input when nothing changed) and the report, with both hashes.
pub fn repath_bytes(
    data: crate::io::Data,
    name: &str,
    rules: &PathRules,
    registry: &Registry,
) -> Result<(Vec<u8>, RepathReport)> {
    let (scene, mut report) = repath_scene(data, name, rules, registry, true)?;
    let mut out = Vec::with_capacity(scene.input().len() + 4096);
    scene
        .finish(Some(&mut out), &mut report)
        .map_err(|e| Error::io(name, e))?;
    Ok((out, report))
}

/// A repathed scene, not yet written: [`Repathed::finish`] streams its bytes to a writer
/// (a `.ma` document is written from its statements, never copied whole first).
pub struct Repathed {
    scene: Scene,
    /// True when no value changed: the output is the input.
    unchanged: bool,
    /// The report's hashes were asked for.
    hashes: bool,
}

enum Scene {
    Ma(Box<Document>),
    Mb {
        input: crate::io::Data,
        /// None when nothing changed.
        edited: Option<Vec<u8>>,
    },
}

/// Repaths a scene (`.ma` text, decompressed `.ma.gz`, or `.mb`) without writing it.
///
/// With `hashes`, the report's `sha256_before` is the input's (hashed on a second thread
/// while the values are scanned) and [`Repathed::finish`] sets `sha256_after`, hashing the
/// bytes as they are written. Without, both stay empty: the hashes of a large scene are
/// a good part of its repath time, and only the JSON report and the `--log` show them.
pub fn repath_scene(
    data: crate::io::Data,
    name: &str,
    rules: &PathRules,
    registry: &Registry,
    hashes: bool,
) -> Result<(Repathed, RepathReport)> {
    let mut report = RepathReport {
        file: name.to_string(),
        ..RepathReport::default()
    };
    let scene = if crate::binary::is_mb(&data) {
        report.format = "mb".into();
        let (edited, before) = beside_input_hash(&data, hashes, || {
            repath_mb(&data, rules, registry, &mut report)
        });
        report.sha256_before = before;
        Scene::Mb {
            edited: edited?,
            input: data,
        }
    } else {
        report.format = "ma".into();
        let mut doc =
            Document::parse_with(data, &ReadOptions::default()).map_err(|e| e.with_source(name))?;
        let (found, before) =
            beside_input_hash(doc.source(), hashes, || scan::scan(&doc, registry));
        report.sha256_before = before;
        apply_found(&mut doc, &found, rules, &mut report)?;
        Scene::Ma(Box::new(doc))
    };
    let unchanged = match &scene {
        Scene::Ma(_) => report.changes.is_empty(),
        Scene::Mb { edited, .. } => edited.is_none(),
    };
    Ok((
        Repathed {
            scene,
            unchanged,
            hashes,
        },
        report,
    ))
}

/// Runs `work` while a second thread hashes `input` (when asked; "" otherwise).
fn beside_input_hash<T>(input: &[u8], hashes: bool, work: impl FnOnce() -> T) -> (T, String) {
    if !hashes {
        return (work(), String::new());
    }
    std::thread::scope(|s| {
        let hash = s.spawn(|| sha256_hex(input));
        let out = work();
        // A hashing thread cannot fail; were it to, hash here instead.
        let hash = hash.join().unwrap_or_else(|_| sha256_hex(input));
        (out, hash)
    })
}

impl Repathed {
    /// The input's bytes.
    pub fn input(&self) -> &[u8] {
        match &self.scene {
            Scene::Ma(doc) => doc.source(),
            Scene::Mb { input, .. } => input,
        }
    }

    /// Writes the new bytes to `w`.
    pub fn write_to(&self, w: &mut dyn Write) -> std::io::Result<()> {
        match &self.scene {
            Scene::Ma(doc) => doc.write_to(&mut &mut *w),
            Scene::Mb {
                edited: Some(bytes),
                ..
            } => w.write_all(bytes),
            Scene::Mb { input, .. } => w.write_all(input),
        }
    }

    /// Writes the new bytes to `out` (None: nowhere) and, when the hashes were asked
    /// for, sets the report's `sha256_after` from the bytes as they go (the input's hash
    /// when nothing changed: the same bytes). Fails when a mapped input shrank meanwhile
    /// (the bytes written were not the file's): the caller then does not commit them.
    pub fn finish(
        &self,
        out: Option<&mut dyn Write>,
        report: &mut RepathReport,
    ) -> std::io::Result<()> {
        if !self.hashes || self.unchanged {
            if self.hashes {
                report.sha256_after = report.sha256_before.clone();
            }
            if let Some(w) = out {
                self.write_to(w)?;
            }
        } else {
            let mut sink = std::io::sink();
            report.sha256_after = self.write_hashed(out.unwrap_or(&mut sink))?;
        }
        self.check_input()
    }

    /// Writes the new bytes to `out` and commits it (the atomic, durable replace of
    /// [`crate::io::Output::commit`]). When the hashes were asked for, the output's is
    /// computed on a second thread while the commit waits for the disk; nothing is
    /// committed when a mapped input shrank meanwhile.
    pub fn commit(&self, mut out: crate::io::Output, report: &mut RepathReport) -> Result<()> {
        let name = out.name().to_string();
        let io_err = |e: std::io::Error| Error::io(&name, e);
        self.write_to(&mut out)
            .and_then(|()| self.check_input())
            .map_err(io_err)?;
        if !self.hashes || self.unchanged {
            if self.hashes {
                report.sha256_after = report.sha256_before.clone();
            }
            return out.commit();
        }
        let hash_output = || self.write_hashed(&mut std::io::sink());
        std::thread::scope(|s| {
            let hash = s.spawn(hash_output);
            let committed = out.commit();
            // A hashing thread cannot fail; were it to, hash here instead.
            let hash = hash.join().unwrap_or_else(|_| hash_output());
            committed?;
            report.sha256_after = hash.map_err(io_err)?;
            Ok(())
        })
    }

    /// Writes the new bytes to `out` through a hasher: their SHA-256.
    fn write_hashed(&self, out: &mut dyn Write) -> std::io::Result<String> {
        let mut hashing = HashingWriter {
            inner: out,
            hasher: sha2::Sha256::new(),
        };
        {
            // The document writes statement by statement: the hasher and the output get
            // them in large blocks.
            let mut buffered = std::io::BufWriter::with_capacity(1 << 20, &mut hashing);
            self.write_to(&mut buffered)?;
            buffered.flush()?;
        }
        Ok(crate::io::hex(&hashing.hasher.finalize()))
    }

    /// Fails when the input was a memory map and its file shrank while it was read (the
    /// bytes read since are zeros, not the file's).
    fn check_input(&self) -> std::io::Result<()> {
        if crate::io::mmap::is_damaged(self.input()) {
            return Err(std::io::Error::other(
                "the file changed (it shrank) while it was being read",
            ));
        }
        Ok(())
    }
}

/// Hashes what it passes on.
struct HashingWriter<'a> {
    inner: &'a mut dyn Write,
    hasher: sha2::Sha256,
}

impl Write for HashingWriter<'_> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hasher.update(buf.get(..n).unwrap_or(buf));
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// `.mb`: registry attributes through the binary layer's string edits; the new bytes, or
/// None when nothing changed.
fn repath_mb(
    data: &[u8],
    rules: &PathRules,
    registry: &Registry,
    report: &mut RepathReport,
) -> Result<Option<Vec<u8>>> {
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
            // .mb strings are UTF-8 (no 0x5C trail bytes).
            let Some(ep) = scan::edit_path(registry, attr, fragment, CodePage::SingleByte) else {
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
        return Ok(None);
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
    Ok(Some(out))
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
