//! Writing `.anim` files in the layout of Maya's exporter: the header with every unit
//! stated, then per entry an `anim` line and (unless a placeholder) an `animData` block
//! with two-space indentation and one key per line. Numbers are written with the fewest
//! digits that read back to the same double, so read → write → read is exact up to the
//! unit conversions.

use std::cmp::Ordering;
use std::fmt::Write as _;

use super::read::{angle_and_weight, polar_tangent};
use super::{AnimFile, Entry, FileCurve, ANIM_VERSION};
use crate::anim::key::Tangent;
use crate::anim::types::OutputKind;
use crate::anim::types::{InputKind, TangentType};
use crate::ascii::text::shortest_digits;
use crate::units::{TimeUnit, Units};
use crate::{Error, Result};

/// Options of [`write()`].
#[derive(Debug, Clone, PartialEq)]
pub struct WriteOptions {
    /// Write the three-name form of `anim` lines (attribute, leaf, node) when the names
    /// are known, as Maya's exporter does with its node names option.
    pub node_names: bool,
    /// Units for a header that states none (Maya's defaults: film, cm, degrees).
    pub default_units: Units,
}

impl Default for WriteOptions {
    fn default() -> Self {
        WriteOptions {
            node_names: true,
            default_units: Units::default(),
        }
    }
}

/// Writes `file` to `name` (atomically for paths; compressed by suffix).
pub fn write(name: &str, file: &AnimFile, options: &WriteOptions) -> Result<()> {
    let bytes = to_bytes(file, options)?;
    crate::io::write(name, &bytes)
}

/// A number as the file shows it: the shortest text that reads back to the same double.
pub fn number(x: f64) -> String {
    let mut out = String::new();
    number_into(&mut out, x);
    out
}

/// Appends [`number`]'s text of `x` to `out` (no allocation of its own).
pub fn number_into(out: &mut String, x: f64) {
    if x == 0.0 {
        out.push('0');
        return;
    }
    let start = out.len();
    let _ = write!(out, "{x}");
    if out.len() - start > 24 {
        out.truncate(start);
        let _ = write!(out, "{x:e}");
    }
}

/// Appends ` angle weight` of a fixed tangent: the fewest digits of each that read back to
/// exactly the vector `t` (`back` is the reader's conversion), so that a file Maya wrote
/// with `45` is written back as `45`, not `44.99999999999999`; the full digits when nothing
/// shorter does.
///
/// What is written equals trying every rounding of 2 to 17 significant digits in turn
/// ([`search`], the writer before issue 10's re-run) at about the cost of one shortest
/// formatting per number: see [`shortest_into`].
fn polar_into(
    out: &mut String,
    angle: f64,
    weight: f64,
    t: Tangent,
    back: &dyn Fn(f64, f64) -> Tangent,
) {
    #[cfg(test)]
    if shortest_polar_tests::ORACLE.get() {
        let (a, w) = shortest_polar_tests::unfiltered(angle, weight, t, back);
        let _ = write!(out, " {a} {w}");
        return;
    }
    // The filter's argument needs both components normal (no zero, subnormal or overflow).
    let filter = t.x.is_normal() && t.y.is_normal() && t.x.abs().max(t.y.abs()) < 1e300;
    out.push(' ');
    let a = shortest_into(out, angle, filter, &|a| back(a, weight) == t);
    out.push(' ');
    shortest_into(out, weight, filter, &|w| back(a, w) == t);
}

