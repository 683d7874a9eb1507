//! `MESH` chunks of Maya binary scenes (`binary::mesh`): mb -> ma writes the mesh shape's
//! `.vt` `.ed` `.fc` (and the empty `.cd` `.cvd` `.pd[i]` `.hfd`) statements, and the scene
//! over a `.mb` exposes them. Oracles: every mesh of the pairs (`corpus/mb-pairs`) equals
//! its `.ma` twin value by value through our `.ma` reader (vertices at the f32 precision
//! the `.ma` prints, edges, faces and UV ids exactly); every corpus mesh decodes or stays
//! reported, and the decoded ones form valid meshes.

mod common;

use std::collections::HashMap;

use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::Value;
use mayaio::binary::mesh::{decode, Decoded};
use mayaio::binary::{MbFile, TypeIds};
use mayaio::scene::Scene;

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0)
}

fn close_all(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close(*x, *y))
}

/// The mesh values of a scene's mesh nodes by node name: the mesh the node carries and its
/// `.vt` `.ed` `.fc` `.cd` `.cvd` `.hfd` values as our `.ma` reader gives them.
type MeshValues = HashMap<String, (mayaio::scene::mesh::Mesh, HashMap<&'static str, Value>)>;

fn meshes(scene: &Scene) -> MeshValues {
    let mut out = HashMap::new();
    for n in scene.nodes() {
        let Ok(Some(m)) = n.mesh() else { continue };
        let mut values = HashMap::new();
        for a in ["fc", "cd", "cvd", "hfd"] {
            if let Ok(Some(v)) = n.value(a) {
                values.insert(a, v);
            }
        }
        out.insert(n.name(), (m, values));
    }
    out
}

/// The heads (flags and plug, to the plug's closing quote) of mesh node `node`'s `.vt`
/// `.ed` `.fc` `.cd` `.cvd` `.hfd` statements in `.ma` text: Maya's split of big values
/// (`setAttr -s 1837 ".vt"`, `setAttr ".vt[0:165]"` ...).
fn heads(text: &str, node: &str) -> Vec<String> {
    let start = format!("createNode mesh -n \"{node}\"");
    let Some(i) = text.find(&start) else {
        return Vec::new();
    };
    let block = &text[i + start.len()..];
    let end = block.find("\ncreateNode ").unwrap_or(block.len());
    block[..end]
        .lines()
        .filter_map(|l| {
            let l = l.strip_prefix("\tsetAttr ")?;
            let q = l.find('"')?;
            let close = q + 1 + l[q + 1..].find('"')?;
            let name = l[q + 1..close].trim_start_matches('.').split('[').next()?;
            matches!(name, "vt" | "ed" | "fc" | "cd" | "cvd" | "hfd")
                .then(|| l[..=close].to_string())
        })
        .collect()
}

#[test]
fn pair_meshes_equal_the_ma_twins() {
    let Some(shared) = common::shared() else {
        return;
    };
    let pairs = common::mb_pairs(&shared);
    assert!(pairs.len() >= 5, "{} pairs", pairs.len());
    let mut compared = 0;
    let mut mismatches = Vec::new();
    for p in &pairs {
        let twin_text =
            String::from_utf8_lossy(&std::fs::read(p.with_extension("ma")).unwrap()).into_owned();
        let twin = meshes(&Scene::read(p.with_extension("ma").to_str().unwrap()).unwrap());
        let data = std::fs::read(p).unwrap();
        let mb = MbFile::parse(&data).unwrap();
        let (ma, report) =
            mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin()).unwrap();
        let text = String::from_utf8_lossy(&ma).into_owned();
        let ours = meshes(&Scene::parse(ma).unwrap());
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        println!(
            "{name}: {} meshes, twin {}, skipped {:?}",
            ours.len(),
            twin.len(),
            report.skipped
        );
        assert!(
            !report.skipped.contains_key("mesh"),
            "{name}: {:?}",
            report.skipped
        );
        for (node, (m, values)) in &ours {
            let Some((t, tvalues)) = twin.get(node) else {
                mismatches.push(format!("{name} {node}: no mesh in the twin"));
                continue;
            };
            compared += 1;
            let mut bad = Vec::new();
            if !close_all(&m.points, &t.points) {
                bad.push("points");
            }
            if m.edges != t.edges || m.edge_smooth != t.edge_smooth {
                bad.push("edges");
            }
            if m.face_vertex_counts != t.face_vertex_counts
                || m.face_vertex_indices != t.face_vertex_indices
                || m.hole_faces != t.hole_faces
            {
                bad.push("faces");
            }
            if m.uv_sets.len() != t.uv_sets.len()
                || m.uv_sets.iter().zip(&t.uv_sets).any(|(a, b)| {
                    a.index != b.index
                        || a.name != b.name
                        || a.face_vertex_uvs != b.face_vertex_uvs
                        || !close_all(&a.uvs, &b.uvs)
                })
            {
                bad.push("uv sets");
            }
            for (k, v) in values {
                if tvalues.get(k) != Some(v) {
                    bad.push(k);
                }
            }
            if tvalues.len() != values.len() {
                bad.push("the set of mesh attributes");
            }
            let (a, b) = (heads(&text, node), heads(&twin_text, node));
            if a != b || a.len() < 4 {
                println!("    {node}: statements {a:?}\n    twin: {b:?}");
                bad.push("the statement split");
            }
            if !bad.is_empty() {
                mismatches.push(format!("{name} {node}: {bad:?}"));
            }
            println!(
                "    {node}: {} vertices, {} edges, {} faces, values {:?} and split equal: {}",
                m.points.len() / 3,
                m.edges.len() / 2,
                m.face_vertex_counts.len(),
                values.keys().collect::<Vec<_>>(),
                bad.is_empty()
            );
        }
    }
    assert!(mismatches.is_empty(), "{mismatches:#?}");
    // rig_example_02: polySurfaceShape1, geo_bodyShapeOrig, geo_bodyShapeOrig1.
    assert!(compared >= 3, "{compared} meshes compared");
}

