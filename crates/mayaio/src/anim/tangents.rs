//! Tangent vectors of computed (non-fixed) tangent types, from the neighbouring keys.
//!
//! Vectors are in the curve's units (seconds, internal value units) and are three times
//! the Bezier handle offsets. What each type does, and how sure we are that it is Maya's:
//!
//! | type | vector | confidence |
//! |---|---|---|
//! | `linear`, `step`, `stepnext` | the chord to the neighbour on that side; `(1, 0)` at an open end | exact (AnimX vectors) |
//! | `flat` | `(d, 0)`, `d` the time to the neighbour on that side (the other side at an open end, 1 for a lone key) | exact (AnimX vectors) |
//! | `auto` | AnimX's `autoTangent`: the neighbours' chord slope, clamped between 0 and three times each one-sided slope; flat at the ends, and flat at a key equal to a neighbour (where AnimX overshoots and Maya does not) | exact (AnimX vectors; Maya's stored tangents in every corpus scene; issue 15's equal-neighbour keys) |
//! | `autoMix` / `autoEase` | the one-sided slopes blended by `g(c, f) = ½ + u(1 − c + 4cu²)`, `u = f − ½`, `f` the key's relative position between its neighbours, `c = 0` (mix) / `c = −½` (ease); 0 unless both one-sided slopes have the same sign; clamped to three times each; flat at the ends | exact (AnimX vectors) |
//! | `autoCustom` | the same family with `c` = [`TangentOptions::auto_custom_blend`] (default 0, = autoMix) — Maya takes `c` from a user preference the files do not record | medium |
//! | `spline` | the slope of the chord between the two neighbours; the one-sided chord at an end | high |
//! | `clamped` | spline, but both tangents flat when either neighbour's value is within [`TangentOptions::clamped_tolerance`] of the key's (Maya's docs: the span between two close keys goes flat) | medium |
//! | `plateau` | flat at the ends and at extrema; otherwise spline, flattened on a side whose handle would overshoot the neighbour's value (the gentler side's slope decides the bound) | medium |
//! | `slow` / `fast` | the spline slope times [`TangentOptions::slow_factor`] / [`TangentOptions::fast_factor`] (½ and 1½): slower / faster through the key | low — Maya's legacy types are undocumented |
//!
//! Every clamping type (the auto family, clamped, plateau) is flat at a key whose value
//! equals a neighbour's, and so on every key of a plateau; spline is not clamped and keeps
//! the neighbours' chord there, as Maya's spline does. `tests/anim_data/tangent_shapes.json`
//! holds these shapes as vectors (and where each expected value comes from).
//!
//! On non-weighted curves the auto family is normalised to unit length, as AnimX does
//! for Hermite spans (only the direction matters there). On weighted curves a computed
//! tangent of the non-auto types keeps a length pinned by [`Key::in_weight`] /
//! [`Key::out_weight`] and only changes direction.

use super::key::{Key, Tangent};
use super::types::TangentType;

/// Parameters of the computed tangent types that Maya keeps in preferences, not files.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TangentOptions {
    /// Clamped tangents go flat when a neighbour's value is within this distance of the
    /// key's value (internal units).
    pub clamped_tolerance: f64,
    /// The `c` of the autoMix/autoEase blending family used for autoCustom tangents,
    /// clamped to `[-0.5, 1]` (`-0.5` = autoEase, `0` = autoMix).
    pub auto_custom_blend: f64,
    /// Slope factor of slow tangents relative to spline.
    pub slow_factor: f64,
    /// Slope factor of fast tangents relative to spline.
    pub fast_factor: f64,
}

impl Default for TangentOptions {
    fn default() -> Self {
        TangentOptions {
            clamped_tolerance: 0.05,
            auto_custom_blend: 0.0,
            slow_factor: 0.5,
            fast_factor: 1.5,
        }
    }
}

