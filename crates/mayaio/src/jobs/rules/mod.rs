//! Studio validation rules (`mayaio check --rules rules.toml`): the gate studios put in
//! CI and on publish. A rule file lists rules, each with an `id`, a `kind`, a
//! `severity` and its parameters; checking a scene gives one [`Finding`] per violation
//! with the rule's id, its severity and where (file, node, plug, line). The format is
//! documented with examples in docs/rules.md.
//!
//! Kinds: `absolute_paths`, `out_of_project_paths` (`root`), `plugin_allow_list`
//! (`allow`), `units` (`linear`, `angular`, `time`), `frame_rate` (`fps`),
//! `no_unknown_nodes`, `naming` (`node_type`, `pattern`, `exact_type`),
//! `max_file_size` (`max`).
//!
//! Paths are the reference paths, the path values of the dependency registry
//! ([`super::deps::registry`]: plug-in attributes such as `VRayMesh.fileName`, and the
//! paths reference edits set) and the string values of attributes the schema marks as
//! file names (`usedAsFilename`: `file.fileTextureName`, `cacheFile.cachePath` ...).

use std::path::{Component, Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::scene::Scene;
use crate::units::{AngularUnit, LinearUnit, TimeUnit};
use crate::{Error, Result};

/// How much a violation matters: the library's one severity.
pub use crate::diagnostic::Severity;

fn default_severity() -> Severity {
    Severity::Error
}

/// One rule as the file writes it.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    pub id: String,
    pub kind: String,
    #[serde(default = "default_severity")]
    pub severity: Severity,
    /// Shown with each finding instead of the default message.
    #[serde(default)]
    pub message: Option<String>,
    /// `out_of_project_paths`: the project root (absolute; or relative to the rule file).
    #[serde(default)]
    pub root: Option<String>,
    /// `plugin_allow_list`: plug-ins a scene may require (`maya` is always allowed).
    #[serde(default)]
    pub allow: Vec<String>,
    /// `units`: required units, by the names `currentUnit` takes (`cm`, `centimeter`).
    #[serde(default)]
    pub linear: Option<String>,
    #[serde(default)]
    pub angular: Option<String>,
    #[serde(default)]
    pub time: Option<String>,
    /// `frame_rate`: frames per second.
    #[serde(default)]
    pub fps: Option<f64>,
    /// `naming`: the node type (types derived from it too, unless `exact_type`).
    #[serde(default)]
    pub node_type: Option<String>,
    #[serde(default)]
    pub exact_type: bool,
    /// `naming`: a regular expression the node's own name (namespace left out) must match
    /// whole.
    #[serde(default)]
    pub pattern: Option<String>,
    /// `max_file_size`: bytes, or a size such as `200M`, `1GiB`.
    #[serde(default)]
    pub max: Option<toml::Value>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleFile {
    format: u32,
    #[serde(default)]
    rule: Vec<Rule>,
}

/// A checked rule set.
#[derive(Debug, Clone)]
pub struct RuleSet {
    pub rules: Vec<Rule>,
    /// Compiled `naming` patterns, by rule index.
    patterns: Vec<Option<regex::Regex>>,
    /// `max_file_size` limits, by rule index.
    sizes: Vec<Option<u64>>,
    /// `out_of_project_paths` roots, by rule index.
    roots: Vec<Option<PathBuf>>,
}

/// One violation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Finding {
    pub rule: String,
    pub kind: String,
    pub severity: Severity,
    pub file: String,
    pub node: Option<String>,
    pub plug: Option<String>,
    pub line: Option<u32>,
    pub message: String,
}

impl std::fmt::Display for Finding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.line {
            write!(f, ":{l}")?;
        }
        write!(f, ": {} [{}]", self.severity.as_str(), self.rule)?;
        if let Some(n) = &self.node {
            write!(f, " {n}")?;
            if let Some(p) = &self.plug {
                write!(f, ".{p}")?;
            }
        }
        write!(f, ": {}", self.message)
    }
}

const KINDS: [&str; 8] = [
    "absolute_paths",
    "out_of_project_paths",
    "plugin_allow_list",
    "units",
    "frame_rate",
    "no_unknown_nodes",
    "naming",
    "max_file_size",
];