/// Appends the text of the first rounding of `x` to 2, 3, ... 17 significant digits that
/// `ok` accepts (as [`number`] writes the double it reads back to), or of `x` itself when
/// none does; returns the double written.
///
/// The candidates come from `x`'s shortest digits `D` (n of them), formatted once:
/// - a rounding to `k >= n` digits reads back to `x` itself (`D` is in `x`'s rounding
///   interval and the rounding is no farther from `x`; the interval is symmetric unless `x`
///   is a power of two, which takes [`search`]), so only `k < n` can give another text;
/// - for `k < n`, rounding `D` to `k` digits is rounding `x`: a `k`-digit midpoint
///   strictly between `x` and `D` would be a decimal of at most `n` digits inside the
///   interval and closer to `x` than `D`, and `D` is the shortest and the closest of its
///   length. Only when `D` itself is the midpoint (its digits after `k` are a single `5`)
///   does `x`'s exact value decide; that tie formats `x` at `k` digits.
///
/// [`rounding_is_far`] skips roundings that cannot read back to the tangent, and a rounding
/// equal to the one before is not tried again.
fn shortest_into(out: &mut String, x: f64, filter: bool, ok: &dyn Fn(f64) -> bool) -> f64 {
    const FRACTION: u64 = (1 << 52) - 1;
    if !x.is_finite() || x == 0.0 || (x.is_normal() && x.to_bits() & FRACTION == 0) {
        let text = search(x, filter, ok);
        out.push_str(&text);
        return text.parse().unwrap_or(x);
    }
    let start = out.len();
    number_into(out, x);
    let (negative, digits, n, exp) = shortest_digits(&out.as_bytes()[start..]);
    let m = digit_value(&digits[..n]);
    let filter = filter && x.is_normal();
    let mut tried = x;
    for k in 2..n {
        if filter && units_are_far(m, n, k) {
            continue;
        }
        let y = rounded(x, m, n, exp, k);
        let y = if negative { -y } else { y };
        if y == tried {
            continue;
        }
        tried = y;
        if ok(y) {
            out.truncate(start);
            number_into(out, y);
            return y;
        }
    }
    x
}

/// `10^i` for the digit counts of a double's shortest form.
const POW10_U64: [u64; 20] = {
    let mut p = [1u64; 20];
    let mut i = 1;
    while i < 20 {
        p[i] = p[i - 1] * 10;
        i += 1;
    }
    p
};

/// The integer of at most 19 ASCII digits.
fn digit_value(digits: &[u8]) -> u64 {
    digits
        .iter()
        .fold(0u64, |m, &d| m * 10 + u64::from(d.wrapping_sub(b'0')))
}

/// `|x|` (whose shortest form has the `n` significant digits `m`, the first at 10^`exp`)
/// rounded to `k < n` digits as std's `{:.(k-1)e}` rounds it, read back: from the digits,
/// and on the midpoint (the digits after `k` are a single `5`) from the side of the
/// midpoint `|x|` is on, compared exactly; std formats the rare cases the comparison
/// cannot settle (`|x|` equal to the midpoint, exponents out of its range).
fn rounded(x: f64, m: u64, n: usize, exp: i32, k: usize) -> f64 {
    let Some(&drop) = POW10_U64.get(n.saturating_sub(k)) else {
        return f64::NAN;
    };
    let (keep, rest) = (m / drop, m % drop);
    let up = match rest.cmp(&(drop / 2)) {
        Ordering::Greater => true,
        Ordering::Less => false,
        Ordering::Equal => match compare_exact(x.abs(), m, exp - (n as i32 - 1)) {
            Some(Ordering::Greater) => true,
            Some(Ordering::Less) => false,
            _ => {
                let text = format!("{:.prec$e}", x.abs(), prec = k.saturating_sub(1));
                return text.parse().unwrap_or(f64::NAN);
            }
        },
    };
    decimal(keep + u64::from(up), exp - (k as i32 - 1))
}

/// The order of the positive finite `x` and `m * 10^q`, exactly, when the integers it
/// takes fit in 128 bits (`|q| <= 27`); `None` otherwise.
fn compare_exact(x: f64, m: u64, q: i32) -> Option<Ordering> {
    let bits = x.to_bits();
    let exp_bits = ((bits >> 52) & 0x7ff) as i32;
    let fraction = u128::from(bits & ((1 << 52) - 1));
    // x = mant * 2^e.
    let (mant, e) = if exp_bits == 0 {
        (fraction, -1074)
    } else {
        (fraction | 1 << 52, exp_bits - 1075)
    };
    let five = 5u128
        .checked_pow(q.unsigned_abs())
        .filter(|_| q.abs() <= 27)?;
    let m = u128::from(m);
    // m 10^q = m 5^q 2^q: compare mant 2^(e - q) with m 5^q, or (q < 0) mant 5^-q 2^(e - q)
    // with m.
    let (a, b) = if q >= 0 {
        (mant, m * five)
    } else {
        (mant * five, m)
    };
    Some(compare_shifted(a, b, e - q))
}

