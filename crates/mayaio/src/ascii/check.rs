//! The validator behind `mayaio check`: everything in a Maya ASCII file that Maya would
//! reject, misread or execute, each problem located (line:column).
//!
//! - grammar: broken end of file, tokens that do not form a statement, missing signature;
//! - commands outside the Maya ASCII grammar (Maya would run them as MEL);
//! - flags a command does not have (warning: newer Maya versions add flags);
//! - sections out of the order the format prescribes;
//! - nodes used (setAttr, connectAttr, parent, select, relationship, `-p`) before any
//!   createNode or file reference could provide them;
//! - duplicate node names at one DAG level;
//! - node statements (`setAttr ".a"`) with no current node;
//! - setAttr of an index range (`.vt[0:999]`) whose value count is not the range's
//!   element count times the attribute's arity (known attributes and `-type` compounds);
//! - script nodes (info): their language and when Maya would run their code — scene
//!   code is data here, never run, but a reviewer should know it is there.
//!
//! Memory is bounded per statement: statements are parsed keeping at most
//! [`KEPT_ARGUMENTS`] positional arguments, the rest only counted (every token is still
//! lexed and checked), so a 500 MB setAttr costs no more than a small one.

use crate::diagnostic::Code;
use std::borrow::Cow;

use rustc_hash::{FxHashMap, FxHashSet};

use super::command::Command;
use super::document::{Document, Statement};
use super::header::encoding_for_codeset;
use super::parse::Parsed;
use crate::error::{Diagnostic, Location, Severity};

/// What a check found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CheckReport {
    pub statements: u64,
    pub version: Option<String>,
    pub codeset: Option<String>,
    pub problems: Vec<Diagnostic>,
}

impl CheckReport {
    /// True when no problem is an error (warnings allowed).
    pub fn is_valid(&self) -> bool {
        !self.problems.iter().any(|p| p.severity == Severity::Error)
    }

    pub fn errors(&self) -> usize {
        self.problems
            .iter()
            .filter(|p| p.severity == Severity::Error)
            .count()
    }
}

/// The sections of a file in the order Maya writes and reads them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Section {
    References,
    Requirements,
    Units,
    FileInfo,
    Nodes,
    Disconnections,
    Connections,
    Metadata,
}

impl Section {
    fn of(command: Command) -> Option<Section> {
        Some(match command {
            Command::File => Section::References,
            Command::Requires => Section::Requirements,
            Command::CurrentUnit => Section::Units,
            Command::FileInfo => Section::FileInfo,
            Command::CreateNode
            | Command::Rename
            | Command::SetAttr
            | Command::AddAttr
            | Command::Parent
            | Command::Select
            | Command::LockNode
            | Command::Instanceable => Section::Nodes,
            Command::DisconnectAttr => Section::Disconnections,
            Command::ConnectAttr | Command::Relationship => Section::Connections,
            Command::ApplyMetadata => Section::Metadata,
            // Structures are declared wherever convenient before their metadata.
            Command::DataStructure | Command::Other => return None,
        })
    }

    fn name(self) -> &'static str {
        match self {
            Section::References => "file references",
            Section::Requirements => "requirements (requires)",
            Section::Units => "units (currentUnit)",
            Section::FileInfo => "file information (fileInfo)",
            Section::Nodes => "nodes, attributes and parenting",
            Section::Disconnections => "disconnections",
            Section::Connections => "connections",
            Section::Metadata => "metadata (applyMetadata)",
        }
    }
}

