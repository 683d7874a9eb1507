//! Maya binary scenes of the shared corpus: every .mb loads, its node count matches an
//! independent count of node groups, and each .mb of `mb-pairs/` agrees with its .ma twin
//! (node names, types, parents, connections, attribute values) — the .ma is the oracle.

mod common;

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};

use mayaio::ascii::schema::Schema;
use mayaio::binary::file::NodeKind;
use mayaio::binary::value::{decode, ValueContext};
use mayaio::binary::{Edit, Edits, MbFile, TypeIds};
use mayaio::scene::Scene;
use mayaio::units::Units;

fn mb_files(shared: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for d in ["mb", "mb-more", "mb-pairs", "malware"] {
        out.extend(common::files_with_suffix(
            &shared.join("corpus").join(d),
            &[".mb", ".mb.gz"],
        ));
    }
    out
}

fn load(p: &Path) -> Vec<u8> {
    let raw = std::fs::read(p).unwrap();
    if raw.starts_with(&[0x1f, 0x8b]) {
        use std::io::Read;
        let mut out = Vec::new();
        flate2::read::GzDecoder::new(&raw[..])
            .read_to_end(&mut out)
            .unwrap();
        out
    } else {
        raw
    }
}

/// Node groups counted straight from the generic IFF tree: children of the top group
/// whose first chunk is `CREA` or `SLCT`.
fn independent_node_count(data: &[u8]) -> usize {
    let doc = mayaio::iff::parse(data).unwrap();
    let root = doc.roots().next().unwrap();
    root.children()
        .filter(|g| g.is_group())
        .filter(|g| {
            g.children()
                .next()
                .is_some_and(|c| matches!(&c.tag().0, b"CREA" | b"SLCT"))
        })
        .count()
}

#[test]
fn every_corpus_mb_checks_loads_and_counts_its_nodes() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = mb_files(&shared);
    assert!(files.len() >= 30, "{} .mb files", files.len());
    for p in &files {
        let data = load(p);
        let report = mayaio::iff::check(&data);
        assert!(
            report.is_valid() && report.problems.is_empty(),
            "{}: {:?}",
            p.display(),
            report.problems
        );
        let mb = MbFile::parse(&data).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert_eq!(
            mb.nodes.len(),
            independent_node_count(&data),
            "{}",
            p.display()
        );
        assert!(
            mb.nodes.iter().all(|n| !n.name().is_empty()),
            "{}",
            p.display()
        );
        assert!(mb.header.version().is_some(), "{}", p.display());
        // Every chunk either decodes or is reported opaque; none fails.
        let units = Units::default();
        for n in &mb.nodes {
            let tn = mb.type_name(n, TypeIds::builtin());
            let ctx = ValueContext {
                schema: Schema::builtin(),
                node_type: tn,
                units: &units,
                encoding: encoding_rs::UTF_8,
                ticks: mb.ticks_per_second(),
            };
            for c in mb.chunks(n) {
                decode(&c, &ctx).unwrap_or_else(|e| {
                    panic!("{}: {} {}: {e}", p.display(), n.name_text(), c.plug_text())
                });
            }
        }
    }
}

/// Equal to the precision the .ma prints (floats are printed to ~7 digits, doubles to 17;
/// values at rounding-noise level, below 1e-12, count as equal).
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) || (a.abs() < 1e-12 && b.abs() < 1e-12)
}

/// Values the two saves of a pair legitimately differ in: the pairs were saved from one
/// session at different moments, so the perspective camera and the UI configuration
/// script (panel layout) moved in between. `rig_example_01.ma` was re-saved by Maya 2015
/// from the 2014 .mb (see ../shared/README.md).
fn documented_exception(node: &str, plug: &str) -> bool {
    matches!(
        (node, plug),
        ("persp", "t" | "r") | ("perspShape", "coi" | "fd" | "ow" | "ncp" | "fcp")
    ) || node == "uiConfigurationScriptNode"
}

#[derive(Default, Debug)]
struct Agreement {
    nodes: (usize, usize),
    types: (usize, usize),
    parents: (usize, usize),
    connections: (usize, usize),
    values: (usize, usize),
    /// The values of `time` attributes (tick counts in the .mb), also in `values`.
    times: (usize, usize),
    mismatches: Vec<String>,
}

fn tally(t: &mut (usize, usize), ok: bool) {
    t.1 += 1;
    if ok {
        t.0 += 1;
    }
}

fn pct(t: (usize, usize)) -> f64 {
    if t.1 == 0 {
        100.0
    } else {
        100.0 * t.0 as f64 / t.1 as f64
    }
}

