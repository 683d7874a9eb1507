//! Scenes for the page, through the library's scene model (read-only): the summary
//! (version, units, references, script nodes and when Maya would run them), the outliner
//! (DAG roots and children, instances, namespaces, referenced nodes), one node's typed
//! attribute values and its upstream and downstream connections, and the nodes of each
//! non-DAG type.
//!
//! Nothing in a scene is run. References are listed, not read.

use std::collections::BTreeMap;

use mayaio::scene::{LoadOptions, Node, Scene};
use serde_json::{json, Value};

/// Array values longer than this are cut in the node tables (the size is reported).
pub const MAX_ARRAY: usize = 64;
/// Most children listed per node, and most nodes per type list.
pub const MAX_LIST: usize = 5000;

/// Reads a scene for viewing: references listed, not loaded, nothing run.
pub fn open(opener: &mayaio::io::Opener, name: &str) -> mayaio::Result<Scene> {
    Scene::read_with(opener, name, &LoadOptions::default())
}

/// A node in a list: id (for `/node/{id}`), name, type, and what the outliner needs.
fn brief(n: &Node<'_>, under: Option<Node<'_>>) -> Value {
    let parents = n.parents();
    let instance = parents.len() > 1 && under.is_some_and(|p| parents.first() != Some(&p));
    json!({
        "id": n.id(),
        "name": n.name(),
        "type": n.type_name(),
        "namespace": n.namespace(),
        "children": n.children().len(),
        "parents": parents.len(),
        "instance": instance,
        "referenced": n.reference_index(),
        "shape": n.type_name().is_some_and(is_shape_type),
    })
}

/// DAG node types shown as shapes in the outliner.
fn is_shape_type(t: &str) -> bool {
    mayaio::scene::schema::Schema::builtin().is_a(t, "shape")
        || matches!(
            t,
            "mesh" | "nurbsCurve" | "nurbsSurface" | "camera" | "locator"
        )
        || t.ends_with("Shape")
        || t.ends_with("Light")
}

/// Where Maya would run a script node's code, for the highlight.
fn scripts(scene: &Scene) -> Vec<Value> {
    scene
        .script_nodes()
        .into_iter()
        .map(|s| {
            let id = scene.find(&s.name).map(|n| n.id());
            json!({
                "id": id,
                "name": s.name,
                "timing": s.timing,
                "language": s.language,
                "runs_on_open": s.runs_on_open,
                "before": s.before.as_deref().map(|t| clip_text(t, 4000)),
                "after": s.after.as_deref().map(|t| clip_text(t, 4000)),
            })
        })
        .collect()
}

fn clip_text(t: &str, max: usize) -> String {
    if t.len() <= max {
        return t.to_string();
    }
    let mut end = max;
    while !t.is_char_boundary(end) {
        end -= 1;
    }
    format!("{}… ({} bytes in all)", &t[..end], t.len())
}

/// The scene summary and the outliner's roots. `display_path` turns a resolved reference
/// path into what a client may see (never a path outside the viewed roots).
pub fn summary(scene: &Scene, display_path: &dyn Fn(&std::path::Path) -> Option<String>) -> Value {
    let units = scene.units();
    let mut dag_types: BTreeMap<String, usize> = BTreeMap::new();
    let mut other_types: BTreeMap<String, usize> = BTreeMap::new();
    for n in scene.nodes() {
        let t = n.type_name().unwrap_or("?").to_string();
        if n.is_dag() {
            *dag_types.entry(t).or_default() += 1;
        } else {
            *other_types.entry(t).or_default() += 1;
        }
    }
    let references: Vec<Value> = scene
        .references()
        .iter()
        .map(|r| {
            json!({
                "path": r.path,
                "namespace": r.namespace,
                "prefix": r.prefix,
                "reference_node": r.reference_node,
                "file_type": r.file_type,
                "deferred": r.deferred,
                "status": r.status,
                "found": r.resolved.as_deref().and_then(display_path),
            })
        })
        .collect();
    let roots: Vec<Value> = scene.roots().iter().map(|n| brief(n, None)).collect();
    json!({
        "version": scene.version(),
        "codeset": scene.document().header().codeset,
        "units": {
            "linear": units.linear.name(),
            "angular": units.angular.name(),
            "time": units.time.name(),
        },
        "nodes": scene.node_count(),
        "connections": scene.connections().count(),
        "requires": scene.requires(),
        "file_info": scene.file_info().iter().map(|f| (f.key.clone(), f.value.clone())).collect::<Vec<_>>(),
        "references": references,
        "script_nodes": scripts(scene),
        "foreign_statements": scene.foreign_statements().len(),
        "problems": scene.problems().iter().take(100).map(|d| d.to_string()).collect::<Vec<_>>(),
        "roots": roots,
        "dag_types": dag_types,
        "other_types": other_types.into_iter().map(|(t, n)| json!({"type": t, "count": n})).collect::<Vec<_>>(),
    })
}

