//! `mayaio cat`, `mayaio check`, `mayaio stats` and `mayaio grep` for Maya ASCII files.

use mayaio::diagnostic::Code;
use std::io::Write;

use clap::Args;
use mayaio::ascii::{self, Command, StatementReader, StreamStatement};
use mayaio::detect::{self, FileKind};
use mayaio::error::{Diagnostic, Severity};
use rayon::prelude::*;

use mayaio::report::ascii::{CheckRecord, GrepMatch, Stats};

use crate::common::{self, CmdResult, Ctx, Failure};

/// `mayaio cat FILE`: re-emits a document (the identical bytes when nothing changes).
#[derive(Args, Debug)]
pub struct CatArgs {
    /// The .ma file (any logical name; .gz read by content).
    pub file: String,
    /// Where to write (atomically for paths; `-` is stdout).
    #[arg(short, long, default_value = "-")]
    pub output: String,
    /// Copy a broken end of file (unterminated string or comment, missing `;`) as it is
    /// instead of failing.
    #[arg(long)]
    pub lenient: bool,
}

/// `mayaio check FILE...`: every problem in each file, located.
#[derive(Args, Debug)]
pub struct CheckArgs {
    #[arg(required = true)]
    pub files: Vec<String>,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
    #[command(flatten)]
    pub quiet: crate::common::QuietArg,
    /// Studio rules (a TOML file, docs/rules.md) checked on every scene too: a finding
    /// of severity `error` fails the check.
    #[arg(long, value_name = "RULES")]
    pub rules: Option<std::path::PathBuf>,
}

/// `mayaio stats FILE`: statements per command, sizes, version, codeset.
#[derive(Args, Debug)]
pub struct StatsArgs {
    pub file: String,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
}

/// `mayaio grep FILE...`: statements that match every given filter, streamed.
#[derive(Args, Debug)]
pub struct GrepArgs {
    #[arg(required = true)]
    pub files: Vec<String>,
    /// Command word (`setAttr`, `createNode`, ..., or `other` for statements outside the
    /// grammar); repeatable: any of them.
    #[arg(long = "command", short = 'C', value_name = "WORD")]
    pub commands: Vec<String>,
    /// Attribute as written in the file (`.ftn`, `fileTextureName`): setAttr's and
    /// addAttr's attribute, either plug of connectAttr/disconnectAttr.
    #[arg(long, value_name = "ATTR")]
    pub attr: Option<String>,
    /// Node name: the current node (createNode -n / select) or a plug's node.
    #[arg(long, value_name = "NAME")]
    pub node: Option<String>,
    /// setAttr `-type`, or the node type of a createNode.
    #[arg(long = "type", value_name = "TYPE")]
    pub type_name: Option<String>,
    /// Bytes the statement's text must contain.
    #[arg(long, value_name = "TEXT")]
    pub contains: Option<String>,
    /// Print only the number of matches per file.
    #[arg(short, long)]
    pub count: bool,
    #[command(flatten)]
    pub report: crate::common::JsonArg,
}

pub fn cat(ctx: &Ctx, args: CatArgs) -> CmdResult {
    mayaio::io::ensure_not_input(&args.file, &args.output)?;
    if args.lenient {
        let data = ctx.opener.read(&args.file)?;
        let doc = ascii::Document::parse_lenient(data)
            .map_err(|e| e.with_source(&args.file))?
            .with_name(&args.file);
        for p in doc.problems() {
            eprintln!("mayaio: {p}");
        }
        return common::write_output(ctx, &args.output, &doc.to_bytes());
    }
    let mut out = ctx.opener.create(&args.output)?;
    {
        // Streaming: constant memory for a file of any size, and the scan checks the
        // statements' syntax on the way.
        let mut reader = StatementReader::open_with(&ctx.opener, &args.file)?;
        let io = |e| mayaio::Error::io(&args.output, e);
        // The output buffers in blocks (io::Output), so a line is not a write(2).
        while let Some(s) = reader.next_statement()? {
            out.write_all(s.leading).map_err(io)?;
            out.write_all(s.text).map_err(io)?;
        }
        out.write_all(reader.trailing()).map_err(io)?;
    }
    out.commit()?;
    Ok(())
}

