//! Writing `.anim` files in the layout of Maya's exporter: the header with every unit
//! stated, then per entry an `anim` line and (unless a placeholder) an `animData` block
//! with two-space indentation and one key per line. Numbers are written with the fewest
//! digits that read back to the same double, so read → write → read is exact up to the
//! unit conversions.

use std::fmt::Write as _;

use super::read::{angle_and_weight, polar_tangent};
use super::{AnimFile, Entry, FileCurve, ANIM_VERSION};
use crate::anim::key::Tangent;
use crate::anim::types::OutputKind;
use crate::anim::types::{InputKind, TangentType};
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
    if x == 0.0 {
        return "0".to_string();
    }
    let plain = format!("{x}");
    if plain.len() > 24 {
        format!("{x:e}")
    } else {
        plain
    }
}

/// The fewest digits of a fixed tangent's angle and weight that read back to exactly the
/// vector `t` (`back` is the reader's conversion), so that a file Maya wrote with `45`
/// is written back as `45`, not `44.99999999999999`; the full digits when nothing
/// shorter does.
///
/// Only roundings close enough to `x` to possibly read back to `t` are formatted and
/// tried ([`rounding_is_far`]): trying every digit count made writing a file of random
/// fixed tangents 6x slower (issue 10's benchmark re-run).
fn shortest_polar(
    angle: f64,
    weight: f64,
    t: Tangent,
    back: &dyn Fn(f64, f64) -> Tangent,
) -> (String, String) {
    // The filter's argument needs both components normal (no zero, subnormal or overflow).
    let filter = t.x.is_normal() && t.y.is_normal() && t.x.abs().max(t.y.abs()) < 1e300;
    let shortest = |x: f64, ok: &dyn Fn(f64) -> bool| -> String {
        // The significant digits of x's shortest form, once per number.
        let mut sig = [0u8; 24];
        let mut n = 0;
        if filter && x.is_normal() {
            let sci = format!("{x:e}");
            let mantissa = sci.split('e').next().unwrap_or_default();
            for d in mantissa.bytes().filter(u8::is_ascii_digit) {
                if let Some(slot) = sig.get_mut(n) {
                    *slot = d - b'0';
                    n += 1;
                }
            }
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
    };
    let a_text = shortest(angle, &|a| back(a, weight) == t);
    let a = a_text.parse::<f64>().unwrap_or(angle);
    let w_text = shortest(weight, &|w| back(a, w) == t);
    (a_text, w_text)
}

/// Whether rounding the number whose shortest form has the significant `digits` (of
/// `{:e}`: `-4.4999999999999986e1` gives 4, 4, 9, ...; each 0-9) to `significant` digits certainly moves it by more than 1e-14 of itself. Such a rounding
/// cannot read back to the same fixed tangent: a tangent is `3 w (cos θ, sin θ)` scaled, a
/// relative change δ of the weight changes both components by δ, and of the angle changes
/// one of them by at least 0.78 δ (`max(|θ cot θ|, |θ tan θ|) >= π/4`), while each computed
/// component is within a few ulps (< 1e-15) of its exact value; with both components
/// normal, a change above 1e-14 (6x that margin) always shows. `sci` is within half an
/// ulp (< 1.2e-16 relative) of the number itself, which the bound subtracts.
fn rounding_is_far(digits: &[u8], significant: usize) -> bool {
    let Some(tail) = digits.get(significant..).filter(|t| !t.is_empty()) else {
        return false; // the rounding is the number itself
    };
    // The dropped digits as a fraction of one unit in the last kept digit.
    let mut frac = 0.0;
    for &d in tail.iter().rev() {
        frac = (frac + f64::from(d)) / 10.0;
    }
    let units = frac.min(1.0 - frac);
    // The number is below 10 units of its first digit: relative error > units * 10^-significant.
    let exponent = i32::try_from(significant).unwrap_or(i32::MAX);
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
        let _ = write!(
            out,
            "{indent}    {} {} {} {} {} {}",
            number(time(k.time)),
            number(value(k.value)),
            k.in_type.name(),
            k.out_type.name(),
            u8::from(k.tangents_locked),
            u8::from(k.weights_locked),
        );
        if !v10 {
            let _ = write!(out, " {}", u8::from(k.breakdown));
        }
        for (kind, t) in [(k.in_type, k.in_tangent), (k.out_type, k.out_tangent)] {
            if kind == TangentType::Fixed {
                let (angle, weight) = angle_and_weight(t, tx, vy, maya2);
                let back = |a: f64, w: f64| {
                    polar_tangent(a * angle_unit, w, tx, vy, curve.is_weighted(), maya2)
                };
                let (a, w) = shortest_polar(angle / angle_unit, weight, t, &back);
                let _ = write!(out, " {a} {w}");
            }
        }
        out.push_str(";\n");
    }
    let _ = writeln!(out, "{indent}  }}\n{indent}}}");
}

#[cfg(test)]
mod shortest_polar_tests {
    use super::super::read::{angle_and_weight, polar_tangent};
    use super::{number, rounding_is_far, shortest_polar};
    use crate::anim::key::Tangent;

    /// The search without the filter: every digit count tried (the writer before the
    /// filter), the oracle the filtered search must equal.
    fn unfiltered(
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
        let d = |s: &str| s.bytes().map(|b| b - b'0').collect::<Vec<u8>>();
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
                    assert_eq!(
                        shortest_polar(angle / unit, weight, t, &back),
                        unfiltered(angle / unit, weight, t, &back),
                        "{t:?}"
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 18000);
    }
}
