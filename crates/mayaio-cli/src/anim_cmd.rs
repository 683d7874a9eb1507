//! `mayaio anim info|eval|plot|convert|export|import` and `mayaio mov info|export|import`:
//! animation curves from `.anim` files (or their JSON form), ATOM files, or the animCurve
//! nodes of Maya ASCII scenes (told apart by content), and `.mov` channel files.
//!
//! An ATOM file reads as the `.anim` clipboard it converts to (one row per node block);
//! what has no `.anim` form (static and baked values, animation layers) is shown by
//! `anim info` and reported on stderr by the commands that convert.
//!
//! A scene given where an `.anim` file is expected reads as the clipboard `anim export`
//! would write (every curve with the `node.attr` it drives), plus the curves that drive
//! nothing, named by their node. Channels may be named as Maya writes them (`pCube1.tx`),
//! by long name (`pCube1.translateX`), by DAG path, or by the curve node's name.
//!
//! Times on the command line and in the output are in the file's units (frames of its
//! time unit; input values for unitless-input curves) and values in the file's display
//! units (degrees, centimetres ...) unless `--internal` asks for seconds and internal
//! units.

mod atom;
mod mov;
mod plot;

use std::io::Write;

use clap::{Args, Subcommand, ValueEnum};
use mayaio::anim::atom::{AtomFile, Conversion};
use mayaio::anim::file::{self, AnimFile, CurveUnits, ReadOptions, Strictness, WriteOptions};
use mayaio::anim::scene::{self as anim_scene, ExportOptions, ImportOptions, PasteMode};
use mayaio::anim::{json, Curve};
use mayaio::ascii::Document;
use mayaio::detect::FileKind;
use mayaio::error::{Diagnostic, Severity};
use mayaio::report::anim::{AnimInfo, AtomValues, EvalReport, ExportReport, ImportSummary};
use mayaio::scene::{LoadOptions, Scene};
use mayaio::units::Units;

use crate::common::{self, print_json, write_output, CmdResult, Ctx, Failure};

pub use mov::MovCommand;

#[derive(Subcommand, Debug)]
pub enum AnimCommand {
    /// Summarise an .anim file: header, and per curve its channel, kinds, keys and ranges.
    Info(InfoArgs),
    /// Evaluate curves at times or over a frame range (as Maya would).
    Eval(EvalArgs),
    /// Draw the curves with their keys and tangent handles into a PNG.
    Plot(PlotArgs),
    /// Convert between .anim, ATOM (.atom) and the JSON form (by the names' extensions),
    /// or rewrite a file in Maya's layout.
    Convert(ConvertArgs),
    /// Write the animation of a Maya ASCII scene as an .anim file, or ATOM by an .atom
    /// name (like File > Export
    /// Selection with the animImportExport plug-in).
    Export(ExportArgs),
    /// Paste the curves of an .anim file (or JSON, or another scene) onto a scene's
    /// attributes as animCurve nodes, and write the scene (every other byte kept).
    Import(ImportArgs),
}

#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The scene (.ma or .ma.gz).
    scene: String,
    /// Output .anim (.atom for ATOM, .json for mayaio's JSON form); `-` for stdout.
    #[arg(short, long)]
    output: String,
    /// Objects to export, in clipboard row order (default: every animated node).
    #[arg(long, value_delimiter = ',')]
    nodes: Vec<String>,
    /// Also the DAG descendants of --nodes, with placeholders for un-animated ones.
    #[arg(long, requires = "nodes")]
    hierarchy: bool,
    /// Also curves that drive nothing (written as `anim 0 0 0`).
    #[arg(long)]
    unconnected: bool,
    /// animVersion to write (1.0 cannot hold weighted curves).
    #[arg(long, value_parser = ["1.0", "1.1"])]
    anim_version: Option<String>,
    #[command(flatten)]
    report: crate::common::JsonArg,
}

#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum PasteArg {
    Replace,
    Merge,
    Insert,
}

