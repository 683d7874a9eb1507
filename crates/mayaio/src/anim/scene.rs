//! The bridge between Maya ASCII scenes and the curve model: animCurve nodes
//! (`animCurveTL/TA/TT/TU/UL/UA/UT/UU`) read into [`Curve`]s with the plugs they drive,
//! curves written back as animCurve nodes through the scene's edit API, and the two
//! clipboard operations of Maya's animImportExport plug-in: export (a scene's curves as an
//! [`AnimFile`], in clipboard order with placeholders) and import (an [`AnimFile`] pasted
//! onto a scene's attributes with replace, merge or insert, a time offset, by name or by
//! order).
//!
//! Units, as the attributes store them (see [`super::node`]):
//! - `.ktv` times are in the scene's `currentUnit -t` (frames), or input units for
//!   unitless-input curves; values in the scene's linear or angular UI unit.
//! - `.kix/.kox` are seconds (input units for unitless input) and `.kiy/.koy` internal
//!   units: cm for linear curves *and radians for angular curves*, whatever
//!   `currentUnit -a` says. Checked on Maya 2023 files (public Studio Library exports,
//!   `currentUnit -a degree -t ntscf`): a fixed tangent spanning the chord from
//!   -9.5209812747832583° to -60.934280158612495° (three frames at 60 fps) is stored as
//!   `.kox 0.05 .koy -0.89733134483474786`, which is the chord in seconds and radians
//!   (51.4132989° = 0.8973313 rad); and cached auto tangents of degree curves point along
//!   the slope in radians per second (e.g. a unit vector with y/x = -0.0033450 where the
//!   chord slope is -0.19163 °/s = -0.0033446 rad/s). The corpus here has no angular curve
//!   with a non-zero stored y, so it cannot confirm this on its own.
//!
//! Writing follows Maya's layout: `.tan` (the most common tangent type), `.wgt`,
//! `.ktv[0:n-1]`, then `.kit/.kot` over the range of keys whose type differs from `.tan`,
//! stored tangent vectors for fixed tangents (for every key on weighted curves, whose
//! vector lengths are the weights), the lock and breakdown flags that differ from their
//! defaults, and `.pre/.pst` when not constant. (`-s` size hints are not written; Maya
//! sizes the multis from the indices.)

use std::collections::{BTreeMap, HashMap, HashSet};

use super::curve::Curve;
use super::file::{AnimFile, Entry, FileCurve, Header};
use super::key::Key;
use super::node::{input_factor, output_factor, NodeArrays};
use super::types::{kinds_of_node_type, node_type, Infinity, InputKind, TangentType};
use crate::ascii::format::Value as Arg;
use crate::ascii::value::{decode_set_attr, DecodeContext, Index};
use crate::ascii::Statement;
use crate::scene::schema::Schema;
use crate::scene::{ConnectOptions, Direction, EditReport, NewNode, Node, Origin, Scene};
use crate::units::Units;
use crate::{Error, Result};

/// The animCurve node types.
pub const CURVE_TYPES: [&str; 8] = [
    "animCurveTL",
    "animCurveTA",
    "animCurveTT",
    "animCurveTU",
    "animCurveUL",
    "animCurveUA",
    "animCurveUT",
    "animCurveUU",
];

/// True for the eight animCurve node types.
pub fn is_curve_type(type_name: &str) -> bool {
    kinds_of_node_type(type_name).is_some()
}

/// An attribute an animCurve's output drives.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct DrivenPlug {
    /// The driven node's shortest unique name.
    pub node: String,
    /// The driven node's type, when known.
    pub node_type: Option<String>,
    /// The attribute as the connectAttr wrote it (`tx`, `bw[2]`).
    pub attr: String,
    /// Its full long name (`translate.translateX`) when the schema or the file's
    /// `addAttr` knows it, else as written.
    pub attribute: String,
    /// The leaf long name (`translateX`).
    pub leaf: String,
    /// The destination plug the file's connectAttr names: this plug, or for a node of a
    /// reference the reference node's placeholder (`rigRN.placeHolderList[32]`).
    pub connected: String,
}

impl DrivenPlug {
    /// `node.attr` as written.
    pub fn plug(&self) -> String {
        format!("{}.{}", self.node, self.attr)
    }

    /// `node.leaf`, the channel name `.anim` files and the CLI use.
    pub fn channel(&self) -> String {
        format!("{}.{}", self.node, self.leaf)
    }
}

/// An animCurve node of a scene, as a curve.
#[derive(Debug, Clone)]
pub struct SceneCurve {
    /// The curve node's shortest unique name.
    pub name: String,
    /// `animCurveTA` ...
    pub node_type: String,
    /// Internal units (seconds, cm, radians).
    pub curve: Curve,
    /// What `.output` drives, in connection order (empty for an unconnected curve).
    pub driven: Vec<DrivenPlug>,
    /// The plug connected to `.input` (set-driven keys, time warps), if any.
    pub input: Option<String>,
    /// The units `.ktv` is written in (the scene's `currentUnit` at the node).
    pub units: Units,
    /// Where the node comes from (created by this file, referenced ...).
    pub origin: Origin,
}

impl SceneCurve {
    /// The key values as the file writes them (`.ktv` pairs in file units).
    pub fn file_keys(&self) -> Vec<(f64, f64)> {
        let tx = input_factor(self.curve.input(), &self.units);
        let vy = output_factor(self.curve.output(), &self.units);
        self.curve
            .keys()
            .iter()
            .map(|k| (k.time / tx, k.value / vy))
            .collect()
    }
}

// ---------------------------------------------------------------- reading

/// The units that apply to `stmt`, found in the scene (or referenced scene) whose
/// document holds it.
fn units_of(node: &Node<'_>, stmt: &Statement<'_>) -> Units {
    let mut current = Some(*node);
    let mut guard = 0;
    while let Some(n) = current {
        if std::ptr::eq(n.scene().document(), stmt.document()) {
            return n.scene().units_at(stmt.id());
        }
        guard += 1;
        if guard > 64 {
            break;
        }
        current = n.source();
    }
    node.scene().units()
}

