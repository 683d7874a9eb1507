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
    solve_in(c, s, 0.0, 1.0, s)
}

/// Samples of the inverse of `x` for a starting bracket: `u` at `s = i / STEPS`.
pub(crate) const STEPS: usize = 16;

/// The inverse of `x` at `s = 0, 1/16, ..., 1`.
pub(crate) fn inverse_table(c: [f64; 3]) -> [f64; STEPS + 1] {
    let mut table = [0.0; STEPS + 1];
    for (i, u) in table.iter_mut().enumerate() {
        *u = solve_increasing(c, i as f64 / STEPS as f64);
    }
    table
}

/// Like [`solve_increasing`], starting from the bracket the table gives (the same
/// answer, in two or three Newton steps instead of five or six).
#[inline]
pub(crate) fn solve_with_table(c: [f64; 3], table: &[f64; STEPS + 1], s: f64) -> f64 {
    if s.is_nan() || s <= 0.0 {
        return 0.0;
    }
    if s >= 1.0 {
        return 1.0;
    }
    let scaled = s * STEPS as f64;
    let i = (scaled as usize).min(STEPS - 1);
    let (lo, hi) = (table[i], table[i + 1]);
    let guess = lo + (hi - lo) * (scaled - i as f64);
    solve_in(c, s, lo, hi, guess)
}

/// Safeguarded Newton for `x(u) = s` inside `[lo, hi]` (which must bracket the root).
#[inline]
fn solve_in(c: [f64; 3], s: f64, lo: f64, hi: f64, guess: f64) -> f64 {
    let (mut lo, mut hi) = (lo, hi);
    let mut u = guess;
    // 64 halvings exhaust a double's precision; Newton needs far fewer.
    for _ in 0..100 {
        let f = u * (u * (u * c[0] + c[1]) + c[2]) - s;
        // x(u) = s to the precision s itself has: done.
        if f.abs() <= 0.5 * f64::EPSILON * s {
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
        if (next - u).abs() <= f64::EPSILON * u || hi - lo <= 2.0 * f64::EPSILON {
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
        for (a, b) in [(0.9, 0.1), (0.05, 0.99), (0.0, 0.0)] {
            let c = power(a, b);
            let table = inverse_table(c);
            for i in 0..=997 {
                let s = i as f64 / 997.0;
                let u = solve_with_table(c, &table, s);
                assert!((x(c, u) - s).abs() < 1e-12, "a={a} b={b} s={s}");
            }
        }
    }
}
