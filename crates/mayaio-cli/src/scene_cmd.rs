//! Scene commands for Maya ASCII files: `mayaio info`, `ls`, `tree`, `get`, `set`,
//! `connections`, `refs` and `to-json`. They read the scene model (nodes, DAG,
//! connections, references); values are decoded only for the attributes asked about.
//! Nothing a scene holds (script nodes, expressions, MEL outside the grammar) is ever run.
//!
//! Modules: `info` (summary, and dispatch to the image / anim / iff summaries), `listing`
//! (ls, tree), `get` (typed values out), `set` (typed values in), `conn` (connections),
//! `refs` (references), `json` (the whole scene as JSON, streamed node by node).

mod conn;
mod get;
mod info;
mod json;
mod listing;
mod paths;
mod refs;
mod set;

use clap::{Args, ValueEnum};
use mayaio::detect::{self, FileKind};
use mayaio::scene::{LoadOptions, ReferenceMode, ReferenceSearch, RootMapping, Scene};

use crate::common::{Ctx, Failure};

pub use conn::ConnectionsArgs;
pub use get::GetArgs;
pub use info::InfoArgs;
pub use json::ToJsonArgs;
pub use listing::{LsArgs, TreeArgs};
pub use refs::RefsArgs;
pub use set::SetArgs;

/// Which references to read (`--references`).
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RefChoice {
    /// List references, read none (referenced nodes are known by name only).
    #[default]
    None,
    /// Read the references Maya loads on open (not deferred ones), recursively.
    Loaded,
    /// Read every reference, deferred ones too.
    All,
}

/// How paths written in scenes (references) are resolved: shared by the scene commands.
#[derive(Args, Debug, Clone, Default)]
pub struct PathArgs {
    /// Rewrite the start of reference paths, `FROM=TO` (`C:/proj=/mnt/proj`); repeatable.
    #[arg(long = "map-root", value_name = "FROM=TO")]
    pub map_root: Vec<String>,
    /// A value for `$VAR` / `%VAR%` in reference paths, `NAME=VALUE` (looked up before the
    /// environment); repeatable.
    #[arg(long = "var", value_name = "NAME=VALUE")]
    pub vars: Vec<String>,
    /// Do not expand variables from the environment in reference paths (only `--var`
    /// ones): no environment value can show up in the output.
    #[arg(long)]
    pub no_env: bool,
    /// Read only this variable from the environment for reference paths; repeatable.
    #[arg(long = "allow-env", value_name = "NAME")]
    pub allow_env: Vec<String>,
    /// Resolve references only to files inside DIR (after `..` and links); others are
    /// refused and reported, never opened or probed; repeatable.
    #[arg(long, value_name = "DIR")]
    pub confine: Vec<std::path::PathBuf>,
    /// For files from strangers: `--no-env`, and references confined to the scene's
    /// folder, the search paths and any `--confine` folders.
    #[arg(long)]
    pub untrusted: bool,
}

impl PathArgs {
    /// The resolver's rules (the global `--search-path` directories included).
    pub(crate) fn search(&self, ctx: &Ctx) -> Result<ReferenceSearch, Failure> {
        let mut search = ReferenceSearch {
            dirs: ctx.opener.get_search_path().dirs().to_vec(),
            no_environment: self.no_env,
            allowed_variables: self.allow_env.clone(),
            confine: self.confine.clone(),
            ..ReferenceSearch::default()
        };
        for rule in &self.map_root {
            let mapping = RootMapping::parse(rule)
                .ok_or_else(|| Failure::Usage(format!("--map-root wants FROM=TO, not '{rule}'")))?;
            search.mappings.push(mapping);
        }
        for v in &self.vars {
            let (name, value) = v
                .split_once('=')
                .filter(|(n, _)| !n.is_empty())
                .ok_or_else(|| Failure::Usage(format!("--var wants NAME=VALUE, not '{v}'")))?;
            search.vars.push((name.to_string(), value.to_string()));
        }
        Ok(if self.untrusted {
            search.untrusted()
        } else {
            search
        })
    }
}

/// `--internal`: values in internal units, shared by `get` (what it prints) and `set` (what
/// it is given).
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct UnitsArg {
    /// Values in internal units (centimetres, radians, seconds) instead of the file's
    /// `currentUnit` (`set` converts them to it).
    #[arg(long)]
    pub internal: bool,
}

