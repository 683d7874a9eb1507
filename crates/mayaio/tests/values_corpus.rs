//! Every setAttr of every .ma in the shared corpus decodes; chunked arrays concatenate;
//! corpus meshes have consistent topology; reference edits decode into records.

mod common;

use std::collections::BTreeMap;

use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::{decode_chunks, DecodeContext, RefEditKind, SetAttr, Value, Walker};
use mayaio::ascii::{Command, Document};
use mayaio::scene::mesh::Mesh;

fn corpus() -> Vec<std::path::PathBuf> {
    let Some(shared) = common::shared() else {
        return Vec::new();
    };
    common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"])
}

/// Decodes every setAttr of a file; (node type, statement, result) per statement.
fn decode_all(doc: &Document) -> Vec<(Option<String>, u32, mayaio::Result<SetAttr>)> {
    let mut out = Vec::new();
    let mut node_type: Option<String> = None;
    // Walker does the work; node types are tracked here only to report by type.
    let types: BTreeMap<u32, Option<String>> = doc
        .statements()
        .filter(|s| s.command() == Command::SetAttr)
        .map(|s| {
            let t = s.node_context().and_then(|n| {
                (n.command() == Command::CreateNode)
                    .then(|| n.parse().ok())
                    .flatten()
                    .and_then(|p| {
                        p.args
                            .first()
                            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
                    })
            });
            (s.id(), t)
        })
        .collect();
    Walker::new(doc, Schema::builtin()).for_each(|stmt, r| {
        node_type = types.get(&stmt.id()).cloned().flatten();
        out.push((node_type.clone(), stmt.id(), r));
    });
    out
}

#[test]
fn every_corpus_value_decodes() {
    let files = corpus();
    if files.is_empty() {
        return;
    }
    let mut statements = 0usize;
    let mut opaque: BTreeMap<String, usize> = BTreeMap::new();
    let mut unknown = 0usize;
    let mut unknown_untyped = 0usize;
    let mut by_type: BTreeMap<String, usize> = BTreeMap::new();
    let mut failures = Vec::new();
    let mut independent = 0usize;
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        // An independent count of setAttr statements: lines whose first word is setAttr
        // (Maya starts every statement on its own line).
        independent += bytes
            .split(|&b| b == b'\n')
            .filter(|l| {
                let t = l
                    .iter()
                    .position(|b| !b.is_ascii_whitespace())
                    .map_or(&l[l.len()..], |i| &l[i..]);
                t.starts_with(b"setAttr ") || t.starts_with(b"setAttr\t")
            })
            .count();
        let doc = Document::parse(bytes)
            .unwrap()
            .with_name(f.display().to_string());
        for (_, id, r) in decode_all(&doc) {
            let s = doc.get(id).unwrap();
            if s.command() != Command::SetAttr {
                if let Err(e) = r {
                    failures.push(format!("{}: {e}", f.display()));
                }
                continue;
            }
            statements += 1;
            match r {
                Ok(sa) => {
                    if sa.unknown_attribute {
                        unknown += 1;
                        if matches!(sa.value, Some(Value::Untyped(_))) {
                            unknown_untyped += 1;
                        }
                    }
                    if let Some(v) = &sa.value {
                        *by_type.entry(v.type_name().to_string()).or_default() += 1;
                        if let Value::Opaque(o) = v {
                            *opaque.entry(o.type_name.clone()).or_default() += 1;
                        }
                    }
                }
                Err(e) => failures.push(e.to_string()),
            }
        }
    }
    eprintln!(
        "values: {} files, {statements} setAttr, {unknown} on unknown attributes ({unknown_untyped} untyped), opaque {opaque:?}",
        files.len()
    );
    eprintln!("by type: {by_type:?}");
    assert!(
        failures.is_empty(),
        "{} failures, first: {:#?}",
        failures.len(),
        &failures[..failures.len().min(10)]
    );
    assert_eq!(
        statements, independent,
        "statements decoded vs setAttr lines"
    );
    // The figures of the shared corpus (see BENCHMARKS.md / the report): every typed payload
    // decodes except newParticles (particle caches Maya writes empty) and plug-in data.
    assert!(statements > 40_000, "{statements}");
    // The corpus has no plug-in data payloads (its newParticles values are empty).
    assert!(opaque.is_empty(), "{opaque:?}");
    // Typed geometry and data decoded, not kept as bytes.
    for t in [
        "polyFaces",
        "nurbsCurve",
        "dataReferenceEdits",
        "sceneEdits",
        "componentList",
        "dataPolyComponent",
        "attributeAlias",
        "matrix",
    ] {
        assert!(
            by_type.get(t).copied().unwrap_or(0) > 0,
            "{t} never decoded"
        );
    }
    // Unknown attributes: plug-in nodes the schema does not cover (RenderMan, MASH ...).
    assert!(
        unknown > 0 && unknown < statements / 5,
        "{unknown} of {statements}"
    );
}

