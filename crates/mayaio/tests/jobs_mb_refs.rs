//! `.mb` file references (`FREF` / `FRDI` records) and path attributes in `deps` and
//! `repath`: listed like `.ma` references, rewritten byte-exactly (every chunk outside the
//! edited records identical, there and back the original bytes).
//!
//! No Maya-written `.mb` with references is in the corpus: the fixtures are corpus `.mb`
//! files (a 32-bit and a 64-bit one) with reference groups inserted after the header,
//! through the binary layer's own block insert.

mod common;

use mayaio::binary::refs::{self, RefKind};
use mayaio::binary::{Edit, Edits, MbFile};
use mayaio::iff::{Tag, Width, Writer};
use mayaio::jobs::deps::{self, DepsOptions, Origin, Registry};
use mayaio::jobs::repath::repath_bytes;
use mayaio::scene::resolve::PathRules;

/// A reference group (`FREF` or `FRDI`) of `records` in the file's width.
fn group(width: Width, kind: &[u8; 4], records: &[Vec<u8>]) -> Vec<u8> {
    let form = match width {
        Width::Bits32 => Tag::new(b"FOR4"),
        Width::Bits64 => Tag::new(b"FOR8"),
    };
    let mut w = Writer::memory(width);
    w.begin_group(form, Tag::new(kind)).unwrap();
    for r in records {
        w.chunk(Tag::new(kind), r).unwrap();
    }
    w.end_group().unwrap();
    w.into_bytes().unwrap()
}

/// A reference record in the layout the public readers agree on: [depth], path, namespace,
/// two flag bytes (the second: deferred), reference node, options, file type, padding.
fn record(depth: Option<u32>, path: &str, ns: &str, deferred: bool, rfn: &str) -> Vec<u8> {
    let mut d = depth.map(|x| x.to_be_bytes().to_vec()).unwrap_or_default();
    for s in [path, ns] {
        d.extend_from_slice(s.as_bytes());
        d.push(0);
    }
    d.extend_from_slice(&[1, u8::from(deferred)]);
    d.extend_from_slice(rfn.as_bytes());
    d.extend_from_slice(b"\0\0mayaAscii\0");
    d.extend_from_slice(if depth.is_some() { &[0; 3] } else { &[0; 12] });
    d
}

fn u32be(x: u32) -> [u8; 4] {
    x.to_be_bytes()
}

/// The `REFE` chunk data of reference node `aRN`: a setAttr of a file node's texture
/// path, a lock, then an empty second section.
fn refe() -> Vec<u8> {
    let mut d = b"ed\0\x00aRN\0".to_vec();
    d.extend(u32be(1));
    d.extend_from_slice(b"aRN\0");
    d.extend(u32be(2));
    d.extend(u32be(2));
    for s in [
        "|a:file1",
        "fileTextureName",
        " -type \"string\" \"C:/proj/tex/wood \\\"1\\\".png\"",
    ] {
        d.extend_from_slice(s.as_bytes());
        d.push(0);
    }
    d.extend(u32be(8));
    d.extend_from_slice(b"|a:file1\0tx\0");
    d.extend(u32be(0));
    d
}

/// The `.ma` twin of what [`with_references`] adds: the oracle for deps.
const MA_TWIN: &str = concat!(
    "//Maya ASCII 2018 scene\n",
    "file -rdi 1 -ns \"a\" -dr 1 -rfn \"aRN\" -typ \"mayaAscii\" \"C:/proj/assets/a.ma\";\n",
    "file -rdi 2 -ns \"b\" -rfn \"a:bRN\" -typ \"mayaAscii\" \"C:/proj/assets/nested/b.mb\";\n",
    "file -r -ns \"a\" -dr 1 -rfn \"aRN\" -typ \"mayaAscii\" \"C:/proj/assets/a.ma\";\n",
    "requires maya \"2018\";\n",
    "createNode reference -n \"aRN\";\n",
    "\tsetAttr \".ed\" -type \"dataReferenceEdits\" \n\t\t\"aRN\"\n\t\t\"aRN\" 2\n",
    "\t\t2 \"|a:file1\" \"fileTextureName\" \" -type \\\"string\\\" \\\"C:/proj/tex/wood \\\\\\\"1\\\\\\\".png\\\"\"\n",
    "\t\t8 \"|a:file1\" \"tx\";\n",
);

