//! Every semantic edit on corpus files: the result re-parses, the edit shows in the
//! re-read scene, nothing the edit did not mean to touch moved (no name stops resolving,
//! no error appears), and every byte outside the edited statements is unchanged.

mod common;

use std::collections::HashSet;
use std::ops::Range;

use mayaio::ascii::{Command, Document, Value};
use mayaio::error::Severity;
use mayaio::scene::{
    ConnectOptions, EditReport, NewNode, NewReference, Origin, ReparentOptions, Scene,
};

const INSTANCES: &str =
    "corpus/ma/maya-usd/test/lib/usd/translators/UsdExportInstancesTest/UsdExportInstancesTest.ma";
const RHINO: &str = "corpus/ma/maya-usd/test/testSamples/rhino_rig/anim_001.ma";
/// Two namespaces, one the prefix of the other (`testGeo_normals`, `testGeo_normals_ABC`),
/// relationships, `-p` parents and plugs through the namespace, a `select -ne` block.
const NORMALS: &str =
    "corpus/ma/maya-hydra/test/testSamples/testPassingNormals/test_ImportedAssetsNormals.ma";

fn load(rel: &str) -> Option<(Vec<u8>, Scene)> {
    let shared = common::shared()?;
    let path = shared.join(rel);
    let bytes = std::fs::read(&path).unwrap();
    let scene = Scene::read(&path.to_string_lossy()).unwrap();
    Some((bytes, scene))
}

/// A file cut into the statements an edit may not touch ("kept", by id) and the
/// junctions between them: the bytes between two consecutive kept statements, split at
/// the edited statements that lie there.
struct Layout<'a> {
    kept: Vec<(u32, &'a [u8])>,
    /// `kept.len() + 1` junctions (before the first kept statement, between, after the last).
    junctions: Vec<Junction<'a>>,
}

#[derive(Default)]
struct Junction<'a> {
    /// Bytes around the edited statements (one part when there are none).
    parts: Vec<&'a [u8]>,
    edited: bool,
}

/// `statements`: (id, span, edited) in document order.
fn layout(bytes: &[u8], statements: impl Iterator<Item = (u32, Range<usize>, bool)>) -> Layout<'_> {
    let mut kept = Vec::new();
    let mut junctions = Vec::new();
    let mut current = Junction::default();
    let mut at = 0;
    for (id, span, edited) in statements {
        current.parts.push(&bytes[at..span.start]);
        at = span.end;
        if edited {
            current.edited = true;
        } else {
            // The part before a kept statement ends the junction; the next one starts here.
            let text = &bytes[span];
            kept.push((id, text));
            junctions.push(std::mem::take(&mut current));
        }
    }
    current.parts.push(&bytes[at..]);
    junctions.push(current);
    Layout { kept, junctions }
}

fn trimmed(parts: &[&[u8]]) -> Vec<Vec<u8>> {
    parts
        .iter()
        .map(|p| p.trim_ascii().to_vec())
        .filter(|p| !p.is_empty())
        .collect()
}