/// Nodes every Maya scene has; files name some of them without the root `:`.
const DEFAULT_NODES: &[&str] = &[
    "persp",
    "perspShape",
    "top",
    "topShape",
    "front",
    "frontShape",
    "side",
    "sideShape",
    "time1",
    "sequenceManager1",
    "hardwareRenderingGlobals",
    "renderPartition",
    "renderGlobalsList1",
    "defaultLightList1",
    "defaultShaderList1",
    "postProcessList1",
    "defaultRenderUtilityList1",
    "defaultRenderingList1",
    "lightList1",
    "defaultTextureList1",
    "initialShadingGroup",
    "initialParticleSE",
    "initialMaterialInfo",
    "defaultLightSet",
    "defaultObjectSet",
    "defaultRenderGlobals",
    "defaultRenderQuality",
    "defaultResolution",
    "defaultHardwareRenderGlobals",
    "defaultColorMgtGlobals",
    "hardwareRenderGlobals",
    "lambert1",
    "standardSurface1",
    "particleCloud1",
    "shaderGlow1",
    "strokeGlobals",
    "ikSystem",
    "characterPartition",
    "defaultViewColorManager",
    "dof1",
    "globalCacheControl",
    "lightLinker1",
    "defaultLayer",
    "defaultRenderLayer",
    "layerManager",
    "renderLayerManager",
    "displayLayerManager",
    "poseInterpolatorManager",
    "shapeEditorManager",
    "defaultArnoldRenderOptions",
    "defaultArnoldFilter",
    "defaultArnoldDriver",
    "defaultArnoldDisplayDriver",
];

/// Positional arguments kept per statement while checking (the rest are counted).
pub const KEPT_ARGUMENTS: usize = 4096;

/// Values per element of a numeric type, for the array-size check.
fn arity(type_name: &str) -> Option<u64> {
    Some(match type_name {
        "bool" | "byte" | "char" | "short" | "long" | "int" | "enum" | "float" | "double"
        | "doubleLinear" | "doubleAngle" | "floatLinear" | "floatAngle" | "time" => 1,
        "float2" | "double2" | "long2" | "short2" => 2,
        "float3" | "double3" | "long3" | "short3" | "reflectance" | "spectrum" => 3,
        "double4" => 4,
        _ => return None,
    })
}

/// `.a.b[3:10]` -> (`b`, 8 elements): the last attribute name and its index range.
fn plug_range(plug: &[u8]) -> Option<(&[u8], u64)> {
    let open = memchr::memrchr(b'[', plug)?;
    if plug.last() != Some(&b']') {
        return None;
    }
    let inside = std::str::from_utf8(&plug[open + 1..plug.len() - 1]).ok()?;
    let (a, b) = inside.split_once(':')?;
    let (a, b): (u64, u64) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
    if b < a {
        return None;
    }
    let name_start = plug[..open]
        .iter()
        .rposition(|&c| c == b'.' || c == b']')
        .map_or(0, |i| i + 1);
    Some((&plug[name_start..open], b - a + 1))
}

/// A node name: borrowed from the document unless escapes had to be resolved.
type Name<'d> = Cow<'d, [u8]>;

struct Checker<'d> {
    doc: &'d Document,
    problems: Vec<Diagnostic>,
    limit: usize,
    /// Leaf names of nodes created so far.
    created: FxHashSet<Name<'d>>,
    /// (parent as written, leaf) of every createNode, for duplicates.
    dag: FxHashMap<(Name<'d>, Name<'d>), u32>,
    /// Namespaces and prefixes of references.
    namespaces: Vec<Vec<u8>>,
    prefixes: Vec<Vec<u8>>,
    /// A reference merges into the root namespace: any name may come from it.
    open_reference: bool,
    defaults: FxHashSet<&'static [u8]>,
    highest: Option<(Section, u32)>,
    has_context: bool,
    /// Script nodes so far, and the one `setAttr ".a"` statements now act on.
    scripts: Vec<Script>,
    current_script: Option<usize>,
    /// Type of the current node (createNode's), when known.
    node_type: Option<Name<'d>>,
}

/// A script node as its statements describe it.
struct Script {
    name: String,
    location: Location,
    /// `.st` (scriptType) and `.stp` (sourceType: 0 MEL, 1 Python).
    timing: i64,
    language: i64,
    /// Whether `.b` / `.a` hold code.
    before: bool,
    after: bool,
}

