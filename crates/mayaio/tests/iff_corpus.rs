//! Every IFF-based file in the shared corpus walks, checks and round-trips.

mod common;

use mayaio::error::Severity;
use mayaio::iff;

fn iff_files() -> Option<Vec<std::path::PathBuf>> {
    let shared = common::shared()?;
    let corpus = shared.join("corpus");
    let mut files = common::files_with_suffix(&corpus.join("iff"), &[".iff"]);
    files.extend(common::files_with_suffix(&corpus.join("mb"), &[".mb"]));
    files.extend(common::files_with_suffix(&corpus.join("other"), &[".mcx"]));
    assert!(
        files.len() > 50,
        "expected the shared IFF corpus, found {} files",
        files.len()
    );
    Some(files)
}

/// OpenImageIO's deliberately broken files: structure problems that must be located.
const HOSTILE: &[&str] = &[
    "bad_rgba_chunk_size.iff",
    // KDE test file: the CAT declares 4 bytes fewer than its second FORM needs.
    "cat_ilbm.iff",
];

/// KDE's test files from the "sv5 rgx" writer: their FORM size is smaller than their
/// last chunk, so they are not valid IFF and must be reported, located.
fn is_malformed_rgx(name: &str) -> bool {
    name.starts_with("sv5_") && name.ends_with("_rgx.iff")
}

#[test]
fn every_corpus_file_checks_and_round_trips() {
    let Some(files) = iff_files() else { return };
    let mut valid = 0;
    let mut failures = Vec::new();
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let data = std::fs::read(path).unwrap();
        let report = iff::check(&data);
        let errors: Vec<_> = report
            .problems
            .iter()
            .filter(|p| p.severity == Severity::Error)
            .collect();
        eprintln!(
            "{name}: {} groups {} chunks {:?}",
            report.groups, report.chunks, report.problems
        );
        if HOSTILE.contains(&name.as_str()) || is_malformed_rgx(&name) {
            assert!(!errors.is_empty(), "{name}: hostile file passed the check");
            let e = iff::parse(&data).unwrap_err();
            assert!(
                e.location().is_some(),
                "{name}: error without location: {e}"
            );
            continue;
        }
        if !errors.is_empty() {
            failures.push(format!("{name}: {errors:?}"));
            continue;
        }
        let doc = iff::parse(&data).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(doc.to_bytes().unwrap(), data, "{name}: round trip differs");
        valid += 1;
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(valid >= 40, "only {valid} valid files");
}
