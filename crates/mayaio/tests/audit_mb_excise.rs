//! `mayaio clean` of a `.mb` whose worm sits inside Maya's own configuration script nodes
//! (`uiConfigurationScriptNode`, `sceneConfigurationScriptNode`): the injected statement is
//! cut out of the node's `.b` string chunk, the node stays, and every other byte is the
//! original's. No corpus `.mb` has this shape, so the fixtures are built here: the real
//! `uifiguration` stage-one statement (read from the infected key.ma with our own reader)
//! is put into the configuration scripts of real corpus `.mb` files (32- and 64-bit) with
//! our own chunk writer. Cleaning must give back the corpus file byte for byte, and the
//! same scene in `.ma` form must be cut at the same places.

mod common;

use std::path::{Path, PathBuf};

use mayaio::audit::{self, clean, Options, Verdict};
use mayaio::binary::edit::{string_text, Edits};
use mayaio::binary::file::MbFile;
use mayaio::value::Value;

const UI: &str = "uiConfigurationScriptNode";
const SCENE: &str = "sceneConfigurationScriptNode";

fn options() -> Options {
    Options {
        follow_references: false,
        ..Options::default()
    }
}

/// The worm's stage-one MEL statement: the `.b` of key.ma's `uifiguration` node.
fn worm(shared: &Path) -> Vec<u8> {
    let key = shared.join("corpus/malware/infected/cpcgskill+VirusKiller_240429/testfiles/key.ma");
    let scene = mayaio::scene::Scene::parse(std::fs::read(key).unwrap()).unwrap();
    // key.ma creates `uifiguration` three times (a name is ambiguous): the first.
    let node = scene.nodes().find(|n| n.name() == "uifiguration").unwrap();
    match node.value("b").unwrap() {
        Some(Value::String(t)) => t.bytes,
        other => panic!("uifiguration.b: {other:?}"),
    }
}

/// The `.b` text of a node in a `.mb` (its one `b` string chunk).
fn script_b(data: &[u8], node: &str) -> Option<Vec<u8>> {
    let file = MbFile::parse(data).unwrap();
    let n = file.node(node)?;
    let c = file.chunks(n).find(|c| c.plug == b"b")?;
    string_text(&c).map(<[u8]>::to_vec)
}

/// `data` with the `.b` texts of `(node, text)` replaced, through the binary chunk writer.
fn with_scripts(data: &[u8], scripts: &[(&str, Vec<u8>)]) -> Vec<u8> {
    let file = MbFile::parse(data).unwrap();
    let mut edits = Edits::new();
    for (node, text) in scripts {
        let n = file.node(node).unwrap();
        let c = file.chunks(n).find(|c| c.plug == b"b").unwrap();
        edits.set_string(&c, text).unwrap();
    }
    edits.apply(data).unwrap()
}

/// Real `.mb` files that hold both configuration nodes with a `.b` string (small ones, to
/// keep the test fast), sorted.
fn hosts(shared: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for dir in ["corpus/mb", "corpus/mb-pairs", "corpus/mb-more"] {
        for f in common::files_with_suffix(&shared.join(dir), &[".mb"]) {
            let Ok(data) = std::fs::read(&f) else {
                continue;
            };
            if data.len() > 160_000 || MbFile::parse(&data).is_err() {
                continue;
            }
            if script_b(&data, UI).is_some() && script_b(&data, SCENE).is_some() {
                out.push(f);
            }
        }
    }
    out
}

