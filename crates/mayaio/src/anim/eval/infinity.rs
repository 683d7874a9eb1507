//! Before the first key and after the last: constant, linear, and the three cyclic modes,
//! which fold the time into the key range by whole cycles and round it to Maya's ticks.

use super::Evaluator;
use crate::anim::key::Tangent;
use crate::anim::types::Infinity;
use crate::units::TICKS_PER_SECOND;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Side {
    Pre,
    Post,
}

/// Folded times that rounding throws outside the range again are re-folded this many
/// times (AnimX: without limit, until its stack overflows); then the evaluation starts
/// over with one exact fold.
const MAX_REFOLDS: u32 = 8;

/// Rounds a time in seconds to the nearest tick, as Maya's time type stores it.
pub fn round_to_tick(seconds: f64) -> f64 {
    let tps = TICKS_PER_SECOND as f64;
    let ticks = (seconds * tps)
        .round()
        .clamp(i64::MIN as f64, i64::MAX as f64);
    ticks / tps
}

/// The slope of linear infinity along an end tangent: `tan(atan(y / x))`, a vertical
/// tangent giving tan(±90°) (huge but finite), as AnimX computes it.
pub(super) fn tangent_slope(t: Tangent) -> f64 {
    let angle = if (t.x - 0.0).abs() > 1e-10 {
        (t.y / t.x).atan()
    } else if t.y.abs() <= 1e-10 {
        0.0
    } else {
        t.y.signum() * 90.0 * std::f64::consts::PI / 180.0
    };
    let slope = angle.tan();
    if slope.is_finite() {
        slope
    } else {
        0.0
    }
}

/// C's `modf`: whole part and fraction, with a zero fraction for infinities.
fn modf(x: f64) -> (f64, f64) {
    if x.is_finite() {
        let whole = x.trunc();
        (whole, x - whole)
    } else {
        (x, 0.0)
    }
}

impl Evaluator {
    /// The value at `t` outside the key range. `None` when the folded time keeps being
    /// rounded out of the range again (where AnimX recurses until it crashes); `depth`
    /// counts the refolds so far, and `None` for it means "fold once, exactly, no
    /// rounding" — the fallback, continuous with the times around it.
    pub(super) fn infinity(&self, t: f64, side: Side, depth: Option<u32>) -> Option<f64> {
        let n = self.times.len();
        let (first, last) = (self.times[0], self.times[n - 1]);
        let (first_value, last_value) = (self.values[0], self.values[n - 1]);
        let mode = match side {
            Side::Pre => self.pre,
            Side::Post => self.post,
        };
        if mode == Infinity::Linear {
            return Some(match side {
                Side::Pre => extrapolate(first_value, first - t, -self.pre_slope),
                Side::Post => extrapolate(last_value, t - last, self.post_slope),
            });
        }
        let range = last - first;
        if range.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            // One key (or all keys at one time): nothing to cycle, the curve is constant.
            // (AnimX returns 0 here, which is not what Maya shows.)
            return Some(match side {
                Side::Pre => first_value,
                Side::Post => last_value,
            });
        }
        let diff = match side {
            Side::Post => t - last,
            Side::Pre => t - first,
        };
        let (whole, fraction) = modf(diff / range);
        let remainder = fraction.abs();
        let mut folded = range * remainder;
        let cycles = whole.abs() + 1.0;
        let odd_cycle = modf(cycles / 2.0).1 != 0.0;
        folded = match (side, mode) {
            (Side::Pre, Infinity::Oscillate) if odd_cycle => first + folded,
            (Side::Pre, _) => last - folded,
            (Side::Post, Infinity::Oscillate) if odd_cycle => last - folded,
            (Side::Post, _) => first + folded,
        };
        let value = match depth {
            None => self.in_range(folded.clamp(first, last)),
            Some(d) if d >= MAX_REFOLDS => return None,
            Some(d) => self.evaluate_at_depth(round_to_tick(folded), Some(d + 1))?,
        };
        let rise = last_value - first_value;
        if mode != Infinity::CycleRelative || rise == 0.0 {
            return Some(value);
        }
        Some(match side {
            Side::Pre => value - cycles * rise,
            Side::Post => value + cycles * rise,
        })
    }
}

/// `value + distance * slope`, without `0 * inf` turning into NaN.
fn extrapolate(value: f64, distance: f64, slope: f64) -> f64 {
    if slope == 0.0 || distance == 0.0 {
        value
    } else {
        value + distance * slope
    }
}
