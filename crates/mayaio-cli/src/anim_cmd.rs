//! `mayaio anim info|eval|plot|convert` and `mayaio mov info|export|import`: animation
//! curves from `.anim` files (or their JSON form), and `.mov` channel files.
//!
//! Times on the command line and in the output are in the file's units (frames of its
//! time unit; input values for unitless-input curves) and values in the file's display
//! units (degrees, centimetres ...) unless `--internal` asks for seconds and internal
//! units.

mod mov;
mod plot;

use std::io::Write;

use clap::{Args, Subcommand, ValueEnum};
use mayaio::anim::file::{self, AnimFile, CurveUnits, ReadOptions, Strictness, WriteOptions};
use mayaio::anim::{json, Curve};
use mayaio::error::{Diagnostic, Severity};
use mayaio::units::Units;
use serde_json::{json, Value};

use crate::common::{print_json, write_output, CmdResult, Ctx, Failure};

pub use mov::MovCommand;

#[derive(Subcommand, Debug)]
pub enum AnimCommand {
    /// Summarise an .anim file: header, and per curve its channel, kinds, keys and ranges.
    Info(InfoArgs),
    /// Evaluate curves at times or over a frame range (as Maya would).
    Eval(EvalArgs),
    /// Draw the curves with their keys and tangent handles into a PNG.
    Plot(PlotArgs),
    /// Convert between .anim and its JSON form (by the names' extensions), or rewrite an
    /// .anim file in Maya's layout.
    Convert(ConvertArgs),
}

/// How a curve file is read.
#[derive(Args, Debug, Clone, Copy)]
pub struct ReadOpts {
    /// Accept what game-tool exporters write (warnings instead of errors).
    #[arg(long)]
    lenient: bool,
}

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// An .anim file (or the JSON form, by a .json name).
    file: String,
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    read: ReadOpts,
}

#[derive(Args, Debug)]
pub struct EvalArgs {
    file: String,
    /// Curves to evaluate: channel (`node.attr`), attribute name, or index (`#0`); all
    /// curves when none is given.
    curves: Vec<String>,
    /// Times to evaluate at (comma-separated or repeated), in the file's time unit.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    at: Vec<f64>,
    /// A frame range `START:END[:STEP]` (inclusive).
    #[arg(long, conflicts_with = "at", allow_hyphen_values = true)]
    frames: Option<String>,
    /// Times are seconds and values internal units (cm, radians).
    #[arg(long)]
    internal: bool,
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    read: ReadOpts,
}

#[derive(Args, Debug)]
pub struct PlotArgs {
    file: String,
    /// Curves to draw (default: all, up to --max).
    curves: Vec<String>,
    /// Output PNG.
    #[arg(short, long)]
    output: String,
    /// Frame range to show `START:END` (default: the keys, with a margin).
    #[arg(long, allow_hyphen_values = true)]
    frames: Option<String>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1200)]
    width: u32,
    /// Height of each curve's panel in pixels.
    #[arg(long, default_value_t = 280)]
    panel_height: u32,
    /// Most curves to draw when none are named.
    #[arg(long, default_value_t = 12)]
    max: usize,
    /// Leave out the tangent handles.
    #[arg(long)]
    no_handles: bool,
    #[command(flatten)]
    read: ReadOpts,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Anim,
    Json,
}

#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Input (.anim, or .json in mayaio's JSON form); `-` for stdin.
    input: String,
    /// Output; `-` for stdout.
    output: String,
    /// Output format (default: from the output's extension; .anim when unclear).
    #[arg(long, value_enum)]
    to: Option<Format>,
    /// Input format (default: from the input's extension and content).
    #[arg(long, value_enum)]
    from: Option<Format>,
    /// animVersion to write (1.0 cannot hold weighted curves).
    #[arg(long, value_parser = ["1.0", "1.1"])]
    anim_version: Option<String>,
    #[command(flatten)]
    read: ReadOpts,
}

/// Runs `mayaio mov ...`.
pub fn mov_run(ctx: &Ctx, cmd: MovCommand) -> CmdResult {
    mov::run(ctx, cmd)
}

pub fn run(ctx: &Ctx, cmd: AnimCommand) -> CmdResult {
    match cmd {
        AnimCommand::Info(a) => info(ctx, a),
        AnimCommand::Eval(a) => eval(ctx, a),
        AnimCommand::Plot(a) => plot::run(ctx, a),
        AnimCommand::Convert(a) => convert(ctx, a),
    }
}

