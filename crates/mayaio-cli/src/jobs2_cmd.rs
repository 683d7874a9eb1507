//! `mayaio diff`, `textconv`, `requires` and `downgrade`: thin faces over
//! [`mayaio::jobs`] (the library does the work; this parses arguments, prints, writes).

use std::io::Write;

use clap::Args;
use mayaio::jobs::{diff, downgrade, requires, textconv};
use mayaio::scene::Scene;

use crate::common::{print_json, CmdResult, Ctx, Failure};
use crate::scene_cmd::{LoadArgs, Sink};

/// `mayaio diff A B`: semantic diff (exit 0 same, 1 different, 2 trouble).
#[derive(Args, Debug)]
pub struct DiffArgs {
    /// The two scenes (.ma, .ma.gz, .mb). Seven arguments are read as git's external
    /// diff passes them (path old-file old-hex old-mode new-file new-hex new-mode), so
    /// `GIT_EXTERNAL_DIFF="mayaio diff"` works; `git difftool -x "mayaio diff"` passes two.
    #[arg(required = true, num_args = 2..=7, value_name = "FILE")]
    pub files: Vec<String>,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
    /// Numbers that differ by at most this are equal.
    #[arg(long, default_value_t = 0.0, value_name = "X")]
    pub tolerance: f64,
    /// Longest value shown in text output (0: whole values).
    #[arg(long, default_value_t = 200, value_name = "CHARS")]
    pub width: usize,
}

/// Prints a failure and turns it into exit 2 (diff's "trouble").
fn trouble(e: impl std::fmt::Display) -> Failure {
    eprintln!("mayaio: {e}");
    Failure::Exit(2)
}

pub fn diff(ctx: &Ctx, args: DiffArgs) -> CmdResult {
    let (a, b) = match args.files.as_slice() {
        [a, b] => (a.clone(), b.clone()),
        [_path, a, _, _, b, _, _] => (a.clone(), b.clone()),
        _ => {
            return Err(trouble(
                "diff takes two files (or the seven arguments of git's external diff)",
            ))
        }
    };
    if args.tolerance.is_nan() || args.tolerance < 0.0 {
        return Err(trouble("--tolerance must be a number >= 0"));
    }
    let options = diff::DiffOptions {
        tolerance: args.tolerance,
    };
    let report = diff::diff_files(&ctx.opener, &a, &b, &options).map_err(trouble)?;
    if args.report.json {
        print_json(&report)?;
    } else if !report.is_empty() {
        let mut out = std::io::stdout().lock();
        writeln!(out, "--- {a}\n+++ {b}")?;
        out.write_all(report.to_text(args.width).as_bytes())?;
        writeln!(out, "{} change(s)", report.change_count())?;
    }
    if report.is_empty() {
        Ok(())
    } else {
        Err(Failure::Exit(1))
    }
}

/// `mayaio textconv FILE`: the scene as stable lines for `git diff`.
#[derive(Args, Debug)]
pub struct TextconvArgs {
    pub file: String,
}

pub fn textconv(ctx: &Ctx, args: TextconvArgs) -> CmdResult {
    let text = textconv::textconv_file(&ctx.opener, &args.file)?;
    std::io::stdout().lock().write_all(text.as_bytes())?;
    Ok(())
}

/// Writes an edited scene in the form the library's [`Scene::write_to`] chooses for
/// `output` (a `.mb` scene's `.mb` bytes, or its `.ma` form under a `.ma` / `.ma.gz` name);
/// a refused form is a usage error before the output is created.
fn write_scene(ctx: &Ctx, scene: &Scene, output: &str) -> CmdResult {
    scene
        .check_output(output)
        .map_err(|e| Failure::Usage(e.to_string()))?;
    let mut out = Sink::create(ctx, output)?;
    scene.write_to(&mut out, output)?;
    out.commit()
}