#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The scene to paste into (.ma or .ma.gz).
    scene: String,
    /// The curves: .anim, ATOM, mayaio's JSON form, or another scene.
    curves: String,
    /// The scene to write (`-` for stdout; the input scene itself only with --in-place).
    #[arg(short, long)]
    output: String,
    /// Allow -o to be the input scene (rewritten atomically).
    #[arg(long)]
    in_place: bool,
    /// Target objects: with --by-order, clipboard row i goes onto the i-th; otherwise
    /// only the curves of these nodes are pasted.
    #[arg(long, value_delimiter = ',')]
    nodes: Vec<String>,
    /// Connect clipboard rows to --nodes in order instead of by node name.
    #[arg(long, requires = "nodes")]
    by_order: bool,
    /// How pasted keys combine with a curve already on the attribute.
    #[arg(long, value_enum, default_value = "replace")]
    mode: PasteArg,
    /// Frames (of the scene's time unit) added to every pasted key.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    time_offset: f64,
    /// Skip curves whose node is not in the scene instead of failing.
    #[arg(long)]
    skip_missing: bool,
    #[command(flatten)]
    report: crate::common::JsonArg,
    #[command(flatten)]
    read: ReadOpts,
}

/// How a curve file is read.
#[derive(Args, Debug, Clone, Copy)]
pub struct ReadOpts {
    /// Accept what game-tool exporters write (warnings instead of errors).
    #[arg(long)]
    lenient: bool,
}

impl ReadOpts {
    /// The library's read options (.anim and ATOM alike).
    pub(crate) fn options(self) -> ReadOptions {
        ReadOptions {
            strictness: if self.lenient {
                Strictness::Lenient
            } else {
                Strictness::Strict
            },
            ..ReadOptions::default()
        }
    }
}

#[derive(Args, Debug)]
pub struct InfoArgs {
    /// An .anim file (or the JSON form, by a .json name).
    file: String,
    #[command(flatten)]
    report: crate::common::JsonArg,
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
    #[command(flatten)]
    report: crate::common::JsonArg,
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
    /// Only the curves whose channel (`node.attr`) matches one of these globs (`*` any
    /// run of characters, `?` one; comma-separated or repeated).
    #[arg(long = "curves", value_delimiter = ',', conflicts_with = "curves")]
    globs: Vec<String>,
    /// Most curves to draw when none are named (the rest are counted on stderr).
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
    /// ATOM (atomImportExport): curves with their nodes, static and baked values.
    Atom,
}

impl Format {
    /// The format an output name asks for (`.json`, `.atom`; `.anim` otherwise).
    pub(crate) fn of_output(name: &str) -> Format {
        let lower = name.to_ascii_lowercase();
        let lower = lower.strip_suffix(".gz").unwrap_or(&lower);
        if lower.ends_with(".json") {
            Format::Json
        } else if lower.ends_with(".atom") {
            Format::Atom
        } else {
            Format::Anim
        }
    }
}

#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Input (.anim, .atom, .json in mayaio's JSON form, or a scene); `-` for stdin.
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
        AnimCommand::Export(a) => export(ctx, a),
        AnimCommand::Import(a) => import(ctx, a),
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
    Ok(load_with_atom(ctx, name, read, forced)?.0)
}

/// Like [`load`]; for an ATOM file also the file itself and what its `.anim` form lacks.
pub(crate) fn load_with_atom(
    ctx: &Ctx,
    name: &str,
    read: ReadOpts,
    forced: Option<Format>,
) -> Result<(AnimFile, Option<(AtomFile, Conversion)>), Failure> {
    let (kind, data) = common::read_input(ctx, name)?;
    load_data(name, kind, data, read, forced)
}

