//! `attributes` evidence for node type ids: which known node type a type id is, from the
//! attributes its nodes set.
//!
//! Every attribute chunk of a node names its attribute (the plug's first name: `cr` of
//! `cr`, `ktv` of `ktv[0].kv`). Over every node of one id in a set of files, a type
//! *fits* when the schema resolves each of those names on it (inherited attributes
//! included, dynamic ones the nodes define with `addAttr` left out). An id is named only
//! when exactly one concrete schema type fits that no other id of the table already names,
//! and at least one attribute the nodes set is that type's own: introduced by the type or
//! by an ancestor no other concrete type derives from. Anything else stays unknown, with
//! its candidates listed. Agreement of the default-name stems (`locatorShape1`) and of the
//! DAG structure (a shape type whose nodes all sit under transforms) is recorded beside
//! the verdict, never used alone.
//!
//! This is the one reading of that rule: `examples/type_id_evidence.rs` regenerates
//! `data/binary/node-type-ids.json` with it, and the corpus test checks every shipped
//! `attributes` entry with it.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use crate::binary::file::{MbFile, NodeKind};
use crate::binary::value::ChunkKind;
use crate::schema::Schema;

use super::TypeIds;

/// What the nodes of one type id set, over every file added.
#[derive(Debug, Clone, Default)]
pub struct IdObservation {
    pub nodes: usize,
    /// File labels the nodes are in.
    pub files: BTreeSet<String>,
    /// Attribute first name -> the chunk tags that set it.
    pub attributes: BTreeMap<String, BTreeSet<String>>,
    /// Default-name stems (the name without its trailing digits) -> node count.
    pub stems: BTreeMap<String, usize>,
    /// Node names (the last path element, namespace left out) -> node count.
    pub names: BTreeMap<String, usize>,
    /// Parent node type (`(none)` at the root, `(unknown)` for an unnamed id or parent
    /// not found) -> node count.
    pub parents: BTreeMap<String, usize>,
}

/// Observations of the ids a filter selects, over a set of files.
#[derive(Debug, Clone, Default)]
pub struct Observations {
    pub by_id: BTreeMap<[u8; 4], IdObservation>,
    /// For every file holding a selected node: every created node's id and name (what the
    /// `default-name-unique` rule checks a name against).
    pub file_names: BTreeMap<String, Vec<([u8; 4], String)>>,
}

/// A node name's last path element without its namespace (`|a|ns:b` -> `b`).
fn short(name: &str) -> &str {
    name.rsplit(['|', ':']).next().unwrap_or(name)
}

/// A name without its trailing digits (`nurbsSphereShape12` -> `nurbsSphereShape`).
pub fn stem(name: &str) -> &str {
    short(name).trim_end_matches(|c: char| c.is_ascii_digit())
}

/// The type names a Maya default node name can come from (Maya names a new node after its
/// type and a number, a shape after its transform + `Shape` + a number): every split of
/// the trailing digits (`mib_bump_map21` -> `mib_bump_map2`, `mib_bump_map`), and for
/// `<x>Shape<n>` also `<x>`. Empty for a name without a trailing number or with digits only.
pub fn default_name_types(name: &str) -> Vec<String> {
    let name = short(name);
    let start = stem(name).len();
    let mut out = Vec::new();
    for cut in (start..name.len()).filter(|_| start > 0) {
        let t = &name[..cut];
        out.push(t.to_string());
        if let Some(x) = t.strip_suffix("Shape").filter(|x| !x.is_empty()) {
            out.push(x.to_string());
        }
    }
    out
}

/// An attribute chunk plug's first name (`.ktv[0].kv` -> `ktv`).
fn first_name(plug: &[u8]) -> String {
    let plug = plug.strip_prefix(b".").unwrap_or(plug);
    let end = plug
        .iter()
        .position(|&b| b == b'.' || b == b'[')
        .unwrap_or(plug.len());
    crate::binary::file::latin1(&plug[..end])
}

