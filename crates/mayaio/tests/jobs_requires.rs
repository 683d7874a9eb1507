//! `requires` (users, removal, dead plug-ins) and `downgrade`: hand-written scenes with
//! each case, and corpus scenes whose unused plug-ins are removed (the result passes
//! `check` and names no type of the plug-in).

mod common;

use mayaio::io::Data;
use mayaio::jobs::downgrade::{self, Table};
use mayaio::jobs::requires;
use mayaio::scene::Scene;
use rayon::prelude::*;

const PLUGINS: &str = r#"//Maya ASCII 2024 scene
//Name: plugins.ma
//Codeset: UTF-8
requires maya "2024";
requires "stereoCamera" "10.0";
requires -nodeType "aiOptions" -nodeType "aiAOVDriver" "mtoa" "5.3.1";
requires -nodeType "mayaUsdProxyShape" -dataType "pxrUsdStageData" "mayaUsdPlugin" "0.25.0";
requires "Mayatomr" "2016.0 - 3.13.1.10 ";
currentUnit -l centimeter -a degree -t film;
createNode transform -n "pCube1";
	setAttr ".tx" 1;
createNode aiOptions -s -n "defaultArnoldRenderOptions";
	setAttr ".version" -type "string" "5.3.1";
createNode aiAOVDriver -s -n "defaultArnoldDriver";
createNode unknown -n "holder1";
	addAttr -ci true -sn "stage" -ln "stage" -dt "pxrUsdStageData";
	setAttr ".stage" -type "pxrUsdStageData" ;
createNode unknown -n "mentalrayGlobals";
createNode unknown -n "mentalrayItemsList";
createNode ilrOptionsNode -s -n "TurtleRenderOptions";
createNode unknown -n "TurtleDefaultBakeLayer";
connectAttr "defaultArnoldDriver.msg" "defaultArnoldRenderOptions.drivers" -na;
connectAttr "pCube1.tx" "defaultArnoldRenderOptions.aaseed";
connectAttr "mentalrayItemsList.msg" "pCube1.ty";
// End of plugins.ma
"#;

fn parse(text: &str) -> Scene {
    Scene::parse(text.as_bytes().to_vec()).unwrap()
}

fn valid(scene: &Scene) -> bool {
    mayaio::ascii::check_bytes(Data::Owned(scene.to_bytes()), "edited").is_valid()
}

#[test]
fn the_shipped_tables_parse() {
    assert!(requires::dead_plugins().len() >= 2);
    assert!(requires::dead_plugin("Mayatomr").is_some());
    assert!(requires::dead_plugin("Turtle").is_some());
    let t = Table::parse(
        include_str!("../data/downgrade.toml"),
        "data/downgrade.toml",
    )
    .unwrap();
    assert!(t.construct.len() >= 5);
    for c in &t.construct {
        assert!(!c.source.is_empty(), "{} has no source", c.label());
        assert!(downgrade::version_year(&c.since).is_some(), "{}", c.label());
    }
    assert_eq!(Table::builtin().construct.len(), t.construct.len());
}

#[test]
fn report_names_each_plugin_and_its_users() {
    let s = parse(PLUGINS);
    let r = requires::report(&s, "plugins.ma");
    assert_eq!(r.maya.as_deref(), Some("2024"));
    let get = |p: &str| r.plugins.iter().find(|x| x.plugin == p).unwrap();
    assert!(!get("stereoCamera").used);
    let mtoa = get("mtoa");
    assert_eq!(mtoa.node_types, ["aiOptions", "aiAOVDriver"]);
    let users: Vec<&str> = mtoa.nodes.iter().map(|n| n.node.as_str()).collect();
    assert_eq!(users, ["defaultArnoldRenderOptions", "defaultArnoldDriver"]);
    let usd = get("mayaUsdPlugin");
    assert_eq!(usd.data_types, ["pxrUsdStageData"]);
    assert_eq!(usd.nodes.len(), 1);
    assert_eq!(
        (usd.nodes[0].node.as_str(), usd.nodes[0].via),
        ("holder1", "unknown node")
    );
    let mr = get("Mayatomr");
    assert!(mr.dead.is_some());
    let mr_users: Vec<&str> = mr.nodes.iter().map(|n| n.node.as_str()).collect();
    assert_eq!(mr_users, ["mentalrayGlobals", "mentalrayItemsList"]);
    // Turtle is not required any more, but its nodes are there.
    assert_eq!(r.leftovers.len(), 1);
    assert_eq!(r.leftovers[0].plugin, "Turtle");
    assert_eq!(r.leftovers[0].nodes.len(), 2);
    let text = r.to_text();
    assert!(
        text.contains("stereoCamera 10.0 (line 5): unused"),
        "{text}"
    );
}

