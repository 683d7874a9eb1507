//! Dependencies resolved: each path value of the scan, where it leads (through the one
//! resolver, [`crate::scene::resolve`]), whether the files exist, and the outputs: records
//! for text and JSON, and AWS Deadline Cloud's job-bundle `asset_references.yaml`.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use super::project::Project;
use super::registry::Registry;
use super::scan::{Found, Origin, Scan};
use super::tokens::{self, Listings};
use crate::scene::resolve::{self, SearchOptions};

/// Where a path value stands in a scene: what deps' [`Dependency`] and repath's
/// [`Change`](crate::jobs::repath::Change) both say about it (their JSON has these fields
/// at its top level).
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct PathPlace {
    /// The node that holds the path (the reference node for references; for reference
    /// edits, the edited node inside the referenced file).
    pub node: String,
    pub node_type: Option<String>,
    /// The attribute's long name, or `file -r` / `file -rdi`.
    pub attr: String,
    /// The plug as written (`.ftn`); empty for references.
    pub plug: String,
    /// texture, cache, reference, proxy ... or review.
    pub kind: String,
    /// attribute, reference, reference_edit or review.
    pub origin: Origin,
    /// 1-based line of the statement (0 in a `.mb`, which has no lines).
    pub line: u32,
}

impl PathPlace {
    /// The place of a value the scan found.
    pub fn of(f: &Found) -> PathPlace {
        PathPlace {
            node: f.node.clone(),
            node_type: f.node_type.clone(),
            attr: f.attr.clone(),
            plug: f.plug.clone(),
            kind: f.kind.clone(),
            origin: f.origin.clone(),
            line: f.line,
        }
    }
}

/// One file (or sequence, tile set, directory) a scene needs.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Dependency {
    /// Node, attribute, kind, origin and line of the value.
    #[serde(flatten)]
    pub place: PathPlace,
    /// The path exactly as written in the file.
    pub written: String,
    /// The path with its tokens when it names several files (`tex.<UDIM>.exr`,
    /// `plate.####.png`: written so, or found from useFrameExtension / uvTilingMode), or
    /// the joined file (cacheFile: cachePath/cacheName.xml).
    pub pattern: Option<String>,
    /// The files found (every member of a sequence or tile set), absolute when the scene's
    /// path is.
    pub resolved: Vec<String>,
    /// True when at least one file was found.
    pub exists: bool,
    /// How it was found (`as written`, `relative to the scene`, `root mapping`, `search
    /// path` ...).
    pub rule: Option<String>,
    /// The candidates tried, in order.
    pub tried: Vec<String>,
    /// Frame numbers of a sequence's files.
    pub frames: Option<Vec<i64>>,
    /// Tiles of a tile set's files (`1001`, `u1_v1`, `0_1`).
    pub tiles: Option<Vec<String>>,
    /// `.tx` / `.tex` files beside the files (with sidecars asked for).
    pub sidecars: Vec<String>,
    /// The value names a directory.
    pub directory: bool,
    /// References: the namespace, deferred (`-dr 1`, not loaded), and the preload level
    /// (`file -rdi N`: 2 and more are nested references).
    pub namespace: Option<String>,
    pub deferred: bool,
    pub level: u32,
    /// Element of a stringArray value.
    pub element: Option<usize>,
    /// Why it could not be resolved (a variable that is not set ...).
    pub error: Option<String>,
}

impl Dependency {
    /// Missing: not found, and not a review item (review items are reported, not failed).
    pub fn missing(&self) -> bool {
        !self.exists && self.place.origin != Origin::Review
    }
}

/// The dependencies of one scene.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct DepsReport {
    pub file: String,
    /// `ma` or `mb`.
    pub format: String,
    pub dependencies: Vec<Dependency>,
    /// Dependencies not found (review items excluded).
    pub missing: usize,
    /// Things not read or not listed, said once each (statements that did not parse,
    /// what the .mb layer cannot read yet).
    pub warnings: Vec<String>,
}

/// How dependencies are resolved.
#[derive(Debug, Clone, Default)]
pub struct DepsOptions {
    pub registry: Registry,
    /// Variables, root mappings, environment, search directories (the resolver's rules).
    pub search: SearchOptions,
    pub project: Option<Project>,
    /// List `.tx` / `.tex` files beside textures.
    pub sidecars: bool,
    /// Keep only missing dependencies in the report.
    pub missing_only: bool,
}

impl DepsOptions {
    pub fn new() -> DepsOptions {
        DepsOptions {
            registry: Registry::builtin(),
            ..DepsOptions::default()
        }
    }
}

fn show(p: &Path) -> String {
    p.display().to_string()
}

