//! The shipped schema's static tables (made by build.rs) answer exactly what the JSON says:
//! for every node type and every attribute of `data/schema/maya-nodes.json`, read here with a
//! plain serde parse, the type, unit, kind, flags, enum labels, default, compound links,
//! long/short names and inheritance chain that `Schema::builtin()` gives equal the file's,
//! every name resolves on exactly the types whose chain carries it, and the whole definitions
//! equal those of the same JSON read at run time (`Schema::from_json_texts`, the user-file
//! path).

use std::collections::{BTreeMap, HashMap, HashSet};

use mayaio::ascii::schema::{AttrDef, AttrKind, DefaultValue, Schema, UnitKind};
use serde_json::Value;

const SHIPPED: &str = include_str!("../data/schema/maya-nodes.json");

struct JsonType<'a> {
    name: &'a str,
    parent: Option<&'a str>,
    entry: &'a serde_json::Map<String, Value>,
    attributes: Vec<&'a serde_json::Map<String, Value>>,
}

fn json_types(doc: &Value) -> Vec<JsonType<'_>> {
    doc["types"]
        .as_object()
        .expect("a types table")
        .iter()
        .map(|(name, t)| {
            let entry = t.as_object().expect("a type entry");
            JsonType {
                name,
                parent: entry["parent"].as_str(),
                entry,
                attributes: entry
                    .get("attributes")
                    .and_then(Value::as_array)
                    .map(|a| {
                        a.iter()
                            .map(|x| x.as_object().expect("an attribute"))
                            .collect()
                    })
                    .unwrap_or_default(),
            }
        })
        .collect()
}

fn flag(a: &serde_json::Map<String, Value>, key: &str, default: bool) -> bool {
    a.get(key).and_then(Value::as_bool).unwrap_or(default)
}

fn strs(v: Option<&Value>) -> Vec<String> {
    v.and_then(Value::as_array)
        .map(|a| {
            a.iter()
                .map(|s| s.as_str().expect("a name").to_string())
                .collect()
        })
        .unwrap_or_default()
}

