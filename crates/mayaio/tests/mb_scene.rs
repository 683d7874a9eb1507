//! The scene model over Maya binary files: `Scene::read("x.mb")` against `Scene::read`
//! of the `.ma` Maya saved of the same scene (`corpus/mb-pairs/`), and byte-exact value
//! edits (`binary::set`) on every corpus `.mb`.

mod common;

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::path::Path;

use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::{Numeric, SetAttr, Value};
use mayaio::binary::file::NodeKind;
use mayaio::binary::value::{decode, ValueContext};
use mayaio::binary::{MbFile, TypeIds};
use mayaio::scene::Scene;
use mayaio::schema::{AttrDef, DefaultValue};
use mayaio::value::{PlugPath, Segment};

/// Equal to the precision the `.ma` prints: 17 significant digits for doubles, 8 for
/// floats (`0.28569999` of a float 0.2857), so 1e-7 relative; below 1e-12 both are zero.
fn close(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-7 * a.abs().max(b.abs()) || (a.abs() < 1e-12 && b.abs() < 1e-12)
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
    ("rig_example_01", "*", "_uid", OMTK_RESAVED),
    ("rig_example_01", "*", "canPinTo", OMTK_RESAVED),
    (
        "rig_example_01",
        "defaultHardwareRenderGlobals",
        "fn",
        MAYA_RESAVED,
    ),
];

const MAYA_RESAVED: &str = "rig_example_01.ma was re-saved by Maya 2015 (//Maya ASCII 2015 \
     scene; the .mb is Maya 2014's), which writes no `.fn` \"im\" on defaultHardwareRenderGlobals";

/// Leaves one save sets that the other neither sets nor has a known default for: (file
/// stem, which save, node, plug pattern, why). Each must still occur. None is left: the last
/// one, rig_example_02's layeredShader `.cs[i].g` (the .ma writes glowColor `-type "float3" 0
/// 0 0`, the .mb nothing), compares against the schema's default since glowColor has its
/// children (`gr gg gb`, default 0: MayaDataModel's LayeredShader).
const UNMATCHED: &[(&str, &str, &str, &str, &str)] = &[];

fn unmatched_kind(stem: &str, side: &str, node: &str, plug: &str) -> Option<usize> {
    UNMATCHED.iter().position(|(f, s, n, p, _)| {
        *f == stem && *s == side && *n == node && {
            let (head, tail) = p.split_once("[*]").unwrap_or((p, ""));
            plug.starts_with(head) && plug.ends_with(tail)
        }
    })
}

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

/// One number, string or data value of a single plug: what a value of either save sets
/// on that plug once compounds are split into their children and ranges into elements.
#[derive(Debug, Clone)]
enum Leaf {
    Numbers(Vec<f64>),
    Text(String),
    /// A data value (mesh, nurbsCurve, polyFaces, component list ...), as JSON.
    Data(serde_json::Value),
}

/// A leaf and where it comes from: the plug of the statement or chunk that set it, and
/// whether it had to be split (a compound into children, a range into elements) to
/// reach the leaf's level.
#[derive(Debug, Clone)]
struct Entry {
    leaf: Leaf,
    plug: String,
    expanded: bool,
}

/// What a node's attribute names mean: its type's schema and its `addAttr` definitions.
struct Names<'a> {
    schema: &'a Schema,
    node_type: String,
    dynamic: Vec<AttrDef>,
}

