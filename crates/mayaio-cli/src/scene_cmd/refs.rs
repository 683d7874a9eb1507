//! `mayaio refs FILE`: the file references (`file -r`) with namespace, reference node,
//! type, deferred state and where each file was found; with `--recursive` the referenced
//! .ma files are read too (never run) and their references listed under them. Missing
//! files, cycles and unreadable files are problems: exit 1.

use mayaio::diagnostic::Code;
use std::io::Write;

use clap::Args;
use mayaio::scene::report::RefReport;
use mayaio::scene::{LoadOptions, ReferenceMode, ReferenceStatus, Scene};

use super::PathArgs;
use crate::common::{print_json, CmdResult, Ctx};

#[derive(Args, Debug)]
pub struct RefsArgs {
    pub file: String,
    /// Read the referenced .ma and .mb files (those Maya loads on open) and list their
    /// references too. Directories of the global `--search-path` are searched after the
    /// scene's own.
    #[arg(long, short = 'r')]
    pub recursive: bool,
    /// With `--recursive`: read deferred references as well.
    #[arg(long)]
    pub all: bool,
    #[command(flatten)]
    pub paths: PathArgs,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
}

fn status_text(r: &RefReport) -> String {
    match &r.status {
        ReferenceStatus::NotLoaded if r.reference.resolved.is_some() => "found".to_string(),
        ReferenceStatus::NotLoaded => "MISSING".to_string(),
        ReferenceStatus::Deferred if r.reference.resolved.is_some() => {
            "deferred, found".to_string()
        }
        ReferenceStatus::Deferred => "deferred, MISSING".to_string(),
        ReferenceStatus::Loaded => "loaded".to_string(),
        ReferenceStatus::Missing => "MISSING".to_string(),
        ReferenceStatus::Cycle => "CYCLE".to_string(),
        ReferenceStatus::Binary => "Maya binary, not read".to_string(),
        ReferenceStatus::Unsupported(t) => format!("{t} file, not read"),
        ReferenceStatus::TooDeep => "TOO DEEP".to_string(),
        ReferenceStatus::Failed(e) => format!("UNREADABLE: {e}"),
        ReferenceStatus::Refused(why) => format!("REFUSED: {why}"),
    }
}

fn print_text(out: &mut dyn Write, refs: &[RefReport], depth: usize) -> std::io::Result<()> {
    for r in refs {
        let indent = "  ".repeat(depth);
        writeln!(
            out,
            "{indent}{}\t{}\t[{}]",
            r.reference.namespace.as_deref().unwrap_or("-"),
            r.reference.path,
            status_text(r)
        )?;
        match &r.reference.resolved {
            Some(p) if *p != r.reference.path => writeln!(out, "{indent}  -> {p}")?,
            Some(_) => {}
            None => {
                for t in &r.tried {
                    writeln!(out, "{indent}  tried {t}")?;
                }
            }
        }
        print_text(out, &r.references, depth + 1)?;
    }
    Ok(())
}

/// The reference problems of a scene and of the scenes it loaded, located.
fn print_problems(scene: &Scene) {
    for p in scene.problems() {
        if matches!(
            p.code,
            Code::MissingReference
                | Code::ReferenceCycle
                | Code::ReferenceDepth
                | Code::UnreadableReference
                | Code::RefusedReference
        ) {
            eprintln!("{p}");
        }
    }
    for i in 0..scene.references().len() {
        if let Some(child) = scene.reference_scene(i) {
            print_problems(child);
        }
    }
}

pub fn refs(ctx: &Ctx, args: RefsArgs) -> CmdResult {
    let mut options = LoadOptions {
        references: match (args.recursive, args.all) {
            (false, _) => ReferenceMode::None,
            (true, false) => ReferenceMode::Loaded,
            (true, true) => ReferenceMode::All,
        },
        ..LoadOptions::default()
    };
    options.search = args.paths.search(ctx)?;
    let scene = match Scene::read_with(&ctx.opener, &args.file, &options) {
        Ok(s) => s,
        Err(e) => {
            // The same "wrong kind of file" answer as the other scene commands.
            return super::load(ctx, &args.file, &super::LoadArgs::default())
                .map(|_| ())
                .and(Err(e.into()));
        }
    };
    let refs = scene.refs_report();
    let problem = refs.iter().any(RefReport::is_problem);
    if args.report.json {
        print_json(&refs)?;
    } else {
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        print_text(&mut out, &refs, 0)?;
        out.flush()?;
        print_problems(&scene);
    }
    if problem {
        return Err(crate::common::Failure::Reported);
    }
    Ok(())
}