/// Resolves the scan of `scene` (the scene's own path, for relative paths).
pub fn resolve_scan(
    scan: &Scan,
    scene: Option<&Path>,
    options: &DepsOptions,
    listings: &mut Listings,
) -> Vec<Dependency> {
    // `file -rdi 1` records repeat the `file -r` references of the same reference node:
    // listed once (repath still edits both).
    let top_refs: BTreeSet<&str> = scan
        .found
        .iter()
        .filter(|f| f.origin == Origin::Reference && f.level == 0)
        .map(|f| f.node.as_str())
        .collect();
    let mut out = Vec::new();
    for f in &scan.found {
        if f.origin == Origin::Reference && f.level == 1 && top_refs.contains(f.node.as_str()) {
            continue;
        }
        out.push(resolve_one(f, scan, scene, options, listings));
    }
    out
}

fn resolve_one(
    f: &Found,
    scan: &Scan,
    scene: Option<&Path>,
    options: &DepsOptions,
    listings: &mut Listings,
) -> Dependency {
    let node = f.node_index.and_then(|i| scan.nodes.get(i));
    let entry = node.map(|n| options.registry.entry(n.registry));
    let mut d = Dependency {
        place: PathPlace::of(f),
        written: f.written.clone(),
        pattern: None,
        resolved: Vec::new(),
        exists: false,
        rule: None,
        tried: Vec::new(),
        frames: None,
        tiles: None,
        sidecars: Vec::new(),
        directory: false,
        namespace: f.namespace.clone(),
        deferred: f.deferred,
        level: f.level,
        element: f.element,
        error: None,
    };
    let mut search = options.search.clone();
    if let Some(p) = &options.project {
        search.dirs.extend(p.dirs_for(&f.kind));
    }
    // The path to look for: a join (cacheFile), or the value itself.
    let join = entry.and_then(|e| e.join.as_ref());
    let is_join_dir = join.is_some_and(|j| Some(j.dir.long.as_str()) == Some(f.attr.as_str()));
    let mut target = f.written.clone();
    if is_join_dir {
        match node.and_then(|n| n.join_name.as_deref()) {
            Some(name) if !name.is_empty() => {
                let ext = join.map(|j| j.extension.as_str()).unwrap_or("");
                let sep = if target.ends_with(['/', '\\']) {
                    ""
                } else {
                    "/"
                };
                target = format!("{target}{sep}{name}{ext}");
                d.pattern = Some(target.clone());
            }
            _ => d.directory = true,
        }
    } else if entry.is_some_and(|e| e.directory) {
        d.directory = true;
    }
    // Tokens: written, or found from the node's switches.
    let (frames_on, tiling) = node.map_or((false, 0), |n| (n.frames, n.tiling));
    if !tokens::has_tokens(&target) && (frames_on || tiling != 0) {
        let name_start = target.rfind(['/', '\\']).map_or(0, |i| i + 1);
        if let Some(named) = tokens::implicit_tokens(&target[name_start..], frames_on, tiling) {
            target = format!("{}{named}", &target[..name_start]);
        }
    }
    if let Some((masked, pattern)) = tokens::placeholders(&target) {
        d.pattern = Some(target.clone());
        let mut members = Vec::new();
        let r = resolve::resolve_by(&masked, scene, &search, &mut |cand: &Path| {
            members = listings.members(cand, &pattern);
            !members.is_empty()
        });
        d.tried = r
            .tried
            .iter()
            .map(|t| t.replace(tokens::PLACEHOLDER, "*"))
            .collect();
        if let Some((_, rule)) = r.found {
            d.exists = true;
            d.rule = Some(rule.to_string());
            let frames: Vec<i64> = members.iter().filter_map(|m| m.frame).collect();
            let tiles: Vec<String> = members.iter().filter_map(|m| m.tile.clone()).collect();
            d.frames = (!frames.is_empty()).then_some(frames);
            if !tiles.is_empty() {
                let mut t = tiles;
                t.dedup();
                d.tiles = Some(t);
            }
            d.resolved = members.iter().map(|m| show(&m.path)).collect();
        }
    } else {
        let directory = d.directory;
        let r = resolve::resolve_by(&target, scene, &search, &mut |cand: &Path| {
            if directory {
                cand.is_dir() || cand.is_file()
            } else {
                cand.is_file()
            }
        });
        d.tried = r.tried;
        if let Some((path, rule)) = r.found {
            d.exists = true;
            d.rule = Some(rule.to_string());
            d.resolved.push(show(&path));
            if is_join_dir && !d.directory {
                // nCache data files beside the description: <name>*.mcx / .mcc.
                if let (Some(dir), Some(name)) =
                    (path.parent(), node.and_then(|n| n.join_name.as_deref()))
                {
                    if let Some(names) = listings.names(dir) {
                        for n in names {
                            let l = n.to_ascii_lowercase();
                            if n.starts_with(name) && (l.ends_with(".mcx") || l.ends_with(".mcc")) {
                                d.resolved.push(show(&dir.join(n)));
                            }
                        }
                    }
                }
            }
        }
    }
    if !d.exists {
        d.error = d
            .tried
            .iter()
            .find(|t| t.contains("is not set"))
            .cloned()
            .or_else(|| Some("not found".to_string()));
    }
    if options.sidecars && entry.is_some_and(|e| e.sidecars) {
        let mut side = BTreeSet::new();
        for r in &d.resolved {
            let p = Path::new(r);
            for ext in ["tx", "tex"] {
                let s = p.with_extension(ext);
                if s != p && s.is_file() {
                    side.insert(show(&s));
                }
            }
        }
        d.sidecars = side.into_iter().collect();
    }
    d
}