/// [`load_with_atom`] of an input already read (`kind` as [`mayaio::detect::sniff`] said).
fn load_data(
    name: &str,
    kind: FileKind,
    data: mayaio::io::Data,
    read: ReadOpts,
    forced: Option<Format>,
) -> Result<(AnimFile, Option<(AtomFile, Conversion)>), Failure> {
    if forced == Some(Format::Atom) || (forced.is_none() && kind == FileKind::Atom) {
        let file = atom::read(name, &data, read)?;
        let (anim, conv) = file.to_anim_file();
        return Ok((anim, Some((file, conv))));
    }
    if forced.is_none() && kind == FileKind::MayaAscii {
        let scene = scene_of(name, data)?;
        let options = ExportOptions {
            include_unconnected: true,
            ..ExportOptions::default()
        };
        let file = anim_scene::to_anim_file(&scene, &options).map_err(|e| e.with_source(name))?;
        return Ok((file, None));
    }
    if is_json(name, &data, forced) {
        return Ok((
            json::from_slice(&data).map_err(|e| e.with_source(name))?,
            None,
        ));
    }
    let (file, diags) =
        file::read_bytes(&data, &read.options()).map_err(|e| e.with_source(name))?;
    report(name, &diags);
    Ok((file, None))
}

/// Parses a scene read through the opener (references resolve next to `name`); what its
/// animCurves hold that is not evaluated as Maya wrote it (tangent type codes no Maya
/// version documents) is reported on stderr.
pub(crate) fn scene_of(name: &str, data: mayaio::io::Data) -> Result<Scene, Failure> {
    let doc = Document::parse(data).map_err(|e| e.with_source(name))?;
    let path = (name != "-").then(|| std::path::Path::new(name));
    let scene = Scene::from_document_with(doc, &LoadOptions::default(), path);
    for (node, w) in anim_scene::tangent_warnings(&scene) {
        eprintln!("mayaio: {name}: warning: {node}: {w}");
    }
    Ok(scene)
}

/// Like [`load`], and the curve names as the loaded file knows them: for a scene,
/// `pCube1.tx`, DAG paths and curve node names become the channels' `node.leaf`.
pub(crate) fn load_named(
    ctx: &Ctx,
    name: &str,
    read: ReadOpts,
    names: &[String],
) -> Result<(AnimFile, Vec<String>), Failure> {
    let (kind, data) = common::read_input(ctx, name)?;
    if kind != FileKind::MayaAscii {
        return Ok((load_data(name, kind, data, read, None)?.0, names.to_vec()));
    }
    let scene = scene_of(name, data)?;
    let options = ExportOptions {
        include_unconnected: true,
        ..ExportOptions::default()
    };
    let file = anim_scene::to_anim_file(&scene, &options).map_err(|e| e.with_source(name))?;
    let names = names
        .iter()
        .map(|n| {
            // Globs are matched against the exported channel names (see `select`).
            if file.find(n).is_some() || n.contains(['*', '?']) {
                return n.clone();
            }
            anim_scene::canonical_channel(&scene, n).unwrap_or_else(|| n.clone())
        })
        .collect();
    Ok((file, names))
}

