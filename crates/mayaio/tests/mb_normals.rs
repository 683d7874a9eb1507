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
/// find over face-vertices; a face-vertex touches its loop's edge in and edge out).
/// Returns (shared normal count, face-vertex count).
fn shared_normals(m: &Mesh) -> (usize, usize) {
    let f = &m.faces;
    let edge_of = |e: i32| if e >= 0 { e as usize } else { (-e - 1) as usize };
    let start = |e: i32| {
        let (a, b, _) = m.edges[edge_of(e)];
        if e >= 0 {
            a
        } else {
            b
        }
    };
    // (vertex, edge in, edge out) per face-vertex, loop by loop.
    let mut fvs = Vec::new();
    for l in f.loop_starts.windows(2) {
        let es = &f.edges[l[0] as usize..l[1] as usize];
        for (i, &e) in es.iter().enumerate() {
            let before = es[(i + es.len() - 1) % es.len()];
            fvs.push((start(e), edge_of(before), edge_of(e)));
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
    for (j, &(v, a, b)) in fvs.iter().enumerate() {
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
    let roots: std::collections::HashSet<usize> =
        (0..fvs.len()).map(|j| find(&mut parent, j)).collect();
    (roots.len(), fvs.len())
}

#[test]
fn normals_are_maya_n_arrays_and_survive_mb_to_ma() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "{} files", files.len());
    let (mut with, mut equal, mut set, mut normals) = (0, 0, 0, 0);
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
            let (shared_count, face_vertices) = shared_normals(m);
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
        "meshes with normals: {with} ({normals} normals, {set} set), {equal} with exactly \
         their shared-normal count; shorter: {shorter:?}; mesh skips: {reported:?}"
    );
    // Elf.mb and Elf_run.mb (all unset), samurai_jet_graph.mb's spine, polySurfaceShape35
    // and two crosseyes; its swordblade stops 16 normals short (NOTES-mb.md "Phase 7r").
    assert!(with >= 7 && equal >= 6, "{with} {equal}");
    assert!(set >= 2700, "{set} set normals");
    assert!(
        !reported.contains_key("mesh normals"),
        "normals still reported: {reported:?}"
    );
    // Left: RiggedElf_foot.mb, a mesh in a foot-unit file.
    assert!(
        reported.get("mesh").copied().unwrap_or(0) <= 1,
        "meshes still reported: {reported:?}"
    );
}
