//! The scene model over Maya binary files: `Scene::read("x.mb")` against `Scene::read`
//! of the `.ma` Maya saved of the same scene (`corpus/mb-pairs/`), and byte-exact value
//! edits (`binary::set`) on every corpus `.mb`.

mod common;

use std::collections::{BTreeSet, HashMap};
use std::path::Path;

use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::{Numeric, Value};
use mayaio::binary::file::NodeKind;
use mayaio::binary::value::{decode, ValueContext};
use mayaio::binary::{MbFile, TypeIds};
use mayaio::scene::Scene;

fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-6 * a.abs().max(b.abs()) || (a.abs() < 1e-12 && b.abs() < 1e-12)
}

fn same_value(a: &Value, b: &Value) -> bool {
    match (a.as_str(), b.as_str()) {
        (Some(x), Some(y)) => x == y,
        _ => match (a.numbers(), b.numbers()) {
            (Some(x), Some(y)) => {
                x.len() == y.len() && x.iter().zip(&y).all(|(p, q)| close(*p, *q))
            }
            _ => a.type_name() == b.type_name(),
        },
    }
}

/// Differences the two saves of a pair really have (see mb_corpus.rs): the camera and the
/// panel layout moved between the saves.
fn documented_exception(node: &str, plug: &str) -> bool {
    matches!(
        (node, plug),
        ("persp", "t" | "r") | ("perspShape", "coi" | "fd" | "ow" | "ncp" | "fcp")
    ) || node == "uiConfigurationScriptNode"
}

const HYPERGRAPH: &str = "the Hypergraph's view and layout (its panel state, and which node each \
     of its entries shows) were changed between the saves";
const OMTK_RESAVED: &str = "rig_example_01.ma is a re-save months later (//Last modified: Aug 28 \
     2014, the .mb May 10 2014) by a newer omtk, which writes its `_class` as the full class path \
     and renamed the RigRoot's `aChildrens` attribute to `children`";
const EVALUATED: &str = "an IK- or constraint-evaluated rotation that Maya recomputed between the \
     saves (the .ma 70 minutes after the .mb, //Last modified: 11:45 and 10:35 PM): components \
     near zero differ by less than 1e-5 degrees";
const EDITED: &str = "edited between the saves (the .ma 12 days after the .mb, //Last modified: \
     Aug 21 and Aug 09 2014): the joint orient is another rotation";

/// Values the two saves of a pair differ in: (file stem, node, plug, why). A `*` node is
/// any node; a plug ending in `*` is a prefix. Each must still occur (the test fails on
/// one that no longer does).
const VALUE_EXCEPTIONS: &[(&str, &str, &str, &str)] = &[
    ("rig_example_01", "hyperView1", "vl", HYPERGRAPH),
    ("rig_example_01", "hyperView1", "vh", HYPERGRAPH),
    ("rig_example_01", "hyperLayout1", "hyp[*", HYPERGRAPH),
    ("rig_example_01", "*", "_class", OMTK_RESAVED),
    (
        "rig_example_02",
        "anm_thigh_l_atts_offset_parentConstraint1",
        "lr",
        EVALUATED,
    ),
    ("rig_example_02", "rig_thigh_l_ik", "r", EVALUATED),
    ("rig_example_02", "rig_toes_l_ik", "r", EVALUATED),
    ("rig_example_02", "rig_toes_r_ik", "r", EVALUATED),
    ("rig_example_02", "rig_upperarm_r_ik", "r", EVALUATED),
    (
        "rig_example_02",
        "jnt_thigh_l_parentConstraint1",
        "lr",
        EVALUATED,
    ),
    (
        "rig_example_02",
        "jnt_toes_r_parentConstraint1",
        "lr",
        EVALUATED,
    ),
    ("rig_ik", "jnt_arm_01", "jo", EDITED),
];

/// Connections only one save of a pair has: (file stem, destination plug, why); a
/// destination ending in `*` is a prefix.
const CONNECTION_EXCEPTIONS: &[(&str, &str, &str)] = &[
    ("rig_example_01", "hyperLayout1.hyp[*", HYPERGRAPH),
    ("rig_example_01", "RigRoot.aChildrens[*", OMTK_RESAVED),
    ("rig_example_01", "RigRoot.children[*", OMTK_RESAVED),
];

