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

/// A file reference, briefly (`info`).
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ReferenceSummary {
    pub path: String,
    pub namespace: Option<String>,
    pub reference_node: Option<String>,
    pub file_type: Option<String>,
    pub deferred: bool,
    pub resolved: Option<String>,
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
    pub path: String,
    pub namespace: Option<String>,
    pub reference_node: Option<String>,
    pub file_type: Option<String>,
    pub deferred: bool,
    /// Where the file was found, None when it was not.
    pub resolved: Option<String>,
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
        ) || self.resolved.is_none()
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
        path: r.path.clone(),
        namespace: r.namespace.clone(),
        reference_node: r.reference_node.clone(),
        file_type: r.file_type.clone(),
        deferred: r.deferred,
        resolved: r.resolved.as_ref().map(|p| p.display().to_string()),
        status: r.status.clone(),
    }
}

fn ref_report(scene: &Scene, index: usize, r: &Reference) -> RefReport {
    RefReport {
        path: r.path.clone(),
        namespace: r.namespace.clone(),
        reference_node: r.reference_node.clone(),
        file_type: r.file_type.clone(),
        deferred: r.deferred,
        resolved: r.resolved.as_ref().map(|p| p.display().to_string()),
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
