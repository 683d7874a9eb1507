//! `mayaio requires FILE`: each `requires` line with its version, the node and data types
//! it declares (`-nodeType`, `-dataType`), and the nodes of the file that use it; removing
//! a plug-in's requirement only when nothing uses it, or (forced) together with the nodes
//! that use it; removing dead plug-ins' leftovers (table `data/dead_plugins.toml`).
//!
//! A node uses a plug-in when its type is one the plug-in's `requires` declares, one the
//! schema says the plug-in registers, or one a dead plug-in's prefixes name; when one of
//! its setAttr or addAttr statements has a data type the plug-in declares; or, for
//! `unknown`/`unknownDag`/`unknownTransform` nodes (what Maya writes for nodes of a
//! plug-in that was missing), when its name is one the plug-in gives its nodes (a type it
//! declares, a node name of the dead-plug-in table) or it carries the plug-in's data.
//!
//! Removal goes through the scene's own edits only: [`Scene::delete_node`] for each
//! using node (with every statement that refers to it) and [`Scene::remove_requires`];
//! both have a byte-exact `.mb` form (node groups and connections deleted, the `PLUG`
//! chunks of the header through [`crate::binary::header_edit`]), so a `.mb` scene writes
//! `.mb` bytes afterwards.

use std::collections::BTreeSet;

use serde::{Deserialize, Serialize};

use crate::scene::{Origin, Scene};
use crate::{Error, Result};

/// One dead plug-in of the table.
#[derive(Debug, Clone, Deserialize, Serialize)]
pub struct DeadPlugin {
    pub name: String,
    #[serde(default)]
    pub aliases: Vec<String>,
    pub what: String,
    pub reason: String,
    pub source: String,
    #[serde(default)]
    pub type_prefixes: Vec<String>,
    #[serde(default)]
    pub node_names: Vec<String>,
}

#[derive(Debug, Deserialize)]
struct DeadTable {
    format: u32,
    plugin: Vec<DeadPlugin>,
}

/// The shipped table of dead plug-ins.
pub fn dead_plugins() -> &'static [DeadPlugin] {
    static TABLE: std::sync::OnceLock<Vec<DeadPlugin>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let text = include_str!("../../data/dead_plugins.toml");
        match toml::from_str::<DeadTable>(text) {
            Ok(t) if t.format == 1 => t.plugin,
            // The shipped file is checked by a test; an unreadable one means no entries.
            _ => Vec::new(),
        }
    })
}

/// The dead-plug-in entry of a plug-in name.
pub fn dead_plugin(name: &str) -> Option<&'static DeadPlugin> {
    dead_plugins()
        .iter()
        .find(|d| d.name == name || d.aliases.iter().any(|a| a == name))
}

/// A node that uses a plug-in.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct UserNode {
    pub node: String,
    pub type_name: Option<String>,
    /// `node type`, `data type`, `unknown node` (an unknown node attributed to it).
    pub via: &'static str,
    /// `created` nodes can be deleted; others (referenced, default) cannot.
    pub origin: &'static str,
}

/// One `requires` line and what uses it.
#[derive(Debug, Clone, Serialize)]
pub struct PluginUse {
    pub plugin: String,
    pub version: String,
    /// The line of the `requires` statement (.ma form).
    pub line: Option<u32>,
    pub node_types: Vec<String>,
    pub data_types: Vec<String>,
    /// Node types the schema (not the requires line) says the plug-in registers.
    pub schema_node_types: Vec<String>,
    pub nodes: Vec<UserNode>,
    pub used: bool,
    /// Set when the plug-in is in the dead-plug-in table.
    pub dead: Option<DeadPlugin>,
}

/// Leftover nodes of a dead plug-in whose `requires` line is gone.
#[derive(Debug, Clone, Serialize)]
pub struct Leftovers {
    pub plugin: String,
    pub nodes: Vec<UserNode>,
}

/// The `requires` report of a scene.
#[derive(Debug, Clone, Serialize)]
pub struct RequiresReport {
    pub file: String,
    /// `requires maya` (the Maya version).
    pub maya: Option<String>,
    pub plugins: Vec<PluginUse>,
    /// Dead plug-ins' nodes in a file that no longer requires them.
    pub leftovers: Vec<Leftovers>,
}