#[test]
fn remove_unused_and_refuse_used_unless_forced() {
    let mut s = parse(PLUGINS);
    let before = s.to_bytes();
    let r = requires::remove(&mut s, "stereoCamera", false).unwrap();
    assert_eq!((r.requires_removed, r.nodes_deleted.len()), (1, 0));
    let after = s.to_bytes();
    let line = b"requires \"stereoCamera\" \"10.0\";\n";
    assert_eq!(after.len(), before.len() - line.len());
    assert!(!String::from_utf8_lossy(&after).contains("stereoCamera"));

    let e = requires::remove(&mut s, "mtoa", false).unwrap_err();
    assert!(e.to_string().contains("used by 2 node(s)"), "{e}");
    assert!(requires::remove(&mut s, "maya", true).is_err());
    assert!(requires::remove(&mut s, "nothere", true).is_err());

    let r = requires::remove(&mut s, "mtoa", true).unwrap();
    assert_eq!(
        r.nodes_deleted,
        ["defaultArnoldRenderOptions", "defaultArnoldDriver"]
    );
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    for gone in ["mtoa", "aiOptions", "aiAOVDriver", "defaultArnold"] {
        assert!(!text.contains(gone), "{gone} still in\n{text}");
    }
    assert!(text.contains("createNode transform -n \"pCube1\""));
    assert!(valid(&s));
    // What refers to the deleted nodes went with them; pCube1 stays as it was.
    let again = Scene::parse(s.to_bytes()).unwrap();
    assert!(again.find("pCube1").is_some());
    assert!(again.find("defaultArnoldRenderOptions").is_none());
}

#[test]
fn remove_dead_removes_mental_ray_and_turtle_leftovers() {
    let mut s = parse(PLUGINS);
    let removed = requires::remove_dead(&mut s).unwrap();
    let names: Vec<&str> = removed.iter().map(|r| r.plugin.as_str()).collect();
    assert_eq!(names, ["Mayatomr", "Turtle"]);
    assert_eq!(removed[0].requires_removed, 1);
    assert_eq!(removed[0].nodes_deleted.len(), 2);
    assert_eq!(removed[1].requires_removed, 0);
    assert_eq!(removed[1].nodes_deleted.len(), 2);
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    for gone in ["Mayatomr", "mentalray", "Turtle", "ilrOptionsNode"] {
        assert!(!text.contains(gone), "{gone} still in\n{text}");
    }
    assert!(text.contains("mtoa"));
    assert!(valid(&s));
    let r = requires::report(&Scene::parse(s.to_bytes()).unwrap(), "x");
    assert!(r.leftovers.is_empty());
    assert!(r.plugins.iter().all(|p| p.dead.is_none()));
}

#[test]
fn corpus_unused_plugins_removed_leave_a_valid_scene_without_their_types() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]);
    assert!(files.len() >= 100);
    let done: Vec<usize> = files
        .par_iter()
        .map(|f| {
            let name = f.to_string_lossy().into_owned();
            let Ok(scene) = Scene::read(&name) else {
                return 0;
            };
            let was_valid = valid(&scene);
            let report = requires::report(&scene, &name);
            let mut n = 0;
            for p in report.plugins.iter().filter(|p| !p.used) {
                let mut s = Scene::read(&name).unwrap();
                let r = requires::remove(&mut s, &p.plugin, false)
                    .unwrap_or_else(|e| panic!("{name}: removing {}: {e}", p.plugin));
                assert!(r.requires_removed >= 1);
                assert!(r.nodes_deleted.is_empty());
                if was_valid {
                    assert!(valid(&s), "{name}: check fails after removing {}", p.plugin);
                }
                let again = Scene::parse(s.to_bytes()).unwrap();
                assert!(
                    again.requires().iter().all(|q| q.plugin != p.plugin),
                    "{name}: {} still required",
                    p.plugin
                );
                let types: Vec<&String> = p.node_types.iter().chain(&p.schema_node_types).collect();
                for node in again.nodes() {
                    let t = node.type_name().unwrap_or("").to_string();
                    assert!(
                        !types.contains(&&t),
                        "{name}: node {} of {}'s type {t} left",
                        node.path(),
                        p.plugin
                    );
                }
                // Every other byte: only the requires line(s) went.
                assert!(s.to_bytes().len() < scene.to_bytes().len());
                n += 1;
            }
            n
        })
        .collect();
    let removed: usize = done.iter().sum();
    eprintln!("unused plug-ins removed: {removed}");
    assert!(
        removed >= 20,
        "unused plug-ins removed in the corpus: {removed}"
    );
}

