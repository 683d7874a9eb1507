//! `mayaio anim plot`: one panel per curve — the evaluated curve (lighter where it is
//! infinity), its keys, and their tangent handles — drawn with plotters into a PNG.
//!
//! Text needs a font. None is bundled: a TrueType font is read at run time from
//! `MAYAIO_PLOT_FONT` or a standard system location (DejaVu, Liberation, Noto, Free,
//! Arial, ...). Without one the plot is drawn without captions and tick labels
//! (`MAYAIO_PLOT_FONT=none` forces that).

use std::sync::OnceLock;

use mayaio::anim::file::CurveUnits;
use mayaio::anim::Curve;
use mayaio::names::glob_match;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::{frame_spec, load, select, PlotArgs};
use crate::common::{write_output, CmdResult, Ctx, Failure};

/// Where fonts usually are, most common first.
const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu-sans-fonts/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/liberation-sans/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/noto/NotoSans-Regular.ttf",
    "/usr/share/fonts/noto/NotoSans-Regular.ttf",
    "/usr/share/fonts/truetype/freefont/FreeSans.ttf",
    "/usr/local/share/fonts/DejaVuSans.ttf",
    "/System/Library/Fonts/Supplemental/Arial.ttf",
    "/Library/Fonts/Arial.ttf",
    "C:\\Windows\\Fonts\\arial.ttf",
    "C:\\Windows\\Fonts\\segoeui.ttf",
];

/// Registers a font once per process; true when text can be drawn.
fn fonts_available() -> bool {
    static READY: OnceLock<bool> = OnceLock::new();
    *READY.get_or_init(|| {
        let chosen = std::env::var("MAYAIO_PLOT_FONT").ok();
        if chosen.as_deref() == Some("none") {
            return false;
        }
        let candidates: Vec<String> = match chosen {
            Some(path) => vec![path],
            None => FONT_PATHS.iter().map(|s| s.to_string()).collect(),
        };
        for path in candidates {
            let Ok(bytes) = std::fs::read(&path) else {
                continue;
            };
            // plotters keeps fonts for the life of the process.
            let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
            if plotters::style::register_font("sans-serif", FontStyle::Normal, bytes).is_ok() {
                return true;
            }
        }
        false
    })
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

fn plot_error<E: std::fmt::Display>(e: E) -> Failure {
    Failure::Error(mayaio::Error::Invalid(format!("plot: {e}")))
}

pub fn run(ctx: &Ctx, a: PlotArgs) -> CmdResult {
    let file = load(ctx, &a.file, a.read, None)?;
    let max = a.max.max(1);
    let selected = if a.globs.is_empty() {
        select(&file, &a.curves, max)?
    } else {
        // The channels the globs match, in file order, by index (names may repeat).
        let picked: Vec<String> = file
            .curves()
            .enumerate()
            .filter(|(_, (e, _))| {
                let channel = e.channel();
                a.globs
                    .iter()
                    .any(|g| glob_match(g.as_bytes(), channel.as_bytes()))
            })
            .map(|(i, _)| format!("#{i}"))
            .collect();
        if picked.is_empty() {
            return Err(Failure::Usage(format!(
                "{}: no curve matches --curves {}",
                a.file,
                a.globs.join(",")
            )));
        }
        let shown: Vec<String> = picked.iter().take(max).cloned().collect();
        if picked.len() > shown.len() {
            eprintln!(
                "mayaio: {}: drawing {} of the {} curves matching --curves {} (--max {max})",
                a.file,
                shown.len(),
                picked.len(),
                a.globs.join(",")
            );
        }
        select(&file, &shown, max)?
    };
    if selected.is_empty() {
        return Err(Failure::Usage(format!("{} has no curves to plot", a.file)));
    }
    let total = file.curves().count();
    if a.curves.is_empty() && a.globs.is_empty() && total > selected.len() {
        eprintln!(
            "mayaio: {}: drawing the first {} of {total} curves; choose others with \
             --curves GLOB or draw more with --max N",
            a.file,
            selected.len()
        );
    }
    let frames = match &a.frames {
        Some(r) => match frame_spec(r)? {
            (s, e, _) if e > s && s.is_finite() && e.is_finite() => Some((s, e)),
            _ => return Err(Failure::Usage(format!("--frames {r}: need START < END"))),
        },
        None => None,
    };
    let width = a.width.clamp(200, 8000);
    let panel = a.panel_height.clamp(120, 4000);
    let height = (panel as u64 * selected.len() as u64).min(16_000) as u32;
    let mut buffer = vec![0u8; width as usize * height as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buffer, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let areas = root.split_evenly((selected.len(), 1));
        for (i, ((name, curve, units), area)) in selected.iter().zip(areas.iter()).enumerate() {
            draw_panel(
                area,
                name,
                curve,
                units,
                frames,
                PALETTE[i % PALETTE.len()],
                !a.no_handles,
            )?;
        }
        root.present().map_err(plot_error)?;
    }
    let image = image::RgbImage::from_raw(width, height, buffer)
        .ok_or_else(|| plot_error("image buffer size"))?;
    let mut png = std::io::Cursor::new(Vec::new());
    image
        .write_to(&mut png, image::ImageFormat::Png)
        .map_err(plot_error)?;
    write_output(ctx, &a.output, png.get_ref())
}

/// Round positions between `lo` and `hi` (steps of 1, 2 or 5 times a power of ten).
fn nice_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return Vec::new();
    }
    let raw = span / 8.0;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * power);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).take(100).map(|i| i as f64 * step).collect()
}