impl Script {
    fn diagnostic(&self) -> Diagnostic {
        use crate::value::script::ScriptTiming as T;
        let timing = T::from_code(self.timing);
        let when = match timing {
            T::Demand => "only when run explicitly (scriptType 0, demand)",
            T::OpenClose => "on open and close, batch mode included (scriptType 1)",
            T::GuiOpenClose => "on open and close in the GUI (scriptType 2)",
            T::UiConfiguration => "on open, as UI configuration (scriptType 3)",
            T::ElfUiConfiguration => "on open, as ELF UI configuration (scriptType 4)",
            T::SoftwareRender => "on open and close, and for software renders (scriptType 5)",
            T::SceneConfiguration => "on open, as scene configuration (scriptType 6)",
            T::TimeChanged => "whenever the time changes (scriptType 7)",
            T::Other(_) => "at a time no Maya version documents",
        };
        let language = if self.language == 1 { "Python" } else { "MEL" };
        let code = match (self.before, self.after) {
            (true, true) => "before and after code",
            (true, false) => "before code",
            (false, true) => "after code",
            (false, false) => "no code",
        };
        let message = format!(
            "script node \"{}\": {language}, {code}; Maya would run it {when} (mayaio never runs it)",
            self.name
        );
        Diagnostic::new(
            Severity::Info,
            Code::ScriptNode,
            self.location.clone(),
            message,
        )
    }
}

/// Leaf of a DAG path (`|a|b` -> `b`).
fn leaf(name: &[u8]) -> &[u8] {
    name.rsplit(|&b| b == b'|').next().unwrap_or(name)
}