/// Re-reads the edited scene and checks that only the reported statements changed: the
/// statements the report does not name are the same statements, in the same order, with
/// the same bytes; the bytes between two of them are identical unless an edited
/// statement lies there, in which case only whitespace next to it may differ (comments
/// and any other text stay).
fn check(original: &[u8], edited: &Scene, report: &EditReport) -> Scene {
    let out = edited.to_bytes();
    let again = Document::parse(out.clone()).expect("the edited file re-parses");
    let ids = edited.document().ids();
    assert_eq!(again.len(), ids.len(), "statement count after re-reading");
    for (s, id) in again.statements().zip(&ids) {
        assert_eq!(s.text(), edited.document().get(*id).unwrap().text());
    }
    let new: HashSet<u32> = report
        .changed
        .iter()
        .chain(&report.inserted)
        .copied()
        .collect();
    let gone: HashSet<u32> = report
        .changed
        .iter()
        .chain(&report.deleted)
        .copied()
        .collect();
    let span = |s: &mayaio::ascii::Statement<'_>| {
        let r = s.span().unwrap();
        r.start as usize..r.end as usize
    };
    let before = Document::parse(original.to_vec()).unwrap();
    let reported = before
        .statements()
        .filter(|s| gone.contains(&s.id()))
        .count();
    assert_eq!(
        reported,
        gone.len(),
        "reported statements exist in the original"
    );
    for id in &report.inserted {
        assert!(
            edited.document().get(*id).is_some_and(|s| s.is_new()),
            "inserted {id} is new"
        );
    }
    let a = layout(
        original,
        before
            .statements()
            .map(|s| (s.id(), span(&s), gone.contains(&s.id()))),
    );
    let b = layout(
        &out,
        again
            .statements()
            .zip(&ids)
            .map(|(s, &id)| (id, span(&s), new.contains(&id))),
    );
    let ka: Vec<u32> = a.kept.iter().map(|k| k.0).collect();
    let kb: Vec<u32> = b.kept.iter().map(|k| k.0).collect();
    assert!(
        ka == kb,
        "the statements outside the report are the same ({} before, {} after)",
        ka.len(),
        kb.len()
    );
    for (x, y) in a.kept.iter().zip(&b.kept) {
        assert_eq!(
            String::from_utf8_lossy(x.1),
            String::from_utf8_lossy(y.1),
            "statement {} kept its bytes",
            x.0
        );
    }
    for (i, (x, y)) in a.junctions.iter().zip(&b.junctions).enumerate() {
        let after = i
            .checked_sub(1)
            .map(|k| String::from_utf8_lossy(a.kept[k].1).into_owned());
        if x.edited || y.edited {
            assert_eq!(
                trimmed(&x.parts),
                trimmed(&y.parts),
                "text around edits after {after:?}"
            );
        } else {
            assert_eq!(
                String::from_utf8_lossy(x.parts[0]),
                String::from_utf8_lossy(y.parts[0]),
                "bytes after {after:?}"
            );
        }
    }
    let scene = Scene::parse(out).unwrap();
    let errors: Vec<_> = scene
        .problems()
        .iter()
        .filter(|p| p.severity == Severity::Error)
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    scene
}

fn unknown(s: &Scene) -> usize {
    s.nodes().filter(|n| n.origin() == Origin::Unknown).count()
}

/// The statements of a file (structural commands) that name node `name` in an argument,
/// found by reading the arguments here, not by the scene model: the node part of a plug
/// or path, split at `|`, with a leading `:` dropped.
fn naming(bytes: &[u8], name: &str) -> Vec<String> {
    let doc = Document::parse(bytes.to_vec()).unwrap();
    let mut out = Vec::new();
    for s in doc.statements() {
        if !matches!(
            s.command(),
            Command::CreateNode
                | Command::ConnectAttr
                | Command::DisconnectAttr
                | Command::Relationship
                | Command::Select
                | Command::Parent
                | Command::LockNode
        ) {
            continue;
        }
        let p = s.parse().unwrap();
        let names = p.args.iter().chain(&p.flag_args).any(|a| {
            let v = a.bytes();
            let v = String::from_utf8_lossy(&v);
            let node = v.split('.').next().unwrap_or("");
            node.split('|')
                .any(|c| c.strip_prefix(':').unwrap_or(c) == name)
        });
        if names {
            out.push(String::from_utf8_lossy(s.text()).into_owned());
        }
    }
    out
}

/// Statements of the original file inside the block a createNode of `name` opens.
fn block_len(bytes: &[u8], name: &str) -> usize {
    let doc = Document::parse(bytes.to_vec()).unwrap();
    let quoted = format!("-n \"{name}\"");
    doc.statements()
        .filter(|s| {
            let create = if s.command() == Command::CreateNode {
                Some(*s)
            } else {
                s.node_context()
            };
            create.is_some_and(|c| {
                c.command() == Command::CreateNode
                    && String::from_utf8_lossy(c.text()).contains(&quoted)
            })
        })
        .count()
}

fn count(text: &[u8], needle: &str) -> usize {
    text.windows(needle.len())
        .filter(|w| *w == needle.as_bytes())
        .count()
}

