//! Mesh normals of Maya binary scenes (`binary::mesh`, NOTES-mb.md "Phase 7r"): the
//! normals block of a `MESH` chunk is the mesh's `.n` array as Maya's own `.ma` writes it,
//! one normal per *shared* normal — a vertex and the faces around it that soft edges join,
//! numbered in order of first use by the face-vertices — not one per face-vertex (Maya's
//! `.ma` files say so themselves: `setAttr -s 218 ".n"` for a mesh of 304 face-vertices,
//! 218 being that count of its hard and soft edges). mb -> ma writes it as it is.
//!
//! Oracles, per corpus mesh with normals: mb -> ma -> our `.ma` reader gives a mesh with
//! the `.mb`'s vertex, face and face-vertex counts and its normals value for value (the
//! `%.8g` of each f32, 1e20 where unset); the count is never more than the shared-normal
//! count computed here from the edges and faces alone (an implementation of the rule
//! independent of the library's), and equals it for the meshes the rule was found on.
//! The values are not unit vectors in every file: samurai_jet_graph.mb's are its face
//! normals through a non-uniform scale, as the file stores them, and are kept so.

mod common;

use std::collections::HashMap;

use mayaio::ascii::schema::Schema;
use mayaio::binary::mesh::{decode, Decoded, Mesh};
use mayaio::binary::{MbFile, TypeIds};
use mayaio::scene::Scene;

/// Shared normals of a mesh: face-vertices at one vertex joined across soft edges (union
/// find over face-vertices; a face-vertex touches its loop's edge in and edge out),
/// numbered in order of first use. Returns per face-vertex (face, vertex, shared normal)
/// and the shared normal count.
fn shared_normals(m: &Mesh) -> (Vec<(usize, u32, usize)>, usize) {
    let f = &m.faces;
    let edge_of = |e: i32| {
        if e >= 0 {
            e as usize
        } else {
            (-e - 1) as usize
        }
    };
    let start = |e: i32| {
        let (a, b, _) = m.edges[edge_of(e)];
        if e >= 0 {
            a
        } else {
            b
        }
    };
    // (face, vertex, edge in, edge out) per face-vertex, loop by loop.
    let mut fvs = Vec::new();
    for face in 0..f.face_count() {
        for l in f.face_starts[face] as usize..f.face_starts[face + 1] as usize {
            let es = &f.edges[f.loop_starts[l] as usize..f.loop_starts[l + 1] as usize];
            for (i, &e) in es.iter().enumerate() {
                let before = es[(i + es.len() - 1) % es.len()];
                fvs.push((face, start(e), edge_of(before), edge_of(e)));
            }
        }
    }
    let mut parent: Vec<usize> = (0..fvs.len()).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    let mut first: HashMap<(usize, u32), usize> = HashMap::new();
    for (j, &(_, v, a, b)) in fvs.iter().enumerate() {
        for e in [a, b] {
            match first.get(&(e, v)) {
                Some(&o) => {
                    if m.edges[e].2 {
                        let (x, y) = (find(&mut parent, j), find(&mut parent, o));
                        parent[x] = y;
                    }
                }
                None => {
                    first.insert((e, v), j);
                }
            }
        }
    }
    let mut number: HashMap<usize, usize> = HashMap::new();
    let mut out = Vec::with_capacity(fvs.len());
    for (j, &(face, v, ..)) in fvs.iter().enumerate() {
        let root = find(&mut parent, j);
        let next = number.len();
        let id = *number.entry(root).or_insert(next);
        out.push((face, v, id));
    }
    (out, number.len())
}

/// Each face's normal direction (Newell's sum over its boundary loop; not normalised).
fn face_normals(m: &Mesh, fvs: &[(usize, u32, usize)]) -> Vec<[f64; 3]> {
    let mut loops: Vec<Vec<u32>> = vec![Vec::new(); m.faces.face_count()];
    for &(face, v, _) in fvs {
        loops[face].push(v);
    }
    // The boundary loop only: its length is the first loop's.
    let f = &m.faces;
    loops
        .iter()
        .enumerate()
        .map(|(face, vs)| {
            let l = f.face_starts[face] as usize;
            let len = (f.loop_starts[l + 1] - f.loop_starts[l]) as usize;
            let p = |i: usize| {
                let v = vs[i % len] as usize;
                [
                    m.vertices[3 * v],
                    m.vertices[3 * v + 1],
                    m.vertices[3 * v + 2],
                ]
            };
            let mut n = [0.0; 3];
            for i in 0..len {
                let (a, b) = (p(i), p(i + 1));
                n[0] += (a[1] - b[1]) * (a[2] + b[2]);
                n[1] += (a[2] - b[2]) * (a[0] + b[0]);
                n[2] += (a[0] - b[0]) * (a[1] + b[1]);
            }
            n
        })
        .collect()
}