/// The indices a plug's last index covers, as many as there are `count` values.
fn indices(index: Option<Index>, count: usize) -> Vec<u64> {
    match index {
        Some(Index::Single(i)) => vec![i],
        Some(Index::Range(a, b)) => (a..=b).take(count).collect(),
        _ => Vec::new(),
    }
}

/// Per-key attributes by long name, and where they go.
const KEY_ARRAYS: [&str; 9] = [
    "keyTanInType",
    "keyTanOutType",
    "keyTanInX",
    "keyTanInY",
    "keyTanOutX",
    "keyTanOutY",
    "keyTanLocked",
    "keyWeightLocked",
    "keyBreakdown",
];

/// The raw arrays of an animCurve node, from its setAttr statements (a referenced node's
/// own file first, then this file's edits), in file units.
pub fn node_arrays(node: &Node<'_>) -> Result<NodeArrays> {
    let type_name = node.type_name().unwrap_or("");
    let (input, output) = kinds_of_node_type(type_name).ok_or_else(|| {
        Error::Invalid(format!(
            "'{}' is a {type_name} node, not an animCurve",
            node.name()
        ))
    })?;
    let schema = Schema::builtin();
    let mut arrays = NodeArrays {
        input,
        output,
        units: node.scene().units(),
        ..NodeArrays::default()
    };
    let mut units_set = false;
    // ktv index -> (time, value); per-key arrays: index -> number.
    let mut ktv: BTreeMap<u64, (f64, f64)> = BTreeMap::new();
    let mut per_key: HashMap<&'static str, BTreeMap<u64, f64>> = HashMap::new();
    for stmt in node.set_attr_statements() {
        let units = units_of(node, &stmt);
        let ctx = DecodeContext::new(schema, &units).with_node_type(Some(type_name));
        let set = decode_set_attr(&stmt, &ctx)?;
        let Some(value) = &set.value else { continue };
        let Some(numbers) = value.numbers() else {
            continue;
        };
        let attribute = set.attribute.as_deref().unwrap_or("");
        let index = set.plug.last_index();
        let scalar = || numbers.first().copied();
        let code = |x: Option<f64>| -> Result<Option<i32>> {
            match x {
                None => Ok(None),
                Some(x) if x.fract() == 0.0 && x.abs() < 1e6 => Ok(Some(x as i32)),
                Some(x) => Err(Error::format_at(
                    stmt.location(),
                    "an integer code",
                    crate::anim::file::write::number(x),
                )),
            }
        };
        match attribute {
            "keyTimeValue" => {
                if !units_set {
                    arrays.units = units.clone();
                    units_set = true;
                }
                let pairs = numbers.len() / 2;
                for (i, pair) in indices(index, pairs).into_iter().zip(numbers.chunks(2)) {
                    if let [t, v] = pair {
                        ktv.insert(i, (*t, *v));
                    }
                }
            }
            "keyTime" | "keyValue" => {
                if let (Some(i), Some(x)) = (index.and_then(|i| i.bounds()), scalar()) {
                    let e = ktv.entry(i.0).or_insert((0.0, 0.0));
                    if attribute == "keyTime" {
                        e.0 = x;
                    } else {
                        e.1 = x;
                    }
                }
            }
            "tangentType" => arrays.tan = code(scalar())?,
            "weightedTangents" => arrays.weighted = scalar().is_some_and(|x| x != 0.0),
            "preInfinity" => arrays.pre = code(scalar())?,
            "postInfinity" => arrays.pst = code(scalar())?,
            other => {
                if let Some(name) = KEY_ARRAYS.iter().find(|n| **n == other) {
                    let map = per_key.entry(name).or_default();
                    for (i, x) in indices(index, numbers.len()).into_iter().zip(&numbers) {
                        map.insert(i, *x);
                    }
                }
            }
        }
    }
    // Keys in index order; the other arrays follow the key indices.
    let position: HashMap<u64, usize> = ktv.keys().enumerate().map(|(p, i)| (*i, p)).collect();
    let n = ktv.len();
    arrays.ktv = ktv.into_values().collect();
    let dense = |name: &str| -> Vec<Option<f64>> {
        let mut v = vec![None; n];
        if let Some(map) = per_key.get(name) {
            for (i, x) in map {
                if let Some(&p) = position.get(i) {
                    v[p] = Some(*x);
                }
            }
        }
        v
    };
    let codes = |name: &str| -> Result<Vec<Option<i32>>> {
        dense(name)
            .into_iter()
            .map(|x| match x {
                Some(x) if x.fract() == 0.0 && x.abs() < 1e6 => Ok(Some(x as i32)),
                Some(x) => Err(Error::Invalid(format!(
                    "animCurve '{}': .{name} holds {x}, not a tangent type code",
                    node.name()
                ))),
                None => Ok(None),
            })
            .collect()
    };
    let flags = |name: &str| -> Vec<Option<bool>> {
        dense(name)
            .into_iter()
            .map(|x| x.map(|x| x != 0.0))
            .collect()
    };
    arrays.kit = codes("keyTanInType")?;
    arrays.kot = codes("keyTanOutType")?;
    arrays.kix = dense("keyTanInX");
    arrays.kiy = dense("keyTanInY");
    arrays.kox = dense("keyTanOutX");
    arrays.koy = dense("keyTanOutY");
    arrays.ktl = flags("keyTanLocked");
    arrays.kwl = flags("keyWeightLocked");
    arrays.kbd = flags("keyBreakdown");
    Ok(arrays)
}

/// The curve of an animCurve node (internal units).
pub fn node_curve(node: &Node<'_>) -> Result<Curve> {
    let arrays = node_arrays(node)?;
    arrays.to_curve().map_err(|e| match e {
        Error::Invalid(msg) => match node.create_statement() {
            Some(s) => Error::format_at(
                s.location(),
                format!("a valid animCurve '{}'", node.name()),
                msg,
            ),
            None => Error::Invalid(format!("animCurve '{}': {msg}", node.name())),
        },
        other => other,
    })
}