#[test]
fn set_attr_replaces_inserts_and_selects() {
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .set_attr("persp", "t", None, &[1.0.into(), 2.0.into(), 3.5.into()])
        .unwrap();
    assert_eq!(
        (r.changed.len(), r.inserted.len(), r.deleted.len()),
        (1, 0, 0)
    );
    let again = check(&bytes, &s, &r);
    assert_eq!(
        again
            .get("persp")
            .unwrap()
            .attr("translate")
            .unwrap()
            .numbers(),
        Some(vec![1.0, 2.0, 3.5])
    );

    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .set_attr("|pCube1|pCube2", "tx", None, &[4.0.into()])
        .unwrap();
    assert_eq!(
        (r.changed.len(), r.inserted.len(), r.deleted.len()),
        (0, 1, 0)
    );
    let again = check(&bytes, &s, &r);
    let c = again.get("pCube2").unwrap().channels().unwrap();
    assert_eq!(c.translate[0], 4.0);
    let new = s.document().get(r.inserted[0]).unwrap();
    assert_eq!(
        new.node_context().unwrap().text(),
        b"createNode transform -n \"pCube2\" -p \"pCube1\";",
        "in the node's block"
    );

    // Typed, in Maya's style: `-type "double3"` for a compound Maya writes typed.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .set_attr("pCube4", "t", None, &[0.0.into(), 5.0.into(), 0.0.into()])
        .unwrap();
    let again = check(&bytes, &s, &r);
    let text = String::from_utf8(s.to_bytes()).unwrap();
    assert!(
        text.contains("\tsetAttr \".t\" -type \"double3\" 0 5 0 ;"),
        "Maya's style"
    );
    assert_eq!(
        again.get("pCube4").unwrap().channels().unwrap().translate,
        [0.0, 5.0, 0.0]
    );

    // A string into the select -ne block of a default node that the file already selects.
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let r = s
        .set_attr(
            ":defaultRenderGlobals",
            "ifp",
            Some("string"),
            &["shots/<Scene>".into()],
        )
        .unwrap();
    assert_eq!((r.changed.len(), r.inserted.len()), (0, 1));
    let again = check(&bytes, &s, &r);
    assert!(String::from_utf8_lossy(&s.to_bytes())
        .contains("\tsetAttr \".ifp\" -type \"string\" \"shots/<Scene>\";"));
    let ifp = again
        .get(":defaultRenderGlobals")
        .unwrap()
        .attr("ifp")
        .unwrap();
    assert_eq!(ifp.string().as_deref(), Some("shots/<Scene>"));

    // A default node this file never selects gets a select -ne block.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .set_attr(":defaultLightSet", "vo", None, &[Value::Bool(true)])
        .unwrap();
    assert_eq!(r.inserted.len(), 2);
    let again = check(&bytes, &s, &r);
    assert!(again.get(":defaultLightSet").unwrap().attr("vo").is_some());
    assert!(s.set_attr("nothere", "t", None, &[1.0.into()]).is_err());
    assert!(s.set_attr("persp", "a b", None, &[1.0.into()]).is_err());
}

