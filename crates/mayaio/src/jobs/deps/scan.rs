//! The path values of a Maya ASCII document, found from its statements without building
//! the scene: `createNode` / `select` set the current node, and only the `setAttr`
//! statements that can hold a path (string and stringArray values, reference edits) and
//! the registry's switches (frame extension, tiling mode, cache name) are parsed. `file`
//! statements give the references (`-r`, nested `-rdi N`, deferred `-dr 1`).
//!
//! Each value is found at a [`Site`] (statement, argument), which is what `repath` edits.

use std::collections::HashMap;

use memchr::memmem;

use super::registry::{Registry, TypeEntry};
use crate::ascii::parse::{Arg, ArgKind};
use crate::ascii::{CodePage, Command, Document, Lexer, StatementId, TokenKind};

/// Where a path value is written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Site {
    pub statement: StatementId,
    /// Index of the positional argument holding the value.
    pub arg: usize,
    /// The argument is a reference edit's value fragment (` -type "string" "path"`): the
    /// path is the fragment's last string.
    pub fragment: bool,
}

impl Site {
    /// No statement: a value read from a `.mb`'s chunks (its edits address the chunk).
    pub const NONE: Site = Site {
        statement: StatementId::MAX,
        arg: 0,
        fragment: false,
    };
}

/// What wrote a path value.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// A registry attribute of a node of a registry type.
    Attribute,
    /// A `file -r` reference, or a `file -rdi N` preload record (`level` N; 2 and more are
    /// nested references, recorded by the top file).
    Reference,
    /// A reference edit (`dataReferenceEdits`) setting a registry attribute of a node
    /// inside a referenced file.
    ReferenceEdit,
    /// A string that looks like a path of a known kind, on an attribute the registry does
    /// not know: listed for review, never changed.
    Review,
}

/// One path value found in the document.
#[derive(Debug, Clone)]
pub struct Found {
    pub site: Site,
    pub origin: Origin,
    /// The node (reference node, for references and edits).
    pub node: String,
    pub node_type: Option<String>,
    /// The attribute's long name (`fileTextureName`), or `file -r` / `file -rdi`.
    pub attr: String,
    /// The plug as written (`.ftn`, `file1.ftn`).
    pub plug: String,
    pub kind: String,
    /// The value exactly as written (escapes resolved, in the file's code page).
    pub written: String,
    pub line: u32,
    /// Index into [`Scan::nodes`] of the node the value belongs to.
    pub node_index: Option<usize>,
    /// References: namespace, deferred, preload level (0 for `file -r`), reference node.
    pub namespace: Option<String>,
    pub deferred: bool,
    pub level: u32,
    /// Index of the stringArray element (AlembicNode layers).
    pub element: Option<usize>,
}

/// A node of a registry type and the switches its statements set.
#[derive(Debug, Clone, Default)]
pub struct NodeInfo {
    pub name: String,
    pub parent: Option<String>,
    pub node_type: String,
    pub registry: usize,
    pub frames: bool,
    pub tiling: i64,
    /// cacheFile's cacheName (the join's name attribute).
    pub join_name: Option<String>,
}

/// Everything the scan found.
#[derive(Debug, Default)]
pub struct Scan {
    pub found: Vec<Found>,
    pub nodes: Vec<NodeInfo>,
    /// Statements that could not be parsed, (line, message): reported, not fatal.
    pub problems: Vec<(u32, String)>,
}

/// Extensions of files a scene can depend on (for the "review" heuristic).
const KNOWN_EXTENSIONS: &[&str] = &[
    "ma", "mb", "abc", "usd", "usda", "usdc", "usdz", "vdb", "ass", "rs", "vrmesh", "vrscene",
    "exr", "tif", "tiff", "tx", "tex", "png", "jpg", "jpeg", "tga", "hdr", "hdri", "psd", "dds",
    "bmp", "iff", "gif", "ptex", "mov", "mp4", "avi", "wav", "aif", "aiff", "mp3", "fbx", "obj",
    "bgeo", "sc", "xml", "mcx", "mcc", "xgen", "ies", "fur", "ocio", "ass.gz", "gz", "f3d", "bif",
    "ptc", "rib", "sim", "prt", "pdc", "nc", "osl", "oso", "mtlx", "lut", "cube", "csp",
];

