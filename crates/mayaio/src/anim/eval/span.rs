//! One span between two keys, compiled for evaluation: a cubic in `t - t0` (Hermite,
//! linear and step spans) or a weighted Bezier with its handles clamped so that time never
//! runs backwards.
//!
//! The arithmetic follows Autodesk's AnimX evaluator step by step (same operations, same
//! order) so that results agree to rounding: the handles at one third, Hermite's
//! "tangents parallel to the chord means a straight line" rule, the Bezier handle
//! clamping inside the monotonicity ellipse, and the parameter snapping near the ends.

use super::cubic;
use crate::anim::key::Key;
use crate::anim::types::TangentType;

/// AnimX's tolerance for "the same time".
pub(crate) const TIME_EPSILON: f64 = 1e-10;

/// A compiled span.
#[derive(Debug, Clone)]
pub(crate) enum Span {
    /// `((c[0] d + c[1]) d + c[2]) d + c[3]` with `d = t - t0`.
    Poly { t0: f64, c: [f64; 4] },
    /// A weighted (Bezier) span.
    Bezier(Box<BezierSpan>),
}

impl Span {
    #[inline]
    pub(crate) fn eval(&self, t: f64) -> f64 {
        match self {
            Span::Poly { t0, c } => {
                let d = t - t0;
                d * (d * (d * c[0] + c[1]) + c[2]) + c[3]
            }
            Span::Bezier(b) => b.eval(t),
        }
    }

    /// A span that holds one value.
    fn constant(t0: f64, v: f64) -> Span {
        Span::Poly {
            t0,
            c: [0.0, 0.0, 0.0, v],
        }
    }

    /// Compiles the span from `k0` to `k1` (whose tangents are resolved).
    pub(crate) fn compile(k0: &Key, k1: &Key, weighted: bool) -> Span {
        let (t0, v0, t1, v1) = (k0.time, k0.value, k1.time, k1.value);
        let dx = t1 - t0;
        if dx.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            // Keys at the same time: the span has no inside; never evaluated in range.
            return Span::constant(t0, v0);
        }
        if k0.out_type == TangentType::Linear && k1.in_type == TangentType::Linear {
            let slope = (v1 - v0) / dx;
            return Span::Poly {
                t0,
                c: [0.0, 0.0, finite(slope), v0],
            };
        }
        match k0.out_type {
            TangentType::Step => return Span::constant(t0, v0),
            TangentType::StepNext => return Span::constant(t0, v1),
            _ => {}
        }
        // Handle positions, as AnimX computes them.
        const THIRD: f64 = 1.0 / 3.0;
        let x1 = t0 + k0.out_tangent.x * THIRD;
        let y1 = v0 + k0.out_tangent.y * THIRD;
        let x2 = t1 - k1.in_tangent.x * THIRD;
        let y2 = v1 - k1.in_tangent.y * THIRD;
        if weighted {
            Span::Bezier(Box::new(BezierSpan::new(t0, v0, x1, y1, x2, y2, t1, v1)))
        } else {
            hermite(t0, v0, x1, y1, x2, y2, t1, v1)
        }
    }
}