fn matches_pattern(pattern: &str, text: &str) -> bool {
    match pattern.strip_suffix('*') {
        Some(prefix) => text.starts_with(prefix),
        None => pattern == text,
    }
}

/// The value exception (its index) that names `node.plug` of the pair `stem`.
fn value_exception(stem: &str, node: &str, plug: &str) -> Option<usize> {
    VALUE_EXCEPTIONS.iter().position(|(f, n, p, _)| {
        *f == stem && (*n == "*" || *n == node) && matches_pattern(p, plug)
    })
}

fn connection_exception(stem: &str, destination: &str) -> Option<usize> {
    CONNECTION_EXCEPTIONS
        .iter()
        .position(|(f, d, _)| *f == stem && matches_pattern(d, destination))
}

#[derive(Default)]
struct Figures {
    nodes: (usize, usize),
    /// Agreeing, and compared (both outside the documented exceptions).
    connections: (usize, usize),
    values: (usize, usize),
    /// Differences no exception names.
    mismatches: Vec<String>,
    /// Differences a documented exception names, and which.
    excepted: Vec<(String, &'static str)>,
    value_exceptions_used: BTreeSet<usize>,
    /// Values of the `.mb` whose plug no statement of the `.ma` node sets as one value.
    unpaired: Vec<String>,
    connection_exceptions_used: BTreeSet<usize>,
}

fn pct(t: (usize, usize)) -> f64 {
    if t.1 == 0 {
        100.0
    } else {
        100.0 * t.0 as f64 / t.1 as f64
    }
}

fn compare(mb_path: &Path) -> Figures {
    let stem = mb_path.file_stem().unwrap().to_string_lossy().into_owned();
    let mb = Scene::read(mb_path.to_str().unwrap()).unwrap();
    let ma = Scene::read(mb_path.with_extension("ma").to_str().unwrap()).unwrap();
    let key = |n: &mayaio::scene::Node<'_>| {
        (
            n.name(),
            n.type_name().map(str::to_string),
            n.parent().map(|p| p.name()),
        )
    };
    let ma_nodes: HashMap<_, _> = ma.nodes().map(|n| (key(&n), n)).collect();
    let mut f = Figures::default();
    for n in mb.nodes() {
        f.nodes.1 += 1;
        let Some(m) = ma_nodes.get(&key(&n)) else {
            f.mismatches
                .push(format!("node {} only in the .mb", n.name()));
            continue;
        };
        f.nodes.0 += 1;
        let theirs: HashMap<String, Value> = m
            .decoded()
            .into_iter()
            .filter_map(|(_, r)| r.ok())
            .filter_map(|s| Some((s.plug.attribute_path(), s.value?)))
            .collect();
        // The `.mb`'s values as a user reads them: from its chunks (tests/mb_values.rs
        // checks them against the statements of its `.ma` form).
        for (_, r) in n.values() {
            let Ok(s) = r else { continue };
            let Some(v) = s.value else { continue };
            let plug = s.plug.attribute_path();
            if documented_exception(&n.name(), &plug) {
                continue;
            }
            let Some(w) = theirs.get(&plug) else {
                f.unpaired.push(format!("{}.{plug}", n.name()));
                continue;
            };
            if same_value(&v, w) {
                f.values.0 += 1;
                f.values.1 += 1;
                continue;
            }
            let short = |x: &Value| format!("{x:?}").chars().take(160).collect::<String>();
            let what = format!("{}.{plug}: {} vs {}", n.name(), short(&v), short(w));
            match value_exception(&stem, &n.name(), &plug) {
                Some(i) => {
                    f.value_exceptions_used.insert(i);
                    f.excepted.push((what, VALUE_EXCEPTIONS[i].3));
                }
                None => {
                    f.values.1 += 1;
                    f.mismatches.push(what);
                }
            }
        }
    }
    let conns = |s: &Scene| -> BTreeSet<(String, String)> {
        s.connections()
            .map(|c| {
                (
                    c.source_plug().trim_start_matches(':').to_string(),
                    c.destination_plug().trim_start_matches(':').to_string(),
                )
            })
            .collect()
    };
    let (a, b) = (conns(&mb), conns(&ma));
    let agreed = a.intersection(&b).count();
    let mut excepted = 0;
    for (only, (x, y)) in a
        .difference(&b)
        .map(|c| ("mb", c))
        .chain(b.difference(&a).map(|c| ("ma", c)))
    {
        let what = format!("connection {x} -> {y}: only in the .{only}");
        match connection_exception(&stem, y) {
            Some(i) => {
                f.connection_exceptions_used.insert(i);
                f.excepted.push((what, CONNECTION_EXCEPTIONS[i].2));
                excepted += usize::from(only == "mb");
            }
            None => f.mismatches.push(what),
        }
    }
    f.connections = (agreed, a.len() - excepted);
    // Header: the same requires (plug-ins and versions; rig_example_01's .ma says the
    // Maya that re-saved it).
    let resaved = mb_path.to_string_lossy().contains("rig_example_01");
    let req = |s: &Scene| -> BTreeSet<(String, String)> {
        s.requires()
            .iter()
            .filter(|r| !(resaved && r.plugin == "maya"))
            .map(|r| (r.plugin.clone(), r.version.clone()))
            .collect()
    };
    let missing: Vec<_> = req(&ma).difference(&req(&mb)).cloned().collect();
    assert!(
        missing.is_empty(),
        "{}: requires {missing:?}",
        mb_path.display()
    );
    assert_eq!(mb.units(), ma.units(), "{}", mb_path.display());
    f
}