/// The long name of `attr` on `node` (`tx` -> (`translate.translateX`, `translateX`)):
/// through the schema, then the node's dynamic attributes; as written otherwise.
fn long_names(node: &Node<'_>, attr: &str) -> (String, String) {
    // Element indices stay on the leaf they index (`bw[2]` -> `weight[2]`).
    let (base, suffix) = match attr.find('[') {
        Some(i) => (&attr[..i], &attr[i..]),
        None => (attr, ""),
    };
    let last = base.rsplit('.').next().unwrap_or(base);
    let schema = Schema::builtin();
    if let Some(def) = node
        .type_name()
        .and_then(|t| schema.attribute(t, last))
        .filter(|_| !base.contains('.'))
    {
        let leaf = format!("{}{suffix}", def.long);
        let full = match &def.parent {
            Some(p) => format!("{p}.{leaf}"),
            None => leaf.clone(),
        };
        return (full, leaf);
    }
    for (long, short) in node.dynamic_attribute_names() {
        if long == last || short.as_deref() == Some(last) {
            let leaf = format!("{long}{suffix}");
            return (leaf.clone(), leaf);
        }
    }
    let leaf = format!("{last}{suffix}");
    (attr.to_string(), leaf)
}

/// The short name Maya writes in connectAttr for `attr` of a node of `node_type` (the
/// schema's, or the name as given).
fn short_attr(node_type: Option<&str>, attr: &str) -> String {
    let (base, suffix) = match attr.find('[') {
        Some(i) => (&attr[..i], &attr[i..]),
        None => (attr, ""),
    };
    let last = base.rsplit('.').next().unwrap_or(base);
    match node_type.and_then(|t| Schema::builtin().attribute(t, last)) {
        Some(def) => format!("{}{suffix}", def.short),
        None => format!("{last}{suffix}"),
    }
}

/// Placeholder plugs of reference nodes (`RN.placeHolderList[32]`) and the referenced
/// plugs they stand for, from the reference edits (`.ed`): when a scene animates a
/// referenced node, Maya connects the curve to the placeholder and records the real
/// destination in the edits.
#[derive(Default)]
pub struct Placeholders {
    by_reference: HashMap<crate::scene::NodeId, HashMap<u64, String>>,
}

impl Placeholders {
    fn targets(&mut self, reference: &Node<'_>) -> &HashMap<u64, String> {
        self.by_reference
            .entry(reference.id())
            .or_insert_with(|| placeholder_targets(reference))
    }
}

/// The index of a placeholder plug (`RN.placeHolderList[32]`, `phl[32]`).
fn placeholder_index(plug: &str) -> Option<u64> {
    let attr = plug.rsplit('.').next().unwrap_or(plug);
    let rest = attr
        .strip_prefix("placeHolderList[")
        .or_else(|| attr.strip_prefix("phl["))?;
    rest.strip_suffix(']')?.parse().ok()
}

fn placeholder_targets(reference: &Node<'_>) -> HashMap<u64, String> {
    let mut out = HashMap::new();
    let Some(attr) = reference.attr("ed") else {
        return out;
    };
    let schema = Schema::builtin();
    for stmt in &attr.statements {
        let units = units_of(reference, stmt);
        let ctx = DecodeContext::new(schema, &units).with_node_type(Some("reference"));
        let Ok(set) = decode_set_attr(stmt, &ctx) else {
            continue;
        };
        let Some(crate::ascii::value::Value::ReferenceEdits(edits)) = &set.value else {
            continue;
        };
        for e in edits.edits() {
            if e.kind != crate::ascii::value::RefEditKind::Placeholder {
                continue;
            }
            let strings = e.strings();
            // `5 MODE "RN" "referenced.plug" "RN.placeHolderList[i]" ""`.
            if let [_, target, holder, ..] = strings.as_slice() {
                if let Some(i) = placeholder_index(holder) {
                    out.insert(i, target.to_string());
                }
            }
        }
    }
    out
}

/// A driven plug named by text only (a node of an unloaded reference): names through the
/// scene when it knows the node, else through the schema's transform attributes.
fn plug_by_text(scene: &Scene, plug: &str, connected: String) -> Option<DrivenPlug> {
    let (path, attr) = plug.rsplit_once('.')?;
    if let Some(node) = scene.find(path) {
        let (attribute, leaf) = long_names(&node, attr);
        return Some(DrivenPlug {
            node: node.short_name(),
            node_type: node.type_name().map(str::to_string),
            attr: attr.to_string(),
            attribute,
            leaf,
            connected,
        });
    }
    let leaf_node = path.rsplit('|').next().unwrap_or(path);
    let schema = Schema::builtin();
    let (attribute, leaf) = match schema.attribute("transform", attr) {
        Some(def) if !attr.contains(['.', '[']) => (
            def.parent
                .as_ref()
                .map_or(def.long.clone(), |p| format!("{p}.{}", def.long)),
            def.long.clone(),
        ),
        _ => (
            attr.to_string(),
            attr.rsplit('.').next().unwrap_or(attr).to_string(),
        ),
    };
    Some(DrivenPlug {
        node: leaf_node.to_string(),
        node_type: None,
        attr: attr.to_string(),
        attribute,
        leaf,
        connected,
    })
}

/// What an animCurve node drives and what feeds its input.
fn connections_of(
    node: &Node<'_>,
    placeholders: &mut Placeholders,
) -> (Vec<DrivenPlug>, Option<String>) {
    let mut driven = Vec::new();
    for c in node.connections(Direction::Downstream, None) {
        let src = c.source_attr();
        if src != "o" && src != "output" {
            continue;
        }
        let dst = c.destination();
        let attr = c.destination_attr();
        let connected = c.destination_plug();
        if dst.type_name() == Some("reference") {
            if let Some(i) = placeholder_index(&attr) {
                let target = placeholders.targets(&dst).get(&i).cloned();
                if let Some(p) =
                    target.and_then(|t| plug_by_text(node.scene(), &t, connected.clone()))
                {
                    driven.push(p);
                    continue;
                }
            }
        }
        let (attribute, leaf) = long_names(&dst, &attr);
        driven.push(DrivenPlug {
            node: dst.short_name(),
            node_type: dst.type_name().map(str::to_string),
            attr,
            attribute,
            leaf,
            connected,
        });
    }
    let input = node
        .connections(Direction::Upstream, None)
        .into_iter()
        .find(|c| matches!(c.destination_attr().as_str(), "i" | "input"))
        .map(|c| c.source_plug());
    (driven, input)
}