/// Frames as ranges: `1-10, 12, 20-24`.
pub fn frame_ranges(frames: &[i64]) -> String {
    let mut v: Vec<i64> = frames.to_vec();
    v.sort_unstable();
    v.dedup();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let start = v[i];
        let mut end = start;
        while i + 1 < v.len() && v[i + 1] == end + 1 {
            i += 1;
            end = v[i];
        }
        parts.push(if start == end {
            start.to_string()
        } else {
            format!("{start}-{end}")
        });
        i += 1;
    }
    parts.join(", ")
}

/// What an AWS Deadline Cloud job bundle's `asset_references.yaml` lists.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct AssetReferences {
    /// The scenes themselves and every file found (sequence members, sidecars).
    pub input_filenames: Vec<String>,
    /// Directories found (cache directories, directory values).
    pub input_directories: Vec<String>,
    pub output_directories: Vec<String>,
    /// Paths referenced but not found on this machine (as the resolver would read them).
    pub referenced_paths: Vec<String>,
}

impl AssetReferences {
    /// Collects the references of reports (`scenes`: the scene files' own paths). The
    /// files and directories found are absolute (made so against the current directory,
    /// symbolic links kept as they are): a job bundle is read from another directory
    /// than the one `deps` ran in.
    pub fn of(reports: &[DepsReport], scenes: &[PathBuf]) -> AssetReferences {
        let absolute = |p: &Path| show(&std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()));
        let mut files = BTreeSet::new();
        let mut dirs = BTreeSet::new();
        let mut referenced = BTreeSet::new();
        for s in scenes {
            files.insert(absolute(s));
        }
        for r in reports {
            for d in &r.dependencies {
                if d.place.origin == Origin::Review && !d.exists {
                    continue;
                }
                if d.exists {
                    for p in d.resolved.iter().chain(&d.sidecars) {
                        let p = Path::new(p);
                        if p.is_dir() {
                            dirs.insert(absolute(p));
                        } else {
                            files.insert(absolute(p));
                        }
                    }
                } else {
                    referenced.insert(d.pattern.clone().unwrap_or_else(|| d.written.clone()));
                }
            }
        }
        AssetReferences {
            input_filenames: files.into_iter().collect(),
            input_directories: dirs.into_iter().collect(),
            output_directories: Vec::new(),
            referenced_paths: referenced.into_iter().collect(),
        }
    }

    /// The YAML text (strings double-quoted, JSON-escaped, which YAML reads as is).
    pub fn to_yaml(&self) -> String {
        fn list(out: &mut String, indent: &str, key: &str, items: &[String]) {
            if items.is_empty() {
                out.push_str(&format!("{indent}{key}: []\n"));
                return;
            }
            out.push_str(&format!("{indent}{key}:\n"));
            for i in items {
                let q = serde_json::to_string(i).unwrap_or_else(|_| "\"\"".into());
                out.push_str(&format!("{indent}- {q}\n"));
            }
        }
        let mut out = String::from("assetReferences:\n  inputs:\n");
        list(&mut out, "    ", "filenames", &self.input_filenames);
        list(&mut out, "    ", "directories", &self.input_directories);
        out.push_str("  outputs:\n");
        list(&mut out, "    ", "directories", &self.output_directories);
        list(&mut out, "  ", "referencedPaths", &self.referenced_paths);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_yaml() {
        assert_eq!(frame_ranges(&[3, 1, 2, 5, 7, 8]), "1-3, 5, 7-8");
        let a = AssetReferences {
            input_filenames: vec!["/a \"b\".png".into()],
            ..AssetReferences::default()
        };
        let y = a.to_yaml();
        assert!(
            y.contains("    filenames:\n    - \"/a \\\"b\\\".png\"\n"),
            "{y}"
        );
        assert!(y.contains("  referencedPaths: []\n"));
    }
}
