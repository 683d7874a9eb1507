//! The `mayaio` command. The binary and the Python console script both call [`run`].
//!
//! Exit codes: one table for every command, in [`exit`] (and the README's "Exit status").

mod anim_cmd;
mod ascii_cmd;
mod audit_cmd;
pub mod batch;
mod clean_cmd;
mod common;
mod deps_cmd;
pub mod exit;
mod iff_cmd;
mod image_cmd;
mod jobs2_cmd;
mod mb_cmd;
mod repath_cmd;
mod scene_cmd;
mod view_cmd;

use std::ffi::OsString;

use clap::{Parser, Subcommand};

pub use common::{Ctx, Failure};

/// Maya's file formats without Maya: inspect, check, convert and edit scenes, images,
/// animation and structured IFF files.
#[derive(Parser, Debug)]
#[command(name = "mayaio", version, about, long_about = None, propagate_version = true)]
#[command(after_help = exit::HELP)]
struct Cli {
    /// Allow `pipe:` names and external filters to run shell commands.
    #[arg(long, global = true)]
    allow_exec: bool,
    /// Allow `host:path` names to be read and written through ssh.
    #[arg(long, global = true)]
    allow_remote: bool,
    /// Directories searched for relative input names (like flib's FLsetpath); repeatable.
    #[arg(long = "search-path", global = true, value_name = "DIR")]
    search_path: Vec<String>,
    /// Most bytes a compressed input (.gz, .Z) may inflate to, or a stream of unknown size
    /// (pipe, device, stdin) may hold: `4GiB` (default), `500M`, `0` for no limit.
    #[arg(long, global = true, value_name = "SIZE", value_parser = parse_size)]
    max_inflate: Option<u64>,
    /// Most decompressed bytes per compressed byte, checked past the first 16 MiB
    /// (default 100; 0 for no limit).
    #[arg(long, global = true, value_name = "N")]
    max_inflate_ratio: Option<u64>,
    /// Replace read-only output files (their mode is kept); without it they are refused.
    #[arg(long, global = true)]
    force: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Generic IFF (flib) structured files: Maya images, .mb scenes, nCache.
    #[command(subcommand)]
    Iff(iff_cmd::IffCommand),
    /// Re-emit a Maya ASCII file (identical bytes when unchanged; streams any size).
    Cat(ascii_cmd::CatArgs),
    /// Check files for every problem, located (dispatches on the kind of each file).
    Check(ascii_cmd::CheckArgs),
    /// Statements per command, sizes, version and codeset of a Maya ASCII file.
    Stats(ascii_cmd::StatsArgs),
    /// Print the statements of Maya ASCII files that match filters.
    Grep(ascii_cmd::GrepArgs),
    /// Animation curves in .anim files: info, evaluate, plot, convert (JSON).
    #[command(subcommand)]
    Anim(anim_cmd::AnimCommand),
    /// .mov channel files: info, export curves frame by frame, import as keyed curves.
    #[command(subcommand)]
    Mov(anim_cmd::MovCommand),

    /// Maya IFF images: info, pixel values, previews (rows are always top-down).
    #[command(subcommand)]
    Image(image_cmd::ImageCommand),
    /// Convert pictures: Maya IFF <-> PNG, TIFF, EXR, PPM/PGM, JPEG.
    Convert(image_cmd::ConvertArgs),

    /// Summarise a file: a scene's version, units, requires, references, nodes by type,
    /// connections and script nodes (other kinds: their own summary).
    Info(scene_cmd::InfoArgs),
    /// List a scene's nodes by type and name.
    Ls(scene_cmd::LsArgs),
    /// Print a scene's DAG (instances under each of their parents).
    Tree(scene_cmd::TreeArgs),
    /// Print an attribute's decoded, typed value.
    Get(scene_cmd::GetArgs),
    /// Set an attribute's value (typed, Maya style); every other byte stays the same.
    Set(scene_cmd::SetArgs),
    /// Connections into and out of a node or plug, followed to a depth.
    Connections(scene_cmd::ConnectionsArgs),
    /// File references: where each file is, missing files and cycles (exit 1).
    Refs(scene_cmd::RefsArgs),
    /// The whole scene as JSON: nodes, decoded attribute values, connections.
    ToJson(scene_cmd::ToJsonArgs),

    /// fcheck in the browser: pictures, depth maps, sequences, scenes and curves.
    View(view_cmd::ViewArgs),

    /// Every external file scenes need: textures, caches, references, proxies ... with
    /// tokens expanded; text, JSON, Deadline Cloud asset_references.yaml (exit 1: missing).
    Deps(deps_cmd::DepsArgs),
    /// Rewrite the path values scenes hold by mapping rules (prefix, OpenJD, regex);
    /// report only by default, every other byte unchanged.
    Repath(repath_cmd::RepathArgs),