const NEW: &str = r#"//Maya ASCII 2025ff02 scene
//Name: new.ma
//Codeset: UTF-8
requires maya "2025ff02";
requires "stereoCamera" "10.0";
currentUnit -l centimeter -a degree -t film;
fileInfo "application" "maya";
fileInfo "product" "Maya 2025";
fileInfo "version" "2025";
fileInfo "cutIdentifier" "202409190603-cbdc5a7e54";
fileInfo "osv" "Linux 5.14";
createNode transform -n "pCube1";
	rename -uid "11111111-0000-0000-0000-000000000001";
createNode mesh -n "pCubeShape1" -p "pCube1";
	rename -uid "11111111-0000-0000-0000-000000000002";
	setAttr -s 2 ".gtag";
	setAttr ".gtag[0].gtagnm" -type "string" "back";
	setAttr ".v" no;
createNode openPBRSurface -n "openPBRSurface1";
	rename -uid "11111111-0000-0000-0000-000000000003";
dataStructure -fmt "raw" -as "name=idStructure:int32=ID";
applyMetadata -fmt "raw" -v "channel\nname vertex\nstream\nname s\nindexType numeric\nstructure idStructure\n0=1\nendStream\nendChannel\n" "pCubeShape1";
// End of new.ma
"#;

#[test]
fn downgrade_names_every_construct() {
    let mut s = parse(NEW);
    let r = downgrade::downgrade(&mut s, "2012", "new.ma").unwrap();
    let found: Vec<(&str, &str, usize)> = r
        .findings
        .iter()
        .map(|f| (f.construct.as_str(), f.action, f.count))
        .collect();
    assert_eq!(
        found,
        [
            ("rename -uid", "removed", 3),
            ("dataStructure", "removed", 1),
            ("applyMetadata", "removed", 1),
            ("node type openPBRSurface", "kept", 1),
            ("geometryShape.gtag", "removed", 2),
        ],
        "{}",
        r.to_text()
    );
    // Every construct of the table that the scene has is named, with its source.
    // (deltaMush and proximityPin have their own scenes: see
    // documented_node_types_are_reported_before_their_version.)
    for c in Table::builtin()
        .construct
        .iter()
        .filter(|c| !matches!(c.name.as_deref(), Some("deltaMush" | "proximityPin")))
    {
        assert!(
            r.findings
                .iter()
                .any(|f| f.construct == c.label() && f.source == c.source),
            "{} not reported",
            c.label()
        );
    }
    assert!(r.incomplete);
    assert_eq!(r.statements_removed, 7);
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    assert!(text.starts_with("//Maya ASCII 2012 scene\n"), "{text}");
    assert!(text.contains("requires maya \"2012\";"));
    assert!(text.contains("fileInfo \"version\" \"2012\";"));
    assert!(text.contains("fileInfo \"product\" \"Maya 2012\";"));
    for gone in ["rename -uid", "dataStructure", "applyMetadata", "gtag"] {
        assert!(!text.contains(gone), "{gone} still in\n{text}");
    }
    assert!(text.contains("createNode openPBRSurface"));
    assert!(text.contains("setAttr \".v\" no;"));
    let whats: Vec<(&str, &str)> = r
        .header
        .iter()
        .map(|h| (h.what.as_str(), h.action))
        .collect();
    assert!(
        whats.contains(&("fileInfo cutIdentifier", "kept")),
        "{whats:?}"
    );
    assert!(whats.contains(&("fileInfo osv", "kept")), "{whats:?}");
    assert!(valid(&s));
}