#[test]
fn units_convert_values() {
    let text = b"//Maya ASCII 2024 scene\ncurrentUnit -l m -a rad -t ntsc;\ncreateNode transform -n \"a\";\n\tsetAttr \".t\" -type \"double3\" 1 2 3 ;\n\tsetAttr \".rx\" 1.5;\ncreateNode animCurveTL -n \"c\";\n\tsetAttr -s 2 \".ktv[0:1]\"  30 1 60 2;\n";
    let doc = Document::parse(text.to_vec()).unwrap();
    let mut got = Vec::new();
    let mut units = None;
    Walker::new(&doc, Schema::builtin()).for_each(|_, r| got.push(r.unwrap()));
    for s in doc
        .statements()
        .filter(|s| s.command() == Command::CurrentUnit)
    {
        let mut u = mayaio::units::Units::default();
        mayaio::ascii::value::apply_current_unit(&s, &mut u).unwrap();
        units = Some(u);
    }
    let units = units.unwrap();
    let t = got[0].internal_value(&units).unwrap();
    assert_eq!(t.numbers().unwrap(), vec![100.0, 200.0, 300.0]);
    let rx = got[1].internal_value(&units).unwrap();
    assert_eq!(rx.as_f64(), Some(1.5));
    let ktv = got[2].internal_value(&units).unwrap();
    assert_eq!(ktv.numbers().unwrap(), vec![1.0, 100.0, 2.0, 200.0]);
    // As written, too.
    assert_eq!(
        got[2].value.as_ref().unwrap().numbers().unwrap(),
        vec![30.0, 1.0, 60.0, 2.0]
    );
}

/// Groups each mesh node's setAttr statements by attribute base (plug without its last
/// index), in order.
fn mesh_nodes(doc: &Document) -> Vec<(String, Vec<Vec<u32>>)> {
    let mut out: Vec<(String, Vec<Vec<u32>>)> = Vec::new();
    let mut current: Option<usize> = None;
    let mut last_base: Option<String> = None;
    for s in doc.statements() {
        match s.command() {
            Command::CreateNode => {
                let p = s.parse().unwrap();
                let t = p.args.first().map(|a| a.bytes().into_owned());
                if t.as_deref() == Some(b"mesh") {
                    out.push((
                        String::from_utf8_lossy(&s.node_name().unwrap_or_default()).into_owned(),
                        Vec::new(),
                    ));
                    current = Some(out.len() - 1);
                } else {
                    current = None;
                }
                last_base = None;
            }
            Command::Select => current = None,
            Command::SetAttr => {
                if let Some(i) = current {
                    let base = mayaio::ascii::value::peek_plug(s.text())
                        .map(|p| p.without_last_index().to_string());
                    if base.is_some() && base == last_base {
                        out[i].1.last_mut().unwrap().push(s.id());
                    } else {
                        out[i].1.push(vec![s.id()]);
                    }
                    last_base = base;
                }
            }
            _ => {}
        }
    }
    out
}