/// Cuts long arrays (recursively) so that a table stays readable; the count is kept.
fn clip(v: Value) -> Value {
    match v {
        Value::Array(a) if a.len() > MAX_ARRAY => {
            let total = a.len();
            let mut kept: Vec<Value> = a.into_iter().take(MAX_ARRAY).map(clip).collect();
            kept.push(json!({ "more": total - MAX_ARRAY }));
            Value::Array(kept)
        }
        Value::Array(a) => Value::Array(a.into_iter().map(clip).collect()),
        Value::Object(o) => Value::Object(o.into_iter().map(|(k, v)| (k, clip(v))).collect()),
        other => other,
    }
}

fn connection(c: &mayaio::scene::Connection<'_>, upstream: bool) -> Value {
    let other = if upstream {
        c.source()
    } else {
        c.destination()
    };
    json!({
        "source": c.source_plug(),
        "destination": c.destination_plug(),
        "node": other.id(),
        "node_name": other.name(),
        "node_type": other.type_name(),
    })
}

/// One node: identity, DAG place, typed attribute values, connections both ways.
pub fn node(scene: &Scene, id: u32) -> Option<Value> {
    let n = scene.node(id)?;
    let attributes: Vec<Value> = n
        .decoded()
        .into_iter()
        .map(|(stmt, r)| match r {
            Ok(s) => json!({
                "line": stmt.line(),
                "plug": s.plug.attribute_path(),
                "attribute": s.attribute,
                "type": s.type_name,
                "value": s.value.as_ref().map(|v| clip(serde_json::to_value(v).unwrap_or(Value::Null))),
                "size": s.size,
                "keyable": s.keyable,
                "lock": s.lock,
                "dynamic": s.dynamic,
                "unknown_attribute": s.unknown_attribute,
            }),
            Err(e) => json!({"line": stmt.line(), "error": e.to_string()}),
        })
        .collect();
    let children: Vec<Value> = n
        .children()
        .iter()
        .take(MAX_LIST)
        .map(|c| brief(c, Some(n)))
        .collect();
    let script = (n.type_name() == Some("script"))
        .then(|| scripts(scene).into_iter().find(|s| s["id"] == json!(id)))
        .flatten();
    let curve = mayaio::anim::scene::is_curve_type(n.type_name().unwrap_or(""));
    Some(json!({
        "id": id,
        "name": n.name(),
        "path": n.path(),
        "paths": if n.is_dag() { n.paths() } else { Vec::new() },
        "type": n.type_name(),
        "namespace": n.namespace(),
        "uuid": n.uuid(),
        "origin": n.origin(),
        "referenced": n.reference_index(),
        "shared": n.is_shared(),
        "locked": n.is_locked(),
        "dag": n.is_dag(),
        "line": n.create_statement().and_then(|s| s.line()),
        "parents": n.parents().iter().map(|p| json!({"id": p.id(), "name": p.name()})).collect::<Vec<_>>(),
        "children": children,
        "child_count": n.children().len(),
        "attributes": attributes,
        "upstream": n.incoming().iter().map(|c| connection(c, true)).collect::<Vec<_>>(),
        "downstream": n.outgoing().iter().map(|c| connection(c, false)).collect::<Vec<_>>(),
        "script": script,
        "anim_curve": curve,
    }))
}

/// The names of the node types in the order [`summary`] lists them under `other_types`.
pub fn other_type_names(scene: &Scene) -> Vec<String> {
    let mut names: Vec<String> = scene
        .nodes()
        .filter(|n| !n.is_dag())
        .map(|n| n.type_name().unwrap_or("?").to_string())
        .collect();
    names.sort();
    names.dedup();
    names
}

/// The non-DAG nodes of the `k`-th type of [`other_type_names`].
pub fn nodes_of_type(scene: &Scene, k: usize) -> Option<Value> {
    let names = other_type_names(scene);
    let t = names.get(k)?;
    let nodes: Vec<Value> = scene
        .nodes()
        .filter(|n| !n.is_dag() && n.type_name().unwrap_or("?") == t)
        .take(MAX_LIST)
        .map(|n| brief(&n, None))
        .collect();
    Some(json!({"type": t, "nodes": nodes}))
}
