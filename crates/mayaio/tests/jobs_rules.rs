//! Studio rules: each rule kind triggers on a hand-written scene that breaks it, with its
//! id, severity and location, and stays quiet on a clean one; bad rule files are refused.

use mayaio::jobs::rules::{inside, is_absolute, RuleSet, Severity};
use mayaio::scene::Scene;

const RULES: &str = r#"
format = 1

[[rule]]
id = "abs-paths"
kind = "absolute_paths"

[[rule]]
id = "in-project"
kind = "out_of_project_paths"
root = "/mnt/proj"
severity = "warning"

[[rule]]
id = "plugins"
kind = "plugin_allow_list"
allow = ["mtoa"]

[[rule]]
id = "units"
kind = "units"
linear = "cm"
angular = "deg"

[[rule]]
id = "fps"
kind = "frame_rate"
fps = 24

[[rule]]
id = "no-unknown"
kind = "no_unknown_nodes"

[[rule]]
id = "transform-names"
kind = "naming"
node_type = "transform"
pattern = "[a-z][A-Za-z0-9]*_(GRP|GEO|CTL)"
message = "see the studio naming guide"

[[rule]]
id = "size"
kind = "max_file_size"
max = "2K"
"#;

const CLEAN: &str = r#"//Maya ASCII 2024 scene
//Name: clean.ma
//Codeset: UTF-8
file -rdi 1 -ns "char" -rfn "charRN" -typ "mayaAscii" "assets/char.ma";
file -r -ns "char" -dr 1 -rfn "charRN" -typ "mayaAscii" "assets/char.ma";
requires maya "2024";
requires -nodeType "aiOptions" "mtoa" "5.3.1";
currentUnit -l centimeter -a degree -t film;
createNode transform -n "body_GEO";
createNode mesh -n "body_GEOShape" -p "body_GEO";
createNode file -n "skin_tex";
	setAttr ".ftn" -type "string" "sourceimages/skin.png";
// End of clean.ma
"#;

const DIRTY: &str = r#"//Maya ASCII 2024 scene
//Name: dirty.ma
//Codeset: UTF-8
file -rdi 1 -ns "char" -rfn "charRN" -typ "mayaAscii" "C:/Users/bob/char.ma";
file -r -ns "char" -dr 1 -rfn "charRN" -typ "mayaAscii" "C:/Users/bob/char.ma";
requires maya "2024";
requires -nodeType "aiOptions" "mtoa" "5.3.1";
requires "Mayatomr" "2016.0";
currentUnit -l meter -a degree -t ntsc;
createNode transform -n "pCube1";
createNode mesh -n "pCubeShape1" -p "pCube1";
createNode file -n "skin_tex";
	setAttr ".ftn" -type "string" "../../elsewhere/skin.png";
createNode file -n "env_tex";
	setAttr ".ftn" -type "string" "/mnt/proj/sourceimages/env.exr";
createNode unknown -n "mentalrayGlobals";
// End of dirty.ma
"#;

fn rules() -> RuleSet {
    RuleSet::parse(RULES, "rules.toml", None).unwrap()
}

fn check(text: &str) -> Vec<mayaio::jobs::rules::Finding> {
    let scene = Scene::parse(text.as_bytes().to_vec()).unwrap();
    rules().check(&scene, "scene.ma", Some(text.len() as u64))
}

#[test]
fn a_clean_scene_breaks_no_rule() {
    let f = check(CLEAN);
    assert!(f.is_empty(), "{f:#?}");
}

#[test]
fn each_rule_triggers_on_the_dirty_scene() {
    let found = check(DIRTY);
    let ids = |id: &str| found.iter().filter(|f| f.rule == id).collect::<Vec<_>>();
    // Absolute: the reference and the env texture (the ../ one is relative).
    let abs = ids("abs-paths");
    assert_eq!(abs.len(), 2, "{abs:#?}");
    assert_eq!(abs[0].line, Some(5));
    assert_eq!(abs[0].node.as_deref(), Some("charRN"));
    assert_eq!(abs[1].node.as_deref(), Some("env_tex"));
    assert_eq!(abs[1].plug.as_deref(), Some("ftn"));
    assert_eq!(abs[1].severity, Severity::Error);
    // Out of the project: the reference on C: and the ../../ texture, not /mnt/proj/...
    let out = ids("in-project");
    let nodes: Vec<&str> = out.iter().filter_map(|f| f.node.as_deref()).collect();
    assert_eq!(nodes, ["charRN", "skin_tex"], "{out:#?}");
    assert!(out.iter().all(|f| f.severity == Severity::Warning));
    let plugins = ids("plugins");
    assert_eq!(plugins.len(), 1);
    assert!(plugins[0].message.contains("Mayatomr"));
    assert_eq!(plugins[0].line, Some(8));
    let units = ids("units");
    assert_eq!(units.len(), 1);
    assert!(
        units[0].message.contains("linear m (wanted cm)"),
        "{units:#?}"
    );
    assert_eq!(units[0].line, Some(9));
    let fps = ids("fps");
    assert_eq!(fps.len(), 1);
    assert!(fps[0].message.contains("30"), "{fps:#?}");
    let unknown = ids("no-unknown");
    assert_eq!(unknown.len(), 1);
    assert_eq!(unknown[0].node.as_deref(), Some("mentalrayGlobals"));
    assert_eq!(unknown[0].line, Some(16));
    let names = ids("transform-names");
    assert_eq!(names.len(), 1, "{names:#?}");
    assert_eq!(names[0].node.as_deref(), Some("|pCube1"));
    assert!(names[0].message.starts_with("see the studio naming guide"));
    let size = ids("size");
    assert_eq!(size.len(), 0, "the dirty scene is small: {size:#?}");
    // A display line carries file, line, severity and rule id.
    let shown = abs[0].to_string();
    assert!(
        shown.starts_with("scene.ma:5: error [abs-paths]"),
        "{shown}"
    );
}