/// [`leaf`] of a name, still borrowed when the name is.
fn leaf_of(name: Name<'_>) -> Name<'_> {
    match name {
        Cow::Borrowed(b) => Cow::Borrowed(leaf(b)),
        Cow::Owned(v) => Cow::Owned(leaf(&v).to_vec()),
    }
}

/// The node part of a plug (`a|b.t[0]` -> `a|b`).
fn plug_node(plug: &[u8]) -> &[u8] {
    match memchr::memchr(b'.', plug) {
        Some(i) => &plug[..i],
        None => plug,
    }
}

/// Whether a value holds more than blanks once unescaped. A string piece whose first
/// non-blank byte is not an escape answers at once: a script's code (often a long
/// concatenation) is not unescaped just for this.
fn has_text(value: &super::parse::Arg<'_>) -> bool {
    if !value.is_string() {
        return !value.raw.trim_ascii().is_empty();
    }
    value.pieces().any(
        |inner| match inner.iter().find(|b| !b.is_ascii_whitespace()) {
            None => false,
            Some(&b) if b != b'\\' => true,
            Some(_) => {
                let mut out = Vec::new();
                super::text::unescape_into_in(inner, &mut out, value.code_page);
                !out.trim_ascii().is_empty()
            }
        },
    )
}

/// Positional arguments the checks look at, per command: setAttr needs its plug and first
/// value (the rest are only counted, at scan speed); the others are small statements whose
/// arguments are all names.
fn kept_arguments(command: Command) -> usize {
    match command {
        Command::SetAttr => 2,
        _ => KEPT_ARGUMENTS,
    }
}

/// A statement parsed for the checks (see [`kept_arguments`]) and its positional count, as
/// the checks read it (borrowed from the reused scratch parse).
type CheckParseRef<'p, 'd> = Result<(&'p Parsed<'d>, usize), &'p crate::Error>;

impl<'d> Checker<'d> {
    fn push(&mut self, d: Diagnostic) {
        if self.problems.len() < self.limit {
            self.problems.push(d);
        } else if self.problems.len() == self.limit {
            let location = d.location.clone();
            self.problems.push(Diagnostic::new(
                Severity::Warning,
                Code::TooManyProblems,
                location,
                format!("stopped reporting after {} problems", self.limit),
            ));
        }
    }

    /// [`Checker::push`] that makes the location and message only while they are reported.
    fn report(
        &mut self,
        severity: Severity,
        code: Code,
        location: impl FnOnce() -> Location,
        message: impl FnOnce() -> String,
    ) {
        if self.problems.len() <= self.limit {
            self.push(Diagnostic::new(severity, code, location(), message()));
        }
    }

    fn at(
        &mut self,
        s: &Statement<'_>,
        severity: Severity,
        code: Code,
        message: impl FnOnce() -> String,
    ) {
        self.report(severity, code, || s.location(), message);
    }

    fn exists(&self, name: &[u8]) -> bool {
        if name.is_empty() || name.starts_with(b":") || name.starts_with(b"|:") {
            return true;
        }
        let l = leaf(name);
        if self.created.contains(l) || self.defaults.contains(l) {
            return true;
        }
        if self.open_reference {
            return true;
        }
        let l_stripped = l.strip_prefix(b":").unwrap_or(l);
        if let Some(colon) = memchr::memrchr(b':', l_stripped) {
            let ns = &l_stripped[..colon];
            let inside = |n: &[u8]| {
                ns.strip_prefix(n)
                    .is_some_and(|rest| rest.is_empty() || rest.starts_with(b":"))
            };
            if self.namespaces.iter().any(|n| inside(n)) {
                return true;
            }
        }
        self.prefixes.iter().any(|p| l.starts_with(p))
    }

    fn require(&mut self, s: &Statement<'_>, name: &[u8], role: &str) {
        if !self.exists(name) {
            let msg = || {
                format!(
                    "{} uses {role} \"{}\" before any createNode or file reference provides it",
                    s.command(),
                    String::from_utf8_lossy(name)
                )
            };
            self.at(s, Severity::Error, Code::UsedBeforeCreated, msg);
        }
    }

    fn statement(&mut self, s: Statement<'d>, parse: CheckParseRef<'_, 'd>) {
        let command = s.command();
        if !s.is_complete() {
            return; // already reported as a broken end of input
        }
        let (parsed, positional) = match parse {
            Ok(p) => p,
            Err(e) => {
                let (location, message) = match e {
                    crate::Error::Format(f) => (
                        f.location.clone(),
                        format!("expected {}, found {}", f.expected, f.found),
                    ),
                    other => (s.location(), other.to_string()),
                };
                self.push(Diagnostic::new(
                    Severity::Error,
                    Code::Syntax,
                    location,
                    message,
                ));
                return;
            }
        };
        if command == Command::Other {
            let msg = || {
                format!(
                    "`{}` is not part of the Maya ASCII grammar: Maya would execute it as MEL when opening the file",
                    String::from_utf8_lossy(parsed.word)
                )
            };
            self.at(&s, Severity::Error, Code::UnknownCommand, msg);
            return;
        }
        for f in parsed.unknown_flags() {
            let msg = || {
                format!(
                    "{command} has no flag -{} (kept as a flag without arguments)",
                    String::from_utf8_lossy(f.name)
                )
            };
            let loc = || s.location_of(f.span.start);
            self.report(Severity::Warning, Code::UnknownFlag, loc, msg);
        }
        if let Some(section) = Section::of(command) {
            match self.highest {
                Some((high, line)) if section < high => {
                    let msg = || {
                        format!(
                            "{command} belongs to the {} section, which comes before the {} section (already started at line {line})",
                            section.name(),
                            high.name()
                        )
                    };
                    self.at(&s, Severity::Warning, Code::SectionOrder, msg);
                }
                Some((high, _)) if section == high => {}
                _ => self.highest = Some((section, s.line().unwrap_or(0))),
            }
        }
        let arg = |i: usize| parsed.args.get(i).map(|a| a.bytes());
        match command {
            Command::File if parsed.has_flag("r") || parsed.has_flag("rdi") => match parsed
                .flag_value("ns")
                .map(|a| a.bytes().into_owned())
            {
                Some(ns) if ns.as_slice() == b":" || ns.is_empty() => self.open_reference = true,
                Some(ns) => self
                    .namespaces
                    .push(ns.strip_prefix(b":").unwrap_or(&ns).to_vec()),
                None => match parsed.flag_value("rpr").map(|a| a.bytes().into_owned()) {
                    Some(p) => {
                        let mut p = p;
                        p.push(b'_');
                        self.prefixes.push(p);
                    }
                    None => self.open_reference = true,
                },
            },
            Command::CreateNode => {
                self.has_context = true;
                self.current_script = None;
                let name = parsed.flag_value("n").map(|a| a.bytes());
                let node_type = arg(0);
                if node_type.as_deref() == Some(b"script".as_slice()) {
                    self.scripts.push(Script {
                        name: self
                            .doc
                            .encoding()
                            .decode(name.as_deref().unwrap_or_default())
                            .0
                            .into_owned(),
                        location: s.location(),
                        timing: 0,
                        language: 0,
                        before: false,
                        after: false,
                    });
                    self.current_script = Some(self.scripts.len() - 1);
                }
                self.node_type = node_type;
                let parent = parsed.flag_value("p").map(|a| a.bytes());
                if let Some(p) = &parent {
                    self.require(&s, p, "parent");
                }
                if let Some(name) = name {
                    let leaf = leaf_of(name.clone());
                    let key = (parent.unwrap_or_default(), leaf.clone());
                    if let Some(&line) = self.dag.get(&key) {
                        let msg = || {
                            format!(
                                "a node named \"{}\" was already created at this DAG level (line {line})",
                                String::from_utf8_lossy(&name)
                            )
                        };
                        self.at(&s, Severity::Error, Code::DuplicateName, msg);
                    } else {
                        self.dag.insert(key, s.line().unwrap_or(0));
                    }
                    self.created.insert(leaf);
                }
            }
            Command::Select => {
                self.has_context = true;
                self.current_script = None;
                self.node_type = None;
                for a in &parsed.args {
                    self.require(&s, &a.bytes(), "node");
                }
            }
            Command::Rename if !parsed.has_flag("uid") => {
                if parsed.args.len() >= 2 {
                    if let (Some(old), Some(new)) = (arg(0), arg(1)) {
                        self.require(&s, &old, "node");
                        self.created.insert(leaf_of(new));
                    }
                } else if !self.has_context {
                    self.no_context(&s);
                }
            }
            Command::SetAttr | Command::AddAttr => {
                if command == Command::SetAttr {
                    self.script_attr(parsed);
                }
                let target = if command == Command::SetAttr {
                    arg(0)
                } else {
                    parsed.args.last().map(|a| a.bytes())
                };
                if command == Command::SetAttr {
                    if let Some(t) = &target {
                        self.array_size(&s, parsed, t, positional);
                    }
                }
                match target {
                    Some(t) if command == Command::SetAttr && !t.starts_with(b".") => {
                        self.require(&s, plug_node(&t), "node")
                    }
                    Some(t) if command == Command::AddAttr => {
                        self.require(&s, plug_node(&t), "node")
                    }
                    _ if !self.has_context => self.no_context(&s),
                    _ => {}
                }
            }
            Command::ConnectAttr | Command::DisconnectAttr => {
                for a in parsed.args.iter().take(2) {
                    self.require(&s, plug_node(&a.bytes()), "node");
                }
            }
            Command::Relationship => {
                for a in parsed.args.iter().skip(1) {
                    self.require(&s, plug_node(&a.bytes()), "node");
                }
            }
            Command::Parent => {
                for a in &parsed.args {
                    self.require(&s, &a.bytes(), "node");
                }
            }
            Command::LockNode | Command::Instanceable => {
                if parsed.args.is_empty() && !self.has_context {
                    self.no_context(&s);
                }
                for a in &parsed.args {
                    self.require(&s, &a.bytes(), "node");
                }
            }
            _ => {}
        }
    }

    /// A `setAttr ".st" 1;` (`.stp`, `.b`, `.a`) on the current script node.
    fn script_attr(&mut self, parsed: &Parsed<'_>) {
        let Some(script) = self.current_script.and_then(|i| self.scripts.get_mut(i)) else {
            return;
        };
        let (Some(attr), Some(value)) = (parsed.args.first(), parsed.args.get(1)) else {
            return;
        };
        let number = || {
            String::from_utf8_lossy(&value.bytes())
                .trim()
                .parse::<f64>()
                .ok()
                .map(|v| v as i64)
        };
        match attr.bytes().as_ref() {
            b".st" | b".scriptType" => script.timing = number().unwrap_or(script.timing),
            b".stp" | b".sourceType" => script.language = number().unwrap_or(script.language),
            b".b" | b".before" => script.before = has_text(value),
            b".a" | b".after" => script.after = has_text(value),
            _ => {}
        }
    }

    /// A setAttr of an index range holds exactly elements x arity values.
    fn array_size(
        &mut self,
        s: &Statement<'_>,
        parsed: &Parsed<'_>,
        plug: &[u8],
        positional: usize,
    ) {
        let values = positional.saturating_sub(1) as u64;
        let Some((attr, elements)) = plug_range(plug) else {
            return;
        };
        if values == 0 {
            return;
        }
        let type_name = match parsed.flag_value("type") {
            Some(t) => Some(String::from_utf8_lossy(&t.bytes()).into_owned()),
            None => {
                let (Some(Ok(node_type)), Ok(attr)) = (
                    self.node_type.as_deref().map(std::str::from_utf8),
                    std::str::from_utf8(attr),
                ) else {
                    return;
                };
                super::schema::Schema::builtin()
                    .attribute(node_type, attr)
                    .map(|d| d.type_name.clone())
            }
        };
        let Some(per) = type_name.as_deref().and_then(arity) else {
            return;
        };
        let expected = elements.saturating_mul(per);
        if values != expected {
            let msg = || {
                format!(
                    "setAttr \"{}\" holds {values} values; {elements} elements of {} need {expected}",
                    String::from_utf8_lossy(plug),
                    type_name.unwrap_or_default()
                )
            };
            self.at(s, Severity::Error, Code::ArraySize, msg);
        }
    }

    fn no_context(&mut self, s: &Statement<'_>) {
        let msg = || {
            format!(
                "{} acts on the current node, but no createNode or select came before it",
                s.command()
            )
        };
        self.at(s, Severity::Error, Code::NoCurrentNode, msg);
    }
}

/// Checks a document; never fails, reports instead.
pub fn check(doc: &Document) -> CheckReport {
    let header = doc.header();
    let mut checker = Checker {
        doc,
        problems: doc.problems().to_vec(),
        limit: 1000,
        // Sized once from the scan's node statements (no rehash while checking).
        created: FxHashSet::with_capacity_and_hasher(
            doc.node_statement_count(),
            Default::default(),
        ),
        dag: FxHashMap::with_capacity_and_hasher(doc.node_statement_count(), Default::default()),
        namespaces: Vec::new(),
        prefixes: Vec::new(),
        open_reference: false,
        defaults: DEFAULT_NODES.iter().map(|n| n.as_bytes()).collect(),
        highest: None,
        has_context: false,
        scripts: Vec::new(),
        current_script: None,
        node_type: None,
    };
    let mut location = Location::text(0, 1, 1);
    location.source = doc.name().map(str::to_string);
    if !header.has_signature {
        checker.push(Diagnostic::new(
            Severity::Error,
            Code::MissingSignature,
            location.clone(),
            "a Maya ASCII file must start with the six bytes \"//Maya\"".to_string(),
        ));
    }
    if let Some(c) = &header.codeset {
        if encoding_for_codeset(c).is_none() {
            checker.push(Diagnostic::new(
                Severity::Warning,
                Code::UnknownCodeset,
                location,
                format!("codeset \"{c}\" is not known; strings are decoded as UTF-8"),
            ));
        }
    }
    // One parse reused for every statement: no allocation per statement. On one thread:
    // parsing chunks on the others while this one checked (b73939b) took 28% more
    // instructions (a parse allocated per statement, freed on another thread) and was
    // slower on 2 cores (`cli check big100` 963 ms against 858 ms of the pre-refactor build,
    // idle; one thread: 0.40x its instructions).
    let mut scratch = Parsed::empty(&[]);
    let cp = doc.code_page();
    for s in doc.statements() {
        let parse = s
            .parse_capped_into_in(kept_arguments(s.command()), cp, &mut scratch)
            .map(|n| (&scratch, n));
        checker.statement(s, parse.as_ref().map(|&(p, n)| (p, n)));
    }
    for d in std::mem::take(&mut checker.scripts)
        .iter()
        .map(Script::diagnostic)
    {
        checker.push(d);
    }
    CheckReport {
        statements: doc.len() as u64,
        version: header.version.clone(),
        codeset: header.codeset.clone(),
        problems: checker.problems,
    }
}

/// Reads leniently and checks; a file that cannot be read at all gives one problem.
pub fn check_bytes(data: crate::io::Data, name: &str) -> CheckReport {
    match Document::parse_lenient(data) {
        Ok(doc) => check(&doc.with_name(name)),
        Err(e) => {
            let mut location = e.location().cloned().unwrap_or_default();
            location.source.get_or_insert_with(|| name.to_string());
            CheckReport {
                statements: 0,
                version: None,
                codeset: None,
                problems: vec![Diagnostic::new(
                    Severity::Error,
                    Code::Unreadable,
                    location,
                    e.to_string(),
                )],
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn codes(text: &str) -> Vec<Code> {
        let doc = Document::parse_lenient(text.as_bytes().to_vec()).unwrap();
        check(&doc).problems.iter().map(|p| p.code).collect()
    }

    /// Issue 15: `check` says which script nodes a scene holds, with when they run and
    /// their language (info: the file is fine).
    #[test]
    fn script_nodes_are_reported_with_trigger_and_language() {
        let text = "//Maya ASCII 2024 scene\nrequires maya \"2024\";\ncreateNode script -n \"uiConfigurationScriptNode\";\n\trename -uid \"X\";\n\tsetAttr \".b\" -type \"string\" (\"// ui\\n\" + \"x;\");\n\tsetAttr \".st\" 3;\ncreateNode script -n \"vaccine_gene\";\n\tsetAttr \".b\" -type \"string\" \"import os\";\n\tsetAttr \".st\" 1;\n\tsetAttr \".stp\" 1;\ncreateNode script -n \"empty\";\ncreateNode transform -n \"a\";\n\tsetAttr \".st\" 7;\n";
        let doc = Document::parse_lenient(text.as_bytes().to_vec()).unwrap();
        let report = check(&doc);
        assert!(report.is_valid());
        let scripts: Vec<&Diagnostic> = report
            .problems
            .iter()
            .filter(|p| p.code == Code::ScriptNode)
            .collect();
        assert_eq!(scripts.len(), 3, "{:?}", report.problems);
        assert!(scripts.iter().all(|p| p.severity == Severity::Info));
        let m: Vec<&str> = scripts.iter().map(|p| p.message.as_str()).collect();
        assert!(
            m[0].contains("uiConfigurationScriptNode") && m[0].contains("MEL"),
            "{}",
            m[0]
        );
        assert!(
            m[0].contains("scriptType 3") && m[0].contains("before code"),
            "{}",
            m[0]
        );
        assert!(
            m[1].contains("Python") && m[1].contains("batch mode"),
            "{}",
            m[1]
        );
        assert!(
            m[2].contains("no code") && m[2].contains("demand"),
            "{}",
            m[2]
        );
        assert_eq!(scripts[1].location.line, Some(7));
        // The transform's `.st` is not a script's.
        assert!(!m.iter().any(|m| m.contains("scriptType 7")));
    }

    #[test]
    fn a_clean_file_has_no_problems() {
        let text = "//Maya ASCII 2024 scene\n//Codeset: UTF-8\nrequires maya \"2024\";\ncurrentUnit -l centimeter;\nfileInfo \"a\" \"b\";\ncreateNode transform -n \"a\";\n\tsetAttr \".t\" -type \"double3\" 1 2 3 ;\ncreateNode mesh -n \"s\" -p \"a\";\nselect -ne :time1;\n\tsetAttr \".o\" 1;\nconnectAttr \"a.t\" \"s.x\";\nconnectAttr \":time1.o\" \"persp.t\" -na;\n";
        assert_eq!(codes(text), Vec::<&str>::new());
    }

    #[test]
    fn finds_each_kind_of_problem() {
        let text = "// no signature\ncreateNode transform -n \"a\";\ncreateNode transform -n \"a\";\nrequires maya \"2024\";\nconnectAttr \"b.t\" \"a.t\";\npython(\"import os\");\nsetAttr -zz \".v\" 1;\nsetAttr \".v\" (1 + 2);\nsetAttr \".v\" \"open";
        let got = codes(text);
        for want in [
            Code::MissingSignature,
            Code::DuplicateName,
            Code::SectionOrder,
            Code::UsedBeforeCreated,
            Code::UnknownCommand,
            Code::UnknownFlag,
            Code::Syntax,
            Code::UnexpectedEnd,
        ] {
            assert!(got.contains(&want), "{want} not in {got:?}");
        }
        assert_eq!(
            codes("//Maya\nsetAttr \".v\" 1;\n"),
            vec![Code::NoCurrentNode]
        );
    }

    #[test]
    fn references_provide_namespaced_nodes() {
        let text = "//Maya ASCII 2024 scene\nfile -r -ns \"rig\" -rfn \"rigRN\" \"rig.ma\";\nconnectAttr \"rig:a.t\" \"rig:sub:b.t\";\nconnectAttr \"other:a.t\" \"x.t\";\n";
        let got = codes(text);
        assert_eq!(got, vec![Code::UsedBeforeCreated, Code::UsedBeforeCreated]);
    }

    #[test]
    fn index_ranges_hold_elements_times_arity_values() {
        let head = "//Maya ASCII 2024 scene\ncreateNode mesh -n \"m\";\n";
        let ok = format!("{head}\tsetAttr -s 2 \".vt[0:1]\" 1 2 3 4 5 6;\n");
        assert!(!codes(&ok).contains(&Code::ArraySize), "{:?}", codes(&ok));
        let bad = format!("{head}\tsetAttr -s 2 \".vt[0:1]\" 1 2 3 4 5 6 7 8 9;\n");
        assert!(codes(&bad).contains(&Code::ArraySize), "{:?}", codes(&bad));
        let typed = "//Maya\ncreateNode transform -n \"t\";\n\tsetAttr \".x[0:1]\" -type \"double2\" 1 2 3;\n";
        assert!(codes(typed).contains(&Code::ArraySize));
    }

    #[test]
    fn a_huge_statement_is_checked_in_bounded_memory() {
        let n = 200_000;
        let mut text = String::from(
            "//Maya ASCII 2024 scene\ncreateNode mesh -n \"m\";\n\tsetAttr \".vt[0:99]\"",
        );
        for _ in 0..n {
            text.push_str(" 0");
        }
        text.push_str(";\n");
        let doc = Document::parse_lenient(text.clone().into_bytes()).unwrap();
        let s = doc.statements().nth(1).unwrap();
        let (parsed, total) = s.parse_capped(KEPT_ARGUMENTS).unwrap();
        assert_eq!(total, n + 1);
        assert_eq!(
            parsed.args.len(),
            KEPT_ARGUMENTS,
            "arguments past the cap are counted, not kept"
        );
        // 100 float3 elements need 300 values, not 200,000.
        assert!(codes(&text).contains(&Code::ArraySize));
    }
}
