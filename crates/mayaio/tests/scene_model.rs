//! The scene model on small hand-written scenes: Maya's name resolution, DAG paths and
//! instancing, world matrices against hand-computed points (pivots, rotate orders, shear,
//! joint orient, inverse scale, inherits transform, units), connections and traversal.

use mayaio::scene::xform::Matrix;
use mayaio::scene::{Direction, Origin, ResolveError, Scene, TraverseOptions};

fn scene(body: &str) -> Scene {
    let text = format!("//Maya ASCII 2024 scene\n//Name: t.ma\n//Codeset: UTF-8\nrequires maya \"2024\";\n{body}\n// End of t.ma\n");
    Scene::parse(text.into_bytes()).unwrap()
}

/// A point through a matrix (row vector on the left, as Maya multiplies).
fn apply(m: &Matrix, p: [f64; 3]) -> [f64; 3] {
    let v = [p[0], p[1], p[2], 1.0];
    let mut out = [0.0; 3];
    for (j, o) in out.iter_mut().enumerate() {
        *o = (0..4).map(|k| v[k] * m[k][j]).sum();
    }
    out
}

fn assert_point(m: &Matrix, p: [f64; 3], want: [f64; 3]) {
    let got = apply(m, p);
    for k in 0..3 {
        assert!(
            (got[k] - want[k]).abs() < 1e-9,
            "{p:?} -> {got:?}, want {want:?}"
        );
    }
}

const DAG: &str = r#"createNode transform -n "a";
createNode transform -n "b" -p "a";
createNode transform -n "c";
createNode transform -n "b" -p "c";
createNode transform -n "ns:b" -p "c";
createNode mesh -n "bShape" -p "|a|b";
createNode transform -n "time1";
parent -s -nc -r -add "|a|b|bShape" "|c|b";
createNode lambert -n "mat";
connectAttr "mat.oc" "bShape.iog[0]" -na;
connectAttr "|a|b.t" "|c|b.t";
connectAttr "|c|b.r" "ns:b.r";
select -ne :defaultLightSet;
	setAttr ".x" 1;
connectAttr "bShape.msg" ":defaultLightSet.dsm" -na;
relationship "link" ":lightLinker1" ":initialShadingGroup.message" ":defaultLightSet.message";"#;

#[test]
fn names_resolve_as_maya_resolves_them() {
    let s = scene(DAG);
    let id = |n: &str| s.resolve(n).unwrap();
    assert!(matches!(s.resolve("b"), Err(ResolveError::Ambiguous(v)) if v.len() == 2));
    assert_eq!(s.node(id("|a|b")).unwrap().path(), "|a|b");
    assert_eq!(id("a|b"), id("|a|b"));
    assert_ne!(id("|c|b"), id("|a|b"));
    assert_eq!(s.node(id("ns:b")).unwrap().path(), "|c|ns:b");
    assert_eq!(id(":ns:b"), id("ns:b"));
    assert_eq!(id(":a"), id("a"));
    assert_eq!(s.resolve("|b"), Err(ResolveError::NotFound));
    assert_eq!(s.resolve("x"), Err(ResolveError::NotFound));
    assert_eq!(s.resolve("a||b"), Err(ResolveError::Invalid));
    // Short names: unique leaf, else the shortest unique path.
    assert_eq!(s.node(id("|a|b")).unwrap().short_name(), "a|b");
    assert_eq!(s.node(id("ns:b")).unwrap().short_name(), "ns:b");
    // A created node named like a default node is the created one.
    assert_eq!(s.node(id("time1")).unwrap().origin(), Origin::Created);
    assert_eq!(
        s.node(id("defaultLightSet")).unwrap().origin(),
        Origin::Default
    );
    assert_eq!(
        s.node(id("defaultLightSet")).unwrap().type_name(),
        Some("objectSet")
    );
    assert_eq!(s.created_count(), 8);
}

