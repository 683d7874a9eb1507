//! Every semantic edit on corpus files: the result re-parses, the edit shows in the
//! re-read scene, nothing the edit did not mean to touch moved (no name stops resolving,
//! no error appears), and every byte outside the edited statements is unchanged.

mod common;

use std::collections::HashSet;
use std::ops::Range;

use mayaio::ascii::scene::{ConnectOptions, EditReport, NewNode, NewReference, Origin, ReparentOptions, Scene};
use mayaio::ascii::{Document, Value};
use mayaio::error::Severity;

const INSTANCES: &str = "corpus/ma/maya-usd/test/lib/usd/translators/UsdExportInstancesTest/UsdExportInstancesTest.ma";
const RHINO: &str = "corpus/ma/maya-usd/test/testSamples/rhino_rig/anim_001.ma";

fn load(rel: &str) -> Option<(Vec<u8>, Scene)> {
    let shared = common::shared()?;
    let path = shared.join(rel);
    let bytes = std::fs::read(&path).unwrap();
    let scene = Scene::read(&path.to_string_lossy()).unwrap();
    Some((bytes, scene))
}

/// The bytes between cuts, each trimmed of the whitespace next to a cut (an edited
/// statement brings its own line break and indentation).
fn segments(bytes: &[u8], mut cuts: Vec<Range<usize>>) -> Vec<Vec<u8>> {
    cuts.sort_by_key(|r| r.start);
    let mut out = Vec::new();
    let mut at = 0;
    let trim = |s: &[u8], left: bool, right: bool| -> Vec<u8> {
        let mut s = s;
        if left {
            while s.first().is_some_and(u8::is_ascii_whitespace) {
                s = &s[1..];
            }
        }
        if right {
            while s.last().is_some_and(u8::is_ascii_whitespace) {
                s = &s[..s.len() - 1];
            }
        }
        s.to_vec()
    };
    for (i, c) in cuts.iter().enumerate() {
        out.push(trim(&bytes[at..c.start], i > 0, true));
        at = c.end;
    }
    out.push(trim(&bytes[at..], !cuts.is_empty(), false));
    out.retain(|s| !s.is_empty());
    out
}

/// Re-reads the edited scene and checks that only the reported statements changed.
fn check(original: &[u8], edited: &Scene, report: &EditReport) -> Scene {
    let out = edited.to_bytes();
    let again = Document::parse(out.clone()).expect("the edited file re-parses");
    let ids = edited.document().ids();
    assert_eq!(again.len(), ids.len(), "statement count after re-reading");
    for (s, id) in again.statements().zip(&ids) {
        assert_eq!(s.text(), edited.document().get(*id).unwrap().text());
    }
    let new: HashSet<u32> = report.changed.iter().chain(&report.inserted).copied().collect();
    let gone: HashSet<u32> = report.changed.iter().chain(&report.deleted).copied().collect();
    let cuts_out: Vec<Range<usize>> = again
        .statements()
        .zip(&ids)
        .filter(|(_, id)| new.contains(id))
        .map(|(s, _)| {
            let r = s.span().unwrap();
            r.start as usize..r.end as usize
        })
        .collect();
    let before = Document::parse(original.to_vec()).unwrap();
    let cuts_in: Vec<Range<usize>> = before
        .statements()
        .filter(|s| gone.contains(&s.id()))
        .map(|s| {
            let r = s.span().unwrap();
            r.start as usize..r.end as usize
        })
        .collect();
    assert_eq!(cuts_in.len(), gone.len(), "reported statements exist in the original");
    let a = segments(original, cuts_in);
    let b = segments(&out, cuts_out);
    assert_eq!(a.len(), b.len(), "untouched parts");
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(String::from_utf8_lossy(x), String::from_utf8_lossy(y));
    }
    let scene = Scene::parse(out).unwrap();
    let errors: Vec<_> = scene.problems().iter().filter(|p| p.severity == Severity::Error).collect();
    assert!(errors.is_empty(), "{errors:?}");
    scene
}

fn unknown(s: &Scene) -> usize {
    s.nodes().filter(|n| n.origin() == Origin::Unknown).count()
}