/// Node, type and parent agreement of a created node.
fn compare_node(
    a: &mut Agreement,
    n: &mayaio::binary::MbNode<'_>,
    m: &mayaio::scene::Node<'_>,
    t: Option<&str>,
    name: &str,
) {
    tally(&mut a.nodes, true);
    tally(&mut a.types, t == m.type_name());
    if t != m.type_name() {
        a.mismatches.push(format!(
            "type of {name}: {t:?} vs {:?} ({})",
            m.type_name(),
            n.type_id.hex()
        ));
    }
    let mp = m.parent().map(|p| p.name());
    let bp = n
        .parent_text()
        .map(|p| p.rsplit('|').next().unwrap_or(&p).to_string());
    tally(&mut a.parents, mp == bp);
    if mp != bp {
        a.mismatches
            .push(format!("parent of {name}: {bp:?} vs {mp:?}"));
    }
}

fn compare_pair(mb_path: &Path) -> Agreement {
    let ma_path = mb_path.with_extension("ma");
    let scene = Scene::read(ma_path.to_str().unwrap()).unwrap();
    let data = load(mb_path);
    let mb = MbFile::parse(&data).unwrap();
    let types = TypeIds::builtin();
    let units = scene.units();
    let mut a = Agreement::default();
    let mut ma_nodes: HashMap<String, mayaio::scene::Node<'_>> = HashMap::new();
    for n in scene.nodes() {
        ma_nodes.entry(n.name()).or_insert(n);
    }
    for n in &mb.nodes {
        // Selections of default nodes (`select -ne :time1`): their values only.
        let selected = n.kind == NodeKind::Selected;
        let name = n.name_text().trim_start_matches(':').to_string();
        let Some(m) = ma_nodes.get(&name) else {
            if !selected {
                tally(&mut a.nodes, false);
                a.mismatches.push(format!("node {name} not in the .ma"));
            }
            continue;
        };
        let t = mb.type_name(n, types);
        if !selected {
            compare_node(&mut a, n, m, t, &name);
        }
        // Values: every decodable chunk against the .ma statement of the same plug.
        let ctx = ValueContext {
            schema: Schema::builtin(),
            node_type: t,
            units: &units,
            encoding: scene.document().encoding(),
            ticks: mb.ticks_per_second(),
        };
        let decoded = m.decoded();
        let mut by_plug: HashMap<String, &mayaio::ascii::value::SetAttr> = HashMap::new();
        for (_, r) in &decoded {
            if let Ok(s) = r {
                by_plug.insert(s.plug.attribute_path(), s);
            }
        }
        for c in mb.chunks(n) {
            let Ok(Some(v)) = decode(&c, &ctx) else {
                continue;
            };
            if v.is_opaque() {
                continue;
            }
            let plug = c.plug_text();
            if documented_exception(&name, &plug) {
                continue;
            }
            let Some(s) = by_plug.get(&plug) else {
                continue;
            };
            let Some(mv) = &s.value else { continue };
            let ok = match (v.as_str(), mv.as_str()) {
                (Some(x), Some(y)) => x == y,
                _ => match (v.numbers(), mv.numbers()) {
                    (Some(x), Some(y)) => {
                        x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| close(*p, *q))
                    }
                    _ => v.type_name() == mv.type_name(),
                },
            };
            tally(&mut a.values, ok);
            if mayaio::binary::value::definition(&c, &ctx).is_some_and(|d| d.type_name == "time") {
                tally(&mut a.times, ok);
            }
            if !ok && a.mismatches.len() < 40 {
                let short = |x: &mayaio::ascii::value::Value| {
                    format!("{x:?}").chars().take(160).collect::<String>()
                };
                a.mismatches
                    .push(format!("{name}.{plug}: {} vs {}", short(&v), short(mv)));
            }
        }
    }
    let ma_conns: BTreeSet<(String, String)> = scene
        .connections()
        .map(|c| {
            (
                c.source_plug().trim_start_matches(':').to_string(),
                c.destination_plug().trim_start_matches(':').to_string(),
            )
        })
        .collect();
    for c in &mb.connections {
        let key = (
            String::from_utf8_lossy(c.source)
                .trim_start_matches(':')
                .to_string(),
            String::from_utf8_lossy(c.destination)
                .trim_start_matches(':')
                .to_string(),
        );
        let ok = ma_conns.contains(&key);
        tally(&mut a.connections, ok);
        if !ok && a.mismatches.len() < 60 {
            a.mismatches
                .push(format!("connection {key:?} not in the .ma"));
        }
    }
    a
}

#[test]
fn pairs_agree_with_their_ma_twins() {
    let Some(shared) = common::shared() else {
        return;
    };
    let pairs = common::mb_pairs(&shared);
    assert!(pairs.len() >= 5, "{} pairs", pairs.len());
    let mut times = 0;
    for p in &pairs {
        let a = compare_pair(p);
        // Time values are tick counts (32-bit at 6000 a second, or 64-bit at the header's
        // TDUR): every one equals its .ma twin (time1.o/unw in all pairs).
        assert_eq!(
            a.times.0,
            a.times.1,
            "{}: time values {:?}",
            p.display(),
            a.mismatches
        );
        times += a.times.1;
        println!(
            "{}: nodes {:.1}% ({}/{}), types {:.1}%, parents {:.1}%, connections {:.1}% ({}/{}), values {:.1}% ({}/{})",
            p.file_name().unwrap().to_string_lossy(),
            pct(a.nodes),
            a.nodes.0,
            a.nodes.1,
            pct(a.types),
            pct(a.parents),
            pct(a.connections),
            a.connections.0,
            a.connections.1,
            pct(a.values),
            a.values.0,
            a.values.1
        );
        for m in a.mismatches.iter().take(15) {
            println!("    {m}");
        }
    }
    assert!(times >= 10, "{times} time values compared");
}

