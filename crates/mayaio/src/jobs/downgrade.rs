//! `mayaio downgrade FILE --to 2022`: a scene an older Maya opens without "Unknown Maya
//! file version" or errors over constructs it does not know.
//!
//! The header goes through the scene's header edits: `requires maya` and the
//! `//Maya ASCII <version> scene` line ([`Scene::set_maya_version`], which also sets
//! `fileInfo "version"`), `fileInfo "product"`, and `fileInfo "cutIdentifier"` from the
//! table's facts about the target version. Every construct the target does not know
//! comes from the table `data/downgrade.toml`, each with the version that introduced it
//! and the source of that fact: statements (`dataStructure`, `applyMetadata`), flags
//! (`rename -uid`), node types and attributes. A construct marked `remove` loses its
//! statements, each counted and located in the report; one marked `report` cannot be
//! downgraded and stays, reported. Nothing is dropped without a line in the report.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::ascii::{Command, StatementId};
use crate::scene::Scene;
use crate::{Error, Result};

/// Facts about one target version.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct VersionFacts {
    pub name: String,
    pub cut_identifier: Option<String>,
    pub source: String,
}

/// Something Maya knows only since a version.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct Construct {
    /// `statement`, `flag`, `node_type` or `attribute`.
    pub kind: String,
    #[serde(default)]
    pub command: Option<String>,
    #[serde(default)]
    pub flag: Option<String>,
    #[serde(default)]
    pub name: Option<String>,
    #[serde(default)]
    pub node_type: Option<String>,
    #[serde(default)]
    pub names: Vec<String>,
    pub since: String,
    /// `remove` or `report`.
    pub action: String,
    #[serde(default)]
    pub confidence: Option<String>,
    pub source: String,
    #[serde(default)]
    pub note: Option<String>,
}

impl Construct {
    /// How reports name it: `rename -uid`, `dataStructure`, `node type openPBRSurface`,
    /// `geometryShape.gtag`.
    pub fn label(&self) -> String {
        let s = |o: &Option<String>| o.clone().unwrap_or_default();
        match self.kind.as_str() {
            "flag" => format!("{} -{}", s(&self.command), s(&self.flag)),
            "statement" => s(&self.command),
            "node_type" => format!("node type {}", s(&self.name)),
            "attribute" => format!(
                "{}.{}",
                s(&self.node_type),
                self.names.first().cloned().unwrap_or_default()
            ),
            other => other.to_string(),
        }
    }
}

/// The table.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct Table {
    pub format: u32,
    #[serde(default)]
    pub version: Vec<VersionFacts>,
    #[serde(default)]
    pub construct: Vec<Construct>,
}

impl Table {
    /// Parses a table (the shipped one, or a studio's own in the same format).
    pub fn parse(text: &str, name: &str) -> Result<Table> {
        let t: Table = toml::from_str(text)
            .map_err(|e| Error::Invalid(format!("{name}: not a downgrade table: {e}")))?;
        if t.format != 1 {
            return Err(Error::Invalid(format!(
                "{name}: downgrade table format {} (this mayaio reads format 1)",
                t.format
            )));
        }
        for c in &t.construct {
            let ok = match c.kind.as_str() {
                "statement" => c.command.is_some(),
                "flag" => c.command.is_some() && c.flag.is_some(),
                "node_type" => c.name.is_some(),
                "attribute" => c.node_type.is_some() && !c.names.is_empty(),
                _ => false,
            };
            if !ok || !matches!(c.action.as_str(), "remove" | "report") {
                return Err(Error::Invalid(format!(
                    "{name}: construct '{}' (kind {}, action {}) is incomplete",
                    c.label(),
                    c.kind,
                    c.action
                )));
            }
        }
        Ok(t)
    }

    /// The shipped table.
    pub fn builtin() -> &'static Table {
        static TABLE: std::sync::OnceLock<Table> = std::sync::OnceLock::new();
        TABLE.get_or_init(|| {
            Table::parse(include_str!("../../data/downgrade.toml"), "downgrade.toml")
                // The shipped table is checked by a test; a broken one knows nothing.
                .unwrap_or(Table {
                    format: 1,
                    version: Vec::new(),
                    construct: Vec::new(),
                })
        })
    }
}

/// The year of a version as Maya writes it (`2025ff02` -> 2025, `2016R2` -> 2016,
/// `8.5` -> 8); None when it does not start with digits.
pub fn version_year(v: &str) -> Option<u32> {
    let digits: String = v.chars().take_while(|c| c.is_ascii_digit()).collect();
    digits.parse().ok()
}

/// One header edit.
#[derive(Debug, Clone, Serialize)]
pub struct HeaderChange {
    /// `requires maya`, `header line`, `fileInfo version`, `fileInfo product`,
    /// `fileInfo cutIdentifier`, `fileInfo osv`.
    pub what: String,
    pub old: Option<String>,
    pub new: Option<String>,
    /// `changed`, `kept` (with the reason in `note`).
    pub action: &'static str,
    pub note: Option<String>,
}

