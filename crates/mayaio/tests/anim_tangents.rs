//! Computed tangents against their oracles:
//!
//! - Maya's own: every tangent vector Maya stored (`.kix/.kiy/.kox/.koy`) beside a computed
//!   tangent type in the corpus's scenes (`corpus/ma`, `corpus/ma-anim`), compared with the
//!   vector our rules compute from the keys (direction, which is all a stored unit vector
//!   carries on non-weighted curves; direction and length on weighted ones).
//! - `anim_data/tangent_shapes.json`: the degenerate shapes AnimX's vectors never hold (a key
//!   equal to a neighbour, plateaus), and two curves with Maya-stored tangents; see its
//!   generator for where each expected value comes from.
//! - A hand-written scene of issue 15's failing shape, through the scene API.

mod common;

use std::collections::BTreeMap;

use mayaio::anim::scene;
use mayaio::anim::{Curve, Key, Tangent, TangentType};
use mayaio::scene::Scene;
use serde_json::Value;

/// Angle between two tangent vectors (radians).
fn angle(a: Tangent, b: Tangent) -> f64 {
    (a.y.atan2(a.x) - b.y.atan2(b.x)).abs()
}

const TOLERANCE: f64 = 1e-9;

#[derive(Default, Debug)]
struct Tally {
    compared: usize,
    within: usize,
    worst: f64,
}

#[test]
fn maya_stored_tangents_equal_the_computed_ones_in_every_corpus_scene() {
    let Some(shared) = common::shared() else {
        return;
    };
    let mut files = common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]);
    files.extend(common::files_with_suffix(
        &shared.join("corpus/ma-anim"),
        &[".ma"],
    ));
    let mut tallies: BTreeMap<String, Tally> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut scenes_with = 0;
    for path in &files {
        let scene = Scene::read(path.to_str().unwrap()).unwrap();
        let mut any = false;
        for node in scene::curve_nodes(&scene) {
            let arrays = scene::node_arrays(&node).unwrap();
            let curve = arrays.to_curve().unwrap();
            let computed = curve.computed_keys();
            // Both in the curve's (time-sorted) order; the arrays are in file order, which
            // Maya always writes sorted.
            let at = |v: &[Option<f64>], i: usize| v.get(i).copied().flatten();
            for (i, key) in computed.iter().enumerate() {
                let sides = [
                    (key.in_type, key.in_tangent, &arrays.kix, &arrays.kiy),
                    (key.out_type, key.out_tangent, &arrays.kox, &arrays.koy),
                ];
                for (kind, ours, xs, ys) in sides {
                    if kind == TangentType::Fixed {
                        continue;
                    }
                    let (Some(x), Some(y)) = (at(xs, i), at(ys, i)) else {
                        continue;
                    };
                    any = true;
                    let stored = Tangent::new(x, y);
                    let mut d = angle(ours, stored);
                    if curve.is_weighted() {
                        d = d.max((ours.length() - stored.length()).abs());
                    }
                    let label = format!(
                        "{kind}{}",
                        if curve.is_weighted() {
                            " (weighted)"
                        } else {
                            ""
                        }
                    );
                    let t = tallies.entry(label).or_default();
                    t.compared += 1;
                    t.worst = t.worst.max(d);
                    if d <= TOLERANCE {
                        t.within += 1;
                    } else {
                        failures.push(format!(
                            "{} {} key {i}: stored ({x}, {y}), computed {ours:?}",
                            path.display(),
                            node.name()
                        ));
                    }
                }
            }
        }
        scenes_with += usize::from(any);
    }
    let compared: usize = tallies.values().map(|t| t.compared).sum();
    eprintln!(
        "Maya-stored tangents beside computed types: {compared} in {scenes_with} of {} scenes \
         (agreement within {TOLERANCE:e} rad):",
        files.len()
    );
    for (kind, t) in &tallies {
        eprintln!(
            "  {kind:<12} {} of {} equal, worst {:.1e}",
            t.within, t.compared, t.worst
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(
        compared >= 150 && scenes_with >= 5,
        "the corpus holds 157 such tangents in 8 scenes; found {compared} in {scenes_with}"
    );
}

fn tangent_type(v: &Value) -> TangentType {
    TangentType::parse(v.as_str().unwrap()).unwrap()
}

fn pair(v: &Value) -> Tangent {
    Tangent::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn tangent_shape_vectors() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/anim_data/tangent_shapes.json"
    );
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let cases = doc["cases"].as_array().unwrap();
    assert!(cases.len() >= 40);
    let (mut slopes, mut samples, mut from_maya) = (0, 0, 0);
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let keys: Vec<Key> = case["keys"]
            .as_array()
            .unwrap()
            .iter()
            .map(|k| {
                let mut key = Key::new(
                    k["time"].as_f64().unwrap(),
                    k["value"].as_f64().unwrap(),
                    tangent_type(&k["in_type"]),
                )
                .with_types(tangent_type(&k["in_type"]), tangent_type(&k["out_type"]));
                if !k["in_tangent"].is_null() {
                    key = key
                        .with_in_tangent(pair(&k["in_tangent"]))
                        .with_out_tangent(pair(&k["out_tangent"]));
                }
                key
            })
            .collect();
        let mut curve = Curve::from_keys(keys).unwrap();
        curve.set_weighted(case["weighted"].as_bool().unwrap());
        let maya = case["source"].as_str().unwrap().starts_with("maya-stored");
        for (i, expected) in case["slopes"].as_array().unwrap().iter().enumerate() {
            let Some(sides) = expected.as_array() else {
                continue;
            };
            let k = &curve.keys()[i];
            for (side, got) in [(0, k.in_tangent), (1, k.out_tangent)] {
                let Some(want) = sides[side].as_f64() else {
                    continue;
                };
                assert!(
                    (got.slope() - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "{name}: key {i} side {side}: {} vs {want}",
                    got.slope()
                );
                slopes += 1;
                from_maya += usize::from(maya);
            }
        }
        for s in case["samples"].as_array().into_iter().flatten() {
            let (t, want) = (s[0].as_f64().unwrap(), s[1].as_f64().unwrap());
            let got = curve.evaluate(t);
            assert!((got - want).abs() < 1e-9, "{name} at {t}: {got} vs {want}");
            samples += 1;
        }
    }
    assert!(
        slopes >= 200 && samples >= 500 && from_maya >= 6,
        "{slopes} {samples} {from_maya}"
    );
}

