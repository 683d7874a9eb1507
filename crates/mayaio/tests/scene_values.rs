//! Typed values through the scene: node type, addAttr definitions, currentUnit and chunk
//! runs all reach the decoder; on the corpus every node's values decode and every mesh
//! node that carries geometry yields consistent topology.

mod common;

use mayaio::ascii::value::Value;
use mayaio::scene::Scene;

fn scene(body: &str) -> Scene {
    let text = format!(
        "//Maya ASCII 2024 scene\n//Name: t.ma\n//Codeset: UTF-8\nrequires maya \"2024\";\n{body}\n// End of t.ma\n"
    );
    Scene::parse(text.into_bytes()).unwrap()
}

#[test]
fn values_are_typed_by_node_type_dynamic_attributes_and_units() {
    let s = scene(concat!(
        "currentUnit -l mm -a deg -t film;\n",
        "createNode transform -n \"a\";\n",
        "\taddAttr -ci true -sn \"wt\" -ln \"weight\" -at \"double\" -min 0 -max 1;\n",
        "\taddAttr -ci true -sn \"lbl\" -ln \"label\" -dt \"string\";\n",
        "\tsetAttr \".t\" -type \"double3\" 10 20 30 ;\n",
        "\tsetAttr \".rx\" 90;\n",
        "\tsetAttr \".wt\" 0.25;\n",
        "\tsetAttr \".lbl\" -type \"string\" \"hello\";\n",
        "\tsetAttr \".zz\" 3;\n",
    ));
    let a = s.get("a").unwrap();
    match a.value("translate").unwrap() {
        Some(Value::Numeric(n)) => assert_eq!(n.as_slice(), &[10.0, 20.0, 30.0]),
        other => panic!("{other:?}"),
    }
    // Short and long names reach the same statement; internal units convert mm -> cm and
    // degrees -> radians.
    let t = a.attr("t").unwrap().decode().unwrap();
    assert_eq!(t.len(), 1);
    let units = s.units();
    let internal = t[0].internal_value(&units).unwrap();
    assert_eq!(internal.numbers().unwrap(), vec![1.0, 2.0, 3.0]);
    let rx = a.attr("rotateX").unwrap().decode().unwrap();
    let rad = rx[0].internal_value(&units).unwrap().as_f64().unwrap();
    assert!((rad - std::f64::consts::FRAC_PI_2).abs() < 1e-12, "{rad}");
    // The file's own attributes are typed by their addAttr.
    let wt = a.attr("weight").unwrap().decode().unwrap();
    assert!(wt[0].dynamic);
    assert_eq!(a.value("wt").unwrap().unwrap().as_f64(), Some(0.25));
    assert_eq!(
        a.value("label").unwrap().unwrap().as_str().unwrap(),
        "hello"
    );
    // Nobody defines `.zz`: said, not guessed.
    let zz = a.attr("zz").unwrap().decode().unwrap();
    assert!(zz[0].unknown_attribute);
    assert!(matches!(zz[0].value, Some(Value::Untyped(_))));
    assert_eq!(a.dynamic_attributes().len(), 2);
}

#[test]
fn chunk_runs_decode_as_one_value_and_meshes_come_out_whole() {
    // A unit square in two chunks of points, one chunk of edges and two of faces.
    let s = scene(concat!(
        "createNode transform -n \"sq\";\n",
        "createNode mesh -n \"sqShape\" -p \"sq\";\n",
        "\tsetAttr -s 4 \".vt\";\n",
        "\tsetAttr \".vt[0:1]\" -type \"float3\" 0 0 0 1 0 0;\n",
        "\tsetAttr \".vt[2:3]\" 1 1 0 0 1 0;\n",
        "\tsetAttr -s 5 \".ed[0:4]\" 0 1 0 1 2 0 2 3 0 3 0 0 0 2 0;\n",
        "\tsetAttr -s 2 -ch 6 \".fc[0]\" -type \"polyFaces\" f 3 0 1 -5;\n",
        "\tsetAttr \".fc[1]\" -type \"polyFaces\" f 3 4 2 3;\n",
    ));
    let shape = s.get("sqShape").unwrap();
    let vt = shape.attr("vt").unwrap().decode().unwrap();
    // `-s 4 ".vt"` sizes the multi; the two range chunks are one value.
    let points: Vec<_> = vt.iter().filter(|g| g.value.is_some()).collect();
    assert_eq!(points.len(), 1, "{vt:?}");
    let mesh = shape
        .mesh()
        .unwrap()
        .expect("a mesh that carries its geometry");
    assert_eq!(mesh.vertex_count(), 4);
    assert_eq!(mesh.edge_count(), 5);
    assert_eq!(mesh.face_count(), 2);
    assert_eq!(mesh.face_vertex_indices.len(), 6);
    assert!(mesh.problems(None).is_empty(), "{:?}", mesh.problems(None));
    // The transform is not a mesh; nor is a mesh fed only by its history.
    assert!(s.get("sq").unwrap().mesh().unwrap().is_none());
    let h = scene("createNode mesh -n \"m\";\n\tsetAttr \".vir\" yes;\n");
    assert!(h.get("m").unwrap().mesh().unwrap().is_none());
}

#[test]
fn the_last_set_attr_wins() {
    let s = scene(concat!(
        "createNode transform -n \"a\";\n",
        "\tsetAttr \".tx\" 1;\n",
        "select -ne \"a\";\n",
        "\tsetAttr \".tx\" 5;\n",
    ));
    let a = s.get("a").unwrap();
    assert_eq!(a.attr("tx").unwrap().decode().unwrap().len(), 2);
    assert_eq!(a.value("tx").unwrap().unwrap().as_f64(), Some(5.0));
}