#[test]
fn downgrade_to_2022_keeps_what_2022_knows() {
    let mut s = parse(NEW);
    let r = downgrade::downgrade(&mut s, "2022", "new.ma").unwrap();
    let found: Vec<&str> = r.findings.iter().map(|f| f.construct.as_str()).collect();
    assert_eq!(found, ["node type openPBRSurface"], "{}", r.to_text());
    let text = String::from_utf8_lossy(&s.to_bytes()).into_owned();
    assert!(text.contains("rename -uid"));
    assert!(text.contains("fileInfo \"cutIdentifier\" \"202106180615-26a94e7f8c\";"));
    assert!(text.starts_with("//Maya ASCII 2022 scene\n"));
    // Already there: nothing to do, nothing changed.
    let mut t = Scene::parse(s.to_bytes()).unwrap();
    let again = downgrade::downgrade(&mut t, "2022", "x").unwrap();
    assert!(again.already);
    assert_eq!(t.to_bytes(), s.to_bytes());
    assert!(downgrade::downgrade(&mut t, "next", "x").is_err());
}

/// Each node-type construct of the table added from the Autodesk help: a scene that
/// creates the node is reported (kept, incomplete) for the version before, and is not for
/// the version itself.
#[test]
fn documented_node_types_are_reported_before_their_version() {
    let table = Table::builtin();
    for (node_type, since) in [("deltaMush", "2016"), ("proximityPin", "2020")] {
        let c = table
            .construct
            .iter()
            .find(|c| c.kind == "node_type" && c.name.as_deref() == Some(node_type))
            .unwrap_or_else(|| panic!("{node_type} not in the table"));
        assert_eq!(c.since, since);
        assert_eq!(c.action, "report");
        assert!(!c.source.is_empty());
        let year: u32 = since.parse().unwrap();
        let text = format!(
            "//Maya ASCII {year} scene\n//Codeset: UTF-8\nrequires maya \"{year}\";\ncreateNode transform -n \"grp\";\ncreateNode {node_type} -n \"{node_type}1\";\n"
        );
        let mut s = parse(&text);
        let r = downgrade::downgrade(&mut s, &(year - 1).to_string(), "x.ma").unwrap();
        let f = r
            .findings
            .iter()
            .find(|f| f.construct == format!("node type {node_type}"))
            .unwrap_or_else(|| panic!("{node_type}: {:#?}", r.findings));
        assert_eq!((f.action, f.count), ("kept", 1));
        assert_eq!(f.nodes, vec![format!("{node_type}1")]);
        assert!(r.incomplete);
        // The node stays.
        assert!(s.find(&format!("{node_type}1")).is_some());
        // For the version that knows it: nothing to report.
        let mut s = parse(&text.replace(&format!("{year}"), &format!("{}", year + 1)));
        let r = downgrade::downgrade(&mut s, since, "x.ma").unwrap();
        assert!(!r
            .findings
            .iter()
            .any(|f| f.construct == format!("node type {node_type}")));
    }
}

/// Every target version's cut identifier is one a scene of the corpus written by that
/// version carries (`fileInfo "version"` and `"product"` name it, with that
/// `cutIdentifier`): the table's facts have a real file behind them.
#[test]
fn downgrade_cut_identifiers_are_those_of_real_scenes_of_their_version() {
    let Some(shared) = common::shared() else {
        return;
    };
    let corpus = shared.join("corpus");
    let mut seen: std::collections::BTreeSet<(String, String)> = Default::default();
    for dir in ["ma", "ma-anim", "mb-pairs"] {
        for f in common::files_with_suffix(&corpus.join(dir), &[".ma"]) {
            let Ok(bytes) = std::fs::read(&f) else {
                continue;
            };
            let head = &bytes[..bytes.len().min(1 << 16)];
            let text = String::from_utf8_lossy(head);
            let info = |key: &str| {
                let start = format!("fileInfo \"{key}\" \"");
                let at = text.find(&start)? + start.len();
                let rest = &text[at..];
                Some(rest[..rest.find('"')?].to_string())
            };
            if let (Some(v), Some(p), Some(c)) =
                (info("version"), info("product"), info("cutIdentifier"))
            {
                if p == format!("Maya {v}") {
                    seen.insert((v, c));
                }
            }
        }
    }
    let table = Table::builtin();
    let mut checked = 0;
    for v in &table.version {
        let Some(cut) = &v.cut_identifier else {
            continue;
        };
        assert!(
            seen.contains(&(v.name.clone(), cut.clone())),
            "Maya {}: no corpus scene of that version writes cutIdentifier {cut}",
            v.name
        );
        checked += 1;
    }
    assert!(checked >= 10, "{checked} versions with a cut identifier");
}