/// The path rules see what `mayaio deps` lists: plug-in path attributes the schema does
/// not know (the deps registry's) and the paths of reference edits.
#[test]
fn path_rules_cover_the_deps_registry_and_reference_edits() {
    let text = r#"//Maya ASCII 2024 scene
//Codeset: UTF-8
requires maya "2024";
createNode VRayMesh -n "proxy";
	setAttr ".fn" -type "string" "C:/Users/bob/tree.vrmesh";
createNode RedshiftProxyMesh -n "rsProxy";
	setAttr ".fn" -type "string" "proxies/rock.rs";
createNode reference -n "charRN";
	setAttr ".ed" -type "dataReferenceEdits" 
		"charRN"
		"charRN" 0
		"charRN" 1
		2 "|char:skin" "fileTextureName" " -type \"string\" \"/home/bob/skin.png\"";
// End of scene.ma
"#;
    let found = check(text);
    let abs: Vec<_> = found.iter().filter(|f| f.rule == "abs-paths").collect();
    let got: Vec<(Option<&str>, Option<&str>, Option<u32>)> = abs
        .iter()
        .map(|f| (f.node.as_deref(), f.plug.as_deref(), f.line))
        .collect();
    assert_eq!(
        got,
        [
            (Some("proxy"), Some("fn"), Some(5)),
            // The edited node inside the reference, at the reference node's `.ed` line.
            (Some("|char:skin"), Some("fileTextureName"), Some(9)),
        ],
        "{abs:#?}"
    );
    // The relative proxy path is inside the project, the absolute ones are not.
    let out: Vec<_> = found.iter().filter(|f| f.rule == "in-project").collect();
    assert_eq!(out.len(), 2, "{out:#?}");
    assert!(out.iter().all(|f| f.node.as_deref() != Some("rsProxy")));
}

#[test]
fn file_size_rule_triggers_over_the_limit_and_says_when_unknown() {
    let scene = Scene::parse(CLEAN.as_bytes().to_vec()).unwrap();
    let r = rules();
    let f = r.check(&scene, "clean.ma", Some(4096));
    assert_eq!(f.len(), 1, "{f:#?}");
    assert_eq!(f[0].rule, "size");
    assert!(f[0].message.contains("4096"));
    let f = r.check(&scene, "clean.ma", None);
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].severity, Severity::Warning);
}

#[test]
fn bad_rule_files_are_refused_with_the_reason() {
    for (text, want) in [
        ("format = 2", "format 2"),
        ("format = 1\n[[rule]]\nid = \"a\"\nkind = \"nope\"", "unknown kind"),
        (
            "format = 1\n[[rule]]\nid = \"a\"\nkind = \"naming\"\nnode_type = \"mesh\"",
            "needs node_type and pattern",
        ),
        (
            "format = 1\n[[rule]]\nid = \"a\"\nkind = \"naming\"\nnode_type = \"mesh\"\npattern = \"(\"",
            "pattern",
        ),
        (
            "format = 1\n[[rule]]\nid = \"a\"\nkind = \"units\"\nlinear = \"parsec\"",
            "linear unit",
        ),
        (
            "format = 1\n[[rule]]\nid = \"a\"\nkind = \"no_unknown_nodes\"\n[[rule]]\nid = \"a\"\nkind = \"no_unknown_nodes\"",
            "given twice",
        ),
        (
            "format = 1\n[[rule]]\nid = \"a\"\nkind = \"no_unknown_nodes\"\ntypo = 1",
            "typo",
        ),
    ] {
        let e = RuleSet::parse(text, "r.toml", None).unwrap_err().to_string();
        assert!(e.contains(want), "{text}: {e}");
        assert!(e.contains("r.toml"), "{e}");
    }
}

#[test]
fn path_tests() {
    for p in ["/a", "\\\\server\\share\\x", "C:/x", "c:\\x"] {
        assert!(is_absolute(p), "{p}");
    }
    for p in ["a/b", "$PROJ/a", "%PROJ%/a", "sourceimages/x.png", "../x"] {
        assert!(!is_absolute(p), "{p}");
    }
    let root = std::path::Path::new("/mnt/proj");
    assert!(inside("/mnt/proj/a/b.png", root));
    assert!(inside("sourceimages/a.png", root));
    assert!(inside("a/../b.png", root));
    assert!(inside("$PROJ/a.png", root));
    assert!(!inside("../a.png", root));
    assert!(!inside("/mnt/other/a.png", root));
    assert!(!inside("/mnt/proj/../other/a.png", root));
    assert!(!inside("C:/proj/a.png", root));
}
