//! The attributes added to the shipped schema (listed with their sources in
//! `data/schema/sources.json`) type every corpus statement that sets them: each setAttr of a
//! listed (node type, attribute) in the shared corpus decodes with the schema's definition,
//! an explicit `-type` equals the definition's type, and the decoded value has the
//! definition's kind (a boolean word is never read as a number). A wrong type is worse than a
//! missing one; this is the oracle that would catch it.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::{TypeSource, Value, Walker};
use mayaio::ascii::{Command, Document};

const SOURCES: &str = include_str!("../data/schema/sources.json");

/// node type -> long names added for it.
fn additions() -> BTreeMap<String, BTreeSet<String>> {
    let doc: serde_json::Value = serde_json::from_str(SOURCES).expect("sources.json parses");
    let sources = doc["sources"].as_object().expect("a sources table");
    let mut out: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for add in doc["additions"].as_array().expect("an additions list") {
        let t = add["type"].as_str().expect("a type").to_string();
        for s in add["sources"].as_array().expect("sources") {
            let s = s.as_str().expect("a source key");
            assert!(sources.contains_key(s), "{t}: unknown source {s}");
        }
        let names = out.entry(t).or_default();
        for a in add["attributes"].as_array().expect("attributes") {
            names.insert(a.as_str().expect("a long name").to_string());
        }
    }
    out
}

#[test]
fn every_addition_is_in_the_schema() {
    // The shipped file loads through the checks user files get (Schema::builtin() is its
    // static tables, compared with this reading in tests/schema_builtin.rs).
    let shipped = include_str!("../data/schema/maya-nodes.json");
    if let Err(e) = Schema::from_json_texts(&[("maya-nodes.json", shipped)]) {
        panic!("the shipped schema does not load: {e}");
    }
    let schema = Schema::builtin();
    let adds = additions();
    assert!(adds.values().map(BTreeSet::len).sum::<usize>() >= 300);
    for (t, names) in &adds {
        assert!(schema.knows(t), "{t}");
        for n in names {
            let def = schema
                .attribute(t, n)
                .unwrap_or_else(|| panic!("{t}.{n} listed in sources.json but not resolvable"));
            assert_eq!(&def.long, n, "{t}.{n}");
        }
    }
}

/// The last value word of a setAttr (before `;`), when it is one word.
fn last_word(text: &[u8]) -> String {
    let s = String::from_utf8_lossy(text);
    let s = s.trim().trim_end_matches(';').trim_end();
    s.rsplit(|c: char| c.is_whitespace())
        .next()
        .unwrap_or("")
        .to_string()
}

/// Why a decoded value does not fit the definition, if it does not.
fn mismatch(
    def: &mayaio::ascii::schema::AttrDef,
    sa: &mayaio::ascii::value::SetAttr,
    text: &[u8],
) -> Option<String> {
    if sa.type_source == TypeSource::Explicit {
        let t = sa.type_name.as_deref().unwrap_or("");
        return (t != def.type_name)
            .then(|| format!("-type {t} but the schema says {}", def.type_name));
    }
    let value = sa.value.as_ref()?;
    let word = last_word(text);
    let boolean_word = matches!(
        word.as_str(),
        "yes" | "no" | "on" | "off" | "true" | "false"
    );
    let ok = match (def.type_name.as_str(), value) {
        ("bool", Value::Bool(_)) => true,
        ("long" | "short" | "byte" | "char", Value::Int(_)) => !boolean_word,
        (
            "float" | "double" | "time" | "doubleLinear" | "doubleAngle" | "floatLinear"
            | "floatAngle",
            Value::Float { .. },
        ) => !boolean_word,
        ("enum", Value::Enum(_)) => !boolean_word,
        (_, Value::Elements(_)) => def.multi && !boolean_word,
        _ => false,
    };
    (!ok).then(|| format!("{} value {value:?} for a {}", word, def.type_name))
}

#[test]
fn corpus_statements_of_added_attributes_decode_with_their_type() {
    let Some(shared) = common::shared() else {
        return;
    };
    let adds = additions();
    let schema = Schema::builtin();
    let mut files = Vec::new();
    for d in ["ma", "ma-anim"] {
        files.extend(common::files_with_suffix(
            &shared.join("corpus").join(d),
            &[".ma"],
        ));
    }
    let mut checked: BTreeMap<(String, String), usize> = BTreeMap::new();
    let mut failures = Vec::new();
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        let doc = Document::parse(bytes).unwrap();
        // Node type of each setAttr's createNode block.
        let types: BTreeMap<u32, String> = doc
            .statements()
            .filter(|s| s.command() == Command::SetAttr)
            .filter_map(|s| {
                let n = s.node_context()?;
                if n.command() != Command::CreateNode {
                    return None;
                }
                let p = n.parse().ok()?;
                let t = String::from_utf8_lossy(&p.args.first()?.bytes()).into_owned();
                Some((s.id(), t))
            })
            .collect();
        Walker::new(&doc, schema).for_each(|stmt, r| {
            let Some(t) = types.get(&stmt.id()) else {
                return;
            };
            let Some(names) = adds.get(t) else {
                return;
            };
            let where_ = format!("{}:{}", f.display(), stmt.line().unwrap_or(0));
            let sa = match r {
                Ok(sa) => sa,
                Err(e) => {
                    // Only statements of added attributes matter; find the first name.
                    let text = String::from_utf8_lossy(stmt.text()).into_owned();
                    if names.iter().any(|n| text.contains(&format!("\".{n}"))) {
                        failures.push(format!("{where_}: {e}"));
                    }
                    return;
                }
            };
            let Some(first) = sa.plug.segments.first() else {
                return;
            };
            let Some(def) = schema.attribute(t, &first.name) else {
                return;
            };
            if !names.contains(&def.long) || sa.dynamic {
                return;
            }
            *checked.entry((t.clone(), def.long.clone())).or_default() += 1;
            // The statement sets an added attribute: the listed one itself, or a listed child
            // of it (`.cl[0].clc -type "float3"`, `.cl[0].cli 1`): its leaf is checked.
            let leaf = sa
                .plug
                .segments
                .last()
                .and_then(|s| schema.attribute(t, &s.name))
                .filter(|l| names.contains(&l.long));
            if let Some(leaf) = leaf {
                if sa.unknown_attribute {
                    failures.push(format!("{where_}: {t}.{} unknown", leaf.long));
                } else if let Some(why) = mismatch(leaf, &sa, stmt.text()) {
                    failures.push(format!("{where_}: {t}.{}: {why}", leaf.long));
                }
            }
        });
    }
    let statements: usize = checked.values().sum();
    eprintln!(
        "schema additions: {} (type, attribute) pairs set by {statements} corpus statements, {} failures",
        checked.len(),
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} type mismatches, first: {:#?}",
        failures.len(),
        &failures[..failures.len().min(20)]
    );
    // The corpus exercises the additions (lower bounds; the corpus only grows).
    assert!(checked.len() >= 300, "{}", checked.len());
    assert!(statements >= 500, "{statements}");
}
