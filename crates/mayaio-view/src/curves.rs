//! Animation curves for the graph view: keys, tangent handles and infinity modes in the
//! file's units, and values evaluated by the library at the times the page asks for.
//! The page draws what it is given; it never evaluates a curve itself.

use mayaio::anim::file::{self, curve_units, CurveUnits, ReadOptions, Strictness};
use mayaio::anim::scene as anim_scene;
use mayaio::anim::Curve;
use mayaio::scene::Scene;
use serde_json::{json, Value};

/// Most evaluation samples one request may ask for.
pub const MAX_SAMPLES: usize = 20_000;

/// One curve with its name and the units its keys are shown in.
pub struct Entry {
    /// The channel (`ball.translateY`) or, for a curve that drives nothing, its node.
    pub name: String,
    /// The animCurve node, for curves of a scene.
    pub node: Option<String>,
    pub curve: Curve,
    pub units: CurveUnits,
}

/// The curves of an `.anim` file (strict read; warnings are returned).
pub fn from_anim(data: &[u8], name: &str) -> mayaio::Result<(Vec<Entry>, Vec<String>)> {
    let options = ReadOptions {
        strictness: Strictness::Lenient,
        ..ReadOptions::default()
    };
    let (f, diags) = file::read_bytes(data, &options).map_err(|e| e.with_source(name))?;
    let header = f.header.units(&mayaio::units::Units::default());
    let entries = f
        .curves()
        .map(|(e, fc)| Entry {
            name: e.channel(),
            node: None,
            curve: fc.curve.clone(),
            units: fc.file_units(&header),
        })
        .collect();
    Ok((entries, diags.iter().map(|d| d.to_string()).collect()))
}

/// The animCurve nodes of a scene, named by what they drive.
pub fn from_scene(scene: &Scene) -> mayaio::Result<Vec<Entry>> {
    Ok(anim_scene::curves(scene)?
        .into_iter()
        .map(|sc| {
            let units = curve_units(
                sc.curve.input(),
                sc.curve.output(),
                None,
                None,
                None,
                &sc.units,
            );
            Entry {
                name: sc
                    .driven
                    .first()
                    .map_or_else(|| sc.name.clone(), |d| d.channel()),
                node: Some(sc.name),
                curve: sc.curve,
                units,
            }
        })
        .collect())
}

/// The list for the curve picker.
pub fn list(entries: &[Entry]) -> Value {
    Value::Array(
        entries
            .iter()
            .enumerate()
            .map(|(i, e)| {
                json!({
                    "index": i,
                    "name": e.name,
                    "node": e.node,
                    "keys": e.curve.len(),
                })
            })
            .collect(),
    )
}

fn infinity_name(i: mayaio::anim::Infinity) -> Value {
    serde_json::to_value(i).unwrap_or(Value::Null)
}

/// One curve: keys (time, value, tangent types, handles) in file units, infinity modes,
/// the key range, and units.
pub fn detail(e: &Entry) -> Value {
    let u = &e.units;
    let (tx, vy) = (u.input_factor(), u.output_factor());
    let keys: Vec<Value> = e
        .curve
        .keys()
        .iter()
        .map(|k| {
            json!({
                "time": u.input_in_file(k.time),
                "value": k.value / vy,
                "in_type": k.in_type,
                "out_type": k.out_type,
                // The tangent vectors are three times the Bezier handle's offset; the
                // in-tangent points forward, so its handle sits behind the key.
                "in_handle": [(k.time - k.in_tangent.x / 3.0) / tx, (k.value - k.in_tangent.y / 3.0) / vy],
                "out_handle": [(k.time + k.out_tangent.x / 3.0) / tx, (k.value + k.out_tangent.y / 3.0) / vy],
                "breakdown": k.breakdown,
            })
        })
        .collect();
    let range = e.curve.time_range().map(|(a, b)| [a / tx, b / tx]);
    let values = e.curve.value_range().map(|(a, b)| [a / vy, b / vy]);
    json!({
        "name": e.name,
        "node": e.node,
        "weighted": e.curve.is_weighted(),
        "pre_infinity": infinity_name(e.curve.pre_infinity()),
        "post_infinity": infinity_name(e.curve.post_infinity()),
        "input_unit": u.input.as_ref().map_or("unitless".to_string(), |t| t.name().to_string()),
        "output_unit": u.output.name(),
        "time_range": range,
        "value_range": values,
        "keys": keys,
    })
}

/// `n` evenly spaced times from `from` to `to` (file units), evaluated by the library.
pub fn evaluate(e: &Entry, from: f64, to: f64, n: usize) -> Result<Value, String> {
    if !(from.is_finite() && to.is_finite() && to > from) {
        return Err(format!("need finite from < to, not {from}..{to}"));
    }
    let n = n.clamp(2, MAX_SAMPLES);
    let step = (to - from) / (n - 1) as f64;
    let times: Vec<f64> = (0..n).map(|i| from + step * i as f64).collect();
    let (tx, vy) = (e.units.input_factor(), e.units.output_factor());
    let seconds: Vec<f64> = times.iter().map(|t| t * tx).collect();
    let values: Vec<f64> = e
        .curve
        .evaluate_many(&seconds)
        .into_iter()
        .map(|v| v / vy)
        .collect();
    Ok(json!({"from": from, "to": to, "times": times, "values": values}))
}

/// The times a static page pre-renders: the key range with one range's margin on each
/// side, so that the infinity modes show.
pub fn static_span(e: &Entry) -> (f64, f64) {
    let tx = e.units.input_factor();
    match e.curve.time_range() {
        Some((a, b)) if b > a => {
            let (a, b) = (a / tx, b / tx);
            (a - (b - a), b + (b - a))
        }
        Some((a, _)) => (a / tx - 10.0, a / tx + 10.0),
        None => (0.0, 1.0),
    }
}
