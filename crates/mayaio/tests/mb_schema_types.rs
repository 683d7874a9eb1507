//! How many attribute values of the corpus `.mb` files have a definition (the node schema's,
//! or the node's own `addAttr`), i.e. are typed when mb -> ma writes them and when the scene
//! loads them: every value chunk (not `addAttr` definitions, not `FLGS` sizes, not meshes) of
//! every node whose type the type-id table names, over the 37 corpus `.mb` (mb/, mb-more/,
//! mb-pairs/, malware/: read with our code only). A chunk with no definition is written
//! untyped (`setAttr ".v" 0;` where Maya writes `no`, radians where it writes degrees) and
//! loads as untyped numbers.
//!
//! `cargo test -p mayaio --test mb_schema_types -- --nocapture` prints the count per node
//! type and attribute; `MAYAIO_SCHEMA_BEFORE=old-maya-nodes.json` adds the same count with that
//! schema file in place of the shipped one (how NOTES-mb.md "Phase 7q" measured main's), and
//! with `MAYAIO_DUMP_DIR=dir` also writes mb -> ma of every file under `dir/before/` (that
//! schema) and `dir/after/` (the shipped one), `binary::to_ma` as tests/mb_corpus.rs calls it,
//! to review a schema change statement by statement before re-taking the mb -> ma hashes.

mod common;

use std::collections::BTreeMap;

use mayaio::ascii::schema::{AttrDef, Schema};
use mayaio::binary::value::{definition, ValueContext};
use mayaio::binary::{ChunkKind, MbFile, TypeIds};

/// The untyped value chunks of one file under `schema`: (node type, attribute path without
/// indices) -> chunks; and the number of typed ones.
fn untyped(mb: &MbFile<'_>, schema: &Schema, out: &mut BTreeMap<(String, String), usize>) -> usize {
    let types = TypeIds::builtin();
    let units = mb.units();
    let mut typed = 0;
    for n in &mb.nodes {
        let Some(node_type) = mb.type_name(n, types) else {
            continue; // an unknown node (its id reported by the reader)
        };
        let ctx =
            ValueContext::new(schema, Some(node_type), &units).with_ticks(mb.ticks_per_second());
        let mut dynamic: Vec<AttrDef> = Vec::new();
        for c in mb.chunks(n) {
            if c.kind() == ChunkKind::Definition {
                let data = mayaio::binary::edit::attr_data(c.plug, c.flags, c.payload);
                if let Some(def) =
                    mayaio::binary::attr_def::parse(&data).and_then(|a| a.definition())
                {
                    dynamic.push(def);
                }
                continue;
            }
            // Sizes only (`setAttr -s N`, no value) and meshes (several plugs, mesh.rs).
            let size_only = c.flags & 0x08 != 0 && c.payload.len() == 4;
            if c.kind() == ChunkKind::Size || size_only || &c.tag.0 == b"MESH" {
                continue;
            }
            let plug = c.plug_text();
            let names: String = {
                let mut s = String::new();
                let mut depth = 0;
                for ch in plug.chars() {
                    match ch {
                        '[' => depth += 1,
                        ']' => depth -= 1,
                        _ if depth == 0 => s.push(ch),
                        _ => {}
                    }
                }
                s
            };
            let leaf = names.rsplit('.').next().unwrap_or_default();
            if definition(&c, &ctx).is_some() || dynamic.iter().any(|d| d.is_named(leaf)) {
                typed += 1;
            } else {
                *out.entry((node_type.to_string(), names)).or_default() += 1;
            }
        }
    }
    typed
}

fn measure(
    files: &[std::path::PathBuf],
    schema: &Schema,
) -> (usize, BTreeMap<(String, String), usize>) {
    let mut out = BTreeMap::new();
    let mut typed = 0;
    for p in files {
        let data = std::fs::read(p).unwrap();
        let mb = MbFile::parse(&data).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        typed += untyped(&mb, schema, &mut out);
    }
    (typed, out)
}

/// mb -> ma of every file with `schema`, under `dir` by corpus path.
fn dump(
    files: &[std::path::PathBuf],
    corpus: &std::path::Path,
    schema: &Schema,
    dir: &std::path::Path,
) {
    for p in files {
        let data = std::fs::read(p).unwrap();
        let Ok(mb) = MbFile::parse(&data) else {
            continue;
        };
        let Ok((ma, _)) = mayaio::binary::to_ma(&mb, "x.ma", schema, TypeIds::builtin()) else {
            continue;
        };
        let rel = p.strip_prefix(corpus).unwrap_or(p);
        let out = dir.join(rel).with_extension("ma");
        std::fs::create_dir_all(out.parent().unwrap()).unwrap();
        std::fs::write(out, &ma).unwrap();
    }
}

fn report(label: &str, typed: usize, untyped: &BTreeMap<(String, String), usize>) -> usize {
    let total: usize = untyped.values().sum();
    let mut by_type: BTreeMap<&str, usize> = BTreeMap::new();
    for ((t, _), n) in untyped {
        *by_type.entry(t).or_default() += n;
    }
    let mut ranked: Vec<_> = by_type.into_iter().collect();
    ranked.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(b.0)));
    eprintln!(
        "{label}: {typed} value chunks typed, {total} untyped in {} node types",
        ranked.len()
    );
    for (t, n) in &ranked {
        let attrs: Vec<String> = untyped
            .iter()
            .filter(|((ty, _), _)| ty == t)
            .map(|((_, a), k)| format!("{a} {k}"))
            .collect();
        eprintln!("  {n:5} {t}: {}", attrs.join(", "));
    }
    total
}

#[test]
fn corpus_mb_values_have_definitions() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    if let Some(before) = std::env::var_os("MAYAIO_SCHEMA_BEFORE") {
        let text = std::fs::read_to_string(&before).unwrap();
        let old = Schema::from_json_texts(&[("before", &text)]).unwrap();
        let (typed, u) = measure(&files, &old);
        report(&format!("before ({})", before.to_string_lossy()), typed, &u);
        if let Some(dir) = std::env::var_os("MAYAIO_DUMP_DIR") {
            let dir = std::path::Path::new(&dir);
            let corpus = shared.join("corpus");
            dump(&files, &corpus, &old, &dir.join("before"));
            dump(&files, &corpus, Schema::builtin(), &dir.join("after"));
        }
    }
    let (typed, u) = measure(&files, Schema::builtin());
    let total = report("shipped schema", typed, &u);
    // What stays untyped (NOTES-mb.md "Phase 7q"): the render globals default nodes'
    // attributes (renderGlobals, resolution, hwRenderGlobals' ctrs/btrs,
    // hardwareRenderingGlobals' otfna/otfva), MtoA's `ai_translator` on Maya's camera and mesh,
    // plug-in types without a public attribute reference (Mayatomr's mentalrayOptions, Fur,
    // the Babylon exporter's materials, StingrayPBS), and a few attributes of the
    // allnodetypes fixtures' one node per type that no source at hand names.
    assert!(typed >= 20_000, "{typed} typed value chunks");
    assert!(total <= 560, "{total} untyped value chunks");
    for t in [
        "HIKSkeletonGeneratorNode",
        "subdiv",
        "fluidShape",
        "makeNurbCircle",
        "pointConstraint",
    ] {
        assert!(
            !u.keys().any(|(ty, _)| ty == t),
            "{t} has untyped values again"
        );
    }
}
