//! Reports about a scene that every face prints the same: what `info` says about it and
//! what `refs` says about its references. The CLI serialises these (`--json`), Python
//! hands out the same fields; field names are stable.
//!
//! "Connections" has one meaning everywhere ([`Scene::connection_count`]): the connection
//! records in effect — connectAttr statements of the file, and of its loaded references,
//! that no disconnectAttr breaks.

use std::collections::BTreeMap;

use serde::Serialize;

use super::references::{Reference, ReferenceStatus};
use super::{Requirement, Scene, ScriptNode};

/// `currentUnit` at the end of the file.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct UnitsReport {
    pub linear: String,
    pub angular: String,
    pub time: String,
}

/// A `requires` line.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct RequireReport {
    pub plugin: String,
    pub version: String,
    pub node_types: Vec<String>,
    pub data_types: Vec<String>,
}

/// What `info` and `refs` both say of a file reference: the `file -r` statement's path,
/// namespace, reference node, type and deferral, and where the file was found.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ReferenceFields {
    pub path: String,
    pub namespace: Option<String>,
    pub reference_node: Option<String>,
    pub file_type: Option<String>,
    pub deferred: bool,
    /// Where the file was found, None when it was not.
    pub resolved: Option<String>,
}

impl ReferenceFields {
    fn of(r: &Reference) -> ReferenceFields {
        ReferenceFields {
            path: r.path.clone(),
            namespace: r.namespace.clone(),
            reference_node: r.reference_node.clone(),
            file_type: r.file_type.clone(),
            deferred: r.deferred,
            resolved: r.resolved.as_ref().map(|p| p.display().to_string()),
        }
    }
}

/// A file reference, briefly (`info`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ReferenceSummary {
    #[serde(flatten)]
    pub reference: ReferenceFields,
    pub status: ReferenceStatus,
}

/// What a scene holds (`mayaio info`).
#[derive(Debug, Clone, Serialize)]
pub struct InfoReport {
    pub file: String,
    /// `Maya ASCII`.
    pub kind: &'static str,
    pub version: Option<String>,
    pub codeset: Option<String>,
    pub units: UnitsReport,
    pub requires: Vec<RequireReport>,
    pub references: Vec<ReferenceSummary>,
    /// Nodes this file creates (live createNode statements).
    pub nodes: usize,
    /// Created nodes by type.
    pub node_types: BTreeMap<String, usize>,
    /// Connections in effect ([`Scene::connection_count`]).
    pub connections: usize,
    /// The same count as `connections` (kept for scripts that read it).
    pub connections_in_effect: usize,
    /// Every live node, created or not (default, referenced, named only).
    pub nodes_known: usize,
    /// Records of the layer (statements of a .ma file).
    pub statements: usize,
    pub script_nodes: Vec<ScriptNode>,
    /// Statements outside the Maya ASCII grammar (Maya would run them as MEL).
    pub foreign_statements: usize,
    pub file_info: BTreeMap<String, String>,
    pub problems: Vec<String>,
}

/// A nested reference a preload record names.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct PreloadReport {
    pub depth: u32,
    pub namespace: Option<String>,
    pub reference_node: Option<String>,
    pub path: String,
    pub deferred: bool,
}

/// A file reference and where it led (`mayaio refs`).
#[derive(Debug, Clone, Serialize)]
pub struct RefReport {
    #[serde(flatten)]
    pub reference: ReferenceFields,
    pub resolved_by: Option<&'static str>,
    pub tried: Vec<String>,
    #[serde(flatten)]
    pub status: ReferenceStatus,
    /// Line of the `file -r` statement.
    pub line: Option<u32>,
    /// The nested references Maya recorded in this file's `file -rdi` preload records.
    pub preload: Vec<PreloadReport>,
    /// The references of the referenced file, when it was read.
    pub references: Vec<RefReport>,
}

impl RefReport {
    /// True when this reference, or one below it, is a problem (missing, a cycle, too
    /// deep, unreadable, or refused by the resolver's rules).
    pub fn is_problem(&self) -> bool {
        matches!(
            self.status,
            ReferenceStatus::Missing
                | ReferenceStatus::Cycle
                | ReferenceStatus::TooDeep
                | ReferenceStatus::Failed(_)
                | ReferenceStatus::Refused(_)
        ) || self.reference.resolved.is_none()
            || self.references.iter().any(RefReport::is_problem)
    }
}

impl Scene {
    /// Connections in effect: the connection records (connectAttr statements) of this
    /// file and of its loaded references that no disconnectAttr breaks. The one meaning
    /// of "connections" of `info`, its `connections_in_effect`, and Python's
    /// `connection_count`.
    pub fn connection_count(&self) -> usize {
        self.connections().count()
    }