/// One animCurve node as a [`SceneCurve`].
pub fn scene_curve(node: &Node<'_>) -> Result<SceneCurve> {
    scene_curve_with(node, &mut Placeholders::default())
}

/// [`scene_curve`], sharing the placeholder tables of reference nodes between calls.
pub fn scene_curve_with(node: &Node<'_>, placeholders: &mut Placeholders) -> Result<SceneCurve> {
    let arrays = node_arrays(node)?;
    let units = arrays.units.clone();
    let curve = node_curve(node)?;
    let (driven, input) = connections_of(node, placeholders);
    Ok(SceneCurve {
        name: node.short_name(),
        node_type: node.type_name().unwrap_or("").to_string(),
        curve,
        driven,
        input,
        units,
        origin: node.origin(),
    })
}

/// The animCurve nodes of a scene, in load order.
pub fn curve_nodes(scene: &Scene) -> Vec<Node<'_>> {
    scene
        .nodes()
        .filter(|n| n.type_name().is_some_and(is_curve_type))
        .collect()
}

/// Every animCurve of a scene, in load order.
pub fn curves(scene: &Scene) -> Result<Vec<SceneCurve>> {
    let mut placeholders = Placeholders::default();
    curve_nodes(scene)
        .iter()
        .map(|n| scene_curve_with(n, &mut placeholders))
        .collect()
}

/// The animCurve that drives `plug` (`pCube1.tx`, `pCube1.translateX`, `|grp|pCube1.rx`,
/// a referenced node's plug), or the curve named `plug` when it names an animCurve node.
pub fn curve_for(scene: &Scene, plug: &str) -> Result<SceneCurve> {
    if let Some(node) = scene
        .find(plug)
        .filter(|n| n.type_name().is_some_and(is_curve_type))
    {
        return scene_curve(&node);
    }
    let want = canonical_channel(scene, plug).unwrap_or_else(|| plug.to_string());
    let all = curves(scene)?;
    if let Some(found) = all
        .into_iter()
        .find(|c| c.driven.iter().any(|d| d.channel() == want))
    {
        return Ok(found);
    }
    // Say why: something else drives it, or nothing does.
    if let Some((node_name, attr)) = plug.rsplit_once('.') {
        if let Some(node) = scene.find(node_name) {
            let (_, leaf) = long_names(&node, attr);
            for c in node.connections(Direction::Upstream, None) {
                if long_names(&node, &c.destination_attr()).1 == leaf {
                    return Err(Error::Invalid(format!(
                        "{plug} is driven by {} ({}), not by an animCurve",
                        c.source_plug(),
                        c.source().type_name().unwrap_or("?")
                    )));
                }
            }
        }
    }
    Err(Error::Invalid(format!("{plug} is not animated")))
}

/// `node.leaf` for a channel name a user typed (`pCube1.tx` -> `pCube1.translateX`), or
/// the driven channel of a curve node's name; `None` when the scene cannot resolve it.
pub fn canonical_channel(scene: &Scene, name: &str) -> Option<String> {
    match name.rsplit_once('.') {
        Some((node_name, attr)) => {
            let candidates: Vec<Node<'_>> = match scene.resolve(node_name) {
                Ok(id) => scene.node(id).into_iter().collect(),
                // `cam.fl` where a transform and its shape share the name: the one whose
                // attribute is animated.
                Err(crate::scene::ResolveError::Ambiguous(ids)) => {
                    ids.iter().filter_map(|&id| scene.node(id)).collect()
                }
                Err(_) => Vec::new(),
            };
            if candidates.is_empty() {
                // A node of an unloaded reference: named the way the curves name it.
                return plug_by_text(scene, name, String::new()).map(|p| p.channel());
            }
            let animated = |n: &Node<'_>| {
                let (_, want) = long_names(n, attr);
                n.connections(Direction::Upstream, None).iter().any(|c| {
                    long_names(n, &c.destination_attr()).1 == want
                        && c.source().type_name().is_some_and(is_curve_type)
                })
            };
            let node = match candidates.as_slice() {
                [one] => *one,
                many => {
                    let mut hits = many.iter().filter(|n| animated(n));
                    match (hits.next(), hits.next()) {
                        (Some(n), None) => *n,
                        _ => return None,
                    }
                }
            };
            let (_, leaf) = long_names(&node, attr);
            Some(format!("{}.{leaf}", node.short_name()))
        }
        None => {
            let node = scene.find(name)?;
            if !node.type_name().is_some_and(is_curve_type) {
                return None;
            }
            let (driven, _) = connections_of(&node, &mut Placeholders::default());
            Some(
                driven
                    .first()
                    .map_or_else(|| node.short_name(), DrivenPlug::channel),
            )
        }
    }
}

// ---------------------------------------------------------------- export

/// What [`to_anim_file`] exports.
#[derive(Debug, Clone, Default)]
pub struct ExportOptions {
    /// The objects whose animation to export, in this order (default: every animated
    /// node, in load order).
    pub nodes: Vec<String>,
    /// Also the DAG descendants of `nodes` (depth first), with placeholders for those
    /// without curves, like Export Selection with hierarchy below.
    pub hierarchy: bool,
    /// Add curves that drive nothing, named by their node (for evaluation and listing:
    /// an `.anim` file could not apply them to anything).
    pub include_unconnected: bool,
}