/// The order of `a * 2^s` and `b` (both below 2^127).
fn compare_shifted(a: u128, b: u128, s: i32) -> Ordering {
    let shift = s.unsigned_abs();
    if s >= 0 {
        if shift > a.leading_zeros() {
            return if a == 0 { 0.cmp(&b) } else { Ordering::Greater };
        }
        (a << shift).cmp(&b)
    } else {
        if shift > b.leading_zeros() {
            return if b == 0 { a.cmp(&0) } else { Ordering::Less };
        }
        a.cmp(&(b << shift))
    }
}

/// `m * 10^q` correctly rounded: one exact operation when `m` and `10^|q|` are exact
/// doubles (Clinger's fast path), else std's reader.
fn decimal(m: u64, q: i32) -> f64 {
    const POW10: [f64; 23] = [
        1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
        1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
    ];
    if m < 1 << 53 {
        if let Some(&p) = POW10.get(q.unsigned_abs() as usize) {
            let m = m as f64;
            return if q >= 0 { m * p } else { m / p };
        }
    }
    let mut buf = [0u8; 32];
    let len = {
        let mut rest = &mut buf[..];
        let _ = std::io::Write::write_fmt(&mut rest, format_args!("{m}e{q}"));
        32 - rest.len()
    };
    std::str::from_utf8(&buf[..len])
        .ok()
        .and_then(|t| t.parse().ok())
        .unwrap_or(f64::NAN)
}

/// The search [`shortest_into`] shortcuts, for what its argument leaves out (zero,
/// non-finite numbers, powers of two): every rounding of 2 to 17 digits formatted, read
/// and tried, except those [`rounding_is_far`] rules out.
fn search(x: f64, filter: bool, ok: &dyn Fn(f64) -> bool) -> String {
    // The significant digits of x's shortest form, once per number.
    let mut sig = [0u8; 24];
    let mut n = 0;
    if filter && x.is_normal() {
        (_, sig, n, _) = shortest_digits(format!("{x:e}").as_bytes());
    }
    for digits in 1..17 {
        if n > 0 && rounding_is_far(&sig[..n], digits + 1) {
            continue;
        }
        let text = format!("{x:.digits$e}");
        if let Ok(y) = text.parse::<f64>() {
            if ok(y) {
                return number(y);
            }
        }
    }
    number(x)
}

/// Whether rounding the number whose shortest form has the significant ASCII `digits`
/// (`-4.4999999999999986e1` gives `44999999999999986`) to `significant` digits certainly
/// moves it by more than 1e-14 of itself. Such a rounding cannot read back to the same
/// fixed tangent: a tangent is `3 w (cos θ, sin θ)` scaled, a
/// relative change δ of the weight changes both components by δ, and of the angle changes
/// one of them by at least 0.78 δ (`max(|θ cot θ|, |θ tan θ|) >= π/4`), while each computed
/// component is within a few ulps (< 1e-15) of its exact value; with both components
/// normal, a change above 1e-14 (6x that margin) always shows. The digits are within half
/// an ulp (< 1.2e-16 relative) of the number itself, which the bound subtracts.
fn rounding_is_far(digits: &[u8], significant: usize) -> bool {
    digits.len() <= POW10_U64.len() && units_are_far(digit_value(digits), digits.len(), significant)
}