    /// What `mayaio info` says about the scene; `file` names it.
    pub fn info_report(&self, file: &str) -> InfoReport {
        let units = self.units();
        let doc = self.document();
        let connections = self.connection_count();
        InfoReport {
            file: file.to_string(),
            kind: "Maya ASCII",
            version: self.version().map(str::to_string),
            codeset: doc.header().codeset.clone(),
            units: UnitsReport {
                linear: units.linear.name().to_string(),
                angular: units.angular.name().to_string(),
                time: units.time.name().to_string(),
            },
            requires: self.requires().iter().map(require_report).collect(),
            references: self.references().iter().map(reference_summary).collect(),
            nodes: self.created_count(),
            node_types: self.created_type_counts(),
            connections,
            connections_in_effect: connections,
            nodes_known: self.node_count(),
            statements: doc.len(),
            script_nodes: self.script_nodes(),
            foreign_statements: self.foreign_statements().len(),
            file_info: self
                .file_info()
                .iter()
                .map(|f| (f.key.clone(), f.value.clone()))
                .collect(),
            problems: self.problems().iter().map(|p| p.to_string()).collect(),
        }
    }

    /// What `mayaio refs` says about the scene's references (and, for loaded ones, theirs).
    pub fn refs_report(&self) -> Vec<RefReport> {
        self.references()
            .iter()
            .enumerate()
            .map(|(i, r)| ref_report(self, i, r))
            .collect()
    }
}

fn require_report(r: &Requirement) -> RequireReport {
    RequireReport {
        plugin: r.plugin.clone(),
        version: r.version.clone(),
        node_types: r.node_types.clone(),
        data_types: r.data_types.clone(),
    }
}

fn reference_summary(r: &Reference) -> ReferenceSummary {
    ReferenceSummary {
        reference: ReferenceFields::of(r),
        status: r.status.clone(),
    }
}

fn ref_report(scene: &Scene, index: usize, r: &Reference) -> RefReport {
    RefReport {
        reference: ReferenceFields::of(r),
        resolved_by: r.resolved_by,
        tried: r.tried.clone(),
        status: r.status.clone(),
        line: scene.document().get(r.statement).and_then(|s| s.line()),
        preload: r
            .nested
            .iter()
            .map(|p| PreloadReport {
                depth: p.depth,
                namespace: p.namespace.clone(),
                reference_node: p.reference_node.clone(),
                path: p.path.clone(),
                deferred: p.deferred,
            })
            .collect(),
        references: scene
            .reference_scene(index)
            .map(Scene::refs_report)
            .unwrap_or_default(),
    }
}

/// What `mayaio get --json` says about an attribute of a node.
#[derive(Debug, Clone, Serialize)]
pub struct GetReport {
    pub node: String,
    #[serde(rename = "type")]
    pub node_type: Option<String>,
    /// The attribute as asked for.
    pub attribute: String,
    /// The attribute's long name, when known.
    pub long_name: Option<String>,
    pub value_type: Option<String>,
    /// `file` (currentUnit) or `internal` (cm, rad, s).
    pub units: &'static str,
    /// The value, when one statement group sets exactly this attribute.
    pub value: Option<crate::value::Value>,
    /// The same value as plain JSON where it has a plain form: a number, bool, string,
    /// or list of numbers or strings ([`plain_value`]).
    pub plain: Option<serde_json::Value>,
    /// Otherwise every group (chunks merged) that sets part of it.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub groups: Vec<crate::value::SetAttr>,
    /// True when the file does not set the attribute: `value` is the schema's default
    /// (internal units), if it has one.
    pub default: bool,
    pub flags: super::AttrFlags,
}

impl GetReport {
    /// The report of `reading` (of `attribute` on `node`; `internal` units or the file's).
    pub fn of(
        node: &super::Node<'_>,
        attribute: &str,
        reading: super::Reading,
        internal: bool,
    ) -> GetReport {
        GetReport {
            node: node.short_name(),
            node_type: node.type_name().map(str::to_string),
            attribute: attribute.to_string(),
            long_name: reading.definition.as_ref().map(|d| d.long.clone()),
            value_type: reading.type_name(),
            units: if internal { "internal" } else { "file" },
            plain: reading.value.as_ref().and_then(plain_value),
            value: reading.value,
            groups: reading.groups,
            default: reading.default,
            flags: reading.flags,
        }
    }
}

