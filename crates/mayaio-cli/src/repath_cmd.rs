//! `mayaio repath`: path values rewritten by mapping rules (the library's `jobs::repath`).

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use mayaio::jobs::deps::Registry;
use mayaio::jobs::repath::{self, RepathReport};
use mayaio::scene::resolve::PathRules;

use crate::common::{self, CmdResult, Ctx, Failure};

#[derive(Args, Debug)]
pub struct RepathArgs {
    /// Scenes: .ma, .ma.gz, .mb.
    #[arg(required = true)]
    pub files: Vec<String>,
    /// A prefix rule SRC=DST (`C:\proj=/mnt/proj`; Windows sources match either separator
    /// and any case); repeatable.
    #[arg(long = "map", value_name = "SRC=DST")]
    pub map: Vec<String>,
    /// Rules from a JSON file: OpenJD / Deadline Cloud path-mapping rules
    /// (`sourcePathFormat`, `sourcePath`, `destinationPath`) or `{regex, replacement}`
    /// rules; repeatable.
    #[arg(long, value_name = "rules.json")]
    pub rules: Vec<PathBuf>,
    /// `-o` takes one input only; `--in-place` replaces each input.
    #[command(flatten)]
    pub write: crate::common::WriteArgs,
    /// Append each change as a JSON line (file, node, attribute, before, after, sha256 of
    /// the file before and after).
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
    /// More path attributes (the format of path_attributes.toml); repeatable.
    #[arg(long, value_name = "FILE")]
    pub registry: Vec<PathBuf>,
}

pub fn repath(ctx: &Ctx, args: RepathArgs) -> CmdResult {
    let mut rules = PathRules::default();
    for m in &args.map {
        rules.add_map(m)?;
    }
    for r in &args.rules {
        let text = std::fs::read_to_string(r)
            .map_err(|e| mayaio::Error::io(r.display().to_string(), e))?;
        rules.add_json(&text, &r.display().to_string())?;
    }
    if rules.is_empty() {
        return Err(Failure::Usage(
            "repath needs rules: --map SRC=DST or --rules rules.json".into(),
        ));
    }
    if args.write.output.is_some() && args.files.len() != 1 {
        return Err(Failure::Usage(
            "-o takes one input; use --in-place for several".into(),
        ));
    }
    let mut registry = Registry::builtin();
    for r in &args.registry {
        registry.add_file(r)?;
    }
    // The hashes cost a good part of a large scene's time; only the JSON and the log show
    // them.
    let hashes = args.report.json || args.log.is_some();
    let mut reports: Vec<RepathReport> = Vec::new();
    let mut log_lines = Vec::new();
    for f in &args.files {
        if let Some(o) = &args.write.output {
            mayaio::io::ensure_in_place(f, o, false)?;
        }
        let data = ctx.opener.read(f)?;
        let target = if args.write.in_place {
            Some(f.clone())
        } else {
            args.write.output.clone()
        };
        let output = target.as_deref().map(|t| ctx.opener.create(t));
        let report = match output {
            // Written while it is scanned; `--in-place` only when something changes.
            Some(Ok(out)) => {
                repath::repath_into(data, f, &rules, &registry, hashes, out, args.write.in_place)?
            }
            // A file `--in-place` may not replace is refused only when it would change.
            Some(Err(e)) if !args.write.in_place => return Err(e.into()),
            refused => {
                let (scene, mut report) = repath::repath_scene(data, f, &rules, &registry, hashes)?;
                if let Some(Err(e)) = refused {
                    if !report.changes.is_empty() {
                        return Err(e.into());
                    }
                }
                scene
                    .finish(None, &mut report)
                    .map_err(|e| mayaio::Error::io(f.as_str(), e))?;
                report
            }
        };
        let shown = target.clone().unwrap_or_default();
        for l in report.log_lines(&shown) {
            log_lines.push(
                serde_json::to_string(&l).map_err(|e| {
                    Failure::Error(mayaio::Error::io("log", std::io::Error::other(e)))
                })?,
            );
        }
        reports.push(report);
    }
    if let Some(log) = &args.log {
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(log)
            .map_err(|e| mayaio::Error::io(log.display().to_string(), e))?;
        for l in &log_lines {
            writeln!(file, "{l}").map_err(|e| mayaio::Error::io(log.display().to_string(), e))?;
        }
    }
    let to_stdout = args.write.output.as_deref() == Some("-");
    if args.report.json && !to_stdout {
        common::print_json(&reports)?;
    } else if !to_stdout {
        print_text(&reports, args.write.output.is_some() || args.write.in_place)?;
    }
    Ok(())
}

fn print_text(reports: &[RepathReport], written: bool) -> CmdResult {
    let mut out = std::io::stdout().lock();
    for r in reports {
        let verb = if written { "changed" } else { "would change" };
        writeln!(
            out,
            "{}: {verb} {} path(s), {} left as they were, {} for review",
            r.file,
            r.changes.len(),
            r.unchanged,
            r.review.len()
        )?;
        for c in &r.changes {
            let at = if c.place.plug.is_empty() {
                format!("{} ({})", c.place.node, c.place.attr)
            } else {
                format!("{}.{}", c.place.node, c.place.attr)
            };
            writeln!(out, "  {at}: {} -> {}", c.before, c.after)?;
        }
        for v in &r.review {
            let would = v
                .would_be
                .as_deref()
                .map(|w| format!(" (a rule would make it {w})"))
                .unwrap_or_default();
            writeln!(
                out,
                "  review, not changed: {}{} = {}{would}",
                v.node, v.plug, v.value
            )?;
        }
        for w in &r.warnings {
            writeln!(out, "  warning: {w}")?;
        }
    }
    Ok(())
}