/// The curves of a scene as an `.anim` clipboard: one row per object, one entry per
/// animated attribute (attr index in connection order), placeholders for listed or
/// hierarchy objects without curves; `child` is the object's number of DAG children
/// in hierarchy exports (as Maya writes it) and 0 otherwise.
pub fn to_anim_file(scene: &Scene, options: &ExportOptions) -> Result<AnimFile> {
    let all = curves(scene)?;
    let units = scene.units();
    // Curves by driven node (shortest unique name), in connection order.
    let mut by_node: HashMap<String, Vec<(&DrivenPlug, &SceneCurve)>> = HashMap::new();
    let mut order: Vec<String> = Vec::new();
    for sc in &all {
        for d in &sc.driven {
            if !by_node.contains_key(&d.node) {
                order.push(d.node.clone());
            }
            by_node.entry(d.node.clone()).or_default().push((d, sc));
        }
    }
    // The objects, in clipboard order, with their child counts.
    let mut objects: Vec<(String, u32, bool)> = Vec::new();
    if options.nodes.is_empty() {
        // Driven nodes in load order of the nodes themselves.
        let mut rank: HashMap<String, usize> = HashMap::new();
        for (i, n) in scene.nodes().enumerate() {
            rank.entry(n.short_name()).or_insert(i);
        }
        order.sort_by_key(|n| rank.get(n).copied().unwrap_or(usize::MAX));
        objects.extend(order.iter().map(|n| (n.clone(), 0, false)));
    } else {
        let mut seen = HashSet::new();
        for name in &options.nodes {
            let node = scene.get(name)?;
            let mut list = vec![node];
            if options.hierarchy {
                list.extend(node.descendants());
            }
            for n in list {
                if !seen.insert(n.id()) {
                    continue;
                }
                let children = if options.hierarchy {
                    n.children().len() as u32
                } else {
                    0
                };
                objects.push((n.short_name(), children, true));
            }
        }
    }
    let mut entries = Vec::new();
    for (row, (name, child, placeholder_ok)) in objects.iter().enumerate() {
        match by_node.get(name) {
            Some(list) => {
                for (a, (d, sc)) in list.iter().enumerate() {
                    let mut e = Entry::new(&d.node, &d.attribute, FileCurve::new(sc.curve.clone()));
                    e.leaf = Some(d.leaf.clone());
                    e.row = row as u32;
                    e.child = *child;
                    e.attr = a as u32;
                    entries.push(e);
                }
            }
            None if *placeholder_ok => {
                entries.push(Entry::placeholder(name, row as u32, *child));
            }
            None => {}
        }
    }
    if options.include_unconnected {
        for sc in all.iter().filter(|c| c.driven.is_empty()) {
            let mut e = Entry::new(&sc.name, "", FileCurve::new(sc.curve.clone()));
            e.attribute = None;
            e.leaf = None;
            e.node = Some(sc.name.clone());
            entries.push(e);
        }
    }
    Ok(AnimFile {
        header: Header {
            maya_version: scene.version().unwrap_or("2024").to_string(),
            time_unit: Some(units.time.clone()),
            linear_unit: Some(units.linear),
            angular_unit: Some(units.angular),
            ..Header::default()
        },
        entries,
    })
}

// ---------------------------------------------------------------- writing

/// The most common tangent type of a curve's keys (Maya's `.tan`).
fn common_type(curve: &Curve) -> TangentType {
    let mut counts: Vec<(TangentType, usize)> = Vec::new();
    for k in curve.keys() {
        for t in [k.in_type, k.out_type] {
            match counts.iter_mut().find(|(x, _)| *x == t) {
                Some(c) => c.1 += 1,
                None => counts.push((t, 1)),
            }
        }
    }
    // Ties go to the first seen, so the result does not depend on hashing.
    let mut best: Option<(TangentType, usize)> = None;
    for (t, c) in counts {
        if best.is_none_or(|(_, b)| c > b) {
            best = Some((t, c));
        }
    }
    best.map_or(TangentType::Auto, |(t, _)| t)
}

/// The first and last index where `pred` holds.
fn span(n: usize, pred: impl Fn(usize) -> bool) -> Option<(usize, usize)> {
    let first = (0..n).find(|&i| pred(i))?;
    let last = (0..n).rev().find(|&i| pred(i))?;
    Some((first, last))
}