#[test]
fn instancing_gives_several_parents_and_paths() {
    let s = scene(DAG);
    let shape = s.get("bShape").unwrap();
    let parents: Vec<String> = shape.parents().iter().map(|p| p.path()).collect();
    assert_eq!(parents, vec!["|a|b", "|c|b"]);
    assert_eq!(shape.paths(), vec!["|a|b|bShape", "|c|b|bShape"]);
    assert_eq!(s.resolve("|c|b|bShape"), Ok(shape.id()));
    let cb = s.get("|c|b").unwrap();
    let kids: Vec<String> = cb.children().iter().map(|c| c.name()).collect();
    assert_eq!(kids, vec!["bShape"]);
    let roots: Vec<String> = s.roots().iter().map(|r| r.name()).collect();
    assert_eq!(roots, vec!["a", "c", "time1"]);
}

#[test]
fn connections_and_traversal() {
    let s = scene(DAG);
    assert_eq!(s.own_connection_count(), 4);
    let cb = s.get("|c|b").unwrap();
    let inc = cb.incoming();
    assert_eq!(inc.len(), 1);
    assert_eq!(inc[0].source_plug(), "a|b.t");
    assert_eq!(inc[0].destination_attr(), "t");
    assert_eq!(
        cb.connections(Direction::Upstream, Some("translate")).len(),
        1
    );
    assert_eq!(cb.connections(Direction::Upstream, Some("r")).len(), 0);
    let down = s.traverse(
        s.get("|a|b").unwrap(),
        Direction::Downstream,
        &TraverseOptions::default(),
    );
    let names: Vec<String> = down
        .iter()
        .map(|h| format!("{}@{}", h.node.path(), h.depth))
        .collect();
    assert_eq!(names, vec!["|c|b@1", "|c|ns:b@2"]);
    let limited = TraverseOptions {
        max_depth: 1,
        ..TraverseOptions::default()
    };
    assert_eq!(
        s.traverse(s.get("|a|b").unwrap(), Direction::Downstream, &limited)
            .len(),
        1
    );
    let typed = TraverseOptions {
        types: vec!["lambert".into()],
        ..TraverseOptions::default()
    };
    let up = s.traverse(s.get("bShape").unwrap(), Direction::Upstream, &typed);
    assert_eq!(up.len(), 1);
    assert_eq!(up[0].node.name(), "mat");
    assert!(up[0].via.next_available());
    let rels = s.relationships();
    assert_eq!(rels.len(), 1);
    assert_eq!(rels[0].kind, "link");
    assert_eq!(rels[0].members.len(), 2);
    let set = s.get(":defaultLightSet").unwrap();
    assert_eq!(set.attr("x").unwrap().numbers(), Some(vec![1.0]));
}