/// Checks one file of whatever kind it is; also the opener under which its name reads
/// the same bytes again (for `--rules`: standard input is read once).
fn check_file(ctx: &Ctx, name: &str) -> (CheckRecord, mayaio::io::Opener) {
    let input = detect::sniff(&ctx.opener, name).and_then(|s| {
        let kind = s.kind;
        let opener = s.into_opener(&ctx.opener)?;
        Ok((kind, opener.read(name)?, opener))
    });
    match input {
        Ok((kind, data, opener)) => (check_data(name, kind, data), opener),
        Err(e) => {
            let mut loc = e.location().cloned().unwrap_or_default();
            loc.source.get_or_insert_with(|| name.to_string());
            let problem = Diagnostic::new(Severity::Error, Code::Unreadable, loc, e.to_string());
            (failed(name, problem, "unknown"), ctx.opener.clone())
        }
    }
}

fn failed(name: &str, problem: Diagnostic, kind: &'static str) -> CheckRecord {
    CheckRecord {
        file: name.to_string(),
        kind,
        valid: false,
        statements: 0,
        version: None,
        codeset: None,
        problems: vec![problem],
        rules: None,
    }
}

/// Checks one file's bytes as the kind it is.
fn check_data(name: &str, kind: FileKind, data: mayaio::io::Data) -> CheckRecord {
    match kind {
        FileKind::MayaAscii => {
            let r = ascii::check_bytes(data, name);
            CheckRecord {
                file: name.to_string(),
                kind: kind.name(),
                valid: r.is_valid(),
                statements: r.statements,
                version: r.version,
                codeset: r.codeset,
                problems: r.problems,
                rules: None,
            }
        }
        // Structured IFF files: the generic structure check; images are also decoded
        // completely, so broken tiles and RLE streams are found too.
        FileKind::Iff | FileKind::IffImage | FileKind::MayaBinary => {
            let r = mayaio::iff::check(&data);
            let mut problems = r.problems;
            let structure_ok = !problems.iter().any(|p| p.severity == Severity::Error);
            if kind == FileKind::IffImage && structure_ok {
                problems.extend(image_problems(data));
            }
            for p in &mut problems {
                p.location.source.get_or_insert_with(|| name.to_string());
            }
            CheckRecord {
                file: name.to_string(),
                kind: kind.name(),
                valid: !problems.iter().any(|p| p.severity == Severity::Error),
                statements: r.groups + r.chunks,
                version: None,
                codeset: None,
                problems,
                rules: None,
            }
        }
        // .anim and ATOM files: the strict readers (every keyword, key line and unit
        // checked); entries are anim lines / attribute entries.
        FileKind::Anim | FileKind::Atom => {
            let options = mayaio::anim::file::ReadOptions::default();
            let read = if kind == FileKind::Atom {
                mayaio::anim::atom::read_bytes(&data, &options).map(|(f, w)| {
                    let n = f.nodes.iter().map(|n| n.attributes.len()).sum::<usize>();
                    (n as u64, w)
                })
            } else {
                mayaio::anim::file::read_bytes(&data, &options)
                    .map(|(f, w)| (f.entries.len() as u64, w))
            };
            let (statements, problems) = match read {
                Ok(r) => r,
                Err(e) => (0, vec![error_diagnostic(&e, name)]),
            };
            CheckRecord {
                file: name.to_string(),
                kind: kind.name(),
                valid: !problems.iter().any(|p| p.severity == Severity::Error),
                statements,
                version: None,
                codeset: None,
                problems: named(problems, name),
                rules: None,
            }
        }
        FileKind::Mov => {
            let (statements, problems) = match mayaio::anim::mov::read_bytes(&data) {
                Ok(m) => (m.rows() as u64, Vec::new()),
                Err(e) => (0, vec![error_diagnostic(&e, name)]),
            };
            CheckRecord {
                file: name.to_string(),
                kind: kind.name(),
                valid: problems.is_empty(),
                statements,
                version: None,
                codeset: None,
                problems,
                rules: None,
            }
        }
        other => {
            let mut loc = mayaio::Location::at(0);
            loc.source = Some(name.to_string());
            failed(
                name,
                Diagnostic::new(
                    Severity::Error,
                    Code::UnknownKind,
                    loc,
                    format!(
                        "not a file mayaio checks ({}): expected Maya ASCII, IFF (images, .mb, nCache), .anim or .mov",
                        other.name()
                    ),
                ),
                other.name(),
            )
        }
    }
}

