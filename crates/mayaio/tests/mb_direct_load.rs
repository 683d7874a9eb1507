//! The `.mb` scene built straight from the chunks (`Scene::parse`, `scene/mb/load.rs`)
//! against the same bytes read through their `.ma` form (`parse_through_ma`, the path every
//! `.mb` scene took before): every node (name, type, parent, UUID, flags, origin), every
//! statement of every node and its decoded value, connections, relationships, requires,
//! fileInfo, units and problems equal, on every corpus `.mb`.

mod common;

use mayaio::scene::{Layer, LoadOptions, Scene};

/// Everything the comparison looks at, as text, one line per item.
fn picture(scene: &Scene) -> Vec<String> {
    let mut out = vec![format!("nodes {}", scene.node_count())];
    for n in scene.nodes() {
        out.push(format!(
            "node {:?} {:?} parent={:?} uuid={:?} shared={} dag={} locked={} {:?} path={}",
            n.name(),
            n.type_name(),
            n.parent().map(|p| p.name()),
            n.uuid(),
            n.is_shared(),
            n.is_dag(),
            n.is_locked(),
            n.origin(),
            n.path(),
        ));
        for s in n.statements() {
            out.push(format!(
                "  stmt {} {}",
                s.id(),
                String::from_utf8_lossy(s.text())
            ));
        }
        for (s, v) in n.decoded() {
            let v = v.map_err(|e| e.to_string());
            out.push(format!("  value {} {v:?}", s.id()));
        }
        for d in n.dynamic_attributes() {
            out.push(format!("  addAttr {d:?}"));
        }
    }
    for c in scene.connections() {
        out.push(format!("conn {c:?}"));
    }
    for r in scene.relationships() {
        out.push(format!(
            "rel {} {} {:?} {:?}",
            r.statement.id(),
            r.kind,
            r.owner.map(|o| o.name()),
            r.members.iter().map(|m| m.name()).collect::<Vec<_>>()
        ));
    }
    for r in scene.requires() {
        out.push(format!("requires {r:?}"));
    }
    for f in scene.file_info() {
        out.push(format!("fileInfo {f:?}"));
    }
    out.push(format!("units {:?}", scene.units()));
    out.push(format!("version {:?}", scene.version()));
    for p in scene.problems() {
        out.push(format!("problem {p:?}"));
    }
    out
}

fn form_made(scene: &Scene) -> bool {
    match scene.layer() {
        Layer::Binary(m) => m.has_ma(),
        Layer::Ascii(_) => true,
    }
}

#[test]
fn direct_mb_load_equals_the_load_through_the_ma_form() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "corpus .mb files: {}", files.len());
    let (mut compared, mut lazy) = (0, 0);
    for path in &files {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).unwrap();
        let direct = match Scene::parse(bytes.clone()) {
            Ok(s) => s,
            Err(e) => {
                // A file the text path cannot read either (the same error).
                let text = Scene::parse_through_ma(bytes, &LoadOptions::default());
                let text = text.err().map(|e| e.to_string());
                assert_eq!(Some(e.to_string()), text, "{name}: errors differ");
                continue;
            }
        };
        assert!(matches!(direct.layer(), Layer::Binary(_)), "{name}");
        let made_at_load = form_made(&direct);
        let text = Scene::parse_through_ma(bytes.clone(), &LoadOptions::default()).unwrap();
        let (a, b) = (picture(&direct), picture(&text));
        if let Some(i) = (0..a.len().max(b.len())).find(|&i| a.get(i) != b.get(i)) {
            panic!(
                "{name}: the direct load differs from the load through .ma at item {i}:\n direct: {:?}\n  via ma: {:?}",
                a.get(i),
                b.get(i)
            );
        }
        assert_eq!(
            direct.document().to_bytes(),
            text.document().to_bytes(),
            "{name}: .ma forms"
        );
        assert_eq!(direct.to_bytes(), bytes, "{name}: unedited .mb bytes");
        compared += 1;
        if !made_at_load {
            lazy += 1;
        }
        eprintln!(
            "{name}: equal ({} items){}",
            a.len(),
            if made_at_load {
                ", .ma form made at load"
            } else {
                ""
            }
        );
    }
    eprintln!("{compared} files equal, {lazy} loaded without making their .ma form");
    assert!(compared >= 30, "compared {compared}");
    // The point of the direct load: the .ma form is not made unless something needs it.
    assert!(
        lazy * 2 >= compared,
        "only {lazy} of {compared} loads stayed lazy"
    );
}
