//! `mayaio image info|pixel|view` (the jobs of iffInfo, iffPixel and fcheck) and the
//! top-level `mayaio convert` (imgcvt, iffPpm).

use clap::{Args, Subcommand, ValueEnum};
use mayaio::report::image::{ImageError, ImageInfo, ImageInfoRecord, PixelReport};
use serde_json::Value;

use mayaio::image::{
    self, convert, Bits, Compression, ConvertOptions, DepthOutput, DepthStats, FileFormat,
    ImageFile,
};

use crate::common::{print_json, progress, write_output, CmdResult, Ctx, Failure};

#[derive(Subcommand, Debug)]
pub enum ImageCommand {
    /// Size, channels, bit depth, tiles, compression, metadata and Z range of Maya IFF
    /// images.
    Info {
        /// Image files (logical names).
        #[arg(required = true)]
        files: Vec<String>,
        #[command(flatten)]
        report: crate::common::JsonArg,
        /// Also decode the colour samples: per-channel minimum, maximum and mean, and
        /// whether the colour is consistent with premultiplied alpha.
        #[arg(long)]
        stats: bool,
    },
    /// The value of every channel at one pixel. X and Y count from the TOP-LEFT corner
    /// (y = 0 is the top row) even though the file stores rows bottom-up; the file row is
    /// printed too.
    Pixel {
        file: String,
        /// Column, from the left (0-based).
        x: u32,
        /// Row, from the TOP (0-based).
        y: u32,
        #[command(flatten)]
        report: crate::common::JsonArg,
    },
    /// Write a PNG preview (colour, alpha and Z as pictures side by side) and print its
    /// path.
    View {
        file: String,
        /// Where to write the preview (default: FILE's name with .preview.png, in the
        /// current directory).
        #[arg(short, long)]
        output: Option<String>,
        /// Distances shown white and dark gray in the Z picture, as NEAR:FAR (default:
        /// the nearest and farthest hit).
        #[arg(long, value_name = "NEAR:FAR")]
        depth_range: Option<String>,
    },
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum DepthChoice {
    /// Keep Z where the output can hold it (IFF, EXR channel "Z"); drop it elsewhere.
    Keep,
    /// Write the Z buffer as a normalised grayscale picture instead of the colour.
    Picture,
    /// Leave Z out.
    Drop,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
pub enum CompressionChoice {
    Rle,
    None,
}

/// Convert between Maya IFF and PNG, TIFF, OpenEXR, PPM/PGM and JPEG (formats by
/// content and by extension), a Maya binary scene to Maya ASCII (`scene.mb scene.ma`), or a
/// Maya ASCII scene to Maya binary (`scene.ma scene.mb`).
/// Z becomes an EXR float channel named Z; rows stay top-down.
#[derive(Args, Debug)]
pub struct ConvertArgs {
    /// Input picture (IFF, PNG, TIFF, EXR, PPM/PGM, JPEG).
    pub input: String,
    /// Output picture; its extension picks the format unless --format is given.
    pub output: String,
    /// Output format: iff, png, tiff, exr, ppm, pgm, jpeg.
    #[arg(long, value_name = "FORMAT")]
    pub format: Option<String>,
    /// Bits per sample of the output (default: the input's; 16 for float inputs).
    #[arg(long, value_parser = ["8", "16"])]
    pub bits: Option<String>,
    /// IFF output compression.
    #[arg(long, value_enum, default_value = "rle")]
    pub compression: CompressionChoice,
    /// What to do with the Z buffer.
    #[arg(long, value_enum, default_value = "keep")]
    pub depth: DepthChoice,
    /// Also write the Z buffer as a normalised grayscale picture to this file.
    #[arg(long, value_name = "FILE")]
    pub depth_to: Option<String>,
    /// Distances shown white and dark gray in Z pictures, as NEAR:FAR.
    #[arg(long, value_name = "NEAR:FAR")]
    pub depth_range: Option<String>,
    /// Multiply colour by alpha (for straight-alpha inputs going to IFF).
    #[arg(long, conflicts_with = "unpremultiply")]
    pub premultiply: bool,
    /// Divide colour by alpha (Maya renders are premultiplied; PNG expects straight).
    #[arg(long)]
    pub unpremultiply: bool,
    /// JPEG quality, 1-100.
    #[arg(long, default_value_t = 95, value_parser = clap::value_parser!(u8).range(1..=100))]
    pub quality: u8,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
}

/// Appends a formatted line to a String (writing to a String cannot fail).
macro_rules! wln {
    ($o:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($o, $($arg)*);
    }};
}

/// Prints text on stdout; a reader that went away (`| head`) ends output quietly.
fn emit(text: &str) -> CmdResult {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        r => Ok(r?),
    }
}

