//! Values of a `.mb` scene answered straight from its chunks (`scene/mb/values.rs`),
//! against the same scene's `.ma` form (the statements, decoded by the `.ma` reader):
//! every node's values (`Node::values` against `Node::decoded`), `Node::read` of every
//! attribute it sets (file and internal units, with the definition from the chunks'
//! `addAttr`s), and `Scene::version`, on every corpus `.mb` (malware/ read as bytes only).
//! The chunk answers must come before the form is made, and leave it unmade.

mod common;

use mayaio::scene::{Layer, Node, Scene, ValueUnits};

/// How many attributes of a file `Node::read` is compared on (at most 4 a node).
const READS_PER_FILE: usize = 400;

/// What a value's error says, without where: the chunk answer's is located at the `.mb`
/// chunk, the form's in the `.ma` text made from it.
fn why(e: mayaio::Error) -> String {
    match e {
        mayaio::Error::Format(f) => format!("expected {}, found {}", f.expected, f.found),
        e => e.to_string(),
    }
}

fn form_made(scene: &Scene) -> bool {
    match scene.layer() {
        Layer::Binary(m) => m.has_ma(),
        Layer::Ascii(_) => true,
    }
}

/// The attributes a node sets (first plug component), in order of first appearance.
fn attribute_names(values: &[String]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for plug in values {
        let head = plug
            .split(['.', '['])
            .next()
            .unwrap_or_default()
            .to_string();
        if !head.is_empty() && !out.contains(&head) {
            out.push(head);
        }
    }
    out
}

/// One node's answers, one line each: values, definitions, UUID, readings.
fn answers(
    n: &Node<'_>,
    reader: &mayaio::scene::ValueReader<'_>,
    from_chunks: bool,
    attrs: &[String],
) -> Vec<String> {
    let mut out = Vec::new();
    if from_chunks {
        for (_, v) in reader.values(n) {
            out.push(format!("value {:?}", v.map_err(why)));
        }
    } else {
        for (_, v) in n.decoded() {
            out.push(format!("value {:?}", v.map_err(why)));
        }
    }
    for a in attrs {
        for units in [ValueUnits::File, ValueUnits::Internal] {
            let r = if from_chunks {
                n.read(a, units)
            } else {
                n.read_statements(a, units)
            };
            out.push(format!("read {a} {units:?} {:?}", r.map_err(why)));
        }
    }
    out
}

#[test]
fn mb_values_from_chunks_equal_those_of_the_ma_form() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "corpus .mb files: {}", files.len());
    let (mut compared, mut lazy, mut values) = (0usize, 0usize, 0usize);
    let mut differences: Vec<String> = Vec::new();
    for path in &files {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).unwrap();
        let Ok(scene) = Scene::parse(bytes) else {
            eprintln!("{name}: does not load (mb_direct_load checks the error)");
            continue;
        };
        let made_at_load = form_made(&scene);
        // The chunk answers, before anything makes the form.
        let mut chunk_answers = Vec::new();
        let mut attrs = Vec::new();
        let mut first_to_make: Option<String> = None;
        let reader = scene.value_reader();
        // A sample of the attributes is read (each read decodes its node's chunks).
        let mut reads = 0usize;
        for n in scene.nodes() {
            let before = form_made(&scene);
            let plugs: Vec<String> = reader
                .values(&n)
                .into_iter()
                .filter_map(|(_, v)| v.ok().map(|s| s.plug.attribute_path()))
                .collect();
            values += plugs.len();
            let mut names = attribute_names(&plugs);
            names.truncate(READS_PER_FILE.saturating_sub(reads).min(4));
            reads += names.len();
            chunk_answers.push(answers(&n, &reader, true, &names));
            attrs.push(names);
            if !before && form_made(&scene) {
                first_to_make = Some(format!("{} ({:?})", n.name(), n.origin()));
            }
        }
        let version = scene.version().map(str::to_string);
        let stayed_lazy = !form_made(&scene);
        if stayed_lazy {
            lazy += 1;
        } else if let Some(n) = &first_to_make {
            eprintln!("{name}: the values of {n} are read through the .ma form");
        }
        // The same answers through the .ma form.
        let form_version = scene.document().header().version.clone();
        if version != form_version {
            differences.push(format!("{name}: version {version:?} != {form_version:?}"));
        }
        for ((n, chunk), names) in scene.nodes().zip(&chunk_answers).zip(&attrs) {
            let form = answers(&n, &reader, false, names);
            if let Some(i) = (0..chunk.len().max(form.len())).find(|&i| chunk.get(i) != form.get(i))
            {
                differences.push(format!(
                    "{name}: {} item {i}:\n  chunks: {:?}\n  .ma:    {:?}",
                    n.name(),
                    chunk.get(i),
                    form.get(i)
                ));
            }
        }
        compared += 1;
        eprintln!(
            "{name}: {} nodes compared{}",
            chunk_answers.len(),
            if made_at_load {
                " (.ma form made at load)"
            } else {
                ""
            }
        );
    }
    eprintln!(
        "{compared} files, {values} values answered from chunks, {lazy} files stayed without their .ma form, {} differences",
        differences.len()
    );
    for d in differences.iter().take(40) {
        eprintln!("{d}");
    }
    assert!(compared >= 30, "compared {compared}");
    // Only scenes with referenced nodes (or names that do not resolve) need the form.
    assert!(
        lazy * 4 >= compared * 3,
        "only {lazy} of {compared} stayed lazy"
    );
    assert!(values >= 10_000, "values from chunks: {values}");
    assert!(
        differences.is_empty(),
        "{} answers from chunks differ from the .ma form's (first: {})",
        differences.len(),
        differences[0]
    );
}