impl RuleSet {
    /// Parses a rule file's text; `base` is the directory relative roots are taken from.
    pub fn parse(text: &str, name: &str, base: Option<&Path>) -> Result<RuleSet> {
        let bad = |msg: String| Error::Invalid(format!("{name}: {msg}"));
        let file: RuleFile = toml::from_str(text).map_err(|e| bad(format!("{e}")))?;
        if file.format != 1 {
            return Err(bad(format!(
                "rule file format {} (this mayaio reads format 1)",
                file.format
            )));
        }
        let mut set = RuleSet {
            rules: Vec::new(),
            patterns: Vec::new(),
            sizes: Vec::new(),
            roots: Vec::new(),
        };
        let mut ids = std::collections::BTreeSet::new();
        for r in file.rule {
            if r.id.is_empty() || !ids.insert(r.id.clone()) {
                return Err(bad(format!("rule id '{}' is empty or given twice", r.id)));
            }
            if !KINDS.contains(&r.kind.as_str()) {
                return Err(bad(format!(
                    "rule '{}': unknown kind '{}' (one of {})",
                    r.id,
                    r.kind,
                    KINDS.join(", ")
                )));
            }
            let need = |what: &str, ok: bool| {
                if ok {
                    Ok(())
                } else {
                    Err(bad(format!("rule '{}' ({}) needs {what}", r.id, r.kind)))
                }
            };
            let mut pattern = None;
            let mut size = None;
            let mut root = None;
            match r.kind.as_str() {
                "out_of_project_paths" => {
                    need("root", r.root.is_some())?;
                    let p = PathBuf::from(r.root.as_deref().unwrap_or(""));
                    root = Some(match base {
                        Some(b) if p.is_relative() => b.join(p),
                        _ => p,
                    });
                }
                "plugin_allow_list" => {}
                "units" => {
                    need(
                        "linear, angular or time",
                        r.linear.is_some() || r.angular.is_some() || r.time.is_some(),
                    )?;
                    if let Some(l) = &r.linear {
                        need(
                            "a linear unit (cm, m, in ...)",
                            LinearUnit::parse(l).is_some(),
                        )?;
                    }
                    if let Some(a) = &r.angular {
                        need(
                            "an angular unit (deg, rad)",
                            AngularUnit::parse(a).is_some(),
                        )?;
                    }
                    if let Some(t) = &r.time {
                        need(
                            "a time unit (film, ntsc, 24fps ...)",
                            TimeUnit::parse(t).is_some(),
                        )?;
                    }
                }
                "frame_rate" => need("fps", r.fps.is_some_and(|f| f > 0.0))?,
                "naming" => {
                    need(
                        "node_type and pattern",
                        r.node_type.is_some() && r.pattern.is_some(),
                    )?;
                    let p = r.pattern.as_deref().unwrap_or("");
                    let re = regex::Regex::new(&format!("^(?:{p})$"))
                        .map_err(|e| bad(format!("rule '{}': pattern: {e}", r.id)))?;
                    pattern = Some(re);
                }
                "max_file_size" => {
                    let v = match &r.max {
                        Some(toml::Value::Integer(i)) if *i >= 0 => Some(*i as u64),
                        Some(toml::Value::String(s)) => crate::io::Limits::parse_size(s),
                        _ => None,
                    };
                    need("max (bytes, or a size like \"200M\")", v.is_some())?;
                    size = v;
                }
                _ => {}
            }
            set.patterns.push(pattern);
            set.sizes.push(size);
            set.roots.push(root);
            set.rules.push(r);
        }
        Ok(set)
    }

    /// Reads a rule file.
    pub fn read(path: &Path) -> Result<RuleSet> {
        let text =
            std::fs::read_to_string(path).map_err(|e| Error::io(path.display().to_string(), e))?;
        RuleSet::parse(&text, &path.display().to_string(), path.parent())
    }