/// [`rounding_is_far`] of the `n` digits `m` to `k` significant digits.
fn units_are_far(m: u64, n: usize, k: usize) -> bool {
    let Some(&drop) = POW10_U64.get(n.saturating_sub(k)).filter(|_| k < n) else {
        return false; // the rounding is the number itself
    };
    // The distance to the nearer rounding, in units of the last of the n digits; the
    // number is below 10 units of its first digit: relative error > units * 10^-n.
    let rest = m % drop;
    let units = rest.min(drop - rest) as f64;
    let exponent = i32::try_from(n).unwrap_or(i32::MAX);
    units * 10f64.powi(-exponent) - 2.5e-16 > 1e-14
}

/// Seconds in `unit`s. Times on Maya's tick grid (all that Maya itself writes) go through
/// whole ticks, so `7 / 24 s` is written as frame `7`, not `7.000000000000001`; other
/// times are divided as they are, which keeps them exact.
pub fn seconds_to_units(seconds: f64, unit: &TimeUnit) -> f64 {
    let ticks = seconds * crate::units::TICKS_PER_SECOND as f64;
    let whole = ticks.round();
    if (ticks - whole).abs() <= 1e-6 && whole.abs() < 9e15 {
        whole / unit.ticks()
    } else {
        seconds / unit.seconds()
    }
}

/// A name, double-quoted when it would not survive as one word.
pub(in crate::anim) fn name(text: &str) -> String {
    let plain = !text.is_empty()
        && !text
            .bytes()
            // The lexer also splits at vertical tab, which `is_ascii_whitespace` omits.
            .any(|b| b.is_ascii_whitespace() || b.is_ascii_control() || matches!(b, b';' | b'{' | b'}' | b'"'))
        // A word may not start a comment, nor be a lone '/' (a lexing error).
        && !text.starts_with('/')
        && !text.starts_with('#')
        && !text.as_bytes()[0].is_ascii_digit();
    if plain {
        text.to_string()
    } else {
        format!("\"{}\"", text.replace('"', "'"))
    }
}

/// The header lines `.anim` and ATOM share: the units, then the time and unitless ranges
/// (as the header gives them, else those the curves span), in the file's units. One
/// writer of them for both formats.
pub(in crate::anim) fn units_and_ranges(
    out: &mut String,
    units: &Units,
    times: (Option<f64>, Option<f64>),
    unitless: (Option<f64>, Option<f64>),
    curves: &[&FileCurve],
) {
    let _ = writeln!(out, "timeUnit {};", units.time.name());
    let _ = writeln!(out, "linearUnit {};", units.linear.name());
    let _ = writeln!(out, "angularUnit {};", units.angular.name());
    let range = |want_unitless: bool| {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for c in curves {
            if (c.curve.input() == InputKind::Unitless) != want_unitless {
                continue;
            }
            if let Some((a, b)) = c.curve.time_range() {
                let u = c.file_units(units);
                lo = lo.min(u.input_in_file(a));
                hi = hi.max(u.input_in_file(b));
            }
        }
        (lo <= hi).then_some((lo, hi))
    };
    let given = |r: (Option<f64>, Option<f64>)| match r {
        (Some(a), Some(b)) => Some((a, b)),
        _ => None,
    };
    if let Some((a, b)) = given(times).or_else(|| range(false)) {
        let _ = writeln!(out, "startTime {};", number(a));
        let _ = writeln!(out, "endTime {};", number(b));
    }
    if let Some((a, b)) = given(unitless).or_else(|| range(true)) {
        let _ = writeln!(out, "startUnitless {};", number(a));
        let _ = writeln!(out, "endUnitless {};", number(b));
    }
}

