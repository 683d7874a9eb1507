//! `repath`: corpus scenes repathed and back give the original bytes; nothing outside path
//! values changes (statement by statement); Windows / POSIX / UNC rules; review values and
//! other strings stay; a .mb goes through the binary layer's string edits.

mod common;

use mayaio::ascii::Document;
use mayaio::jobs::deps::Registry;
use mayaio::jobs::repath::{repath_bytes, repath_into, repath_scene, sha256_hex, RepathReport};
use mayaio::scene::resolve::PathRules;

const MARK: &str = "/mayaio-repath-test/";

fn there() -> PathRules {
    let mut r = PathRules::default();
    r.add_regex("^(.+)$", &format!("{MARK}$1")).unwrap();
    r
}

fn back() -> PathRules {
    let mut r = PathRules::default();
    r.add_regex(&format!("^{}(.*)$", regex_escape(MARK)), "$1")
        .unwrap();
    r
}

fn regex_escape(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '/' || c == '-' {
                c.to_string()
            } else {
                format!("\\{c}")
            }
        })
        .collect()
}

/// The streamed forms give `repath_bytes`' bytes and hashes: without hashes (what
/// `repath -o` does when no JSON or log shows them: both stay empty) and with the output
/// hashed as it is written (here to nowhere, as the report-only JSON does).
fn streamed_agrees(bytes: &[u8], name: &str, rules: &PathRules, out: &[u8], r: &RepathReport) {
    let registry = Registry::builtin();
    let (scene, mut plain) =
        repath_scene(bytes.to_vec().into(), name, rules, &registry, false).unwrap();
    let mut written = Vec::new();
    scene.finish(Some(&mut written), &mut plain).unwrap();
    assert!(written == out, "{name}: the streamed bytes differ");
    assert_eq!(plain.changes, r.changes, "{name}");
    assert!(plain.sha256_before.is_empty() && plain.sha256_after.is_empty());
    let (scene, mut hashed) =
        repath_scene(bytes.to_vec().into(), name, rules, &registry, true).unwrap();
    scene.finish(None, &mut hashed).unwrap();
    assert_eq!(hashed.sha256_before, r.sha256_before, "{name}");
    assert_eq!(hashed.sha256_after, r.sha256_after, "{name}");
    // Committed to a file, the output hashed on a second thread meanwhile.
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("out.ma");
    let target = target.to_str().unwrap();
    let (scene, mut committed) =
        repath_scene(bytes.to_vec().into(), name, rules, &registry, true).unwrap();
    scene
        .commit(mayaio::io::create(target).unwrap(), &mut committed)
        .unwrap();
    assert!(
        std::fs::read(target).unwrap() == out,
        "{name}: the committed bytes differ"
    );
    assert_eq!(committed.sha256_after, r.sha256_after, "{name}");
    // Written while it is scanned (what `repath -o` and `--in-place` do), with and
    // without the hashes; `--in-place` writes only a file that changes.
    for (hashes, only_if_changed) in [(false, false), (true, false), (true, true)] {
        let target = dir
            .path()
            .join(format!("into-{hashes}-{only_if_changed}.ma"));
        let target = target.to_str().unwrap();
        let output = mayaio::io::create(target).unwrap();
        let into = repath_into(
            bytes.to_vec().into(),
            name,
            rules,
            &registry,
            hashes,
            output,
            only_if_changed,
        )
        .unwrap();
        assert_eq!(into.changes, r.changes, "{name}");
        assert_eq!(into.review, r.review, "{name}");
        assert_eq!(into.unchanged, r.unchanged, "{name}");
        assert_eq!(into.warnings, r.warnings, "{name}");
        if hashes {
            assert_eq!(into.sha256_before, r.sha256_before, "{name}");
            assert_eq!(into.sha256_after, r.sha256_after, "{name}");
        } else {
            assert!(into.sha256_before.is_empty() && into.sha256_after.is_empty());
        }
        match std::fs::read(target) {
            Ok(written) => assert!(
                written == out,
                "{name}: the bytes written while scanning differ"
            ),
            Err(_) => assert!(
                only_if_changed && r.changes.is_empty(),
                "{name}: not written"
            ),
        }
        if only_if_changed && r.changes.is_empty() {
            assert!(
                std::fs::metadata(target).is_err(),
                "{name}: written unchanged"
            );
        }
    }
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{name}: {leftovers:?}");
}