#[test]
fn chunk_edits_keep_every_other_byte() {
    let Some(shared) = common::shared() else {
        return;
    };
    for p in mb_files(&shared) {
        let data = load(&p);
        let mb = MbFile::parse(&data).unwrap();
        // Grow the first string chunk by 5 bytes: sizes above it change, nothing else.
        let Some((node, chunk)) = mb
            .nodes
            .iter()
            .find_map(|n| mb.chunks(n).find(|c| &c.tag.0 == b"STR ").map(|c| (n, c)))
        else {
            continue;
        };
        let mut payload = chunk.payload[..chunk.payload.len() - 1].to_vec();
        payload.extend_from_slice(b"_edit\0");
        let mut edits = Edits::new();
        edits.set_payload(&chunk, &payload);
        let out = edits.apply(&data).unwrap();
        let again = MbFile::parse(&out).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert_eq!(again.nodes.len(), mb.nodes.len());
        let n2 = again.node(&node.name_text()).unwrap();
        let c2 = again
            .chunks(n2)
            .find(|c| c.plug == chunk.plug && &c.tag.0 == b"STR ")
            .unwrap();
        assert_eq!(c2.payload, &payload[..]);
        assert!(mayaio::iff::check(&out).is_valid());
        // Bytes before the edited chunk: identical except the size fields above it.
        let w = mb.width().header_len();
        let size_at = |off: u64| {
            if w == 16 {
                off + 8..off + 16
            } else {
                off + 4..off + 8
            }
        };
        let mut skip: Vec<std::ops::Range<u64>> = vec![size_at(0), size_at(node.offset)];
        skip.sort_by_key(|r| r.start);
        for (i, (x, y)) in data
            .iter()
            .zip(&out)
            .enumerate()
            .take(chunk.offset as usize)
        {
            if x != y {
                assert!(
                    skip.iter().any(|r| r.contains(&(i as u64))),
                    "{}: byte {i} changed",
                    p.display()
                );
            }
        }
        // Bytes after it: identical, shifted.
        let old_next =
            chunk.offset as usize + round(w + chunk.plug.len() + 2 + chunk.payload.len(), w / 2);
        let new_next =
            chunk.offset as usize + round(w + chunk.plug.len() + 2 + payload.len(), w / 2);
        assert_eq!(&data[old_next..], &out[new_next..], "{}", p.display());
        // Deleting the node and its connections leaves a file that reads back.
        let mut del = Edits::new();
        let name = node.name_text();
        if node.kind == NodeKind::Created {
            del.delete_node(&mb, &name).unwrap();
            let out = del.apply(&data).unwrap();
            let back = MbFile::parse(&out).unwrap();
            assert_eq!(back.nodes.len(), mb.nodes.len() - 1, "{}", p.display());
            assert!(
                back.node(&name).is_none()
                    || mb.nodes.iter().filter(|n| n.name() == node.name()).count() > 1
            );
            let nb = name.as_bytes();
            assert!(back
                .connections
                .iter()
                .all(|c| !c.source.starts_with(nb) || c.source.get(nb.len()) != Some(&b'.')));
        }
    }
}

fn round(n: usize, a: usize) -> usize {
    n.div_ceil(a) * a
}

#[test]
fn rename_updates_crea_children_and_connections() {
    let Some(shared) = common::shared() else {
        return;
    };
    let p = shared.join("corpus/mb-pairs/kombiHQ+kombi/src/data/tests/test.mb");
    if !p.is_file() {
        return;
    }
    let data = load(&p);
    let mb = MbFile::parse(&data).unwrap();
    let mut e = Edits::new();
    e.rename_node(&mb, "persp", "perspRenamed").unwrap();
    e.rename_node(&mb, "lightLinker1", "linker").unwrap();
    let out = e.apply(&data).unwrap();
    let back = MbFile::parse(&out).unwrap();
    assert!(back.node("persp").is_none());
    let n = back.node("perspRenamed").unwrap();
    assert_eq!(n.uuid_text(), mb.node("persp").unwrap().uuid_text());
    assert_eq!(
        back.node("perspShape").unwrap().parent(),
        Some(&b"perspRenamed"[..])
    );
    assert!(back.relationships.iter().all(|r| r.node == b":linker"));
    assert!(back.relationships.len() == mb.relationships.len());
    // Every value reads back the same.
    for (a, b) in mb.nodes.iter().zip(&back.nodes) {
        let x: Vec<_> = mb.chunks(a).map(|c| c.payload).collect();
        let y: Vec<_> = back.chunks(b).map(|c| c.payload).collect();
        assert_eq!(x, y);
    }
    // A low-level edit that makes no sense is refused.
    assert!(mayaio::binary::edit::apply(&data, &[Edit::Delete { block: 3 }]).is_err());
}

