//! Every .ma of the shared corpus loads as a scene; node, connection and reference counts
//! agree with an independent count made here from the file's lines (Maya writes each
//! top-level statement at the start of a line), and the model is self-consistent.

mod common;

use mayaio::scene::{Origin, Scene};

/// Counts by the first word of each line outside strings: a crude reading that does not
/// share code with the scanner or the parser.
struct LineCounts {
    create_node: usize,
    connect_attr: usize,
    disconnect_attr: usize,
    file_reference: usize,
}

fn line_counts(text: &str) -> LineCounts {
    let mut c = LineCounts {
        create_node: 0,
        connect_attr: 0,
        disconnect_attr: 0,
        file_reference: 0,
    };
    for line in text.lines() {
        // Top-level statements start in column 0; their words are never inside a
        // string that began on an earlier line in the corpus files (checked by the
        // lossless reader's own tests).
        let mut words = line.split_whitespace();
        match words.next() {
            Some("createNode") if !line.starts_with(char::is_whitespace) => c.create_node += 1,
            Some("connectAttr") if !line.starts_with(char::is_whitespace) => c.connect_attr += 1,
            Some("disconnectAttr") if !line.starts_with(char::is_whitespace) => {
                c.disconnect_attr += 1
            }
            Some("file") if !line.starts_with(char::is_whitespace) && words.any(|w| w == "-r") => {
                c.file_reference += 1
            }
            _ => {}
        }
    }
    c
}

#[test]
fn every_corpus_scene_loads_with_independent_counts() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]);
    assert!(files.len() >= 160, "corpus has {} files", files.len());
    let mut totals = (0usize, 0usize, 0usize);
    for f in &files {
        let name = f.to_string_lossy();
        let bytes = std::fs::read(f).unwrap();
        let text = String::from_utf8_lossy(&bytes);
        let want = line_counts(&text);
        let scene = Scene::read(&name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(scene.created_count(), want.create_node, "{name}: nodes");
        assert_eq!(
            scene.own_connection_count() + want.disconnect_attr,
            want.connect_attr,
            "{name}: connections"
        );
        assert_eq!(
            scene.references().len(),
            want.file_reference,
            "{name}: references"
        );
        let by_type: usize = scene.created_type_counts().values().sum();
        assert_eq!(by_type, want.create_node, "{name}: node types");
        // Unchanged scenes write their input.
        assert_eq!(scene.to_bytes(), bytes, "{name}: bytes");
        // Every DAG path of every node resolves back to the node; the short name too.
        for n in scene.nodes() {
            if n.is_dag() {
                for p in n.paths().iter().take(4) {
                    assert_eq!(scene.resolve(p), Ok(n.id()), "{name}: path {p}");
                }
            }
            let short = n.short_name();
            assert_eq!(
                scene.resolve(&short),
                Ok(n.id()),
                "{name}: short name {short}"
            );
            // Parents and children agree.
            for c in n.children() {
                assert!(
                    c.parents().contains(&n),
                    "{name}: {} child {}",
                    n.path(),
                    c.path()
                );
            }
            if n.is_transform() {
                let m = n.world_matrix().unwrap();
                assert!(
                    m.iter().flatten().all(|v| v.is_finite()),
                    "{name}: {}",
                    n.path()
                );
            }
        }
        for c in scene.connections() {
            assert!(!c.source_attr().is_empty() && !c.destination_attr().is_empty());
        }
        let errors: Vec<_> = scene
            .problems()
            .iter()
            .filter(|p| p.severity == mayaio::error::Severity::Error)
            .collect();
        assert!(errors.is_empty(), "{name}: {errors:?}");
        totals.0 += scene.created_count();
        totals.1 += scene.own_connection_count();
        totals.2 += scene
            .nodes()
            .filter(|n| n.origin() == Origin::Default)
            .count();
    }
    eprintln!(
        "{} files: {} created nodes, {} connections, {} default-node placeholders",
        files.len(),
        totals.0,
        totals.1,
        totals.2
    );
}