#[test]
fn create_delete_and_rename_nodes() {
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let before_unknown = unknown(&s);
    let (_, r) = s
        .create_node(&NewNode {
            type_name: "transform".into(),
            name: "rig".into(),
            ..NewNode::default()
        })
        .unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.get("rig").is_ok());
    let (_, r2) = s
        .create_node(&NewNode {
            type_name: "locator".into(),
            name: "pCube2".into(),
            parent: Some("rig".into()),
            uuid: Some("0A1B2C3D-0000-1111-2222-333344445555".into()),
            ..NewNode::default()
        })
        .unwrap();
    // "pCube2" was unique; now every mention of the old one must be a path.
    let both = r.merge(r2);
    let again = check(&bytes, &s, &both);
    let locator = again.get("|rig|pCube2").unwrap();
    assert_eq!(locator.type_name(), Some("locator"));
    assert_eq!(
        locator.uuid().as_deref(),
        Some("0A1B2C3D-0000-1111-2222-333344445555")
    );
    assert_eq!(
        again.get("|pCube1|pCube2").unwrap().type_name(),
        Some("transform")
    );
    assert!(again.get("pCube2").is_err(), "ambiguous now");
    assert_eq!(unknown(&again), before_unknown);
    assert_eq!(again.own_connection_count(), s.own_connection_count());
    assert!(s
        .create_node(&NewNode {
            type_name: "transform".into(),
            name: "rig".into(),
            ..NewNode::default()
        })
        .is_err());
    assert!(s
        .create_node(&NewNode {
            type_name: "transform".into(),
            name: "9x".into(),
            ..NewNode::default()
        })
        .is_err());

    // Deleting an instanced parent keeps the other instances.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let connections = s.own_connection_count();
    let r = s.delete_node("pCube1").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.find("pCube1").is_none());
    assert!(
        naming(&s.to_bytes(), "pCube1").is_empty(),
        "{:?}",
        naming(&s.to_bytes(), "pCube1")
    );
    assert_eq!(unknown(&again), before_unknown, "no name stopped resolving");
    let shape = again.get("pCubeShape1").unwrap();
    assert_eq!(shape.paths(), vec!["|pCube4|pCubeShape1"]);
    assert_eq!(again.get("pCube2").unwrap().paths(), vec!["|pCube4|pCube2"]);
    assert_eq!(again.get("pCube3").unwrap().paths(), vec!["|pCube4|pCube3"]);
    assert_eq!(again.get("pCubeShape2").unwrap().paths().len(), 2);
    // The instances under pCube1 are gone, and with them the connections of their
    // per-instance plugs (`|pCube1|pCubeShape1.iog`); the shapes keep the others.
    let through = |t: &String| {
        let plug = t.split('"').nth(1).unwrap_or("");
        plug.starts_with("|pCube1|") && plug.ends_with(".iog")
    };
    let instance_plugs = naming(&bytes, "pCube1")
        .iter()
        .filter(|t| t.starts_with("connectAttr") && through(t))
        .count();
    assert_eq!(instance_plugs, 3);
    assert_eq!(again.own_connection_count(), connections - instance_plugs);
    let dsm = ".iog\" \":initialShadingGroup.dsm\"";
    assert_eq!(
        count(&s.to_bytes(), dsm),
        count(&bytes, dsm) - instance_plugs
    );
    assert_eq!(
        again
            .get("pCubeShape1")
            .unwrap()
            .input("i")
            .unwrap()
            .source_plug(),
        "polyCube1.out"
    );
    assert!(s.delete_node(":time1").is_err());

    // Deleting a leaf node drops its connections.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s.delete_node("polyCube1").unwrap();
    let again = check(&bytes, &s, &r);
    assert_eq!(again.own_connection_count(), connections - 1);
    assert!(naming(&s.to_bytes(), "polyCube1").is_empty());

    // Renaming rewrites paths through the node.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let mentions = naming(&bytes, "pCube1").len();
    let r = s.rename_node("pCube1", "box").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.find("pCube1").is_none());
    assert!(naming(&s.to_bytes(), "pCube1").is_empty());
    assert_eq!(naming(&s.to_bytes(), "box").len(), mentions);
    assert_eq!(
        again.get("pCubeShape2").unwrap().paths()[0],
        "|box|pCube2|pCubeShape2"
    );
    assert_eq!(again.own_connection_count(), connections);
    assert_eq!(unknown(&again), before_unknown);
    assert!(
        s.rename_node("box", "pCube4").is_err(),
        "a sibling at the world has that name"
    );
}

#[test]
fn delete_node_takes_every_statement_naming_it() {
    // A shading group: its block, its connections both ways, the light-linking
    // relationships that name it.
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let sg = "testGeo_normals:standardSurface5SG";
    let named = naming(&bytes, sg);
    let connects = named
        .iter()
        .filter(|t| t.starts_with("connectAttr"))
        .count();
    let rels = named
        .iter()
        .filter(|t| t.starts_with("relationship"))
        .count();
    assert_eq!((connects, rels), (3, 2), "{named:#?}");
    let block = block_len(&bytes, sg);
    assert!(block >= 2, "createNode, rename -uid ...");
    let n = s.own_connection_count();
    let relationships = s.relationships().len();
    let before_unknown = unknown(&s);
    let r = s.delete_node(sg).unwrap();
    assert_eq!(
        (r.changed.len(), r.inserted.len(), r.deleted.len()),
        (0, 0, block + connects + rels)
    );
    let again = check(&bytes, &s, &r);
    assert!(again.find(sg).is_none());
    assert!(naming(&s.to_bytes(), sg).is_empty());
    assert_eq!(again.own_connection_count(), n - connects);
    assert_eq!(again.relationships().len(), relationships - rels);
    assert_eq!(unknown(&again), before_unknown);

    // A transform with two shapes: they go too, with their connections.
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let family = [
        "testGeo_normals:original",
        "testGeo_normals:originalShape",
        "testGeo_normals:polySurfaceShape2",
    ];
    let mut doomed: HashSet<String> = HashSet::new();
    let mut blocks = 0;
    for f in family {
        doomed.extend(
            naming(&bytes, f)
                .into_iter()
                .filter(|t| !t.starts_with("createNode")),
        );
        blocks += block_len(&bytes, f);
    }
    let connects = doomed
        .iter()
        .filter(|t| t.starts_with("connectAttr"))
        .count();
    assert!(connects >= 1);
    let r = s.delete_node("testGeo_normals:original").unwrap();
    assert_eq!(r.deleted.len(), blocks + doomed.len(), "{doomed:#?}");
    let again = check(&bytes, &s, &r);
    for f in family {
        assert!(again.find(f).is_none(), "{f}");
        assert!(naming(&s.to_bytes(), f).is_empty(), "{f}");
    }
    assert_eq!(again.own_connection_count(), n - connects);
    assert!(
        again.get("testGeo_normals_ABC:originalShape").is_ok(),
        "the other namespace stays"
    );
    assert_eq!(unknown(&again), before_unknown);
}