/// `bytes` with a preload group (depth 1 and a nested depth 2), a reference group and a
/// reference node with edits before the first node group.
fn with_references(bytes: &[u8]) -> Vec<u8> {
    let file = MbFile::parse(bytes).unwrap();
    let first = file.nodes.first().expect("a node").offset;
    let width = file.width();
    let mut block = group(
        width,
        b"FRDI",
        &[
            record(Some(1), "C:/proj/assets/a.ma", "a", true, "aRN"),
            record(Some(2), "C:/proj/assets/nested/b.mb", "b", false, "a:bRN"),
        ],
    );
    block.extend(group(
        width,
        b"FREF",
        &[record(None, "C:/proj/assets/a.ma", "a", true, "aRN")],
    ));
    let form = match width {
        Width::Bits32 => Tag::new(b"FOR4"),
        Width::Bits64 => Tag::new(b"FOR8"),
    };
    let mut w = Writer::memory(width);
    w.begin_group(form, Tag::new(b"REFN")).unwrap();
    w.chunk(Tag::new(b"CREA"), b"\0aRN\0").unwrap();
    w.chunk(Tag::new(b"REFE"), &refe()).unwrap();
    w.end_group().unwrap();
    block.extend(w.into_bytes().unwrap());
    let mut edits = Edits::new();
    edits.push(Edit::Insert {
        before: first,
        block,
    });
    // The header's (and closing group's) INCL lists the top-level reference, as Maya
    // writes it: the path, then `(` (an empty list is `undef(`).
    for (tag, data, offset) in file.header.chunks.iter().chain(&file.trailer.chunks) {
        if *tag == Tag::INCL {
            assert_eq!(*data, b"undef(", "a corpus INCL other than undef(");
            edits.push(Edit::ReplaceData {
                chunk: *offset,
                data: INCL_THERE.to_vec(),
            });
        }
    }
    edits.apply(bytes).unwrap()
}

/// The fixtures' INCL data before and after the repath of [`repath_rewrites_mb_references_byte_exactly`].
const INCL_THERE: &[u8] = b"C:/proj/assets/a.ma(";
const INCL_BACK: &[u8] = b"/mnt/projects/show/assets/a.ma(";

/// The data of the header's and closing group's `INCL` chunks.
fn includes(bytes: &[u8]) -> Vec<Vec<u8>> {
    let file = MbFile::parse(bytes).unwrap();
    file.header
        .chunks
        .iter()
        .chain(&file.trailer.chunks)
        .filter(|(t, _, _)| *t == Tag::INCL)
        .map(|(_, d, _)| d.to_vec())
        .collect()
}