/// A stored-tangent attribute: name, which keys store it, the values.
type VectorAttr<'a> = (&'static str, &'a dyn Fn(usize) -> bool, &'a [Option<f64>]);
/// A per-key flag attribute: name, the key's flag, its default, whether to write it.
type FlagAttr = (&'static str, fn(&Key) -> bool, bool, bool);

/// The setAttrs (attribute with index range, values) that describe `curve` as an animCurve
/// node in `units`, in the order Maya writes them.
pub fn curve_attributes(curve: &Curve, units: &Units) -> Vec<(String, Vec<Arg>)> {
    let arrays = NodeArrays::from_curve(curve, units);
    let keys = curve.keys();
    let n = keys.len();
    let tan = common_type(curve);
    let mut out: Vec<(String, Vec<Arg>)> = Vec::new();
    out.push(("tan".into(), vec![Arg::Int(tan.code() as i64)]));
    out.push(("wgt".into(), vec![Arg::Bool(curve.is_weighted())]));
    let range = |name: &str, (a, b): (usize, usize)| {
        if a == b {
            format!("{name}[{a}]")
        } else {
            format!("{name}[{a}:{b}]")
        }
    };
    if n > 0 {
        let time_unit = &units.time;
        let mut ktv = Vec::with_capacity(2 * n);
        for (k, (t, v)) in keys.iter().zip(&arrays.ktv) {
            let t = match curve.input() {
                InputKind::Time => super::file::write::seconds_to_units(k.time, time_unit),
                InputKind::Unitless => *t,
            };
            ktv.push(Arg::Float(t));
            ktv.push(Arg::Float(*v));
        }
        out.push((range("ktv", (0, n - 1)), ktv));
    }
    for (name, pick) in [
        ("kit", (|k: &Key| k.in_type) as fn(&Key) -> TangentType),
        ("kot", |k: &Key| k.out_type),
    ] {
        if let Some(r) = span(n, |i| pick(&keys[i]) != tan) {
            let codes = (r.0..=r.1)
                .map(|i| Arg::Int(pick(&keys[i]).code() as i64))
                .collect();
            out.push((range(name, r), codes));
        }
    }
    let weighted = curve.is_weighted();
    let stored_in = |i: usize| weighted || keys[i].in_type == TangentType::Fixed;
    let stored_out = |i: usize| weighted || keys[i].out_type == TangentType::Fixed;
    let vectors: [VectorAttr<'_>; 4] = [
        ("kix", &stored_in, &arrays.kix),
        ("kiy", &stored_in, &arrays.kiy),
        ("kox", &stored_out, &arrays.kox),
        ("koy", &stored_out, &arrays.koy),
    ];
    for (name, stored, values) in vectors {
        if let Some(r) = span(n, stored) {
            let nums = (r.0..=r.1)
                .map(|i| Arg::Float(values.get(i).copied().flatten().unwrap_or(0.0)))
                .collect();
            out.push((range(name, r), nums));
        }
    }
    let flag_attrs: [FlagAttr; 3] = [
        ("ktl", |k| k.tangents_locked, true, true),
        ("kwl", |k| k.weights_locked, true, weighted),
        ("kbd", |k| k.breakdown, false, true),
    ];
    for (name, get, default, wanted) in flag_attrs {
        if !wanted {
            continue;
        }
        if let Some(r) = span(n, |i| get(&keys[i]) != default) {
            let vals = (r.0..=r.1).map(|i| Arg::Bool(get(&keys[i]))).collect();
            out.push((range(name, r), vals));
        }
    }
    if curve.pre_infinity() != Infinity::Constant {
        out.push((
            "pre".into(),
            vec![Arg::Int(curve.pre_infinity().code() as i64)],
        ));
    }
    if curve.post_infinity() != Infinity::Constant {
        out.push((
            "pst".into(),
            vec![Arg::Int(curve.post_infinity().code() as i64)],
        ));
    }
    out
}

/// A node name not yet used in the scene: `base`, else `base1`, `base2` ...
pub fn unique_name(scene: &Scene, base: &str) -> String {
    let clean: String = base
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' || c == ':' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let clean = if clean.is_empty() || clean.starts_with(|c: char| c.is_ascii_digit()) {
        format!("animCurve_{clean}")
    } else {
        clean
    };
    if scene.resolve(&clean).is_err() {
        return clean;
    }
    let stem = clean
        .trim_end_matches(|c: char| c.is_ascii_digit())
        .to_string();
    (1u64..)
        .map(|i| format!("{stem}{i}"))
        .find(|n| scene.resolve(n).is_err())
        .unwrap_or(clean)
}

/// Creates an animCurve node for `curve` (named `name`, or a unique variant of it) and
/// connects its output to each of `driven` (`node.attr`). Returns the node's name.
pub fn create_curve(
    scene: &mut Scene,
    name: &str,
    curve: &Curve,
    driven: &[String],
    uuid: Option<&str>,
) -> Result<(String, EditReport)> {
    let name = unique_name(scene, name);
    let type_name = node_type(curve.input(), curve.output());
    let mut report = EditReport::default();
    let (_, r) = scene.create_node(&NewNode {
        type_name,
        name: name.clone(),
        parent: None,
        shared: false,
        uuid: uuid.map(str::to_string),
    })?;
    merge_report(&mut report, r);
    let units = scene.units();
    for (attr, values) in curve_attributes(curve, &units) {
        let r = scene.set_attr(&name, &attr, None, &values)?;
        merge_report(&mut report, r);
    }
    for plug in driven {
        let r = scene.connect(&format!("{name}.o"), plug, ConnectOptions::default())?;
        merge_report(&mut report, r);
    }
    Ok((name, report))
}

fn merge_report(into: &mut EditReport, r: EditReport) {
    into.changed.extend(r.changed);
    into.inserted.extend(r.inserted);
    into.deleted.extend(r.deleted);
}

// ---------------------------------------------------------------- import

/// How pasted keys combine with a curve already on the attribute (Maya's Paste Keys).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PasteMode {
    /// The pasted curve replaces the existing one completely (`replaceCompletely`).
    #[default]
    Replace,
    /// Pasted keys replace existing keys at the same times; the others stay.
    Merge,
    /// Existing keys from the paste start on move later by the clipboard's length, then
    /// the pasted keys go in.
    Insert,
}

/// Options of [`import`].
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    pub mode: PasteMode,
    /// Added to every pasted key's time (seconds; input units for unitless input).
    pub time_offset: f64,
    /// Target objects. By name: only entries for these nodes are pasted (all when empty).
    /// By order: clipboard row `i` goes onto `nodes[i]`.
    pub nodes: Vec<String>,
    pub by_order: bool,
    /// Skip entries whose node or attribute the scene lacks instead of failing.
    pub skip_missing: bool,
}

/// What [`import`] did, per pasted channel.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct ImportReport {
    /// `(plug, curve node)` for every curve node created.
    pub created: Vec<(String, String)>,
    /// Curve nodes deleted because a pasted curve replaced them.
    pub replaced: Vec<String>,
    /// Entries not pasted, with the reason.
    pub skipped: Vec<(String, String)>,
    #[serde(skip)]
    pub edits: EditReport,
}

/// The channel (`node.leaf`) an entry is pasted onto.
fn target_of(
    scene: &Scene,
    entry: &Entry,
    options: &ImportOptions,
    rows: &[u32],
) -> Result<(String, String)> {
    let leaf = entry
        .leaf
        .clone()
        .or_else(|| {
            entry
                .attribute
                .as_ref()
                .map(|a| a.rsplit('.').next().unwrap_or(a).to_string())
        })
        .ok_or_else(|| Error::Invalid(format!("{}: names no attribute", entry.channel())))?;
    let node_name = if options.by_order {
        let row = rows
            .iter()
            .position(|r| *r == entry.row)
            .unwrap_or(usize::MAX);
        options.nodes.get(row).cloned().ok_or_else(|| {
            Error::Invalid(format!(
                "{}: clipboard row {} has no target node ({} given)",
                entry.channel(),
                entry.row,
                options.nodes.len()
            ))
        })?
    } else {
        entry
            .node
            .clone()
            .ok_or_else(|| Error::Invalid(format!("{}: names no node", entry.channel())))?
    };
    let channel = format!("{node_name}.{leaf}");
    let canonical = canonical_channel(scene, &channel).unwrap_or(channel);
    Ok((canonical, leaf))
}