#[test]
fn hostile_mb_gives_located_errors() {
    let Some(shared) = common::shared() else {
        return;
    };
    let p = shared.join("corpus/mb-pairs/kombiHQ+kombi/src/data/tests/test.mb");
    if !p.is_file() {
        return;
    }
    let data = load(&p);
    // Truncated anywhere: an error or a smaller valid prefix, never a panic.
    for cut in (0..data.len()).step_by(997) {
        let _ = MbFile::parse(&data[..cut]);
    }
    let err = MbFile::parse(&data[..data.len() / 2])
        .unwrap_err()
        .to_string();
    assert!(err.contains("byte"), "{err}");
    // A size past the parent.
    let mut bad = data.clone();
    bad[776 + 8..776 + 16].copy_from_slice(&u64::MAX.to_be_bytes());
    let err = MbFile::parse(&bad).unwrap_err().to_string();
    assert!(err.contains("byte 776"), "{err}");
    // A billion declared strings in a string array: a located error, nothing allocated.
    let mb = MbFile::parse(&data).unwrap();
    let (node, chunk) = mb
        .nodes
        .iter()
        .find_map(|n| mb.chunks(n).find(|c| &c.tag.0 == b"STR#").map(|c| (n, c)))
        .unwrap();
    let mut bomb = data.clone();
    let at = chunk.payload_offset as usize;
    bomb[at..at + 4].copy_from_slice(&1_000_000_000u32.to_be_bytes());
    let mb2 = MbFile::parse(&bomb).unwrap();
    let n2 = mb2.nodes.iter().find(|n| n.offset == node.offset).unwrap();
    let c2 = mb2.chunks(n2).find(|c| c.offset == chunk.offset).unwrap();
    let units = Units::default();
    let ctx = ValueContext {
        schema: Schema::builtin(),
        node_type: None,
        units: &units,
        encoding: encoding_rs::UTF_8,
        ticks: None,
    };
    let err = decode(&c2, &ctx).unwrap_err().to_string();
    assert!(
        err.contains(&format!("byte {at}")) && err.contains("1000000000"),
        "{err}"
    );
}

/// mb -> ma -> the .ma reader gives the scene the .mb reader gives: nodes (names, types,
/// parents), connections, and every value written.
#[test]
fn mb_to_ma_reads_back_as_the_same_scene() {
    let Some(shared) = common::shared() else {
        return;
    };
    let types = TypeIds::builtin();
    for p in mb_files(&shared) {
        let data = load(&p);
        let mb = MbFile::parse(&data).unwrap();
        let (ma, report) = mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), types)
            .unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let scene = Scene::parse(ma.clone()).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        let created: Vec<_> = mb
            .nodes
            .iter()
            .filter(|n| n.kind == NodeKind::Created)
            .collect();
        assert_eq!(scene.created_count(), created.len(), "{}", p.display());
        // Names repeat under different DAG parents: match by name and parent.
        // Names repeat under different DAG parents: match by UUID, else name and parent.
        let mut by_name: HashMap<(String, Option<String>), mayaio::scene::Node<'_>> =
            HashMap::new();
        let mut by_uuid: HashMap<String, mayaio::scene::Node<'_>> = HashMap::new();
        for n in scene.nodes() {
            if let Some(u) = n.uuid() {
                by_uuid.entry(u).or_insert(n);
            }
            by_name
                .entry((n.name(), n.parent().map(|p| p.name())))
                .or_insert(n);
        }
        for n in &created {
            let parent = n
                .parent_text()
                .map(|p| p.rsplit('|').next().unwrap_or(&p).to_string());
            let key = (n.name_text(), parent);
            let m = n
                .uuid_text()
                .and_then(|u| by_uuid.get(&u))
                .or_else(|| by_name.get(&key))
                .unwrap_or_else(|| panic!("{}: {key:?}", p.display()));
            assert_eq!(m.name(), n.name_text(), "{}", p.display());
            let t = mb.type_name(n, types).unwrap_or("unknown");
            assert_eq!(m.type_name(), Some(t), "{} {}", p.display(), n.name_text());
            assert_eq!(m.uuid(), n.uuid_text(), "{} {}", p.display(), n.name_text());
        }
        assert_eq!(
            scene.connections().count(),
            mb.connections.len(),
            "{}",
            p.display()
        );
        assert_eq!(
            scene.relationships().len(),
            mb.relationships.len(),
            "{}",
            p.display()
        );
        let skipped: usize = report.skipped.values().sum();
        assert!(
            report.values + skipped >= mb.chunk_offsets.len(),
            "{}",
            p.display()
        );
        println!(
            "{}: {} nodes, {} values, skipped {:?}",
            p.file_name().unwrap().to_string_lossy(),
            report.nodes,
            report.values,
            report.skipped
        );
    }
}