/// True when a string looks like a path to a file of a kind scenes depend on: one line, a
/// separator or a variable, and a known extension.
pub fn looks_like_path(value: &str) -> bool {
    if value.len() < 4 || value.len() > 4096 || value.contains(['\n', '\r', '\t', ';']) {
        return false;
    }
    let pathy = value.contains('/') || value.contains('\\') || value.starts_with('$');
    if !pathy {
        return false;
    }
    let name = value.rsplit(['/', '\\']).next().unwrap_or(value);
    match name.rsplit_once('.') {
        Some((stem, ext)) if !stem.is_empty() => {
            let ext = ext.to_ascii_lowercase();
            KNOWN_EXTENSIONS.contains(&ext.as_str())
        }
        _ => false,
    }
}

/// The last attribute name of a plug as written: `.sl[0].id` -> `id`, `file1.ftn` -> `ftn`.
fn leaf_attribute(plug: &[u8]) -> &[u8] {
    let last = plug.rsplit(|&b| b == b'.').next().unwrap_or(plug);
    match last.iter().position(|&b| b == b'[') {
        Some(i) => &last[..i],
        None => last,
    }
}

/// The node part of a plug (`file1.ftn` -> `file1`; `.ftn` -> empty).
fn node_part(plug: &[u8]) -> &[u8] {
    match plug.iter().position(|&b| b == b'.') {
        Some(i) => &plug[..i],
        None => plug,
    }
}

fn text(arg: &Arg<'_>, enc: &'static encoding_rs::Encoding) -> String {
    arg.decode(enc)
}

/// The path inside a reference edit's value fragment (` -type "string" "C:/a.png"`): the
/// last string token, when the fragment sets a string. `cp` is the file's code page (its
/// strings are read per character: a 0x5C trail byte is not an escape).
pub fn fragment_path(fragment: &[u8], cp: CodePage) -> Option<(std::ops::Range<usize>, Vec<u8>)> {
    memmem::find(fragment, b"\"string\"")?;
    let mut last = None;
    for t in Lexer::new(fragment).with_code_page(cp).flatten() {
        if t.kind == TokenKind::String {
            last = Some(t);
        }
    }
    let t = last?;
    let raw = t.bytes(fragment);
    if raw == b"\"string\"" {
        return None;
    }
    Some((
        t.start..t.start + raw.len(),
        crate::ascii::text::unescape_in(raw, cp).into_owned(),
    ))
}

/// Scans a document.
pub fn scan(doc: &Document, registry: &Registry) -> Scan {
    scan_typed(doc, registry, &HashMap::new())
}

/// Scans a document whose `unknown` nodes may have a known type: `typed` maps node names
/// to the type to read them as (the `.ma` form of a `.mb` writes nodes whose type id the
/// binary type table does not know as `unknown`; the registry knows some of those ids).
pub fn scan_typed(doc: &Document, registry: &Registry, typed: &HashMap<Vec<u8>, String>) -> Scan {
    scan_each(doc, registry, typed, &mut |_, _| true)
}

/// Statements between two calls of [`scan_each`]'s `visit` when nothing was found.
const VISIT_EVERY: u32 = 1024;