/// One attribute of the file against its definition.
fn check_attr(owner: &str, a: &serde_json::Map<String, Value>, d: &AttrDef) {
    let at = format!("{owner}.{}", a["long"].as_str().unwrap_or("?"));
    let type_name = a["type"].as_str().expect("a type");
    assert_eq!(d.long, a["long"].as_str().unwrap(), "{at}");
    assert_eq!(d.short, a["short"].as_str().unwrap(), "{at}");
    assert_eq!(d.type_name, type_name, "{at}");
    assert_eq!(d.kind, AttrKind::of_type(type_name), "{at}");
    let unit = match a.get("unit").and_then(Value::as_str) {
        Some(u) => UnitKind::parse(u).expect("a unit"),
        None => UnitKind::of_type(type_name).unwrap_or_default(),
    };
    assert_eq!(d.unit, unit, "{at}");
    assert_eq!(d.multi, flag(a, "multi", false), "{at}");
    assert_eq!(d.keyable, flag(a, "keyable", false), "{at}");
    assert_eq!(d.storable, flag(a, "storable", true), "{at}");
    assert_eq!(d.readable, flag(a, "readable", true), "{at}");
    assert_eq!(d.writable, flag(a, "writable", true), "{at}");
    assert_eq!(d.used_as_color, flag(a, "usedAsColor", false), "{at}");
    assert_eq!(d.used_as_filename, flag(a, "usedAsFilename", false), "{at}");
    assert_eq!(
        d.parent.as_deref(),
        a.get("parent").and_then(Value::as_str),
        "{at}"
    );
    assert_eq!(d.children, strs(a.get("children")), "{at}");
    let mut labels: Vec<(i64, String)> = a
        .get("enum")
        .and_then(Value::as_object)
        .map(|m| {
            m.iter()
                .map(|(i, l)| {
                    (
                        i.parse().expect("an index"),
                        l.as_str().unwrap().to_string(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    labels.sort_by_key(|(i, _)| *i);
    assert_eq!(d.enum_names, labels, "{at}");
    let default = match a.get("default") {
        None | Some(Value::Null) => None,
        Some(Value::Bool(b)) => Some(DefaultValue::Bool(*b)),
        Some(Value::String(s)) => Some(DefaultValue::String(s.clone())),
        Some(Value::Number(n)) => Some(match n.as_i64() {
            Some(i) if d.kind != AttrKind::Float => DefaultValue::Int(i),
            _ => DefaultValue::Float(n.as_f64().unwrap()),
        }),
        Some(other) => panic!("{at}: default {other}"),
    };
    match (&d.default, &default) {
        (Some(DefaultValue::Float(x)), Some(DefaultValue::Float(y))) => {
            assert_eq!(x.to_bits(), y.to_bits(), "{at}")
        }
        (x, y) => assert_eq!(x, y, "{at}"),
    }
    assert!(!d.dynamic && d.nice_name.is_none(), "{at}");
}

#[test]
fn static_tables_answer_what_the_json_says() {
    let doc: Value = serde_json::from_str(SHIPPED).expect("the shipped schema parses");
    let types = json_types(&doc);
    assert!(types.len() >= 160, "{}", types.len());
    let s = Schema::builtin();
    let by_name: HashMap<&str, &JsonType<'_>> = types.iter().map(|t| (t.name, t)).collect();

    // Types: order, parents, flags, chains, own attributes.
    let order: Vec<&str> = s.node_types().map(|t| t.name.as_str()).collect();
    assert_eq!(order, types.iter().map(|t| t.name).collect::<Vec<_>>());
    let mut attr_count = 0;
    for t in &types {
        let nt = s.node_type(t.name).unwrap_or_else(|| panic!("{}", t.name));
        assert!(s.knows(t.name));
        assert_eq!(nt.parent.as_deref(), t.parent, "{}", t.name);
        assert_eq!(
            nt.is_abstract,
            t.entry["abstract"].as_bool().unwrap(),
            "{}",
            t.name
        );
        assert_eq!(
            nt.plugin.as_deref(),
            t.entry.get("plugin").and_then(Value::as_str)
        );
        assert_eq!(nt.attributes.len(), t.attributes.len(), "{}", t.name);
        let mut chain = vec![t.name];
        while let Some(p) = by_name[chain.last().unwrap()].parent {
            chain.push(p);
        }
        assert_eq!(s.type_chain(t.name), chain, "{}", t.name);
        for base in &types {
            assert_eq!(s.is_a(t.name, base.name), chain.contains(&base.name));
        }
        for (a, d) in t.attributes.iter().zip(&nt.attributes) {
            check_attr(t.name, a, d);
            attr_count += 1;
        }
    }
    assert!(attr_count >= 2000, "{attr_count}");

    // Resolution: every long and short name of the file, on every type (and on a type the
    // schema does not know, which resolves through `node`): found exactly where the type's
    // chain carries it, and then the owner's own entry.
    let mut carriers: BTreeMap<&str, Vec<(&str, usize)>> = BTreeMap::new();
    for t in &types {
        for (i, a) in t.attributes.iter().enumerate() {
            for key in ["long", "short"] {
                carriers
                    .entry(a[key].as_str().unwrap())
                    .or_default()
                    .push((t.name, i));
            }
        }
    }
    let chains: Vec<(&str, HashSet<&str>)> = types
        .iter()
        .map(|t| (t.name, s.type_chain(t.name).into_iter().collect()))
        .chain([("studioUnknownType", ["node"].into_iter().collect())])
        .collect();
    let mut resolved = 0;
    for (name, owners) in &carriers {
        for (t, chain) in &chains {
            let expected = owners.iter().find(|(o, _)| chain.contains(o));
            match (s.attribute(t, name), expected) {
                (None, None) => {}
                (Some(d), Some((o, i))) => {
                    let own = &s.node_type(o).unwrap().attributes[*i];
                    assert!(std::ptr::eq(d, own), "{t}.{name}: {o}'s entry");
                    assert_eq!(
                        s.attribute(t, &format!(".{name}[0]")).map(|x| &x.long),
                        Some(&d.long)
                    );
                    resolved += 1;
                }
                (got, want) => panic!("{t}.{name}: got {:?}, want {want:?}", got.map(|d| &d.long)),
            }
        }
        assert!(s.attribute("transform", &format!("{name}Nope")).is_none());
    }
    assert!(resolved >= 25_000, "{resolved}");

    // Children through the chain.
    for t in &types {
        for d in s.attributes(t.name) {
            let kids: Vec<&str> = s
                .children(t.name, d)
                .iter()
                .map(|c| c.long.as_str())
                .collect();
            assert_eq!(
                kids,
                d.children.iter().map(String::as_str).collect::<Vec<_>>()
            );
        }
    }
}

#[test]
fn static_tables_equal_the_json_read_at_run_time() {
    let runtime = Schema::from_json_texts(&[("<builtin maya-nodes.json>", SHIPPED)])
        .unwrap_or_else(|e| panic!("the shipped schema does not load: {e}"));
    let s = Schema::builtin();
    assert_eq!(runtime.sources(), s.sources());
    let a: Vec<_> = runtime.node_types().collect();
    let b: Vec<_> = s.node_types().collect();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(
            (&x.name, &x.parent, x.is_abstract, &x.plugin),
            (&y.name, &y.parent, y.is_abstract, &y.plugin)
        );
        assert_eq!(x.attributes, y.attributes, "{}", x.name);
        assert_eq!(runtime.type_chain(&x.name), s.type_chain(&y.name));
        for d in runtime.attributes(&x.name) {
            for n in [&d.long, &d.short] {
                assert_eq!(
                    runtime.attribute(&x.name, n),
                    s.attribute(&x.name, n),
                    "{}.{n}",
                    x.name
                );
            }
        }
    }
    // A user text merged over the shipped tables is the same schema plus the user's types.
    let user = Schema::with_user_texts(&[]).expect("nothing merged");
    assert_eq!(user.node_types().count(), b.len());
    assert_eq!(
        user.attribute("mesh", "vt").map(|d| &d.long),
        s.attribute("mesh", "vt").map(|d| &d.long)
    );
}