/// Keys of `existing` and `pasted` combined as `mode` says (both internal units).
fn combine(
    existing: &Curve,
    pasted: &Curve,
    mode: PasteMode,
    clip: Option<(f64, f64)>,
) -> Result<Curve> {
    let Some((start, end)) = pasted.time_range() else {
        return Ok(existing.clone());
    };
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
    let mut keys: Vec<Key> = match mode {
        PasteMode::Replace => return Ok(pasted.clone()),
        PasteMode::Merge => existing
            .keys()
            .iter()
            .filter(|k| !pasted.keys().iter().any(|p| near(p.time, k.time)))
            .cloned()
            .collect(),
        PasteMode::Insert => {
            let length = clip.map_or(end - start, |(a, b)| b - a);
            existing
                .keys()
                .iter()
                .map(|k| {
                    let mut k = k.clone();
                    if k.time >= start - 1e-12 {
                        k.time += length;
                    }
                    k
                })
                .filter(|k| !pasted.keys().iter().any(|p| near(p.time, k.time)))
                .collect()
        }
    };
    keys.extend(pasted.keys().iter().cloned());
    let mut settings = *pasted.settings();
    settings.pre_infinity = existing.pre_infinity();
    settings.post_infinity = existing.post_infinity();
    settings.weighted = existing.is_weighted() || pasted.is_weighted();
    Curve::new(keys, settings)
}

/// A curve this file connects to a channel: what replacing it needs.
#[derive(Debug, Clone)]
struct Existing {
    name: String,
    uuid: Option<String>,
    /// The destination as the connectAttr writes it (a placeholder for referenced nodes).
    connected: String,
    origin: Origin,
    drives: usize,
}

/// The curves of the scene by the channel they drive.
fn existing_curves(scene: &Scene) -> Result<HashMap<String, Existing>> {
    let mut out = HashMap::new();
    let mut placeholders = Placeholders::default();
    for node in curve_nodes(scene) {
        let (driven, _) = connections_of(&node, &mut placeholders);
        for d in &driven {
            out.insert(
                d.channel(),
                Existing {
                    name: node.short_name(),
                    uuid: node.uuid(),
                    connected: d.connected.clone(),
                    origin: node.origin(),
                    drives: driven.len(),
                },
            );
        }
    }
    Ok(out)
}

/// Pastes the curves of an `.anim` file onto a scene's attributes. Each entry's channel
/// (`node.leaf`, or `--nodes` by order) gets a new animCurve node (named `node_leaf` like
/// Maya's) connected to it; a curve this file already connects there (directly, or to a
/// referenced node through the reference's placeholder) is replaced, keeping its name,
/// UUID and connection, its keys combined with the pasted ones for merge and insert.
/// Nothing is written; the scene's document is edited.
pub fn import(scene: &mut Scene, file: &AnimFile, options: &ImportOptions) -> Result<ImportReport> {
    let mut report = ImportReport::default();
    let file_units = file.header.units(&scene.units());
    let mut rows: Vec<u32> = Vec::new();
    for e in file.entries.iter() {
        if !rows.contains(&e.row) {
            rows.push(e.row);
        }
    }
    let wanted: Option<HashSet<String>> = if !options.by_order && !options.nodes.is_empty() {
        Some(
            options
                .nodes
                .iter()
                .map(|n| match scene.find(n) {
                    Some(node) => node.short_name(),
                    None => n.rsplit('|').next().unwrap_or(n).to_string(),
                })
                .collect(),
        )
    } else {
        None
    };
    let clip = match (file.header.start_time, file.header.end_time) {
        (Some(a), Some(b)) => Some((a * file_units.time.seconds(), b * file_units.time.seconds())),
        _ => None,
    };
    let mut existing = existing_curves(scene)?;
    for entry in file.entries.iter() {
        let Some(fc) = &entry.curve else { continue };
        if entry.attribute.is_none() && entry.leaf.is_none() {
            continue; // an unconnected curve: nothing to paste it onto
        }
        let (channel, leaf) = target_of(scene, entry, options, &rows)?;
        let (node_part, _) = channel.rsplit_once('.').unwrap_or((&channel, ""));
        let node_part = node_part.to_string();
        if wanted.as_ref().is_some_and(|w| !w.contains(&node_part)) {
            continue;
        }
        let mut pasted = fc.curve.clone();
        if options.time_offset != 0.0 {
            pasted.offset(options.time_offset, 0.0)?;
        }
        let (curve, name, uuid, destination) = match existing.get(&channel).cloned() {
            Some(old) => {
                if old.origin != Origin::Created {
                    return Err(Error::Invalid(format!(
                        "{channel} is driven by {}, which a reference creates: it cannot be replaced here",
                        old.name
                    )));
                }
                if old.drives > 1 {
                    return Err(Error::Invalid(format!(
                        "{channel} is driven by {}, which drives {} attributes: not replaced",
                        old.name, old.drives
                    )));
                }
                let previous = node_curve(&scene.get(&old.name)?)?;
                let combined = combine(&previous, &pasted, options.mode, clip)?;
                let r = scene.delete_node(&old.name)?;
                merge_report(&mut report.edits, r);
                report.replaced.push(old.name.clone());
                (combined, old.name, old.uuid, old.connected)
            }
            None => {
                let node = match scene.find(&node_part) {
                    Some(n) => n,
                    None if options.skip_missing => {
                        report.skipped.push((
                            entry.channel(),
                            format!("no node named '{node_part}' in the scene"),
                        ));
                        continue;
                    }
                    None => {
                        scene.get(&node_part)?;
                        return Err(Error::Invalid(format!("no node '{node_part}'")));
                    }
                };
                let attr = short_attr(node.type_name(), &leaf);
                // Something other than an animCurve may drive it.
                let (_, want) = long_names(&node, &attr);
                if let Some(c) = node
                    .connections(Direction::Upstream, None)
                    .into_iter()
                    .find(|c| long_names(&node, &c.destination_attr()).1 == want)
                {
                    let why = format!(
                        "{channel} is driven by {} ({}): disconnect it first",
                        c.source_plug(),
                        c.source().type_name().unwrap_or("?")
                    );
                    if options.skip_missing {
                        report.skipped.push((entry.channel(), why));
                        continue;
                    }
                    return Err(Error::Invalid(why));
                }
                let short = node.name().replace(':', "_");
                let base = format!("{short}_{leaf}");
                let dest = format!("{}.{attr}", node.short_name());
                (pasted, base, None, dest)
            }
        };
        let (created, r) = create_curve(
            scene,
            &name,
            &curve,
            std::slice::from_ref(&destination),
            uuid.as_deref(),
        )?;
        merge_report(&mut report.edits, r);
        existing.insert(
            channel.clone(),
            Existing {
                name: created.clone(),
                uuid,
                connected: destination,
                origin: Origin::Created,
                drives: 1,
            },
        );
        report.created.push((channel, created));
    }
    Ok(report)
}