/// Is this name (or these bytes) the JSON form?
fn is_json(name: &str, bytes: &[u8], forced: Option<Format>) -> bool {
    match forced {
        Some(f) => f == Format::Json,
        None => {
            let lower = name.to_ascii_lowercase();
            lower.ends_with(".json")
                || (!lower.ends_with(".anim")
                    && bytes.iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{'))
        }
    }
}

/// Reads an .anim file or its JSON form; warnings go to stderr.
pub(crate) fn load(
    ctx: &Ctx,
    name: &str,
    read: ReadOpts,
    forced: Option<Format>,
) -> Result<AnimFile, Failure> {
    let data = ctx.opener.read(name)?;
    if is_json(name, &data, forced) {
        return Ok(json::from_slice(&data).map_err(|e| e.with_source(name))?);
    }
    let options = ReadOptions {
        strictness: if read.lenient {
            Strictness::Lenient
        } else {
            Strictness::Strict
        },
        ..ReadOptions::default()
    };
    let (file, diags) = file::read_bytes(&data, &options).map_err(|e| e.with_source(name))?;
    report(name, &diags);
    Ok(file)
}

fn report(name: &str, diags: &[Diagnostic]) {
    for d in diags.iter().filter(|d| d.severity >= Severity::Warning) {
        let mut d = d.clone();
        d.location.source.get_or_insert_with(|| name.to_string());
        eprintln!("mayaio: {d}");
    }
}

/// The selected curves: (channel name, curve, its file units).
pub(crate) fn select<'f>(
    file: &'f AnimFile,
    names: &[String],
    max: usize,
) -> Result<Vec<(String, &'f Curve, CurveUnits)>, Failure> {
    let header = file.header.units(&Units::default());
    let picked: Vec<_> = if names.is_empty() {
        file.curves().take(max).collect()
    } else {
        names
            .iter()
            .map(|n| {
                file.find(n).ok_or_else(|| {
                    let known: Vec<String> =
                        file.curves().map(|(e, _)| e.channel()).take(20).collect();
                    Failure::Usage(format!("no curve {n:?} (curves: {})", known.join(", ")))
                })
            })
            .collect::<Result<_, _>>()?
    };
    Ok(picked
        .into_iter()
        .map(|(e, fc)| (e.channel(), &fc.curve, fc.file_units(&header)))
        .collect())
}

/// Parses `START:END[:STEP]` and lists the frames.
pub(crate) fn frame_range(text: &str) -> Result<Vec<f64>, Failure> {
    let (start, end, step) = frame_spec(text)?;
    Ok(mayaio::anim::mov::convert::frames(start, end, step)?)
}

/// Parses `START:END[:STEP]` (step 1 when absent).
pub(crate) fn frame_spec(text: &str) -> Result<(f64, f64, f64), Failure> {
    let parts: Vec<&str> = text.split(':').collect();
    let num = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| Failure::Usage(format!("--frames {text}: {s:?} is not a number")))
    };
    let (start, end, step) = match parts.as_slice() {
        [a, b] => (num(a)?, num(b)?, 1.0),
        [a, b, c] => (num(a)?, num(b)?, num(c)?),
        _ => {
            return Err(Failure::Usage(format!(
                "--frames {text}: expected START:END or START:END:STEP"
            )))
        }
    };
    Ok((start, end, step))
}

fn unit_names(units: &CurveUnits) -> Value {
    json!({
        "input": units.input.as_ref().map_or("unitless".to_string(), |u| u.name().to_string()),
        "output": units.output.name(),
        "tangent_angle": units.tangent_angle.name(),
    })
}

