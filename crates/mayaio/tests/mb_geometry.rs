//! Geometry data chunks of Maya binary scenes (`NRBC` nurbsCurve, `CMP#` componentList,
//! `binary::geometry`) against the `.ma` Maya saved of the same scene: every converted
//! geometry value of every pair equals the twin's value through our `.ma` reader, both
//! read straight from the chunk and after mb -> ma -> our `.ma` reader. Every geometry chunk
//! of every corpus `.mb` decodes or stays reported, never fails.

mod common;

use std::collections::HashMap;

use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::Value;
use mayaio::binary::file::NodeKind;
use mayaio::binary::value::{decode, ValueContext};
use mayaio::binary::{MbFile, TypeIds};
use mayaio::scene::Scene;

const GEOMETRY: [&[u8; 4]; 4] = [b"NRBC", b"NRBS", b"MESH", b"CMP#"];

/// Values by (node, attribute path) of a scene read by our `.ma` reader.
fn values(scene: &Scene) -> HashMap<(String, String), Value> {
    let mut out = HashMap::new();
    for n in scene.nodes() {
        for (_, r) in n.decoded() {
            if let Ok(s) = r {
                if let Some(v) = s.value {
                    out.insert((n.name(), s.plug.attribute_path()), v);
                }
            }
        }
    }
    out
}

#[derive(Default)]
struct Tally {
    converted: usize,
    equal: usize,
    equal_after_ma: usize,
    opaque: usize,
    mismatches: Vec<String>,
}

#[test]
fn geometry_values_equal_the_ma_twins() {
    let Some(shared) = common::shared() else {
        return;
    };
    let pairs = common::mb_pairs(&shared);
    assert!(pairs.len() >= 5, "{} pairs", pairs.len());
    let types = TypeIds::builtin();
    let mut total = Tally::default();
    for p in &pairs {
        let twin = Scene::read(p.with_extension("ma").to_str().unwrap()).unwrap();
        let theirs = values(&twin);
        let data = std::fs::read(p).unwrap();
        let mb = MbFile::parse(&data).unwrap();
        let (ma, _) = mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), types).unwrap();
        let back = values(&Scene::parse(ma).unwrap());
        let units = twin.units();
        let mut t = Tally::default();
        for n in mb.nodes.iter().filter(|n| n.kind == NodeKind::Created) {
            let ctx = ValueContext {
                schema: Schema::builtin(),
                node_type: mb.type_name(n, types),
                units: &units,
                encoding: twin.document().encoding(),
                ticks: mb.ticks_per_second(),
            };
            for c in mb.chunks(n) {
                if !GEOMETRY.contains(&&c.tag.0) {
                    continue;
                }
                let v = decode(&c, &ctx).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
                let Some(v) = v.filter(|v| !v.is_opaque()) else {
                    t.opaque += 1;
                    continue;
                };
                t.converted += 1;
                let key = (n.name_text(), c.plug_text());
                let ok = theirs.get(&key) == Some(&v);
                let ok_back = back.get(&key) == Some(&v);
                t.equal += usize::from(ok);
                t.equal_after_ma += usize::from(ok_back);
                if !ok || !ok_back {
                    t.mismatches.push(format!(
                        "{}.{} ({}): chunk {} / mb->ma {}",
                        key.0,
                        key.1,
                        v.type_name(),
                        if ok { "equal" } else { "DIFFERENT" },
                        if ok_back { "equal" } else { "DIFFERENT" },
                    ));
                }
            }
        }
        println!(
            "{}: geometry converted {} (equal to the .ma {}, after mb->ma {}), still reported {}",
            p.file_name().unwrap().to_string_lossy(),
            t.converted,
            t.equal,
            t.equal_after_ma,
            t.opaque
        );
        for m in &t.mismatches {
            println!("    {m}");
        }
        total.converted += t.converted;
        total.equal += t.equal;
        total.equal_after_ma += t.equal_after_ma;
        total.opaque += t.opaque;
        total.mismatches.extend(t.mismatches);
    }
    println!(
        "all pairs: geometry converted {}, equal {}, after mb->ma {}, still reported {}",
        total.converted, total.equal, total.equal_after_ma, total.opaque
    );
    assert!(total.mismatches.is_empty(), "{:#?}", total.mismatches);
    // rig_example_02: 4 curves, 5 component lists; rig_splineik: 1 curve.
    assert!(total.converted >= 8, "{}", total.converted);
}

/// Every geometry chunk of every corpus `.mb` (malware/ read only as bytes, here) decodes
/// to a value or stays opaque (reported by mb -> ma); none is an error.
#[test]
fn every_corpus_geometry_chunk_decodes_or_stays_reported() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    let types = TypeIds::builtin();
    let units = mayaio::units::Units::default();
    let mut by_kind: HashMap<String, (usize, usize)> = HashMap::new();
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let Ok(mb) = MbFile::parse(&data) else {
            continue;
        };
        for n in &mb.nodes {
            let ctx = ValueContext::new(Schema::builtin(), mb.type_name(n, types), &units);
            for c in mb.chunks(n) {
                if !GEOMETRY.contains(&&c.tag.0) {
                    continue;
                }
                let v = decode(&c, &ctx)
                    .unwrap_or_else(|e| panic!("{} {}: {e}", p.display(), c.plug_text()));
                let e = by_kind.entry(c.tag.text()).or_default();
                if v.is_some_and(|v| !v.is_opaque()) {
                    e.0 += 1;
                } else {
                    e.1 += 1;
                }
            }
        }
    }
    let mut kinds: Vec<_> = by_kind.into_iter().collect();
    kinds.sort();
    for (k, (done, opaque)) in &kinds {
        println!("{k}: {done} decoded, {opaque} still reported");
    }
    let decoded = |k: &str| kinds.iter().find(|(t, _)| t == k).map_or(0, |(_, c)| c.0);
    assert!(decoded("NRBC") >= 100, "{kinds:?}");
    assert!(decoded("CMP#") >= 50, "{kinds:?}");
}