fn named(mut problems: Vec<Diagnostic>, name: &str) -> Vec<Diagnostic> {
    for p in &mut problems {
        p.location.source.get_or_insert_with(|| name.to_string());
    }
    problems
}

/// A library error as a located diagnostic.
fn error_diagnostic(e: &mayaio::Error, name: &str) -> Diagnostic {
    let mut loc = e.location().cloned().unwrap_or_default();
    if !name.is_empty() {
        loc.source.get_or_insert_with(|| name.to_string());
    }
    let message = match e {
        mayaio::Error::Format(f) => format!("expected {}, found {}", f.expected, f.found),
        other => other.to_string(),
    };
    Diagnostic::new(Severity::Error, Code::Invalid, loc, message)
}

/// The `--rules` findings of a scene (Maya ASCII or binary; other kinds have none); a
/// finding of severity error makes the file invalid, a scene that cannot be read for the
/// rules is reported as a problem.
fn add_rule_findings(
    opener: &mayaio::io::Opener,
    rules: &mayaio::jobs::rules::RuleSet,
    r: &mut CheckRecord,
) {
    let scene_kind = [FileKind::MayaAscii.name(), FileKind::MayaBinary.name()];
    if !scene_kind.contains(&r.kind) {
        r.rules = Some(Vec::new());
        return;
    }
    match rules.check_file(opener, &r.file) {
        Ok(findings) => {
            if findings
                .iter()
                .any(|f| f.severity == mayaio::jobs::rules::Severity::Error)
            {
                r.valid = false;
            }
            r.rules = Some(findings);
        }
        Err(e) => {
            r.valid = false;
            r.problems.push(error_diagnostic(&e, &r.file));
            r.rules = Some(Vec::new());
        }
    }
}

/// Decodes a Maya IFF image completely; its warnings and any decode error.
fn image_problems(data: mayaio::io::Data) -> Vec<Diagnostic> {
    match mayaio::image::ImageFile::new(data) {
        Err(e) => vec![error_diagnostic(&e, "")],
        Ok(file) => {
            let mut out = file.info().warnings;
            if let Err(e) = file.read() {
                out.push(error_diagnostic(&e, ""));
            }
            out
        }
    }
}

pub fn check(ctx: &Ctx, args: CheckArgs) -> CmdResult {
    let rules = match &args.rules {
        Some(p) => {
            Some(mayaio::jobs::rules::RuleSet::read(p).map_err(|e| Failure::Usage(e.to_string()))?)
        }
        None => None,
    };
    let bar = common::progress(args.files.len());
    let reports: Vec<CheckRecord> = args
        .files
        .par_iter()
        .map(|f| {
            let (mut r, opener) = check_file(ctx, f);
            if let Some(rules) = &rules {
                add_rule_findings(&opener, rules, &mut r);
            }
            bar.inc(1);
            r
        })
        .collect();
    bar.finish_and_clear();
    let all_valid = reports.iter().all(|r| r.valid);
    if args.report.json {
        common::print_json(&reports)?;
    } else {
        let mut out = std::io::stdout().lock();
        for r in &reports {
            for p in &r.problems {
                if args.quiet.quiet && p.severity != Severity::Error {
                    continue;
                }
                writeln!(out, "{p}")?;
            }
            for f in r.rules.iter().flatten() {
                if args.quiet.quiet && f.severity != mayaio::jobs::rules::Severity::Error {
                    continue;
                }
                writeln!(out, "{f}")?;
            }
        }
    }
    if all_valid {
        Ok(())
    } else {
        Err(Failure::Reported)
    }
}

