//! The last values mb -> ma used to skip (Phase 7l of NOTES-mb.md), on the corpus files
//! that have them: a subdiv's `SECR` (`.ecr`, `-type "subdivEdgeCrease"`), the edge
//! component lists (`CMDE`, `e[..]`), the lone 32-bit tick counts of time attributes the
//! schema does not know (`rigidSolver.stm`), and the `.fc` continuations of a split mesh
//! (no `-type`, as Maya's twin). Every decoded value equals the chunk's declared count and,
//! where a twin exists, the twin's statement; the skipped kinds are gone from the report.

mod common;

use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::Value;
use mayaio::binary::file::NodeKind;
use mayaio::binary::value::{decode, ValueContext};
use mayaio::binary::{MbFile, TypeIds};

/// Each created node's chunks with `tags`, decoded: (node, plug, payload, value).
fn decoded(mb: &MbFile<'_>, tags: &[&[u8; 4]]) -> Vec<(String, String, Vec<u8>, Option<Value>)> {
    let types = TypeIds::builtin();
    let units = mb.units();
    let mut out = Vec::new();
    for n in mb.nodes.iter().filter(|n| n.kind == NodeKind::Created) {
        let ctx = ValueContext::new(Schema::builtin(), mb.type_name(n, types), &units)
            .with_ticks(mb.ticks_per_second());
        for c in mb.chunks(n).filter(|c| tags.contains(&&c.tag.0)) {
            let v = decode(&c, &ctx).unwrap_or_else(|e| panic!("{}: {e}", n.name_text()));
            out.push((n.name_text(), c.plug_text(), c.payload.to_vec(), v));
        }
    }
    out
}

#[test]
fn the_last_skipped_values_are_written() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    let (mut secr, mut edges, mut ticks) = (0, 0, 0);
    let mut skipped = std::collections::BTreeMap::<String, usize>::new();
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let mb = MbFile::parse(&data).unwrap();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let (ma, report) =
            mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin()).unwrap();
        let text = String::from_utf8_lossy(&ma);
        for (k, n) in &report.skipped {
            *skipped.entry(k.clone()).or_default() += n;
        }
        // SECR: 8 zero bytes, Maya's `0 0`, one statement each.
        let mut here = 0;
        for (node, plug, payload, v) in decoded(&mb, &[b"SECR"]) {
            assert_eq!((plug.as_str(), payload.as_slice()), ("ecr", &[0u8; 8][..]));
            match v {
                Some(Value::Opaque(o)) => {
                    assert_eq!(
                        (o.type_name.as_str(), o.raw.as_slice()),
                        ("subdivEdgeCrease", &b"0 0"[..]),
                        "{name} {node}"
                    )
                }
                other => panic!("{name} {node}: {other:?}"),
            }
            here += 1;
        }
        let written = text
            .matches("setAttr \".ecr\" -type \"subdivEdgeCrease\" 0 0;")
            .count();
        assert_eq!(written, here, "{name}");
        secr += here;
        // CMP#: as many components as the chunk declares ranges, edges below the meshes'.
        for (node, plug, payload, v) in decoded(&mb, &[b"CMP#"]) {
            if !payload.windows(4).any(|w| w == b"CMDE") {
                continue;
            }
            let Some(Value::ComponentList(l)) = v else {
                panic!("{name} {node}.{plug}: {v:?}")
            };
            let groups = u32::from_be_bytes(payload[..4].try_into().unwrap()) as usize;
            assert_eq!(l.components.len(), groups, "{name} {node}.{plug}");
            let texts: Vec<_> = l.components.iter().map(|c| c.text.as_str()).collect();
            if node == "polyExtrudeEdge1" {
                assert_eq!(
                    texts,
                    ["e[836]", "e[838]", "e[840]", "e[842]", "e[844:845]"],
                    "{name}"
                );
                assert!(text.contains(
                    "setAttr \".ics\" -type \"componentList\" 5 \"e[836]\" \"e[838]\" \"e[840]\" \"e[842]\" \"e[844:845]\";"
                ));
            }
            edges += 1;
        }
        // A lone 4-byte DBLE: a tick count (rigidSolver.startTime, a `time` the schema knows
        // since mbschema12; the same value as the untyped tick count it was read as before).
        for (node, plug, payload, v) in decoded(&mb, &[b"DBLE"]) {
            if payload.len() != 4 || !node.starts_with("rigidSolver") {
                continue;
            }
            let x = match v {
                Some(Value::Untyped(x)) => x,
                Some(Value::Float {
                    value,
                    unit: mayaio::schema::UnitKind::Time,
                }) => vec![value],
                v => panic!("{name} {node}.{plug}: {v:?}"),
            };
            // 250 ticks of 1/6000 s: frame 1 at film (24 fps), 1.0417 at pal (25).
            let fps = if text.contains("-t pal;") { 25.0 } else { 24.0 };
            assert!((x[0] - 250.0 / 6000.0 * fps).abs() < 1e-12, "{name}: {x:?}");
            ticks += 1;
        }
    }
    println!("SECR {secr}, edge component lists {edges}, tick counts {ticks}; skipped {skipped:?}");
    assert!(
        secr >= 541 && edges >= 1 && ticks >= 4,
        "{secr} {edges} {ticks}"
    );
    for kind in ["SECR", "componentList", "sparse"] {
        assert!(
            !skipped.contains_key(kind),
            "{kind} still skipped: {skipped:?}"
        );
    }
}

/// The `.fc` statements of a split mesh are the twin's: `-type "polyFaces"` on the first
/// only (Maya's `setAttr ".fc[500:999]"`), with the same ranges.
#[test]
fn face_continuations_are_the_twins() {
    let Some(shared) = common::shared() else {
        return;
    };
    let heads = |text: &str| -> Vec<String> {
        text.lines()
            .map(str::trim)
            .filter(|l| l.starts_with("setAttr \".fc[") || l.starts_with("setAttr -s"))
            .filter(|l| l.contains("\".fc"))
            .map(str::to_string)
            .collect()
    };
    let mut compared = 0;
    for p in common::mb_pairs(&shared) {
        let data = std::fs::read(&p).unwrap();
        let mb = MbFile::parse(&data).unwrap();
        let (ma, _) =
            mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin()).unwrap();
        let ours = heads(&String::from_utf8_lossy(&ma));
        let twin = heads(&String::from_utf8_lossy(
            &std::fs::read(p.with_extension("ma")).unwrap(),
        ));
        if ours.iter().any(|l| l.contains(".fc[500:")) {
            assert_eq!(ours, twin, "{}", p.display());
            compared += ours.len();
        }
    }
    assert!(compared >= 10, "{compared} .fc statements compared");
}