/// A plain JSON form of simple values (what scripts want from `get --json`): numbers,
/// bools, strings, lists of them; None for values without one.
pub fn plain_value(v: &crate::value::Value) -> Option<serde_json::Value> {
    use crate::value::Value;
    use serde_json::json;
    Some(match v {
        Value::Bool(b) => json!(b),
        Value::Int(i) => json!(i),
        Value::Enum(e) => json!(e.index),
        Value::String(t) => json!(t.text()),
        Value::StringArray(a) => json!(a.iter().map(|t| t.text()).collect::<Vec<_>>()),
        Value::Int32Array(a) => json!(a),
        Value::Int64Array(a) => json!(a),
        Value::FloatArray(a) => json!(a),
        Value::Float { .. } | Value::Sphere(_) => json!(v.as_f64()?),
        Value::PointArray(a) | Value::VectorArray(a) | Value::MatrixArray(a) => json!(a),
        Value::Numeric(_)
        | Value::Untyped(_)
        | Value::Matrix(_)
        | Value::ReflectanceRgb(_)
        | Value::SpectrumRgb(_)
        | Value::DoubleArray(_)
        | Value::Elements(_) => json!(v.numbers()?),
        _ => return None,
    })
}

/// One connection `mayaio connections --json` lists: the node reached and the connection
/// that led there.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ConnectionHop {
    /// Hops from the start node (1: a direct connection).
    pub depth: usize,
    /// The node reached (the far end of the connection).
    pub node: String,
    #[serde(rename = "type")]
    pub type_name: Option<String>,
    pub source: String,
    pub destination: String,
    pub next_available: bool,
    pub locked: bool,
    /// Where the connectAttr statement is (`file:line`).
    pub statement: Option<String>,
}

impl ConnectionHop {
    /// The hop to `node` over `c`, `depth` hops from the start.
    pub fn of(depth: usize, node: &super::Node<'_>, c: &super::Connection<'_>) -> ConnectionHop {
        ConnectionHop {
            depth,
            node: node.short_name(),
            type_name: node.type_name().map(str::to_string),
            source: c.source_plug(),
            destination: c.destination_plug(),
            next_available: c.next_available(),
            locked: c.locked(),
            statement: c.statement().map(|s| {
                let loc = s.location();
                match loc.line {
                    Some(line) => {
                        format!("{}:{line}", loc.source.as_deref().unwrap_or("<input>"))
                    }
                    None => loc.to_string(),
                }
            }),
        }
    }
}

/// A node as `mayaio ls --json` lists it.
#[derive(Debug, Clone, Serialize)]
pub struct NodeListing {
    pub name: String,
    pub short_name: String,
    pub path: String,
    /// Every full path (one per instance), at most 10,000.
    pub paths: Vec<String>,
    /// How many instance paths there are, when more than `paths` lists.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub path_count: Option<u64>,
    #[serde(rename = "type")]
    pub type_name: Option<String>,
    pub origin: super::Origin,
    pub namespace: String,
    pub uuid: Option<String>,
    pub parent: Option<String>,
    pub dag: bool,
    pub shared: bool,
    pub locked: bool,
    /// Line of the createNode statement.
    pub line: Option<u32>,
}

/// A DAG node of `mayaio tree --json`, with its children.
#[derive(Debug, Clone, Serialize)]
pub struct TreeNode {
    pub name: String,
    pub path: String,
    #[serde(rename = "type")]
    pub type_name: Option<String>,
    /// True where the node is shown under a parent other than its first (an instance).
    pub instance: bool,
    /// How many parents the node has (more than one: instanced).
    pub parents: usize,
    pub children: Vec<TreeNode>,
    /// Nodes below this one left out because the JSON nesting reached its limit
    /// (`--root` starts deeper).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hidden: Option<usize>,
}

/// What `mayaio set --json` did.
#[derive(Debug, Clone, Serialize)]
pub struct SetReport {
    pub input: String,
    pub output: String,
    pub node: String,
    pub attribute: String,
    pub value_type: Option<String>,
    /// Lines (in the output) of statements whose values were replaced.
    pub changed_lines: Vec<u32>,
    /// Lines of new statements.
    pub inserted_lines: Vec<u32>,
}

/// What `mayaio set --json` did to a `.mb` file.
#[derive(Debug, Clone, Serialize)]
pub struct SetMbReport {
    pub input: String,
    pub output: String,
    pub node: String,
    pub attribute: String,
    pub value_type: Option<String>,
    /// True when the file had no chunk for the attribute and one was added.
    pub added_chunk: bool,
    /// Bytes of the output that differ in position from the input onwards (the size
    /// change of the edited chunk).
    pub size_change: i64,
}