pub fn stats(ctx: &Ctx, args: StatsArgs) -> CmdResult {
    let mut reader = StatementReader::open_with(&ctx.opener, &args.file)?;
    let stats = Stats::read(&mut reader, &args.file)?;
    if args.report.json {
        return common::print_json(&stats);
    }
    let mut out = std::io::stdout().lock();
    let opt = |v: &Option<String>| v.clone().unwrap_or_else(|| "-".into());
    writeln!(out, "file:          {}", stats.file)?;
    writeln!(out, "maya version:  {}", opt(&stats.version))?;
    writeln!(out, "codeset:       {}", opt(&stats.codeset))?;
    writeln!(out, "bytes:         {}", stats.bytes)?;
    writeln!(out, "lines:         {}", stats.lines)?;
    writeln!(out, "statements:    {}", stats.statements)?;
    writeln!(out, "references:    {}", stats.references)?;
    if let Some(l) = &stats.largest_statement {
        writeln!(
            out,
            "largest:       {} bytes ({} at line {})",
            l.bytes, l.command, l.line
        )?;
    }
    writeln!(
        out,
        "\n{:<16} {:>12} {:>14}",
        "command", "statements", "bytes"
    )?;
    let mut rows: Vec<_> = stats.commands.iter().collect();
    rows.sort_by_key(|r| std::cmp::Reverse(r.1.statements));
    for (name, c) in rows {
        writeln!(out, "{name:<16} {:>12} {:>14}", c.statements, c.bytes)?;
    }
    if !stats.foreign.is_empty() {
        writeln!(
            out,
            "\nnot part of the Maya ASCII grammar (Maya would execute these):"
        )?;
        for (w, n) in &stats.foreign {
            writeln!(out, "  {w}: {n}")?;
        }
    }
    Ok(())
}

/// Filters of `mayaio grep`, prepared once per file: the names and text to look for in
/// the file's own code page, strings read per character of it.
struct Filter {
    commands: Vec<String>,
    attr: Option<Vec<u8>>,
    node: Option<Vec<u8>>,
    type_name: Option<Vec<u8>>,
    contains: Option<Vec<u8>>,
    code_page: ascii::CodePage,
}

fn contains(hay: &[u8], needle: &[u8]) -> bool {
    needle.is_empty() || hay.windows(needle.len()).any(|w| w == needle)
}

fn leaf(name: &[u8]) -> &[u8] {
    name.rsplit(|&b| b == b'|').next().unwrap_or(name)
}

/// The node and attribute parts of a plug (`a|b.t` -> (`a|b`, `t`)).
fn split_plug(plug: &[u8]) -> (&[u8], &[u8]) {
    match plug.iter().position(|&b| b == b'.') {
        Some(i) => (&plug[..i], &plug[i + 1..]),
        None => (plug, &[]),
    }
}