impl Observations {
    /// Adds the created nodes of `file` whose id `select` picks; `types` names the parents.
    pub fn add_file(
        &mut self,
        label: &str,
        file: &MbFile<'_>,
        types: &TypeIds,
        select: impl Fn([u8; 4]) -> bool,
    ) {
        let mut by_name: HashMap<&[u8], [u8; 4]> = HashMap::new();
        let mut names = Vec::new();
        for n in &file.nodes {
            if n.kind == NodeKind::Created {
                by_name.entry(n.name()).or_insert(n.type_id.0);
                names.push((n.type_id.0, short(&n.name_text()).to_string()));
            }
        }
        if names.iter().any(|(id, _)| select(*id)) {
            self.file_names.insert(label.to_string(), names);
        }
        for node in &file.nodes {
            if node.kind != NodeKind::Created || !select(node.type_id.0) {
                continue;
            }
            let o = self.by_id.entry(node.type_id.0).or_default();
            o.nodes += 1;
            o.files.insert(label.to_string());
            let name = node.name_text();
            *o.stems.entry(stem(&name).to_string()).or_default() += 1;
            *o.names.entry(short(&name).to_string()).or_default() += 1;
            let parent = match node.parent() {
                None => "(none)".to_string(),
                Some(p) => {
                    let last = p.rsplit(|&b| b == b'|').next().unwrap_or(p);
                    by_name
                        .get(last)
                        .and_then(|id| types.name(crate::iff::Tag(*id)))
                        .unwrap_or("(unknown)")
                        .to_string()
                }
            };
            *o.parents.entry(parent).or_default() += 1;
            let mut dynamic: BTreeSet<String> = BTreeSet::new();
            let mut set: Vec<(String, String)> = Vec::new();
            for c in file.chunks(node) {
                if c.kind() == ChunkKind::Definition {
                    let data = crate::binary::edit::attr_data(c.plug, c.flags, c.payload);
                    if let Some(a) = crate::binary::attr_def::parse(&data) {
                        dynamic.insert(crate::binary::file::latin1(&a.long_name));
                        dynamic.insert(crate::binary::file::latin1(&a.short_name));
                    }
                    continue;
                }
                set.push((first_name(c.plug), c.tag.text()));
            }
            for (attr, tag) in set {
                if !attr.is_empty() && !dynamic.contains(&attr) {
                    o.attributes.entry(attr).or_default().insert(tag);
                }
            }
        }
    }
}

/// What the evidence says about one id.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Exactly one type fits: the rule that names it (`attributes`, `default-name-unique`),
    /// its name, the attributes set that are its own (`attributes`), and what else agrees
    /// (`default-name`, `structure`).
    Named {
        rule: &'static str,
        name: String,
        own: Vec<String>,
        agrees: Vec<&'static str>,
    },
    /// Several types fit (or one without an own attribute): the candidates.
    Ambiguous { candidates: Vec<String> },
    /// No type fits: the attribute names no free concrete type has all of.
    NoCandidate,
}

impl Verdict {
    /// The `evidence` value of a named entry (`attributes`, `attributes+default-name` ...).
    pub fn evidence(&self) -> Option<String> {
        match self {
            Verdict::Named { rule, agrees, .. } => {
                let mut s = String::from(*rule);
                for a in agrees {
                    s.push('+');
                    s.push_str(a);
                }
                Some(s)
            }
            _ => None,
        }
    }
}

/// The type that introduces attribute `name` on `node_type` (itself or an ancestor).
fn owner<'s>(schema: &'s Schema, node_type: &'s str, name: &str) -> Option<&'s str> {
    schema.type_chain(node_type).into_iter().find(|t| {
        schema
            .node_type(t)
            .is_some_and(|nt| nt.attributes.iter().any(|a| a.is_named(name)))
    })
}