/// What a removal did.
#[derive(Debug, Clone, Default, Serialize)]
pub struct Removal {
    pub plugin: String,
    /// The `requires` lines removed (0 for leftovers without one).
    pub requires_removed: usize,
    /// Nodes deleted (with the statements that referred to them).
    pub nodes_deleted: Vec<String>,
    /// Statements deleted and changed by all the edits.
    pub statements_deleted: usize,
    pub statements_changed: usize,
}

/// What `requires` reports on every face (`mayaio requires --json`, Python
/// `mayaio.requires`): the requirements as the file was read, the removals made, and where
/// the edited scene went (None: a report only).
#[derive(Debug, Clone, Serialize)]
pub struct RequiresRun {
    #[serde(flatten)]
    pub report: RequiresReport,
    pub removed: Vec<Removal>,
    pub output: Option<String>,
}

/// The removals a `requires` run makes.
#[derive(Debug, Clone, Default)]
pub struct RemoveRequest {
    /// Plug-ins whose `requires` goes (refused while nodes use one, unless `force`).
    pub plugins: Vec<String>,
    /// Delete the nodes that use a removed plug-in too.
    pub force: bool,
    /// Remove the dead plug-ins of the table with their nodes.
    pub dead: bool,
}

impl RemoveRequest {
    /// True when the run edits the scene.
    pub fn edits(&self) -> bool {
        !self.plugins.is_empty() || self.dead
    }
}

/// The job behind every face: reports `scene`'s requirements (`file` names it), then makes
/// the removals of `request`; `output` is where the caller writes the edited scene.
pub fn run(
    scene: &mut Scene,
    file: &str,
    request: &RemoveRequest,
    output: Option<String>,
) -> Result<RequiresRun> {
    let report = self::report(scene, file);
    let mut removed = Vec::new();
    for p in &request.plugins {
        removed.push(remove(scene, p, request.force)?);
    }
    if request.dead {
        removed.extend(remove_dead(scene)?);
    }
    Ok(RequiresRun {
        report,
        removed,
        output,
    })
}

const UNKNOWN_TYPES: [&str; 3] = ["unknown", "unknownDag", "unknownTransform"];

/// A node name without namespace and trailing digits (`ns:mentalrayItemsList1` ->
/// `mentalrayItemsList`).
fn base_name(name: &str) -> &str {
    let leaf = name.rsplit(':').next().unwrap_or(name);
    leaf.trim_end_matches(|c: char| c.is_ascii_digit())
}

/// The data types a node's statements write (`setAttr -type`, `addAttr -dt`).
fn data_types_of(node: &crate::scene::Node<'_>) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for s in node
        .set_attr_statements()
        .into_iter()
        .chain(node.add_attr_statements())
    {
        let Ok(p) = s.parse() else { continue };
        for f in ["type", "dataType"] {
            if let Some(a) = p.flag_value(f) {
                out.insert(String::from_utf8_lossy(&a.bytes()).into_owned());
            }
        }
    }
    out
}

/// Which nodes use plug-in `plugin` whose requires declares `node_types`/`data_types`.
fn users(
    scene: &Scene,
    plugin: &str,
    node_types: &BTreeSet<String>,
    data_types: &BTreeSet<String>,
) -> Vec<UserNode> {
    let dead = dead_plugin(plugin);
    let prefixes: &[String] = dead.map(|d| d.type_prefixes.as_slice()).unwrap_or(&[]);
    let names: &[String] = dead.map(|d| d.node_names.as_slice()).unwrap_or(&[]);
    let mut out = Vec::new();
    for n in scene.nodes() {
        let ty = n.type_name().unwrap_or("");
        let origin = n.origin().name();
        if n.origin() == Origin::Unknown || n.origin() == Origin::Unloaded {
            // Named by the file but created elsewhere: not this file's use.
            continue;
        }
        let user = |via| UserNode {
            node: n.path(),
            type_name: n.type_name().map(str::to_string),
            via,
            origin,
        };
        if !ty.is_empty()
            && (node_types.contains(ty) || prefixes.iter().any(|p| ty.starts_with(p.as_str())))
        {
            out.push(user("node type"));
            continue;
        }
        let carried = if data_types.is_empty() {
            false
        } else {
            data_types_of(&n).iter().any(|t| data_types.contains(t))
        };
        if UNKNOWN_TYPES.contains(&ty) {
            let name = n.name();
            let base = base_name(&name);
            if carried || node_types.contains(base) || names.iter().any(|x| x == base) {
                out.push(user("unknown node"));
            }
            continue;
        }
        if carried {
            out.push(user("data type"));
        }
    }
    out
}

