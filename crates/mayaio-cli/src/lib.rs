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

/// `defer`: a subcommand's arguments are made only when that subcommand runs or shows its
/// help, not for every run: building the whole tree cost about 1.5 M instructions a
/// process, a third of `image info` on a 4K image. The arguments structs are wrapped in
/// [`Sub`] so that each subcommand keeps its own about text.
#[derive(Subcommand, Debug)]
#[command(defer = true)]
enum Command {
    /// Generic IFF (flib) structured files: Maya images, .mb scenes, nCache.
    #[command(subcommand)]
    Iff(iff_cmd::IffCommand),
    /// Re-emit a Maya ASCII file (identical bytes when unchanged; streams any size).
    Cat(Sub<ascii_cmd::CatArgs>),
    /// Check files for every problem, located (dispatches on the kind of each file).
    Check(Sub<ascii_cmd::CheckArgs>),
    /// Statements per command, sizes, version and codeset of a Maya ASCII file.
    Stats(Sub<ascii_cmd::StatsArgs>),
    /// Print the statements of Maya ASCII files that match filters.
    Grep(Sub<ascii_cmd::GrepArgs>),
    /// Animation curves in .anim files: info, evaluate, plot, convert (JSON).
    #[command(subcommand)]
    Anim(anim_cmd::AnimCommand),
    /// .mov channel files: info, export curves frame by frame, import as keyed curves.
    #[command(subcommand)]
    Mov(anim_cmd::MovCommand),

    /// Maya IFF images: info, pixel values, previews (rows are always top-down).
    #[command(subcommand)]
    Image(image_cmd::ImageCommand),
    /// Convert pictures: Maya IFF <-> PNG, TIFF, EXR, PPM/PGM, JPEG; scenes: .mb <-> .ma.
    Convert(Sub<image_cmd::ConvertArgs>),

    /// Summarise a file: a scene's version, units, requires, references, nodes by type,
    /// connections and script nodes (other kinds: their own summary).
    Info(Sub<scene_cmd::InfoArgs>),
    /// List a scene's nodes by type and name.
    Ls(Sub<scene_cmd::LsArgs>),
    /// Print a scene's DAG (instances under each of their parents).
    Tree(Sub<scene_cmd::TreeArgs>),
    /// Print an attribute's decoded, typed value.
    Get(Sub<scene_cmd::GetArgs>),
    /// Set an attribute's value (typed, Maya style); every other byte stays the same.
    Set(Sub<scene_cmd::SetArgs>),
    /// Connections into and out of a node or plug, followed to a depth.
    Connections(Sub<scene_cmd::ConnectionsArgs>),
    /// File references: where each file is, missing files and cycles (exit 1).
    Refs(Sub<scene_cmd::RefsArgs>),
    /// The whole scene as JSON: nodes, decoded attribute values, connections.
    ToJson(Sub<scene_cmd::ToJsonArgs>),

    /// fcheck in the browser: pictures, depth maps, sequences, scenes and curves.
    View(Sub<view_cmd::ViewArgs>),

    /// Every external file scenes need: textures, caches, references, proxies ... with
    /// tokens expanded; text, JSON, Deadline Cloud asset_references.yaml (exit 1: missing).
    Deps(Sub<deps_cmd::DepsArgs>),
    /// Rewrite the path values scenes hold by mapping rules (prefix, OpenJD, regex);
    /// report only by default, every other byte unchanged.
    Repath(Sub<repath_cmd::RepathArgs>),

    /// One per-file command over thousands of files: parallel, supervised, sharded for
    /// farms (JSON-lines records, merge, resume, Open Job Description / Deadline / OpenCue).
    #[command(subcommand)]
    Batch(batch::BatchCommand),

    /// Semantic diff of two scenes: nodes (matched by UUID), values, connections,
    /// references, requires, fileInfo (exit 0 same, 1 different, 2 trouble).
    Diff(Sub<jobs2_cmd::DiffArgs>),
    /// A scene as stable, readable lines for `git diff` (git's textconv).
    Textconv(Sub<jobs2_cmd::TextconvArgs>),
    /// Plug-in requirements, the types they declare and the nodes that use them; remove
    /// unused, forced or dead ones.
    Requires(Sub<jobs2_cmd::RequiresArgs>),
    /// Make a scene for an older Maya: header, requires maya, fileInfo, and constructs
    /// the target does not know (removed or reported, from a table with sources).
    Downgrade(Sub<jobs2_cmd::DowngradeArgs>),
    /// Security audit of scenes and scripts: execution surfaces, dangerous sinks, known
    /// worm families (exit 0 clean/notice, 1 suspicious, 3 infected, 2 trouble).
    Audit(Sub<audit_cmd::AuditArgs>),
    /// Remove what `audit` found: a family's nodes and everything referring to them (report
    /// only by default; --in-place or -o OUT to write).
    Clean(Sub<clean_cmd::CleanArgs>),
}

/// A subcommand's arguments struct. With `defer` the struct's arguments are added after
/// the variant's about texts were set, and a struct's doc comment sets about texts too;
/// this keeps the variant's (as clap does without `defer`, where the variant's come last).
#[derive(Debug)]
struct Sub<T>(T);