#[test]
fn rename_node_updates_plugs_parents_and_relationships() {
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let old = "testGeo_normals:standardSurface5SG";
    let new = "testGeo_normals:shotSG";
    let mentions = naming(&bytes, old);
    let n = s.own_connection_count();
    let r = s.rename_node(old, new).unwrap();
    // The createNode and every statement that names it; nothing else.
    assert_eq!(r.changed.len(), mentions.len(), "{r:?}");
    let again = check(&bytes, &s, &r);
    assert!(again.find(old).is_none());
    assert!(naming(&s.to_bytes(), old).is_empty());
    assert_eq!(naming(&s.to_bytes(), new).len(), mentions.len());
    assert_eq!(again.own_connection_count(), n);
    let sg = again.get(new).unwrap();
    assert_eq!(
        sg.input("ss").unwrap().source_plug(),
        "testGeo_normals:testShader.oc"
    );
    assert_eq!(
        again
            .relationships()
            .iter()
            .filter(|r| r.members.iter().any(|m| m.name() == new))
            .count(),
        2,
        "light linking follows"
    );

    // A transform: its shapes' `-p` follow.
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let r = s
        .rename_node("testGeo_normals:original", "testGeo_normals:geo")
        .unwrap();
    let again = check(&bytes, &s, &r);
    assert_eq!(
        again.get("testGeo_normals:originalShape").unwrap().path(),
        "|testGeo_normals:geo|testGeo_normals:originalShape"
    );
    assert_eq!(
        again.get("testGeo_normals_ABC:original").unwrap().path(),
        "|testGeo_normals_ABC:original"
    );
    assert!(naming(&s.to_bytes(), "testGeo_normals:original").is_empty());
}