/// How a scene is loaded: shared by the scene commands.
#[derive(Args, Debug, Clone, Default)]
pub struct LoadArgs {
    /// Read referenced .ma and .mb files so that their nodes are addressable through their
    /// namespace (directories of the global `--search-path` are searched too).
    #[arg(long, value_enum, default_value_t = RefChoice::None, value_name = "WHICH")]
    pub references: RefChoice,
    #[command(flatten)]
    pub paths: PathArgs,
    /// Accept a broken end of file (unterminated string or comment, missing `;`).
    #[arg(long)]
    pub lenient: bool,
}

impl LoadArgs {
    pub(crate) fn options(&self, ctx: &Ctx) -> Result<LoadOptions, Failure> {
        let mut options = LoadOptions {
            references: match self.references {
                RefChoice::None => ReferenceMode::None,
                RefChoice::Loaded => ReferenceMode::Loaded,
                RefChoice::All => ReferenceMode::All,
            },
            search: self.paths.search(ctx)?,
            ..LoadOptions::default()
        };
        options.read.lenient = self.lenient;
        Ok(options)
    }
}

/// Reads a scene (Maya ASCII, or a .mb through its .ma form); other kinds of file are a
/// usage error (exit 2) that says what the file is.
pub(crate) fn load(ctx: &Ctx, file: &str, load: &LoadArgs) -> Result<Scene, Failure> {
    load_sniffed(ctx, detect::sniff(&ctx.opener, file)?, load)
}

/// [`load`] of an input whose first bytes were already read (standard input is not read
/// twice).
pub(crate) fn load_sniffed(
    ctx: &Ctx,
    input: detect::Sniffed,
    load: &LoadArgs,
) -> Result<Scene, Failure> {
    let file = input.name().to_string();
    match input.kind {
        FileKind::MayaAscii | FileKind::MayaBinary | FileKind::Unknown => {}
        _ => {
            return Err(Failure::Usage(format!(
                "{file}: not a Maya ASCII scene nor a .mb (detected: {})",
                input.describe()
            )))
        }
    }
    let options = load.options(ctx)?;
    let opener = input.into_opener(&ctx.opener)?;
    Ok(Scene::read_with(&opener, &file, &options)?)
}

/// `NODE.ATTR` -> (`NODE`, `ATTR`); the attribute may have elements and children
/// (`pCubeShape1.uvst[0].uvsp`). Node names never hold a dot.
pub(crate) fn split_plug(plug: &str) -> Result<(&str, &str), Failure> {
    match plug.split_once('.') {
        Some((node, attr)) if !node.is_empty() && !attr.is_empty() => Ok((node, attr)),
        _ => Err(Failure::Usage(format!(
            "'{plug}' is not NODE.ATTR (for example pCube1.translate)"
        ))),
    }
}

/// Node type test for `--type`: the type itself or, by the schema, a type derived from it
/// (`--type transform` lists joints too, as Maya's `ls -type` does).
pub(crate) fn type_matches(actual: Option<&str>, wanted: &str, exact: bool) -> bool {
    let Some(actual) = actual else { return false };
    if actual == wanted {
        return true;
    }
    !exact && mayaio::scene::schema::Schema::builtin().is_a(actual, wanted)
}

pub use conn::connections;
pub use get::get;
pub use info::info;
pub use json::to_json;
pub use listing::{ls, tree};
pub use refs::refs;
pub use set::set;

/// Where a command's output goes: atomically replaced files and stdout through the
/// opener, but devices and FIFOs (`/dev/null`, a named pipe) written in place, since
/// renaming a temporary file over them would replace the device itself.
pub(crate) enum Sink {
    Atomic(mayaio::io::Output),
    Direct(std::fs::File),
}

impl Sink {
    pub(crate) fn create(ctx: &Ctx, name: &str) -> Result<Sink, Failure> {
        let special =
            name != "-" && std::fs::metadata(name).is_ok_and(|m| !m.is_file() && !m.is_dir());
        if special {
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(name)
                .map_err(|e| mayaio::Error::io(name, e))?;
            return Ok(Sink::Direct(file));
        }
        Ok(Sink::Atomic(ctx.opener.create(name)?))
    }

    pub(crate) fn commit(self) -> Result<(), Failure> {
        match self {
            Sink::Atomic(out) => Ok(out.commit()?),
            Sink::Direct(mut file) => {
                std::io::Write::flush(&mut file)?;
                Ok(())
            }
        }
    }
}

impl std::io::Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::Atomic(out) => out.write(buf),
            Sink::Direct(file) => file.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::Atomic(out) => out.flush(),
            Sink::Direct(file) => file.flush(),
        }
    }
}