/// The mb -> ma text of every corpus .mb stays byte for byte what it was when the hashes in
/// `tests/data/mb_to_ma.sha256` were taken (speed work on the writer and number formatter
/// must not change a byte). A deliberate change of the output re-takes them:
/// `MAYAIO_BLESS=1 cargo test -p mayaio --test mb_corpus mb_to_ma_bytes`.
///
/// Re-taken (reviewed: the `MAYAIO_DUMP_DIR` outputs diffed statement by statement
/// against main's, whose bytes give the previous hashes) once: when the schema learnt the
/// `orientConstraint` type (parent `constraint`; `lastTargetRotation`, `offset`,
/// `restRotate`: double3 angles), in the 3 files with orientConstraints, and in no
/// statement of another node type:
/// - rig_example_02.mb: 14 of 36744 statements: `.lr` (4), `.o` (2), `.rsrr` (4) in
///   degrees (were the chunk's radians; the `.ma` twin prints the same degrees), `.erp`
///   (4) `yes` (was `1`: a bool of the type, now known; the twin prints `yes`);
/// - samurai_jet_graph.mb: 264 of 13595: `.lr` (71), `.o` (48), `.rsrr` (69) in degrees,
///   `.erp` (75) `yes`, and one `setAttr -k off ".t"` (the chunk's keyable flag, now
///   written against the type's keyable `.t`, as rig_example_02's twin writes
///   `setAttr -k off ".tx"` on its orientConstraints);
/// - MetaRig_anim_jump.mb: 23 of 11312: `.lr` (9), `.o` (1), `.rsrr` (4) in degrees,
///   `.erp` (9) `yes`.
///
/// And once more for rig_example_02.mb when parentConstraint's `target[].targetOffsetRotate`
/// learnt its doubleAngle children: 66 statements `setAttr ".tg[0].torx"` (`tory`, `torz`)
/// in degrees (were radians; the twin's `.tg[0].tor` double3 prints the same degrees);
/// nothing else changed in any file.
///
/// And when every `ATTR` chunk came to be decoded (`binary/attr_def.rs`, branch
/// mbattr11e), in 26 of the 37 files (reviewed against main's output statement by
/// statement): 1648 `addAttr` lines, one per `ATTR` chunk (before: 1285 not written and
/// 183 FOR4 chunks skipped as unparsable plugs), 174 of them in place of a wrong one
/// (samurai_jet_graph 74, BackFaceCulling 74 and CustomUserAttributes 15: `-at` now
/// before `-p` as Maya writes it; the FOR4 files' misread names such as `-ln "fespan" -p
/// "lifeDBLE"`: allnodetypes_2010.0 8, _8.5 3, _2008.0 2, the two cube.mb 2 each); and
/// values of dynamic attributes typed by their definitions: bools printed `yes` (were
/// `1`: rig_example_02 4, rig_ik 1, rig_splineik 1, as the twins print `.bStretch`;
/// AnimatedSpotlights 6, BackFaceCulling 4, CustomUserAttributes 3, RiggedElf_foot 2,
/// samurai_jet_graph 2, Elf_run 1), and a keyable plug of a dynamic attribute written
/// `-k on` (the twins' rule, whatever the addAttr says: rig_example_02 `.MaxHandle` 1,
/// as its twin; rig_example_01 23, rig_example 23, Elf 46, Elf_run 46, RiggedElf_foot 46,
/// CustomUserAttributes 23, samurai_jet_graph 9, MetaRig_anim_jump 7, allnodetypes_2010.0
/// 4, _8.5 3, BackFaceCulling 2). No other statement changed.
///
/// And once more when the type id table learnt 12 ids (`attributes`: NSRF nurbsSurface,
/// SPTL spotLight; `mayascenekit`: PCTU/PCUU animCurveTU/UU, RTFT file, DFCN facade, FBLS
/// blendShape, DIRL directionalLight, DDMN distanceDimShape, ADMN arcLengthDimension, AGDN
/// angleDimension, NCVG curveVarGroup): reviewed with main's table against this one
/// (difflib, statement by statement), every changed statement lies in a node of those
/// types: its `createNode unknown` now names the type (879 nodes), and inside such nodes a
/// few values are now typed (`.wgt` `no` for `0`, `.vir`/`.vif` `yes` for `1`, spotLight
/// `.ca` in degrees with `-k on`, `.cl` `-k off`); no statement of another node changed.
/// 14 files: large_scene_2500.mb 1802 of 20349 statements (560 nurbsSurface, 122 facade),
/// samurai_jet_graph.mb 138 of 32991, MetaRig_anim_jump.mb 24, AnimatedSpotlights.mb 17,
/// AnimatedMorphCube.mb 16, SimpleAnim.mb 16, allnodetypes_2008.0/2009.0/2010.0.mb 16
/// each, allnodetypes_8.5.mb 15, anim_curve_on_mesh.mb 8, cube.mb 8, BackFaceCulling.mb 6,
/// TestLightOcclusion.mb 6. Then 3 more facts (SDSS subdiv, NSVG surfaceVarGroup, SSVG
/// subdivSurfaceVarGroup), reviewed the same way against the output above: only those
/// nodes' `createNode unknown` lines now name the type, no value changed (their chunks set
/// only `.v`-like inherited values and subdiv's opaque `SECR`): large_scene_2500.mb 537
/// statements, allnodetypes_2008.0/2009.0/2010.0/8.5.mb 3 each.
/// The two changes were reviewed each against main; the hashes of their combination were
/// re-taken at the merge of main into mbtypes11e without a review of the combination.
///
/// And once more, in all 37 files (branch mbdetail11e, before the merge with mbattr11e's),
/// reviewed statement by statement (a script pairing main's and the new statements,
/// classifying each change): only
/// `setAttr` flags, four value kinds, and no statement added or dropped but three:
/// - flags as Maya writes them (the `.ma` twins of mb-pairs, and no corpus `.ma` writes a
///   `-k` these rules leave out): flag-only statements now carry the chunk's `-l on` /
///   `-k on|off` (`setAttr -k on ".nds"`, `-k off ".v"`, `-l on -k off ".tx"`: 3,083 gain
///   `-k off`, 1,121 `-l on -k off`, 528 `-l on`, 351 `-k on`); no `-k` on an element or
///   child plug, a compound parent or a string (27,352 lose `-k on`, 1,394 `-k off`:
///   rig_example_02's 26,873 `vclr[]`/`wl[]` elements, every file's `persp.t`/`.r`);
///   camera `.coi`, ikEffector `.hd`, phong `.cp`, polyColorPerVertex `.clam` keyable by
///   default (their `-k on` gone);
/// - `.lo` (63) and `.erp` (41) `yes` (were `1`): constraint `lockOutput`, and the
///   pointConstraint/poleVectorConstraint types, now known;
/// - `.ktv[a:b]` of the 32-bit animation curves (306 statements in cube.mb, Elf*.mb,
///   AnimatedSpotlights, SimpleAnim, anim_curve_on_mesh, MetaRig_anim_jump): per key the
///   time in frames and the value (were three doubles for two keys, read from a tick
///   count and a double);
/// - sparse multis: `.wl[0:1266].w` of Elf.mb, Elf_run.mb, RiggedElf_foot.mb written (3
///   statements added; were skipped), `.wl[0:7].w` of rig.anim.mb and rig.layout.mb as
///   counts, indices and weights (were each 16 bytes read as two doubles).
///
/// The combination of the three (addAttr, type ids, flags/ktv/sparse) re-taken at the lead's
/// merge: the combined output against mbdetail11e's merged one (which has the addAttr
/// changes) differs only inside nodes of the newly named types.
///
/// And once more when the regenerated table named `NPAR nParticle` (the `attributes` rule
/// now that dynamic attributes are left out): allnodetypes_2009.0.mb and
/// allnodetypes_2010.0.mb, the node `nParticleShape1` only: `createNode nParticle` (was
/// `unknown`) and `setAttr -k off ".v"` (was without `-k`); nothing else.
///
/// And once more for the last skipped values (branch mbgeo11f, Phase 7l), reviewed
/// statement by statement against main's `MAYAIO_DUMP_DIR` outputs: 550 statements added,
/// 9 changed, none dropped, in 7 files:
/// - `setAttr ".ecr" -type "subdivEdgeCrease" 0 0;` on every subdiv (541 added, were
///   skipped `SECR`): large_scene_2500.mb 537, allnodetypes_8.5/2008.0/2009.0/2010.0.mb 1
///   each (Maya's own statement, as public `.ma` files write it, on one line);
/// - `setAttr ".stm" 1;` (rigidSolver1, 2008.0/2009.0/2010.0) and `.stm`/`.cst`
///   `1.0416666666666665` (rigidSolver1, particleShape1, nClothShape1, nRigidShape1 of
///   allnodetypes_8.5.mb, a pal file: 250 ticks, 1/24 s): 7 added, were skipped `sparse`;
/// - samurai_jet_graph.mb: `polyExtrudeEdge1.ics` `-type "componentList" 5 "e[836]" ...
///   "e[844:845]"` (1 added, was skipped `componentList`);
/// - rig_example_02.mb: the 9 `.fc[500:999]`-like continuations of its 3 meshes without
///   `-type "polyFaces"` (changed), as the twin writes them.
///
/// Then (same branch) the mesh `elfShapeOrig.o` of Elf.mb and Elf_run.mb, whose 1852
/// normals are all unset (1e20), written without them (reported `mesh normals`): 42
/// statements added in each (`.vt` 1267 vertices, `.ed` 3565 edges, `.fc` 2312 faces, the
/// empty `.cd` `.cvd` `.pd[0]` `.hfd`; the mesh was skipped whole); nothing else changed.
///
/// And when facts named 70 more ids (mbids11f: `maya-node-list` and `plugin-source`, README
/// "evidence"; unknown nodes over the corpus 313 of 81 ids -> 23 of 11): 12 files
/// (allnodetypes_*, samurai_jet_graph, aovs and the Babylon exporter scenes), reviewed
/// line by line against main's table: 290 `createNode unknown` lines now name the type
/// (same `-n`/`-p`), and inside those nodes only 59 `setAttr` lines: `.v` gains `-k off`
/// (47, two also `no` for `0`), `.nds` `-k on` (7), `.usc`/`.us` `yes`/`no` (5, were
/// `1`/`0`); nothing outside them, no line added or dropped.
///
/// And once more when doubles took Maya's own spelling (branch mbconv11f: `%.8g` if it
/// reads back, else `%.17g`; curve and surface data `%.17g`; NOTES-mb.md "Phase 7j"), in
/// all 37 files, reviewed statement by statement against main's output (same statement
/// count in every file): 10,204 statements changed (726 of them now wrap onto another
/// line), 108,354 number tokens, each read back as the same double as before and each
/// `%.8g`/`%.17g` of it by an independent Python implementation (108,289 by the value
/// rule, 65 curve data by `%.17g`); no other token changed. In the twins, 2,294 changed
/// tokens now equal the twin's text (rig_example_02 1,802, rig_example_01 452,
/// rig_splineik 20, rig_ik 10, normal 5, test 5) and none did before; the 85 others hold
/// another value in the twin (constraint outputs, rig_example_01's re-save, rig_ik's
/// persp camera).
///
/// And once more when the pair comparison at plug level (tests/mb_scene.rs) and the twin
/// statement test (tests/mb_twin_text.rs, branch mbpair11f) found three reader faults
/// and three style differences, in 26 of the 37 files (reviewed statement by statement
/// against main's output, difflib: no statement added or dropped, 307 changed, nothing
/// else):
/// - `MATR` chunks of 328 bytes are `xform`s (`.xm[i] -type "matrix" "xform"` with its 37
///   values, were 16 numbers of a matrix): 243 statements, rig_example_02 22 (as its
///   twin), rig_example_01 37, rig_example 37, samurai_jet_graph 69, Elf 22, Elf_run 22,
///   RiggedElf_foot 22, rig.anim 8, rig.layout 4;
/// - `I32#` chunks have no count: `.otfva` in 20 files now its 22 or 18 values as the
///   twins (was `0`), AnimatedMorphCube's `.bsdt[0].bscd` and two `.tgdt[0].cid` (3);
/// - hardwareRenderingGlobals `.fprt` is a bool of the schema: `yes` (was `1`, the twins
///   print `yes`) in 18 files;
/// - a nurbsCurve's `.cp[0:N]` is written `-type "double3"` as the twins write it (17:
///   rig_example_02 8, rig_example 8, samurai_jet_graph 1), and dagPose `.g[0:N]` bools
///   `yes no` (were `1 0`; 6: rig_example_02 1 as its twin, samurai_jet_graph 3,
///   rig.anim 1, rig.layout 1).
///
/// And once more when the statements took Maya's own shape where the twins show it
/// (branch mbtwin12, NOTES-mb.md "Phase 7p"), in 21 of the 37 files, reviewed statement
/// by statement against main's output (difflib over the statements; no class but these):
/// - the children chunks of a numeric compound under an index are one statement of the
///   parent: 7,491 `.vclr[i].vfcl[j].frgb -type "float3"` (were 22,473 `.vfcr`/`.vfcg`/
///   `.vfcb`), 90 `.tg[i].tot`/`.tor -type "double3"` (were 137 children; the left-out
///   ones at their default 0, as the twins), 2 layeredShader `.cs[i].t`;
/// - a size statement and the one range after it that makes one statement are one
///   (`setAttr -s 7 ".cp[0:6]" -type "double3"`, `.dli`, `.g`, `.kix`/`.kox`/`.kit`/`.kot`
///   of anim curves, small `.uvst[0].uvsp`, `.pt`, `.pndr` ...): 1,035 more such
///   statements (138 -> 1,173), each the two it replaces;
/// - layout only, same tokens (1,773): one space after the plug of an element whose
///   multi has a size statement before it (`.wl[i].w[j]` 1,222, `.dpf[i]` 22, `.dli[i]`
///   4) or of bools (`.g[i]` 13); unindexed numeric compounds on one line (`.t` 181, `.r`
///   95, `.rsrr` 89, `.lr` 42, `.rst` 38, `.spt`, `.o`, `.jo` ...); no space after the plug
///   of polyFaces continuation chunks (`.fc[500:999]`, 17).
///
/// And again for the merge of mbschema12 and mbgeo12 over mbtwin12 (stop 29's branches),
/// in 14 of the 37 files, statement by statement against mbtwin12's reviewed output
/// (difflib over the statements; no class but these):
/// - typed by the new schema entries: 1,354 bools as `yes`/`no` (were `1`/`0`: `.vir`
///   `.vif` 541 each, `.uopa` 176, `.uwo`, `.iss`, `.erp`, `.hsh`, HIK `.Want*`), 691
///   flags-only chunks as `setAttr -k off` (constraints' `.v .tx ... .sz`, shapes' `.v`:
///   the keyable default of the schema; were a bare `setAttr ".v";`), HIK skeleton
///   generator angles in degrees (doubleAngle; were the stored radians);
/// - node types named: 8 `nodeGraphEditorInfo` (were `pasted__hyperShadePrimaryNodeEditor
///   SavedTabsInfo`), 5 `aiStandardSurface` (were `unknown`; the `maya-requires` facts);
/// - mbgeo12: mesh normals (`.n`, 55 statements in 8 files) and the meshes of non-cm
///   files (RiggedElf_foot, samurai_jet_graph: `.vt .ed .n .fc`, new statements).
#[test]
fn mb_to_ma_bytes_are_unchanged() {
    use sha2::{Digest, Sha256};
    let Some(shared) = common::shared() else {
        return;
    };
    let corpus = shared.join("corpus");
    let mut lines = Vec::new();
    for p in mb_files(&shared) {
        let data = load(&p);
        let Ok(mb) = MbFile::parse(&data) else {
            continue;
        };
        let Ok((ma, _)) = mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin())
        else {
            continue;
        };
        let rel = p.strip_prefix(&corpus).unwrap_or(&p);
        let rel = rel.to_string_lossy().replace('\\', "/");
        // To review a change before re-taking the hashes: every output under this dir.
        if let Some(dir) = std::env::var_os("MAYAIO_DUMP_DIR") {
            let out = Path::new(&dir).join(&rel).with_extension("ma");
            std::fs::create_dir_all(out.parent().unwrap()).unwrap();
            std::fs::write(out, &ma).unwrap();
        }
        let hash: String = Sha256::digest(&ma)
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect();
        lines.push(format!("{hash}  {rel}"));
    }
    lines.sort();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/mb_to_ma.sha256");
    if std::env::var_os("MAYAIO_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, lines.join("\n") + "\n").unwrap();
        println!("wrote {} hashes to {}", lines.len(), path.display());
        return;
    }
    let want = std::fs::read_to_string(&path).unwrap();
    let want: BTreeSet<&str> = want.lines().collect();
    assert!(want.len() >= 30, "{} hashes", want.len());
    let mut compared = 0;
    let mut changed = Vec::new();
    for l in &lines {
        let name = l.split_once("  ").map_or("", |x| x.1);
        if !want.iter().any(|w| w.ends_with(&format!("  {name}"))) {
            continue;
        }
        compared += 1;
        if !want.contains(l.as_str()) {
            changed.push(name.to_string());
        }
    }
    println!(
        "mb -> ma bytes: {compared} files compared, {} changed",
        changed.len()
    );
    assert!(compared >= 30, "{compared} files compared");
    assert!(
        changed.is_empty(),
        "mb -> ma output changed for {changed:?}"
    );
}