fn finite(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

/// `|a - b| <= eps`.
#[inline]
pub(crate) fn equivalent(a: f64, b: f64, eps: f64) -> bool {
    (a - b).abs() <= eps
}

/// A Hermite span through the handle points (only the slopes of the handles matter; a
/// vertical handle counts as flat).
#[allow(clippy::too_many_arguments)]
fn hermite(t0: f64, v0: f64, x1: f64, y1: f64, x2: f64, y2: f64, t1: f64, v1: f64) -> Span {
    let dx = t1 - t0;
    let dy = v1 - v0;
    let (tx0, ty0) = (x1 - t0, y1 - v0);
    let (tx1, ty1) = (t1 - x2, v1 - y2);
    // Handles parallel to the chord: a straight line. The relative tolerance matters for
    // time-to-time curves, whose values are about 1e8 times their times.
    const PARALLEL: f64 = 2e-7;
    let c = if equivalent(dx * ty0, dy * tx0, (PARALLEL * dx * ty0).abs())
        && equivalent(dx * ty1, dy * tx1, (PARALLEL * dx * ty1).abs())
    {
        [0.0, 0.0, dy / dx, v0]
    } else {
        let m1 = if tx0 != 0.0 { ty0 / tx0 } else { 0.0 };
        let m2 = if tx1 != 0.0 { ty1 / tx1 } else { 0.0 };
        let length = 1.0 / (dx * dx);
        let d1 = dx * m1;
        let d2 = dx * m2;
        [
            (d1 + d2 - dy - dy) * length / dx,
            (dy + dy + dy - d1 - d1 - d2) * length,
            m1,
            v0,
        ]
    };
    if c.iter().all(|x| x.is_finite()) {
        Span::Poly { t0, c }
    } else {
        // Only reachable with absurd magnitudes (overflow); hold the start value.
        Span::constant(t0, v0)
    }
}

/// A weighted span: `x(u)` and `y(u)` in power form over the parameter `u` in `[0, 1]`,
/// `x` normalised to the span (0 at the start key, 1 at the end key).
#[derive(Debug, Clone)]
pub(crate) struct BezierSpan {
    t0: f64,
    t1: f64,
    range: f64,
    /// Handles at 1/3 and 2/3: the parameter equals normalised time.
    linear: bool,
    /// `x(u) = ((x[0] u + x[1]) u + x[2]) u`.
    x: [f64; 3],
    /// `y(u) = ((y[0] u + y[1]) u + y[2]) u + y[3]`.
    y: [f64; 4],
    /// Samples of the inverse of `x` that bracket the solve (unused when `linear`).
    inverse: [f64; cubic::STEPS + 1],
}

impl BezierSpan {
    #[allow(clippy::too_many_arguments)]
    fn new(t0: f64, v0: f64, x1: f64, y1: f64, x2: f64, y2: f64, t1: f64, v1: f64) -> Self {
        let range = t1 - t0;
        let mut nx1 = (x1 - t0) / range;
        let mut nx2 = (x2 - t0) / range;
        let (mut y1, mut y2) = (y1, y2);
        let linear = equivalent(nx1, 1.0 / 3.0, 1e-6) && equivalent(nx2, 2.0 / 3.0, 1e-6);
        let (old1, old2) = (nx1, nx2);
        // Keep x(u) monotonic: handles inside the span, and inside the ellipse past it.
        if nx1 < 0.0 {
            nx1 = 0.0;
        }
        if nx2 > 1.0 {
            nx2 = 1.0;
        }
        if nx1 > 1.0 || nx2 < 0.0 {
            check_monotonic(&mut nx1, &mut nx2);
        }
        // Moved handles keep their direction: scale their value offsets with them.
        if nx1 != old1 && !equivalent(old1, 0.0, TIME_EPSILON) {
            y1 = v0 + (y1 - v0) * nx1 / old1;
        }
        if nx2 != old2 && !equivalent(old2, 1.0, TIME_EPSILON) {
            y2 = v1 - (v1 - y2) * (1.0 - nx2) / (1.0 - old2);
        }
        let px = bezier_to_power(0.0, nx1, nx2, 1.0);
        let py = bezier_to_power(v0, y1, y2, v1);
        let x = [px[0], px[1], px[2]];
        let mut span = BezierSpan {
            t0,
            t1,
            range,
            linear,
            x,
            y: py,
            inverse: [0.0; cubic::STEPS + 1],
        };
        if !linear {
            span.inverse = cubic::inverse_table(x);
        }
        if !span.x.iter().chain(span.y.iter()).all(|c| c.is_finite()) {
            // Overflowing magnitudes: fall back to the chord.
            span.linear = true;
            span.y = [0.0, 0.0, v1 - v0, v0];
            if !span.y.iter().all(|c| c.is_finite()) {
                span.y = [0.0, 0.0, 0.0, v0];
            }
        }
        span
    }

    #[inline]
    fn eval(&self, t: f64) -> f64 {
        let s = if equivalent(t, self.t0, TIME_EPSILON) {
            0.0
        } else if equivalent(t, self.t1, TIME_EPSILON) {
            1.0
        } else {
            (t - self.t0) / self.range
        };
        let u = if self.linear {
            s
        } else {
            cubic::solve_with_table(self.x, &self.inverse, s)
        };
        let y = &self.y;
        u * (u * (u * y[0] + y[1]) + y[2]) + y[3]
    }
}

/// Bezier control values `a b c d` to power-form coefficients, highest degree first.
fn bezier_to_power(a: f64, b: f64, c: f64, d: f64) -> [f64; 4] {
    let e = b - a;
    let f = c - b;
    let g = d - c;
    let h = f - e;
    [g - f - h, h + h + h, e + e + e, a]
}

/// Moves handles that leave `[0, 1]` back inside the region where `x(u)` is monotonic,
/// giving preference to the first handle.
fn check_monotonic(x1: &mut f64, x2: &mut f64) {
    // Work on the control vector [0, x1, 1 - x2, 1], which is symmetric in x1 and x2.
    *x2 = 1.0 - *x2;
    if *x1 < 0.0 {
        *x1 = 0.0;
    }
    if *x2 < 0.0 {
        *x2 = 0.0;
    }
    if *x1 > 1.0 || *x2 > 1.0 {
        // Outside the ellipse x1² + x2² − 2(x1 + x2) + x1 x2 + 1 ≤ 0, x(u) turns back.
        let d = *x1 * (*x1 - 2.0 + *x2) + *x2 * (*x2 - 2.0) + 1.0;
        if d + TIME_EPSILON > 0.0 {
            constrain_inside_bounds(x1, x2);
        }
    }
    *x2 = 1.0 - *x2;
}

/// Solves the ellipse for `x2` given `x1` (or pins both at the ellipse's extreme).
fn constrain_inside_bounds(x1: &mut f64, x2: &mut f64) {
    const FOUR_THIRDS: f64 = 4.0 / 3.0;
    const ONE_THIRD: f64 = 1.0 / 3.0;
    if *x1 + TIME_EPSILON < FOUR_THIRDS {
        let b = *x1 - 2.0;
        let c = *x1 - 1.0;
        let discr = (b * b - 4.0 * c * c).max(0.0).sqrt();
        let root = (-b + discr) * 0.5;
        if *x2 + TIME_EPSILON > root {
            *x2 = root - TIME_EPSILON;
        } else {
            let root = (-b - discr) * 0.5;
            if *x2 < root + TIME_EPSILON {
                *x2 = root + TIME_EPSILON;
            }
        }
    } else {
        *x1 = FOUR_THIRDS - TIME_EPSILON;
        *x2 = ONE_THIRD - TIME_EPSILON;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::key::Tangent;

    #[test]
    fn handles_at_thirds_make_a_straight_weighted_line() {
        let k0 = Key::fixed(0.0, 0.0, Tangent::FLAT, Tangent::new(1.0, 1.0));
        let k1 = Key::fixed(1.0, 1.0, Tangent::new(1.0, 1.0), Tangent::FLAT);
        let span = Span::compile(&k0, &k1, true);
        for i in 0..=10 {
            let t = i as f64 / 10.0;
            assert!((span.eval(t) - t).abs() < 1e-15);
        }
    }

    #[test]
    fn long_handles_are_clamped_and_time_stays_monotonic() {
        // Handles reaching far past the other key.
        let k0 = Key::fixed(0.0, 0.0, Tangent::FLAT, Tangent::new(30.0, 30.0));
        let k1 = Key::fixed(1.0, 1.0, Tangent::new(30.0, -30.0), Tangent::FLAT);
        let span = Span::compile(&k0, &k1, true);
        for i in 0..=1000 {
            assert!(span.eval(i as f64 / 1000.0).is_finite());
        }
        assert_eq!(span.eval(0.0), 0.0);
        assert!((span.eval(1.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn vertical_hermite_tangent_acts_flat() {
        let k0 = Key::fixed(0.0, 0.0, Tangent::FLAT, Tangent::new(0.0, 1.0));
        let k1 = Key::fixed(1.0, 0.0, Tangent::FLAT, Tangent::FLAT);
        let span = Span::compile(&k0, &k1, false);
        assert_eq!(span.eval(0.5), 0.0);
    }
}
