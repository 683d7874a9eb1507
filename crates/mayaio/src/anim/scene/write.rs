//! Writing: a curve as an animCurve node (Maya's layout of its key arrays), created and
//! connected through the scene's edits; every value goes through the typed edit path.

use crate::anim::curve::Curve;
use crate::anim::key::Key;
use crate::anim::node::NodeArrays;
use crate::anim::types::{node_type, Infinity, InputKind, TangentType};
use crate::scene::{ConnectOptions, EditReport, InputItem, NewNode, Scene, SetOptions, ValueInput};
use crate::units::Units;
use crate::Result;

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
pub fn curve_attributes(curve: &Curve, units: &Units) -> Vec<(String, Vec<InputItem>)> {
    let arrays = NodeArrays::from_curve(curve, units);
    let keys = curve.keys();
    let n = keys.len();
    let tan = common_type(curve);
    let mut out: Vec<(String, Vec<InputItem>)> = Vec::new();
    out.push(("tan".into(), vec![InputItem::Int(tan.code() as i64)]));
    out.push(("wgt".into(), vec![InputItem::Bool(curve.is_weighted())]));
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
                InputKind::Time => crate::anim::file::write::seconds_to_units(k.time, time_unit),
                InputKind::Unitless => *t,
            };
            ktv.push(InputItem::Float(t));
            ktv.push(InputItem::Float(*v));
        }
        out.push((range("ktv", (0, n - 1)), ktv));
    }
    for (name, pick) in [
        ("kit", (|k: &Key| k.in_type) as fn(&Key) -> TangentType),
        ("kot", |k: &Key| k.out_type),
    ] {
        if let Some(r) = span(n, |i| pick(&keys[i]) != tan) {
            let codes = (r.0..=r.1)
                .map(|i| InputItem::Int(pick(&keys[i]).code() as i64))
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
                .map(|i| InputItem::Float(values.get(i).copied().flatten().unwrap_or(0.0)))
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
            let vals = (r.0..=r.1)
                .map(|i| InputItem::Bool(get(&keys[i])))
                .collect();
            out.push((range(name, r), vals));
        }
    }
    if curve.pre_infinity() != Infinity::Constant {
        out.push((
            "pre".into(),
            vec![InputItem::Int(curve.pre_infinity().code() as i64)],
        ));
    }
    if curve.post_infinity() != Infinity::Constant {
        out.push((
            "pst".into(),
            vec![InputItem::Int(curve.post_infinity().code() as i64)],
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
    let (_, mut report) = scene.create_node(&NewNode {
        type_name,
        name: name.clone(),
        parent: None,
        shared: false,
        uuid: uuid.map(str::to_string),
    })?;
    let units = scene.units();
    let options = SetOptions::default();
    for (attr, values) in curve_attributes(curve, &units) {
        let r = scene.set_value(&name, &attr, &ValueInput::Items(values), &options)?;
        report = report.merge(r);
    }
    for plug in driven {
        let r = scene.connect(&format!("{name}.o"), plug, ConnectOptions::default())?;
        report = report.merge(r);
    }
    Ok((name, report))
}