/// Scans like [`scan_typed`], telling `visit` how far it got: `visit(scan, next)` is called
/// before the statement `next` is read whenever the statement before it found values (and
/// every `VISIT_EVERY` statements otherwise), and once at the end (`next` None). The
/// values found so far are final then, and so are the bytes before `next`: what `repath`
/// writes while it scans. `visit` returning false stops the scan.
pub fn scan_each(
    doc: &Document,
    registry: &Registry,
    typed: &HashMap<Vec<u8>, String>,
    visit: &mut dyn FnMut(&Scan, Option<&crate::ascii::Statement<'_>>) -> bool,
) -> Scan {
    let enc = doc.encoding();
    let mut out = Scan::default();
    let mut by_name: HashMap<Vec<u8>, usize> = HashMap::new();
    // The current node: (name, type, index into out.nodes when a registry type).
    let mut current: Option<(String, Option<String>, Option<usize>)> = None;
    let string_marker = memmem::Finder::new(b"-type \"string");
    let edits_marker = memmem::Finder::new(b"dataReferenceEdits");
    let (mut seen, mut since) = (0, 0u32);
    for s in doc.statements() {
        since += 1;
        if out.found.len() != seen || since == VISIT_EVERY {
            (seen, since) = (out.found.len(), 0);
            if !visit(&out, Some(&s)) {
                return out;
            }
        }
        match s.command() {
            Command::CreateNode => {
                current = None;
                let Ok((p, _)) = s.parse_capped(1) else {
                    continue;
                };
                let mut node_type = p.args.first().map(|a| text(a, enc));
                let name = p.flag_value("n").map(|a| text(a, enc)).unwrap_or_default();
                if node_type.as_deref() == Some("unknown") {
                    if let Some(t) = typed.get(name.as_bytes()) {
                        node_type = Some(t.clone());
                    }
                }
                let parent = p.flag_value("p").map(|a| text(a, enc));
                let idx = node_type
                    .as_deref()
                    .and_then(|t| registry.index_of(t.as_bytes()))
                    .map(|r| {
                        out.nodes.push(NodeInfo {
                            name: name.clone(),
                            parent,
                            node_type: node_type.clone().unwrap_or_default(),
                            registry: r,
                            ..NodeInfo::default()
                        });
                        let i = out.nodes.len() - 1;
                        by_name.insert(name.as_bytes().to_vec(), i);
                        i
                    });
                current = Some((name, node_type, idx));
            }
            Command::Select => {
                current = None;
                if let Ok(p) = s.parse() {
                    if let Some(a) = p.args.first() {
                        let name = text(a, enc);
                        let key = name.trim_start_matches(':').as_bytes().to_vec();
                        let idx = by_name.get(&key).copied();
                        let ty = idx.map(|i| out.nodes[i].node_type.clone());
                        current = Some((name, ty, idx));
                    }
                }
            }
            Command::File => file_statement(&s, enc, &mut out),
            Command::SetAttr => {
                let t = s.text();
                let is_string = string_marker.find(t).is_some();
                let is_edits = !is_string && edits_marker.find(t).is_some();
                let switches = current.as_ref().and_then(|c| c.2).is_some_and(|i| {
                    let e = registry.entry(out.nodes[i].registry);
                    e.frames.is_some() || e.tiling.is_some() || e.join.is_some()
                });
                if !(is_string || is_edits || switches) {
                    continue;
                }
                let p = match s.parse() {
                    Ok(p) => p,
                    Err(e) => {
                        out.problems.push((s.line().unwrap_or(0), e.to_string()));
                        continue;
                    }
                };
                let Some(plug_arg) = p.args.first() else {
                    continue;
                };
                let plug = plug_arg.bytes().into_owned();
                let line = s.line().unwrap_or(0);
                if is_edits {
                    reference_edits(&s, &p, registry, &current, line, enc, &mut out);
                    continue;
                }
                let np = node_part(&plug);
                let (node_name, node_type, idx) = if np.is_empty() {
                    match &current {
                        Some(c) => c.clone(),
                        None => continue,
                    }
                } else {
                    let key = np.strip_prefix(b":").unwrap_or(np);
                    let idx = by_name.get(key).copied();
                    (
                        String::from_utf8_lossy(key).into_owned(),
                        idx.map(|i| out.nodes[i].node_type.clone()),
                        idx,
                    )
                };
                let leaf = leaf_attribute(&plug);
                let entry = idx.map(|i| registry.entry(out.nodes[i].registry));
                // Switches first.
                if let (Some(e), Some(i)) = (entry, idx) {
                    let first_value = p.args.get(1);
                    if e.frames.as_ref().is_some_and(|f| f.is(leaf)) {
                        out.nodes[i].frames = first_value.and_then(Arg::to_bool).unwrap_or(false);
                        continue;
                    }
                    if e.tiling.as_ref().is_some_and(|f| f.is(leaf)) {
                        out.nodes[i].tiling = first_value.and_then(Arg::to_i64).unwrap_or(0);
                        continue;
                    }
                    if e.join.as_ref().is_some_and(|j| j.name.is(leaf)) {
                        out.nodes[i].join_name = first_value.map(|a| text(a, enc));
                        continue;
                    }
                }
                if !is_string {
                    continue;
                }
                let attr = entry.and_then(|e| e.attribute(leaf));
                let is_array = p
                    .flag_value("type")
                    .is_some_and(|a| a.bytes().as_ref() == b"stringArray");
                let strings: Vec<(usize, &Arg<'_>)> = p
                    .args
                    .iter()
                    .enumerate()
                    .skip(1)
                    .filter(|(_, a)| a.is_string())
                    .collect();
                for (n, (arg, a)) in strings.iter().enumerate() {
                    let value = text(a, enc);
                    let (origin, attr_name, kind) = match (attr, entry) {
                        (Some(at), Some(e)) => (Origin::Attribute, at.long.clone(), e.kind.clone()),
                        _ => {
                            if !looks_like_path(&value) {
                                continue;
                            }
                            (
                                Origin::Review,
                                String::from_utf8_lossy(leaf).into_owned(),
                                "review".to_string(),
                            )
                        }
                    };
                    if origin == Origin::Attribute && value.is_empty() {
                        continue;
                    }
                    out.found.push(Found {
                        site: Site {
                            statement: s.id(),
                            arg: *arg,
                            fragment: false,
                        },
                        origin,
                        node: node_name.clone(),
                        node_type: node_type.clone(),
                        attr: attr_name,
                        plug: String::from_utf8_lossy(&plug).into_owned(),
                        kind,
                        written: value,
                        line,
                        node_index: idx,
                        namespace: None,
                        deferred: false,
                        level: 0,
                        element: is_array.then_some(n),
                    });
                }
            }
            _ => {}
        }
    }
    visit(&out, None);
    out
}

fn file_statement(
    s: &crate::ascii::Statement<'_>,
    enc: &'static encoding_rs::Encoding,
    out: &mut Scan,
) {
    let Ok(p) = s.parse() else {
        out.problems
            .push((s.line().unwrap_or(0), "unreadable file statement".into()));
        return;
    };
    let is_ref = p.has_flag("r") || p.has_flag("reference");
    let rdi = p
        .flag_value("rdi")
        .or_else(|| p.flag_value("referenceDepthInfo"))
        .and_then(Arg::to_i64);
    if !is_ref && rdi.is_none() {
        return;
    }
    let Some((i, path)) = p.args.iter().enumerate().rev().find(|(_, a)| a.is_string()) else {
        return;
    };
    let rfn = p
        .flag_value("rfn")
        .or_else(|| p.flag_value("referenceNode"))
        .map(|a| text(a, enc))
        .unwrap_or_default();
    let deferred = p
        .flag_value("dr")
        .or_else(|| p.flag_value("deferReference"))
        .and_then(Arg::to_bool)
        .unwrap_or(false);
    out.found.push(Found {
        site: Site {
            statement: s.id(),
            arg: i,
            fragment: false,
        },
        origin: Origin::Reference,
        node: rfn,
        node_type: Some("reference".into()),
        attr: if is_ref { "file -r" } else { "file -rdi" }.into(),
        plug: String::new(),
        kind: "reference".into(),
        written: text(path, enc),
        line: s.line().unwrap_or(0),
        node_index: None,
        namespace: p
            .flag_value("ns")
            .or_else(|| p.flag_value("namespace"))
            .map(|a| text(a, enc)),
        deferred,
        level: if is_ref {
            0
        } else {
            rdi.unwrap_or(1).max(0) as u32
        },
        element: None,
    });
}

/// What a reference edit's setAttr (`attr`, the value `fragment`) sets when its attribute
/// is a registry attribute (by name: the edit does not say the node's type) and its value
/// a string: the entry, the attribute's long name, and the path (range in the fragment,
/// unescaped bytes).
pub struct EditPath<'r> {
    pub entry: &'r TypeEntry,
    pub long: String,
    pub range: std::ops::Range<usize>,
    pub path: Vec<u8>,
}

impl EditPath<'_> {
    /// The scan value of the edit (`node`: the edited node as the edit names it, `plug`:
    /// the attribute as written, `reference_node`: the reference node holding the edits).
    pub fn found(
        &self,
        site: Site,
        node: String,
        plug: &[u8],
        written: String,
        line: u32,
        reference_node: &str,
    ) -> Found {
        Found {
            site,
            origin: Origin::ReferenceEdit,
            node,
            node_type: None,
            attr: self.long.clone(),
            plug: String::from_utf8_lossy(plug).into_owned(),
            kind: self.entry.kind.clone(),
            written,
            line,
            node_index: None,
            namespace: Some(reference_node.to_string()),
            deferred: false,
            level: 0,
            element: None,
        }
    }
}

