//! A scene reduced to what a reviewer compares: header facts, nodes (path, type, UUID,
//! parents, the values their setAttr statements write, their dynamic attributes),
//! connections, relationships, references, requires, fileInfo and statements outside the
//! grammar. Built from the scene model only (so .ma, .ma.gz and .mb, read through its .ma
//! form, give the same kind of snapshot); the diff compares two of these and `textconv`
//! prints one.

use std::collections::{BTreeMap, HashMap};

use crate::ascii::Command;
use crate::scene::{NodeId, Origin, Scene};

/// One value argument of a setAttr: a number (compared with a tolerance), a string or a
/// bare word (compared exactly).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Token {
    Num(f64),
    Str(String),
    Word(String),
}

impl Token {
    /// As a line of a report shows it: numbers in their shortest round-trip form,
    /// strings quoted with `"` and `\` escaped, words bare.
    pub fn display(&self) -> String {
        match self {
            Token::Num(v) => format_number(*v),
            Token::Str(s) => quote(s),
            Token::Word(w) => w.clone(),
        }
    }
}

/// A number as reports write it (shortest form that reads back to the same double).
pub fn format_number(v: f64) -> String {
    if v == v.trunc() && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v}")
    }
}

/// A string in double quotes, with `\`, `"` and control characters escaped.
pub fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\x{:02x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The value one plug is set to: its flags (`-type double3`, `-k on`, `-s 8` ...) and its
/// value arguments. When a file sets the same plug twice, the later values win and the
/// flags are merged, as Maya runs them.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct AttrValue {
    /// Flags by canonical short name, arguments joined by spaces.
    pub flags: BTreeMap<String, String>,
    pub values: Vec<Token>,
}

/// A node as the snapshot keeps it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct NodeSnap {
    /// The full DAG path (`|pCube1|pCubeShape1`) or, for DG nodes, the name.
    pub path: String,
    /// The node's own name (the last component of the path).
    pub name: String,
    pub type_name: Option<String>,
    pub uuid: Option<String>,
    /// `created` (this file), `default`, `referenced`, `unloaded` or `unknown`.
    pub origin: &'static str,
    pub locked: bool,
    /// Indices (into [`Snapshot::nodes`]) of the DAG parents.
    pub parents: Vec<usize>,
    /// Plug (as written, without the node: `t`, `vt[0:7]`) to value.
    pub attrs: BTreeMap<String, AttrValue>,
    /// Dynamic attributes (`addAttr`): long name to the definition's flags.
    pub dynamic: BTreeMap<String, String>,
}

/// A connection between two snapshot nodes.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub struct Link {
    pub source: usize,
    pub source_attr: String,
    pub destination: usize,
    pub destination_attr: String,
}

/// A `relationship` statement.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub struct Rel {
    pub kind: String,
    pub owner: Option<usize>,
    pub members: Vec<usize>,
}

/// The whole snapshot.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct Snapshot {
    pub version: Option<String>,
    /// `linear`, `angular`, `time` to the unit's name.
    pub units: BTreeMap<String, String>,
    /// Plug-in to `version` and declared types.
    pub requires: BTreeMap<String, String>,
    /// fileInfo key to value (the last statement of a key wins).
    pub file_info: BTreeMap<String, String>,
    /// Reference key (reference node, else namespace, else path) to its description.
    pub references: BTreeMap<String, String>,
    pub nodes: Vec<NodeSnap>,
    pub links: Vec<Link>,
    pub relationships: Vec<Rel>,
    /// Text of statements outside the Maya ASCII grammar (kept, never run).
    pub foreign: Vec<String>,
}