/// Statements of one construct found in the file.
#[derive(Debug, Clone, Serialize)]
pub struct Finding {
    pub construct: String,
    pub kind: String,
    pub since: String,
    /// `removed` or `kept` (cannot be downgraded).
    pub action: &'static str,
    pub count: usize,
    /// Lines of the statements (the first [`MAX_LINES`]).
    pub lines: Vec<u32>,
    pub lines_truncated: bool,
    /// Nodes involved (the first [`MAX_LINES`]).
    pub nodes: Vec<String>,
    pub source: String,
    pub confidence: Option<String>,
    pub note: Option<String>,
}

/// Lines and nodes listed per finding.
pub const MAX_LINES: usize = 50;

/// What a downgrade did and could not do.
#[derive(Debug, Clone, Serialize)]
pub struct DowngradeReport {
    pub file: String,
    pub from: Option<String>,
    pub to: String,
    /// Nothing to do: the file is already for `to` or older.
    pub already: bool,
    pub header: Vec<HeaderChange>,
    /// Constructs removed and constructs kept.
    pub findings: Vec<Finding>,
    /// Statements deleted in all.
    pub statements_removed: usize,
    /// True when something the target does not know stays in the file.
    pub incomplete: bool,
    /// A `.mb` whose downgrade has no chunk-level form (a construct to remove that only
    /// the `.ma` form can lose, a 64-bit file for a Maya before 2014): why its `.mb` bytes
    /// cannot be written (the `.ma` form can). Absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mb_refused: Option<String>,
}

impl DowngradeReport {
    /// Whether the downgraded scene of `file` may be written to `output`: a `.mb` whose
    /// downgrade has no chunk-level form ([`Self::mb_refused`]) is refused unless `output`
    /// names the `.ma` form (`.ma` / `.ma.gz`). The one check behind every face.
    pub fn check_output(&self, file: &str, output: &str) -> Result<()> {
        let lower = output.to_ascii_lowercase();
        match self.mb_refused.as_deref() {
            Some(why) if !(lower.ends_with(".ma") || lower.ends_with(".ma.gz")) => {
                Err(Error::Invalid(format!(
                    "{file}: {why}: the .mb is not written (write the .ma form: -o OUT.ma)"
                )))
            }
            _ => Ok(()),
        }
    }
}

/// Downgrades `scene` to Maya `target` with the shipped table.
pub fn downgrade(scene: &mut Scene, target: &str, file: &str) -> Result<DowngradeReport> {
    downgrade_with(scene, target, file, Table::builtin())
}