/// A tangent in display units (input units, output units).
fn display(t: mayaio::anim::Tangent, units: &CurveUnits) -> (f64, f64) {
    (t.x / units.input_factor(), t.y / units.output_factor())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    name: &str,
    curve: &Curve,
    units: &CurveUnits,
    frames: Option<(f64, f64)>,
    color: RGBColor,
    handles: bool,
) -> CmdResult
where
    DB::ErrorType: 'static,
{
    let (tx, vy) = (units.input_factor(), units.output_factor());
    let keys: Vec<(f64, f64)> = curve
        .keys()
        .iter()
        .map(|k| (k.time / tx, k.value / vy))
        .collect();
    let (x0, x1) = frames.unwrap_or_else(|| match (keys.first(), keys.last()) {
        (Some(a), Some(b)) if b.0 > a.0 => {
            let pad = (b.0 - a.0) * 0.08;
            (a.0 - pad, b.0 + pad)
        }
        (Some(a), _) => (a.0 - 1.0, a.0 + 1.0),
        _ => (0.0, 1.0),
    });
    let (w, _) = area.dim_in_pixel();
    let samples = (w as usize * 2).clamp(64, 20_000);
    let xs: Vec<f64> = (0..samples)
        .map(|i| x0 + (x1 - x0) * i as f64 / (samples - 1) as f64)
        .collect();
    let seconds: Vec<f64> = xs.iter().map(|x| x * tx).collect();
    let ys: Vec<f64> = curve
        .evaluate_many(&seconds)
        .iter()
        .map(|v| v / vy)
        .collect();
    // Handle end points: real positions on weighted curves; on non-weighted ones only the
    // direction means something, so they are drawn at a fixed length on screen later.
    let weighted_ends: Vec<(f64, f64)> = if curve.is_weighted() && handles {
        curve
            .keys()
            .iter()
            .zip(&keys)
            .flat_map(|(k, &(kx, ky))| {
                let (ix, iy) = display(k.in_tangent, units);
                let (ox, oy) = display(k.out_tangent, units);
                [
                    (kx - ix / 3.0, ky - iy / 3.0),
                    (kx + ox / 3.0, ky + oy / 3.0),
                ]
            })
            .collect()
    } else {
        Vec::new()
    };
    let finite = |v: &f64| v.is_finite();
    let (mut lo, mut hi) = ys
        .iter()
        .chain(keys.iter().map(|k| &k.1))
        .chain(
            weighted_ends
                .iter()
                .filter(|p| p.0 >= x0 && p.0 <= x1)
                .map(|p| &p.1),
        )
        .filter(|v| finite(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(*v), hi.max(*v))
        });
    if lo > hi {
        (lo, hi) = (-1.0, 1.0);
    }
    if hi - lo < 1e-9 * hi.abs().max(1.0) {
        lo -= 1.0;
        hi += 1.0;
    }
    let pad = (hi - lo) * 0.08;
    let (y0, y1) = (lo - pad, hi + pad);
    let text = fonts_available();
    let mut builder = ChartBuilder::on(area);
    builder.margin(12);
    if text {
        let caption = format!(
            "{name}  ({}, {}{}, {} / {})",
            units.output.name(),
            if curve.is_weighted() {
                "weighted, "
            } else {
                ""
            },
            units
                .input
                .as_ref()
                .map_or("unitless input".to_string(), |u| format!(
                    "frames at {}",
                    u.name()
                )),
            curve.pre_infinity().name(),
            curve.post_infinity().name()
        );
        builder
            .caption(caption, ("sans-serif", 16))
            .x_label_area_size(28)
            .y_label_area_size(64);
    }
    let mut chart = builder
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(plot_error)?;
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(215, 215, 215));
    if text {
        mesh.label_style(("sans-serif", 12));
    } else {
        mesh.x_labels(0).y_labels(0);
    }
    mesh.draw().map_err(plot_error)?;
    if !text {
        // Without tick labels plotters draws no grid: draw one, and a frame.
        let grid = RGBColor(225, 225, 225);
        for x in nice_ticks(x0, x1) {
            chart
                .draw_series(LineSeries::new([(x, y0), (x, y1)], grid))
                .map_err(plot_error)?;
        }
        for y in nice_ticks(y0, y1) {
            chart
                .draw_series(LineSeries::new([(x0, y), (x1, y)], grid))
                .map_err(plot_error)?;
        }
        let frame = [(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)];
        chart
            .draw_series(LineSeries::new(frame, RGBColor(160, 160, 160)))
            .map_err(plot_error)?;
    }
    let (first, last) = curve
        .time_range()
        .map_or((x0, x1), |(a, b)| (a / tx, b / tx));
    let light = color.mix(0.35);
    // Infinity (outside the keys) lighter, the keyed range in full colour.
    let segment = |inside: bool| {
        xs.iter()
            .zip(&ys)
            .filter(move |(x, y)| y.is_finite() && ((**x >= first && **x <= last) == inside))
            .map(|(x, y)| (*x, *y))
            .collect::<Vec<_>>()
    };
    let before: Vec<(f64, f64)> = segment(false).into_iter().filter(|p| p.0 < first).collect();
    let after: Vec<(f64, f64)> = segment(false).into_iter().filter(|p| p.0 > last).collect();
    for part in [before, after] {
        chart
            .draw_series(LineSeries::new(part, light.stroke_width(2)))
            .map_err(plot_error)?;
    }
    chart
        .draw_series(LineSeries::new(segment(true), color.stroke_width(2)))
        .map_err(plot_error)?;
    if handles {
        let (pw, ph) = chart.plotting_area().dim_in_pixel();
        let (sx, sy) = (pw as f64 / (x1 - x0), ph as f64 / (y1 - y0));
        let grey = RGBColor(110, 110, 110);
        for (k, &(kx, ky)) in curve.keys().iter().zip(&keys) {
            if kx < x0 || kx > x1 {
                continue;
            }
            for (t, sign) in [(k.in_tangent, -1.0), (k.out_tangent, 1.0)] {
                let (dx, dy) = display(t, units);
                let end = if curve.is_weighted() {
                    (kx + sign * dx / 3.0, ky + sign * dy / 3.0)
                } else {
                    let pixels = (dx * sx).hypot(dy * sy);
                    if !(pixels > 0.0 && pixels.is_finite()) {
                        continue;
                    }
                    let scale = 36.0 / pixels;
                    (kx + sign * dx * scale, ky + sign * dy * scale)
                };
                if !(end.0.is_finite() && end.1.is_finite()) {
                    continue;
                }
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(kx, ky), end],
                        grey.stroke_width(1),
                    )))
                    .map_err(plot_error)?;
                chart
                    .draw_series(std::iter::once(Circle::new(end, 3, grey.filled())))
                    .map_err(plot_error)?;
            }
        }
    }
    chart
        .draw_series(
            keys.iter()
                .filter(|k| k.0 >= x0 && k.0 <= x1)
                .map(|&k| Circle::new(k, 4, BLACK.filled())),
        )
        .map_err(plot_error)?;
    Ok(())
}