pub(crate) fn report(name: &str, diags: &[Diagnostic]) {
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
        // Globs, namespace wildcards and unambiguous short names, as `ls` takes them.
        let mut picked = Vec::new();
        for n in names {
            picked.extend(file.select(n).map_err(|e| Failure::Usage(e.to_string()))?);
        }
        picked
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

fn info(ctx: &Ctx, a: InfoArgs) -> CmdResult {
    let (file, atom) = load_with_atom(ctx, &a.file, a.read, None)?;
    let header = file.header.units(&Units::default());
    let report = AnimInfo::of(&a.file, &file, atom.as_ref().map(|(f, _)| f));
    if a.report.json {
        return print_json(&report);
    }
    let mut out = std::io::stdout().lock();
    let h = &file.header;
    let maya = if h.maya_version.is_empty() {
        "?"
    } else {
        &h.maya_version
    };
    match &report.atom {
        Some(s) => writeln!(
            out,
            "{}: ATOM {}, Maya {maya}, {} / {} / {}, {} nodes, {} curves, {} static values, {} baked channels",
            a.file,
            s.atom_version,
            header.time.name(),
            header.linear.name(),
            header.angular.name(),
            s.nodes.len(),
            s.counts.curves,
            s.counts.statics,
            s.counts.cached,
        )?,
        None => writeln!(
            out,
            "{}: animVersion {}, Maya {maya}, {} / {} / {}, {} curves, {} placeholders",
            a.file,
            h.anim_version,
            header.time.name(),
            header.linear.name(),
            header.angular.name(),
            report.curves.len(),
            report.placeholders.len()
        )?,
    }
    for c in &report.curves {
        let range = |r: &Option<[f64; 2]>| match r {
            Some([lo, hi]) => format!("{}..{}", file::write::number(*lo), file::write::number(*hi)),
            None => "-".into(),
        };
        writeln!(
            out,
            "  {:<32} {:>5} keys  {:<8} {:<3} {}  t {}  v {} {}  {}{}",
            c.place.channel,
            c.keys,
            c.output,
            Some(c.units.output.as_str())
                .filter(|u| *u != "unitless")
                .unwrap_or(""),
            if c.weighted { "weighted" } else { "" },
            range(&c.time_range),
            range(&c.value_range),
            format_args!("{}/{}", c.pre_infinity, c.post_infinity),
            c.tangent_types.join(","),
            if c.approximate_tangents {
                " (approximate tangents)"
            } else {
                ""
            },
        )?;
    }
    if let Some(s) = &report.atom {
        for v in &s.values {
            let layer = v
                .layer
                .as_deref()
                .map(|l| format!(" (layer {l})"))
                .unwrap_or_default();
            let what = match &v.values {
                AtomValues::Static(words) => format!("static {}", words.join(" ")),
                AtomValues::Cached(n) => format!("baked, {n} frames"),
            };
            writeln!(out, "  {:<32} {what}{layer}", v.channel)?;
        }
        return Ok(());
    }
    for p in &report.placeholders {
        writeln!(
            out,
            "  {:<32} placeholder (row {}, child {})",
            p.node.as_deref().unwrap_or(""),
            p.row,
            p.child
        )?;
    }
    Ok(())
}

fn eval(ctx: &Ctx, a: EvalArgs) -> CmdResult {
    let (file, names) = load_named(ctx, &a.file, a.read, &a.curves)?;
    let selected = select(&file, &names, usize::MAX)?;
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
    if a.report.json {
        let report = EvalReport::of(
            &times,
            selected
                .iter()
                .zip(&columns)
                .map(|((name, _, units), values)| (name.as_str(), units, values.as_slice())),
            a.internal,
        );
        return print_json(&report);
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
    mayaio::io::ensure_not_input(&a.input, &a.output)?;
    let (mut file, atom) = load_with_atom(ctx, &a.input, a.read, a.from)?;
    let to = a.to.unwrap_or_else(|| Format::of_output(&a.output));
    let bytes = match (to, atom) {
        // ATOM to ATOM keeps everything (statics, baked values, layers, embedded edits).
        (Format::Atom, Some((atom, _))) => {
            mayaio::anim::atom::to_bytes(&atom, &WriteOptions::default())?
        }
        (Format::Atom, None) => {
            let (atom, conv) = AtomFile::from_anim_file(&file);
            atom::report_conversion(&a.input, &conv);
            mayaio::anim::atom::to_bytes(&atom, &WriteOptions::default())?
        }
        (to, atom) => {
            if let Some((_, conv)) = &atom {
                atom::report_conversion(&a.input, conv);
            }
            match to {
                Format::Json => json::to_string(&file).into_bytes(),
                _ => {
                    if let Some(v) = a.anim_version {
                        file.header.anim_version = v;
                    }
                    file::to_bytes(&file, &WriteOptions::default())?
                }
            }
        }
    };
    write_output(ctx, &a.output, &bytes)
}

fn export(ctx: &Ctx, a: ExportArgs) -> CmdResult {
    mayaio::io::ensure_not_input(&a.scene, &a.output)?;
    let (kind, data) = common::read_input(ctx, &a.scene)?;
    if kind != FileKind::MayaAscii {
        return Err(Failure::Usage(format!(
            "{}: not a Maya ASCII scene (detected: {}); to change an animation file's \
             format use `mayaio anim convert {} {}`",
            a.scene,
            kind.name(),
            a.scene,
            a.output
        )));
    }
    let scene = scene_of(&a.scene, data)?;
    let options = ExportOptions {
        nodes: a.nodes.clone(),
        hierarchy: a.hierarchy,
        include_unconnected: a.unconnected || a.nodes.is_empty(),
    };
    let mut file =
        anim_scene::to_anim_file(&scene, &options).map_err(|e| e.with_source(&a.scene))?;
    // Curves that drive nothing are listed, not dropped silently (unless asked for).
    let mut skipped = Vec::new();
    if !a.unconnected {
        file.entries.retain(|e| {
            let unconnected = e.curve.is_some() && e.attribute.is_none() && e.leaf.is_none();
            if unconnected {
                skipped.push(e.channel());
            }
            !unconnected
        });
    }
    const UNCONNECTED: &str = "drives no attribute (unconnected); --unconnected exports it";
    for curve in &skipped {
        eprintln!("mayaio: {}: skipped {curve}: {UNCONNECTED}", a.scene);
    }
    if let Some(v) = a.anim_version {
        file.header.anim_version = v;
    }
    if file.curves().next().is_none() {
        eprintln!("mayaio: {}: no animation curves to export", a.scene);
    }
    let bytes = match Format::of_output(&a.output) {
        Format::Json => json::to_string(&file).into_bytes(),
        Format::Atom => {
            let (mut atom, conv) =
                AtomFile::from_anim_file_with(&file, &|n| atom::node_kind(&scene, n));
            atom::report_conversion(&a.scene, &conv);
            atom.header.scene_file = scene.path().map(|p| p.display().to_string());
            mayaio::anim::atom::to_bytes(&atom, &WriteOptions::default())?
        }
        Format::Anim => file::to_bytes(&file, &WriteOptions::default())?,
    };
    write_output(ctx, &a.output, &bytes)?;
    if a.report.json {
        return print_json(&ExportReport::of(
            &a.scene,
            &a.output,
            &file,
            &skipped,
            UNCONNECTED,
        ));
    }
    Ok(())
}

fn import(ctx: &Ctx, a: ImportArgs) -> CmdResult {
    mayaio::io::ensure_in_place(&a.scene, &a.output, a.in_place)?;
    let data = ctx.opener.read(&a.scene)?;
    let mut scene = scene_of(&a.scene, data)?;
    let (file, atom) = load_with_atom(ctx, &a.curves, a.read, None)?;
    if let Some((_, conv)) = &atom {
        atom::report_conversion(&a.curves, conv);
    }
    let options = ImportOptions {
        mode: match a.mode {
            PasteArg::Replace => PasteMode::Replace,
            PasteArg::Merge => PasteMode::Merge,
            PasteArg::Insert => PasteMode::Insert,
        },
        time_offset: a.time_offset * scene.units().time.seconds(),
        nodes: a.nodes.clone(),
        by_order: a.by_order,
        skip_missing: a.skip_missing,
    };
    let report = anim_scene::import(&mut scene, &file, &options)?;
    for (channel, why) in &report.skipped {
        eprintln!("mayaio: {}: skipped {channel}: {why}", a.curves);
    }
    if report.created.is_empty() {
        // Nothing pasted (every curve skipped, or none in the file): nothing is written,
        // and it is a finding, not success.
        eprintln!(
            "mayaio: {}: nothing pasted into {} ({} curves skipped); {} not written",
            a.curves,
            a.scene,
            report.skipped.len(),
            a.output
        );
        return Err(Failure::Reported);
    }
    write_output(ctx, &a.output, &scene.to_bytes())?;
    if a.report.json {
        return print_json(&ImportSummary::of(
            &a.scene,
            &a.output,
            options.mode,
            &report,
        ));
    }
    Ok(())
}