/// Applies the rule to one id's observations. `taken`: type names other ids of the table
/// already have (a type has one id).
pub fn decide(obs: &IdObservation, schema: &Schema, taken: &BTreeSet<String>) -> Verdict {
    let concrete: Vec<&str> = schema
        .node_types()
        .filter(|t| !t.is_abstract)
        .map(|t| t.name.as_str())
        .collect();
    let fits = |t: &str| obs.attributes.keys().all(|a| owner(schema, t, a).is_some());
    let candidates: Vec<&str> = concrete
        .iter()
        .copied()
        .filter(|t| !taken.contains(*t) && fits(t))
        .collect();
    let [only] = candidates[..] else {
        if candidates.is_empty() {
            return Verdict::NoCandidate;
        }
        return Verdict::Ambiguous {
            candidates: candidates.iter().map(|s| s.to_string()).collect(),
        };
    };
    // Own: introduced by `only`, or by an ancestor under which no other concrete type lies.
    let own: Vec<String> = obs
        .attributes
        .keys()
        .filter(|a| {
            owner(schema, only, a)
                .is_some_and(|d| concrete.iter().all(|t| *t == only || !schema.is_a(t, d)))
        })
        .cloned()
        .collect();
    if own.is_empty() {
        return Verdict::Ambiguous {
            candidates: vec![only.to_string()],
        };
    }
    let mut agrees = Vec::new();
    if stems_agree(obs, only) {
        agrees.push("default-name");
    }
    if structure_agrees(obs, schema, only) {
        agrees.push("structure");
    }
    Verdict::Named {
        rule: "attributes",
        name: only.to_string(),
        own,
        agrees,
    }
}

/// True when `name` is a shape type (the schema says so) and every node sits under a
/// transform (DAG structure).
pub fn structure_agrees(obs: &IdObservation, schema: &Schema, name: &str) -> bool {
    schema.is_a(name, "shape") && obs.parents.keys().all(|p| schema.is_a(p, "transform"))
}

/// The type names every node name of an id can come from ([`default_name_types`], over
/// all its node names), sorted.
pub fn name_types(obs: &IdObservation) -> Vec<String> {
    let mut names = obs.names.keys();
    let mut types: BTreeSet<String> = match names.next() {
        Some(n) => default_name_types(n).into_iter().collect(),
        None => BTreeSet::new(),
    };
    for n in names {
        let these: BTreeSet<String> = default_name_types(n).into_iter().collect();
        types.retain(|t| these.contains(t));
    }
    types.into_iter().collect()
}

/// The `default-name-unique` rule, for an id the attributes rule leaves unknown: the
/// concrete schema types no entry names that every node's name can come from
/// ([`default_name_types`]); named only when exactly one is left and, in every file
/// holding the id, no node of another id has a name that can come from it too.
/// `Err` holds the candidates (for the report).
pub fn decide_default_name(
    id: [u8; 4],
    obs: &IdObservation,
    all: &Observations,
    schema: &Schema,
    taken: &BTreeSet<String>,
) -> Result<String, Vec<String>> {
    let free =
        |t: &String| schema.node_type(t).is_some_and(|nt| !nt.is_abstract) && !taken.contains(t);
    let candidates: Vec<String> = name_types(obs).into_iter().filter(free).collect();
    let [only] = &candidates[..] else {
        return Err(candidates);
    };
    let shared = obs.files.iter().any(|f| {
        all.file_names.get(f).is_some_and(|nodes| {
            nodes
                .iter()
                .any(|(other, n)| *other != id && default_name_types(n).contains(only))
        })
    });
    if shared {
        return Err(candidates);
    }
    Ok(only.clone())
}