    /// One per-file command over thousands of files: parallel, supervised, sharded for
    /// farms (JSON-lines records, merge, resume, Open Job Description / Deadline / OpenCue).
    #[command(subcommand)]
    Batch(batch::BatchCommand),

    /// Semantic diff of two scenes: nodes (matched by UUID), values, connections,
    /// references, requires, fileInfo (exit 0 same, 1 different, 2 trouble).
    Diff(jobs2_cmd::DiffArgs),
    /// A scene as stable, readable lines for `git diff` (git's textconv).
    Textconv(jobs2_cmd::TextconvArgs),
    /// Plug-in requirements, the types they declare and the nodes that use them; remove
    /// unused, forced or dead ones.
    Requires(jobs2_cmd::RequiresArgs),
    /// Make a scene for an older Maya: header, requires maya, fileInfo, and constructs
    /// the target does not know (removed or reported, from a table with sources).
    Downgrade(jobs2_cmd::DowngradeArgs),
    /// Security audit of scenes and scripts: execution surfaces, dangerous sinks, known
    /// worm families (exit 0 clean/notice, 1 suspicious, 3 infected, 2 trouble).
    Audit(audit_cmd::AuditArgs),
    /// Remove what `audit` found: a family's nodes and everything referring to them (report
    /// only by default; --in-place or -o OUT to write).
    Clean(clean_cmd::CleanArgs),
}

fn parse_size(text: &str) -> Result<u64, String> {
    mayaio::io::Limits::parse_size(text)
        .ok_or_else(|| format!("'{text}' is not a size (4GiB, 500M, 1000000, 0 for none)"))
}

/// Runs the command line `args` (including the program name) and returns the exit code.
pub fn run<I, T>(args: I) -> i32
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let parsed = <Cli as clap::CommandFactory>::command()
        .mut_subcommand("batch", |c| c.after_help(batch::help()))
        .try_get_matches_from(args)
        .and_then(|m| <Cli as clap::FromArgMatches>::from_arg_matches(&m));
    let cli = match parsed {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    // Temporary files of unfinished writes go away on SIGINT/SIGTERM/SIGHUP. The viewer's
    // server writes none and stops cleanly on those signals itself (exit 0): this handler
    // would end it by the signal first.
    // Batch runs and their workers stop cleanly on them too (flushed records, a summary).
    let stops_itself = matches!(
        &cli.command,
        Command::Batch(batch::BatchCommand::Run(_) | batch::BatchCommand::Worker(_))
    );
    if !stops_itself && !matches!(&cli.command, Command::View(a) if a.static_out.is_none()) {
        mayaio::io::cleanup_on_signals();
    }
    let defaults = mayaio::io::Limits::default();
    let limits = mayaio::io::Limits {
        max_inflate: cli.max_inflate.unwrap_or(defaults.max_inflate),
        max_ratio: cli.max_inflate_ratio.unwrap_or(defaults.max_ratio),
    };
    mayaio::io::set_default_limits(limits);
    let mut search = mayaio::io::SearchPath::new();
    for dir in &cli.search_path {
        search.add_list(dir);
    }
    let ctx = Ctx {
        opener: mayaio::io::Opener::new()
            .allow_exec(cli.allow_exec)
            .allow_remote(cli.allow_remote)
            .search_path(search)
            .limits(limits)
            .force(cli.force),
    };
    let globals = cli.globals();
    let result = common::guard_stdout(|| match cli.command {
        Command::Batch(cmd) => batch::run(&ctx, cmd, &globals),
        other => dispatch(&ctx, other),
    });
    common::finish(result)
}

impl Cli {
    /// The global options as arguments again (handed on to batch workers).
    fn globals(&self) -> Vec<String> {
        let mut out = Vec::new();
        if self.allow_exec {
            out.push("--allow-exec".to_string());
        }
        if self.allow_remote {
            out.push("--allow-remote".to_string());
        }
        for dir in &self.search_path {
            out.push(format!("--search-path={dir}"));
        }
        if let Some(size) = self.max_inflate {
            out.push(format!("--max-inflate={size}"));
        }
        if let Some(ratio) = self.max_inflate_ratio {
            out.push(format!("--max-inflate-ratio={ratio}"));
        }
        if self.force {
            out.push("--force".to_string());
        }
        out
    }
}

/// Parses a command line (program name first) and runs its command with `ctx` (its global
/// options are ignored: `ctx` has them). What batch workers call for each file.
pub(crate) fn run_parsed<I, T>(ctx: &Ctx, args: I) -> Result<common::CmdResult, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    run_matches(ctx, &parse_matches(args)?, None)
}

/// Parses a command line on this thread's command tree.
fn parse_matches<I, T>(args: I) -> Result<clap::ArgMatches, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    // The command tree is built once per thread: building it costs more than a small file.
    thread_local! {
        static TREE: std::cell::RefCell<Option<clap::Command>> =
            const { std::cell::RefCell::new(None) };
    }
    TREE.with(|tree| {
        let mut tree = tree.borrow_mut();
        tree.get_or_insert_with(<Cli as clap::CommandFactory>::command)
            .try_get_matches_from_mut(args)
    })
}