/// The file as bytes.
pub fn to_bytes(file: &AnimFile, options: &WriteOptions) -> Result<Vec<u8>> {
    let header = &file.header;
    let version = match header.anim_version.as_str() {
        "" => ANIM_VERSION,
        v => v,
    };
    let v10 = match version {
        "1.0" => true,
        "1.1" => false,
        other => {
            return Err(Error::Invalid(format!(
                "cannot write animVersion {other:?} (1.0 and 1.1 are defined)"
            )))
        }
    };
    if v10 {
        if let Some((e, _)) = file.curves().find(|(_, c)| c.curve.is_weighted()) {
            return Err(Error::Invalid(format!(
                "{}: animVersion 1.0 cannot store weighted curves; write 1.1",
                e.channel()
            )));
        }
    }
    let units = header.units(&options.default_units);
    let mut out = String::new();
    let _ = writeln!(out, "animVersion {version};");
    let maya = if header.maya_version.trim().is_empty() {
        "2024"
    } else {
        header.maya_version.trim()
    };
    if let Some(bad) = maya
        .chars()
        .find(|&c| matches!(c, ';' | '{' | '}' | '"' | '#' | '/') || (c.is_control() && c != ' '))
    {
        return Err(Error::Invalid(format!(
            "mayaVersion {maya:?} contains {bad:?}, which an .anim header cannot hold"
        )));
    }
    let _ = writeln!(out, "mayaVersion {maya};");
    let curves: Vec<&FileCurve> = file.curves().map(|(_, c)| c).collect();
    units_and_ranges(
        &mut out,
        &units,
        (header.start_time, header.end_time),
        (header.start_unitless, header.end_unitless),
        &curves,
    );
    for entry in &file.entries {
        if entry.curve.is_none() && entry.node.is_none() {
            return Err(Error::Invalid(format!(
                "a placeholder entry (row {}, child {}) needs a node name",
                entry.row, entry.child
            )));
        }
        anim_line(&mut out, entry, options);
        if let Some(curve) = &entry.curve {
            anim_data(&mut out, curve, &units, v10, header.is_maya2(), "");
        }
    }
    Ok(out.into_bytes())
}

fn anim_line(out: &mut String, entry: &Entry, options: &WriteOptions) {
    out.push_str("anim");
    if entry.curve.is_none() {
        if let Some(node) = &entry.node {
            let _ = write!(out, " {}", name(node));
        }
    } else if let Some(attribute) = &entry.attribute {
        let _ = write!(out, " {}", name(attribute));
        if let (true, Some(leaf), Some(node)) = (options.node_names, &entry.leaf, &entry.node) {
            let _ = write!(out, " {} {}", name(leaf), name(node));
        }
    }
    let _ = writeln!(out, " {} {} {};", entry.row, entry.child, entry.attr);
}

/// An `animData { ... }` block (`indent` before every line: ATOM nests it in node blocks).
pub(in crate::anim) fn anim_data(
    out: &mut String,
    file_curve: &FileCurve,
    header: &Units,
    v10: bool,
    maya2: bool,
    indent: &str,
) {
    let curve = &file_curve.curve;
    let units = file_curve.file_units(header);
    let _ = writeln!(out, "{indent}animData {{");
    let _ = writeln!(out, "{indent}  input {};", curve.input().name());
    let _ = writeln!(out, "{indent}  output {};", curve.output().name());
    if !v10 {
        let _ = writeln!(out, "{indent}  weighted {};", u8::from(curve.is_weighted()));
    }
    if let Some(u) = &file_curve.input_unit {
        let _ = writeln!(out, "{indent}  inputUnit {};", u.name());
    }
    if let Some(u) = &file_curve.output_unit {
        let _ = writeln!(out, "{indent}  outputUnit {};", u.name());
    }
    if let Some(u) = &file_curve.tangent_angle_unit {
        let _ = writeln!(out, "{indent}  tangentAngleUnit {};", u.name());
    }
    let _ = writeln!(
        out,
        "{indent}  preInfinity {};",
        curve.pre_infinity().name()
    );
    let _ = writeln!(
        out,
        "{indent}  postInfinity {};",
        curve.post_infinity().name()
    );
    let _ = writeln!(out, "{indent}  keys {{");
    let (tx, vy) = (units.input_factor(), units.output_factor());
    let angle_unit = units.tangent_angle.to_rad();
    let time = |t: f64| match &units.input {
        Some(unit) => seconds_to_units(t, unit),
        None => t / tx,
    };
    let value = |v: f64| match (&units.output, curve.output()) {
        (super::OutputUnit::Time(unit), OutputKind::Time) => seconds_to_units(v, unit),
        _ => v / vy,
    };
    for k in curve.keys() {
        out.push_str(indent);
        out.push_str("    ");
        number_into(out, time(k.time));
        out.push(' ');
        number_into(out, value(k.value));
        let flag = |on: bool| if on { " 1" } else { " 0" };
        out.push(' ');
        out.push_str(k.in_type.name());
        out.push(' ');
        out.push_str(k.out_type.name());
        out.push_str(flag(k.tangents_locked));
        out.push_str(flag(k.weights_locked));
        if !v10 {
            out.push_str(flag(k.breakdown));
        }
        for (kind, t) in [(k.in_type, k.in_tangent), (k.out_type, k.out_tangent)] {
            if kind == TangentType::Fixed {
                let (angle, weight) = angle_and_weight(t, tx, vy, maya2);
                let back = |a: f64, w: f64| {
                    polar_tangent(a * angle_unit, w, tx, vy, curve.is_weighted(), maya2)
                };
                polar_into(out, angle / angle_unit, weight, t, &back);
            }
        }
        out.push_str(";\n");
    }
    let _ = writeln!(out, "{indent}  }}\n{indent}}}");
}