/// The `detail` text of a named entry: how many nodes in how many files, the own
/// attributes set and the chunk tags that set them (`attributes`), or the node names
/// (`default-name-unique`: no own attributes).
pub fn detail(obs: &IdObservation, own: &[String]) -> String {
    if own.is_empty() {
        let names: Vec<&str> = obs.names.keys().map(String::as_str).collect();
        return format!(
            "{} nodes in {} files named {}; no node of another id there has a name from the type",
            obs.nodes,
            obs.files.len(),
            names.join(" ")
        );
    }
    let own_tags: Vec<String> = own
        .iter()
        .map(|a| {
            let tags: Vec<&str> = obs
                .attributes
                .get(a)
                .map(|t| t.iter().map(String::as_str).collect())
                .unwrap_or_default();
            format!("{a} ({})", tags.join(" "))
        })
        .collect();
    format!(
        "{} nodes in {} files set {} attributes; own: {}",
        obs.nodes,
        obs.files.len(),
        obs.attributes.len(),
        own_tags.join(", ")
    )
}

/// The facts files, each `<source>.tsv` in the facts directory
/// (`examples/type_id_evidence/`); the source is the `evidence` of the entries its facts
/// make. In order: an id or name an earlier file states is not taken from a later one.
pub const FACT_SOURCES: &[&str] = &[
    "mayascenekit",
    "maya-node-list",
    "plugin-source",
    "maya-requires",
];

/// True for an entry this module makes: `attributes...` (the rule) and one of
/// [`FACT_SOURCES`] (the facts files); every other entry is kept as it is.
pub fn is_generated(entry: &serde_json::Value) -> bool {
    entry
        .get("evidence")
        .and_then(|e| e.as_str())
        .is_some_and(|e| {
            e.starts_with("attributes")
                || e.starts_with("default-name-unique")
                || FACT_SOURCES.iter().any(|s| e.starts_with(s))
        })
}

/// The table's `source` line.
pub const SOURCE: &str = "mayaio corpus cross-checks: .mb/.ma pairs (pair), Maya default node names in Maya-written .mb files (default-name), the attribute names nodes set against the node schema (attributes), ../shared/DESIGN.md (design), MayaSceneKit schemas/node_info.yaml (mayascenekit, MIT), yamahigashi/maya-node-list's dump of Maya's node types (maya-node-list), the plug-in sources that register them (plugin-source), the type ids Maya writes in the corpus .mb files' requires records (maya-requires); see README.md";

/// One id -> name fact read from a public source (one of [`FACT_SOURCES`]).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Fact {
    pub id: [u8; 4],
    pub name: String,
    pub plugin: Option<String>,
    /// The facts file it came from: the `evidence` of its entry.
    pub source: String,
}

/// Reads every facts file of [`FACT_SOURCES`] from `dir`, in that order.
pub fn read_facts(dir: &std::path::Path) -> Result<Vec<Fact>, String> {
    let mut out = Vec::new();
    for source in FACT_SOURCES {
        let path = dir.join(format!("{source}.tsv"));
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        out.extend(parse_facts(&text, source).map_err(|e| format!("{}: {e}", path.display()))?);
    }
    Ok(out)
}

/// Parses one facts file: `id<TAB>name[<TAB>plugin]` lines, `#` comments; `source` names
/// the file (its facts' evidence).
pub fn parse_facts(text: &str, source: &str) -> Result<Vec<Fact>, String> {
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.trim_end_matches('\r');
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut cols = line.split('\t');
        let (Some(key), Some(name)) = (cols.next(), cols.next()) else {
            return Err(format!("line {}: expected id<TAB>name", n + 1));
        };
        let id = super::parse_id(key).ok_or_else(|| format!("line {}: id {key:?}", n + 1))?;
        let plugin = cols.next().filter(|p| !p.is_empty()).map(str::to_string);
        out.push(Fact {
            id,
            name: name.to_string(),
            plugin,
            source: source.to_string(),
        });
    }
    Ok(out)
}

/// True when every attribute the nodes set resolves on `name` (the schema knows it).
pub fn fits(obs: &IdObservation, schema: &Schema, name: &str) -> bool {
    schema.knows(name)
        && obs
            .attributes
            .keys()
            .all(|a| owner(schema, name, a).is_some())
}

/// True when every node's default-name stem is `name` or `name` + `Shape`.
pub fn stems_agree(obs: &IdObservation, name: &str) -> bool {
    obs.stems
        .keys()
        .all(|s| s == name || s.strip_suffix("Shape") == Some(name))
}