/// A per-file command line parsed once (by [`parse_per_file`]) and run on many files.
#[derive(Debug, Clone)]
pub(crate) struct PerFileMatches(clap::ArgMatches);

/// Parses a per-file command line whose only input is `probe` once, for
/// [`run_matches`] to run on any other input; None when the command does not take its
/// input that way (it is then parsed for every file).
pub(crate) fn parse_per_file<I, T>(args: I, probe: &str) -> Option<PerFileMatches>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let matches = parse_matches(args).ok()?;
    let cli = <Cli as clap::FromArgMatches>::from_arg_matches(&matches).ok()?;
    // Only a command whose input field is known, and holds `probe` alone.
    with_input(cli.command, probe).map(|_| PerFileMatches(matches))
}

/// Runs parsed arguments, on `input` instead of the parsed input when given.
pub(crate) fn run_matches(
    ctx: &Ctx,
    matches: &clap::ArgMatches,
    input: Option<&str>,
) -> Result<common::CmdResult, clap::Error> {
    let cli = <Cli as clap::FromArgMatches>::from_arg_matches(matches)?;
    let command = match input {
        None => Some(cli.command),
        Some(path) => with_input(cli.command, path),
    };
    Ok(match command {
        Some(Command::Batch(_)) => Err(Failure::Usage("batch inside batch".into())),
        Some(other) => dispatch(ctx, other),
        None => Err(Failure::Usage(
            "the command's input cannot be replaced".into(),
        )),
    })
}

/// [`run_matches`] on a command line parsed once by [`parse_per_file`].
pub(crate) fn run_per_file(
    ctx: &Ctx,
    parsed: &PerFileMatches,
    input: &str,
) -> Result<common::CmdResult, clap::Error> {
    run_matches(ctx, &parsed.0, Some(input))
}

/// The command with its one input replaced by `path` (None for a command whose input
/// is not one known positional, or that holds more than one input): what lets the batch
/// parse a per-file command line once per worker.
fn with_input(command: Command, path: &str) -> Option<Command> {
    let one = |inputs: &mut Vec<String>| (inputs.len() == 1).then(|| inputs[0] = path.to_string());
    Some(match command {
        Command::Check(mut args) => {
            one(&mut args.files)?;
            Command::Check(args)
        }
        Command::Audit(mut args) => {
            one(&mut args.inputs)?;
            Command::Audit(args)
        }
        Command::Stats(mut args) => {
            args.file = path.to_string();
            Command::Stats(args)
        }
        _ => return None,
    })
}

fn dispatch(ctx: &Ctx, command: Command) -> common::CmdResult {
    match command {
        Command::Batch(_) => Err(Failure::Usage("batch is not a per-file command".into())),
        Command::Iff(cmd) => iff_cmd::run(ctx, cmd),
        Command::Cat(args) => ascii_cmd::cat(ctx, args),
        Command::Check(args) => ascii_cmd::check(ctx, args),
        Command::Stats(args) => ascii_cmd::stats(ctx, args),
        Command::Grep(args) => ascii_cmd::grep(ctx, args),
        Command::Anim(cmd) => anim_cmd::run(ctx, cmd),
        Command::Mov(cmd) => anim_cmd::mov_run(ctx, cmd),

        Command::Image(cmd) => image_cmd::run(ctx, cmd),
        Command::Convert(args) => image_cmd::convert_cmd(ctx, args),

        Command::Info(args) => scene_cmd::info(ctx, args),
        Command::Ls(args) => scene_cmd::ls(ctx, args),
        Command::Tree(args) => scene_cmd::tree(ctx, args),
        Command::Get(args) => scene_cmd::get(ctx, args),
        Command::Set(args) => scene_cmd::set(ctx, args),
        Command::Connections(args) => scene_cmd::connections(ctx, args),
        Command::Refs(args) => scene_cmd::refs(ctx, args),
        Command::ToJson(args) => scene_cmd::to_json(ctx, args),
        Command::View(args) => view_cmd::view(ctx, args),
        Command::Deps(args) => deps_cmd::deps(ctx, args),
        Command::Repath(args) => repath_cmd::repath(ctx, args),
        Command::Diff(args) => jobs2_cmd::diff(ctx, args),
        Command::Textconv(args) => jobs2_cmd::textconv(ctx, args),
        Command::Requires(args) => jobs2_cmd::requires(ctx, args),
        Command::Downgrade(args) => jobs2_cmd::downgrade(ctx, args),
        Command::Audit(args) => audit_cmd::audit(ctx, args),
        Command::Clean(args) => clean_cmd::clean(ctx, args),
    }
}