/// Issue 15's shape as Maya writes it: all auto, the middle key's stored tangent flat; a
/// second curve of the same keys without stored tangents must come out the same.
const HOLD_SCENE: &str = "//Maya ASCII 2024 scene\n//Codeset: UTF-8\nrequires maya \"2024\";\n\
currentUnit -l centimeter -a degree -t film;\n\
createNode transform -n \"leg\";\n\
createNode animCurveTL -n \"leg_translateY\";\n\
\tsetAttr \".tan\" 18;\n\tsetAttr \".wgt\" no;\n\
\tsetAttr -s 3 \".ktv[0:2]\"  0 10 10 0 20 0;\n\
\tsetAttr -s 3 \".kix[0:2]\"  1 1 1;\n\tsetAttr -s 3 \".kiy[0:2]\"  0 0 0;\n\
\tsetAttr -s 3 \".kox[0:2]\"  1 1 1;\n\tsetAttr -s 3 \".koy[0:2]\"  0 0 0;\n\
createNode animCurveTL -n \"leg_translateZ\";\n\
\tsetAttr \".tan\" 18;\n\tsetAttr \".wgt\" no;\n\
\tsetAttr -s 3 \".ktv[0:2]\"  0 10 10 0 20 0;\n\
connectAttr \"leg_translateY.o\" \"leg.ty\";\n\
connectAttr \"leg_translateZ.o\" \"leg.tz\";\n";

#[test]
fn a_descent_into_a_hold_stays_on_the_hold() {
    let scene = Scene::parse(HOLD_SCENE.as_bytes().to_vec()).unwrap();
    for plug in ["leg.ty", "leg.tz"] {
        let c = scene::curve_for(&scene, plug).unwrap().curve;
        for frame in 10..=20 {
            let v = c.evaluate(f64::from(frame) / 24.0);
            assert!(
                v.abs() < 1e-12,
                "{plug} at frame {frame}: {v} (was -4.32 at 14)"
            );
        }
        let k = &c.computed_keys()[1];
        assert_eq!((k.in_tangent.slope(), k.out_tangent.slope()), (0.0, 0.0));
    }
    let ty = scene::curve_for(&scene, "leg.ty").unwrap().curve;
    let s = ty.tangent_sources();
    assert_eq!((s.stored, s.computed), (6, 0));
    let tz = scene::curve_for(&scene, "leg.tz").unwrap().curve;
    assert_eq!(tz.tangent_sources().computed, 6);
}