#[test]
fn rename_namespace_everywhere() {
    // Plugs, `-p` parents, relationships; the namespace that only shares the prefix stays.
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let in_ns = s
        .nodes()
        .filter(|n| n.namespace() == "testGeo_normals")
        .count();
    let in_abc = s
        .nodes()
        .filter(|n| n.namespace() == "testGeo_normals_ABC")
        .count();
    assert!(in_ns >= 6 && in_abc >= 2, "{in_ns} {in_abc}");
    let abc_mentions = count(&bytes, "testGeo_normals_ABC:");
    let n = s.own_connection_count();
    let before_unknown = unknown(&s);
    let r = s.rename_namespace("testGeo_normals", "shot").unwrap();
    let again = check(&bytes, &s, &r);
    let out = s.to_bytes();
    assert_eq!(
        again.nodes().filter(|n| n.namespace() == "shot").count(),
        in_ns
    );
    assert_eq!(
        again
            .nodes()
            .filter(|n| n.namespace() == "testGeo_normals")
            .count(),
        0
    );
    assert_eq!(
        again
            .nodes()
            .filter(|n| n.namespace() == "testGeo_normals_ABC")
            .count(),
        in_abc
    );
    assert_eq!(count(&out, "testGeo_normals:"), 0);
    assert_eq!(count(&out, "testGeo_normals_ABC:"), abc_mentions);
    assert_eq!(count(&out, "\"shot:"), count(&bytes, "\"testGeo_normals:"));
    assert_eq!(again.own_connection_count(), n);
    assert_eq!(unknown(&again), before_unknown);
    assert_eq!(
        again.get("shot:originalShape").unwrap().path(),
        "|shot:original|shot:originalShape"
    );
    let linked = again
        .relationships()
        .iter()
        .filter(|r| {
            r.members
                .iter()
                .any(|m| m.name() == "shot:standardSurface5SG")
        })
        .count();
    assert_eq!(linked, 2);
    assert!(s.rename_namespace("nowhere", "x").is_err());
    assert!(s.rename_namespace("shot", "9 bad").is_err());

    // `parent` arguments.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s.rename_namespace("ns", "props").unwrap();
    let again = check(&bytes, &s, &r);
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    assert!(text.contains(
        "parent -s -nc -r -add \"|props:group1|props:pCube5|props:pCubeShape5\" \"props:pCube6\" ;"
    ));
    assert_eq!(again.get("props:pCubeShape5").unwrap().paths().len(), 2);
    assert_eq!(
        again
            .get("props:pCubeShape5")
            .unwrap()
            .input("i")
            .unwrap()
            .source_plug(),
        "props:polyCube1.out"
    );
    assert!(!text.contains("\"ns:") && !text.contains("|ns:"));

    // A deferred reference: `file -ns` and the reference edits follow; file paths do not.
    let Some((bytes, mut s)) = load(RHINO) else {
        return;
    };
    assert_eq!(s.references().len(), 1);
    let paths_before = count(&bytes, "rhino_rig_030.ma");
    let r = s.rename_namespace("rhino_rig_030", "rhino").unwrap();
    let reference = &s.references()[0];
    assert!(
        r.changed.contains(&reference.statement) && r.changed.contains(&reference.preload.unwrap())
    );
    let again = check(&bytes, &s, &r);
    assert_eq!(again.references()[0].namespace.as_deref(), Some("rhino"));
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    assert!(
        text.contains("\"|rhino:camera1\" \"visibility\""),
        "reference edits follow"
    );
    assert!(!text.contains("rhino_rig_030:"));
    assert_eq!(
        count(text.as_bytes(), "rhino_rig_030.ma"),
        paths_before,
        "paths stay"
    );
    assert!(text.contains("file -r -ns \"rhino\" -dr 1 -rfn \"rhino_rig_029RN\""));
}

#[test]
fn reparent_moves_adds_instances_and_unparents() {
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let before_unknown = unknown(&s);
    let r = s
        .reparent(
            "|pCube1|pCube2",
            Some("ns:group2"),
            ReparentOptions::default(),
        )
        .unwrap();
    let again = check(&bytes, &s, &r);
    let p2 = again.get("pCube2").unwrap();
    assert!(
        p2.paths().contains(&"|ns:group2|pCube2".to_string()),
        "{:?}",
        p2.paths()
    );
    assert!(!p2.paths().iter().any(|p| p.starts_with("|pCube1|")));
    assert_eq!(unknown(&again), before_unknown);
    assert_eq!(
        again
            .get("pCubeShape2")
            .unwrap()
            .input("i")
            .unwrap()
            .source_plug(),
        "polyCube2.out"
    );
    // A per-instance plug through the moved instance names its new path.
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    assert!(
        text.contains(
            "connectAttr \"|ns:group2|pCube2|pCubeShape2.iog\" \":initialShadingGroup.dsm\" -na;"
        ),
        "instance path follows"
    );
    // (Statements before the new `parent` ran when the old path was right; they stay.)
    assert!(!text.contains("connectAttr \"|pCube1|pCube2|"));
    assert!(
        text.contains("parent -s -nc -r -add \"|pCube1|pCube2|pCubeShape2\" \"|pCube1|pCube3\" ;")
    );
    assert!(
        s.reparent("ns:group2", Some("pCube2"), ReparentOptions::default())
            .is_err(),
        "cycle"
    );

    // To the world: later statements that named it by its old path follow.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .reparent("ns:pCube5", None, ReparentOptions::default())
        .unwrap();
    let again = check(&bytes, &s, &r);
    assert_eq!(again.get("ns:pCube5").unwrap().paths(), vec!["|ns:pCube5"]);
    let shape = again.get("ns:pCubeShape5").unwrap();
    assert!(
        shape
            .paths()
            .contains(&"|ns:pCube5|ns:pCubeShape5".to_string()),
        "{:?}",
        shape.paths()
    );
    assert_eq!(shape.input("i").unwrap().source_plug(), "ns:polyCube1.out");
    assert!(again.get("ns:group1").unwrap().children().is_empty());
    assert_eq!(unknown(&again), before_unknown);

    // `-add`: one more instance.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .reparent(
            "pCube4",
            Some("ns:group1"),
            ReparentOptions {
                add: true,
                ..ReparentOptions::default()
            },
        )
        .unwrap();
    assert_eq!(r.inserted.len(), 1);
    let again = check(&bytes, &s, &r);
    let mut paths = again.get("pCube4").unwrap().paths();
    paths.sort();
    assert_eq!(paths, vec!["|ns:group1|pCube4", "|pCube4"]);
    assert!(
        String::from_utf8_lossy(s.document().get(r.inserted[0]).unwrap().text()).contains("-add")
    );
}