fn info(ctx: &Ctx, a: InfoArgs) -> CmdResult {
    let file = load(ctx, &a.file, a.read, None)?;
    let header = file.header.units(&Units::default());
    let mut curves = Vec::new();
    let mut placeholders = Vec::new();
    for e in &file.entries {
        let Some(fc) = &e.curve else {
            placeholders
                .push(json!({"node": e.node, "row": e.row, "child": e.child, "attr": e.attr}));
            continue;
        };
        let c = &fc.curve;
        let units = fc.file_units(&header);
        let vy = units.output_factor();
        let mut types: Vec<&str> = c
            .keys()
            .iter()
            .flat_map(|k| [k.in_type.name(), k.out_type.name()])
            .collect();
        types.sort_unstable();
        types.dedup();
        curves.push(json!({
            "channel": e.channel(),
            "attribute": e.attribute,
            "leaf": e.leaf,
            "node": e.node,
            "row": e.row, "child": e.child, "attr": e.attr,
            "input": c.input().name(),
            "output": c.output().name(),
            "weighted": c.is_weighted(),
            "pre_infinity": c.pre_infinity().name(),
            "post_infinity": c.post_infinity().name(),
            "keys": c.len(),
            "time_range": c.time_range().map(|(a, b)| [units.input_in_file(a), units.input_in_file(b)]),
            "value_range": c.value_range().map(|(a, b)| [a / vy, b / vy]),
            "units": unit_names(&units),
            "tangent_types": types,
            "approximate_tangents": c.has_approximate_tangents(),
        }));
    }
    if a.json {
        return print_json(&json!({
            "file": a.file,
            "header": file.header,
            "curves": curves,
            "placeholders": placeholders,
        }));
    }
    let mut out = std::io::stdout().lock();
    let h = &file.header;
    writeln!(
        out,
        "{}: animVersion {}, Maya {}, {} / {} / {}, {} curves, {} placeholders",
        a.file,
        h.anim_version,
        if h.maya_version.is_empty() {
            "?"
        } else {
            &h.maya_version
        },
        header.time.name(),
        header.linear.name(),
        header.angular.name(),
        curves.len(),
        placeholders.len()
    )?;
    for c in &curves {
        let range = |v: &Value| match v.as_array() {
            Some(r) if r.len() == 2 => format!(
                "{}..{}",
                file::write::number(r[0].as_f64().unwrap_or(0.0)),
                file::write::number(r[1].as_f64().unwrap_or(0.0))
            ),
            _ => "-".into(),
        };
        let types: Vec<&str> = c["tangent_types"].as_array().map_or(Vec::new(), |t| {
            t.iter().filter_map(|v| v.as_str()).collect()
        });
        writeln!(
            out,
            "  {:<32} {:>5} keys  {:<8} {:<3} {}  t {}  v {} {}  {}{}",
            c["channel"].as_str().unwrap_or(""),
            c["keys"],
            c["output"].as_str().unwrap_or(""),
            c["units"]["output"]
                .as_str()
                .filter(|u| *u != "unitless")
                .unwrap_or(""),
            if c["weighted"] == true {
                "weighted"
            } else {
                ""
            },
            range(&c["time_range"]),
            range(&c["value_range"]),
            format_args!(
                "{}/{}",
                c["pre_infinity"].as_str().unwrap_or(""),
                c["post_infinity"].as_str().unwrap_or("")
            ),
            types.join(","),
            if c["approximate_tangents"] == true {
                " (approximate tangents)"
            } else {
                ""
            },
        )?;
    }
    for p in &placeholders {
        writeln!(
            out,
            "  {:<32} placeholder (row {}, child {})",
            p["node"].as_str().unwrap_or(""),
            p["row"],
            p["child"]
        )?;
    }
    Ok(())
}

fn eval(ctx: &Ctx, a: EvalArgs) -> CmdResult {
    let file = load(ctx, &a.file, a.read, None)?;
    let selected = select(&file, &a.curves, usize::MAX)?;
    if selected.is_empty() {
        return Err(Failure::Usage(format!("{} has no curves", a.file)));
    }
    let times: Vec<f64> = match (&a.frames, a.at.is_empty()) {
        (Some(r), _) => frame_range(r)?,
        (None, false) => a.at.clone(),
        (None, true) => {
            return Err(Failure::Usage(
                "give --at TIMES or --frames START:END".into(),
            ))
        }
    };
    let columns: Vec<Vec<f64>> = selected
        .iter()
        .map(|(_, curve, units)| {
            let (tx, vy) = if a.internal {
                (1.0, 1.0)
            } else {
                (units.input_factor(), units.output_factor())
            };
            let seconds: Vec<f64> = times.iter().map(|t| t * tx).collect();
            curve
                .evaluate_many(&seconds)
                .into_iter()
                .map(|v| v / vy)
                .collect()
        })
        .collect();
    if a.json {
        let curves: Vec<Value> = selected
            .iter()
            .zip(&columns)
            .map(|((name, _, units), values)| {
                json!({
                    "channel": name,
                    "units": if a.internal { json!("internal") } else { unit_names(units) },
                    "values": values,
                })
            })
            .collect();
        return print_json(&json!({"times": times, "curves": curves}));
    }
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let names: Vec<&str> = selected.iter().map(|(n, _, _)| n.as_str()).collect();
    writeln!(
        out,
        "# {}\t{}",
        if a.internal { "seconds" } else { "time" },
        names.join("\t")
    )?;
    for (i, t) in times.iter().enumerate() {
        write!(out, "{}", file::write::number(*t))?;
        for c in &columns {
            write!(out, "\t{}", file::write::number(c[i]))?;
        }
        writeln!(out)?;
    }
    out.flush()?;
    Ok(())
}

fn convert(ctx: &Ctx, a: ConvertArgs) -> CmdResult {
    let mut file = load(ctx, &a.input, a.read, a.from)?;
    let to =
        a.to.unwrap_or(if a.output.to_ascii_lowercase().ends_with(".json") {
            Format::Json
        } else {
            Format::Anim
        });
    let bytes = match to {
        Format::Json => json::to_string(&file).into_bytes(),
        Format::Anim => {
            if let Some(v) = a.anim_version {
                file.header.anim_version = v;
            }
            file::to_bytes(&file, &WriteOptions::default())?
        }
    };
    write_output(ctx, &a.output, &bytes)
}