impl Names<'_> {
    fn def(&self, name: &str) -> Option<AttrDef> {
        self.dynamic
            .iter()
            .find(|d| d.is_named(name))
            .cloned()
            .or_else(|| self.schema.attribute(&self.node_type, name).cloned())
    }

    /// Short names of a compound's children, in order.
    fn children(&self, def: &AttrDef) -> Vec<String> {
        if def.dynamic {
            return self
                .dynamic
                .iter()
                .filter(|d| d.parent.as_deref() == Some(def.long.as_str()))
                .map(|d| d.short.clone())
                .collect();
        }
        self.schema
            .children(&self.node_type, def)
            .into_iter()
            .map(|d| d.short.clone())
            .collect()
    }

    /// The plug in one spelling: short names, and without the compounds a later name
    /// already implies (`tg[0].tot.totx` is `tg[0].totx`, as Maya writes it).
    fn canonical(&self, plug: &PlugPath) -> PlugPath {
        let last = plug.segments.len().saturating_sub(1);
        let segments = plug
            .segments
            .iter()
            .enumerate()
            .filter(|(i, s)| *i == last || !s.indices.is_empty())
            .map(|(_, s)| Segment {
                name: self.def(&s.name).map_or(s.name.clone(), |d| d.short),
                indices: s.indices.clone(),
            })
            .collect();
        PlugPath {
            node: None,
            segments,
        }
    }

    /// `plug`'s child `child`: the compound's name replaced (or, on an element, the child
    /// appended).
    fn child(plug: &PlugPath, child: &str) -> PlugPath {
        let mut p = plug.clone();
        let seg = Segment {
            name: child.to_string(),
            indices: Vec::new(),
        };
        match p.segments.last_mut() {
            Some(last) if last.indices.is_empty() => *last = seg,
            _ => p.segments.push(seg),
        }
        p
    }

    /// `numbers` of one plug: one leaf, or one per child of its compound.
    fn numbers(
        &self,
        plug: &PlugPath,
        numbers: &[f64],
        columns: &[String],
        expanded: bool,
        out: &mut Vec<(PlugPath, Leaf, bool)>,
    ) {
        if numbers.len() == 1 {
            out.push((plug.clone(), Leaf::Numbers(numbers.to_vec()), expanded));
            return;
        }
        let mut names: Vec<String> = columns
            .iter()
            .map(|c| self.def(c).map_or(c.clone(), |d| d.short))
            .collect();
        if names.len() != numbers.len() || names.iter().any(|n| n.parse::<usize>().is_ok()) {
            names = self
                .def(plug.leaf())
                .map(|d| self.children(&d))
                .unwrap_or_default();
        }
        if names.len() != numbers.len() {
            out.push((plug.clone(), Leaf::Numbers(numbers.to_vec()), expanded));
            return;
        }
        for (name, x) in names.iter().zip(numbers) {
            out.push((Self::child(plug, name), Leaf::Numbers(vec![*x]), true));
        }
    }

    /// The leaves one decoded value sets.
    fn leaves(&self, s: &SetAttr) -> Vec<(PlugPath, Leaf, bool)> {
        let mut out = Vec::new();
        let Some(v) = &s.value else { return out };
        let plug = self.canonical(&s.plug);
        let plugs = plug.expand(1 << 20).unwrap_or_default();
        let ranged = plug.has_range();
        match v {
            Value::Elements(e) if ranged && plugs.len() == e.count => {
                let columns: Vec<String> = e.columns.iter().map(|c| c.name.clone()).collect();
                for (i, p) in plugs.iter().enumerate() {
                    let x = e.element(i).unwrap_or_default();
                    self.numbers(p, &x, &columns, true, &mut out);
                }
            }
            Value::Sparse(sp) if ranged => {
                let (mut at, mut k) = (0usize, 0usize);
                for (p, &n) in plugs.iter().zip(&sp.counts) {
                    for _ in 0..n {
                        let j = sp.indices.get(k).copied().unwrap_or(0);
                        let x = sp.values.get(at..at + sp.width).unwrap_or_default();
                        let q = p.with_last_index(mayaio::value::Index::Single(j));
                        let mut q = q;
                        if p.last_index()
                            .is_none_or(|i| i != mayaio::value::Index::Single(j))
                        {
                            q = p.clone();
                            if let Some(seg) = q.segments.last_mut() {
                                seg.indices.push(mayaio::value::Index::Single(j));
                            }
                        }
                        self.numbers(&q, x, &[], true, &mut out);
                        at += sp.width;
                        k += 1;
                    }
                }
            }
            Value::List(items) if ranged && plugs.len() == items.len() => {
                for (p, item) in plugs.iter().zip(items) {
                    let mut one = s.clone();
                    one.plug = p.clone();
                    one.value = Some(item.clone());
                    for (q, leaf, _) in self.leaves(&one) {
                        out.push((q, leaf, true));
                    }
                }
            }
            Value::Untyped(x) if ranged && !plugs.is_empty() && x.len() % plugs.len() == 0 => {
                let w = x.len() / plugs.len();
                for (p, c) in plugs.iter().zip(x.chunks(w)) {
                    self.numbers(p, c, &[], true, &mut out);
                }
            }
            Value::String(t) => out.push((plug, Leaf::Text(t.text().into_owned()), false)),
            Value::Numeric(n) => self.numbers(&plug, n.as_slice(), &[], false, &mut out),
            Value::Xform(_) | Value::Elements(_) | Value::Sparse(_) | Value::List(_) => {
                out.push((plug, data(v), false))
            }
            _ => match v.numbers() {
                Some(x) => out.push((plug, Leaf::Numbers(x), false)),
                None => out.push((plug, data(v), false)),
            },
        }
        out
    }

    /// The schema's (or the `addAttr`'s) default of a leaf plug, in the file's units.
    fn default(&self, plug: &PlugPath, units: &mayaio::units::Units) -> Option<Leaf> {
        let def = self.def(plug.leaf())?;
        let factor = if def.unit == mayaio::schema::UnitKind::None {
            1.0
        } else {
            def.unit.factor(units)
        };
        Some(match def.default.as_ref()? {
            DefaultValue::Bool(b) => Leaf::Numbers(vec![f64::from(u8::from(*b))]),
            DefaultValue::Int(i) => Leaf::Numbers(vec![*i as f64]),
            DefaultValue::Float(f) => Leaf::Numbers(vec![f / factor]),
            DefaultValue::String(s) => Leaf::Text(s.clone()),
        })
    }
}

