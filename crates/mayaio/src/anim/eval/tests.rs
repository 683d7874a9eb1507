use super::infinity::round_to_tick;

use crate::anim::curve::{Curve, CurveSettings};
use crate::anim::key::{Key, Tangent};
use crate::anim::types::{Infinity, TangentType};

fn curve(keys: &[(f64, f64)], kind: TangentType, pre: Infinity, post: Infinity) -> Curve {
    let keys = keys.iter().map(|&(t, v)| Key::new(t, v, kind)).collect();
    Curve::new(
        keys,
        CurveSettings {
            pre_infinity: pre,
            post_infinity: post,
            ..CurveSettings::default()
        },
    )
    .unwrap()
}

#[test]
fn keys_and_linear_spans() {
    let c = curve(
        &[(0.0, 0.0), (1.0, 2.0), (2.0, 0.0)],
        TangentType::Linear,
        Infinity::Constant,
        Infinity::Constant,
    );
    assert_eq!(c.evaluate(-5.0), 0.0);
    assert_eq!(c.evaluate(0.5), 1.0);
    assert_eq!(c.evaluate(1.0), 2.0);
    // Within 1e-10 before a key: its value; just after: the next span (as AnimX).
    assert_eq!(c.evaluate(1.0 - 5e-11), 2.0);
    assert!(c.evaluate(1.0 + 5e-11) < 2.0);
    assert_eq!(c.evaluate(1.5), 1.0);
    assert_eq!(c.evaluate(9.0), 0.0);
    assert_eq!(Curve::from_keys(vec![]).unwrap().evaluate(1.0), 0.0);
}

#[test]
fn step_spans_hold_or_jump() {
    let c = curve(
        &[(0.0, 1.0), (1.0, 2.0)],
        TangentType::Step,
        Infinity::Constant,
        Infinity::Constant,
    );
    assert_eq!(c.evaluate(0.999), 1.0);
    assert_eq!(c.evaluate(1.0), 2.0);
    let c = curve(
        &[(0.0, 1.0), (1.0, 2.0)],
        TangentType::StepNext,
        Infinity::Constant,
        Infinity::Constant,
    );
    assert_eq!(c.evaluate(0.001), 2.0);
    assert_eq!(c.evaluate(0.0), 1.0);
}

#[test]
fn cycles_repeat_and_cycle_relative_offsets() {
    let keys = [(0.0, 0.0), (1.0, 1.0)];
    let c = curve(&keys, TangentType::Linear, Infinity::Cycle, Infinity::Cycle);
    assert!((c.evaluate(2.25) - 0.25).abs() < 1e-8);
    assert!((c.evaluate(-0.75) - 0.25).abs() < 1e-8);
    let c = curve(
        &keys,
        TangentType::Linear,
        Infinity::CycleRelative,
        Infinity::CycleRelative,
    );
    assert!((c.evaluate(2.25) - 2.25).abs() < 1e-8);
    assert!((c.evaluate(-0.75) + 0.75).abs() < 1e-8);
    let c = curve(
        &keys,
        TangentType::Linear,
        Infinity::Oscillate,
        Infinity::Oscillate,
    );
    assert!((c.evaluate(1.25) - 0.75).abs() < 1e-8);
    assert!((c.evaluate(2.25) - 0.25).abs() < 1e-8);
    assert!((c.evaluate(-0.25) - 0.25).abs() < 1e-8);
    // Linear tangents are flat at the open ends, so linear infinity continues flat ...
    let c = curve(
        &keys,
        TangentType::Linear,
        Infinity::Linear,
        Infinity::Linear,
    );
    assert_eq!(c.evaluate(3.0), 1.0);
    // ... and spline end tangents (the one-sided chord) continue the slope.
    let c = curve(
        &keys,
        TangentType::Spline,
        Infinity::Linear,
        Infinity::Linear,
    );
    assert!((c.evaluate(3.0) - 3.0).abs() < 1e-12);
    assert!((c.evaluate(-2.0) + 2.0).abs() < 1e-12);
}

#[test]
fn single_keys_stay_constant_under_every_infinity() {
    for inf in Infinity::ALL {
        let c = curve(&[(1.0, 4.0)], TangentType::Auto, inf, inf);
        for t in [-10.0, 0.0, 1.0, 2.0, 1e9] {
            assert_eq!(c.evaluate(t), 4.0, "{inf} at {t}");
        }
    }
    // A single key with a sloped fixed tangent and linear infinity extrapolates.
    let key = Key::fixed(0.0, 0.0, Tangent::new(1.0, 2.0), Tangent::new(1.0, 3.0));
    let mut c = Curve::from_keys(vec![key]).unwrap();
    c.set_infinity(Infinity::Linear, Infinity::Linear);
    assert!((c.evaluate(1.0) - 3.0).abs() < 1e-12);
    assert!((c.evaluate(-1.0) + 2.0).abs() < 1e-12);
}

#[test]
fn hostile_times_never_give_nan() {
    // Key times that are not on ticks, so folded times keep landing just outside.
    let keys = [
        (0.1234567891, 1.0),
        (0.1234567891 + 1.0 / 3.0, -2.0),
        (0.9876543219, 5.0),
    ];
    for pre in Infinity::ALL {
        for post in Infinity::ALL {
            let c = curve(&keys, TangentType::Auto, pre, post);
            for i in -2000..4000 {
                let t = keys[0].0 + i as f64 * 1e-3 + 1e-12 * (i % 7) as f64;
                let v = c.evaluate(t);
                assert!(v.is_finite(), "{pre}/{post} at {t}");
            }
            for t in [keys[2].0 + 1e-13, keys[0].0 - 1e-13, 1e12, -1e12, 1e300] {
                assert!(c.evaluate(t).is_finite(), "{pre}/{post} at {t}");
            }
            assert!(c.evaluate(f64::NAN).is_nan());
        }
    }
}

#[test]
fn batch_matches_single_evaluation_sorted_or_not() {
    let keys: Vec<(f64, f64)> = (0..50)
        .map(|i| (i as f64 * 0.1, ((i * 7919) % 13) as f64))
        .collect();
    for kind in [
        TangentType::Auto,
        TangentType::Spline,
        TangentType::Linear,
        TangentType::Step,
    ] {
        for weighted in [false, true] {
            let mut c = curve(&keys, kind, Infinity::Oscillate, Infinity::CycleRelative);
            c.set_weighted(weighted);
            let sorted: Vec<f64> = (0..20_000).map(|i| -3.0 + i as f64 * 0.0005).collect();
            let shuffled: Vec<f64> = (0..20_000)
                .map(|i| -3.0 + ((i * 7841) % 20_000) as f64 * 0.0005)
                .collect();
            for times in [&sorted, &shuffled] {
                let batch = c.evaluate_many(times);
                for (t, v) in times.iter().zip(&batch) {
                    assert_eq!(*v, c.evaluate(*t), "{kind} weighted={weighted} t={t}");
                }
            }
            let mut par = vec![0.0; sorted.len()];
            c.evaluator().evaluate_into_parallel(&sorted, &mut par);
            assert_eq!(par, c.evaluate_many(&sorted));
        }
    }
}

#[test]
fn ticks() {
    assert_eq!(round_to_tick(1.0), 1.0);
    assert_eq!(round_to_tick(0.5 / 141_120_000.0 * 0.99), 0.0);
    assert_eq!(round_to_tick(1e300), i64::MAX as f64 / 141_120_000.0);
}