/// The node types a plug-in declares or the schema gives it.
fn plugin_types(scene: &Scene, plugin: &str) -> (BTreeSet<String>, BTreeSet<String>, Vec<String>) {
    let mut types = BTreeSet::new();
    let mut data = BTreeSet::new();
    for r in scene.requires().iter().filter(|r| r.plugin == plugin) {
        types.extend(r.node_types.iter().cloned());
        data.extend(r.data_types.iter().cloned());
    }
    let schema: Vec<String> = scene
        .schema()
        .node_types()
        .filter(|t| t.plugin.as_deref() == Some(plugin) && !types.contains(&t.name))
        .map(|t| t.name.clone())
        .collect();
    let mut all = types.clone();
    all.extend(schema.iter().cloned());
    (all, data, schema)
}

/// The report of a scene's requirements.
pub fn report(scene: &Scene, file: &str) -> RequiresReport {
    let doc = scene.document();
    let mut plugins = Vec::new();
    let mut seen = BTreeSet::new();
    for r in scene.requires() {
        if r.plugin == "maya" || !seen.insert(r.plugin.clone()) {
            continue;
        }
        let (types, data, schema_types) = plugin_types(scene, &r.plugin);
        let nodes = users(scene, &r.plugin, &types, &data);
        let (mut node_types, mut data_types) = (Vec::new(), Vec::new());
        for x in scene.requires().iter().filter(|x| x.plugin == r.plugin) {
            node_types.extend(x.node_types.iter().cloned());
            data_types.extend(x.data_types.iter().cloned());
        }
        plugins.push(PluginUse {
            plugin: r.plugin.clone(),
            version: r.version.clone(),
            line: doc.get(r.statement).and_then(|s| s.line()),
            node_types,
            data_types,
            schema_node_types: schema_types,
            used: !nodes.is_empty(),
            nodes,
            dead: dead_plugin(&r.plugin).cloned(),
        });
    }
    let mut leftovers = Vec::new();
    for d in dead_plugins() {
        if scene
            .requires()
            .iter()
            .any(|r| r.plugin == d.name || d.aliases.contains(&r.plugin))
        {
            continue;
        }
        let nodes = users(scene, &d.name, &BTreeSet::new(), &BTreeSet::new());
        if !nodes.is_empty() {
            leftovers.push(Leftovers {
                plugin: d.name.clone(),
                nodes,
            });
        }
    }
    RequiresReport {
        file: file.to_string(),
        maya: scene
            .requires()
            .iter()
            .find(|r| r.plugin == "maya")
            .map(|r| r.version.clone()),
        plugins,
        leftovers,
    }
}

/// Deletes `nodes` (those still there) through [`Scene::delete_node`].
fn delete_users(scene: &mut Scene, nodes: &[UserNode], removal: &mut Removal) -> Result<()> {
    let refused: Vec<&UserNode> = nodes.iter().filter(|n| n.origin != "created").collect();
    if !refused.is_empty() {
        let names: Vec<&str> = refused.iter().map(|n| n.node.as_str()).collect();
        return Err(Error::Invalid(format!(
            "cannot remove '{}': nodes not created by this file use it ({}); edit the file that creates them",
            removal.plugin,
            names.join(", ")
        )));
    }
    for n in nodes {
        if scene.find(&n.node).is_none() {
            // Went with a parent deleted before it.
            continue;
        }
        let report = scene.delete_node(&n.node)?;
        removal.statements_deleted += report.deleted.len();
        removal.statements_changed += report.changed.len();
        removal.nodes_deleted.push(n.node.clone());
    }
    Ok(())
}

