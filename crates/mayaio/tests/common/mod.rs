//! Locating `../shared` for integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The shared test data folder, or `None` (with a message) when it is absent. Under
/// `MAYAIO_REQUIRE_SHARED=1` (CI) absence is a failure, not a skip.
pub fn shared() -> Option<PathBuf> {
    let dir = std::env::var_os("MAYAIO_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared"));
    if dir.join("corpus").is_dir() {
        return Some(dir);
    }
    let message = format!(
        "shared test data not found at {}; set MAYAIO_SHARED to the folder that holds corpus/ and vectors/",
        dir.display()
    );
    if std::env::var("MAYAIO_REQUIRE_SHARED").as_deref() == Ok("1") {
        panic!("{message}");
    }
    eprintln!("skipping: {message}");
    None
}

/// The `.mb` files of `corpus/mb-pairs` that have their `.ma` twin (the `.ma` Maya saved of
/// the same scene) beside them.
pub fn mb_pairs(shared: &std::path::Path) -> Vec<PathBuf> {
    files_with_suffix(&shared.join("corpus/mb-pairs"), &[".mb"])
        .into_iter()
        .filter(|p| p.with_extension("ma").is_file())
        .collect()
}

/// The Maya images (`FOR4 ... CIMG`, found by content) among the `.iff` files under `dir`;
/// fails unless there are at least `at_least`.
pub fn maya_images(dir: &std::path::Path, at_least: usize) -> Vec<PathBuf> {
    let files: Vec<PathBuf> = files_with_suffix(dir, &[".iff"])
        .into_iter()
        .filter(|p| {
            let b = std::fs::read(p).unwrap();
            b.len() >= 12 && &b[..4] == b"FOR4" && &b[8..12] == b"CIMG"
        })
        .collect();
    assert!(
        files.len() >= at_least,
        "expected the corpus' Maya images, found {files:?}"
    );
    files
}

/// Every file under `dir` (recursively) whose name ends with one of `suffixes`, sorted.
pub fn files_with_suffix(dir: &std::path::Path, suffixes: &[&str]) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for entry in entries.flatten() {
            let p = entry.path();
            if p.is_dir() {
                stack.push(p);
            } else if suffixes.iter().any(|s| {
                p.file_name()
                    .is_some_and(|n| n.to_string_lossy().ends_with(s))
            }) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}