/// `augment` of a subcommand that keeps the subcommand's about texts.
fn keep_about(cmd: clap::Command, augment: fn(clap::Command) -> clap::Command) -> clap::Command {
    let about = cmd.get_about().cloned();
    let long_about = cmd.get_long_about().cloned();
    let cmd = augment(cmd);
    let cmd = match about {
        Some(text) => cmd.about(text),
        None => cmd.about(None::<&str>),
    };
    match long_about {
        Some(text) => cmd.long_about(text),
        None => cmd.long_about(None::<&str>),
    }
}

impl<T: clap::Args> clap::Args for Sub<T> {
    fn group_id() -> Option<clap::Id> {
        T::group_id()
    }
    fn augment_args(cmd: clap::Command) -> clap::Command {
        keep_about(cmd, T::augment_args)
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        keep_about(cmd, T::augment_args_for_update)
    }
}

impl<T: clap::FromArgMatches> clap::FromArgMatches for Sub<T> {
    fn from_arg_matches(matches: &clap::ArgMatches) -> Result<Self, clap::Error> {
        T::from_arg_matches(matches).map(Sub)
    }
    fn from_arg_matches_mut(matches: &mut clap::ArgMatches) -> Result<Self, clap::Error> {
        T::from_arg_matches_mut(matches).map(Sub)
    }
    fn update_from_arg_matches(&mut self, matches: &clap::ArgMatches) -> Result<(), clap::Error> {
        self.0.update_from_arg_matches(matches)
    }
    fn update_from_arg_matches_mut(
        &mut self,
        matches: &mut clap::ArgMatches,
    ) -> Result<(), clap::Error> {
        self.0.update_from_arg_matches_mut(matches)
    }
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
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let mut tree = <Cli as clap::CommandFactory>::command();
    // The batch help's table of per-file commands, only when `batch` can be the command
    // (`mayaio batch ...`, `mayaio help batch`).
    if args.iter().skip(1).any(|a| a == "batch") {
        tree = tree.mut_subcommand("batch", |c| c.after_help(batch::help()));
    }
    let parsed = tree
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
    if !stops_itself && !matches!(&cli.command, Command::View(Sub(a)) if a.static_out.is_none()) {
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
        Command::Check(Sub(mut args)) => {
            one(&mut args.files)?;
            Command::Check(Sub(args))
        }
        Command::Audit(Sub(mut args)) => {
            one(&mut args.inputs)?;
            Command::Audit(Sub(args))
        }
        Command::Stats(Sub(mut args)) => {
            args.file = path.to_string();
            Command::Stats(Sub(args))
        }
        _ => return None,
    })
}

fn dispatch(ctx: &Ctx, command: Command) -> common::CmdResult {
    match command {
        Command::Batch(_) => Err(Failure::Usage("batch is not a per-file command".into())),
        Command::Iff(cmd) => iff_cmd::run(ctx, cmd),
        Command::Cat(Sub(args)) => ascii_cmd::cat(ctx, args),
        Command::Check(Sub(args)) => ascii_cmd::check(ctx, args),
        Command::Stats(Sub(args)) => ascii_cmd::stats(ctx, args),
        Command::Grep(Sub(args)) => ascii_cmd::grep(ctx, args),
        Command::Anim(cmd) => anim_cmd::run(ctx, cmd),
        Command::Mov(cmd) => anim_cmd::mov_run(ctx, cmd),

        Command::Image(cmd) => image_cmd::run(ctx, cmd),
        Command::Convert(Sub(args)) => image_cmd::convert_cmd(ctx, args),

        Command::Info(Sub(args)) => scene_cmd::info(ctx, args),
        Command::Ls(Sub(args)) => scene_cmd::ls(ctx, args),
        Command::Tree(Sub(args)) => scene_cmd::tree(ctx, args),
        Command::Get(Sub(args)) => scene_cmd::get(ctx, args),
        Command::Set(Sub(args)) => scene_cmd::set(ctx, args),
        Command::Connections(Sub(args)) => scene_cmd::connections(ctx, args),
        Command::Refs(Sub(args)) => scene_cmd::refs(ctx, args),
        Command::ToJson(Sub(args)) => scene_cmd::to_json(ctx, args),
        Command::View(Sub(args)) => view_cmd::view(ctx, args),
        Command::Deps(Sub(args)) => deps_cmd::deps(ctx, args),
        Command::Repath(Sub(args)) => repath_cmd::repath(ctx, args),
        Command::Diff(Sub(args)) => jobs2_cmd::diff(ctx, args),
        Command::Textconv(Sub(args)) => jobs2_cmd::textconv(ctx, args),
        Command::Requires(Sub(args)) => jobs2_cmd::requires(ctx, args),
        Command::Downgrade(Sub(args)) => jobs2_cmd::downgrade(ctx, args),
        Command::Audit(Sub(args)) => audit_cmd::audit(ctx, args),
        Command::Clean(Sub(args)) => clean_cmd::clean(ctx, args),
    }
}