#[test]
fn corpus_meshes_have_consistent_topology() {
    let files = corpus();
    if files.is_empty() {
        return;
    }
    let schema = Schema::builtin();
    let units = mayaio::units::Units::default();
    let mut meshes = 0;
    let mut chunked = 0;
    let mut faces_total = 0;
    for f in &files {
        let doc = Document::parse(std::fs::read(f).unwrap()).unwrap();
        for (name, groups) in mesh_nodes(&doc) {
            let ctx = DecodeContext::new(schema, &units).with_node_type(Some("mesh"));
            let mut attrs = Vec::new();
            for g in &groups {
                let merged = decode_chunks(g.iter().map(|&id| doc.get(id).unwrap()), &ctx)
                    .unwrap_or_else(|e| panic!("{} {name}: {e}", f.display()));
                if g.len() > 1 && matches!(merged.value, Some(Value::Elements(_))) {
                    chunked += 1;
                    // The concatenation holds every chunk's elements.
                    let Some(Value::Elements(e)) = &merged.value else {
                        unreachable!()
                    };
                    let covered: u64 = e.ranges.iter().map(|(a, b)| b - a + 1).sum();
                    assert_eq!(e.count as u64, covered, "{name} {}", merged.plug);
                    assert_eq!(e.data.len(), e.count * e.width);
                }
                attrs.push(merged);
            }
            let mesh = Mesh::from_set_attrs(&attrs)
                .unwrap_or_else(|e| panic!("{} {name}: {e}", f.display()));
            let faces = attrs.iter().find_map(|a| match (&a.value, a.plug.leaf()) {
                (Some(Value::PolyFaces(p)), "fc") => Some((**p).clone()),
                _ => None,
            });
            let Some(faces) = faces else { continue };
            meshes += 1;
            faces_total += mesh.face_count();
            let problems = mesh.problems(Some(&faces));
            assert!(problems.is_empty(), "{} {name}: {problems:?}", f.display());
            // Counts agree with the statements: faces with .fc's -s, edges with .ed's -s,
            // points with .vt's -s, face-vertices with .fc's -ch.
            let size = |leaf: &str| {
                attrs
                    .iter()
                    .find(|a| a.plug.leaf() == leaf)
                    .and_then(|a| a.size)
            };
            if let Some(n) = size("fc") {
                assert_eq!(mesh.face_count() as u64, n, "{name}");
            }
            if let Some(n) = size("ed") {
                assert_eq!(mesh.edge_count() as u64, n, "{name}");
            }
            if let Some(n) = size("vt") {
                assert!(mesh.vertex_count() as u64 >= n, "{name}");
            }
            let ch: u64 = attrs
                .iter()
                .filter(|a| a.plug.leaf() == "fc")
                .filter_map(|a| a.capacity_hint)
                .sum();
            if ch > 0 {
                let fv = mesh.face_vertex_indices.len() + mesh.hole_vertex_indices.len();
                assert_eq!(fv as u64, ch, "{name}");
            }
            for set in &mesh.uv_sets {
                assert_eq!(set.face_vertex_uvs.len(), mesh.face_vertex_indices.len());
            }
        }
    }
    eprintln!("meshes: {meshes} with faces, {faces_total} faces, {chunked} chunked attributes");
    assert!(meshes > 100, "{meshes}");
    assert!(chunked > 20, "{chunked}");
}

#[test]
fn reference_edits_decode_into_records() {
    let Some(shared) = common::shared() else {
        return;
    };
    let path = shared.join("corpus/ma/maya-usd/test/testSamples/rhino_rig/anim_001.ma");
    let doc = Document::parse(std::fs::read(&path).unwrap()).unwrap();
    let mut edits = None;
    Walker::new(&doc, Schema::builtin()).for_each(|_, r| {
        if let Ok(SetAttr {
            value: Some(Value::ReferenceEdits(e)),
            ..
        }) = r
        {
            if edits.is_none() && e.sections.len() > 1 {
                edits = Some(e);
            }
        }
    });
    let e = edits.expect("the rhino rig's reference edits");
    assert_eq!(e.owner.text(), "rhino_rig_029RN");
    let counts: Vec<(String, usize)> = e
        .sections
        .iter()
        .map(|s| (s.reference_node.text().into_owned(), s.edits.len()))
        .collect();
    assert_eq!(
        counts,
        vec![
            ("rhino_rig_029RN".to_string(), 0),
            ("rhino_rig_029RN".to_string(), 182)
        ]
    );
    // An independent count: the records in the file, by code, from the raw text.
    let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
    let block = &text[text.find("\"dataReferenceEdits\"").unwrap()..];
    let block = &block[..block.find(";\n").unwrap()];
    let by_code = |code: &str| {
        block
            .lines()
            .filter(|l| l.trim_start().starts_with(&format!("{code} ")))
            .count()
    };
    let kinds = |k: RefEditKind| e.edits().filter(|x| x.kind == k).count();
    assert_eq!(kinds(RefEditKind::SetAttr), by_code("2"));
    assert_eq!(kinds(RefEditKind::ConnectAttr), by_code("3"));
    assert_eq!(kinds(RefEditKind::Placeholder), by_code("5"));
    assert_eq!(
        kinds(RefEditKind::SetAttr)
            + kinds(RefEditKind::ConnectAttr)
            + kinds(RefEditKind::Placeholder),
        182
    );
    let set = e.edits().find(|x| x.kind == RefEditKind::SetAttr).unwrap();
    assert_eq!(set.target(), Some("|rhino_rig_030:camera1"));
    assert_eq!(set.set_attr(), Some(("visibility", " 1")));
    let conn = e
        .edits()
        .find(|x| x.kind == RefEditKind::ConnectAttr)
        .unwrap();
    assert_eq!(
        conn.strings()[1],
        "rhino_rig_030:standardSurface2SG.dagSetMembers"
    );
    let ph = e
        .edits()
        .find(|x| x.kind == RefEditKind::Placeholder && x.args[0].as_int() == Some(0))
        .unwrap();
    assert_eq!(ph.strings().len(), 6);
    // Spans point at the argument's bytes in the statement.
    let stmt = doc
        .statements()
        .find(|s| s.text().windows(20).any(|w| w == b"\"dataReferenceEdits\""))
        .unwrap();
    let span = set.args[0].span();
    assert_eq!(&stmt.text()[span], b"\"|rhino_rig_030:camera1\"");
}
