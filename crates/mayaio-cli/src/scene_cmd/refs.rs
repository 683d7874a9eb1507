//! `mayaio refs FILE`: the file references (`file -r`) with namespace, reference node,
//! type, deferred state and where each file was found; with `--recursive` the referenced
//! .ma files are read too (never run) and their references listed under them. Missing
//! files, cycles and unreadable files are problems: exit 1.

use std::io::Write;

use clap::Args;
use mayaio::ascii::scene::{
    LoadOptions, Reference, ReferenceMode, ReferenceStatus, RootMapping, Scene,
};
use serde::Serialize;

use crate::common::{print_json, CmdResult, Ctx, Failure};

#[derive(Args, Debug)]
pub struct RefsArgs {
    pub file: String,
    /// Read the referenced .ma files (those Maya loads on open) and list their references
    /// too. Directories of the global `--search-path` are searched after the scene's own.
    #[arg(long, short = 'r')]
    pub recursive: bool,
    /// With `--recursive`: read deferred references as well.
    #[arg(long)]
    pub all: bool,
    /// Rewrite the start of reference paths, `FROM=TO`; repeatable.
    #[arg(long = "map-root", value_name = "FROM=TO")]
    pub map_root: Vec<String>,
    /// A value for `$VAR` / `%VAR%` in reference paths, `NAME=VALUE` (looked up before the
    /// environment); repeatable.
    #[arg(long = "var", value_name = "NAME=VALUE")]
    pub vars: Vec<String>,
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct RefJson {
    path: String,
    namespace: Option<String>,
    reference_node: Option<String>,
    file_type: Option<String>,
    deferred: bool,
    /// Where the file was found, None when it was not.
    resolved: Option<String>,
    resolved_by: Option<&'static str>,
    tried: Vec<String>,
    #[serde(flatten)]
    status: ReferenceStatus,
    /// Line of the `file -r` statement.
    line: Option<u32>,
    /// The nested references Maya recorded in this file's `file -rdi` preload records.
    preload: Vec<PreloadJson>,
    /// The references of the referenced file, when it was read.
    references: Vec<RefJson>,
}

#[derive(Serialize)]
struct PreloadJson {
    depth: u32,
    namespace: Option<String>,
    reference_node: Option<String>,
    path: String,
    deferred: bool,
}

/// Does a reference (or one nested below it) have a problem worth exit status 1?
fn is_problem(r: &RefJson) -> bool {
    matches!(
        r.status,
        ReferenceStatus::Missing
            | ReferenceStatus::Cycle
            | ReferenceStatus::TooDeep
            | ReferenceStatus::Failed(_)
    ) || r.resolved.is_none()
        || r.references.iter().any(is_problem)
}

fn describe(scene: &Scene) -> Vec<RefJson> {
    scene
        .references()
        .iter()
        .enumerate()
        .map(|(i, r)| ref_json(scene, i, r))
        .collect()
}

fn ref_json(scene: &Scene, index: usize, r: &Reference) -> RefJson {
    RefJson {
        path: r.path.clone(),
        namespace: r.namespace.clone(),
        reference_node: r.reference_node.clone(),
        file_type: r.file_type.clone(),
        deferred: r.deferred,
        resolved: r.resolved.as_ref().map(|p| p.display().to_string()),
        resolved_by: r.resolved_by,
        tried: r.tried.clone(),
        status: r.status.clone(),
        line: scene.document().get(r.statement).and_then(|s| s.line()),
        preload: r
            .nested
            .iter()
            .map(|p| PreloadJson {
                depth: p.depth,
                namespace: p.namespace.clone(),
                reference_node: p.reference_node.clone(),
                path: p.path.clone(),
                deferred: p.deferred,
            })
            .collect(),
        references: scene
            .reference_scene(index)
            .map(describe)
            .unwrap_or_default(),
    }
}

fn status_text(r: &RefJson) -> String {
    match &r.status {
        ReferenceStatus::NotLoaded if r.resolved.is_some() => "found".to_string(),
        ReferenceStatus::NotLoaded => "MISSING".to_string(),
        ReferenceStatus::Deferred if r.resolved.is_some() => "deferred, found".to_string(),
        ReferenceStatus::Deferred => "deferred, MISSING".to_string(),
        ReferenceStatus::Loaded => "loaded".to_string(),
        ReferenceStatus::Missing => "MISSING".to_string(),
        ReferenceStatus::Cycle => "CYCLE".to_string(),
        ReferenceStatus::Binary => "Maya binary, not read".to_string(),
        ReferenceStatus::Unsupported(t) => format!("{t} file, not read"),
        ReferenceStatus::TooDeep => "TOO DEEP".to_string(),
        ReferenceStatus::Failed(e) => format!("UNREADABLE: {e}"),
    }
}

fn print_text(out: &mut dyn Write, refs: &[RefJson], depth: usize) -> std::io::Result<()> {
    for r in refs {
        let indent = "  ".repeat(depth);
        writeln!(
            out,
            "{indent}{}\t{}\t[{}]",
            r.namespace.as_deref().unwrap_or("-"),
            r.path,
            status_text(r)
        )?;
        match &r.resolved {
            Some(p) if *p != r.path => writeln!(out, "{indent}  -> {p}")?,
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
            "missing-reference" | "reference-cycle" | "reference-depth" | "unreadable-reference"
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
    options.search.dirs = ctx.opener.get_search_path().dirs().to_vec();
    for rule in &args.map_root {
        let m = RootMapping::parse(rule)
            .ok_or_else(|| Failure::Usage(format!("--map-root wants FROM=TO, not '{rule}'")))?;
        options.search.mappings.push(m);
    }
    for v in &args.vars {
        let (name, value) = v
            .split_once('=')
            .filter(|(n, _)| !n.is_empty())
            .ok_or_else(|| Failure::Usage(format!("--var wants NAME=VALUE, not '{v}'")))?;
        options
            .search
            .vars
            .push((name.to_string(), value.to_string()));
    }
    let scene = match Scene::read_with(&ctx.opener, &args.file, &options) {
        Ok(s) => s,
        Err(e) => {
            // The same "wrong kind of file" answer as the other scene commands.
            return super::load(ctx, &args.file, &super::LoadArgs::default())
                .map(|_| ())
                .and(Err(e.into()));
        }
    };
    let refs = describe(&scene);
    let problem = refs.iter().any(is_problem);
    if args.json {
        print_json(&refs)?;
    } else {
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        print_text(&mut out, &refs, 0)?;
        out.flush()?;
        print_problems(&scene);
    }
    if problem {
        return Err(Failure::Reported);
    }
    Ok(())
}