/// Every pair's `.mb` scene agrees with its `.ma` twin in node names, types, parents,
/// connections and every value both set (numbers to 1e-6 relative, as the `.ma` prints
/// them): 100% of what the documented exceptions (differences between Maya's two saves,
/// each named above with its reason) leave.
#[test]
fn scene_over_mb_agrees_with_the_ma_twin() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::mb_pairs(&shared);
    assert!(files.len() >= 5, "{} pairs", files.len());
    let (mut used_values, mut used_connections) = (BTreeSet::new(), BTreeSet::new());
    let mut mismatches = 0;
    for p in &files {
        let f = compare(p);
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        println!(
            "{name}: nodes {:.1}% ({}/{}), connections {:.1}% ({}/{}), values {:.1}% ({}/{}); {} documented exceptions",
            pct(f.nodes),
            f.nodes.0,
            f.nodes.1,
            pct(f.connections),
            f.connections.0,
            f.connections.1,
            pct(f.values),
            f.values.0,
            f.values.1,
            f.excepted.len()
        );
        for (what, why) in &f.excepted {
            println!("    exception: {what}\n      ({why})");
        }
        for m in &f.mismatches {
            println!("    MISMATCH {m}");
        }
        println!(
            "    .mb values with no .ma value of the same plug: {}",
            f.unpaired.len()
        );
        if let Some(out) = std::env::var_os("MB_SCENE_UNPAIRED") {
            let text = f.unpaired.join("\n");
            std::fs::write(Path::new(&out).join(&name), text).unwrap();
        }
        mismatches += f.mismatches.len();
        assert!(f.values.1 > 0, "{name}");
        used_values.extend(f.value_exceptions_used);
        used_connections.extend(f.connection_exceptions_used);
    }
    assert_eq!(mismatches, 0, "differences no documented exception names");
    for (i, e) in VALUE_EXCEPTIONS.iter().enumerate() {
        assert!(used_values.contains(&i), "exception {e:?} no longer occurs");
    }
    for (i, e) in CONNECTION_EXCEPTIONS.iter().enumerate() {
        assert!(
            used_connections.contains(&i),
            "exception {e:?} no longer occurs"
        );
    }
}