fn parse_range(text: &Option<String>) -> Result<Option<(f64, f64)>, Failure> {
    let Some(t) = text else { return Ok(None) };
    let parsed = t
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)));
    match parsed {
        Some((a, b)) if a.is_finite() && b.is_finite() && a >= 0.0 && b > a => Ok(Some((a, b))),
        _ => Err(Failure::Usage(format!(
            "--depth-range wants NEAR:FAR distances with 0 <= NEAR < FAR, not '{t}'"
        ))),
    }
}

pub fn run(ctx: &Ctx, cmd: ImageCommand) -> CmdResult {
    match cmd {
        ImageCommand::Info {
            files,
            report,
            stats,
        } => info(ctx, &files, report.json, stats),
        ImageCommand::Pixel { file, x, y, report } => pixel(ctx, &file, x, y, report.json),
        ImageCommand::View {
            file,
            output,
            depth_range,
        } => view(ctx, &file, output, parse_range(&depth_range)?),
    }
}

fn open(ctx: &Ctx, name: &str) -> mayaio::Result<ImageFile<mayaio::io::Data>> {
    image::open_with(&ctx.opener, name)
}

/// The report as a JSON value for the text form, through text so that f32 metadata
/// prints as written (0.1, not 0.10000000149).
fn info_value(report: &ImageInfo) -> Value {
    serde_json::to_string(report)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or(Value::Null)
}