    /// Checks a scene; `file` names it in the findings, `size` is its size in bytes on
    /// disk (None: not known, `max_file_size` rules are then reported as not checked).
    pub fn check(&self, scene: &Scene, file: &str, size: Option<u64>) -> Vec<Finding> {
        let mut out = Vec::new();
        let paths = scene_paths(scene);
        let doc = scene.document();
        for (i, r) in self.rules.iter().enumerate() {
            let finding = |node: Option<String>,
                           plug: Option<String>,
                           line: Option<u32>,
                           message: String| Finding {
                rule: r.id.clone(),
                kind: r.kind.clone(),
                severity: r.severity,
                file: file.to_string(),
                node,
                plug,
                line,
                message: match &r.message {
                    Some(m) => format!("{m} ({message})"),
                    None => message,
                },
            };
            match r.kind.as_str() {
                "absolute_paths" => {
                    for p in &paths {
                        if is_absolute(&p.value) {
                            out.push(finding(
                                p.node.clone(),
                                p.plug.clone(),
                                p.line,
                                format!("absolute path \"{}\"", p.value),
                            ));
                        }
                    }
                }
                "out_of_project_paths" => {
                    let root = self.roots[i].clone().unwrap_or_default();
                    for p in &paths {
                        if !inside(&p.value, &root) {
                            out.push(finding(
                                p.node.clone(),
                                p.plug.clone(),
                                p.line,
                                format!(
                                    "path \"{}\" is outside the project {}",
                                    p.value,
                                    root.display()
                                ),
                            ));
                        }
                    }
                }
                "plugin_allow_list" => {
                    for q in scene.requires() {
                        if q.plugin != "maya" && !r.allow.contains(&q.plugin) {
                            out.push(finding(
                                None,
                                None,
                                doc.get(q.statement).and_then(|s| s.line()),
                                format!("plug-in '{}' is not on the allow-list", q.plugin),
                            ));
                        }
                    }
                }
                "units" => {
                    let u = scene.units();
                    let mut bad = Vec::new();
                    if let Some(l) = r.linear.as_deref().and_then(LinearUnit::parse) {
                        if l != u.linear {
                            bad.push(format!("linear {} (wanted {})", u.linear.name(), l.name()));
                        }
                    }
                    if let Some(a) = r.angular.as_deref().and_then(AngularUnit::parse) {
                        if a != u.angular {
                            bad.push(format!(
                                "angular {} (wanted {})",
                                u.angular.name(),
                                a.name()
                            ));
                        }
                    }
                    if let Some(t) = r.time.as_deref().and_then(TimeUnit::parse) {
                        if (t.fps() - u.time.fps()).abs() > 1e-9 {
                            bad.push(format!("time {} (wanted {t})", u.time));
                        }
                    }
                    if !bad.is_empty() {
                        out.push(finding(
                            None,
                            None,
                            unit_line(scene),
                            format!("units: {}", bad.join(", ")),
                        ));
                    }
                }
                "frame_rate" => {
                    let want = r.fps.unwrap_or(0.0);
                    let have = scene.units().time.fps();
                    if (want - have).abs() > 1e-6 {
                        out.push(finding(
                            None,
                            None,
                            unit_line(scene),
                            format!(
                                "frame rate {} fps ({}), wanted {want} fps",
                                super::diff::snapshot::format_number(have),
                                scene.units().time
                            ),
                        ));
                    }
                }
                "no_unknown_nodes" => {
                    for n in scene.nodes() {
                        let t = n.type_name().unwrap_or("");
                        if matches!(t, "unknown" | "unknownDag" | "unknownTransform") {
                            out.push(finding(
                                Some(n.path()),
                                None,
                                n.create_statement().and_then(|s| s.line()),
                                format!("unknown node ({t})"),
                            ));
                        }
                    }
                }
                "naming" => {
                    let Some(re) = &self.patterns[i] else {
                        continue;
                    };
                    let want = r.node_type.as_deref().unwrap_or("");
                    let schema = scene.schema();
                    for n in scene.nodes() {
                        if n.origin() != crate::scene::Origin::Created {
                            continue;
                        }
                        let Some(t) = n.type_name() else { continue };
                        if t != want && (r.exact_type || !schema.is_a(t, want)) {
                            continue;
                        }
                        let name = n.name();
                        let own = name.rsplit(':').next().unwrap_or(&name);
                        if !re.is_match(own) {
                            out.push(finding(
                                Some(n.path()),
                                None,
                                n.create_statement().and_then(|s| s.line()),
                                format!(
                                    "{t} name '{own}' does not match {}",
                                    r.pattern.as_deref().unwrap_or("")
                                ),
                            ));
                        }
                    }
                }
                "max_file_size" => {
                    let max = self.sizes[i].unwrap_or(u64::MAX);
                    match size {
                        Some(s) if s > max => out.push(finding(
                            None,
                            None,
                            None,
                            format!("file is {s} bytes, more than {max}"),
                        )),
                        Some(_) => {}
                        None => out.push(Finding {
                            severity: Severity::Warning,
                            ..finding(None, None, None, "file size not known: not checked".into())
                        }),
                    }
                }
                _ => {}
            }
        }
        out
    }

    /// Reads a scene file and checks it (its size from the file system when it is one).
    pub fn check_file(&self, opener: &crate::io::Opener, name: &str) -> Result<Vec<Finding>> {
        let scene = Scene::read_with(opener, name, &crate::scene::LoadOptions::default())?;
        let size = std::fs::metadata(name).ok().map(|m| m.len());
        Ok(self.check(&scene, name, size))
    }
}