/// Reads a scene's animCurves from Maya ASCII bytes (a convenience for callers that hold
/// bytes; see [`curves`]).
pub fn curves_of_bytes(bytes: &[u8]) -> Result<Vec<SceneCurve>> {
    let scene = Scene::parse(bytes.to_vec())?;
    curves(&scene)
}

/// True when `bytes` start like a Maya ASCII file (`//Maya ASCII`, possibly after a BOM
/// or blank lines) — how the CLI tells scenes from `.anim` files by content.
pub fn looks_like_scene(bytes: &[u8]) -> bool {
    let b = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    let start = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    let b = &b[start..];
    b.starts_with(b"//Maya ASCII")
        || b.starts_with(b"requires maya")
        || b.starts_with(b"createNode ")
        || b.starts_with(b"//Maya 20")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::key::Tangent;
    use crate::anim::types::OutputKind;
    use crate::anim::CurveSettings;

    const SCENE: &str = "//Maya ASCII 2024 scene\n//Codeset: UTF-8\nrequires maya \"2024\";\n\
        currentUnit -l meter -a degree -t ntsc;\ncreateNode transform -n \"ball\";\n\
        createNode animCurveTA -n \"ball_rotateY\";\n\tsetAttr \".tan\" 1;\n\
        \tsetAttr -s 2 \".ktv[0:1]\"  0 0 30 90;\n\tsetAttr -s 2 \".kox[0]\"  0.5;\n\
        \tsetAttr -s 2 \".koy[0]\"  1.5707963267948966;\n\tsetAttr -s 2 \".kix[1]\"  1;\n\
        \tsetAttr -s 2 \".kiy[1]\"  0;\nconnectAttr \"ball_rotateY.o\" \"ball.ry\";\n";

    #[test]
    fn units_of_ktv_and_stored_tangents() {
        let scene = Scene::parse(SCENE.as_bytes().to_vec()).unwrap();
        let sc = curve_for(&scene, "ball.rotateY").unwrap();
        let k = &sc.curve.keys()[1];
        // ntsc frames and degrees in .ktv; seconds and radians in .kox/.koy.
        assert!(
            (k.time - 1.0).abs() < 1e-15 && (k.value - std::f64::consts::FRAC_PI_2).abs() < 1e-15
        );
        let out = sc.curve.keys()[0].out_tangent;
        assert_eq!((out.x, out.y), (0.5, std::f64::consts::FRAC_PI_2));
        assert_eq!(sc.driven[0].attribute, "rotate.rotateY");
        assert_eq!(
            canonical_channel(&scene, "ball.ry").as_deref(),
            Some("ball.rotateY")
        );
        assert!(curve_for(&scene, "ball.tx").is_err());
    }

    #[test]
    fn weighted_breakdown_and_unitless_curves_survive_a_scene() {
        let mut scene = Scene::parse(SCENE.as_bytes().to_vec()).unwrap();
        let keys = vec![
            Key::new(0.0, 0.0, TangentType::Spline),
            Key {
                breakdown: true,
                tangents_locked: false,
                ..Key::fixed(0.5, 2.0, Tangent::new(0.2, 0.7), Tangent::new(0.1, -0.3))
            },
            Key::new(2.0, 1.0, TangentType::Clamped),
        ];
        let settings = CurveSettings {
            weighted: true,
            pre_infinity: Infinity::Oscillate,
            input: InputKind::Unitless,
            output: OutputKind::Linear,
            ..CurveSettings::default()
        };
        let curve = Curve::new(keys, settings).unwrap();
        let (name, _) =
            create_curve(&mut scene, "ball_tx", &curve, &["ball.tx".into()], None).unwrap();
        let text = String::from_utf8(scene.to_bytes()).unwrap();
        assert!(
            text.contains("createNode animCurveUL -n \"ball_tx\";"),
            "{text}"
        );
        assert!(text.contains("setAttr \".kbd[1]\"  yes;"), "{text}");
        let again = Scene::parse(scene.to_bytes()).unwrap();
        let back = scene_curve(&again.get(&name).unwrap()).unwrap();
        assert_eq!(back.driven[0].channel(), "ball.translateX");
        let b = back.curve.keys();
        assert!(back.curve.is_weighted() && b[1].breakdown && !b[1].tangents_locked);
        assert_eq!(back.curve.pre_infinity(), Infinity::Oscillate);
        for (x, y) in curve.keys().iter().zip(b) {
            assert!((x.time - y.time).abs() < 1e-15 && (x.value - y.value).abs() < 1e-12);
            assert_eq!((x.in_type, x.out_type), (y.in_type, y.out_type));
            assert!((x.out_tangent.x - y.out_tangent.x).abs() < 1e-12);
            assert!((x.out_tangent.y - y.out_tangent.y).abs() < 1e-12);
        }
        // A name already taken gets a number.
        assert_eq!(unique_name(&again, "ball_tx"), "ball_tx1");
    }
}
