//! One edit, two faces in Rust: the library's `Scene::set_value` and the `mayaio set`
//! binary write the same bytes over corpus scenes (the Python face is compared with the
//! CLI in tests/test_scene_faces.py, with the same table of edits).

#[path = "../../mayaio/tests/common/mod.rs"]
mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use mayaio::scene::{Origin, Scene, SetOptions, ValueInput};

/// (attribute, words, internal units)
const EDITS: &[(&str, &[&str], bool)] = &[
    ("ro", &["xzy"], false),
    ("rotateOrder", &["2"], false),
    ("t", &["1", "2.5", "-3"], false),
    ("v", &["off"], false),
    ("rx", &["1.5707963267948966"], true),
    ("sx", &["0.25"], false),
];

/// The same sample as the Python test: small scenes, about 12 spread over the corpus.
fn sample(shared: &Path) -> Vec<PathBuf> {
    let files = common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]);
    let small: Vec<PathBuf> = files
        .into_iter()
        .filter(|f| {
            let n = std::fs::metadata(f).map(|m| m.len()).unwrap_or(0);
            2_000 < n && n < 400_000
        })
        .collect();
    assert!(small.len() >= 20);
    let step = (small.len() / 12).max(1);
    small.into_iter().step_by(step).take(12).collect()
}

#[test]
fn library_and_cli_write_the_same_bytes() {
    let Some(shared) = common::shared() else {
        return;
    };
    let tmp = std::env::temp_dir().join(format!("mayaio-set-faces-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let out = tmp.join("cli.ma");
    let mut compared = 0;
    for src in sample(&shared) {
        let name = src.to_string_lossy().into_owned();
        let scene = Scene::read(&name).unwrap();
        let Some(node) = scene
            .ls(Some("transform"), None)
            .into_iter()
            .find(|n| n.origin() == Origin::Created && !n.is_locked())
            .map(|n| n.path())
        else {
            continue;
        };
        for &(attr, words, internal) in EDITS {
            let mut cmd = Command::new(env!("CARGO_BIN_EXE_mayaio"));
            cmd.arg("set")
                .arg(&src)
                .arg(format!("{node}.{attr}"))
                .args(words)
                .arg("-o")
                .arg(&out);
            if internal {
                cmd.arg("--internal");
            }
            let r = cmd.output().unwrap();
            assert!(
                r.status.success(),
                "{name} {attr}: {}",
                String::from_utf8_lossy(&r.stderr)
            );
            let mut s = Scene::read(&name).unwrap();
            let options = SetOptions {
                internal,
                ..SetOptions::default()
            };
            s.set_value(
                &node,
                attr,
                &ValueInput::words(words.iter().copied()),
                &options,
            )
            .unwrap();
            assert!(
                s.to_bytes() == std::fs::read(&out).unwrap(),
                "{name} {attr}"
            );
            compared += 1;
        }
    }
    std::fs::remove_dir_all(&tmp).ok();
    assert!(compared >= 30, "{compared}");
}