impl Snapshot {
    /// The snapshot of a scene.
    pub fn of(scene: &Scene) -> Snapshot {
        let enc = scene.layer().encoding();
        let mut snap = Snapshot {
            version: scene.version().map(str::to_string),
            ..Snapshot::default()
        };
        let units = scene.units();
        snap.units
            .insert("linear".into(), units.linear.name().to_string());
        snap.units
            .insert("angular".into(), units.angular.name().to_string());
        snap.units.insert("time".into(), units.time.to_string());
        for r in scene.requires() {
            let mut text = quote(&r.version);
            for t in &r.node_types {
                text.push_str(" -nodeType ");
                text.push_str(t);
            }
            for t in &r.data_types {
                text.push_str(" -dataType ");
                text.push_str(t);
            }
            snap.requires.insert(r.plugin.clone(), text);
        }
        for f in scene.file_info() {
            snap.file_info.insert(f.key.clone(), f.value.clone());
        }
        for r in scene.references() {
            let key = r
                .reference_node
                .clone()
                .or_else(|| r.namespace.clone())
                .unwrap_or_else(|| r.path.clone());
            let mut text = quote(&r.path);
            if let Some(ns) = &r.namespace {
                text.push_str(&format!(" -ns {}", quote(ns)));
            }
            if let Some(t) = &r.file_type {
                text.push_str(&format!(" -typ {}", quote(t)));
            }
            if r.deferred {
                text.push_str(" -dr 1");
            }
            snap.references.insert(key, text);
        }

        // Which nodes: every node this file creates or writes something for, every node
        // named by a connection or relationship, and the parents of those.
        let connections: Vec<_> = scene.connections().collect();
        let relationships = scene.relationships();
        let mut wanted: Vec<NodeId> = Vec::new();
        let mut index: HashMap<NodeId, usize> = HashMap::new();
        let mut want = |id: NodeId, wanted: &mut Vec<NodeId>| {
            if let std::collections::hash_map::Entry::Vacant(e) = index.entry(id) {
                e.insert(wanted.len());
                wanted.push(id);
            }
        };
        for n in scene.nodes() {
            if n.origin() == Origin::Created || !n.statements().is_empty() {
                want(n.id(), &mut wanted);
            }
        }
        for c in &connections {
            want(c.source().id(), &mut wanted);
            want(c.destination().id(), &mut wanted);
        }
        for r in &relationships {
            if let Some(o) = &r.owner {
                want(o.id(), &mut wanted);
            }
            for m in &r.members {
                want(m.id(), &mut wanted);
            }
        }
        let mut i = 0;
        while i < wanted.len() {
            if let Some(n) = scene.node(wanted[i]) {
                for p in n.parents() {
                    want(p.id(), &mut wanted);
                }
            }
            i += 1;
        }
        for &id in &wanted {
            let Some(n) = scene.node(id) else { continue };
            let mut node = NodeSnap {
                path: n.path(),
                name: n.name(),
                type_name: n.type_name().map(str::to_string),
                uuid: n.uuid(),
                origin: n.origin().name(),
                locked: n.is_locked(),
                parents: n
                    .parents()
                    .iter()
                    .filter_map(|p| index.get(&p.id()).copied())
                    .collect(),
                attrs: BTreeMap::new(),
                dynamic: BTreeMap::new(),
            };
            for s in n.set_attr_statements() {
                let Ok(p) = s.parse() else { continue };
                let Some(plug) = crate::scene::node::plug_of(&s) else {
                    continue;
                };
                let plug = String::from_utf8_lossy(&plug).into_owned();
                let mut flags = BTreeMap::new();
                for f in &p.flags {
                    let args = flag_args(&p, f);
                    flags.insert(f.short().into_owned(), args.join(" "));
                }
                let values: Vec<Token> = p
                    .args
                    .iter()
                    .skip(1)
                    .map(|a| {
                        if a.is_string() {
                            Token::Str(a.decode(enc))
                        } else if let Some(v) = a.to_f64() {
                            Token::Num(v)
                        } else {
                            Token::Word(String::from_utf8_lossy(a.raw).into_owned())
                        }
                    })
                    .collect();
                let entry = node.attrs.entry(plug).or_default();
                entry.flags.extend(flags);
                if !values.is_empty() {
                    entry.values = values;
                }
            }
            for s in n.add_attr_statements() {
                let Ok(p) = s.parse() else { continue };
                let mut long = None;
                let mut flags = Vec::new();
                for f in &p.flags {
                    let args = flag_args(&p, f);
                    if f.is("longName") {
                        long = args.first().cloned();
                    }
                    flags.push(
                        format!("-{} {}", f.short(), args.join(" "))
                            .trim()
                            .to_string(),
                    );
                }
                let key = long.unwrap_or_else(|| flags.join(" "));
                node.dynamic.insert(key, flags.join(" "));
            }
            snap.nodes.push(node);
        }
        for c in &connections {
            let (Some(&source), Some(&destination)) = (
                index.get(&c.source().id()),
                index.get(&c.destination().id()),
            ) else {
                continue;
            };
            snap.links.push(Link {
                source,
                source_attr: c.source_attr(),
                destination,
                destination_attr: c.destination_attr(),
            });
        }
        for r in &relationships {
            snap.relationships.push(Rel {
                kind: r.kind.clone(),
                owner: r.owner.as_ref().and_then(|o| index.get(&o.id()).copied()),
                members: r
                    .members
                    .iter()
                    .filter_map(|m| index.get(&m.id()).copied())
                    .collect(),
            });
        }
        let doc = scene.document();
        for &id in scene.foreign_statements() {
            if let Some(s) = doc.get(id) {
                if s.command() == Command::Other {
                    snap.foreign
                        .push(String::from_utf8_lossy(s.text()).into_owned());
                }
            }
        }
        snap
    }

    /// How a link is written: `source.attr -> destination.attr` (paths of this snapshot).
    pub fn link_text(&self, l: &Link) -> String {
        format!(
            "{}.{} -> {}.{}",
            self.path(l.source),
            l.source_attr,
            self.path(l.destination),
            l.destination_attr
        )
    }

    /// How a relationship is written.
    pub fn rel_text(&self, r: &Rel) -> String {
        let mut s = r.kind.clone();
        if let Some(o) = r.owner {
            s.push(' ');
            s.push_str(&self.path(o));
        }
        for &m in &r.members {
            s.push(' ');
            s.push_str(&self.path(m));
        }
        s
    }

    /// The path of node `i` (empty when out of range).
    pub fn path(&self, i: usize) -> String {
        self.nodes
            .get(i)
            .map(|n| n.path.clone())
            .unwrap_or_default()
    }
}

/// Values as one line: `-flag value ... v1 v2 ...`.
pub fn value_text(v: &AttrValue) -> String {
    let mut parts: Vec<String> = v
        .flags
        .iter()
        .map(|(k, a)| {
            if a.is_empty() {
                format!("-{k}")
            } else {
                format!("-{k} {a}")
            }
        })
        .collect();
    parts.extend(v.values.iter().map(Token::display));
    parts.join(" ")
}

/// A flag's arguments as text (unescaped, lossy UTF-8).
fn flag_args<'a>(
    p: &crate::ascii::parse::Parsed<'a>,
    f: &crate::ascii::parse::Flag<'a>,
) -> Vec<String> {
    p.args_of(f)
        .iter()
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
        .collect()
}
