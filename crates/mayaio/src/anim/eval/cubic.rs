//! The cubic solve of weighted spans: find `u` in `[0, 1]` with `x(u) = s`, where `x` is
//! non-decreasing with `x(0) = 0` and `x(1) = 1` (the span compiler guarantees it by
//! clamping the handles).
//!
//! Safeguarded Newton: Newton steps from `u = s`, kept inside a shrinking bracket and
//! replaced by bisection whenever a step would leave it (flat spots, inflections). It
//! converges to full precision in a handful of steps and can never loop forever or
//! return a value outside `[0, 1]`.

/// `x(u) = ((c[0] u + c[1]) u + c[2]) u`; returns the `u` with `x(u) = s`.
#[inline]
pub(crate) fn solve_increasing(c: [f64; 3], s: f64) -> f64 {
    if s.is_nan() {
        return 0.0;
    }
    if s <= 0.0 {
        return 0.0;
    }
    if s >= 1.0 {
        return 1.0;
    }
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    let mut u = s;
    // 64 halvings exhaust a double's precision; Newton needs far fewer.
    for _ in 0..100 {
        let f = u * (u * (u * c[0] + c[1]) + c[2]) - s;
        if f == 0.0 {
            return u;
        }
        if f < 0.0 {
            lo = u;
        } else {
            hi = u;
        }
        let df = u * (3.0 * c[0] * u + 2.0 * c[1]) + c[2];
        let newton = u - f / df;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - u).abs() <= 1e-16 || hi - lo <= 2.0 * f64::EPSILON {
            return next;
        }
        u = next;
    }
    u
}

#[cfg(test)]
mod tests {
    use super::*;

    fn x(c: [f64; 3], u: f64) -> f64 {
        u * (u * (u * c[0] + c[1]) + c[2])
    }

    #[test]
    fn solves_ordinary_and_degenerate_cubics() {
        // Bezier x control values [0, a, b, 1] to power form.
        let power = |a: f64, b: f64| {
            let (e, f, g) = (a, b - a, 1.0 - b);
            let h = f - e;
            [g - f - h, 3.0 * h, 3.0 * e]
        };
        for (a, b) in [
            (1.0 / 3.0, 2.0 / 3.0),
            (0.0, 1.0),
            (1.0, 0.0),
            (0.9, 0.1),
            (0.0, 0.0),
            (1.0, 1.0),
            (0.05, 0.99),
        ] {
            let c = power(a, b);
            for i in 0..=200 {
                let s = i as f64 / 200.0;
                let u = solve_increasing(c, s);
                assert!((0.0..=1.0).contains(&u));
                assert!((x(c, u) - s).abs() < 1e-12, "a={a} b={b} s={s} u={u}");
            }
        }
        assert_eq!(solve_increasing([0.0, 0.0, 1.0], f64::NAN), 0.0);
    }
}
