//! `mayaio audit`: execution surfaces and worm families of scenes and scripts (a thin face
//! over `mayaio::audit`), and `mayaio clean`.

use std::io::Write;
use std::path::PathBuf;

use mayaio::audit::{self, FileReport, Level, Verdict};

use crate::common::{CmdResult, Ctx, Failure};

#[derive(Debug, clap::Args)]
pub struct AuditArgs {
    /// Scenes (.ma, .ma.gz, .mb), scripts (.mel, .py, userSetup) or folders (walked for
    /// scenes and MEL / userSetup scripts).
    pub inputs: Vec<String>,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
    /// A SARIF 2.1.0 log of every finding (notice and above).
    #[arg(long, conflicts_with = "json")]
    pub sarif: bool,
    /// A studio rule file (same format as the built-in pack); repeatable.
    #[arg(long = "rules", value_name = "FILE")]
    pub rules: Vec<PathBuf>,
    /// Also scan a Maya user folder (default: $MAYA_APP_DIR or ~/maya) for the families'
    /// persistence files.
    #[arg(long = "maya-env", value_name = "DIR", num_args = 0..=1, default_missing_value = "")]
    pub maya_env: Option<String>,
    /// With --maya-env: a Maya install folder too (resources/l10n/*/plug-ins/*.pres.mel,
    /// site-packages); repeatable.
    #[arg(long = "maya-install", value_name = "DIR")]
    pub maya_install: Vec<PathBuf>,
    /// List references without following them.
    #[arg(long = "no-references")]
    pub no_references: bool,
    /// Folders references may also resolve into (besides the referencing file's folder).
    #[arg(long = "reference-dir", value_name = "DIR")]
    pub reference_dirs: Vec<PathBuf>,
    #[command(flatten)]
    pub verbose: crate::common::VerboseArg,
}

pub(crate) fn options(
    ctx: &Ctx,
    rules: &[PathBuf],
    no_refs: bool,
    dirs: &[PathBuf],
) -> Result<audit::Options, Failure> {
    // The default options hold the built-in pack already: a second copy only with rules.
    let mut o = audit::Options {
        opener: ctx.opener.clone(),
        follow_references: !no_refs,
        ..audit::Options::default()
    };
    if !rules.is_empty() {
        o.rules = audit::RulePack::with_files(rules)?;
    }
    o.search.dirs.extend(dirs.iter().cloned());
    Ok(o)
}

/// The files of the inputs: files as given, folders walked.
fn files_of(inputs: &[String]) -> Result<(Vec<String>, Vec<String>), Failure> {
    let mut files = Vec::new();
    let mut problems = Vec::new();
    for i in inputs {
        if std::path::Path::new(i).is_dir() {
            let list = mayaio::batch::discover::discover(
                &[mayaio::batch::discover::Input::Path(i.clone())],
                &mayaio::batch::discover::Options {
                    globs: ["*.ma", "*.mb", "*.ma.gz", "*.mel", "userSetup.py"]
                        .map(String::from)
                        .to_vec(),
                    ..Default::default()
                },
            )?;
            files.extend(list.entries.into_iter().map(|e| e.path));
            problems.extend(
                list.problems
                    .into_iter()
                    .map(|p| format!("{}: {}", p.path, p.message)),
            );
        } else {
            files.push(i.clone());
        }
    }
    Ok((files, problems))
}