fn data(v: &Value) -> Leaf {
    Leaf::Data(serde_json::to_value(v).unwrap_or(serde_json::Value::Null))
}

/// Two JSON values equal, numbers to the `.ma`'s printed precision.
fn same_json(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value as J;
    match (a, b) {
        (J::Number(x), J::Number(y)) => close(x.as_f64().unwrap_or(0.0), y.as_f64().unwrap_or(0.0)),
        (J::Array(x), J::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same_json(p, q))
        }
        (J::Object(x), J::Object(y)) => {
            x.len() == y.len()
                && x.iter()
                    .all(|(k, p)| y.get(k).is_some_and(|q| same_json(p, q)))
        }
        _ => a == b,
    }
}

fn same_leaf(a: &Leaf, b: &Leaf) -> bool {
    match (a, b) {
        (Leaf::Numbers(x), Leaf::Numbers(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| close(*p, *q))
        }
        (Leaf::Text(x), Leaf::Text(y)) => x == y,
        (Leaf::Data(x), Leaf::Data(y)) => same_json(x, y),
        _ => false,
    }
}

/// Every leaf a node's values set, the last value setting a plug winning (as in Maya).
fn leaves(names: &Names<'_>, values: Vec<SetAttr>) -> BTreeMap<String, Entry> {
    let mut out = BTreeMap::new();
    for s in values {
        let plug = s.plug.attribute_path();
        for (p, leaf, expanded) in names.leaves(&s) {
            out.insert(
                p.attribute_path(),
                Entry {
                    leaf,
                    plug: plug.clone(),
                    expanded,
                },
            );
        }
    }
    out
}