#[test]
fn set_attr_replaces_inserts_and_selects() {
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.set_attr("persp", "t", None, &[1.0.into(), 2.0.into(), 3.5.into()]).unwrap();
    assert_eq!(r.changed.len(), 1);
    let again = check(&bytes, &s, &r);
    assert_eq!(again.get("persp").unwrap().attr("translate").unwrap().numbers(), Some(vec![1.0, 2.0, 3.5]));

    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.set_attr("|pCube1|pCube2", "tx", None, &[4.0.into()]).unwrap();
    assert_eq!(r.inserted.len(), 1);
    let again = check(&bytes, &s, &r);
    let c = again.get("pCube2").unwrap().channels().unwrap();
    assert_eq!(c.translate[0], 4.0);

    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.set_attr("pCube4", "t", None, &[0.0.into(), 5.0.into(), 0.0.into()]).unwrap();
    let again = check(&bytes, &s, &r);
    let text = String::from_utf8(s.to_bytes()).unwrap();
    assert!(text.contains("setAttr \".t\" -type \"double3\" 0 5 0 ;"), "Maya's style");
    assert_eq!(again.get("pCube4").unwrap().channels().unwrap().translate, [0.0, 5.0, 0.0]);

    // A default node this file never selects gets a select -ne block.
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.set_attr(":defaultLightSet", "vo", None, &[Value::Bool(true)]).unwrap();
    assert_eq!(r.inserted.len(), 2);
    let again = check(&bytes, &s, &r);
    assert!(again.get(":defaultLightSet").unwrap().attr("vo").is_some());
}

#[test]
fn create_delete_and_rename_nodes() {
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let before_unknown = unknown(&s);
    let (_, r) = s
        .create_node(&NewNode { type_name: "transform".into(), name: "rig".into(), ..NewNode::default() })
        .unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.get("rig").is_ok());
    let (_, r2) = s
        .create_node(&NewNode {
            type_name: "locator".into(),
            name: "pCube2".into(),
            parent: Some("rig".into()),
            ..NewNode::default()
        })
        .unwrap();
    // "pCube2" was unique; now every mention of the old one must be a path.
    let mut both = r.clone();
    both.changed.extend(r2.changed.clone());
    both.inserted.extend(r2.inserted.clone());
    let again = check(&bytes, &s, &both);
    assert_eq!(again.get("|rig|pCube2").unwrap().type_name(), Some("locator"));
    assert_eq!(unknown(&again), before_unknown);
    assert_eq!(again.own_connection_count(), s.own_connection_count());
    assert!(s.create_node(&NewNode { type_name: "transform".into(), name: "rig".into(), ..NewNode::default() }).is_err());
    assert!(s.create_node(&NewNode { type_name: "transform".into(), name: "9x".into(), ..NewNode::default() }).is_err());

    // Deleting an instanced parent keeps the other instances.
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let connections = s.own_connection_count();
    let r = s.delete_node("pCube1").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.find("pCube1").is_none());
    assert_eq!(unknown(&again), before_unknown, "no name stopped resolving");
    let shape = again.get("pCubeShape1").unwrap();
    assert_eq!(shape.paths(), vec!["|pCube4|pCubeShape1"]);
    assert_eq!(again.get("pCube2").unwrap().paths(), vec!["|pCube4|pCube2"]);
    assert_eq!(again.get("pCube3").unwrap().paths(), vec!["|pCube4|pCube3"]);
    assert_eq!(again.get("pCubeShape2").unwrap().paths().len(), 2);
    assert_eq!(again.own_connection_count(), connections, "the instanced shapes keep theirs");
    assert!(s.delete_node(":time1").is_err());

    // Deleting a leaf node drops its connections.
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.delete_node("polyCube1").unwrap();
    let again = check(&bytes, &s, &r);
    assert_eq!(again.own_connection_count(), connections - 1);

    // Renaming rewrites paths through the node.
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.rename_node("pCube1", "box").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.find("pCube1").is_none());
    assert_eq!(again.get("pCubeShape2").unwrap().paths()[0], "|box|pCube2|pCubeShape2");
    assert_eq!(again.own_connection_count(), connections);
    assert_eq!(unknown(&again), before_unknown);
    assert!(s.rename_node("box", "pCube4").is_err(), "a sibling at the world has that name");
}

#[test]
fn reparent_and_connections() {
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let before_unknown = unknown(&s);
    let r = s.reparent("|pCube1|pCube2", Some("ns:group2"), ReparentOptions::default()).unwrap();
    let again = check(&bytes, &s, &r);
    let p2 = again.get("pCube2").unwrap();
    assert!(p2.paths().contains(&"|ns:group2|pCube2".to_string()), "{:?}", p2.paths());
    assert!(!p2.paths().iter().any(|p| p.starts_with("|pCube1|")));
    assert_eq!(unknown(&again), before_unknown);
    assert!(s.reparent("ns:group2", Some("pCube2"), ReparentOptions::default()).is_err(), "cycle");

    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let n = s.own_connection_count();
    let r = s.connect("persp.tx", "top.tx", ConnectOptions::default()).unwrap();
    let again = check(&bytes, &s, &r);
    assert_eq!(again.own_connection_count(), n + 1);
    assert_eq!(again.get("top").unwrap().input("tx").unwrap().source_plug(), "persp.tx");
    assert!(s.connect("front.tx", "top.tx", ConnectOptions::default()).is_err());
    let r2 = s.connect("front.tx", "top.tx", ConnectOptions { force: true, ..ConnectOptions::default() }).unwrap();
    assert_eq!(r2.deleted.len(), 1, "the old connectAttr goes");
    let r3 = s.disconnect("front.tx", "top.tx").unwrap();
    let mut all = r.clone();
    for x in [r2, r3] {
        all.changed.extend(x.changed);
        all.inserted.extend(x.inserted);
        all.deleted.extend(x.deleted);
    }
    let all = EditReport { inserted: all.inserted.iter().copied().filter(|i| s.document().get(*i).is_some()).collect(), ..all };
    let again = check(&bytes, &s, &all);
    assert_eq!(again.own_connection_count(), n);
    assert!(s.disconnect("front.tx", "top.tx").is_err());

    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.disconnect("polyCube1.out", "|pCube1|pCubeShape1.i").unwrap();
    assert_eq!(r.deleted.len(), 1);
    let again = check(&bytes, &s, &r);
    assert!(again.get("pCubeShape1").unwrap().input("i").is_none());
}