/// Every `MESH` chunk of every corpus `.mb` (malware/ read only as bytes, by our parser):
/// decoded, or kept opaque with a located reason; none is an error. The decoded ones make
/// meshes without problems after mb -> ma -> our `.ma` reader.
#[test]
fn corpus_meshes_decode_or_stay_reported() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    let (mut decoded, mut opaque, mut tagged) = (0, 0, 0);
    let mut reasons: HashMap<String, usize> = HashMap::new();
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let Ok(mb) = MbFile::parse(&data) else {
            continue;
        };
        let unit = mb.units().linear;
        let mut here = 0;
        for n in &mb.nodes {
            for c in mb.chunks(n) {
                if &c.tag.0 != b"MESH" {
                    continue;
                }
                match decode(&c, unit) {
                    Ok(Decoded::Mesh(m)) => {
                        decoded += 1;
                        here += 1;
                        if !m.tags.is_empty() {
                            assert_tags_are_the_nodes(&mb, n, &m.tags, p);
                            tagged += 1;
                        }
                    }
                    Ok(Decoded::Unconfirmed { offset, what }) => {
                        assert!(offset >= c.payload_offset, "{}", p.display());
                        opaque += 1;
                        *reasons.entry(what).or_default() += 1;
                    }
                    Err(e) => panic!("{} {}: {e}", p.display(), c.plug_text()),
                }
            }
        }
        if here == 0 {
            continue;
        }
        let (ma, _) =
            mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin()).unwrap();
        let scene = Scene::parse(ma).unwrap();
        let mut valid = 0;
        for n in scene.nodes() {
            if let Ok(Some(m)) = n.mesh() {
                let problems = m.problems(None);
                assert!(
                    problems.is_empty(),
                    "{} {}: {problems:?}",
                    p.display(),
                    n.name()
                );
                valid += 1;
            }
        }
        assert!(valid >= here, "{}: {valid} meshes of {here}", p.display());
    }
    let mut reasons: Vec<_> = reasons.into_iter().collect();
    reasons.sort();
    println!(
        "MESH chunks: {decoded} decoded ({tagged} with component tags), {opaque} still reported"
    );
    for (what, n) in &reasons {
        println!("    {n} with {what}");
    }
    // 113 MESH chunks in mb/, mb-more/, mb-pairs/: all decode (8 with normals, written
    // as `.n`: tests/mb_normals.rs; one in a foot-unit file, printed in feet), 4 of them
    // with Maya 2024 component tags.
    assert!(decoded >= 113, "{decoded} decoded");
    assert!(tagged >= 4, "{tagged} meshes with component tags");
}