fn fixtures() -> Vec<(String, Vec<u8>)> {
    let Some(shared) = common::shared() else {
        return Vec::new();
    };
    let corpus = shared.join("corpus");
    let mut out = Vec::new();
    for rel in [
        "mb-pairs/cpcgskill+VirusKiller_240429/testfiles/normal.mb",
        "mb-more/alembic+alembic/prman/Tests/testdata/cube.mb",
    ] {
        let p = corpus.join(rel);
        let bytes = std::fs::read(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        out.push((rel.to_string(), with_references(&bytes)));
    }
    out
}

/// Every chunk of a file that is not a reference record, reference edit value or `INCL`
/// reference list: (tag, data), in file order.
fn other_chunks(bytes: &[u8]) -> Vec<(Tag, Vec<u8>)> {
    let doc = mayaio::iff::parse(bytes).unwrap();
    doc.iter()
        .filter(|n| !n.is_group() && &n.tag().0 != b"REFE" && n.tag() != Tag::INCL)
        .filter(|n| {
            !n.parent()
                .and_then(|p| p.type_tag())
                .is_some_and(|t| &t.0 == b"FREF" || &t.0 == b"FRDI")
        })
        .map(|n| (n.tag(), n.data().to_vec()))
        .collect()
}

#[test]
fn mb_references_are_read_in_both_widths() {
    let fx = fixtures();
    for (name, bytes) in &fx {
        let (recs, problems) = refs::references(bytes).unwrap();
        assert!(problems.is_empty(), "{name}: {problems:?}");
        assert_eq!(recs.len(), 3, "{name}");
        assert_eq!(recs[0].kind, RefKind::Preload);
        assert_eq!(recs[0].depth, Some(1));
        assert_eq!(recs[1].depth, Some(2));
        assert_eq!(recs[1].path_text(), "C:/proj/assets/nested/b.mb");
        assert_eq!(recs[2].kind, RefKind::Reference);
        assert_eq!(recs[2].path_text(), "C:/proj/assets/a.ma");
        assert_eq!(recs[2].namespace().as_deref(), Some("a"));
        assert_eq!(recs[2].node().as_deref(), Some("aRN"));
        assert_eq!(recs[2].deferred(), Some(true));
        assert_eq!(recs[1].node().as_deref(), Some("a:bRN"));
        assert_eq!(recs[1].deferred(), Some(false));
        assert_eq!(
            recs[2].fields(),
            vec![String::new(), "mayaAscii".to_string()]
        );
        // The reference node's edits.
        let file = MbFile::parse(bytes).unwrap();
        let edits = refs::reference_edits(&file);
        assert_eq!(edits.len(), 1, "{name}");
        assert!(edits[0].stopped.is_none(), "{:?}", edits[0].stopped);
        assert_eq!(edits[0].node, b"aRN");
        assert_eq!(edits[0].edits.len(), 2);
        let sets: Vec<_> = edits[0].set_attrs().collect();
        assert_eq!(
            (sets[0].1, sets[0].2),
            (&b"|a:file1"[..], &b"fileTextureName"[..])
        );
        // The rest of the file still reads as it did.
        MbFile::parse(bytes).unwrap();
    }
    if !fx.is_empty() {
        let widths: Vec<bool> = fx
            .iter()
            .map(|(_, b)| MbFile::parse(b).unwrap().is_64_bit())
            .collect();
        assert!(widths.contains(&true) && widths.contains(&false));
    }
}

#[test]
fn deps_lists_mb_references_like_ma_ones() {
    for (name, bytes) in fixtures() {
        let r = deps::deps_bytes(bytes, &DepsOptions::new()).unwrap();
        assert_eq!(r.format, "mb");
        let refs: Vec<_> = r
            .dependencies
            .iter()
            .filter(|d| d.place.origin == Origin::Reference)
            .collect();
        // The depth-1 preload record repeats the top-level reference: listed once, as
        // for a .ma's `file -rdi 1` records.
        assert_eq!(refs.len(), 2, "{name}: {refs:#?}");
        let top = refs.iter().find(|d| d.place.attr == "file -r").unwrap();
        assert_eq!(top.written, "C:/proj/assets/a.ma");
        assert_eq!((top.level, top.place.kind.as_str()), (0, "reference"));
        assert!(!top.exists && top.missing());
        let nested = refs.iter().find(|d| d.place.attr == "file -rdi").unwrap();
        assert_eq!(
            (nested.level, nested.written.as_str()),
            (2, "C:/proj/assets/nested/b.mb")
        );
        assert!(r.missing >= 2);
    }
}

/// The reference and reference-edit dependencies of a deps report, as compared between
/// a `.mb` and its `.ma` twin (every JSON field but the line).
fn reference_deps(r: &deps::DepsReport) -> Vec<String> {
    let mut v: Vec<String> = r
        .dependencies
        .iter()
        .filter(|d| matches!(d.place.origin, Origin::Reference | Origin::ReferenceEdit))
        .map(|d| {
            let mut d = d.clone();
            d.place.line = 0;
            serde_json::to_string(&d).unwrap()
        })
        .collect();
    v.sort();
    v
}

#[test]
fn deps_of_mb_references_and_edits_equal_the_ma_form() {
    let ma = deps::deps_bytes(MA_TWIN.as_bytes().to_vec(), &DepsOptions::new()).unwrap();
    let expect = reference_deps(&ma);
    assert_eq!(expect.len(), 3, "{expect:#?}");
    assert!(expect.iter().any(|d| d.contains("wood")), "{expect:#?}");
    for (name, bytes) in fixtures() {
        let r = deps::deps_bytes(bytes, &DepsOptions::new()).unwrap();
        assert_eq!(reference_deps(&r), expect, "{name}");
        assert!(
            !r.warnings.iter().any(|w| w.contains("not read")),
            "{name}: {:?}",
            r.warnings
        );
    }
}

#[test]
fn an_unconfirmed_edit_kind_is_reported_and_kept() {
    for (name, bytes) in fixtures() {
        // The lock edit (kind 8) made a kind 3 one, whose layout the readers disagree on.
        let file = MbFile::parse(&bytes).unwrap();
        let e = &refs::reference_edits(&file)[0];
        let lock = e.edits[1].strings[0].start - 4;
        let mut data = e.data.to_vec();
        data[lock..lock + 4].copy_from_slice(&u32be(3));
        let mut edits = Edits::new();
        edits.push(Edit::ReplaceData {
            chunk: e.chunk,
            data,
        });
        let changed = edits.apply(&bytes).unwrap();
        let r = deps::deps_bytes(changed.clone(), &DepsOptions::new()).unwrap();
        assert!(
            r.warnings
                .iter()
                .any(|w| w.contains("kind 3") && w.contains("not read")),
            "{name}: {:?}",
            r.warnings
        );
        // The setAttr edit before it is still listed, and repathed.
        let mut rules = PathRules::default();
        rules.add_map("C:/proj=/p").unwrap();
        let (_, rr) = repath_bytes(changed.into(), &name, &rules, &Registry::builtin()).unwrap();
        assert!(rr
            .changes
            .iter()
            .any(|c| c.place.origin == Origin::ReferenceEdit));
        assert!(rr.warnings.iter().any(|w| w.contains("not repathed")));
    }
}

#[test]
fn repath_rewrites_mb_references_byte_exactly() {
    let registry = Registry::builtin();
    let mut there = PathRules::default();
    there.add_map("C:/proj=/mnt/projects/show").unwrap();
    let mut back = PathRules::default();
    back.add_map("/mnt/projects/show=C:/proj").unwrap();
    for (name, bytes) in fixtures() {
        let (out, r) = repath_bytes(bytes.clone().into(), &name, &there, &registry).unwrap();
        let refs_changed: Vec<_> = r
            .changes
            .iter()
            .filter(|c| c.place.origin == Origin::Reference)
            .collect();
        assert_eq!(refs_changed.len(), 3, "{name}: {:#?}", r.changes);
        assert_eq!(r.changes.len(), 4, "{name}: {:#?}", r.changes);
        assert!(refs_changed
            .iter()
            .all(|c| c.after.starts_with("/mnt/projects/show/assets/")));
        assert_ne!(r.sha256_before, r.sha256_after);
        // Read back: the new paths, the records' other bytes, every other chunk as it was.
        let (recs, _) = refs::references(&out).unwrap();
        let paths: Vec<String> = recs.iter().map(|x| x.path_text()).collect();
        assert_eq!(
            paths,
            [
                "/mnt/projects/show/assets/a.ma",
                "/mnt/projects/show/assets/nested/b.mb",
                "/mnt/projects/show/assets/a.ma"
            ]
        );
        assert_eq!(
            recs[2].fields(),
            vec![String::new(), "mayaAscii".to_string()]
        );
        assert_eq!(recs[2].node().as_deref(), Some("aRN"));
        assert_eq!(recs[1].depth, Some(2));
        // The reference edit's path, re-quoted inside its value text; nothing else of the
        // value changed.
        let edit_changes: Vec<_> = r
            .changes
            .iter()
            .filter(|c| c.place.origin == Origin::ReferenceEdit)
            .collect();
        assert_eq!(edit_changes.len(), 1, "{name}: {:#?}", r.changes);
        assert_eq!(edit_changes[0].before, "C:/proj/tex/wood \"1\".png");
        assert_eq!(
            edit_changes[0].after,
            "/mnt/projects/show/tex/wood \"1\".png"
        );
        let file = MbFile::parse(&out).unwrap();
        let edits = refs::reference_edits(&file);
        let (_, _, _, value) = edits[0].set_attrs().next().unwrap();
        assert_eq!(
            value,
            &b" -type \"string\" \"/mnt/projects/show/tex/wood \\\"1\\\".png\""[..]
        );
        assert_eq!(edits[0].edits.len(), 2);
        assert!(
            !r.warnings.iter().any(|w| w.contains("not read")),
            "{:?}",
            r.warnings
        );
        assert!(
            other_chunks(&out) == other_chunks(&bytes),
            "{name}: a chunk outside the records changed"
        );
        // The INCL reference lists follow the reference (the header's, and the closing
        // group's where the file has one).
        let incl = includes(&out);
        assert!(!incl.is_empty(), "{name}: no INCL chunk");
        assert!(incl.iter().all(|d| d == INCL_BACK), "{name}: {incl:?}");
        assert_eq!(r.include_entries, incl.len(), "{name}");
        assert!(includes(&bytes).iter().all(|d| d == INCL_THERE));
        let a = MbFile::parse(&bytes).unwrap();
        let b = MbFile::parse(&out).unwrap();
        assert_eq!(a.nodes.len(), b.nodes.len());
        assert_eq!(a.connections.len(), b.connections.len());
        // There and back: the original bytes.
        let (again, r2) = repath_bytes(out.into(), &name, &back, &registry).unwrap();
        assert!(again == bytes, "{name}: there and back differs");
        assert_eq!(r2.sha256_after, r.sha256_before);
    }
}

#[test]
fn mb_path_attributes_of_untyped_nodes_are_registry_attributes() {
    let Some(shared) = common::shared() else {
        return;
    };
    let corpus = shared.join("corpus");
    let options = DepsOptions::new();
    let mut typed = 0;
    let mut mb_files = 0;
    for dir in ["mb", "mb-more", "mb-pairs"] {
        for f in common::files_with_suffix(&corpus.join(dir), &[".mb"]) {
            let name = f.to_string_lossy().into_owned();
            let mut listings = deps::Listings::default();
            let Ok(r) = deps::deps_file(&mayaio::io::Opener::new(), &name, &options, &mut listings)
            else {
                continue;
            };
            mb_files += 1;
            for d in &r.dependencies {
                // A file node's texture path is a texture, never "review".
                if d.place.plug.ends_with("ftn") || d.place.plug.ends_with("fileTextureName") {
                    assert_eq!(d.place.origin, Origin::Attribute, "{name}: {d:#?}");
                    assert_eq!(d.place.node_type.as_deref(), Some("file"));
                    assert_eq!(d.place.kind, "texture");
                    typed += 1;
                }
            }
        }
    }
    eprintln!("{mb_files} .mb files, {typed} file-node texture paths typed");
    assert!(mb_files >= 20 && typed >= 5);
}