#[test]
fn requires_and_file_info() {
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.add_requires("studioTools", "1.2", &["studioNode"], &[]).unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.requires().iter().any(|q| q.plugin == "studioTools" && q.node_types == ["studioNode"]));
    let r = s.set_file_info("studio", "shot 12").unwrap();
    check(&bytes, &s, &EditReport { inserted: [r.inserted.clone(), again_ids(&s, "studioTools")].concat(), ..r.clone() });
    assert_eq!(s.file_info_value("studio"), Some("shot 12"));

    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.set_file_info("application", "mayaio").unwrap();
    assert_eq!(r.changed.len(), 1);
    let again = check(&bytes, &s, &r);
    assert_eq!(again.file_info_value("application"), Some("mayaio"));
    let first = s.requires().iter().find(|q| q.plugin != "maya").map(|q| q.plugin.clone());
    if let Some(plugin) = first {
        let Some((bytes, mut s)) = load(INSTANCES) else { return };
        let r = s.remove_requires(&plugin).unwrap();
        let again = check(&bytes, &s, &r);
        assert!(!again.requires().iter().any(|q| q.plugin == plugin));
    }
    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s.remove_file_info("osv").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.file_info_value("osv").is_none());
    assert!(s.remove_file_info("osv").is_err());
}

fn again_ids(s: &Scene, plugin: &str) -> Vec<u32> {
    s.requires().iter().filter(|q| q.plugin == plugin).map(|q| q.statement).collect()
}

#[test]
fn namespaces_and_references() {
    let Some((bytes, mut s)) = load(RHINO) else { return };
    assert_eq!(s.references().len(), 1);
    let before: usize = s.nodes().filter(|n| n.namespace() == "rhino_rig_030").count();
    assert!(before > 10, "{before}");
    let r = s.rename_namespace("rhino_rig_030", "rhino").unwrap();
    let again = check(&bytes, &s, &r);
    assert_eq!(again.references()[0].namespace.as_deref(), Some("rhino"));
    assert_eq!(again.nodes().filter(|n| n.namespace() == "rhino").count(), before);
    assert_eq!(again.nodes().filter(|n| n.namespace() == "rhino_rig_030").count(), 0);
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    assert!(text.contains("\"|rhino:camera1\" \"visibility\""), "reference edits follow");
    assert!(!text.contains("rhino_rig_030:"));

    let Some((bytes, mut s)) = load(RHINO) else { return };
    let r = s.retarget_reference("rhino_rig_029RN", "/assets/rhino/rig_v2.ma").unwrap();
    assert_eq!(r.changed.len(), 2, "file -r and its preload record");
    let again = check(&bytes, &s, &r);
    assert_eq!(again.references()[0].path, "/assets/rhino/rig_v2.ma");

    let Some((bytes, mut s)) = load(RHINO) else { return };
    let r = s.remove_reference("rhino_rig_030").unwrap();
    let again = check(&bytes, &s, &r);
    assert!(again.references().is_empty());
    assert!(again.find("rhino_rig_029RN").is_none());
    assert_eq!(again.nodes().filter(|n| n.namespace() == "rhino_rig_030").count(), 0);
    assert_eq!(again.nodes().filter(|n| n.origin() == Origin::Unloaded).count(), 0);

    let Some((bytes, mut s)) = load(INSTANCES) else { return };
    let r = s
        .add_reference(&NewReference { path: "props/chair.ma".into(), namespace: "chair".into(), deferred: true, ..NewReference::default() })
        .unwrap();
    let again = check(&bytes, &s, &r);
    let refs = again.references();
    assert_eq!(refs.len(), 1);
    assert_eq!(refs[0].namespace.as_deref(), Some("chair"));
    assert_eq!(refs[0].reference_node.as_deref(), Some("chairRN"));
    assert!(refs[0].deferred && refs[0].preload.is_some());
    assert_eq!(again.get("chairRN").unwrap().type_name(), Some("reference"));
    assert!(s.add_reference(&NewReference { path: "x.ma".into(), namespace: "chair".into(), ..NewReference::default() }).is_err());
}
