//! Between `.mov` rows and curves: sampling curves frame by frame (`movOut`), and keying
//! curves from rows (`movIn`). Values in `.mov` files are in UI units (what the channel
//! box shows: the scene's or file's linear and angular units, frames for time values).

use super::MovData;
use crate::anim::curve::{Curve, CurveSettings};
use crate::anim::key::Key;
use crate::anim::node::output_factor;
use crate::anim::types::{OutputKind, TangentType};
use crate::units::Units;
use crate::{Error, Result};

/// Most frames a range may hold (a guard against typos such as `1:1e12`).
pub const MAX_FRAMES: usize = 100_000_000;

/// The frames `start, start + step, ...` up to `end` (inclusive, with a little slack for
/// rounding).
pub fn frames(start: f64, end: f64, step: f64) -> Result<Vec<f64>> {
    if !(start.is_finite() && end.is_finite() && step.is_finite()) || step <= 0.0 {
        return Err(Error::Invalid(format!(
            "frame range {start}:{end}:{step}: need finite numbers and a positive step"
        )));
    }
    if end < start {
        return Err(Error::Invalid(format!(
            "frame range {start}:{end} runs backwards"
        )));
    }
    let count = ((end - start) / step + 1e-9).floor() + 1.0;
    if count > MAX_FRAMES as f64 {
        return Err(Error::Invalid(format!(
            "frame range {start}:{end}:{step} has {count} frames (at most {MAX_FRAMES})"
        )));
    }
    Ok((0..count as usize)
        .map(|i| start + i as f64 * step)
        .collect())
}

/// Evaluates `curves` at `frames` (in `units.time`), one column per curve, values in
/// `units` (degrees, not radians, when the units say so).
pub fn sample(curves: &[&Curve], frames: &[f64], units: &Units) -> Result<MovData> {
    let seconds: Vec<f64> = frames.iter().map(|f| f * units.time.seconds()).collect();
    let columns: Vec<Vec<f64>> = curves
        .iter()
        .map(|c| {
            let factor = output_factor(c.output(), units);
            let mut values = c.evaluate_many(&seconds);
            for v in &mut values {
                *v /= factor;
            }
            values
        })
        .collect();
    let mut values = Vec::with_capacity(frames.len() * curves.len());
    for i in 0..frames.len() {
        values.extend(columns.iter().map(|c| c[i]));
    }
    MovData::new(curves.len(), values)
}

/// Keys one curve per column of `data`, row `i` at frame `start_frame + i`, with the
/// given tangent type; `outputs` says what each column measures (its values are taken in
/// `units`).
pub fn to_curves(
    data: &MovData,
    outputs: &[OutputKind],
    start_frame: f64,
    units: &Units,
    tangent: TangentType,
) -> Result<Vec<Curve>> {
    if outputs.len() != data.channels() {
        return Err(Error::Invalid(format!(
            "{} channels named for a file of {} columns",
            outputs.len(),
            data.channels()
        )));
    }
    if tangent == TangentType::Fixed {
        return Err(Error::Invalid(
            "keys from .mov rows need a computed tangent type, not fixed".into(),
        ));
    }
    let spf = units.time.seconds();
    outputs
        .iter()
        .enumerate()
        .map(|(j, &output)| {
            let factor = output_factor(output, units);
            let keys = (0..data.rows())
                .filter_map(|i| data.row(i).map(|r| (i, r[j])))
                .map(|(i, v)| Key::new((start_frame + i as f64) * spf, v * factor, tangent))
                .collect();
            Curve::new(
                keys,
                CurveSettings {
                    output,
                    ..CurveSettings::default()
                },
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{AngularUnit, TimeUnit};

    #[test]
    fn curves_to_rows_and_back() {
        let units = Units {
            angular: AngularUnit::Degree,
            time: TimeUnit::parse("ntsc").unwrap(),
            ..Units::default()
        };
        let data = MovData::from_rows(&[vec![0.0, 90.0], vec![1.0, 45.0], vec![3.0, 0.0]]).unwrap();
        let curves = to_curves(
            &data,
            &[OutputKind::Linear, OutputKind::Angular],
            10.0,
            &units,
            TangentType::Linear,
        )
        .unwrap();
        assert_eq!(curves[1].keys()[0].time, 10.0 / 30.0);
        assert!((curves[1].keys()[0].value - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        let refs: Vec<&Curve> = curves.iter().collect();
        let again = sample(&refs, &frames(10.0, 12.0, 1.0).unwrap(), &units).unwrap();
        for (a, b) in again.values().iter().zip(data.values()) {
            assert!((a - b).abs() < 1e-12);
        }
        let half = sample(&refs, &[10.5], &units).unwrap();
        assert!((half.values()[0] - 0.5).abs() < 1e-12);
        assert!(to_curves(&data, &[OutputKind::Linear], 1.0, &units, TangentType::Auto).is_err());
    }

    #[test]
    fn frame_ranges() {
        assert_eq!(frames(1.0, 3.0, 1.0).unwrap(), [1.0, 2.0, 3.0]);
        assert_eq!(frames(0.0, 1.0, 0.25).unwrap().len(), 5);
        assert!(frames(0.0, 1e12, 1.0).is_err());
        assert!(frames(2.0, 1.0, 1.0).is_err());
        assert!(frames(0.0, 1.0, 0.0).is_err());
    }
}
