//! mb -> ma text against Maya's own: for every pair of `corpus/mb-pairs/` (the same scene
//! saved by Maya as `.mb` and as `.ma`), our conversion of the `.mb` statement by statement
//! against the twin `.ma`. Statements are paired by node and plug (a node is its
//! `createNode` line without the type, or its `select -ne` line; a statement is its command
//! and plug, `addAttr` by its long name), and each pair is identical or differs by named
//! classes (number spelling, flag order, line wrapping, `-type` present or absent, bool
//! spelling, other); a statement only one side has is counted by command.

mod common;

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use mayaio::ascii::schema::Schema;
use mayaio::ascii::Document;
use mayaio::binary::{MbFile, TypeIds};

/// Tokens of a statement: words and quoted strings (with their quotes, escapes kept).
fn tokens(text: &[u8]) -> Vec<String> {
    let s = String::from_utf8_lossy(text);
    let mut out = Vec::new();
    let mut chars = s.chars().peekable();
    while let Some(&c) = chars.peek() {
        if c.is_whitespace() || c == ';' {
            chars.next();
            continue;
        }
        let mut t = String::new();
        if c == '"' {
            t.push(c);
            chars.next();
            while let Some(c) = chars.next() {
                t.push(c);
                if c == '\\' {
                    if let Some(e) = chars.next() {
                        t.push(e);
                    }
                } else if c == '"' {
                    break;
                }
            }
        } else {
            while let Some(&c) = chars.peek() {
                if c.is_whitespace() || c == ';' {
                    break;
                }
                t.push(c);
                chars.next();
            }
        }
        out.push(t);
    }
    out
}

/// One statement: its text, its tokens, the key it is paired by, and its kind (command,
/// and for a setAttr the plug with its indices dropped: `setAttr .vclr[].vfcl[].frgb`).
struct Stmt {
    text: Vec<u8>,
    tokens: Vec<String>,
    kind: String,
    key: String,
}

