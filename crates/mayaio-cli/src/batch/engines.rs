//! The glue for farms: frozen file lists (`list`), Open Job Description job templates
//! (`openjd-template`, for AWS Deadline Cloud and any OpenJD runtime), and one command line
//! per shard (`commands`, for Deadline 10 Command Script jobs and OpenCue's `cuecmd`).
//!
//! Every job runs over a frozen list (the files as listed at submission, their keys fixed),
//! so tasks that start later, on other machines and other systems, split the same files
//! the same way; paths are mapped on the worker, after sharding.

use clap::{Args, ValueEnum};
use mayaio::batch::discover::{write_manifest, Entry};

use super::run::discover_inputs;
use super::{registry, InputArgs, RunOptions};
use crate::common::{write_output, CmdResult, Ctx, Failure};

#[derive(Args, Debug)]
pub struct ListArgs {
    #[command(flatten)]
    pub input: InputArgs,
    /// Where to write the list (`-`: stdout).
    #[arg(short, long, default_value = "-", value_name = "OUT|-")]
    pub output: String,
    /// Store absolute paths (what a farm needs: tasks do not start in this directory).
    #[arg(long)]
    pub absolute: bool,
}

/// The frozen list of `input`: sorted entries, absolute paths when asked.
fn frozen(input: &InputArgs, absolute: bool) -> Result<Vec<Entry>, Failure> {
    let list = discover_inputs(input)?;
    for p in &list.problems {
        eprintln!("mayaio: {}: {}", p.path, p.message);
    }
    if !list.problems.is_empty() {
        return Err(Failure::Usage("some inputs could not be listed".into()));
    }
    let mut entries = list.entries;
    if absolute {
        for e in &mut entries {
            if let Ok(abs) = std::path::absolute(&e.path) {
                e.path = abs.to_string_lossy().into_owned();
            }
        }
    }
    Ok(entries)
}

pub fn list(ctx: &Ctx, args: ListArgs) -> CmdResult {
    let entries = frozen(&args.input, args.absolute)?;
    write_output(ctx, &args.output, write_manifest(&entries).as_bytes())
}

/// What `openjd-template` and `commands` share.
#[derive(Args, Debug)]
pub struct JobArgs {
    /// The per-file command (`check`, `info`, ... see `mayaio batch --help`).
    pub command: String,
    /// How many tasks (shards) the files are split into.
    #[arg(long, value_name = "N")]
    pub shards: u32,
    #[command(flatten)]
    pub input: InputArgs,
    #[command(flatten)]
    pub options: RunOptions,
    /// The directory the tasks write their records to (`shards/shard-I.jsonl`) and the
    /// merge writes `all.jsonl` to (in a template: the default of its `Results` parameter
    /// when relative, joined to the template's directory; an absolute one is given at
    /// submission, `-p Results=DIR`, as OpenJD wants).
    #[arg(long, value_name = "DIR", default_value = "mayaio-batch")]
    pub results: String,
    /// The mayaio program on the farm's workers.
    #[arg(long, default_value = "mayaio", value_name = "PROGRAM")]
    pub mayaio: String,
    /// Arguments given to the command for every file.
    #[arg(last = true, value_name = "COMMAND-ARGS")]
    pub args: Vec<String>,
}

