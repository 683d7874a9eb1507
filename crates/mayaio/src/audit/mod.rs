//! Scene security audit: every execution surface of a scene (script nodes and their
//! triggers, expressions, render callbacks, statements outside the save grammar, requires,
//! references, payload stores), classified by what its code can do, and the known worm
//! families found from their markers (a versioned rule pack shipped as data, plus studio
//! rule files). Nothing is ever run. `.ma` files are streamed (bounded memory at any
//! size); `.mb` files are read through the scene layer; `.mel` / `.py` files (userSetup
//! included) are matched directly; references are followed with untrusted path rules.
//!
//! [`clean`] removes what the audit found.

pub mod classify;
pub mod clean;
pub mod decode;
pub mod env;
mod ma;
mod mb;
pub mod report;
pub mod rules;
pub mod sarif;
pub mod surfaces;
pub mod verdict;

use std::io::Read;
use std::path::{Path, PathBuf};

pub use report::{FileReport, Finding, Level, ReferenceRecord, Verdict};
pub use rules::RulePack;

use crate::scene::resolve::{self, SearchOptions};
use surfaces::{Collected, Kind, Surface, CAPTURE};

/// Plain `.ma` files up to this size are scanned mapped; larger ones are streamed.
pub const MAP_MAX: u64 = 256 << 20;

/// How far references are followed.
const MAX_DEPTH: usize = 32;

/// Audit options.
#[derive(Debug, Clone)]
pub struct Options {
    pub rules: RulePack,
    /// Follow references (on by default) with `search`.
    pub follow_references: bool,
    /// Path rules for references: [`SearchOptions::untrusted`] by default.
    pub search: SearchOptions,
    pub opener: crate::io::Opener,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            rules: RulePack::builtin(),
            follow_references: true,
            search: SearchOptions::default().untrusted(),
            opener: crate::io::Opener::new(),
        }
    }
}

/// What kind of input, from content first and the name second.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Ma,
    Mb,
    Mel,
    Py,
}

impl Format {
    pub fn name(self) -> &'static str {
        match self {
            Format::Ma => "ma",
            Format::Mb => "mb",
            Format::Mel => "mel",
            Format::Py => "py",
        }
    }

    /// From the first bytes and the name; `None` when neither says.
    pub fn detect(name: &str, head: &[u8]) -> Option<Format> {
        if head.starts_with(b"//Maya ASCII") {
            return Some(Format::Ma);
        }
        if crate::binary::is_mb(head) {
            return Some(Format::Mb);
        }
        let lower = name.to_ascii_lowercase();
        let lower = lower.strip_suffix(".gz").unwrap_or(&lower);
        if lower.ends_with(".ma") {
            Some(Format::Ma)
        } else if lower.ends_with(".mb") {
            Some(Format::Mb)
        } else if lower.ends_with(".mel") {
            Some(Format::Mel)
        } else if lower.ends_with(".py") || lower.ends_with(".pyw") {
            Some(Format::Py)
        } else {
            None
        }
    }
}