/// The component tags inside a `MESH` chunk equal the node's own `gtag[i].gtagnm` (name)
/// and `gtag[i].gtagcmp` (`CMP#` list) chunks, tag by tag, and the node has no more tags.
fn assert_tags_are_the_nodes(
    mb: &MbFile<'_>,
    node: &mayaio::binary::MbNode<'_>,
    tags: &[(Vec<u8>, mayaio::ascii::value::ComponentList)],
    p: &std::path::Path,
) {
    let chunks: HashMap<String, _> = mb.chunks(node).map(|c| (c.plug_text(), c)).collect();
    for (i, (name, list)) in tags.iter().enumerate() {
        let nm = chunks.get(&format!("gtag[{i}].gtagnm"));
        let mut want = name.clone();
        want.push(0);
        assert_eq!(
            nm.map(|c| c.payload),
            Some(want.as_slice()),
            "{}",
            p.display()
        );
        let cmp = chunks
            .get(&format!("gtag[{i}].gtagcmp"))
            .map(|c| mayaio::binary::geometry::decode(c).unwrap());
        assert_eq!(
            cmp,
            Some(Some(Value::ComponentList(list.clone()))),
            "{} tag {i}",
            p.display()
        );
    }
    let more = format!("gtag[{}].gtagnm", tags.len());
    assert!(!chunks.contains_key(&more), "{}: {more}", p.display());
}

/// Hostile variants of a real mesh chunk (the first corpus mesh without component tags of
/// the smallest file that has one): every 32-bit word set to a huge count, and every
/// truncation, give a mesh, an unconfirmed variant or an error located inside the payload;
/// never a panic or a large allocation.
#[test]
fn hostile_mesh_chunks_are_located_errors() {
    let Some(shared) = common::shared() else {
        return;
    };
    let mut files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs"]);
    files.sort_by_key(|p| std::fs::metadata(p).map_or(u64::MAX, |m| m.len()));
    let mut tried = 0;
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let Ok(mb) = MbFile::parse(&data) else {
            continue;
        };
        let unit = mb.units().linear;
        let Some(c) = mb.nodes.iter().flat_map(|n| mb.chunks(n)).find(|c| {
            // Without component tags: cut inside its tags, a tagged mesh can read as an
            // untagged one with the 8-byte tail of Maya 8.5.
            &c.tag.0 == b"MESH"
                && matches!(decode(c, unit), Ok(Decoded::Mesh(m)) if m.tags.is_empty())
        }) else {
            continue;
        };
        let inside = |r: &mayaio::Result<Decoded>, len: usize| match r {
            Ok(_) => true,
            Err(e) => {
                let at = e.location().map_or(0, |l| l.offset);
                at >= c.payload_offset && at <= c.payload_offset + len as u64
            }
        };
        for at in (0..c.payload.len().saturating_sub(3)).step_by(4) {
            for huge in [0x3fff_ffffu32, 1_000_000_000, u32::MAX] {
                let mut payload = c.payload.to_vec();
                payload[at..at + 4].copy_from_slice(&huge.to_be_bytes());
                let mut bad = c;
                bad.payload = &payload;
                let r = decode(&bad, unit);
                assert!(inside(&r, payload.len()), "word {at}: {r:?}");
                tried += 1;
            }
        }
        for n in 0..c.payload.len() {
            let mut bad = c;
            bad.payload = &c.payload[..n];
            let r = decode(&bad, unit);
            // Only the all-zero tail (8, 16 or 20 bytes) can be cut and still decode.
            assert!(
                !matches!(r, Ok(Decoded::Mesh(_))) || n + 20 >= c.payload.len(),
                "truncated to {n} still decodes"
            );
            assert!(inside(&r, n), "truncated to {n}: {r:?}");
            tried += 1;
        }
        break;
    }
    assert!(tried > 100, "{tried} variants");
}