impl Filter {
    fn matches(&self, s: &StreamStatement<'_>) -> bool {
        if !self.commands.is_empty() {
            let word = ascii::scan::command_word(s.text, 0);
            let ok = self
                .commands
                .iter()
                .any(|c| c.as_bytes() == word || (c == "other" && s.command == Command::Other));
            if !ok {
                return false;
            }
        }
        if let Some(c) = &self.contains {
            if !contains(s.text, c) {
                return false;
            }
        }
        if self.attr.is_none() && self.node.is_none() && self.type_name.is_none() {
            return true;
        }
        let Ok(p) = ascii::parse::parse_in(s.text, self.code_page) else {
            return false;
        };
        let plugs: Vec<Vec<u8>> = match s.command {
            Command::SetAttr => p
                .args
                .first()
                .map(|a| a.bytes().into_owned())
                .into_iter()
                .collect(),
            Command::AddAttr => p
                .args
                .last()
                .map(|a| a.bytes().into_owned())
                .into_iter()
                .collect(),
            Command::ConnectAttr | Command::DisconnectAttr => p
                .args
                .iter()
                .take(2)
                .map(|a| a.bytes().into_owned())
                .collect(),
            _ => Vec::new(),
        };
        if let Some(want) = &self.type_name {
            let got = match s.command {
                Command::SetAttr => p.flag_value("type").map(|a| a.bytes().into_owned()),
                Command::CreateNode => p.args.first().map(|a| a.bytes().into_owned()),
                _ => None,
            };
            if got.as_deref() != Some(want.as_slice()) {
                return false;
            }
        }
        if let Some(want) = &self.attr {
            let want = want.strip_prefix(b".").unwrap_or(want);
            let hit = if s.command == Command::AddAttr {
                p.flag_value("ln").is_some_and(|a| &*a.bytes() == want)
                    || p.flag_value("sn").is_some_and(|a| &*a.bytes() == want)
            } else {
                plugs.iter().any(|plug| split_plug(plug).1 == want)
            };
            if !hit {
                return false;
            }
        }
        if let Some(want) = &self.node {
            let context_node = s.context.and_then(|ctx| {
                let cp = ascii::parse::parse_in(ctx, self.code_page).ok()?;
                match cp.command {
                    Command::CreateNode => cp.flag_value("n").map(|a| a.bytes().into_owned()),
                    _ => cp.args.first().map(|a| a.bytes().into_owned()),
                }
            });
            let want = leaf(want.strip_prefix(b":").unwrap_or(want));
            let same = |n: &[u8]| leaf(n.strip_prefix(b":").unwrap_or(n)) == want;
            let relative = plugs.is_empty() || plugs.iter().any(|p| p.starts_with(b"."));
            let by_plug = plugs.iter().any(|plug| {
                let node = split_plug(plug).0;
                !node.is_empty() && same(node)
            });
            let by_context = relative
                && s.command != Command::ConnectAttr
                && context_node.as_deref().is_some_and(same);
            if !by_plug && !by_context {
                return false;
            }
        }
        true
    }
}

pub fn grep(ctx: &Ctx, args: GrepArgs) -> CmdResult {
    let mut json = Vec::new();
    let mut out = std::io::stdout().lock();
    let many = args.files.len() > 1;
    for file in &args.files {
        let mut reader = StatementReader::open_with(&ctx.opener, file)?;
        // The header names the code page: look for the filters' text in it.
        reader.read_header()?;
        let encoding = reader.encoding();
        let encode = |t: &Option<String>| t.as_ref().map(|t| encoding.encode(t).0.into_owned());
        let filter = Filter {
            commands: args.commands.clone(),
            attr: encode(&args.attr),
            node: encode(&args.node),
            type_name: encode(&args.type_name),
            contains: encode(&args.contains),
            code_page: reader.code_page(),
        };
        let mut count = 0u64;
        while let Some(s) = reader.next_statement()? {
            if !filter.matches(&s) {
                continue;
            }
            count += 1;
            if args.count {
                continue;
            }
            // One decoding everywhere: the file's code page, as `get` and `to-json` use.
            let text = encoding.decode(s.text).0;
            if args.report.json {
                json.push(GrepMatch {
                    file: file.clone(),
                    line: s.line,
                    offset: s.offset,
                    command: String::from_utf8_lossy(ascii::scan::command_word(s.text, 0))
                        .into_owned(),
                    text: text.into_owned(),
                });
            } else {
                writeln!(out, "{file}:{}: {text}", s.line)?;
            }
        }
        if args.count {
            if many {
                writeln!(out, "{file}:{count}")?;
            } else {
                writeln!(out, "{count}")?;
            }
        }
    }
    if args.report.json {
        drop(out);
        common::print_json(&json)?;
    }
    Ok(())
}