/// A codeset-1252 scene: a file node with `C:/ok/a.png`, `transforms` transform nodes,
/// then a file node with `late`.
fn large_scene(transforms: usize, late: &str) -> String {
    let mut text = String::from(
        "//Maya ASCII 2020 scene\n//Codeset: 1252\nrequires maya \"2020\";\n\
         createNode file -n \"early\";\n\tsetAttr \".ftn\" -type \"string\" \"C:/ok/a.png\";\n",
    );
    for i in 0..transforms {
        text.push_str(&format!("createNode transform -n \"t{i}\";\n"));
    }
    text.push_str(&format!(
        "createNode file -n \"late\";\n\tsetAttr \".ftn\" -type \"string\" \"{late}\";\n"
    ));
    text
}

/// A rule whose result the file's code page cannot hold fails the repath after the
/// writer has begun: neither the output nor its temporary file is left, and a file
/// replaced in place keeps its bytes.
#[test]
fn a_repath_failing_midway_leaves_no_output_and_no_temporary_file() {
    let registry = Registry::builtin();
    // Past a few of the writer's flush steps, so that it has written when the rule fails.
    let text = large_scene(400_000, "C:/bad/b.png");
    let mut rules = PathRules::default();
    rules.add_map("C:/ok=/mnt/ok").unwrap();
    rules.add_map("C:/bad=/mnt/\u{65e5}\u{672c}").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.ma");
    std::fs::write(&input, &text).unwrap();
    for (target, in_place) in [(dir.path().join("out.ma"), false), (input.clone(), true)] {
        let name = target.to_str().unwrap();
        let opener = mayaio::io::Opener::new();
        let data = opener.read(input.to_str().unwrap()).unwrap();
        let out = opener.create(name).unwrap();
        let e = repath_into(data, "in.ma", &rules, &registry, true, out, in_place).unwrap_err();
        assert!(e.to_string().contains("code page"), "{e}");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert_eq!(names, vec!["in.ma".to_string()], "{name}");
        assert!(std::fs::read(&input).unwrap() == text.as_bytes());
    }
}

/// A large scene (past the writer's flush steps, and large enough that the file it
/// replaces is held open across the rename and freed beside the directory's flush)
/// repathed in place from its memory map, and over an existing large output: the
/// document-edit path's bytes and hashes, and no temporary file left.
#[test]
fn a_large_repath_in_place_and_over_an_old_output_gives_the_document_bytes() {
    let registry = Registry::builtin();
    let text = large_scene(300_000, "C:/ok/b.png");
    let mut rules = PathRules::default();
    rules.add_map("C:/ok=/mnt/ok").unwrap();
    let (expected, r) =
        repath_bytes(text.clone().into_bytes().into(), "in.ma", &rules, &registry).unwrap();
    assert_eq!(r.changes.len(), 2);
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.ma");
    let old_output = dir.path().join("out.ma");
    std::fs::write(&input, &text).unwrap();
    std::fs::write(&old_output, &text).unwrap();
    for (target, in_place) in [(old_output.clone(), false), (input.clone(), true)] {
        let name = target.to_str().unwrap();
        let opener = mayaio::io::Opener::new();
        let data = opener.read(input.to_str().unwrap()).unwrap();
        let out = opener.create(name).unwrap();
        let into = repath_into(data, "in.ma", &rules, &registry, true, out, in_place).unwrap();
        assert_eq!(into.changes, r.changes, "{name}");
        assert_eq!(into.sha256_before, r.sha256_before, "{name}");
        assert_eq!(into.sha256_after, r.sha256_after, "{name}");
        assert!(
            std::fs::read(&target).unwrap() == expected,
            "{name}: bytes differ"
        );
        let mut names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        names.sort();
        assert_eq!(
            names,
            vec!["in.ma".to_string(), "out.ma".to_string()],
            "{name}"
        );
    }
}