#[test]
fn normals_are_maya_n_arrays_and_survive_mb_to_ma() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    let (mut with, mut equal, mut set, mut normals, mut facing) = (0, 0, 0, 0, 0);
    let mut shorter = Vec::new();
    let mut reported = HashMap::<String, usize>::new();
    for p in &files {
        let data = std::fs::read(p).unwrap();
        let mb = MbFile::parse(&data).unwrap();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        let unit = mb.units().linear;
        let mut here = Vec::new();
        for n in &mb.nodes {
            for c in mb.chunks(n).filter(|c| &c.tag.0 == b"MESH") {
                match decode(&c, unit) {
                    Ok(Decoded::Mesh(m)) if !m.normals.is_empty() => {
                        here.push((n.name_text(), m));
                    }
                    Ok(_) => {}
                    Err(e) => panic!("{name} {}: {e}", n.name_text()),
                }
            }
        }
        let (ma, report) =
            mayaio::binary::to_ma(&mb, "x.ma", Schema::builtin(), TypeIds::builtin()).unwrap();
        for (k, n) in &report.skipped {
            if k.starts_with("mesh") {
                *reported.entry(k.clone()).or_default() += n;
            }
        }
        if here.is_empty() {
            continue;
        }
        let scene = Scene::parse(ma).unwrap();
        let read: HashMap<String, mayaio::scene::mesh::Mesh> = scene
            .nodes()
            .filter_map(|n| Some((n.name(), n.mesh().ok()??)))
            .collect();
        for (node, m) in &here {
            with += 1;
            let count = m.normals.len() / 3;
            normals += count;
            set += m.normals.iter().filter(|&&x| x != 1e20).count() / 3;
            let (fvs, shared_count) = shared_normals(m);
            let face_vertices = fvs.len();
            // Each set normal points to the side of the faces that share it (the file may
            // have scaled them, never turned them over): the numbering is Maya's.
            let faces = face_normals(m, &fvs);
            for &(face, v, id) in &fvs {
                let Some(n) = m.normals.get(3 * id..3 * id + 3) else {
                    continue;
                };
                if n[0] == 1e20 {
                    continue;
                }
                let d: f64 = (0..3).map(|k| n[k] * faces[face][k]).sum();
                assert!(
                    d > 0.0,
                    "{name} {node}: normal {id} {n:?} at vertex {v} against face {face}"
                );
                facing += 1;
            }
            assert!(
                count <= shared_count,
                "{name} {node}: {count} normals, more than its {shared_count} shared normals"
            );
            if count == shared_count {
                equal += 1;
            } else {
                shorter.push(format!(
                    "{name} {node}: {count} of {shared_count} ({face_vertices} face-vertices)"
                ));
            }
            let r = read
                .get(node)
                .unwrap_or_else(|| panic!("{name} {node}: no mesh after mb -> ma"));
            assert_eq!(r.points.len(), m.vertices.len(), "{name} {node} vertices");
            assert_eq!(
                r.face_vertex_counts.len(),
                m.faces.face_count(),
                "{name} {node} faces"
            );
            assert_eq!(
                r.face_vertex_indices.len(),
                face_vertices,
                "{name} {node} face-vertices"
            );
            assert_eq!(r.normals, m.normals, "{name} {node} normals");
        }
    }
    shorter.sort();
    println!(
        "meshes with normals: {with} ({normals} normals, {set} set; {facing} face-vertices \
         whose set normal faces their face's side), {equal} with exactly their \
         shared-normal count; shorter: {shorter:?}; mesh skips: {reported:?}"
    );
    // Elf.mb, Elf_run.mb and RiggedElf_foot.mb (all unset), samurai_jet_graph.mb's spine,
    // polySurfaceShape35 and two crosseyes; its swordblade stops 16 normals short, as a
    // public Maya 2022 `.ma` stops 30 short (NOTES-mb.md "Phase 7r").
    assert!(with >= 8 && equal >= 7, "{with} {equal}");
    assert!(set >= 2700, "{set} set normals");
    assert!(
        facing >= 3700,
        "{facing} face-vertices checked against their faces"
    );
    assert!(
        !reported.contains_key("mesh normals"),
        "normals still reported: {reported:?}"
    );
    assert!(
        !reported.contains_key("mesh"),
        "meshes still reported: {reported:?}"
    );
}