#[cfg(test)]
mod shortest_polar_tests {
    use super::super::read::{angle_and_weight, polar_tangent};
    use super::{number, polar_into, rounded, rounding_is_far};
    use crate::anim::key::Tangent;

    thread_local! {
        /// Makes [`polar_into`] write [`unfiltered`]'s digits: the writer as it was, for
        /// whole-file comparisons.
        pub(super) static ORACLE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
    }

    /// The search without the filter: every digit count tried (the writer before the
    /// filter), the oracle the filtered search must equal.
    pub(super) fn unfiltered(
        angle: f64,
        weight: f64,
        t: Tangent,
        back: &dyn Fn(f64, f64) -> Tangent,
    ) -> (String, String) {
        let shortest = |x: f64, ok: &dyn Fn(f64) -> bool| -> String {
            for digits in 1..17 {
                let text = format!("{x:.digits$e}");
                if let Ok(y) = text.parse::<f64>() {
                    if ok(y) {
                        return number(y);
                    }
                }
            }
            number(x)
        };
        let a_text = shortest(angle, &|a| back(a, weight) == t);
        let a = a_text.parse::<f64>().unwrap_or(angle);
        let w_text = shortest(weight, &|w| back(a, w) == t);
        (a_text, w_text)
    }

    #[test]
    fn far_roundings_are_told_from_near_ones() {
        let d = |s: &str| s.as_bytes().to_vec();
        assert!(!rounding_is_far(&d("45"), 2)); // the number itself
        assert!(!rounding_is_far(&d("44999999999999986"), 2)); // 45 is 3e-16 away
        assert!(rounding_is_far(&d("44123456789012345"), 2));
        assert!(!rounding_is_far(&d("44123456789012345"), 15)); // never past 13 digits
        assert!(rounding_is_far(&d("12345678901234567"), 8));
    }