fn info_text(name: &str, v: &Value, z: Option<DepthStats>) -> String {
    let mut o = String::new();
    let s = |k: &str| v[k].as_str().unwrap_or("").to_string();
    let channels: Vec<String> = v["channels"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|c| c.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let depth_only = channels.is_empty();
    let colour = if depth_only {
        "Z only (a depth or shadow map)".to_string()
    } else {
        format!("{} {}-bit", channels.join(""), v["bits"])
    };
    let t = &v["tiles"];
    wln!(
        o,
        "{name}: {}x{} {colour}{}, {}, {} tiles of up to {}x{} ({} RGBA, {} ZBUF; {} RLE, {} raw)",
        v["width"],
        v["height"],
        if v["depth"] == true && !depth_only {
            " + Z"
        } else {
            ""
        },
        if s("compression") == "rle" {
            "RLE"
        } else {
            "uncompressed"
        },
        t["declared"],
        t["tile_width"],
        t["tile_height"],
        t["colour"],
        t["depth"],
        t["rle"],
        t["raw"],
    );
    let h = &v["header"];
    wln!(
        o,
        "  header    TBHD {} bytes, flags 0x{:08x}, pixel aspect {}/{}, origin {}",
        h["size"],
        h["flags"].as_u64().unwrap_or(0),
        h["aspect_num"],
        h["aspect_den"],
        match h["origin"].as_array() {
            Some(o) if o.len() == 2 => format!("{},{}", o[0], o[1]),
            _ => "none (24-byte header)".to_string(),
        }
    );
    if t["standard_layout"] == false {
        wln!(
            o,
            "  layout    not the usual 64x64 grid from the bottom-left corner"
        );
    }
    let m = &v["metadata"];
    let line = |o: &mut String, label: &str, value: &Value| {
        if let Some(text) = value.as_str() {
            wln!(o, "  {label:<9} {text}");
        }
    };
    if let Some(ver) = v["file_version"].as_str() {
        wln!(o, "  FVER      {ver}");
    }
    line(&mut o, "AUTH", &m["author"]);
    match (m["date"].as_str(), v["date_iso"].as_str()) {
        (Some(d), Some(iso)) => wln!(o, "  DATE      {d} ({iso})"),
        (Some(d), None) => wln!(o, "  DATE      {d}"),
        _ => {}
    }
    line(&mut o, "HIST", &m["history"]);
    line(&mut o, "VERS", &m["maya_version"]);
    for (tag, key, what) in [
        ("CLPZ", "clip_planes", "near/far"),
        ("ESXY", "eye_ratios", "x/y"),
    ] {
        if let Some(vals) = m[key]["values"].as_array() {
            wln!(
                o,
                "  {tag}      {what} {} {} ({})",
                vals[0],
                vals[1],
                m[key]["byte_order"].as_str().unwrap_or("")
            );
        }
    }
    if let Some(fields) = m["fields"]["fields"].as_array() {
        for f in fields {
            // Each field by its layout: integers, floats, text (see image::fields).
            let value = &f["value"];
            let shown = match value["values"].as_array() {
                Some(v) => v.iter().map(Value::to_string).collect::<Vec<_>>().join(" "),
                None => value["values"].as_str().unwrap_or("").to_string(),
            };
            wln!(
                o,
                "  FLDS      {} {} {}",
                f["name"].as_str().unwrap_or("?"),
                value["type"].as_str().unwrap_or("?"),
                shown
            );
        }
    }
    if let Some(extra) = m["extra"].as_array() {
        for e in extra {
            wln!(
                o,
                "  chunk     {} ({} bytes, kept)",
                e["tag"].as_str().unwrap_or("?"),
                e["size"]
            );
        }
    }
    if let Some(z) = z {
        match (z.nearest, z.farthest) {
            (Some(n), Some(f)) => wln!(
                o,
                "  Z         {} .. {} stored; {} hits at distance {n:.4} .. {f:.4}, {} empty",
                z.min,
                z.max,
                z.hits,
                z.empty
            ),
            _ => wln!(o, "  Z         no hits ({} empty pixels)", z.empty),
        }
    }
    if let Some(stats) = v["stats"]["channels"].as_object() {
        for (c, st) in stats {
            wln!(
                o,
                "  {c:<9} min {} max {} mean {:.2}",
                st["min"],
                st["max"],
                st["mean"].as_f64().unwrap_or(0.0)
            );
        }
        if let Some(p) = v["stats"]["premultiplied_consistent"].as_bool() {
            wln!(
                o,
                "  alpha     {}",
                if p {
                    "colour never exceeds alpha (consistent with premultiplied)"
                } else {
                    "colour exceeds alpha somewhere (straight, not premultiplied)"
                }
            );
        }
    }
    for w in v["warnings"].as_array().into_iter().flatten() {
        wln!(
            o,
            "  warning   {} (byte {})",
            w["message"].as_str().unwrap_or(""),
            w["location"]["offset"]
        );
    }
    for n in v["notes"].as_array().into_iter().flatten() {
        wln!(
            o,
            "  note      {} (byte {})",
            n["message"].as_str().unwrap_or(""),
            n["location"]["offset"]
        );
    }
    wln!(
        o,
        "  rows      reported top-down (the file stores them bottom-up)"
    );
    o
}

fn info(ctx: &Ctx, files: &[String], as_json: bool, stats: bool) -> CmdResult {
    let bar = progress(files.len());
    let mut out = Vec::new();
    let mut failed = false;
    for name in files {
        bar.set_message(name.clone());
        let result = open(ctx, name).and_then(|f| ImageInfo::of(name, &f, stats));
        match result {
            Ok(report) => {
                if as_json {
                    out.push(ImageInfoRecord::Info(Box::new(report)));
                } else {
                    let text = info_text(name, &info_value(&report), report.z_range);
                    bar.suspend(|| emit(&text))?;
                }
            }
            Err(e) => {
                failed = true;
                if as_json {
                    out.push(ImageInfoRecord::Error(ImageError::of(name, &e)));
                } else {
                    bar.suspend(|| eprintln!("mayaio: {e}"));
                }
            }
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    if as_json {
        print_json(&out)?;
    }
    if failed {
        Err(Failure::Reported)
    } else {
        Ok(())
    }
}

fn pixel(ctx: &Ctx, name: &str, x: u32, y: u32, as_json: bool) -> CmdResult {
    let file = open(ctx, name)?;
    let (w, h) = (file.width(), file.height());
    if x >= w || y >= h {
        return Err(Failure::Usage(format!(
            "pixel ({x},{y}) is outside the {w}x{h} image: x is 0..{}, y is 0..{} counted from the top",
            w - 1,
            h - 1
        )));
    }
    let p = file.pixel(x, y)?;
    if as_json {
        return print_json(&PixelReport {
            pixel: p,
            file: name.to_string(),
            row_order: "top-down",
        });
    }
    let mut o = String::new();
    wln!(
        o,
        "{name} ({x},{y}) counted from the top-left; file row {}",
        p.file_row
    );
    for ((c, v), n) in p.channels.iter().zip(&p.values).zip(&p.normalised) {
        wln!(o, "  {c}  {v:>5}  {n:.5}");
    }
    if let Some(z) = p.depth {
        match p.distance {
            Some(d) => wln!(o, "  Z  {z}  distance {d:.6}"),
            None => wln!(o, "  Z  {z}  (nothing hit)"),
        }
    }
    emit(&o)
}

fn view(ctx: &Ctx, name: &str, output: Option<String>, range: Option<(f64, f64)>) -> CmdResult {
    let file = open(ctx, name)?;
    let img = file.read()?;
    let preview = convert::preview(&img, range)?;
    let out = output.unwrap_or_else(|| {
        let base = std::path::Path::new(name)
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_else(|| "image".to_string());
        format!("{base}.preview.png")
    });
    let png = convert::encode_other(&preview, FileFormat::Png, &ConvertOptions::default())?;
    write_output(ctx, &out, &png)?;
    emit(&format!("{out}\n"))
}

pub fn convert_cmd(ctx: &Ctx, args: ConvertArgs) -> CmdResult {
    mayaio::io::ensure_not_input(&args.input, &args.output)?;
    // Scenes: .mb -> .ma (dispatch by the output's kind).
    if crate::mb_cmd::wants_scene(&args.output, args.format.as_deref()) {
        return crate::mb_cmd::mb_to_ma(ctx, &args.input, &args.output, args.report.json);
    }
    // Scenes: .ma -> .mb.
    if crate::mb_cmd::wants_mb(&args.output, args.format.as_deref()) {
        return crate::mb_cmd::ma_to_mb(ctx, &args.input, &args.output, args.report.json);
    }
    let format = match &args.format {
        Some(f) => Some(FileFormat::parse(f).ok_or_else(|| {
            Failure::Usage(format!(
                "unknown format '{f}': use iff, png, tiff, exr, ppm, pgm or jpeg"
            ))
        })?),
        None => {
            if FileFormat::from_name(&args.output).is_none() {
                return Err(Failure::Usage(format!(
                    "cannot tell the output format from '{}': give an extension (.iff .png .tif .exr .ppm .pgm .jpg) or --format",
                    args.output
                )));
            }
            None
        }
    };
    let options = ConvertOptions {
        format,
        bits: args
            .bits
            .as_deref()
            .map(|b| if b == "8" { Bits::Eight } else { Bits::Sixteen }),
        depth: match args.depth {
            DepthChoice::Keep => DepthOutput::Keep,
            DepthChoice::Picture => DepthOutput::Picture,
            DepthChoice::Drop => DepthOutput::Drop,
        },
        depth_to: args.depth_to.clone(),
        depth_range: parse_range(&args.depth_range)?,
        compression: match args.compression {
            CompressionChoice::Rle => Compression::Rle,
            CompressionChoice::None => Compression::None,
        },
        premultiply: args.premultiply,
        unpremultiply: args.unpremultiply,
        jpeg_quality: args.quality,
        threads: None,
    };
    let report = convert::convert(&ctx.opener, &args.input, &args.output, &options)?;
    if args.report.json {
        return print_json(&report);
    }
    for w in &report.warnings {
        eprintln!("mayaio: warning: {w}");
    }
    if report.depth_dropped && report.depth_picture.is_none() {
        eprintln!(
            "mayaio: note: {} cannot hold the Z buffer; it was left out (use --depth picture, --depth-to FILE, or an .exr/.iff output)",
            report.output_format.name()
        );
    }
    Ok(())
}