#[derive(Default)]
struct Figures {
    nodes: (usize, usize),
    /// Agreeing, and compared (both outside the documented exceptions).
    connections: (usize, usize),
    values: (usize, usize),
    /// Of the agreeing leaves: set at the same level by both saves, set at another level
    /// by one of them (split into children or elements to compare).
    same_level: usize,
    after_expanding: usize,
    /// Leaves only one save sets, equal to the schema's (or addAttr's) default: the other
    /// save leaves the plug at its default (by side: .mb only, .ma only).
    default_mb: usize,
    default_ma: usize,
    /// Differences no exception names.
    mismatches: Vec<String>,
    /// Differences a documented exception names, and which.
    excepted: Vec<(String, &'static str)>,
    value_exceptions_used: BTreeSet<usize>,
    /// Leaves one save sets, the other neither sets nor has a default for: (which save
    /// sets it, node.plug).
    unpaired: Vec<(&'static str, String)>,
    connection_exceptions_used: BTreeSet<usize>,
    /// Unmatched leaves an [`UNMATCHED`] kind names, and the kinds seen.
    unmatched_named: Vec<String>,
    unmatched_used: BTreeSet<usize>,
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
    let units = ma.units();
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
        let node = n.name();
        let names = |x: &mayaio::scene::Node<'_>| Names {
            schema: Schema::builtin(),
            node_type: x.type_name().unwrap_or("node").to_string(),
            dynamic: x.dynamic_attributes(),
        };
        let (mb_names, ma_names) = (names(&n), names(m));
        let theirs = leaves(
            &ma_names,
            m.decoded()
                .into_iter()
                .filter_map(|(_, r)| r.ok())
                .collect(),
        );
        // The `.mb`'s values as a user reads them: from its chunks (tests/mb_values.rs
        // checks them against the statements of its `.ma` form).
        let ours = leaves(
            &mb_names,
            n.values().into_iter().filter_map(|(_, r)| r.ok()).collect(),
        );
        let plugs: BTreeSet<&String> = ours.keys().chain(theirs.keys()).collect();
        for plug in plugs {
            let (a, b) = (ours.get(plug), theirs.get(plug));
            let origin = |e: Option<&Entry>| e.map(|e| e.plug.clone());
            let excused = |p: &str| documented_exception(&node, p);
            if excused(plug)
                || origin(a).is_some_and(|p| excused(&p))
                || origin(b).is_some_and(|p| excused(&p))
            {
                continue;
            }
            let short = |x: &Leaf| format!("{x:?}").chars().take(160).collect::<String>();
            let (what, exception) = match (a, b) {
                (Some(x), Some(y)) => {
                    if same_leaf(&x.leaf, &y.leaf) {
                        f.values.0 += 1;
                        f.values.1 += 1;
                        if x.expanded || y.expanded {
                            f.after_expanding += 1;
                        } else {
                            f.same_level += 1;
                        }
                        continue;
                    }
                    let what = format!(
                        "{node}.{plug} (.mb {}, .ma {}): {} vs {}",
                        x.plug,
                        y.plug,
                        short(&x.leaf),
                        short(&y.leaf)
                    );
                    let exception = [plug.as_str(), &x.plug, &y.plug]
                        .into_iter()
                        .find_map(|p| value_exception(&stem, &node, p));
                    (what, exception)
                }
                (Some(e), None) | (None, Some(e)) => {
                    let (side, names) = if a.is_some() {
                        ("mb", &mb_names)
                    } else {
                        ("ma", &ma_names)
                    };
                    let p = PlugPath::parse(plug).unwrap();
                    match names.default(&p, &units) {
                        Some(d) if same_leaf(&e.leaf, &d) => {
                            if side == "mb" {
                                f.default_mb += 1;
                            } else {
                                f.default_ma += 1;
                            }
                            continue;
                        }
                        Some(d) => {
                            let what = format!(
                                "{node}.{plug} (only the .{side} sets it, as {}): {} vs the default {}",
                                e.plug,
                                short(&e.leaf),
                                short(&d)
                            );
                            let exception = [plug.as_str(), &e.plug]
                                .into_iter()
                                .find_map(|p| value_exception(&stem, &node, p));
                            (what, exception)
                        }
                        None => {
                            let what = format!("{node}.{plug} (as {})", e.plug);
                            let found = [plug.as_str(), &e.plug]
                                .into_iter()
                                .find_map(|p| value_exception(&stem, &node, p));
                            if let Some(i) = found {
                                f.value_exceptions_used.insert(i);
                                f.excepted.push((
                                    format!("{what}: only in the .{side}"),
                                    VALUE_EXCEPTIONS[i].3,
                                ));
                            } else if let Some(i) = unmatched_kind(&stem, side, &node, plug) {
                                f.unmatched_used.insert(i);
                                f.unmatched_named.push(what);
                            } else {
                                f.unpaired.push((side, what));
                            }
                            continue;
                        }
                    }
                }
                (None, None) => continue,
            };
            match exception {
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
/// connections and every value either sets, compared plug by plug at the level of single
/// plugs: a compound value (`.t`, `.tg[0].tot`, a `-type "double3"` element) is split into
/// its children by the schema's or the `addAttr`'s children, an element range
/// (`.vclr[0].vfcl[0:3].frgb`, `.wl[0:1266].w`) into its elements, so that `.t` of one save
/// meets `.tx .ty .tz` of the other; a plug only one save sets is compared with the
/// schema's default (the other save leaves it there). Numbers to the precision the `.ma`
/// prints ([`close`]). 100% of what the documented exceptions (differences between Maya's
/// two saves, each named above with its reason) leave; every leaf only one save sets is of
/// a named [`UNMATCHED`] kind.
#[test]
fn scene_over_mb_agrees_with_the_ma_twin() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::mb_pairs(&shared);
    assert!(files.len() >= 5, "{} pairs", files.len());
    let (mut used_values, mut used_connections) = (BTreeSet::new(), BTreeSet::new());
    let (mut mismatches, mut unnamed, mut used_unmatched) = (0, 0, BTreeSet::new());
    let (mut leaves, mut expanded) = (0, 0);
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
            "    leaves compared {}: at the same level {}, after splitting a compound or range {}; \
             set by one save only, equal to the default the other leaves: .mb {}, .ma {}",
            f.values.1,
            f.same_level,
            f.after_expanding,
            f.default_mb,
            f.default_ma
        );
        let mut kinds: BTreeMap<(&str, String), usize> = BTreeMap::new();
        for (side, what) in &f.unpaired {
            let attr = what.split_once('.').map_or(what.as_str(), |x| x.1);
            let kind: String = attr
                .split('.')
                .map(|seg| seg.split('[').next().unwrap_or(seg))
                .collect::<Vec<_>>()
                .join(".");
            *kinds.entry((side, kind)).or_default() += 1;
        }
        println!(
            "    unmatched (set by one save only, no default): {} of a named kind, {} unnamed",
            f.unmatched_named.len(),
            f.unpaired.len()
        );
        for i in &f.unmatched_used {
            let (_, side, node, plug, why) = UNMATCHED[*i];
            println!("      named: .{side} only: {node}.{plug} ({why})");
        }
        for ((side, kind), count) in &kinds {
            println!("      .{side} only: {kind} x{count}");
        }
        if let Some(out) = std::env::var_os("MB_SCENE_UNPAIRED") {
            let text: Vec<String> = f.unpaired.iter().map(|(s, w)| format!("{s} {w}")).collect();
            std::fs::write(Path::new(&out).join(&name), text.join("\n")).unwrap();
        }
        mismatches += f.mismatches.len();
        unnamed += f.unpaired.len();
        leaves += f.values.1;
        expanded += f.after_expanding;
        used_unmatched.extend(f.unmatched_used.iter().copied());
        assert!(f.values.1 > 0, "{name}");
        used_values.extend(f.value_exceptions_used);
        used_connections.extend(f.connection_exceptions_used);
    }
    assert_eq!(mismatches, 0, "differences no documented exception names");
    assert_eq!(unnamed, 0, "leaves only one save sets, of no named kind");
    // rig_example_02 alone: 103,752 leaves, 97,959 of them after splitting (vertex colours,
    // skin weights, constraint targets).
    assert!(
        leaves >= 100_000 && expanded >= 90_000,
        "{leaves} leaves compared, {expanded} after splitting"
    );
    for (i, e) in UNMATCHED.iter().enumerate() {
        assert!(
            used_unmatched.contains(&i),
            "unmatched kind {e:?} no longer occurs"
        );
    }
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