#[test]
fn every_corpus_node_value_decodes_and_meshes_are_consistent() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]);
    assert!(files.len() > 20, "{}", files.len());
    let (mut values, mut opaque, mut meshes, mut curves) = (0usize, 0usize, 0usize, 0usize);
    let mut failures = Vec::new();
    for f in &files {
        let s = Scene::read(&f.to_string_lossy()).unwrap();
        for node in s.nodes() {
            for (stmt, r) in node.decoded() {
                match r {
                    Ok(v) => {
                        values += 1;
                        opaque += usize::from(v.value.as_ref().is_some_and(Value::is_opaque));
                    }
                    Err(e) => failures.push(format!("{}:{}: {e}", f.display(), stmt.location())),
                }
            }
            match node.mesh() {
                Ok(Some(m)) => {
                    meshes += 1;
                    let counts: usize = m.face_vertex_counts.iter().map(|&c| c as usize).sum();
                    assert_eq!(counts, m.face_vertex_indices.len(), "{}", node.name());
                    assert!(
                        m.face_vertex_indices
                            .iter()
                            .all(|&i| (i as usize) < m.vertex_count()),
                        "{} {}",
                        f.display(),
                        node.name()
                    );
                }
                Ok(None) => {}
                Err(e) => failures.push(format!("{} {}: mesh: {e}", f.display(), node.name())),
            }
            if let Ok(Some(c)) = node.nurbs_curve() {
                curves += 1;
                assert!(!c.points().is_empty(), "{}", node.name());
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} failures: {:#?}",
        failures.len(),
        &failures[..failures.len().min(20)]
    );
    assert!(values > 40_000, "{values}");
    assert!(meshes > 100, "{meshes}");
    assert!(curves > 0, "{curves}");
    eprintln!("{values} values ({opaque} opaque plug-in payloads), {meshes} meshes, {curves} nurbs curves");
}

#[test]
fn compounds_serialize_only_their_numbers_and_decode_all_matches_decoded() {
    let s = scene("createNode transform -n \"a\";\n\tsetAttr \".t\" -type \"double3\" 1 2 3 ;\n\tsetAttr \".s\" -type \"double3\" 2 2 2 ;\n");
    let a = s.get("a").unwrap();
    let json = serde_json::to_value(a.value("t").unwrap().unwrap()).unwrap();
    assert_eq!(
        json.to_string().matches("\"values\":[1.0,2.0,3.0]").count(),
        1,
        "{json}"
    );
    let one: Vec<usize> = s.decode_all(1, |_, v| v.len());
    let many: Vec<usize> = s.decode_all(0, |_, v| v.len());
    assert_eq!(one, many);
    assert_eq!(one.iter().sum::<usize>(), 2);
}

#[test]
fn rename_with_the_long_uuid_flag_sets_the_uuid_not_the_name() {
    let s = scene("createNode animCurveTL -n \"c\";\n\trename -uuid \"0F1E2D3C-0000-1111-2222-333344445555\";\n");
    let c = s.get("c").expect("still named c");
    assert_eq!(
        c.uuid().as_deref(),
        Some("0F1E2D3C-0000-1111-2222-333344445555")
    );
}

#[test]
fn referenced_nodes_keep_their_dag_place_and_values_come_from_the_referenced_file() {
    use mayaio::scene::{LoadOptions, ReferenceMode};
    let dir = tempfile::tempdir().unwrap();
    let head = "//Maya ASCII 2024 scene\n//Codeset: UTF-8\nrequires maya \"2024\";\n";
    std::fs::write(
        dir.path().join("prop.ma"),
        format!("{head}currentUnit -l m;\ncreateNode transform -n \"crate\";\n\tsetAttr \".t\" -type \"double3\" 0 2 0 ;\ncreateNode mesh -n \"crateShape\" -p \"crate\";\n"),
    )
    .unwrap();
    let shot = dir.path().join("shot.ma");
    std::fs::write(
        &shot,
        "//Maya ASCII 2024 scene\n//Codeset: UTF-8\nfile -r -ns \"prop\" -dr 1 -rfn \"propRN\" -typ \"mayaAscii\" \"prop.ma\";\nrequires maya \"2024\";\ncreateNode shadingEngine -n \"sg\";\nconnectAttr \"prop:crateShape.iog\" \"sg.dsm\" -na;\n",
    )
    .unwrap();
    let options = LoadOptions {
        references: ReferenceMode::All,
        ..LoadOptions::default()
    };
    let s = Scene::read_with(
        &mayaio::io::Opener::new(),
        &shot.to_string_lossy(),
        &options,
    )
    .unwrap();
    let roots: Vec<String> = s.roots().iter().map(|n| n.name()).collect();
    assert_eq!(
        roots,
        vec!["prop:crate".to_string()],
        "the shape sits under its transform only"
    );
    let shape = s.get("prop:crateShape").unwrap();
    assert_eq!(shape.path(), "|prop:crate|prop:crateShape");
    // The referenced file's own setAttr, in its own units (metres).
    let crate_ = s.get("prop:crate").unwrap();
    let t = crate_.attr("t").unwrap().decode().unwrap();
    assert_eq!(
        t[0].value.as_ref().unwrap().numbers().unwrap(),
        vec![0.0, 2.0, 0.0]
    );
    let internal = t[0].internal_value(&mayaio::units::Units {
        linear: mayaio::units::LinearUnit::Meter,
        ..Default::default()
    });
    assert_eq!(internal.unwrap().numbers().unwrap(), vec![0.0, 200.0, 0.0]);
}
