//! What mb -> ma still reports over the corpus `.mb` files (NOTES-mb.md "Phase 7r"): after
//! the last skipped values (Phase 7l) and the mesh normals and the foot-unit mesh (7r),
//! nothing but nodes of type ids the table does not name (`node type XXXXXXXX`, written as
//! `createNode unknown`: the Mayatomr ids of the 2008/2010 files, whose names no public
//! fact gives; NOTES-mb.md "Phase 7n"; `00115d51` is `aiStandardSurface` since the
//! `maya-requires` facts, "Phase 7q").
//! Every other class of skip is gone, and a new one fails here with its messages.

mod common;

use std::collections::BTreeMap;

use mayaio::ascii::schema::Schema;
use mayaio::binary::{MbFile, TypeIds};

#[test]
fn only_unknown_type_ids_are_left() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    let (mut values, mut unknown) = (0, 0);
    let mut others: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let mb = MbFile::parse(&data).unwrap();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let (_, report) =
            mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin()).unwrap();
        values += report.values;
        for (kind, n) in &report.skipped {
            if kind.starts_with("node type ") {
                unknown += n;
            } else {
                let messages = report
                    .problems
                    .iter()
                    .map(|d| format!("{name}: {}", d.message));
                others.entry(kind.clone()).or_default().extend(messages);
            }
        }
    }
    println!(
        "{} files, {values} values written; skipped: {unknown} nodes of unknown type ids, \
         nothing else",
        files.len()
    );
    assert!(values >= 70_000, "{values} values");
    assert!(others.is_empty(), "other skips: {others:#?}");
}
