//! Regenerates the generated entries of `data/binary/node-type-ids.json` (the facts of the
//! `.tsv` files beside this file: `mayascenekit`, `maya-node-list`, `plugin-source`,
//! `maya-requires`, and the `attributes` rule over a corpus of Maya binary scenes; see
//! `data/binary/README.md` and `mayaio::binary::type_ids::evidence`). Every other entry is
//! kept as it is.
//!
//! ```text
//! cargo run -p mayaio --example type_id_evidence -- [--write] [--report] [DIR...]
//! ```
//!
//! DIRs default to `mb mb-more mb-pairs malware` under `$MAYAIO_SHARED/corpus` (or
//! `../shared/corpus`). Without `--write` it prints what it found and exits 1 when the
//! shipped file differs from the regenerated one; `--write` replaces the file; `--report`
//! also prints every id still unknown with its candidates (Markdown, for the README). Every
//! .mb is read as bytes by mayaio's own reader; nothing in them is run.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use mayaio::binary::type_ids::evidence::{self, Verdict};
use mayaio::schema::Schema;

const TABLE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/data/binary/node-type-ids.json"
);
const FACTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/type_id_evidence");

fn mb_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        let name = p.to_string_lossy().to_lowercase();
        if p.is_dir() {
            mb_files(&p, out);
        } else if name.ends_with(".mb") || name.ends_with(".mb.gz") {
            out.push(p);
        }
    }
}

/// An id as four letters when printable, else hex.
fn show(id: [u8; 4]) -> String {
    let t = mayaio::iff::Tag(id);
    if t.is_valid() {
        t.text()
    } else {
        t.hex()
    }
}

fn fail(what: impl std::fmt::Display) -> ExitCode {
    eprintln!("{TABLE}: {what}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let write = args.iter().any(|a| a == "--write");
    let report = args.iter().any(|a| a == "--report");
    let mut dirs: Vec<PathBuf> = args
        .iter()
        .filter(|a| !a.starts_with("--"))
        .map(PathBuf::from)
        .collect();
    if dirs.is_empty() {
        let shared = std::env::var_os("MAYAIO_SHARED")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared"));
        for d in ["mb", "mb-more", "mb-pairs", "malware"] {
            dirs.push(shared.join("corpus").join(d));
        }
    }
    let mut files = Vec::new();
    for d in &dirs {
        mb_files(d, &mut files);
    }
    if files.is_empty() {
        eprintln!("no .mb file under {dirs:?}");
        return ExitCode::from(2);
    }
    let text = match std::fs::read_to_string(TABLE) {
        Ok(t) => t,
        Err(e) => return fail(e),
    };
    let facts = match evidence::read_facts(Path::new(FACTS)) {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    let mut skipped = Vec::new();
    let inputs = files.iter().filter_map(|p| {
        let label = p.file_name()?.to_string_lossy().into_owned();
        match mayaio::io::read(&p.to_string_lossy()) {
            Ok(d) => Some((label, d.to_vec())),
            Err(e) => {
                eprintln!("{}: {e}", p.display());
                None
            }
        }
    });
    let r = match evidence::regenerate(&text, &facts, Schema::builtin(), inputs, &mut skipped) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    for s in &skipped {
        eprintln!("skipped {s}");
    }
    let obs = &r.observations.by_id;
    eprintln!(
        "{} files; facts: {} written, {} already in the table, {} conflicting; {} named by attributes",
        files.len(),
        r.facts_written.len(),
        r.facts_agreeing,
        r.fact_conflicts.len(),
        r.outcome.named().count()
    );
    for c in &r.fact_conflicts {
        println!("conflict {c}");
    }
    for (id, ev) in &r.facts_written {
        if let Some(o) = obs.get(id) {
            println!(
                "fact   {} {} [{ev}] {} nodes",
                evidence::key(*id),
                show(*id),
                o.nodes
            );
        }
    }
    for (id, name, own, ev) in r.outcome.named() {
        let detail = obs
            .get(&id)
            .map(|o| evidence::detail(o, own))
            .unwrap_or_default();
        println!(
            "named  {} {} {name} [{ev}] {detail}",
            evidence::key(id),
            show(id)
        );
    }
    for (name, ids) in &r.outcome.clashes {
        let ids: Vec<String> = ids.iter().map(|i| show(*i)).collect();
        println!("clash  {name}: fits alone for {}", ids.join(", "));
    }
    if report {
        println!(
            "\n| id | nodes | names | attributes: candidates | default names: types |\n| --- | --- | --- | --- | --- |"
        );
        for (id, v) in &r.outcome.verdicts {
            let Some(o) = obs.get(id) else { continue };
            let c = match v {
                Verdict::Named { name, .. } if r.outcome.clashes.contains_key(name) => {
                    format!("`{name}` (fits alone for another id too)")
                }
                Verdict::Named { .. } => continue,
                Verdict::Ambiguous { candidates } if candidates.len() > 6 => {
                    format!("{} types", candidates.len())
                }
                Verdict::Ambiguous { candidates } => candidates
                    .iter()
                    .map(|c| format!("`{c}`"))
                    .collect::<Vec<_>>()
                    .join(" "),
                Verdict::NoCandidate => "none in the schema".to_string(),
            };
            let stems: Vec<&str> = o.stems.keys().map(String::as_str).take(2).collect();
            let more = if o.stems.len() > 2 { " ..." } else { "" };
            let types: Vec<String> = evidence::name_types(o)
                .iter()
                .map(|t| format!("`{t}`"))
                .collect();
            let types = if types.is_empty() {
                "none".to_string()
            } else {
                types.join(" ")
            };
            println!(
                "| `{}` | {} | {}{more} | {c} | {types} |",
                show(*id),
                o.nodes,
                stems.join(" ")
            );
        }
    }
    if r.text == text {
        eprintln!("{TABLE}: up to date");
        return ExitCode::SUCCESS;
    }
    if write {
        if let Err(e) = std::fs::write(TABLE, &r.text) {
            return fail(e);
        }
        eprintln!("{TABLE}: written");
        return ExitCode::SUCCESS;
    }
    eprintln!("{TABLE}: differs from the regenerated table (run with --write)");
    ExitCode::from(1)
}