/// The neighbourhood of one key: its time and value and those of its neighbours.
#[derive(Clone, Copy)]
struct Around {
    t: f64,
    v: f64,
    prev: Option<(f64, f64)>,
    next: Option<(f64, f64)>,
}

impl Around {
    fn of(keys: &[Key], i: usize) -> Self {
        let at = |j: usize| keys.get(j).map(|k| (k.time, k.value));
        Around {
            t: keys[i].time,
            v: keys[i].value,
            prev: i.checked_sub(1).and_then(at),
            next: at(i + 1),
        }
    }

    /// Time to the neighbour on the `inward` side, the other side at an open end, or 1.
    fn side_length(&self, inward: bool) -> f64 {
        let before = self.prev.map(|(pt, _)| self.t - pt);
        let after = self.next.map(|(nt, _)| nt - self.t);
        let (near, far) = if inward {
            (before, after)
        } else {
            (after, before)
        };
        near.or(far).unwrap_or(1.0)
    }

    /// The chord to the neighbour on that side, `(1, 0)` at an open end.
    fn chord(&self, inward: bool) -> Tangent {
        let side = if inward { self.prev } else { self.next };
        match side {
            Some((st, sv)) if inward => Tangent::new(self.t - st, self.v - sv),
            Some((st, sv)) => Tangent::new(st - self.t, sv - self.v),
            None => Tangent::FLAT,
        }
    }

    /// Slope of the spline tangent: the neighbours' chord, one-sided at the ends.
    fn spline_slope(&self) -> f64 {
        match (self.prev, self.next) {
            (Some((pt, pv)), Some((nt, nv))) => ratio(nv - pv, nt - pt),
            (Some((pt, pv)), None) => ratio(self.v - pv, self.t - pt),
            (None, Some((nt, nv))) => ratio(nv - self.v, nt - self.t),
            (None, None) => 0.0,
        }
    }
}

/// `a / b`, or 0 when `b` is 0 (keys at the same time) or the result is not finite.
fn ratio(a: f64, b: f64) -> f64 {
    let r = a / b;
    if r.is_finite() {
        r
    } else {
        0.0
    }
}

/// Computes every non-fixed tangent of `keys` (sorted by time) in place.
pub fn resolve(keys: &mut [Key], weighted: bool, options: &TangentOptions) {
    let computed: Vec<(Option<Tangent>, Option<Tangent>)> = (0..keys.len())
        .map(|i| {
            let around = Around::of(keys, i);
            let key = &keys[i];
            let tin = (key.in_type != TangentType::Fixed).then(|| {
                let t = compute(key.in_type, &around, true, weighted, options);
                pin_length(t, key.in_type, key.in_weight, weighted)
            });
            let tout = (key.out_type != TangentType::Fixed).then(|| {
                let t = compute(key.out_type, &around, false, weighted, options);
                pin_length(t, key.out_type, key.out_weight, weighted)
            });
            (tin, tout)
        })
        .collect();
    for (key, (tin, tout)) in keys.iter_mut().zip(computed) {
        if let Some(t) = tin {
            key.in_tangent = t;
        }
        if let Some(t) = tout {
            key.out_tangent = t;
        }
    }
}

/// Re-aims a computed tangent to keep a pinned length (weighted curves, non-auto types).
fn pin_length(t: Tangent, kind: TangentType, weight: Option<f64>, weighted: bool) -> Tangent {
    let auto_family = matches!(
        kind,
        TangentType::Auto | TangentType::AutoMix | TangentType::AutoEase | TangentType::AutoCustom
    );
    match weight {
        Some(w) if weighted && !auto_family && w.is_finite() && w >= 0.0 => {
            let len = t.length();
            if len > 0.0 && len.is_finite() {
                Tangent::new(t.x / len * w, t.y / len * w)
            } else {
                Tangent::new(w, 0.0)
            }
        }
        _ => t,
    }
}