/// One fixture cleaned: the file given back byte for byte, the cuts where the worm was,
/// the re-audit clean or notice, idempotent, and the `.ma` form cut the same.
fn check(name: &str, original: &[u8], infected: &[u8], expected: &[(&str, usize, usize)]) {
    let options = options();
    assert_ne!(original.len(), infected.len(), "{name}: nothing injected");
    MbFile::parse(infected).unwrap_or_else(|e| panic!("{name}: fixture does not parse: {e}"));
    let before = audit::audit_bytes(infected, name, &options).unwrap();
    assert_eq!(
        before.verdict,
        Verdict::Infected,
        "{name}: {:?}",
        before.findings
    );
    assert!(
        before.families.iter().any(|f| f == "uifiguration"),
        "{name}"
    );
    let (out, report) = clean::clean_bytes(infected, name, &options, false)
        .unwrap_or_else(|e| panic!("{name}: {e}"));
    let out = out.unwrap_or_else(|| panic!("{name}: nothing cut: {report:?}"));
    assert!(
        report.nodes.is_empty(),
        "{name}: deleted {:?}",
        report.nodes
    );
    let cuts: Vec<(&str, usize, usize)> = report
        .excised
        .iter()
        .map(|e| (e.node.as_str(), e.start, e.end))
        .collect();
    assert_eq!(cuts, expected, "{name}");
    assert!(report.excised.iter().all(|e| e.attribute == "b"));
    assert!(report
        .excised
        .iter()
        .all(|e| e.statement.starts_with("python(\"import base64;")));
    // The corpus file again, byte for byte: the legitimate scripts, every other chunk, the
    // group sizes and the padding.
    assert!(
        out == original,
        "{name}: the cleaned file is not the original"
    );
    mayaio::scene::Scene::parse(out.clone()).unwrap();
    let after = audit::audit_bytes(&out, name, &options).unwrap();
    assert!(
        matches!(after.verdict, Verdict::Clean | Verdict::Notice),
        "{name}: {:?}",
        after.findings
    );
    assert_eq!(report.verdict_after, after.verdict);
    let (again, _) = clean::clean_bytes(&out, name, &options, false).unwrap();
    assert!(again.is_none(), "{name}: a second clean changed it");
    // The `.ma` twin: the same scene in its `.ma` form, cleaned by the `.ma` path, is cut
    // at the same places with the same report, and keeps the same scripts.
    let ma = mayaio::scene::Scene::parse(infected.to_vec())
        .unwrap()
        .document()
        .to_bytes();
    let (ma_out, ma_report) = clean::clean_bytes(&ma, "twin.ma", &options, false).unwrap();
    let ma_out = ma_out.unwrap_or_else(|| panic!("{name}: the .ma twin was not cut"));
    let entries = |r: &clean::CleanReport| -> Vec<(String, String, usize, usize, String)> {
        r.excised
            .iter()
            .map(|e| {
                let (n, a, s, t) = (e.node.clone(), e.attribute.clone(), e.start, e.end);
                (n, a, s, t, e.statement.clone())
            })
            .collect()
    };
    assert_eq!(
        entries(&report),
        entries(&ma_report),
        "{name}: .ma twin cuts differ"
    );
    let twin = mayaio::scene::Scene::parse(ma_out).unwrap();
    for node in [UI, SCENE] {
        let Some(Value::String(t)) = twin.find(node).unwrap().value("b").unwrap() else {
            panic!("{name}: {node}.b");
        };
        assert!(
            Some(t.bytes) == script_b(original, node),
            "{name}: the .ma twin's {node}.b differs"
        );
    }
}

#[test]
fn worm_in_mb_configuration_nodes_is_cut_out_byte_exactly() {
    let Some(shared) = common::shared() else {
        return;
    };
    let worm = worm(&shared);
    assert!(worm.starts_with(b"python(\"import base64;") && worm.len() > 1000);
    // The statement as key.ma writes it ends with its ';'; `bare` is it without.
    assert!(worm.ends_with(b";"));
    let bare = &worm[..worm.len() - 1];
    let hosts = hosts(&shared);
    let width = |d: &[u8]| d.starts_with(b"FOR8");
    let mut widths = [0usize; 2];
    let mut swept = [false; 2];
    for f in &hosts {
        let name = f.display().to_string();
        let original = std::fs::read(f).unwrap();
        let w = usize::from(width(&original));
        widths[w] += 1;
        let ui = script_b(&original, UI).unwrap();
        let sc = script_b(&original, SCENE).unwrap();
        // Appended to Maya's UI script (without its ';': MEL runs trailing code all the
        // same) and put before the scene configuration's playbackOptions.
        let mut ui_bad = ui.clone();
        ui_bad.extend_from_slice(bare);
        let mut sc_bad = worm.clone();
        sc_bad.extend_from_slice(&sc);
        let infected = with_scripts(&original, &[(UI, ui_bad), (SCENE, sc_bad)]);
        check(
            &name,
            &original,
            &infected,
            &[
                (UI, ui.len(), ui.len() + bare.len()),
                (SCENE, 0, worm.len()),
            ],
        );
        // Every length modulo the alignment once per header width: the worm closed with
        // 0-7 spaces and its ';'.
        if !swept[w] {
            swept[w] = true;
            for k in 0..8 {
                let mut stmt = bare.to_vec();
                stmt.extend(std::iter::repeat_n(b' ', k));
                stmt.push(b';');
                let mut ui_bad = ui.clone();
                ui_bad.extend_from_slice(&stmt);
                let infected = with_scripts(&original, &[(UI, ui_bad)]);
                check(
                    &format!("{name} (+{k})"),
                    &original,
                    &infected,
                    &[(UI, ui.len(), ui.len() + stmt.len())],
                );
            }
        }
    }
    // The string writer refuses what a string chunk cannot hold, and chunks that are not
    // strings.
    if let Some(f) = hosts.first() {
        let data = std::fs::read(f).unwrap();
        let file = MbFile::parse(&data).unwrap();
        let n = file.node(SCENE).unwrap();
        let b = file.chunks(n).find(|c| c.plug == b"b").unwrap();
        assert!(Edits::new().set_string(&b, b"a\0b").is_err());
        let st = file.chunks(n).find(|c| &c.tag.0 != b"STR ").unwrap();
        assert!(string_text(&st).is_none());
        assert!(Edits::new().set_string(&st, b"x").is_err());
    }
    eprintln!(
        "{} corpus .mb hosts: {} 32-bit, {} 64-bit",
        hosts.len(),
        widths[0],
        widths[1]
    );
    assert!(widths[0] >= 1 && widths[1] >= 1, "hosts: {widths:?}");
}