/// The result of a regeneration.
#[derive(Debug, Clone, Default)]
pub struct Regeneration {
    /// The table file as it should be.
    pub text: String,
    /// What the nodes of every id the kept entries do not name set.
    pub observations: Observations,
    /// The attributes rule over the ids neither kept entries nor facts name.
    pub outcome: Outcome,
    /// Facts written as entries: id -> evidence.
    pub facts_written: BTreeMap<[u8; 4], String>,
    /// Facts that disagree with a kept entry (same id other name, or same name other id).
    pub fact_conflicts: Vec<String>,
    /// Facts a kept entry already states.
    pub facts_agreeing: usize,
}

/// Regenerates the table: keeps every entry not made here, writes the facts whose id and
/// name no kept entry has, then names by the attributes rule the ids still unknown over
/// `files` (label, bytes of a Maya binary scene; files that do not parse are skipped and
/// listed in `skipped`).
pub fn regenerate(
    table_text: &str,
    facts: &[Fact],
    schema: &Schema,
    files: impl IntoIterator<Item = (String, Vec<u8>)>,
    skipped: &mut Vec<String>,
) -> Result<Regeneration, String> {
    let doc: serde_json::Value = serde_json::from_str(table_text).map_err(|e| e.to_string())?;
    let mut kept_doc = doc.clone();
    let types = kept_doc
        .get_mut("types")
        .and_then(|t| t.as_object_mut())
        .ok_or("no \"types\" object")?;
    types.retain(|_, e| !is_generated(e));
    if let Some(o) = kept_doc.as_object_mut() {
        o.insert("source".into(), SOURCE.into());
    }
    let mut base = TypeIds::default();
    base.merge("node-type-ids.json", &kept_doc.to_string())
        .map_err(|e| e.to_string())?;
    let mut out = Regeneration::default();
    // Facts first: they name ids outright.
    let mut written: Vec<&Fact> = Vec::new();
    for f in facts {
        let by_id = base.name(crate::iff::Tag(f.id));
        let by_name = base.id(&f.name);
        // An earlier facts file already states this id or name: the same fact agrees, a
        // different one is a conflict (the earlier file wins).
        let earlier = written
            .iter()
            .find(|w| w.id == f.id || w.name == f.name)
            .copied();
        match (by_id, by_name, earlier) {
            (None, None, None) => written.push(f),
            (None, None, Some(w)) if w.id == f.id && w.name == f.name => out.facts_agreeing += 1,
            (None, None, Some(w)) => out.fact_conflicts.push(format!(
                "{} {} ({}): {} says {} {}",
                key(f.id),
                f.name,
                f.source,
                w.source,
                key(w.id),
                w.name
            )),
            (Some(n), Some(i), _) if n == f.name && i.0 == f.id => out.facts_agreeing += 1,
            _ => out.fact_conflicts.push(format!(
                "{} {}: the table has {} / {}",
                key(f.id),
                f.name,
                by_id.unwrap_or("-"),
                by_name.map(|t| key(t.0)).unwrap_or_else(|| "-".into())
            )),
        }
    }
    let mut with_facts = base.clone();
    let facts_doc = serde_json::json!({
        "format": 1,
        "types": written.iter().map(|f| (key(f.id), serde_json::json!({"name": f.name})))
            .collect::<serde_json::Map<_, _>>(),
    });
    with_facts
        .merge("facts", &facts_doc.to_string())
        .map_err(|e| e.to_string())?;
    for (label, data) in files {
        match crate::binary::MbFile::parse_with(&data, &base) {
            Ok(mb) => out.observations.add_file(&label, &mb, &with_facts, |id| {
                base.name(crate::iff::Tag(id)).is_none()
            }),
            Err(e) => skipped.push(format!("{label}: {e}")),
        }
    }
    let mut unknown = Observations {
        file_names: out.observations.file_names.clone(),
        ..Observations::default()
    };
    for (id, o) in &out.observations.by_id {
        if with_facts.name(crate::iff::Tag(*id)).is_none() {
            unknown.by_id.insert(*id, o.clone());
        }
    }
    out.outcome = decide_all(&unknown, schema, &with_facts);
    let types = kept_doc
        .get_mut("types")
        .and_then(|t| t.as_object_mut())
        .ok_or("no \"types\" object")?;
    for f in written {
        let mut evidence = f.source.clone();
        if let Some(o) = out.observations.by_id.get(&f.id) {
            if fits(o, schema, &f.name) {
                evidence.push_str("+attributes");
            }
            if stems_agree(o, &f.name) {
                evidence.push_str("+default-name");
            }
            if structure_agrees(o, schema, &f.name) {
                evidence.push_str("+structure");
            }
        }
        let mut e = serde_json::Map::new();
        e.insert("name".into(), f.name.clone().into());
        e.insert("evidence".into(), evidence.clone().into());
        if let Some(p) = &f.plugin {
            e.insert("plugin".into(), p.clone().into());
        }
        types.insert(key(f.id), serde_json::Value::Object(e));
        out.facts_written.insert(f.id, evidence);
    }
    for (id, name, own, evidence) in out.outcome.named() {
        let mut e = serde_json::Map::new();
        e.insert("name".into(), name.into());
        e.insert("evidence".into(), evidence.into());
        if let Some(o) = unknown.by_id.get(&id) {
            e.insert("detail".into(), detail(o, own).into());
        }
        types.insert(key(id), serde_json::Value::Object(e));
    }
    out.text = write_doc(&kept_doc)?;
    Ok(out)
}