    /// The filtered search writes exactly what trying every digit count writes, over
    /// random tangents, round angles, unit factors and both tangent forms.
    #[test]
    fn filtered_search_equals_trying_every_digit_count() {
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut cases = Vec::new();
        for _ in 0..3000 {
            let (x, y) = (next() * 20.0 - 10.0, next() * 20.0 - 10.0);
            cases.push(Tangent::new(x, y));
        }
        for deg in [
            0.0f64, 1.0, 12.5, 30.0, 45.0, 60.0, 89.0, 90.0, 135.0, -45.0, 179.0,
        ] {
            for w in [0.1, 1.0, 2.5, 7.0] {
                let r = deg.to_radians();
                cases.push(Tangent::new(3.0 * w * r.cos(), 3.0 * w * r.sin()));
            }
        }
        // Powers of two as weights and angles (their rounding interval is lopsided).
        for (x, y) in [
            (3.0, 0.0),
            (1.5, 0.0),
            (0.0, 6.0),
            (-0.75, 0.0),
            (0.0, -3.0),
        ] {
            cases.push(Tangent::new(x, y));
        }
        cases.push(Tangent::new(0.0, 1.0));
        cases.push(Tangent::new(1e-310, 2.0));
        let mut checked = 0;
        for (tx, vy, unit, weighted, maya2) in [
            (1.0 / 24.0, 1.0, 1.0f64.to_radians(), true, false),
            (1.0 / 30.0, 0.01, 1.0, false, false),
            (1.0, 1.0, 1.0f64.to_radians(), true, true),
        ] {
            for &t in &cases {
                let (angle, weight) = angle_and_weight(t, tx, vy, maya2);
                let back = |a: f64, w: f64| polar_tangent(a * unit, w, tx, vy, weighted, maya2);
                // The stored tangent, and the one the angle and weight read back to.
                for t in [t, back(angle / unit, weight)] {
                    let mut written = String::new();
                    polar_into(&mut written, angle / unit, weight, t, &back);
                    let (a, w) = unfiltered(angle / unit, weight, t, &back);
                    assert_eq!(written, format!(" {a} {w}"), "{t:?}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 18000);
    }

    /// Rounding the shortest digits equals std's exact rounding of the double (the
    /// candidates of the fixed-tangent writer), midpoints included.
    #[test]
    fn rounding_the_shortest_digits_is_rounding_the_double() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let (mut checked, mut ties) = (0, 0);
        for i in 0..40_000 {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            // Random bit patterns, and numbers of few digits nudged by an ulp or two.
            let x = if i % 2 == 0 {
                f64::from_bits(seed)
            } else {
                let short = (seed % 100_000) as f64 / 10f64.powi((seed >> 40) as i32 % 9);
                f64::from_bits(short.to_bits().wrapping_add(seed >> 62))
            };
            if !x.is_finite() || x == 0.0 {
                continue;
            }
            let shortest = format!("{x:e}");
            let (_, digits, n, exp) = crate::ascii::text::shortest_digits(shortest.as_bytes());
            let m = super::digit_value(&digits[..n]);
            // The midpoint case: the last digit a 5, rounded to one digit less.
            ties += usize::from(n > 2 && digits[n - 1] == b'5');
            for k in 2..n {
                let exact = format!("{:.prec$e}", x.abs(), prec = k - 1);
                let y = rounded(x, m, n, exp, k);
                assert_eq!(y, exact.parse::<f64>().unwrap(), "{x:e} to {k}");
                checked += 1;
            }
        }
        assert!(
            checked > 100_000 && ties > 1000,
            "{checked} roundings, {ties} ties"
        );
    }

    #[test]
    fn numbers_are_displayed_shortest() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -2.5,
            1e-7,
            123456.789,
            1e24,
            1.5e300,
            -5e-324,
            f64::NAN,
        ] {
            let expected = if x == 0.0 {
                "0".to_string()
            } else if format!("{x}").len() > 24 {
                format!("{x:e}")
            } else {
                format!("{x}")
            };
            assert_eq!(number(x), expected);
        }
    }

    /// Both writers' bytes of `file` as .anim and as ATOM: (ours, the oracle's).
    fn both_ways(file: &crate::anim::file::AnimFile) -> [(Vec<u8>, Vec<u8>); 2] {
        let options = super::WriteOptions::default();
        let atom = crate::anim::atom::AtomFile::from_anim_file(file).0;
        let write = || {
            (
                super::to_bytes(file, &options).unwrap(),
                crate::anim::atom::write::to_bytes(&atom, &options).unwrap(),
            )
        };
        let ours = write();
        ORACLE.set(true);
        let oracle = write();
        ORACLE.set(false);
        [(ours.0, oracle.0), (ours.1, oracle.1)]
    }

    /// Whole files written with the shortcut equal the writer that tried every digit count:
    /// the in-repo .anim/.atom files, the benchmark's curves, and the animation of every
    /// corpus scene (`corpus/ma`, `corpus/ma-anim`) exported as .anim and ATOM.
    #[test]
    fn files_are_written_byte_for_byte_as_by_the_full_search() {
        use crate::anim::file::read::{read_bytes, ReadOptions};
        let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/anim_data");
        let mut files = Vec::new();
        for name in ["joint_chain.anim", "every_keyword.anim", "exporter.anim"] {
            let bytes = std::fs::read(data.join(name)).unwrap();
            let lenient = ReadOptions::lenient();
            files.push((name.to_string(), read_bytes(&bytes, &lenient).unwrap().0));
        }
        let atom = std::fs::read(data.join("jump.atom")).unwrap();
        let atom = crate::anim::atom::read::read_bytes(&atom, &ReadOptions::default()).unwrap();
        files.push(("jump.atom".to_string(), atom.0.to_anim_file().0));
        // Random fixed tangents on weighted and non-weighted curves.
        let mut seed = 0x853c_49e6_748f_ea9bu64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0
        };
        let mut entries = Vec::new();
        for weighted in [false, true] {
            let keys = (0..400)
                .map(|k| {
                    let (a, b) = (Tangent::new(next(), next()), Tangent::new(next(), next()));
                    crate::anim::Key::fixed(f64::from(k) / 24.0, next(), a, b)
                })
                .collect();
            let settings = crate::anim::CurveSettings {
                weighted,
                ..crate::anim::CurveSettings::default()
            };
            let curve = crate::anim::Curve::new(keys, settings).unwrap();
            let curve = crate::anim::file::FileCurve::new(curve);
            entries.push(crate::anim::file::Entry::new(
                "n",
                "translate.translateX",
                curve,
            ));
        }
        let header = crate::anim::file::Header::default();
        files.push((
            "random".to_string(),
            crate::anim::file::AnimFile { header, entries },
        ));
        let shared = std::env::var_os("MAYAIO_SHARED").map(std::path::PathBuf::from);
        match shared.filter(|s| s.join("corpus").is_dir()) {
            Some(shared) => {
                let mut scenes = 0;
                for dir in ["corpus/ma", "corpus/ma-anim"] {
                    let walk = walkdir::WalkDir::new(shared.join(dir)).sort_by_file_name();
                    for entry in walk.into_iter().filter_map(|e| e.ok()) {
                        let path = entry.path();
                        let bytes = std::fs::read(path).unwrap_or_default();
                        if !path.to_string_lossy().ends_with(".ma")
                            || memchr::memmem::find(&bytes, b"createNode animCurve").is_none()
                        {
                            continue;
                        }
                        let Ok(scene) = crate::scene::Scene::read(&path.to_string_lossy()) else {
                            continue;
                        };
                        let options = crate::anim::scene::ExportOptions {
                            include_unconnected: true,
                            ..Default::default()
                        };
                        if let Ok(file) = crate::anim::scene::to_anim_file(&scene, &options) {
                            files.push((path.display().to_string(), file));
                            scenes += 1;
                        }
                    }
                }
                assert!(scenes >= 10, "{scenes} animated corpus scenes");
            }
            None if std::env::var("MAYAIO_REQUIRE_SHARED").as_deref() == Ok("1") => {
                panic!("MAYAIO_SHARED/corpus is required (MAYAIO_REQUIRE_SHARED=1)")
            }
            None => eprintln!("skipped: the corpus scenes (set MAYAIO_SHARED)"),
        }
        let mut fixed = 0;
        for (name, file) in &files {
            for (ours, oracle) in both_ways(file) {
                assert!(ours == oracle, "{name}");
            }
            fixed += memchr::memmem::find_iter(&both_ways(file)[0].0, b" fixed").count();
        }
        eprintln!(
            "{} files, {fixed} fixed tangents: the same bytes",
            files.len()
        );
        assert!(fixed > 1000, "{fixed} fixed tangents compared");
    }
}