/// Downgrades `scene` to Maya `target` with `table`.
pub fn downgrade_with(
    scene: &mut Scene,
    target: &str,
    file: &str,
    table: &Table,
) -> Result<DowngradeReport> {
    let to_year = version_year(target).ok_or_else(|| {
        Error::Invalid(format!("'{target}' is not a Maya version (2022, 2024 ...)"))
    })?;
    let from = scene
        .requires()
        .iter()
        .find(|r| r.plugin == "maya")
        .map(|r| r.version.clone())
        .or_else(|| scene.version().map(str::to_string));
    let mut report = DowngradeReport {
        file: file.to_string(),
        from: from.clone(),
        to: target.to_string(),
        already: false,
        header: Vec::new(),
        findings: Vec::new(),
        statements_removed: 0,
        incomplete: false,
        mb_refused: None,
    };
    // Older than the target, or the target itself: nothing to do (the same year with
    // another suffix, 2022ff01 -> 2022, still rewrites the header).
    let from_year = from.as_deref().and_then(version_year);
    if from.as_deref() == Some(target) || from_year.is_some_and(|y| y < to_year) {
        report.already = true;
        return Ok(report);
    }

    // Constructs first (while the model still names everything as loaded).
    let unknown: Vec<&Construct> = table
        .construct
        .iter()
        .filter(|c| version_year(&c.since).is_some_and(|y| y > to_year))
        .collect();
    let mut doomed: Vec<StatementId> = Vec::new();
    // The .mb half: what the chunk edits will be, or why there are none.
    let binary = scene.mb_bytes().is_some();
    let mut mb_edit = crate::binary::header_edit::HeaderEdit::default();
    let mut mb_refused: Vec<String> = Vec::new();
    if binary && to_year < 2014 && scene.mb_bytes().is_some_and(|b| b.starts_with(b"FOR8")) {
        mb_refused.push(format!(
            "Maya before 2014 reads only 32-bit (FOR4) .mb files and this one is 64-bit (FOR8): Maya {target} cannot open it as a .mb"
        ));
    }
    for c in unknown {
        let (ids, nodes) = find(scene, c);
        if ids.is_empty() {
            continue;
        }
        let doc = scene.document();
        let lines: Vec<u32> = ids
            .iter()
            .take(MAX_LINES)
            .filter_map(|&id| doc.get(id).and_then(|s| s.line()))
            .collect();
        let remove = c.action == "remove";
        if remove {
            doomed.extend(&ids);
            if binary {
                if c.kind == "attribute" {
                    for n in &nodes {
                        mb_edit.delete_attributes.push((n.clone(), c.names.clone()));
                    }
                } else if c.kind == "flag"
                    && c.command.as_deref() == Some("rename")
                    && matches!(c.flag.as_deref(), Some("uid" | "uuid"))
                {
                    // `rename -uid`: the UUID bytes of each CREA chunk.
                    mb_edit.remove_uuids = true;
                } else {
                    mb_refused.push(format!(
                        "{} (Maya {}+) has no chunk-level form this writes in a .mb",
                        c.label(),
                        c.since
                    ));
                }
            }
        } else {
            report.incomplete = true;
        }
        report.findings.push(Finding {
            construct: c.label(),
            kind: c.kind.clone(),
            since: c.since.clone(),
            action: if remove { "removed" } else { "kept" },
            count: ids.len(),
            lines_truncated: ids.len() > MAX_LINES,
            lines,
            nodes: nodes.into_iter().take(MAX_LINES).collect(),
            source: c.source.clone(),
            confidence: c.confidence.clone(),
            note: c.note.clone(),
        });
    }
    doomed.sort_unstable();
    doomed.dedup();
    report.statements_removed = doomed.len();

    // The header, planned from the same facts the .ma edits use.
    let facts = table.version.iter().find(|v| v.name == target);
    let product = scene
        .file_info_value("product")
        .map(str::to_string)
        .filter(|p| *p != format!("Maya {target}"));
    let new_cut = scene
        .file_info_value("cutIdentifier")
        .and(facts.and_then(|f| f.cut_identifier.clone()));
    if binary {
        mb_edit.version = Some(target.to_string());
        if scene.file_info_value("version").is_some() {
            mb_edit
                .file_info
                .push(("version".into(), target.to_string()));
        }
        if product.is_some() {
            mb_edit
                .file_info
                .push(("product".into(), format!("Maya {target}")));
        }
        if let Some(c) = &new_cut {
            mb_edit.file_info.push(("cutIdentifier".into(), c.clone()));
        }
    }
    let ma_half = |scene: &mut Scene| -> Result<Vec<HeaderChange>> {
        for &id in &doomed {
            // Statements are deleted in the document; the model's records of them read
            // as gone (`Document::get` is None for deleted ids).
            scene.doc_mut().delete(id)?;
        }
        header_edits(scene, target, from.clone(), facts)
    };
    report.header = if !binary {
        ma_half(scene)?
    } else if mb_refused.is_empty() {
        scene.mb_header_mirrored(&mb_edit, ma_half)?
    } else {
        // The .ma form is downgraded; the .mb bytes are not, and cannot be written.
        let h = ma_half(scene)?;
        if let crate::scene::Layer::Binary(m) = scene.layer() {
            m.mark_diverged();
        }
        report.mb_refused = Some(mb_refused.join("; "));
        h
    };
    Ok(report)
}

/// The header edits of a downgrade to `target` (`from`: the version it was for).
fn header_edits(
    scene: &mut Scene,
    target: &str,
    from: Option<String>,
    facts: Option<&VersionFacts>,
) -> Result<Vec<HeaderChange>> {
    let mut header = Vec::new();
    let old_header = scene.version().map(str::to_string);
    let old_version = scene.file_info_value("version").map(str::to_string);
    scene.set_maya_version(target)?;
    header.push(HeaderChange {
        what: "requires maya".into(),
        old: from,
        new: Some(target.to_string()),
        action: "changed",
        note: None,
    });
    header.push(HeaderChange {
        what: "header line".into(),
        old: old_header,
        new: scene.version().map(str::to_string),
        action: "changed",
        note: None,
    });
    if old_version.is_some() {
        header.push(HeaderChange {
            what: "fileInfo version".into(),
            old: old_version,
            new: Some(target.to_string()),
            action: "changed",
            note: None,
        });
    }
    if let Some(product) = scene.file_info_value("product").map(str::to_string) {
        let new = format!("Maya {target}");
        if product != new {
            scene.set_file_info("product", &new)?;
            header.push(HeaderChange {
                what: "fileInfo product".into(),
                old: Some(product),
                new: Some(new),
                action: "changed",
                note: None,
            });
        }
    }
    if let Some(cut) = scene.file_info_value("cutIdentifier").map(str::to_string) {
        match facts.and_then(|f| f.cut_identifier.as_ref().map(|c| (c, &f.source))) {
            Some((new, source)) => {
                scene.set_file_info("cutIdentifier", new)?;
                header.push(HeaderChange {
                    what: "fileInfo cutIdentifier".into(),
                    old: Some(cut),
                    new: Some(new.clone()),
                    action: "changed",
                    note: Some(format!("a cut Maya {target} writes: {source}")),
                });
            }
            None => header.push(HeaderChange {
                what: "fileInfo cutIdentifier".into(),
                old: Some(cut.clone()),
                new: Some(cut),
                action: "kept",
                note: Some(format!(
                    "the table knows no cut identifier of Maya {target}; Maya does not check it"
                )),
            }),
        }
    }
    if let Some(osv) = scene.file_info_value("osv").map(str::to_string) {
        header.push(HeaderChange {
            what: "fileInfo osv".into(),
            old: Some(osv.clone()),
            new: Some(osv),
            action: "kept",
            note: Some("the operating system the file was saved on, not a Maya version".into()),
        });
    }
    Ok(header)
}