/// The outcome of applying the rule to every id a base table leaves unknown.
#[derive(Debug, Clone, Default)]
pub struct Outcome {
    /// Id -> verdict, for every observed id.
    pub verdicts: BTreeMap<[u8; 4], Verdict>,
    /// Type names that fit alone for more than one id: those ids are left unknown.
    pub clashes: BTreeMap<String, Vec<[u8; 4]>>,
}

impl Outcome {
    /// The named ids (clashes left out): id -> (name, own attributes, evidence).
    pub fn named(&self) -> impl Iterator<Item = ([u8; 4], &str, &[String], String)> + '_ {
        self.verdicts.iter().filter_map(|(id, v)| match v {
            Verdict::Named { name, own, .. } if !self.clashes.contains_key(name) => {
                Some((*id, name.as_str(), own.as_slice(), v.evidence()?))
            }
            _ => None,
        })
    }
}

/// Decides every observed id against `base` (names it already has are taken).
pub fn decide_all(obs: &Observations, schema: &Schema, base: &TypeIds) -> Outcome {
    let taken: BTreeSet<String> = base_names(base).into_iter().collect();
    let mut out = Outcome::default();
    let mut by_name: BTreeMap<String, Vec<[u8; 4]>> = BTreeMap::new();
    for (id, o) in &obs.by_id {
        let mut v = decide(o, schema, &taken);
        if !matches!(v, Verdict::Named { .. }) {
            if let Ok(name) = decide_default_name(*id, o, obs, schema, &taken) {
                let mut agrees = Vec::new();
                if structure_agrees(o, schema, &name) {
                    agrees.push("structure");
                }
                v = Verdict::Named {
                    rule: "default-name-unique",
                    name,
                    own: Vec::new(),
                    agrees,
                };
            }
        }
        if let Verdict::Named { name, .. } = &v {
            by_name.entry(name.clone()).or_default().push(*id);
        }
        out.verdicts.insert(*id, v);
    }
    out.clashes = by_name
        .into_iter()
        .filter(|(_, ids)| ids.len() > 1)
        .collect();
    out
}

/// Every type name a table has.
fn base_names(table: &TypeIds) -> Vec<String> {
    match &table.owned {
        Some(o) => o.by_name.keys().cloned().collect(),
        None => super::NAMES.iter().map(|n| n.to_string()).collect(),
    }
}