#[test]
fn corpus_there_and_back_gives_the_original_bytes() {
    let Some(shared) = common::shared() else {
        return;
    };
    let corpus = shared.join("corpus");
    let registry = Registry::builtin();
    let (mut files, mut changed_files, mut changes) = (0, 0, 0);
    for dir in ["ma", "ma-anim", "mb-pairs"] {
        for f in common::files_with_suffix(&corpus.join(dir), &[".ma"]) {
            let Ok(bytes) = std::fs::read(&f) else {
                continue;
            };
            let name = f.to_string_lossy().into_owned();
            let Ok((out, r)) = repath_bytes(bytes.clone().into(), &name, &there(), &registry)
            else {
                continue;
            };
            files += 1;
            assert_eq!(r.sha256_before, sha256_hex(&bytes));
            assert_eq!(r.sha256_after, sha256_hex(&out));
            if r.changes.is_empty() {
                assert_eq!(out, bytes, "{name}: nothing to change, bytes changed");
                if files % 20 == 0 {
                    streamed_agrees(&bytes, &name, &there(), &out, &r);
                }
                continue;
            }
            streamed_agrees(&bytes, &name, &there(), &out, &r);
            changed_files += 1;
            changes += r.changes.len();
            // Statement by statement: only statements holding a path changed, and only by
            // the mark inside their strings.
            let a = Document::parse(bytes.clone()).unwrap();
            let b = Document::parse(out.clone()).unwrap();
            assert_eq!(a.len(), b.len(), "{name}");
            for (sa, sb) in a.statements().zip(b.statements()) {
                if sa.text() == sb.text() {
                    continue;
                }
                let tb = String::from_utf8_lossy(sb.text()).replace(MARK, "");
                assert_eq!(
                    tb.as_bytes(),
                    sa.text(),
                    "{name}: a statement changed outside its path values"
                );
            }
            assert_eq!(
                a.preamble(),
                b.preamble(),
                "{name}: header comments changed"
            );
            let (again, r2) = repath_bytes(out.into(), &name, &back(), &registry).unwrap();
            assert_eq!(r2.changes.len(), r.changes.len(), "{name}");
            assert!(again == bytes, "{name}: there and back differs");
        }
    }
    eprintln!("{files} scenes, {changed_files} with paths, {changes} values there and back");
    assert!(files >= 100 && changed_files >= 10 && changes >= 20);
}

#[test]
fn mb_string_edits_there_and_back() {
    let Some(shared) = common::shared() else {
        return;
    };
    let registry = Registry::builtin();
    let corpus = shared.join("corpus");
    let mut done = 0;
    for dir in ["mb", "mb-more", "mb-pairs"] {
        for f in common::files_with_suffix(&corpus.join(dir), &[".mb"]) {
            let bytes = std::fs::read(&f).unwrap();
            let name = f.to_string_lossy().into_owned();
            let Ok((out, r)) = repath_bytes(bytes.clone().into(), &name, &there(), &registry)
            else {
                continue;
            };
            assert_eq!(r.format, "mb");
            // Reference edits are read now: no warning says they are not (corpus .mb files
            // have no reference nodes, so none says anything of them).
            assert!(
                !r.warnings.iter().any(|w| w.contains("reference edits")),
                "{name}: {:?}",
                r.warnings
            );
            assert_eq!(r.sha256_before, sha256_hex(&bytes));
            assert_eq!(r.sha256_after, sha256_hex(&out));
            streamed_agrees(&bytes, &name, &there(), &out, &r);
            if r.changes.is_empty() {
                assert!(out == bytes);
                continue;
            }
            let (again, _) = repath_bytes(out.into(), &name, &back(), &registry).unwrap();
            assert!(again == bytes, "{name}: there and back differs");
            done += 1;
        }
    }
    eprintln!("{done} .mb files with path values there and back");
    assert!(done >= 1, "no .mb with a registry path value");
}