#[test]
fn transforms_compose_with_pivots_orders_and_shear() {
    let s = scene(
        r#"createNode transform -n "srt";
	setAttr ".t" -type "double3" 1 2 3 ;
	setAttr ".r" -type "double3" 90 0 0 ;
	setAttr ".s" -type "double3" 2 2 2 ;
createNode transform -n "pivot";
	setAttr ".r" -type "double3" 0 0 90 ;
	setAttr ".rp" -type "double3" 1 0 0 ;
	setAttr ".rpt" -type "double3" 0 0 5 ;
createNode transform -n "xyz";
	setAttr ".r" -type "double3" 90 90 0 ;
createNode transform -n "yxz";
	setAttr ".r" -type "double3" 90 90 0 ;
	setAttr ".ro" 4;
createNode transform -n "sp";
	setAttr ".s" -type "double3" 2 1 1 ;
	setAttr ".sp" -type "double3" 1 0 0 ;
	setAttr ".sh" -type "double3" 1 0 0 ;
createNode transform -n "axis";
	setAttr ".ra" -type "double3" 0 0 90 ;
	setAttr ".rz" 90;
createNode transform -n "child" -p "srt";
	setAttr ".tx" 1;
createNode transform -n "free" -p "srt";
	setAttr ".tx" 1;
	setAttr ".it" no;"#,
    );
    let w = |n: &str| s.get(n).unwrap().world_matrix().unwrap();
    // S, then R (x 90), then T.
    assert_point(&w("srt"), [0.0, 1.0, 0.0], [1.0, 2.0, 5.0]);
    // About the rotate pivot, then the pivot translation.
    assert_point(&w("pivot"), [1.0, 0.0, 0.0], [1.0, 0.0, 5.0]);
    assert_point(&w("pivot"), [2.0, 0.0, 0.0], [1.0, 1.0, 5.0]);
    // Rotate orders: xyz turns x first, yxz turns y first.
    assert_point(&w("xyz"), [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]);
    assert_point(&w("yxz"), [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
    // Scale about the scale pivot; shear xy adds y to x.
    assert_point(&w("sp"), [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert_point(&w("sp"), [2.0, 0.0, 0.0], [3.0, 0.0, 0.0]);
    assert_point(&w("sp"), [1.0, 1.0, 0.0], [2.0, 1.0, 0.0]);
    // Rotate axis then rotation: 180 degrees about z.
    assert_point(&w("axis"), [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]);
    // A child's local translation goes through the parent's matrix.
    assert_point(&w("child"), [0.0, 0.0, 0.0], [3.0, 2.0, 3.0]);
    // inheritsTransform off: the parent is ignored.
    assert_point(&w("free"), [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    let c = s.get("pivot").unwrap().channels().unwrap();
    assert!((c.rotate[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
}

#[test]
fn joints_use_orient_and_inverse_parent_scale() {
    let s = scene(
        r#"createNode joint -n "root";
	setAttr ".s" -type "double3" 2 2 2 ;
createNode joint -n "elbow" -p "root";
	setAttr ".t" -type "double3" 0 5 0 ;
	setAttr ".jo" -type "double3" 0 0 90 ;
createNode joint -n "loose";
	setAttr ".t" -type "double3" 0 5 0 ;
	setAttr ".r" -type "double3" 0 0 90 ;
	setAttr ".is" -type "double3" 4 4 4 ;
connectAttr "root.s" "elbow.is";"#,
    );
    let w = |n: &str| s.get(n).unwrap().world_matrix().unwrap();
    // JO turns x to y, IS halves it, T lifts it, the parent doubles everything.
    assert_point(&w("elbow"), [1.0, 0.0, 0.0], [0.0, 11.0, 0.0]);
    // Unconnected: the stored inverse scale is used.
    assert_point(&w("loose"), [4.0, 0.0, 0.0], [0.0, 6.0, 0.0]);
    assert!(s.get("elbow").unwrap().channels().unwrap().is_joint);
}

#[test]
fn units_convert_to_centimetres_and_radians() {
    let s = scene(
        r#"currentUnit -l millimeter -a radian -t ntsc;
createNode transform -n "m";
	setAttr ".t" -type "double3" 10 0 0 ;
	setAttr ".ry" 3.141592653589793;"#,
    );
    let m = s.get("m").unwrap().world_matrix().unwrap();
    assert_point(&m, [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]);
    assert_point(&m, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]);
    assert_eq!(s.units().time.fps(), 30.0);
}

#[test]
fn node_facts() {
    let s = scene(
        r#"createNode transform -s -n "persp";
	rename -uid "7CF15D9C-4A57-C267-384B-2C9A27840FEF";
	addAttr -ci true -sn "sq" -ln "squish" -min -1 -max 1 -at "double";
	setAttr -k on ".sq";
	setAttr ".sq" 0.3;
createNode script -n "uiConfigurationScriptNode";
	setAttr ".b" -type "string" "print \"hi\";";
	setAttr ".st" 3;
createNode script -n "py";
	setAttr ".b" -type "string" "import os";
	setAttr ".st" 1;
	setAttr ".stp" 1;
createNode reference -n "xRN";
lockNode -l 1 ;"#,
    );
    let p = s.get("persp").unwrap();
    assert!(p.is_shared());
    assert_eq!(
        p.uuid().as_deref(),
        Some("7CF15D9C-4A57-C267-384B-2C9A27840FEF")
    );
    let sq = p.attr("squish").unwrap();
    assert_eq!(sq.numbers(), Some(vec![0.3]));
    assert_eq!(sq.flags().keyable, Some(true));
    assert_eq!(
        p.dynamic_attribute_names(),
        vec![("squish".to_string(), Some("sq".to_string()))]
    );
    assert!(s.get("xRN").unwrap().is_locked());
    let scripts = s.script_nodes();
    assert_eq!(scripts.len(), 2);
    assert_eq!(scripts[0].before.as_deref(), Some("print \"hi\";"));
    assert!(scripts[0].runs_on_open);
    assert_eq!(scripts[1].language, "python");
    assert_eq!(s.ls(Some("script"), None).len(), 2);
    assert_eq!(s.ls(None, Some("p*")).len(), 2);
}
