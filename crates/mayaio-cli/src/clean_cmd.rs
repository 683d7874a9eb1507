//! `mayaio clean`: removes what `mayaio audit` found (a thin face over
//! `mayaio::audit::clean`). Report only by default.

use std::io::Write;
use std::path::PathBuf;

use mayaio::audit::clean::{self, CleanOptions};

use crate::common::{CmdResult, Ctx, Failure};

#[derive(Debug, clap::Args)]
pub struct CleanArgs {
    /// The scene to clean (.ma, .mb).
    pub input: String,
    /// `--in-place` keeps a backup first (see `--backup-dir`).
    #[command(flatten)]
    pub write: crate::common::WriteArgs,
    /// Where the backup of an in-place clean goes (default: `_virus/` beside the file).
    #[arg(long = "backup-dir", value_name = "DIR")]
    pub backup_dir: Option<PathBuf>,
    /// Neutralise script nodes (scriptType 0, empty before/after) instead of deleting them.
    #[arg(long)]
    pub neutralize: bool,
    /// Clean only if the file's SHA-256 is in this earlier `mayaio audit --json` report.
    #[arg(long, value_name = "REPORT.json")]
    pub approve: Option<PathBuf>,
    /// Append a JSON line per change (path, sha256 before and after, what was removed).
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
    /// A studio rule file (same format as the built-in pack); repeatable.
    #[arg(long = "rules", value_name = "FILE")]
    pub rules: Vec<PathBuf>,
}

pub fn clean(ctx: &Ctx, args: CleanArgs) -> CmdResult {
    // The write convention's checks (-o naming the input), before anything is read.
    args.write.target(&args.input, args.report.json)?;
    let mut options = crate::audit_cmd::options(ctx, &args.rules, true, &[])?;
    // A referenced file is never rewritten while cleaning its parent.
    options.follow_references = false;
    let approved = match &args.approve {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| mayaio::Error::io(p.display().to_string(), e))?;
            Some(clean::approved_hashes(&text)?)
        }
        None => None,
    };
    let copts = CleanOptions {
        in_place: args.write.in_place,
        output: args.write.output.clone().map(PathBuf::from),
        backup_dir: args.backup_dir.clone(),
        neutralize: args.neutralize,
        approved,
    };
    let report = clean::clean_file(&args.input, &options, &copts)?;
    if let (Some(log), Some(_)) = (&args.log, &report.written) {
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(log)
            .map_err(|e| mayaio::Error::io(log.display().to_string(), e))?;
        let line = serde_json::to_string(&report)
            .map_err(|e| Failure::Error(mayaio::Error::io("log", e.into())))?;
        writeln!(f, "{line}").map_err(|e| mayaio::Error::io(log.display().to_string(), e))?;
    }
    if args.report.json {
        crate::common::print_json(&report)?;
    } else {
        let mut out = std::io::stdout().lock();
        let what = if report.nodes.is_empty() && !report.excised.is_empty() {
            format!(
                "cut {} injected statement(s) out of {} ({} edits)",
                report.excised.len(),
                report.kept.join(", "),
                report.edits
            )
        } else if report.nodes.is_empty() {
            "nothing to remove".to_string()
        } else {
            format!(
                "{} {} ({} edits)",
                if report.mode == "neutralize" {
                    "neutralise"
                } else {
                    "delete"
                },
                report.nodes.join(", "),
                report.edits
            )
        };
        writeln!(
            out,
            "{}: {} -> {}: {what}",
            report.file,
            report.verdict_before.name(),
            report.verdict_after.name()
        )?;
        for n in &report.notes {
            writeln!(out, "  note: {n}")?;
        }
        match (&report.written, &report.backup) {
            (Some(w), Some(b)) => writeln!(out, "  written: {w} (backup: {b})")?,
            (Some(w), None) => writeln!(out, "  written: {w}")?,
            (None, _) if !report.nodes.is_empty() || !report.excised.is_empty() => {
                writeln!(out, "  report only: --in-place or -o OUT to write")?
            }
            _ => {}
        }
    }
    // Report only: the exit status says what the file is; written: what it is now.
    let verdict = if report.written.is_some() {
        report.verdict_after
    } else {
        report.verdict_before
    };
    match verdict.exit_code() {
        0 => Ok(()),
        c => Err(Failure::Exit(c)),
    }
}