const SCENE: &str = r#"//Maya ASCII 2024 scene
//Codeset: UTF-8
file -rdi 1 -ns "a" -rfn "aRN" -typ "mayaAscii" "C:\\Proj\\assets\\a.ma";
file -r -ns "a" -rfn "aRN" -typ "mayaAscii" "C:\\Proj\\assets\\a.ma";
requires maya "2024";
createNode file -n "winTex";
	setAttr ".ftn" -type "string" "c:/PROJ/tex/a.png";
	setAttr ".cs" -type "string" "C:/Proj/not/a/path/attr.png";
createNode file -n "posixTex";
	setAttr ".ftn" -type "string" "/mnt/proj/tex/b.png";
createNode gpuCache -n "uncCache";
	setAttr ".cfn" -type "string" "\\\\server\\share\\cache\\g.abc";
createNode myPluginNode -n "plugin";
	setAttr ".data" -type "string" "C:/Proj/plugin/x.abc";
createNode transform -n "notes";
	setAttr ".nts" -type "string" "C:/Proj/readme.txt";
createNode reference -n "aRN";
	setAttr ".ed" -type "dataReferenceEdits" 
		"aRN"
		"aRN" 1
		2 "a:file1" "fileTextureName" " -type \"string\" \"C:/Proj/tex/edited.png\"";
// End of scene.ma
"#;

#[test]
fn windows_posix_unc_rules_change_only_path_values() {
    let registry = Registry::builtin();
    let mut rules = PathRules::default();
    rules.add_map("C:\\Proj=/mnt/proj").unwrap();
    rules.add_map("//server/share=/mnt/share").unwrap();
    rules.add_map("/mnt/proj/tex=/fast/tex").unwrap();
    let (out, r) =
        repath_bytes(SCENE.as_bytes().to_vec().into(), "s.ma", &rules, &registry).unwrap();
    let text = String::from_utf8(out).unwrap();
    let changed: Vec<(&str, &str)> = r
        .changes
        .iter()
        .map(|c| (c.before.as_str(), c.after.as_str()))
        .collect();
    assert!(changed.contains(&("C:\\Proj\\assets\\a.ma", "/mnt/proj/assets/a.ma")));
    assert!(changed.contains(&("c:/PROJ/tex/a.png", "/mnt/proj/tex/a.png")));
    assert!(changed.contains(&("/mnt/proj/tex/b.png", "/fast/tex/b.png")));
    assert!(changed.contains(&("\\\\server\\share\\cache\\g.abc", "/mnt/share/cache/g.abc")));
    assert!(changed.contains(&("C:/Proj/tex/edited.png", "/mnt/proj/tex/edited.png")));
    // Both the preload record and the reference, the edit inside its fragment.
    assert_eq!(text.matches("\"/mnt/proj/assets/a.ma\"").count(), 2);
    assert!(text.contains(r#"" -type \"string\" \"/mnt/proj/tex/edited.png\"""#));
    // Other strings stay; the review value is listed, not changed.
    assert!(text.contains("\"C:/Proj/not/a/path/attr.png\""));
    assert!(text.contains("\"C:/Proj/readme.txt\""));
    assert!(text.contains("\"C:/Proj/plugin/x.abc\""));
    assert_eq!(r.review.len(), 2, "{:?}", r.review);
    assert!(r
        .review
        .iter()
        .any(|v| v.would_be.as_deref() == Some("/mnt/proj/plugin/x.abc")));
    assert!(text.ends_with("// End of scene.ma\n"));
    // And back, with the destinations' own separators.
    let mut to_windows = PathRules::default();
    to_windows.add_map("/mnt/proj=P:\\proj").unwrap();
    let (win, _) = repath_bytes(text.into_bytes().into(), "s.ma", &to_windows, &registry).unwrap();
    let win = String::from_utf8(win).unwrap();
    assert!(win.contains(r#""P:\\proj\\assets\\a.ma""#), "{win}");
}