/// `mayaio requires FILE`: plug-in requirements and what uses them; removal.
#[derive(Args, Debug)]
pub struct RequiresArgs {
    pub file: String,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
    /// Remove this plug-in's `requires` (refused while nodes use it, unless
    /// `--force-remove`); repeatable.
    #[arg(long, value_name = "PLUGIN")]
    pub remove: Vec<String>,
    /// With `--remove`: also delete the nodes that use the plug-in, with every statement
    /// that refers to them (the global `--force` is about read-only outputs).
    #[arg(long)]
    pub force_remove: bool,
    /// Remove dead plug-ins (mental ray, Turtle ...: data/dead_plugins.toml) with their
    /// nodes.
    #[arg(long)]
    pub remove_dead: bool,
    #[command(flatten)]
    pub write: crate::common::WriteArgs,
}

pub fn requires(ctx: &Ctx, args: RequiresArgs) -> CmdResult {
    let output = args.write.target(&args.file, args.report.json)?;
    let request = requires::RemoveRequest {
        plugins: args.remove.clone(),
        force: args.force_remove,
        dead: args.remove_dead,
    };
    let editing = request.edits();
    if output.is_some() && !editing {
        return Err(Failure::Usage(
            "-o/--in-place write an edited scene: give --remove PLUGIN or --remove-dead".into(),
        ));
    }
    if args.force_remove && args.remove.is_empty() {
        return Err(Failure::Usage(
            "--force-remove goes with --remove PLUGIN".into(),
        ));
    }
    let mut scene = crate::scene_cmd::load(ctx, &args.file, &LoadArgs::default())?;
    let run = requires::run(&mut scene, &args.file, &request, output.clone())
        .map_err(|e| Failure::Usage(e.to_string()))?;
    if let Some(o) = &output {
        write_scene(ctx, &scene, o)?;
    }
    if args.report.json {
        print_json(&run)?;
    } else if output.as_deref() != Some("-") {
        let mut out = std::io::stdout().lock();
        out.write_all(run.report.to_text().as_bytes())?;
        for r in &run.removed {
            writeln!(
                out,
                "{} {}: {} requires line(s), {} node(s) deleted{}, {} statement(s) deleted{}",
                if output.is_some() {
                    "removed"
                } else {
                    "would remove"
                },
                r.plugin,
                r.requires_removed,
                r.nodes_deleted.len(),
                if r.nodes_deleted.is_empty() {
                    String::new()
                } else {
                    format!(" ({})", r.nodes_deleted.join(", "))
                },
                r.statements_deleted,
                if output.is_none() {
                    " (report only: -o OUT or --in-place to write)"
                } else {
                    ""
                }
            )?;
        }
    }
    Ok(())
}

/// `mayaio downgrade FILE --to 2022`: a scene for an older Maya.
#[derive(Args, Debug)]
pub struct DowngradeArgs {
    pub file: String,
    /// The target Maya version (`2022`).
    #[arg(long, value_name = "VERSION")]
    pub to: String,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
    #[command(flatten)]
    pub write: crate::common::WriteArgs,
}

pub fn downgrade(ctx: &Ctx, args: DowngradeArgs) -> CmdResult {
    let output = args.write.target(&args.file, args.report.json)?;
    let mut scene = crate::scene_cmd::load(ctx, &args.file, &LoadArgs::default())?;
    let report = downgrade::downgrade(&mut scene, &args.to, &args.file)
        .map_err(|e| Failure::Usage(e.to_string()))?;
    if let Some(o) = &output {
        report
            .check_output(&args.file, o)
            .map_err(|e| Failure::Usage(e.to_string()))?;
        if !report.already {
            write_scene(ctx, &scene, o)?;
        }
    }
    if args.report.json {
        print_json(&report)?;
    } else if output.as_deref() != Some("-") {
        let mut out = std::io::stdout().lock();
        out.write_all(report.to_text().as_bytes())?;
        if output.is_none() && !report.already {
            writeln!(out, "report only: -o OUT or --in-place to write")?;
        }
    }
    // Constructs the target does not know stay in the file: a finding (exit 1).
    if report.incomplete {
        Err(Failure::Exit(1))
    } else {
        Ok(())
    }
}