/// Whether a file name is a Maya startup script (`userSetup.mel` / `.py`).
pub fn is_startup_script(name: &str) -> bool {
    let file = Path::new(name)
        .file_name()
        .map(|f| f.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    file == "usersetup.mel" || file == "usersetup.py"
}

/// Audits a file (references followed as `options` say).
pub fn audit_path(name: &str, options: &Options) -> crate::Result<FileReport> {
    audit_path_in(name, options, &mut Vec::new())
}

fn audit_path_in(
    name: &str,
    options: &Options,
    ancestry: &mut Vec<PathBuf>,
) -> crate::Result<FileReport> {
    let path = Path::new(name);
    let mut head = [0u8; 64];
    // A file the opener already holds whole (a batch's sniff read it): its size and first
    // bytes are known without a stat and a second open.
    let (len, got) = match options.opener.served_file(name) {
        Some(bytes) => {
            let got = bytes.len().min(head.len());
            head[..got].copy_from_slice(&bytes[..got]);
            (bytes.len() as u64, got)
        }
        None => {
            let meta = std::fs::metadata(path).map_err(|e| crate::Error::io(name, e))?;
            if meta.is_dir() {
                return Err(crate::Error::Invalid(format!(
                    "{name} is a folder (audit its files, or use `mayaio batch audit`)"
                )));
            }
            let mut f = std::fs::File::open(path).map_err(|e| crate::Error::io(name, e))?;
            let got = read_up_to(&mut f, &mut head).map_err(|e| crate::Error::io(name, e))?;
            (meta.len(), got)
        }
    };
    let mut head = &head[..got];
    let gz;
    let compressed = head.starts_with(&[0x1f, 0x8b]);
    if compressed {
        // A compressed scene: detect on what it holds.
        let mut r = options.opener.reader(name)?;
        let mut h = [0u8; 64];
        let n = read_up_to(&mut r, &mut h).map_err(|e| crate::Error::io(name, e))?;
        gz = h;
        head = &gz[..n];
    }
    let format = Format::detect(name, head).ok_or_else(|| {
        crate::Error::Invalid(format!(
            "{name}: not a Maya scene (.ma / .mb) or a .mel / .py script"
        ))
    })?;
    let collected = match format {
        // A plain scene up to MAP_MAX is scanned in place (mapped: no copy); larger or
        // compressed ones are streamed through the scanner's window (bounded memory).
        Format::Ma if !compressed && len <= MAP_MAX => {
            let data = options.opener.read(name)?;
            let c = ma::scan_slice(&data, &options.rules)?;
            data.check()?;
            c
        }
        Format::Ma => ma::scan(options.opener.reader(name)?, &options.rules)?,
        Format::Mb => {
            let data = options.opener.read(name)?;
            let c = mb::scan(&data, &options.rules)?;
            data.check()?;
            c
        }
        Format::Mel | Format::Py => {
            let r = options.opener.reader(name)?;
            script_file(r, format, is_startup_script(name), &options.rules)?
        }
    };
    let mut report = finish(name, format, len, collected, &options.rules);
    if options.follow_references {
        let me = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        ancestry.push(me.clone());
        follow(&mut report, &me, options, ancestry);
        ancestry.pop();
    }
    if report.verdict >= Verdict::Suspicious {
        report.sha256 = Some(sha256_file(path)?);
    }
    Ok(report)
}

fn read_up_to(r: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(n)
}

/// Audits bytes (a `.ma`, a `.mb`, or script text named by `name`'s extension).
/// References are listed, not followed (bytes have no folder).
pub fn audit_bytes(data: &[u8], name: &str, options: &Options) -> crate::Result<FileReport> {
    audit_bytes_read(data, name, options, None)
}

/// [`audit_bytes`], with the scene a `.mb`'s bytes were already read into (not read again).
pub(crate) fn audit_bytes_read(
    data: &[u8],
    name: &str,
    options: &Options,
    scene: Option<&crate::scene::Scene>,
) -> crate::Result<FileReport> {
    let format = Format::detect(name, data).unwrap_or(Format::Ma);
    let collected = match (format, scene) {
        (Format::Ma, _) => ma::scan_slice(data, &options.rules)?,
        (Format::Mb, Some(s)) => mb::scan_scene(data, s, &options.rules)?,
        (Format::Mb, None) => mb::scan(data, &options.rules)?,
        (Format::Mel | Format::Py, _) => {
            script_file(data, format, is_startup_script(name), &options.rules)?
        }
    };
    let mut report = finish(name, format, data.len() as u64, collected, &options.rules);
    for r in &mut report.references {
        r.status = "not-followed".into();
    }
    if report.verdict >= Verdict::Suspicious {
        report.sha256 = Some(sha256_hex(data));
    }
    Ok(report)
}

/// Audits a scene in memory (its current, possibly edited, statements).
pub fn audit_scene(scene: &crate::scene::Scene, options: &Options) -> crate::Result<FileReport> {
    // The statement form: a binary scene's own bytes are .mb, its document the .ma form.
    let bytes = scene.document().to_bytes();
    let name = scene
        .path()
        .map_or_else(|| "<scene>".to_string(), |p| p.display().to_string());
    let collected = ma::scan_slice(&bytes, &options.rules)?;
    let mut report = finish(
        &name,
        Format::Ma,
        bytes.len() as u64,
        collected,
        &options.rules,
    );
    if options.follow_references {
        if let Some(p) = scene.path() {
            follow_from(&mut report, p, options);
        }
    }
    Ok(report)
}

/// Audits the content of the file at `path`, read already (a file name that is not
/// UTF-8, read by the Python binding): [`audit_bytes`], then references followed relative
/// to `path` as `options` say, as [`audit_path`] follows them.
pub fn audit_bytes_at(data: &[u8], path: &Path, options: &Options) -> crate::Result<FileReport> {
    let mut report = audit_bytes(data, &path.display().to_string(), options)?;
    if options.follow_references {
        let me = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        follow_from(&mut report, &me, options);
    }
    Ok(report)
}

/// Follows the references of a top-level file (its own path the only ancestor).
fn follow_from(report: &mut FileReport, me: &Path, options: &Options) {
    let mut ancestry = vec![me.to_path_buf()];
    follow(report, me, options, &mut ancestry);
}

/// A `.mel` / `.py` file as one surface.
fn script_file(
    mut r: impl Read,
    format: Format,
    startup: bool,
    pack: &RulePack,
) -> crate::Result<Collected> {
    let mut s = Surface::new(Kind::ScriptFile, 0);
    s.line = Some(1);
    s.column = Some(1);
    s.script_type = Some(i64::from(startup));
    s.source_type = Some(i64::from(format == Format::Py));
    // Keep the first CAPTURE bytes; match all of it.
    let mut buf = vec![0u8; 1 << 20];
    let mut tail: Vec<u8> = Vec::new();
    loop {
        let n = match r.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(crate::Error::io("<script>", e)),
        };
        let chunk = &buf[..n];
        if s.code.len() < CAPTURE {
            let room = CAPTURE - s.code.len();
            s.code.extend_from_slice(&chunk[..n.min(room)]);
        }
        let mut window = std::mem::take(&mut tail);
        window.extend_from_slice(chunk);
        pack.scan(&window, &mut s.hits);
        let keep = pack.longest.saturating_sub(1).min(window.len());
        tail = window[window.len() - keep..].to_vec();
        s.len += n as u64;
    }
    s.truncated = s.len > CAPTURE as u64;
    Ok(Collected {
        surfaces: vec![s],
        ..Collected::default()
    })
}