fn kind_of(command: &str, t: &[String]) -> String {
    if command != "setAttr" {
        return command.to_string();
    }
    let plug = t
        .iter()
        .find(|x| x.starts_with('"'))
        .map_or("", String::as_str);
    let mut out = String::from("setAttr ");
    let mut depth = 0;
    for c in plug.trim_matches('"').chars() {
        match c {
            '[' => {
                depth += 1;
                out.push_str("[]");
            }
            ']' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

/// The statements of a `.ma` text with their pairing keys.
fn statements(text: &[u8]) -> Vec<Stmt> {
    let doc = Document::parse(text.to_vec()).unwrap();
    let mut node = String::new();
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut out = Vec::new();
    for s in doc.statements() {
        let text = s.text().to_vec();
        let t = tokens(&text);
        let command = t.first().cloned().unwrap_or_default();
        let first_quoted = || {
            t.iter()
                .find(|x| x.starts_with('"'))
                .cloned()
                .unwrap_or_default()
        };
        let key = match command.as_str() {
            "createNode" => {
                // The node's identity: its line without the type.
                let mut id: Vec<&str> = t.iter().map(String::as_str).collect();
                if id.len() > 1 {
                    id.remove(1);
                }
                node = id.join(" ");
                node.clone()
            }
            "select" => {
                node = t.join(" ");
                node.clone()
            }
            "setAttr" => format!("{node} setAttr {}", first_quoted()),
            "addAttr" => {
                let ln = t
                    .iter()
                    .position(|x| x == "-ln" || x == "-longName")
                    .and_then(|i| t.get(i + 1))
                    .cloned()
                    .unwrap_or_else(first_quoted);
                format!("{node} addAttr {ln}")
            }
            "requires" | "fileInfo" => {
                format!("{command} {}", t.get(1).cloned().unwrap_or_default())
            }
            "connectAttr" | "relationship" | "parent" | "disconnectAttr" => t.join(" "),
            _ => format!("{command} {}", first_quoted()),
        };
        let n = seen.entry(key.clone()).or_default();
        *n += 1;
        out.push(Stmt {
            text,
            kind: kind_of(&command, &t),
            tokens: t,
            key: format!("{key} #{n}"),
        });
    }
    out
}

fn number(t: &str) -> Option<f64> {
    if t.starts_with('"') {
        return None;
    }
    t.parse::<f64>().ok().filter(|x| x.is_finite())
}

fn bool_word(t: &str) -> Option<&'static str> {
    match t {
        "yes" | "on" | "true" => Some("1"),
        "no" | "off" | "false" => Some("0"),
        _ => None,
    }
}

/// The class names a differing pair is explained by.
const NUMBER_SPELLING: &str = "number spelling";
const BOOL_SPELLING: &str = "bool spelling";
const TYPE_FLAG: &str = "-type present/absent";
const FLAG_ORDER: &str = "flag order";
const WRAPPING: &str = "line wrapping";
const ESCAPING: &str = "string escaping";
const SIZE_FLAG: &str = "-s present/absent";
/// Different doubles equal to 12 significant digits (a joint orient in degrees from the
/// `.mb`'s radians: `-2.8420015754753964` where Maya printed `...973`).
const LAST_DIGITS: &str = "numbers equal to 12 digits";
const OTHER: &str = "other (values or flags differ)";

/// Tokens with the normalisations of `on` applied: numbers by value, bools as 1/0, no
/// `-type "x"`, sorted.
fn normalised(t: &[String], on: &[&str]) -> Vec<String> {
    let mut out = Vec::with_capacity(t.len());
    let mut i = 0;
    while i < t.len() {
        let x = &t[i];
        i += 1;
        if (on.contains(&TYPE_FLAG) && x == "-type") || (on.contains(&SIZE_FLAG) && x == "-s") {
            i += 1;
            continue;
        }
        if on.contains(&BOOL_SPELLING) {
            if let Some(b) = bool_word(x) {
                out.push(format!("{b}e0"));
                continue;
            }
        }
        if on.contains(&LAST_DIGITS) {
            if let Some(v) = number(x) {
                out.push(format!("{:.11e}", v + 0.0));
                continue;
            }
        }
        if on.contains(&NUMBER_SPELLING) || on.contains(&BOOL_SPELLING) {
            if let Some(v) = number(x) {
                // Equal doubles spelled differently (`...812` and `...813` are the same
                // double; `-0` and `0`) print the same here.
                out.push(format!("{:e}", v + 0.0));
                continue;
            }
        }
        if on.contains(&ESCAPING) && x.starts_with('"') {
            out.push(x.replace("\\\\", "\\"));
            continue;
        }
        out.push(x.clone());
    }
    if on.contains(&FLAG_ORDER) {
        out.sort();
    }
    out
}

/// Why two paired statements differ: `identical`, or the smallest set of classes whose
/// normalisations make their tokens equal.
fn classify(a: &Stmt, b: &Stmt) -> String {
    if a.text == b.text {
        return "identical".into();
    }
    if a.tokens == b.tokens {
        return WRAPPING.into();
    }
    let classes = [
        NUMBER_SPELLING,
        BOOL_SPELLING,
        TYPE_FLAG,
        SIZE_FLAG,
        FLAG_ORDER,
        ESCAPING,
        LAST_DIGITS,
    ];
    let mut best: Option<Vec<&str>> = None;
    for mask in 1u32..128 {
        let on: Vec<&str> = (0..7)
            .filter(|k| mask & (1 << k) != 0)
            .map(|k| classes[k])
            .collect();
        if best.as_ref().is_some_and(|b| b.len() <= on.len()) {
            continue;
        }
        if normalised(&a.tokens, &on) == normalised(&b.tokens, &on) {
            best = Some(on);
        }
    }
    match best {
        Some(on) => on.join(" + "),
        None => OTHER.into(),
    }
}

#[derive(Default)]
struct TwinFigures {
    ours: usize,
    theirs: usize,
    identical: usize,
    classes: BTreeMap<String, usize>,
    examples: BTreeMap<String, (String, String)>,
    /// Every differing pair (class, ours, twin's), for `MB_TWIN_TEXT_DUMP`.
    all: Vec<(String, String, String)>,
    only_ours: BTreeMap<String, usize>,
    only_theirs: BTreeMap<String, usize>,
}

fn compare(mb_path: &Path) -> TwinFigures {
    let data = std::fs::read(mb_path).unwrap();
    let mb = MbFile::parse(&data).unwrap();
    let twin_path = mb_path.with_extension("ma");
    let name = twin_path
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    let (ours, _) =
        mayaio::binary::to_ma(&mb, &name, Schema::builtin(), TypeIds::builtin()).unwrap();
    let theirs = std::fs::read(&twin_path).unwrap();
    let (a, b) = (statements(&ours), statements(&theirs));
    let mut f = TwinFigures {
        ours: a.len(),
        theirs: b.len(),
        ..TwinFigures::default()
    };
    let by_key: HashMap<&str, &Stmt> = b.iter().map(|s| (s.key.as_str(), s)).collect();
    let mut paired = std::collections::HashSet::new();
    for s in &a {
        let Some(t) = by_key.get(s.key.as_str()) else {
            *f.only_ours.entry(s.kind.clone()).or_default() += 1;
            continue;
        };
        paired.insert(t.key.as_str());
        let c = classify(s, t);
        if c == "identical" {
            f.identical += 1;
            continue;
        }
        let short = |x: &[u8]| {
            String::from_utf8_lossy(x)
                .chars()
                .take(200)
                .collect::<String>()
        };
        f.examples
            .entry(c.clone())
            .or_insert_with(|| (short(&s.text), short(&t.text)));
        f.all.push((c.clone(), short(&s.text), short(&t.text)));
        *f.classes.entry(c).or_default() += 1;
    }
    for t in &b {
        if !paired.contains(t.key.as_str()) {
            *f.only_theirs.entry(t.kind.clone()).or_default() += 1;
        }
    }
    f
}

/// Lower bounds of the identical share of the twin's statements (today's figure minus
/// about 2 points): a regression of the writer's statement style fails here. mbpair11f:
/// normal 94.70%, test 95.30%, rig_example_01 65.92% (its `.ma` is a re-save by Maya 2015
/// and a newer omtk), rig_example_02 55.08%, rig_ik 90.20%, rig_splineik 90.38%; on main
/// after stop 28: 97.0, 97.3, 71.1, 56.1, 95.4, 99.0. mbtwin12: normal 96.97%, test 97.32%,
/// rig_example_01 76.12%, rig_example_02 96.10% (the 7,472 `.vclr[i].vfcl[j].frgb` and
/// 46 `.tg[i].tot`/`.tor` compounds written as one plug, one space after a sized multi's
/// element, `-s N` on a sized range, unindexed numeric compounds unwrapped), rig_ik
/// 95.42%, rig_splineik 99.04%.
const IDENTICAL_AT_LEAST: &[(&str, f64)] = &[
    ("normal", 95.0),
    ("test", 95.5),
    ("rig_example_01", 74.0),
    ("rig_example_02", 94.0),
    ("rig_ik", 93.5),
    ("rig_splineik", 97.0),
];

/// The classes of difference known today; a statement may combine several (`number
/// spelling + -s present/absent`), each of which must be known. A new class fails.
/// - number spelling: the shortest round-trip digits where Maya prints `%.17g`
///   (`285.7731679148342` and `285.77316791483418` are the same double; `-0` for `0`);
/// - line wrapping: where a long statement breaks (Maya breaks `addAttr` lines after about
///   80 columns, and value lines with the space before the break);
/// - `-type present/absent`: polyFaces continuation chunks (`.fc[500:999]`) carry
///   `-type "polyFaces"` where Maya writes it on the first only;
/// - `-s present/absent`: `-s N` on element ranges (`.cp[0:6]`, `.g[0:21]`, `.wl[0].w[0:5]`,
///   `.dli`) that the `.mb`'s size chunks give and we do not write there;
/// - bool spelling: `.uoc 1` where the Maya 2014/2015 twins print `yes` (a bool then, an
///   enum in the schema);
/// - string escaping: fileInfo `osv` of normal.mb, `\\n` where Maya wrote `\n`;
/// - numbers equal to 12 digits: degrees from the `.mb`'s radians one or two units off in
///   the 16th digit (`.jo`, `.lr`);
/// - other: values that changed between the two saves (mb_scene's documented exceptions:
///   camera, IK-evaluated rotations, the UI configuration script, rig_example_01's re-save).
const KNOWN_CLASSES: &[&str] = &[
    NUMBER_SPELLING,
    WRAPPING,
    TYPE_FLAG,
    SIZE_FLAG,
    BOOL_SPELLING,
    ESCAPING,
    LAST_DIGITS,
    OTHER,
];

/// Our mb -> ma of each pair's `.mb` against Maya's own `.ma` of the same scene, statement
/// by statement: the identical share and every difference by class.
#[test]
fn mb_to_ma_statements_against_the_twins() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::mb_pairs(&shared);
    assert!(files.len() >= 5, "{} pairs", files.len());
    let mut failures = Vec::new();
    for p in &files {
        let f = compare(p);
        let stem = p.file_stem().unwrap().to_string_lossy().into_owned();
        let pct = 100.0 * f.identical as f64 / f.theirs.max(1) as f64;
        println!(
            "{stem}: {} of the twin's {} statements identical ({pct:.2}%); ours {}",
            f.identical, f.theirs, f.ours
        );
        for (c, n) in &f.classes {
            let (x, y) = &f.examples[c];
            println!("    {c}: {n}\n      ours: {x}\n      twin: {y}");
            if !c.split(" + ").all(|k| KNOWN_CLASSES.contains(&k)) {
                failures.push(format!("{stem}: unknown class {c}"));
            }
        }
        // To review: every differing pair of each file under this dir.
        if let Some(dir) = std::env::var_os("MB_TWIN_TEXT_DUMP") {
            let text: Vec<String> = f
                .all
                .iter()
                .map(|(c, x, y)| format!("== {c}\nours: {x:?}\ntwin: {y:?}"))
                .collect();
            std::fs::write(Path::new(&dir).join(&stem), text.join("\n")).unwrap();
        }
        for (side, only) in [("ours", &f.only_ours), ("the twin's", &f.only_theirs)] {
            let mut v: Vec<(&String, &usize)> = only.iter().collect();
            v.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
            let total: usize = only.values().sum();
            println!("    only {side}: {total}, most: {:?}", &v[..v.len().min(8)]);
        }
        match IDENTICAL_AT_LEAST.iter().find(|(s, _)| *s == stem) {
            Some((_, at_least)) if pct < *at_least => {
                failures.push(format!("{stem}: {pct:.2}% identical, below {at_least}%"))
            }
            Some(_) => {}
            None => failures.push(format!("{stem}: no lower bound")),
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