/// An id as the table file keys it: eight lower-case hex digits.
pub fn key(id: [u8; 4]) -> String {
    id.iter().map(|b| format!("{b:02x}")).collect()
}

/// Writes a table document in the shipped layout: one entry a line, keys sorted.
pub fn write_doc(doc: &serde_json::Value) -> Result<String, String> {
    let obj = doc.as_object().ok_or("not an object")?;
    let j = |v: &serde_json::Value| v.to_string();
    let mut s = String::from("{\n");
    for (k, v) in obj {
        if k == "types" {
            continue;
        }
        s.push_str(&format!("  {}: {},\n", j(&k.as_str().into()), j(v)));
    }
    s.push_str("  \"types\": {\n");
    let types = obj
        .get("types")
        .and_then(|t| t.as_object())
        .ok_or("no \"types\" object")?;
    let mut keys: Vec<&String> = types.keys().collect();
    keys.sort();
    for (i, k) in keys.iter().enumerate() {
        let e = types
            .get(*k)
            .and_then(|e| e.as_object())
            .ok_or_else(|| format!("entry {k} is not an object"))?;
        let fields: Vec<String> = e
            .iter()
            .map(|(f, v)| format!("{}: {}", j(&f.as_str().into()), j(v)))
            .collect();
        let comma = if i + 1 < keys.len() { "," } else { "" };
        s.push_str(&format!(
            "    {}: {{{}}}{comma}\n",
            j(&k.as_str().into()),
            fields.join(", ")
        ));
    }
    s.push_str("  }\n}\n");
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_names_give_every_split_of_the_trailing_number() {
        assert_eq!(
            default_name_types("mib_bump_map21"),
            ["mib_bump_map", "mib_bump_map2"]
        );
        assert_eq!(
            default_name_types("|locator1|ns:locatorShape1"),
            ["locatorShape", "locator"]
        );
        assert!(default_name_types("persp").is_empty());
        assert!(default_name_types("12").is_empty());
    }

    /// One file's nodes: id and name.
    type Nodes<'a> = &'a [([u8; 4], &'a str)];

    fn observed(files: &[(&str, Nodes<'_>)]) -> Observations {
        let mut obs = Observations::default();
        for (file, nodes) in files {
            let mut names = Vec::new();
            for (id, name) in *nodes {
                let o = obs.by_id.entry(*id).or_default();
                o.nodes += 1;
                o.files.insert(file.to_string());
                *o.names.entry(name.to_string()).or_default() += 1;
                names.push((*id, name.to_string()));
            }
            obs.file_names.insert(file.to_string(), names);
        }
        obs
    }

    /// Named only when one free schema type is left and no other id's node in the same
    /// file can carry its default name: the rule never names two ids the same type.
    #[test]
    fn default_name_rule_needs_one_free_type_unique_in_every_file() {
        let schema = Schema::builtin();
        let (a, b) = (*b"AAAA", *b"BBBB");
        let none = BTreeSet::new();
        let alone = observed(&[("f.mb", &[(a, "joint1")])]);
        assert_eq!(
            decide_default_name(a, &alone.by_id[&a], &alone, schema, &none),
            Ok("joint".to_string())
        );
        let taken: BTreeSet<String> = ["joint".to_string()].into();
        assert!(decide_default_name(a, &alone.by_id[&a], &alone, schema, &taken).is_err());
        let two = observed(&[("f.mb", &[(a, "joint1"), (b, "joint2")])]);
        assert!(decide_default_name(a, &two.by_id[&a], &two, schema, &none).is_err());
        assert!(decide_default_name(b, &two.by_id[&b], &two, schema, &none).is_err());
        let renamed = observed(&[("f.mb", &[(a, "joint1")]), ("g.mb", &[(a, "hips")])]);
        assert_eq!(
            decide_default_name(a, &renamed.by_id[&a], &renamed, schema, &none),
            Err(vec![])
        );
    }
}