impl JobArgs {
    fn check(&self) -> Result<&'static registry::PerFile, Failure> {
        if self.shards == 0 {
            return Err(Failure::Usage("--shards must be at least 1".into()));
        }
        registry::find(&self.command)
            .ok_or_else(|| Failure::Usage(format!("'{}' is not a per-file command", self.command)))
    }

    fn results(&self) -> String {
        std::path::absolute(&self.results)
            .map(|p| p.to_string_lossy().into_owned())
            .unwrap_or_else(|_| self.results.clone())
    }

    /// The task's arguments after `mayaio`, with `list`, `shard`, `results` in place.
    fn task_args(
        &self,
        list: &str,
        shard: &str,
        results: &str,
        rules: Option<&str>,
    ) -> Vec<String> {
        let mut v = vec![
            "batch".to_string(),
            self.command.clone(),
            "--list".into(),
            list.into(),
            "--shard".into(),
            shard.into(),
            "--jsonl".into(),
            format!(
                "{results}/shards/shard-{}.jsonl",
                shard.split('/').next().unwrap_or("1")
            ),
            "--resume".into(),
            format!(
                "{results}/shards/shard-{}.jsonl",
                shard.split('/').next().unwrap_or("1")
            ),
            "--no-fail".into(),
            "--quiet".into(),
        ];
        let mut options = self.options.clone();
        if let Some(r) = rules {
            options.path_mapping_rules = Some(r.into());
        }
        v.extend(options.to_args());
        if !self.args.is_empty() {
            v.push("--".into());
            v.extend(self.args.iter().cloned());
        }
        v
    }

    fn merge_args(&self, results: &str) -> Vec<String> {
        vec![
            "batch".into(),
            "merge".into(),
            format!("{results}/shards"),
            "-o".into(),
            format!("{results}/all.jsonl"),
            "--no-fail".into(),
        ]
    }
}

#[derive(Args, Debug)]
pub struct TemplateArgs {
    #[command(flatten)]
    pub job: JobArgs,
    /// Write the frozen list to this file (a job parameter, for lists too big to embed);
    /// by default it is embedded in the template.
    #[arg(long, value_name = "FILE")]
    pub list_file: Option<String>,
    /// The job's name.
    #[arg(long)]
    pub name: Option<String>,
}

/// A YAML scalar: double-quoted with JSON escapes (valid YAML 1.2 and 1.1).
fn q(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

pub fn openjd_template(ctx: &Ctx, args: TemplateArgs) -> CmdResult {
    let job = &args.job;
    job.check()?;
    if job.options.path_mapping_rules.is_some() {
        return Err(Failure::Usage(
            "the template takes its path-mapping rules from the OpenJD session; leave out --path-mapping-rules".into(),
        ));
    }
    let entries = frozen(&job.input, true)?;
    let manifest = write_manifest(&entries);
    let n = job.shards;
    let name = args.name.clone().unwrap_or_else(|| {
        format!(
            "mayaio batch {} ({} files, {n} shards)",
            job.command,
            entries.len()
        )
    });
    let mut y = String::new();
    y.push_str("specificationVersion: 'jobtemplate-2023-09'\n");
    y.push_str(&format!("name: {}\n", q(&name)));
    y.push_str(&format!(
        "description: {}\n",
        q(
            "Written by `mayaio batch openjd-template`: one task per shard of a frozen file list, \
           then a merge that checks every file was done once. Records: <Results>/all.jsonl."
        )
    ));
    y.push_str("parameterDefinitions:\n");
    y.push_str("- name: Results\n  type: PATH\n  objectType: DIRECTORY\n  dataFlow: OUT\n");
    // OpenJD takes only relative default paths (joined to the template's directory): an
    // absolute --results is given at submission (`-p Results=...`).
    if std::path::Path::new(&job.results).is_relative() {
        y.push_str(&format!("  default: {}\n", q(&job.results)));
    }
    y.push_str("  description: \"Where the shards' records and the merged all.jsonl go.\"\n");
    y.push_str("- name: Mayaio\n  type: STRING\n");
    y.push_str(&format!("  default: {}\n", q(&job.mayaio)));
    y.push_str("  description: \"The mayaio program on the workers.\"\n");
    let list_ref = match &args.list_file {
        Some(f) => {
            write_output(ctx, f, manifest.as_bytes())?;
            y.push_str("- name: FileList\n  type: PATH\n  objectType: FILE\n  dataFlow: IN\n");
            if std::path::Path::new(f).is_relative() {
                y.push_str(&format!("  default: {}\n", q(f)));
            }
            y.push_str("  description: \"The frozen file list (mayaio batch list).\"\n");
            "{{Param.FileList}}".to_string()
        }
        None => "{{Task.File.FileList}}".to_string(),
    };
    y.push_str("steps:\n- name: Shards\n  parameterSpace:\n    taskParameterDefinitions:\n");
    y.push_str(&format!(
        "    - name: Shard\n      type: INT\n      range: \"1-{n}\"\n"
    ));
    y.push_str("  script:\n");
    if args.list_file.is_none() {
        y.push_str("    embeddedFiles:\n    - name: FileList\n      type: TEXT\n      data: |\n");
        for line in manifest.lines() {
            y.push_str("        ");
            y.push_str(line);
            y.push('\n');
        }
    }
    y.push_str(
        "    actions:\n      onRun:\n        command: \"{{Param.Mayaio}}\"\n        args:\n",
    );
    let shard = format!("{{{{Task.Param.Shard}}}}/{n}");
    for a in job.task_args(
        &list_ref,
        &shard,
        "{{Param.Results}}",
        Some("{{Session.PathMappingRulesFile}}"),
    ) {
        y.push_str(&format!("        - {}\n", q(&a)));
    }
    y.push_str("- name: Merge\n  dependencies:\n  - dependsOn: Shards\n  script:\n");
    y.push_str(
        "    actions:\n      onRun:\n        command: \"{{Param.Mayaio}}\"\n        args:\n",
    );
    for a in job.merge_args("{{Param.Results}}") {
        y.push_str(&format!("        - {}\n", q(&a)));
    }
    let mut out = std::io::stdout().lock();
    std::io::Write::write_all(&mut out, y.as_bytes())?;
    Ok(())
}

/// The command-file dialects of `commands`.
#[derive(ValueEnum, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Dialect {
    /// POSIX shell quoting (OpenCue `cuecmd`, any shell).
    #[default]
    Cuecmd,
    /// Double quotes (Deadline 10 Command Script jobs, on Windows and Linux workers).
    Deadline,
}