fn compute(
    kind: TangentType,
    around: &Around,
    inward: bool,
    weighted: bool,
    options: &TangentOptions,
) -> Tangent {
    let along = |slope: f64| {
        let d = around.side_length(inward);
        Tangent::new(d, slope * d)
    };
    match kind {
        // Fixed tangents are never computed; keep the flat default should one get here.
        TangentType::Fixed => Tangent::FLAT,
        TangentType::Linear | TangentType::Step | TangentType::StepNext => around.chord(inward),
        TangentType::Flat => along(0.0),
        TangentType::Spline => along(around.spline_slope()),
        TangentType::Slow => along(around.spline_slope() * options.slow_factor),
        TangentType::Fast => along(around.spline_slope() * options.fast_factor),
        TangentType::Clamped => along(clamped_slope(around, options.clamped_tolerance)),
        TangentType::Plateau => along(plateau_slope(around, inward)),
        TangentType::Auto => normalised_unless(weighted, auto_tangent(around, inward)),
        TangentType::AutoMix => normalised_unless(weighted, blended(around, inward, 0.0)),
        TangentType::AutoEase => normalised_unless(weighted, blended(around, inward, -0.5)),
        TangentType::AutoCustom => {
            let c = options.auto_custom_blend.clamp(-0.5, 1.0);
            normalised_unless(weighted, blended(around, inward, c))
        }
    }
}

/// AnimX normalises auto tangents of Hermite (non-weighted) spans to unit length.
fn normalised_unless(weighted: bool, t: Tangent) -> Tangent {
    if weighted {
        return t;
    }
    let len = t.length();
    if len > 0.0 && len.is_finite() {
        Tangent::new(t.x / len, t.y / len)
    } else {
        t
    }
}

/// The x of an auto-family tangent, and the end-key case (flat, the length of the one
/// neighbouring span; zero for a lone key), as AnimX computes them.
fn auto_length(around: &Around, inward: bool) -> f64 {
    let before = around.prev.map(|(pt, _)| around.t - pt);
    let after = around.next.map(|(nt, _)| nt - around.t);
    let x = if inward {
        before.or(after).unwrap_or(0.0)
    } else {
        after.or(before).unwrap_or(0.0)
    };
    x.max(0.0)
}

/// Sign as AnimX's `signNoZero` compares them: positive and non-positive.
fn positive(x: f64) -> bool {
    x > 0.0
}

/// Maya's `auto` tangent: the neighbours' chord slope, zero at extrema and clamped so the
/// handle stays inside the value range of the neighbouring keys.
///
/// A key whose value equals a neighbour's (a one-sided slope of zero: the end of a hold,
/// the start of one, any key of a plateau) is flat. AnimX's rule puts a zero slope with
/// the negative ones, so a descent into a hold — keys (0, 10), (10, 0), (20, 0) — gets the
/// steep three-times-the-descent slope at the middle key and the span after it dips below
/// both of its keys (-4.32 at frame 14); Maya stores a flat tangent for every such key
/// (and AnimX's vectors hold none), so flat is the rule here.
fn auto_tangent(around: &Around, inward: bool) -> Tangent {
    let x = auto_length(around, inward);
    let (Some((pt, pv)), Some((nt, nv))) = (around.prev, around.next) else {
        return Tangent::new(x, 0.0);
    };
    let (t, v) = (around.t, around.v);
    let target = (nv - pv) / (nt - pt);
    let prev3 = 3.0 * (v - pv) / (t - pt);
    let next3 = 3.0 * (nv - v) / (nt - t);
    let hold = v == pv || v == nv;
    let slope = if hold || positive(prev3) != positive(next3) || positive(target) != positive(next3)
    {
        0.0
    } else if next3 >= 0.0 {
        target.min(next3).min(prev3)
    } else {
        target.max(next3).max(prev3)
    };
    Tangent::new(x, finite_or_zero(slope) * x)
}