/// The statements of a construct in the scene, and the nodes involved.
fn find(scene: &Scene, c: &Construct) -> (Vec<StatementId>, Vec<String>) {
    let mut ids = Vec::new();
    let mut nodes = Vec::new();
    let command = c
        .command
        .as_deref()
        .map(|w| Command::from_word(w.as_bytes()));
    match c.kind.as_str() {
        "statement" | "flag" => {
            let Some(command) = command else {
                return (ids, nodes);
            };
            let word = c.command.as_deref().unwrap_or("");
            for s in scene.document().statements() {
                if s.command() != command
                    || (command == Command::Other && s.word() != word.as_bytes())
                {
                    continue;
                }
                if let Some(flag) = &c.flag {
                    let Ok(p) = s.parse() else { continue };
                    if !p.flags.iter().any(|f| f.is(flag)) {
                        continue;
                    }
                    if let Some(n) = s.node_name() {
                        nodes.push(String::from_utf8_lossy(&n).into_owned());
                    }
                }
                ids.push(s.id());
            }
        }
        "node_type" => {
            let name = c.name.as_deref().unwrap_or("");
            for n in scene.nodes() {
                if n.type_name() == Some(name) {
                    if let Some(s) = n.create_statement() {
                        ids.push(s.id());
                        nodes.push(n.path());
                    }
                }
            }
        }
        "attribute" => {
            let base = c.node_type.as_deref().unwrap_or("");
            let schema = scene.schema();
            for n in scene.nodes() {
                let Some(t) = n.type_name() else { continue };
                if t != base && !schema.is_a(t, base) {
                    continue;
                }
                let mut hit = false;
                for s in n.set_attr_statements() {
                    let Some(plug) = crate::scene::node::plug_of(&s) else {
                        continue;
                    };
                    let head: Vec<u8> = plug
                        .iter()
                        .copied()
                        .take_while(|&b| b != b'[' && b != b'.')
                        .collect();
                    if c.names.iter().any(|x| x.as_bytes() == head.as_slice()) {
                        ids.push(s.id());
                        hit = true;
                    }
                }
                if hit {
                    nodes.push(n.path());
                }
            }
        }
        _ => {}
    }
    (ids, nodes)
}

impl DowngradeReport {
    /// The report as text.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        if self.already {
            out.push_str(&format!(
                "{}: already Maya {} (target {}): nothing to do\n",
                self.file,
                self.from.as_deref().unwrap_or("?"),
                self.to
            ));
            return out;
        }
        for h in &self.header {
            out.push_str(&format!(
                "{} {}: {} -> {}{}\n",
                h.action,
                h.what,
                h.old.as_deref().unwrap_or("-"),
                h.new.as_deref().unwrap_or("-"),
                h.note
                    .as_deref()
                    .map(|n| format!(" ({n})"))
                    .unwrap_or_default()
            ));
        }
        let mut by_action: BTreeMap<&str, usize> = BTreeMap::new();
        for f in &self.findings {
            *by_action.entry(f.action).or_default() += f.count;
            let lines: Vec<String> = f.lines.iter().map(u32::to_string).collect();
            out.push_str(&format!(
                "{} {} (Maya {}+): {} statement(s), lines {}{}\n  source: {}\n",
                f.action,
                f.construct,
                f.since,
                f.count,
                lines.join(","),
                if f.lines_truncated { ",..." } else { "" },
                f.source
            ));
            if let Some(n) = &f.note {
                out.push_str(&format!("  note: {n}\n"));
            }
        }
        if self.incomplete {
            out.push_str("incomplete: constructs the target does not know stay in the file\n");
        }
        if let Some(why) = &self.mb_refused {
            out.push_str(&format!(
                "the .mb cannot be downgraded chunk by chunk: {why} (write the .ma form)\n"
            ));
        }
        out
    }
}
