//! Reading: animCurve nodes into curves, with the plugs their outputs drive (through a
//! reference node's placeholders for nodes of references) and what drives their inputs.

use std::collections::{BTreeMap, HashMap};

use super::{is_curve_type, DrivenPlug, SceneCurve};
use crate::anim::curve::Curve;
use crate::anim::node::NodeArrays;
use crate::anim::types::{kinds_of_node_type, TangentType};
use crate::ascii::value::{decode_set_attr, DecodeContext, Index};
use crate::ascii::Statement;
use crate::scene::{Direction, Node, Scene};
use crate::schema::Schema;
use crate::units::Units;
use crate::{Error, Result};

/// The units that apply to `stmt`, found in the scene (or referenced scene) whose
/// document holds it.
pub(super) fn units_of(node: &Node<'_>, stmt: &Statement<'_>) -> Units {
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
pub(super) fn indices(index: Option<Index>, count: usize) -> Vec<u64> {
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
pub(super) fn long_names(node: &Node<'_>, attr: &str) -> (String, String) {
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
pub(super) fn short_attr(node_type: Option<&str>, attr: &str) -> String {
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
pub(super) fn connections_of(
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

/// What a scene's animCurves hold that is not evaluated as Maya wrote it (tangent type
/// codes no Maya version documents, see [`NodeArrays::warnings`]), as (curve node name,
/// warning) pairs in load order: what every face reports instead of substituting silently.
pub fn tangent_warnings(scene: &Scene) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for node in curve_nodes(scene) {
        // Nearly every curve holds documented codes only: then there is nothing to say,
        // and its key arrays need not be decoded (a second time, before an export).
        if tangent_codes_documented(&node) {
            continue;
        }
        if let Ok(arrays) = node_arrays(&node) {
            out.extend(
                arrays
                    .warnings()
                    .into_iter()
                    .map(|w| (node.name().to_string(), w)),
            );
        }
    }
    out
}

/// The per-key arrays [`NodeArrays::warnings`] does not read (times and values, tangent
/// vectors, lock and breakdown flags), by the short and long names a plug is written with.
const NOT_TANGENT_CODES: [&str; 16] = [
    "ktv",
    "keyTimeValue",
    "kix",
    "keyTanInX",
    "kiy",
    "keyTanInY",
    "kox",
    "keyTanOutX",
    "koy",
    "keyTanOutY",
    "ktl",
    "keyTanLocked",
    "kwl",
    "keyWeightLocked",
    "kbd",
    "keyBreakdown",
];

/// True when every tangent type code of an animCurve node (`.tan`, `.kit`, `.kot`) is one
/// Maya documents, so that [`NodeArrays::warnings`] of its arrays is empty. Decodes every
/// setAttr but those of [`NOT_TANGENT_CODES`] (known from the plug before the values);
/// false (decode it all) at anything unusual.
fn tangent_codes_documented(node: &Node<'_>) -> bool {
    let Some(type_name) = node.type_name() else {
        return false;
    };
    let schema = Schema::builtin();
    for stmt in node.set_attr_statements() {
        if written_attr(stmt.text()).is_some_and(|a| NOT_TANGENT_CODES.contains(&a)) {
            continue;
        }
        let units = units_of(node, &stmt);
        let ctx = DecodeContext::new(schema, &units).with_node_type(Some(type_name));
        let Ok(set) = decode_set_attr(&stmt, &ctx) else {
            return false;
        };
        let attribute = set.attribute.as_deref().unwrap_or("");
        if !matches!(attribute, "tangentType" | "keyTanInType" | "keyTanOutType") {
            continue;
        }
        let Some(numbers) = set.value.as_ref().and_then(|v| v.numbers()) else {
            continue;
        };
        let documented = |x: &f64| {
            x.fract() == 0.0 && x.abs() < 1e6 && TangentType::from_code(*x as i32).is_some()
        };
        if !numbers.iter().all(documented) {
            return false;
        }
    }
    true
}

/// The attribute of a setAttr statement's plug as written (`ktv` of
/// `setAttr -s 4 ".ktv[0:3]" ...`), read from the tokens before the values; None when the
/// plug is not a plain `.attr` or `.attr[...]` of the current node.
fn written_attr(text: &[u8]) -> Option<&str> {
    use crate::ascii::{Command, Lexer, TokenKind};
    let mut tokens = Lexer::new(text);
    let first = tokens.next()?.ok()?;
    if first.bytes(text) != b"setAttr" {
        return None;
    }
    while let Some(t) = tokens.next() {
        let t = t.ok()?;
        let bytes = t.bytes(text);
        let plug = match t.kind {
            TokenKind::Flag => {
                let spec = Command::SetAttr.flag(bytes.get(1..)?)?;
                for _ in 0..spec.arity {
                    tokens.next()?.ok()?;
                }
                continue;
            }
            TokenKind::String => bytes.strip_prefix(b"\"")?.strip_suffix(b"\"")?,
            TokenKind::Word => bytes,
            _ => return None,
        };
        let attr = plug.strip_prefix(b".")?;
        let attr = attr.split(|&b| b == b'[').next()?;
        if attr.iter().any(|&b| b == b'.' || b == b'\\' || b == b'"') {
            return None;
        }
        return std::str::from_utf8(attr).ok();
    }
    None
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

#[cfg(test)]
mod tests {
    use super::*;

    /// [`tangent_warnings`] without its shortcut: every curve's arrays decoded.
    fn every_warning(scene: &Scene) -> Vec<(String, String)> {
        let mut out = Vec::new();
        for node in curve_nodes(scene) {
            if let Ok(arrays) = node_arrays(&node) {
                let name = node.name().to_string();
                out.extend(arrays.warnings().into_iter().map(|w| (name.clone(), w)));
            }
        }
        out
    }

    #[test]
    fn tangent_warnings_skip_only_curves_without_any() {
        let text = "//Maya ASCII 2024 scene\nrequires maya \"2024\";\ncurrentUnit -l centimeter -a degree -t film;\n\
createNode animCurveTL -n \"custom\";\n\tsetAttr -s 3 \".ktv[0:2]\"  0 0 10 5 20 0;\n\tsetAttr -s 3 \".kit[0:2]\"  29 29 29;\n\
createNode animCurveTL -n \"odd\";\n\tsetAttr -s 2 \".ktv[0:1]\"  0 0 10 5;\n\tsetAttr -s 2 \".kit[0:1]\"  40 40;\n\tsetAttr -s 2 \".kox[0:1]\"  1 1;\n\tsetAttr -s 2 \".kot[0:1]\"  2 40;\n\
createNode animCurveTA -n \"tan\";\n\tsetAttr \".tan\" 42;\n\tsetAttr -s 2 \".ktv[0:1]\"  0 0 10 5;\n\
createNode animCurveTU -n \"long\";\n\tsetAttr -k on \".keyTimeValue[0:1]\"  0 0 10 5;\n\tsetAttr -l on \".keyTanOutType[1]\"  77;\n\
createNode animCurveTU -n \"unkeyed\";\n\tsetAttr -s 1 \".ktv[0]\"  0 0;\n\tsetAttr \".kit[5]\"  55;\n\
createNode animCurveTU -n \"fraction\";\n\tsetAttr -s 1 \".ktv[0]\"  0 0;\n\tsetAttr \".kit[0]\"  40.5;\n\tsetAttr \".tan\" 42;\n\
createNode animCurveTU -n \"plain\";\n\tsetAttr -s 2 \".ktv[0:1]\"  0 0 10 5;\n\tsetAttr -s 2 \".kit[0:1]\"  1 2;\n\tsetAttr \".pre\" 1;\n";
        let scene = Scene::parse(text.as_bytes().to_vec()).unwrap();
        let fast = tangent_warnings(&scene);
        assert_eq!(fast, every_warning(&scene));
        let named = |n: &str| fast.iter().filter(|(c, _)| c == n).count();
        assert_eq!(
            [named("odd"), named("tan"), named("long"), named("custom")],
            [3, 1, 1, 0],
            "{fast:?}"
        );
        assert_eq!(
            written_attr(b"setAttr -s 2 -k on \".ktv[0:1]\"  0 0 10 5"),
            Some("ktv")
        );
        assert_eq!(written_attr(b"setAttr \".o.x\" 1"), None);
        assert_eq!(
            written_attr(b"setAttr -type \"string\" \".n\" \"a\""),
            Some("n")
        );
    }
}