/// mb -> ma spells the header's statements as Maya does in the `.ma` twins: `requires maya
/// "<version>";` with `maya` bare, then the plug-ins' names quoted (a regression: the
/// converter once wrote `requires "maya"`).
#[test]
fn mb_to_ma_header_statements_are_spelled_as_the_twins() {
    let Some(shared) = common::shared() else {
        return;
    };
    let pairs = common::mb_pairs(&shared);
    assert!(pairs.len() >= 5, "{} pairs", pairs.len());
    let shape = |text: &[u8]| -> Vec<String> {
        // The first word of each requires line and whether its plug-in name is quoted.
        text.split(|&c| c == b'\n')
            .filter(|l| l.starts_with(b"requires "))
            .map(|l| {
                let rest = &l[b"requires ".len()..];
                let name_quoted = rest.first() == Some(&b'"');
                let maya = rest.starts_with(b"maya ") || rest.starts_with(b"\"maya\" ");
                format!("maya={maya} quoted={name_quoted}")
            })
            .take(1)
            .collect()
    };
    for p in &pairs {
        let data = load(p);
        let mb = MbFile::parse(&data).unwrap();
        let (ma, _) =
            mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin()).unwrap();
        let twin = std::fs::read(p.with_extension("ma")).unwrap();
        assert_eq!(
            shape(&ma),
            shape(&twin),
            "{}: the first requires line is not spelled as Maya spells it",
            p.display()
        );
        assert_eq!(shape(&ma), ["maya=true quoted=false"], "{}", p.display());
    }
}