/// autoMix / autoEase / autoCustom: the one-sided slopes blended by the cubic family
/// `g(c, f)`; zero unless the key lies between its neighbours' values.
fn blended(around: &Around, inward: bool, c: f64) -> Tangent {
    let x = auto_length(around, inward);
    let (Some((pt, pv)), Some((nt, nv))) = (around.prev, around.next) else {
        return Tangent::new(x, 0.0);
    };
    let (t, v) = (around.t, around.v);
    let prev_slope = (v - pv) / (t - pt);
    let next_slope = (nv - v) / (nt - t);
    let mut slope = 0.0;
    if prev_slope * next_slope > 0.0 {
        let f = (t - pt) / (nt - pt);
        let u = f - 0.5;
        let g = 0.5 + u * (1.0 - c + 4.0 * c * u * u);
        slope = prev_slope + g * (next_slope - prev_slope);
        slope = if next_slope > 0.0 {
            slope.min(3.0 * next_slope).min(3.0 * prev_slope)
        } else {
            slope.max(3.0 * next_slope).max(3.0 * prev_slope)
        };
    }
    Tangent::new(x, finite_or_zero(slope) * x)
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// Spline, but flat when either neighbour's value is within `tolerance` of the key's.
fn clamped_slope(around: &Around, tolerance: f64) -> f64 {
    let close =
        |side: Option<(f64, f64)>| side.is_some_and(|(_, sv)| (sv - around.v).abs() <= tolerance);
    if close(around.prev) || close(around.next) {
        0.0
    } else {
        around.spline_slope()
    }
}

/// Plateau: flat at the ends and at extrema; spline otherwise, flattened on a side whose
/// spline handle would pass the neighbour's value. The bound on each side is the
/// neighbour's value, or — when the other side is gentler — the value the gentler slope
/// reaches over this side's span, so the flat spots land where the curve levels off.
fn plateau_slope(around: &Around, inward: bool) -> f64 {
    let (Some((pt, pv)), Some((nt, nv))) = (around.prev, around.next) else {
        return 0.0;
    };
    let (t, v) = (around.t, around.v);
    let (dp, dn) = (pv - v, nv - v); // offsets of the neighbours' values from the key's
    if dp * dn >= 0.0 {
        return 0.0;
    }
    let slope = ratio(nv - pv, nt - pt);
    let (span_here, span_other, offset_here, offset_other) = if inward {
        (t - pt, nt - t, dp, dn)
    } else {
        (nt - t, t - pt, dn, dp)
    };
    // Offset of this side's handle end from the key's value (handle = tangent / 3).
    let handle = if inward {
        -slope * span_here / 3.0
    } else {
        slope * span_here / 3.0
    };
    // The other side is gentler: mirror its slope over this side's span for the bound.
    let bound = if (-offset_other / offset_here) < (span_other / span_here) {
        -offset_other * span_here / span_other
    } else {
        offset_here
    };
    let overshoots = (bound >= 0.0 && handle > bound) || (bound <= 0.0 && handle < bound);
    if overshoots {
        0.0
    } else {
        slope
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn keys(kind: TangentType, tv: &[(f64, f64)]) -> Vec<Key> {
        tv.iter().map(|&(t, v)| Key::new(t, v, kind)).collect()
    }

    fn resolved(kind: TangentType, tv: &[(f64, f64)], weighted: bool) -> Vec<Key> {
        let mut k = keys(kind, tv);
        resolve(&mut k, weighted, &TangentOptions::default());
        k
    }

    #[test]
    fn linear_flat_and_step_follow_the_chords() {
        let tv = [(0.0, 0.0), (1.0, 2.0), (3.0, 1.0)];
        let k = resolved(TangentType::Linear, &tv, false);
        assert_eq!(k[0].in_tangent, Tangent::FLAT);
        assert_eq!(k[1].in_tangent, Tangent::new(1.0, 2.0));
        assert_eq!(k[1].out_tangent, Tangent::new(2.0, -1.0));
        assert_eq!(k[2].out_tangent, Tangent::FLAT);
        let k = resolved(TangentType::Flat, &tv, true);
        assert_eq!(k[0].in_tangent, Tangent::new(1.0, 0.0));
        assert_eq!(k[2].out_tangent, Tangent::new(2.0, 0.0));
        let k = resolved(TangentType::Flat, &[(5.0, 1.0)], false);
        assert_eq!(k[0].out_tangent, Tangent::FLAT);
    }

    #[test]
    fn spline_uses_the_neighbours_chord() {
        let k = resolved(
            TangentType::Spline,
            &[(0.0, 0.0), (1.0, 5.0), (2.0, 2.0)],
            true,
        );
        assert_eq!(k[1].in_tangent, Tangent::new(1.0, 1.0));
        assert_eq!(k[0].out_tangent, Tangent::new(1.0, 5.0));
        assert_eq!(k[2].in_tangent, Tangent::new(1.0, -3.0));
    }

    #[test]
    fn auto_is_flat_at_extrema_and_clamped_to_the_value_range() {
        // The middle key is a maximum.
        let k = resolved(
            TangentType::Auto,
            &[(0.0, 0.0), (1.0, 5.0), (2.0, 2.0)],
            true,
        );
        assert_eq!(k[1].out_tangent, Tangent::new(1.0, 0.0));
        // Monotonic: the chord slope (1) is within 3x the one-sided slopes.
        let k = resolved(
            TangentType::Auto,
            &[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)],
            false,
        );
        let t = k[1].out_tangent;
        assert!((t.slope() - 1.0).abs() < 1e-15 && (t.length() - 1.0).abs() < 1e-15);
        // Near the top of a ramp the clamp to 3x the gentle side wins.
        let k = resolved(
            TangentType::Auto,
            &[(0.0, 0.0), (1.0, 9.9), (2.0, 10.0)],
            true,
        );
        assert!((k[1].out_tangent.slope() - 0.3).abs() < 1e-12);
        // A lone key has a zero vector, like AnimX.
        let k = resolved(TangentType::Auto, &[(0.0, 1.0)], true);
        assert_eq!(k[0].in_tangent, Tangent::new(0.0, 0.0));
    }

    /// The degenerate shapes real curves are full of: a key equal to a neighbour on either
    /// side (the start or end of a hold), and plateaus of equal keys. Maya stores flat
    /// tangents for every such auto key (issue 15); the clamping types agree; spline keeps
    /// the neighbours' chord (Maya's spline may overshoot).
    #[test]
    fn keys_equal_to_a_neighbour_are_flat_for_every_clamping_type() {
        let shapes: [&[(f64, f64)]; 5] = [
            &[(0.0, 10.0), (10.0, 0.0), (20.0, 0.0)], // descent into a hold
            &[(0.0, -10.0), (10.0, 0.0), (20.0, 0.0)], // ascent into a hold
            &[(0.0, 0.0), (10.0, 0.0), (20.0, 10.0)], // hold, then ascent
            &[(0.0, 0.0), (10.0, 0.0), (20.0, -10.0)], // hold, then descent
            &[(0.0, 5.0), (10.0, 5.0), (20.0, 5.0)],  // plateau
        ];
        let clamping = [
            TangentType::Auto,
            TangentType::AutoMix,
            TangentType::AutoEase,
            TangentType::AutoCustom,
            TangentType::Clamped,
            TangentType::Plateau,
        ];
        for tv in shapes {
            for kind in clamping {
                for weighted in [false, true] {
                    let k = resolved(kind, tv, weighted);
                    assert_eq!(k[1].in_tangent.slope(), 0.0, "{kind} {tv:?}");
                    assert_eq!(k[1].out_tangent.slope(), 0.0, "{kind} {tv:?}");
                }
            }
            let k = resolved(TangentType::Spline, tv, false);
            let chord = (tv[2].1 - tv[0].1) / 20.0;
            assert!((k[1].out_tangent.slope() - chord).abs() < 1e-15, "{tv:?}");
        }
        // The regression of issue 15: the span after the middle key stays on the hold.
        let keys: Vec<Key> = [(0.0, 10.0), (10.0, 0.0), (20.0, 0.0)]
            .iter()
            .map(|&(t, v)| Key::new(t, v, TangentType::Auto))
            .collect();
        let curve = crate::anim::Curve::from_keys(keys).unwrap();
        for f in 10..=20 {
            assert!(curve.evaluate(f64::from(f)).abs() < 1e-12, "frame {f}");
        }
        // Longer plateaus: every inner key flat, the ends of the hold too.
        let k = resolved(
            TangentType::Auto,
            &[(0.0, 3.0), (1.0, 1.0), (2.0, 1.0), (3.0, 1.0), (4.0, 2.0)],
            false,
        );
        for key in &k[1..4] {
            assert_eq!(key.out_tangent.slope(), 0.0);
            assert_eq!(key.in_tangent.slope(), 0.0);
        }
    }

    #[test]
    fn auto_ease_leans_to_the_nearer_neighbour() {
        let tv = [(0.0, 0.0), (0.8, 1.0), (1.0, 1.5)];
        let mix = resolved(TangentType::AutoMix, &tv, true)[1]
            .out_tangent
            .slope();
        let ease = resolved(TangentType::AutoEase, &tv, true)[1]
            .out_tangent
            .slope();
        // One-sided slopes 1.25 and 2.5; f = 0.8: mix blends linearly, ease leans further.
        assert!((mix - (1.25 + 0.8 * 1.25)).abs() < 1e-12);
        assert!((ease - (1.25 + 0.896 * 1.25)).abs() < 1e-12);
        // Steep on one side: the blend is clamped to three times the gentle side.
        let steep = resolved(
            TangentType::AutoMix,
            &[(0.0, 0.0), (0.8, 1.0), (1.0, 3.0)],
            true,
        );
        assert!((steep[1].out_tangent.slope() - 3.75).abs() < 1e-12);
    }

    #[test]
    fn clamped_and_plateau_avoid_overshoot() {
        let tv = [(0.0, 0.0), (1.0, 0.01), (2.0, 5.0)];
        let k = resolved(TangentType::Clamped, &tv, false);
        assert_eq!(k[1].in_tangent.slope(), 0.0);
        assert_eq!(k[1].out_tangent.slope(), 0.0);
        let k = resolved(
            TangentType::Clamped,
            &[(0.0, 0.0), (1.0, 1.0), (2.0, 5.0)],
            false,
        );
        assert_eq!(k[1].out_tangent.slope(), 2.5);
        let k = resolved(
            TangentType::Plateau,
            &[(0.0, 0.0), (1.0, 5.0), (2.0, 2.0)],
            false,
        );
        assert_eq!(k[1].out_tangent.slope(), 0.0);
        assert_eq!(k[0].out_tangent.slope(), 0.0);
        let k = resolved(
            TangentType::Plateau,
            &[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)],
            false,
        );
        assert_eq!(k[1].out_tangent.slope(), 1.0);
    }

    #[test]
    fn pinned_weights_keep_their_length() {
        let mut k = keys(TangentType::Spline, &[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]);
        k[1].out_weight = Some(0.5);
        resolve(&mut k, true, &TangentOptions::default());
        assert!((k[1].out_tangent.length() - 0.5).abs() < 1e-15);
        assert!((k[1].out_tangent.slope() - 1.0).abs() < 1e-15);
        resolve(&mut k, false, &TangentOptions::default());
        assert_eq!(k[1].out_tangent, Tangent::new(1.0, 1.0));
    }

    #[test]
    fn equal_times_never_produce_nan() {
        let tv = [(0.0, 0.0), (1.0, 1.0), (1.0, 2.0), (2.0, 0.0)];
        for kind in TangentType::ALL {
            let k = resolved(kind, &tv, kind == TangentType::Auto);
            for key in &k {
                if kind != TangentType::Fixed {
                    assert!(
                        key.in_tangent.is_finite() && key.out_tangent.is_finite(),
                        "{kind}"
                    );
                }
            }
        }
    }
}