#[test]
fn mb_scene_refuses_to_be_written_as_mb() {
    let Some(shared) = common::shared() else {
        return;
    };
    let p = &common::mb_pairs(&shared)[0];
    let scene = Scene::read(p.to_str().unwrap()).unwrap();
    let dir = std::env::temp_dir().join(format!("mayaio-mb-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Under a .mb name: the .mb bytes (unedited: the input itself).
    let out = dir.join("out.mb");
    scene.write(out.to_str().unwrap()).unwrap();
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(p).unwrap());
    // As .ma it is the conversion, and reads back with the same nodes.
    let ma = dir.join("out.ma");
    scene.write(ma.to_str().unwrap()).unwrap();
    let back = Scene::read(ma.to_str().unwrap()).unwrap();
    assert_eq!(back.node_count(), scene.node_count());
    std::fs::remove_dir_all(&dir).ok();
}

fn load(p: &Path) -> Vec<u8> {
    mayaio::io::Opener::new()
        .read(p.to_str().unwrap())
        .unwrap()
        .into_vec()
}

#[test]
fn set_value_rewrites_only_its_chunk() {
    let Some(shared) = common::shared() else {
        return;
    };
    let mut files = Vec::new();
    for d in ["mb", "mb-more", "mb-pairs"] {
        files.extend(common::files_with_suffix(
            &shared.join("corpus").join(d),
            &[".mb", ".mb.gz"],
        ));
    }
    assert!(files.len() >= 20);
    let types = TypeIds::builtin();
    let mut edited = 0;
    let mut appended = 0;
    for p in &files {
        let data = load(p);
        let mb = MbFile::parse(&data).unwrap();
        let units = mb.units();
        // A double3 value chunk of a typed node: same size, only its 24 bytes change.
        let found = mb
            .nodes
            .iter()
            .filter(|n| n.kind == NodeKind::Created)
            .find_map(|n| {
                let t = mb.type_name(n, types)?;
                let c = mb
                    .chunks(n)
                    .find(|c| &c.tag.0 == b"DBL3" && c.payload.len() == 24)?;
                Some((n, t, c))
            });
        if let Some((n, t, c)) = found {
            let ctx = ValueContext::new(Schema::builtin(), Some(t), &units);
            let Ok(Some(Value::Numeric(old))) = decode(&c, &ctx) else {
                continue;
            };
            let new = Value::Numeric(Numeric {
                values: [1.5, -2.25, 1e-3, 0.0],
                ..old
            });
            let (edits, added) =
                mayaio::binary::set::set_value(&mb, n, &c.plug_text(), &new, &ctx).unwrap();
            assert!(!added);
            let out = edits.apply(&data).unwrap();
            assert_eq!(out.len(), data.len(), "{}", p.display());
            let start = c.payload_offset as usize;
            assert_eq!(&out[..start], &data[..start], "{}", p.display());
            assert_eq!(&out[start + 24..], &data[start + 24..], "{}", p.display());
            let back = MbFile::parse(&out).unwrap();
            let bc = back.chunk_at(c.offset).unwrap();
            let v = decode(&bc, &ctx).unwrap().unwrap();
            assert!(same_value(&v, &new), "{}: {v:?}", p.display());
            edited += 1;
        }
        // A transform without a visibility chunk gets one appended to its group.
        let target = mb.nodes.iter().find(|n| {
            n.kind == NodeKind::Created
                && mb.type_name(n, types) == Some("transform")
                && mb.chunks(n).all(|c| c.plug != b"v")
        });
        if let Some(n) = target {
            let ctx = ValueContext::new(Schema::builtin(), Some("transform"), &units);
            let (edits, added) =
                mayaio::binary::set::set_value(&mb, n, "v", &Value::Bool(false), &ctx).unwrap();
            assert!(added);
            let out = edits.apply(&data).unwrap();
            assert!(mayaio::iff::check(&out).is_valid(), "{}", p.display());
            let back = MbFile::parse(&out).unwrap();
            assert_eq!(back.nodes.len(), mb.nodes.len());
            let bn = back.nodes.iter().find(|b| b.offset == n.offset).unwrap();
            let vc = back.chunks(bn).find(|c| c.plug == b"v").unwrap();
            assert_eq!(decode(&vc, &ctx).unwrap(), Some(Value::Bool(false)));
            // Everything before the node's end is unchanged but the size fields above it.
            let end = (n.end as usize).min(data.len());
            let grown = out.len() - data.len();
            assert_eq!(&out[end + grown..], &data[end..], "{}", p.display());
            appended += 1;
        }
    }
    assert!(
        edited >= 10 && appended >= 10,
        "{edited} edited, {appended} appended"
    );
}
