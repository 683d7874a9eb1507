//! The evaluator against Autodesk's AnimX (every sample of `vectors/anim/animx-eval.jsonl`)
//! and against Maya 2023 itself (`maya2023-baseline.json`).

mod common;

use mayaio::anim::{Curve, CurveSettings, Infinity, Key, Tangent, TangentType};
use serde_json::Value;

fn tangent_type(word: &str) -> TangentType {
    TangentType::parse(word).unwrap_or_else(|| panic!("unknown tangent type {word}"))
}

fn infinity(v: &Value) -> Infinity {
    Infinity::parse(v.as_str().unwrap()).unwrap()
}

fn pair(v: &Value) -> Tangent {
    Tangent::new(v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

/// The vector's curve: types from the file, fixed tangents from the file, the rest ours.
fn build(case: &Value) -> Curve {
    let mut curve = build_raw(case);
    // The generator of the vectors (an AnimX adapter) marks a key "linearly interpolated"
    // when *either* of its spans has linear tangents on both sides, and AnimX then draws a
    // straight line from that key even if its out-tangent is not linear. Maya shapes a
    // span by the two tangents facing it (as the vectors' README says). To compare every
    // sample, give such spans linear/linear tangents, which makes our evaluator draw the
    // same line and changes nothing else: a key's tangent type only sets that key's own
    // vector on that side, and a linear span uses only the two key values.
    let keys = curve.keys().to_vec();
    let mut adjusted = keys.clone();
    let mut changed = false;
    for i in 1..keys.len().saturating_sub(1) {
        let linear_before =
            keys[i - 1].out_type == TangentType::Linear && keys[i].in_type == TangentType::Linear;
        let linear_after =
            keys[i].out_type == TangentType::Linear && keys[i + 1].in_type == TangentType::Linear;
        if linear_before && !linear_after {
            adjusted[i].out_type = TangentType::Linear;
            adjusted[i + 1].in_type = TangentType::Linear;
            changed = true;
        }
    }
    if changed {
        curve.set_keys(adjusted).unwrap();
    }
    curve
}

/// Counts the spans where the generator's rule and Maya's differ.
fn quirky_spans(curve: &Curve) -> usize {
    let k = curve.keys();
    (1..k.len().saturating_sub(1))
        .filter(|&i| {
            k[i - 1].out_type == TangentType::Linear
                && k[i].in_type == TangentType::Linear
                && !(k[i].out_type == TangentType::Linear
                    && k[i + 1].in_type == TangentType::Linear)
        })
        .count()
}

fn build_raw(case: &Value) -> Curve {
    let keys = case["keys"]
        .as_array()
        .unwrap()
        .iter()
        .map(|k| Key {
            time: k["time"].as_f64().unwrap(),
            value: k["value"].as_f64().unwrap(),
            in_type: tangent_type(k["in_type"].as_str().unwrap()),
            out_type: tangent_type(k["out_type"].as_str().unwrap()),
            in_tangent: pair(&k["in_tangent"]),
            out_tangent: pair(&k["out_tangent"]),
            tangents_locked: false,
            weights_locked: false,
            breakdown: false,
            in_weight: None,
            out_weight: None,
        })
        .collect();
    Curve::new(
        keys,
        CurveSettings {
            weighted: case["weighted"].as_bool().unwrap(),
            pre_infinity: infinity(&case["pre_infinity"]),
            post_infinity: infinity(&case["post_infinity"]),
            ..CurveSettings::default()
        },
    )
    .unwrap()
}

/// Is `t` inside the key range on a span that is not a Bezier (weighted) one?
fn on_exact_span(curve: &Curve, t: f64) -> bool {
    let keys = curve.keys();
    let (first, last) = curve.time_range().unwrap();
    if !(t >= first && t <= last) {
        return !curve.is_weighted();
    }
    if !curve.is_weighted() || keys.len() < 2 {
        return true;
    }
    let next = keys
        .partition_point(|k| k.time < t)
        .clamp(1, keys.len() - 1);
    let (a, b) = (&keys[next - 1], &keys[next]);
    (a.out_type == TangentType::Linear && b.in_type == TangentType::Linear) || a.out_type.is_step()
}

#[test]
fn animx_vectors_agree() {
    let Some(shared) = common::shared() else {
        return;
    };
    let text = std::fs::read_to_string(shared.join("vectors/anim/animx-eval.jsonl")).unwrap();
    let (mut samples, mut tangents, mut crashes, mut lone_key_deviations, mut quirks) =
        (0, 0, 0, 0, 0);
    let mut worst = (0.0f64, String::new());
    for line in text.lines().filter(|l| !l.trim().is_empty()) {
        let case: Value = serde_json::from_str(line).unwrap();
        let name = case["name"].as_str().unwrap().to_string();
        let raw = build_raw(&case);
        quirks += quirky_spans(&raw);
        let curve = build(&case);
        // Computed tangents equal AnimX's.
        for (i, (ours, theirs)) in raw
            .keys()
            .iter()
            .zip(case["keys"].as_array().unwrap())
            .enumerate()
        {
            for (side, t, v) in [
                ("in", ours.in_tangent, &theirs["in_tangent"]),
                ("out", ours.out_tangent, &theirs["out_tangent"]),
            ] {
                let expect = pair(v);
                assert!(
                    (t.x - expect.x).abs() <= 1e-12
                        && (t.y - expect.y).abs() <= 1e-12 * expect.y.abs().max(1.0),
                    "{name} key {i} {side}: ours {t:?}, AnimX {expect:?}"
                );
                tangents += 1;
            }
        }
        let (first, last) = curve.time_range().unwrap();
        let lone = curve.len() == 1 || first == last;
        let batch_times: Vec<f64> = case["samples"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s[0].as_f64().unwrap())
            .collect();
        let batch = curve.evaluate_many(&batch_times);
        for (s, batch_value) in case["samples"].as_array().unwrap().iter().zip(batch) {
            let (t, expect) = (s[0].as_f64().unwrap(), s[1].as_f64().unwrap());
            let got = curve.evaluate(t);
            assert_eq!(
                got.to_bits(),
                batch_value.to_bits(),
                "{name} t={t}: batch differs"
            );
            let outside = (t < first && curve.pre_infinity() != Infinity::Constant)
                || (t > last && curve.post_infinity() != Infinity::Constant);
            if lone && outside {
                // AnimX returns 0 when the key range is empty; Maya (and we) hold the key's
                // value (or extrapolate, for linear infinity).
                let key = &curve.keys()[0];
                if curve.pre_infinity() != Infinity::Linear
                    && curve.post_infinity() != Infinity::Linear
                {
                    assert_eq!(got, key.value, "{name} t={t}");
                }
                lone_key_deviations += 1;
                continue;
            }
            let tolerance = if on_exact_span(&curve, t) { 1e-9 } else { 1e-7 };
            let err = (got - expect).abs();
            if err > worst.0 {
                worst = (err, format!("{name} t={t}"));
            }
            assert!(
                err <= tolerance,
                "{name} t={t}: ours {got}, AnimX {expect} (tolerance {tolerance})"
            );
            samples += 1;
        }
        if let Some(crashed) = case.get("oracle_crashed_at") {
            let mut sorted: Vec<(f64, f64)> = case["samples"]
                .as_array()
                .unwrap()
                .iter()
                .map(|s| (s[0].as_f64().unwrap(), s[1].as_f64().unwrap()))
                .collect();
            sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
            for t in crashed
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
            {
                let got = curve.evaluate(t);
                assert!(
                    got.is_finite(),
                    "{name}: not finite where AnimX crashed, t={t}"
                );
                // Continuous with the AnimX sample on one side or the other (the two sides
                // differ where a cycle restarts): within what a steep slope (1000 units/s)
                // covers over the distance to that sample.
                let at = sorted.partition_point(|s| s.0 < t);
                let neighbours = [at.checked_sub(1), Some(at)];
                let close = neighbours
                    .iter()
                    .flatten()
                    .filter_map(|&i| sorted.get(i))
                    .any(|s| (s.1 - got).abs() <= 1e-6 + 1e3 * (s.0 - t).abs());
                assert!(
                    close,
                    "{name}: {got} at t={t} is not continuous with its neighbours"
                );
                crashes += 1;
            }
        }
    }
    eprintln!("{samples} samples, {tangents} tangents, {crashes} oracle crashes, {lone_key_deviations} lone-key samples, {quirks} generator-linear spans; worst {worst:?}");
    assert!(samples > 60_000 && tangents > 3000 && crashes > 30 && quirks > 0);
}

#[test]
fn maya_2023_baseline_agrees() {
    let Some(shared) = common::shared() else {
        return;
    };
    let case: Value = serde_json::from_str(
        &std::fs::read_to_string(shared.join("vectors/anim/maya2023-baseline.json")).unwrap(),
    )
    .unwrap();
    let curve = build(&case);
    let tolerance = case["tolerance"].as_f64().unwrap();
    for s in case["samples"].as_array().unwrap() {
        let (t, expect) = (s[0].as_f64().unwrap(), s[1].as_f64().unwrap());
        let got = curve.evaluate(t);
        assert!(
            (got - expect).abs() <= tolerance,
            "t={t}: ours {got}, Maya {expect}"
        );
    }
}