fn finish(name: &str, format: Format, bytes: u64, c: Collected, pack: &RulePack) -> FileReport {
    let (mut findings, verdict, families) = verdict::decide(&c, pack);
    for f in &mut findings {
        if f.surface == "script-file" {
            f.message = format!("{}: {}", f.message, name);
        }
    }
    let references = c
        .surfaces
        .iter()
        .filter(|s| s.kind == Kind::Reference)
        .map(|s| ReferenceRecord {
            path: s.attribute.clone().unwrap_or_default(),
            resolved: None,
            status: "not-followed".into(),
            line: s.line,
            message: None,
            via: None,
        })
        .collect();
    FileReport {
        file: name.to_string(),
        format: format.name().to_string(),
        verdict,
        families,
        findings,
        references,
        problems: c.problems,
        bytes,
        sha256: None,
        rules: pack.versions.clone(),
    }
}

/// Follows the references of `report` (a file at `me`), recording each in place.
fn follow(report: &mut FileReport, me: &Path, options: &Options, ancestry: &mut Vec<PathBuf>) {
    let mut seen: Vec<PathBuf> = Vec::new();
    for r in &mut report.references {
        let res = resolve::resolve(&r.path, Some(me), &options.search);
        let Some((found, _rule)) = res.found else {
            if res.refused.is_empty() {
                r.status = "missing".into();
                r.message = Some(format!("not found (tried {})", res.tried.join("; ")));
            } else {
                r.status = "refused".into();
                r.message = Some(format!(
                    "outside the allowed folders: {}",
                    res.refused.join("; ")
                ));
            }
            continue;
        };
        let canon = std::fs::canonicalize(&found).unwrap_or(found.clone());
        r.resolved = Some(canon.display().to_string());
        if ancestry.contains(&canon) {
            r.status = "cycle".into();
            r.message = Some("the file references itself through this path".into());
            continue;
        }
        if seen.contains(&canon) {
            r.status = "duplicate".into();
            continue;
        }
        seen.push(canon.clone());
        if ancestry.len() >= MAX_DEPTH {
            r.status = "too-deep".into();
            r.message = Some(format!("more than {MAX_DEPTH} levels of references"));
            continue;
        }
        match audit_path_in(&canon.display().to_string(), options, ancestry) {
            Ok(child) => {
                r.status = "audited".into();
                r.via = Some(Box::new(child));
            }
            Err(e) => {
                r.status = "error".into();
                r.message = Some(e.to_string());
            }
        }
    }
    for r in &report.references {
        if let Some(child) = &r.via {
            report.verdict = report.verdict.max(child.verdict);
            for f in &child.families {
                if !report.families.contains(f) {
                    report.families.push(f.clone());
                }
            }
        }
    }
}

pub fn sha256_hex(data: &[u8]) -> String {
    use sha2::Digest;
    let d = sha2::Sha256::digest(data);
    d.iter().map(|b| format!("{b:02x}")).collect()
}

/// SHA-256 of a file, streamed.
pub fn sha256_file(path: &Path) -> crate::Result<String> {
    use sha2::Digest;
    let name = path.display().to_string();
    let mut f = std::fs::File::open(path).map_err(|e| crate::Error::io(&name, e))?;
    let mut h = sha2::Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        match f.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => h.update(&buf[..n]),
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(crate::Error::io(&name, e)),
        }
    }
    Ok(h.finalize().iter().map(|b| format!("{b:02x}")).collect())
}