/// The line of the first `currentUnit` statement.
fn unit_line(scene: &Scene) -> Option<u32> {
    scene
        .document()
        .statements()
        .find(|s| s.command() == crate::ascii::Command::CurrentUnit)
        .and_then(|s| s.line())
}

/// A path value of a scene and where it is.
#[derive(Debug, Clone)]
struct PathValue {
    value: String,
    node: Option<String>,
    plug: Option<String>,
    line: Option<u32>,
}

/// Reference paths, the path values the dependency registry knows (plug-in attributes,
/// reference edits: what `mayaio deps` lists, its "review" strings left out) and the
/// values of the schema's file-name attributes.
fn scene_paths(scene: &Scene) -> Vec<PathValue> {
    use super::deps::scan::{self, Origin};
    let doc = scene.document();
    let mut out = Vec::new();
    for r in scene.references() {
        out.push(PathValue {
            value: r.path.clone(),
            node: r.reference_node.clone(),
            plug: None,
            line: doc.get(r.statement).and_then(|s| s.line()),
        });
    }
    // (line, value) of the registry's values: a schema file-name attribute the registry
    // also knows is listed once.
    let mut seen = std::collections::HashSet::new();
    let registry = super::deps::Registry::builtin();
    for f in scan::scan(doc, &registry).found {
        if matches!(f.origin, Origin::Review | Origin::Reference) || f.written.is_empty() {
            continue;
        }
        seen.insert((f.line, f.written.clone()));
        out.push(PathValue {
            value: f.written,
            node: Some(f.node),
            plug: Some(if f.origin == Origin::ReferenceEdit {
                f.attr
            } else {
                f.plug.trim_start_matches('.').to_string()
            }),
            line: Some(f.line),
        });
    }
    for n in scene.nodes() {
        if n.origin() != crate::scene::Origin::Created {
            continue;
        }
        for a in n.attributes() {
            let is_file = n.definition(&a.name).is_some_and(|d| d.used_as_filename);
            if !is_file {
                continue;
            }
            if let Some(v) = a.string() {
                let line = a.statements.last().and_then(|s| s.line());
                if v.is_empty() || line.is_some_and(|l| seen.contains(&(l, v.clone()))) {
                    continue;
                }
                out.push(PathValue {
                    value: v,
                    node: Some(n.path()),
                    plug: Some(a.name.clone()),
                    line,
                });
            }
        }
    }
    out.sort_by_key(|p| p.line.unwrap_or(u32::MAX));
    out
}

/// Absolute on any OS: `/x`, `\x`, `\\server\share`, `C:/x`, `C:\x`. Paths starting
/// with a variable (`$PROJ/x`, `%PROJ%\x`, `${PROJ}`) are not.
pub fn is_absolute(p: &str) -> bool {
    let b = p.as_bytes();
    matches!(b.first(), Some(b'/') | Some(b'\\'))
        || (b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':')
}

/// True when `p` stays inside `root`: a relative path that never climbs above its start
/// with `..`, or an absolute one under `root` (compared by components, separators
/// either way, case-insensitively for drive-letter paths). Paths starting with a
/// variable cannot be judged and count as inside.
pub fn inside(p: &str, root: &Path) -> bool {
    if p.starts_with('$') || p.starts_with('%') {
        return true;
    }
    let norm = |s: &str| -> Vec<String> {
        let s = s.replace('\\', "/");
        let mut parts: Vec<String> = Vec::new();
        for c in s.split('/') {
            match c {
                "" | "." => {}
                ".." => {
                    if parts.last().is_none_or(|l| l == "..") {
                        parts.push("..".into());
                    } else {
                        parts.pop();
                    }
                }
                c => parts.push(c.to_string()),
            }
        }
        parts
    };
    if !is_absolute(p) {
        let parts = norm(p);
        return parts.first().map(String::as_str) != Some("..");
    }
    let root_text = root
        .components()
        .filter(|c| !matches!(c, Component::RootDir))
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect::<Vec<_>>()
        .join("/");
    let drive = p.as_bytes().get(1) == Some(&b':');
    let (a, b) = (norm(p), norm(&root_text));
    if b.len() > a.len() {
        return false;
    }
    a.iter().zip(&b).all(|(x, y)| {
        if drive {
            x.eq_ignore_ascii_case(y)
        } else {
            x == y
        }
    })
}