#[derive(Args, Debug)]
pub struct CommandsArgs {
    #[command(flatten)]
    pub job: JobArgs,
    /// Where to write the frozen list the commands run over (needed by every task).
    #[arg(long, value_name = "FILE")]
    pub list_file: String,
    #[arg(long, value_enum, default_value_t = Dialect::Cuecmd)]
    pub format: Dialect,
}

fn quote(s: &str, d: Dialect) -> String {
    let plain = !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"_./:=@%+,-{}".contains(&b));
    if plain {
        return s.to_string();
    }
    match d {
        Dialect::Cuecmd => format!("'{}'", s.replace('\'', "'\\''")),
        Dialect::Deadline => format!("\"{}\"", s.replace('"', "\\\"")),
    }
}

pub fn commands(ctx: &Ctx, args: CommandsArgs) -> CmdResult {
    let job = &args.job;
    job.check()?;
    let entries = frozen(&job.input, true)?;
    write_output(ctx, &args.list_file, write_manifest(&entries).as_bytes())?;
    let list = std::path::absolute(&args.list_file)
        .map(|p| p.to_string_lossy().into_owned())
        .unwrap_or_else(|_| args.list_file.clone());
    let results = job.results();
    let line = |words: Vec<String>| {
        let mut all = vec![quote(&job.mayaio, args.format)];
        all.extend(words.iter().map(|w| quote(w, args.format)));
        all.join(" ")
    };
    let mut out = String::new();
    for i in 1..=job.shards {
        out.push_str(&line(job.task_args(
            &list,
            &format!("{i}/{}", job.shards),
            &results,
            None,
        )));
        out.push('\n');
    }
    let mut stdout = std::io::stdout().lock();
    std::io::Write::write_all(&mut stdout, out.as_bytes())?;
    eprintln!(
        "mayaio: {} files in {} shards; when every task is done: {}",
        entries.len(),
        job.shards,
        line(job.merge_args(&results))
    );
    Ok(())
}