#[test]
fn connect_and_disconnect() {
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let n = s.own_connection_count();
    let r = s
        .connect("persp.tx", "top.tx", ConnectOptions::default())
        .unwrap();
    let again = check(&bytes, &s, &r);
    assert_eq!(again.own_connection_count(), n + 1);
    assert_eq!(
        again.get("top").unwrap().input("tx").unwrap().source_plug(),
        "persp.tx"
    );
    assert!(
        s.connect("persp.tx", "top.tx", ConnectOptions::default())
            .is_err(),
        "already connected"
    );
    assert!(s
        .connect("front.tx", "top.tx", ConnectOptions::default())
        .is_err());
    let r2 = s
        .connect(
            "front.tx",
            "top.tx",
            ConnectOptions {
                force: true,
                ..ConnectOptions::default()
            },
        )
        .unwrap();
    assert_eq!(r2.deleted.len(), 1, "the old connectAttr goes");
    let again = check(&bytes, &s, &r.clone().merge(r2.clone()));
    assert_eq!(
        again.get("top").unwrap().input("tx").unwrap().source_plug(),
        "front.tx"
    );
    let r3 = s.disconnect("front.tx", "top.tx").unwrap();
    // Connected, replaced, disconnected: as if nothing happened, byte for byte.
    let all = r.merge(r2).merge(r3);
    assert_eq!(all, EditReport::default());
    let again = check(&bytes, &s, &all);
    assert_eq!(s.to_bytes(), bytes);
    assert_eq!(again.own_connection_count(), n);
    assert!(s.disconnect("front.tx", "top.tx").is_err());

    // An existing connection (named through an instance path), and `-na`/`-l`.
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .disconnect("polyCube1.out", "|pCube1|pCubeShape1.i")
        .unwrap();
    assert_eq!(r.deleted.len(), 1);
    let again = check(&bytes, &s, &r);
    assert!(again.get("pCubeShape1").unwrap().input("i").is_none());
    assert_eq!(again.own_connection_count(), n - 1);
    let r2 = s
        .connect(
            "polyCube2.out",
            ":initialShadingGroup.dsm",
            ConnectOptions {
                next_available: true,
                lock: true,
                ..ConnectOptions::default()
            },
        )
        .unwrap();
    let text =
        String::from_utf8_lossy(s.document().get(r2.inserted[0]).unwrap().text()).into_owned();
    assert!(text.contains("-na") && text.contains("-l on"), "{text}");
    let again = check(&bytes, &s, &r.merge(r2));
    assert_eq!(again.own_connection_count(), n);
}

