//! Maya's own word on type ids: since Maya 2014 every `PLUG` (requires) record of a `.mb`
//! header holds, after the plug-in name NUL, its version NUL and the `-nodeType`/`-dataType`
//! flags as MEL text NUL, one `type-name NUL id` pair (4-byte id) per node type the record's
//! `-nodeType` flags name (BackFaceCulling.mb, mtoa 3.1.2: `aiOptions 00115c00 ...
//! aiStandardSurface 00115d51`). Over every corpus `.mb` (malware/ read with our code only):
//! each pair is one of the record's `-nodeType` names, in their order, and the shipped type-id
//! table names each id the same (`examples/type_id_evidence/maya-requires.tsv` holds these
//! pairs as facts).

mod common;

use mayaio::binary::{MbFile, TypeIds};
use mayaio::iff::Tag;

/// A PLUG record's names and its (type name, type id) pairs.
type Plug = (Vec<String>, Vec<(String, [u8; 4])>);

/// The (name, id) pairs after a `PLUG` record's flags; `None` when the bytes after the
/// flags are not a whole number of pairs (then nothing is checked but the failure).
fn pairs(payload: &[u8]) -> Option<Plug> {
    let mut parts = payload.splitn(4, |&b| b == 0);
    let (_plugin, _version, flags) = (parts.next()?, parts.next()?, parts.next()?);
    let node_types: Vec<String> = String::from_utf8_lossy(flags)
        .split("-nodeType \"")
        .skip(1)
        .filter_map(|s| s.split('"').next().map(str::to_string))
        .collect();
    let mut rest = parts.next().unwrap_or_default();
    let mut out = Vec::new();
    loop {
        // Padding after the last pair is NULs.
        if rest.iter().all(|&b| b == 0) {
            break;
        }
        let nul = rest.iter().position(|&b| b == 0)?;
        let id: [u8; 4] = rest.get(nul + 1..nul + 5)?.try_into().ok()?;
        out.push((String::from_utf8_lossy(&rest[..nul]).into_owned(), id));
        rest = &rest[nul + 5..];
    }
    Some((node_types, out))
}

#[test]
fn requires_records_name_their_type_ids_as_the_table_does() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    let table = TypeIds::builtin();
    let (mut records, mut with_pairs, mut checked) = (0, 0, 0);
    let mut ids = std::collections::BTreeSet::new();
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let mb = MbFile::parse(&data).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        for (tag, payload, offset) in &mb.header.chunks {
            if &tag.0 != b"PLUG" {
                continue;
            }
            records += 1;
            let at = format!("{} PLUG at {offset}", p.display());
            let (node_types, got) = pairs(payload).unwrap_or_else(|| panic!("{at}: pairs"));
            if got.is_empty() {
                continue;
            }
            with_pairs += 1;
            let names: Vec<&str> = got.iter().map(|(n, _)| n.as_str()).collect();
            assert_eq!(names, node_types, "{at}: one pair per -nodeType, in order");
            for (name, id) in &got {
                assert_eq!(
                    table.name(Tag(*id)),
                    Some(name.as_str()),
                    "{at}: the file says {} is {name}",
                    Tag(*id)
                );
                ids.insert(*id);
                checked += 1;
            }
        }
    }
    eprintln!(
        "requires: {records} PLUG records, {with_pairs} with type ids, {checked} pairs, {} ids, all as the table names them",
        ids.len()
    );
    assert!(
        with_pairs >= 10 && ids.len() >= 11,
        "{with_pairs} records, {} ids",
        ids.len()
    );
}