/// See [`EditPath`].
pub fn edit_path<'r>(
    registry: &'r Registry,
    attr: &[u8],
    fragment: &[u8],
    cp: CodePage,
) -> Option<EditPath<'r>> {
    let leaf = leaf_attribute(attr);
    let entry = registry.any_attribute(leaf)?;
    let (range, path) = fragment_path(fragment, cp)?;
    let long = entry
        .attribute(leaf)
        .map(|a| a.long.clone())
        .unwrap_or_default();
    Some(EditPath {
        entry,
        long,
        range,
        path,
    })
}

/// Edits of type 2 (`2 "node" "attr" " -type \"string\" \"path\""`) that set a registry
/// attribute (by its name: the edit does not say the node's type).
fn reference_edits(
    s: &crate::ascii::Statement<'_>,
    p: &crate::ascii::Parsed<'_>,
    registry: &Registry,
    current: &Option<(String, Option<String>, Option<usize>)>,
    line: u32,
    enc: &'static encoding_rs::Encoding,
    out: &mut Scan,
) {
    let args = &p.args;
    let reference_node = current.as_ref().map(|c| c.0.clone()).unwrap_or_default();
    let mut i = 1;
    while i + 3 < args.len() {
        let is_set = args[i].kind == ArgKind::Number && args[i].raw == b"2";
        if is_set && args[i + 1].is_string() && args[i + 2].is_string() && args[i + 3].is_string() {
            let attr = args[i + 2].bytes();
            let fragment = args[i + 3].bytes();
            if let Some(edit) = edit_path(registry, &attr, &fragment, CodePage::of_encoding(enc)) {
                let (value, _, _) = enc.decode(&edit.path);
                if !value.is_empty() {
                    let site = Site {
                        statement: s.id(),
                        arg: i + 3,
                        fragment: true,
                    };
                    let node = text(&args[i + 1], enc);
                    let written = value.into_owned();
                    out.found
                        .push(edit.found(site, node, &attr, written, line, &reference_node));
                }
            }
            i += 4;
        } else {
            i += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_heuristic() {
        assert!(looks_like_path("C:/proj/tex/a.exr"));
        assert!(looks_like_path("$PROJ/cache/a.abc"));
        assert!(!looks_like_path("persp"));
        assert!(!looks_like_path("a.b"));
        assert!(!looks_like_path("print \"x/y.ma\";\n"));
        assert_eq!(leaf_attribute(b".sl[0].id"), b"id");
        assert_eq!(leaf_attribute(b"file1.ftn"), b"ftn");
        assert_eq!(node_part(b"file1.ftn"), b"file1");
        let (r, p) =
            fragment_path(b" -type \"string\" \"C:/a b.png\"", CodePage::SingleByte).unwrap();
        assert_eq!(p, b"C:/a b.png");
        assert_eq!(r.start, 16);
        assert!(fragment_path(b" -type \"double3\" 0 0 0", CodePage::SingleByte).is_none());
    }
}