#[test]
fn requires_and_file_info() {
    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .add_requires("studioTools", "1.2", &["studioNode"], &[])
        .unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again
        .requires()
        .iter()
        .any(|q| q.plugin == "studioTools" && q.node_types == ["studioNode"]));
    let r2 = s.set_file_info("studio", "shot 12").unwrap();
    assert_eq!(r2.inserted.len(), 1);
    let again = check(&bytes, &s, &r.merge(r2));
    assert_eq!(again.file_info_value("studio"), Some("shot 12"));
    assert!(again.requires().iter().any(|q| q.plugin == "studioTools"));

    // Replacing a requires line: the same statement, new version and types.
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let r = s
        .add_requires(
            "mayaUsdPlugin",
            "0.29.0",
            &["mayaUsdLayerManager"],
            &["pxrUsdStageData"],
        )
        .unwrap();
    assert_eq!((r.changed.len(), r.inserted.len()), (1, 0));
    let again = check(&bytes, &s, &r);
    let q = again
        .requires()
        .iter()
        .find(|q| q.plugin == "mayaUsdPlugin")
        .unwrap();
    assert_eq!(
        (q.version.as_str(), q.data_types.as_slice()),
        ("0.29.0", &["pxrUsdStageData".to_string()][..])
    );

    // Removing a plug-in removes every line that requires it (this file has two).
    let Some((bytes, mut s)) = load(NORMALS) else {
        return;
    };
    let lines = count(&bytes, "requires \"stereoCamera\"");
    assert_eq!(lines, 2);
    let r = s.remove_requires("stereoCamera").unwrap();
    assert_eq!(r.deleted.len(), lines);
    let again = check(&bytes, &s, &r);
    assert!(!again.requires().iter().any(|q| q.plugin == "stereoCamera"));
    assert!(s.remove_requires("stereoCamera").is_err());

    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s.set_file_info("application", "mayaio").unwrap();
    assert_eq!(r.changed.len(), 1);
    let again = check(&bytes, &s, &r);
    assert_eq!(again.file_info_value("application"), Some("mayaio"));

    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s.remove_file_info("osv").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.file_info_value("osv").is_none());
    assert_eq!(again.file_info().len(), s.file_info().len());
    assert!(s.remove_file_info("osv").is_err());
}

#[test]
fn references_add_retarget_remove() {
    let Some((bytes, mut s)) = load(RHINO) else {
        return;
    };
    let r = s
        .retarget_reference("rhino_rig_029RN", "/assets/rhino/rig_v2.ma")
        .unwrap();
    assert_eq!(r.changed.len(), 2, "file -r and its preload record");
    let again = check(&bytes, &s, &r);
    assert_eq!(again.references()[0].path, "/assets/rhino/rig_v2.ma");
    assert_eq!(
        again.references()[0]
            .preload
            .map(|p| again.document().get(p).is_some()),
        Some(true)
    );
    let r2 = s
        .retarget_reference("rhino_rig_030", "/assets/rhino/rig_v3.mb")
        .unwrap();
    let again = check(&bytes, &s, &r.merge(r2));
    assert_eq!(again.references()[0].path, "/assets/rhino/rig_v3.mb");
    assert_eq!(
        again.references()[0].file_type.as_deref(),
        Some("mayaBinary")
    );

    let Some((bytes, mut s)) = load(RHINO) else {
        return;
    };
    let r = s.remove_reference("rhino_rig_030").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.references().is_empty());
    assert!(again.find("rhino_rig_029RN").is_none());
    assert!(naming(&s.to_bytes(), "rhino_rig_029RN").is_empty());
    assert_eq!(count(&s.to_bytes(), "file -r"), 0);
    assert_eq!(
        again
            .nodes()
            .filter(|n| n.namespace() == "rhino_rig_030")
            .count(),
        0
    );
    assert_eq!(
        again
            .nodes()
            .filter(|n| n.origin() == Origin::Unloaded)
            .count(),
        0
    );
    assert!(s.remove_reference("rhino_rig_030").is_err());

    let Some((bytes, mut s)) = load(INSTANCES) else {
        return;
    };
    let r = s
        .add_reference(&NewReference {
            path: "props/chair.ma".into(),
            namespace: "chair".into(),
            deferred: true,
            ..NewReference::default()
        })
        .unwrap();
    let again = check(&bytes, &s, &r);
    let refs = again.references();
    assert_eq!(refs.len(), 1);
    assert_eq!(refs[0].namespace.as_deref(), Some("chair"));
    assert_eq!(refs[0].reference_node.as_deref(), Some("chairRN"));
    assert!(refs[0].deferred && refs[0].preload.is_some());
    assert_eq!(again.get("chairRN").unwrap().type_name(), Some("reference"));
    assert!(s
        .add_reference(&NewReference {
            path: "x.ma".into(),
            namespace: "chair".into(),
            ..NewReference::default()
        })
        .is_err());
    // Added, then removed: the file is as it was.
    let r2 = s.remove_reference("chair").unwrap();
    let all = r.merge(r2);
    assert_eq!(all, EditReport::default());
    check(&bytes, &s, &all);
    assert_eq!(s.to_bytes(), bytes);
}