/// Which of the queries behind the CLI commands make the `.ma` form of a `.mb` scene:
/// values (`get`, Python `node[...]`), `Scene::version` and the structure queries
/// (`ls`, `tree`, `connections` without their statements) must not; the rest is printed.
#[test]
fn value_and_structure_queries_leave_the_ma_form_unmade() {
    let Some(shared) = common::shared() else {
        return;
    };
    let path = shared.join("corpus/mb-pairs/renaudll+omtk/omtk/examples/rig_example_02.mb");
    if !path.exists() {
        eprintln!("skipped: {} is absent", path.display());
        return;
    }
    let load = || Scene::parse(std::fs::read(&path).unwrap()).unwrap();
    type Query = fn(&Scene) -> usize;
    let must_not: [(&str, Query); 6] = [
        ("Scene::version", |s| s.version().map_or(0, str::len)),
        ("Node::values (every node)", |s| {
            let r = s.value_reader();
            s.nodes().map(|n| r.values(&n).len()).sum()
        }),
        ("Node::read (get)", |s| {
            let n = s.find("rig_foot_l_ik_orientConstraint1").unwrap();
            usize::from(n.read("lr", ValueUnits::File).unwrap().value.is_some())
        }),
        ("Node::value", |s| {
            let n = s.find("rig_foot_l_ik_orientConstraint1").unwrap();
            usize::from(n.value("o").unwrap().is_some())
        }),
        ("ls/tree (names, types, paths, children)", |s| {
            s.nodes()
                .map(|n| n.path().len() + n.type_name().map_or(0, str::len) + n.children().len())
                .sum()
        }),
        ("connections", |s| s.connections().count()),
    ];
    for (what, q) in must_not {
        let s = load();
        assert!(q(&s) > 0, "{what}: answered nothing");
        let Layer::Binary(m) = s.layer() else {
            panic!("not a .mb layer")
        };
        assert!(!m.has_ma(), "{what} made the .ma form");
        eprintln!("{what}: no .ma form made");
    }
    let still: [(&str, Query); 5] = [
        ("Node::uuid (ls, to-json)", |s| {
            s.nodes().filter_map(|n| n.uuid()).count()
        }),
        ("Node::statements", |s| {
            s.nodes().map(|n| n.statements().len()).sum()
        }),
        ("Node::decoded", |s| {
            s.nodes().map(|n| n.decoded().len()).sum()
        }),
        ("Scene::relationships (to-json)", |s| {
            s.relationships().len()
        }),
        ("Scene::script_nodes (to-json)", |s| s.script_nodes().len()),
    ];
    for (what, q) in still {
        let s = load();
        q(&s);
        let Layer::Binary(m) = s.layer() else {
            panic!("not a .mb layer")
        };
        eprintln!(
            "{what}: {}",
            if m.has_ma() {
                "makes the .ma form"
            } else {
                "no .ma form made"
            }
        );
    }
}

/// Values of the mb -> ma text our `.ma` reader cannot decode: (file name, plug prefix,
/// why). Each must still occur (the test fails on one that no longer does).
const READ_BACK_EXCEPTIONS: &[(&str, &str, &str)] = &[];

/// mb -> ma -> our `.ma` reader: every value statement the converter writes, on every
/// corpus `.mb`, decodes (the `.ktv` of 32-bit animation curves once wrote a tick count
/// and a double as three doubles, which the reader rejected: "expected a number, found
/// ';'"). Errors other than the named exceptions fail the test.
#[test]
fn every_converted_value_reads_back() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::corpus_mb_files(&shared, &["mb", "mb-more", "mb-pairs", "malware"]);
    assert!(files.len() >= 30, "corpus .mb files: {}", files.len());
    let (mut values, mut problems) = (0usize, Vec::new());
    let mut used = std::collections::BTreeSet::new();
    for path in &files {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let Ok(scene) = Scene::parse(std::fs::read(path).unwrap()) else {
            continue;
        };
        for n in scene.nodes() {
            // The form: the converter's statements, decoded by the `.ma` reader.
            for (s, v) in n.decoded() {
                values += 1;
                let Err(e) = v else { continue };
                // The statement's plug: its first quoted argument.
                let text = String::from_utf8_lossy(s.text());
                let plug = text.split('"').nth(1).unwrap_or_default();
                let plug = plug.trim_start_matches('.').to_string();
                let what = format!("{name}: {}.{plug}: {}", n.name(), why(e));
                match READ_BACK_EXCEPTIONS
                    .iter()
                    .position(|(f, p, _)| *f == name && plug.starts_with(p))
                {
                    Some(i) => {
                        used.insert(i);
                        println!("    exception: {what} ({})", READ_BACK_EXCEPTIONS[i].2);
                    }
                    None => problems.push(what),
                }
            }
        }
    }
    println!(
        "mb -> ma -> .ma reader: {} files, {values} values, {} problems",
        files.len(),
        problems.len()
    );
    for p in &problems {
        println!("    PROBLEM {p}");
    }
    assert!(values > 50_000, "{values} values");
    assert!(
        problems.is_empty(),
        "{} values do not read back",
        problems.len()
    );
    for (i, e) in READ_BACK_EXCEPTIONS.iter().enumerate() {
        assert!(used.contains(&i), "exception {e:?} no longer occurs");
    }
}