/// Removes plug-in `plugin`'s requirement: only when no node uses it, unless `force`,
/// which deletes the using nodes first (and, through [`Scene::delete_node`], every
/// statement that refers to them).
pub fn remove(scene: &mut Scene, plugin: &str, force: bool) -> Result<Removal> {
    if plugin == "maya" {
        return Err(Error::Invalid(
            "'maya' is not a plug-in: use downgrade to change the version".into(),
        ));
    }
    if !scene.requires().iter().any(|r| r.plugin == plugin) {
        return Err(Error::Invalid(format!(
            "the scene does not require '{plugin}'"
        )));
    }
    let (types, data, _) = plugin_types(scene, plugin);
    let nodes = users(scene, plugin, &types, &data);
    let mut removal = Removal {
        plugin: plugin.to_string(),
        ..Removal::default()
    };
    if !nodes.is_empty() && !force {
        let names: Vec<&str> = nodes.iter().take(10).map(|n| n.node.as_str()).collect();
        let more = nodes.len().saturating_sub(names.len());
        return Err(Error::Invalid(format!(
            "'{plugin}' is used by {} node(s): {}{} (force removes them too)",
            nodes.len(),
            names.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        )));
    }
    delete_users(scene, &nodes, &mut removal)?;
    removal.requires_removed = scene
        .requires()
        .iter()
        .filter(|r| r.plugin == plugin)
        .count();
    // A .mb loses the plug-in's PLUG chunks byte-exactly with the .ma form's lines.
    let edit = crate::binary::header_edit::HeaderEdit {
        remove_requires: vec![plugin.to_string()],
        ..Default::default()
    };
    let report = scene.mb_header_mirrored(&edit, |s| s.remove_requires(plugin))?;
    removal.statements_deleted += report.deleted.len();
    removal.statements_changed += report.changed.len();
    Ok(removal)
}

/// Removes every dead plug-in's requirement and nodes (leftover nodes without a
/// `requires` line too).
pub fn remove_dead(scene: &mut Scene) -> Result<Vec<Removal>> {
    let mut out = Vec::new();
    let required: Vec<String> = scene
        .requires()
        .iter()
        .map(|r| r.plugin.clone())
        .filter(|p| dead_plugin(p).is_some())
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    for p in required {
        out.push(remove(scene, &p, true)?);
    }
    for d in dead_plugins() {
        let nodes = users(scene, &d.name, &BTreeSet::new(), &BTreeSet::new());
        if nodes.is_empty() {
            continue;
        }
        let mut removal = Removal {
            plugin: d.name.clone(),
            ..Removal::default()
        };
        delete_users(scene, &nodes, &mut removal)?;
        out.push(removal);
    }
    Ok(out)
}

impl RequiresReport {
    /// The report as text.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        if let Some(m) = &self.maya {
            out.push_str(&format!("maya {m}\n"));
        }
        for p in &self.plugins {
            out.push_str(&format!(
                "{} {}{}{}: {}\n",
                p.plugin,
                p.version,
                p.line.map(|l| format!(" (line {l})")).unwrap_or_default(),
                if p.dead.is_some() { " [dead]" } else { "" },
                if p.used {
                    format!("used by {} node(s)", p.nodes.len())
                } else {
                    "unused".to_string()
                }
            ));
            if !p.node_types.is_empty() {
                out.push_str(&format!("  node types: {}\n", p.node_types.join(", ")));
            }
            if !p.data_types.is_empty() {
                out.push_str(&format!("  data types: {}\n", p.data_types.join(", ")));
            }
            push_users(&mut out, &p.nodes);
        }
        for l in &self.leftovers {
            out.push_str(&format!(
                "{} (not required) [dead]: {} leftover node(s)\n",
                l.plugin,
                l.nodes.len()
            ));
            push_users(&mut out, &l.nodes);
        }
        out
    }
}

/// One line a node that uses a plug-in: `  node (type, why)`.
fn push_users(out: &mut String, nodes: &[UserNode]) {
    for n in nodes {
        out.push_str(&format!(
            "  {} ({}, {})\n",
            n.node,
            n.type_name.as_deref().unwrap_or("?"),
            n.via
        ));
    }
}