fn print_human(
    out: &mut impl Write,
    r: &FileReport,
    verbose: bool,
    indent: &str,
) -> std::io::Result<()> {
    let fam = if r.families.is_empty() {
        String::new()
    } else {
        format!(" ({})", r.families.join(", "))
    };
    writeln!(
        out,
        "{indent}{}: {}{fam}",
        r.file,
        r.verdict.name().to_uppercase()
    )?;
    let mut hidden = 0;
    for f in &r.findings {
        if f.level == Level::Info && !verbose {
            hidden += 1;
            continue;
        }
        let at = match (f.line, f.column) {
            (Some(l), Some(c)) => format!("{l}:{c}"),
            (Some(l), None) => format!("{l}"),
            _ => format!("@{}", f.offset),
        };
        let plug = match (&f.node, &f.attribute) {
            (Some(n), Some(a)) => format!(" {n}.{a}"),
            (Some(n), None) => format!(" {n}"),
            (None, Some(a)) => format!(" {a}"),
            _ => String::new(),
        };
        let level = format!("{:?}", f.level).to_lowercase();
        writeln!(
            out,
            "{indent}  {at}{plug} [{level}] {}: {}",
            f.rule, f.message
        )?;
        if !f.sinks.is_empty() {
            writeln!(out, "{indent}    sinks: {}", f.sinks.join(", "))?;
        }
        if !f.markers.is_empty() {
            writeln!(out, "{indent}    markers: {}", f.markers.join(", "))?;
        }
        if f.level >= Level::Suspicious {
            if let Some(e) = &f.evidence {
                writeln!(out, "{indent}    evidence: {e}")?;
            }
            if let Some(d) = &f.decoded {
                writeln!(out, "{indent}    decoded: {d}")?;
            }
        }
    }
    if hidden > 0 {
        writeln!(
            out,
            "{indent}  ({hidden} info findings not shown; -v shows them)"
        )?;
    }
    for p in &r.problems {
        writeln!(out, "{indent}  problem: {p}")?;
    }
    for reference in &r.references {
        match &reference.via {
            Some(child) => {
                writeln!(out, "{indent}  via reference {}:", reference.path)?;
                print_human(out, child, verbose, &format!("{indent}    "))?;
            }
            None => writeln!(
                out,
                "{indent}  reference {}: {}{}",
                reference.path,
                reference.status,
                reference
                    .message
                    .as_deref()
                    .map(|m| format!(" ({m})"))
                    .unwrap_or_default()
            )?,
        }
    }
    Ok(())
}

/// The exit code of a set of verdicts and troubles: 3 infected, 2 trouble, 1 suspicious.
pub(crate) fn exit_code(worst: Verdict, trouble: bool) -> i32 {
    match (worst, trouble) {
        (Verdict::Infected, _) => 3,
        (_, true) => 2,
        (v, false) => v.exit_code(),
    }
}

pub fn audit(ctx: &Ctx, args: AuditArgs) -> CmdResult {
    if args.inputs.is_empty() && args.maya_env.is_none() {
        return Err(Failure::Usage(
            "audit: give files or folders, or --maya-env".into(),
        ));
    }
    let options = options(ctx, &args.rules, args.no_references, &args.reference_dirs)?;
    let (files, mut troubles) = files_of(&args.inputs)?;
    let mut reports = Vec::new();
    for f in &files {
        match audit::audit_path(f, &options) {
            Ok(r) => reports.push(r),
            Err(e) => troubles.push(format!("{f}: {e}")),
        }
    }
    if let Some(env) = &args.maya_env {
        let mut dirs: Vec<PathBuf> = if env.is_empty() {
            audit::env::default_dir().into_iter().collect()
        } else {
            vec![PathBuf::from(env)]
        };
        dirs.extend(args.maya_install.iter().cloned());
        match audit::env::scan(&dirs, &options) {
            Ok(rs) => reports.extend(rs),
            Err(e) => troubles.push(format!("--maya-env: {e}")),
        }
    }
    let worst = reports
        .iter()
        .map(|r| r.verdict)
        .max()
        .unwrap_or(Verdict::Clean);
    let mut out = std::io::stdout().lock();
    if args.sarif {
        let log = audit::sarif::log(&reports);
        if !crate::batch::capture::store(&log) {
            serde_json::to_writer_pretty(&mut out, &log)
                .map_err(|e| Failure::Error(mayaio::Error::io("stdout", e.into())))?;
            writeln!(out)?;
        }
    } else if args.report.json {
        for r in &reports {
            if !crate::batch::capture::store(r) {
                serde_json::to_writer(&mut out, r)
                    .map_err(|e| Failure::Error(mayaio::Error::io("stdout", e.into())))?;
                writeln!(out)?;
            }
        }
    } else {
        for r in &reports {
            print_human(&mut out, r, args.verbose.verbose, "")?;
        }
    }
    for t in &troubles {
        eprintln!("mayaio: audit: {t}");
    }
    let code = exit_code(worst, !troubles.is_empty());
    if code == 0 {
        Ok(())
    } else if reports.is_empty() && troubles.len() == 1 && files.len() == 1 {
        // One unreadable input: the usual error path (message already printed).
        Err(Failure::Exit(2))
    } else {
        Err(Failure::Exit(code))
    }
}
