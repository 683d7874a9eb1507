//! Strings in double-byte code pages (issue 15): the second byte of a character can be
//! 0x5C (`\`) in 932, 936 and 950, and must not be read as an escape.
//!
//! - Hand-made files with such characters, in each code page Maya writes (932, 936, 949,
//!   950): they scan into the right statements, decode to the right text, and write back
//!   byte for byte; a new statement written for such a file spells them as Maya does.
//! - The corpus as the oracle: every string Maya wrote in every corpus scene re-spells to
//!   exactly its bytes (escapes read per character, written per character); and each
//!   corpus scene, given strings full of 0x5C trail bytes in each code page, reads them
//!   back as written.

mod common;

use mayaio::ascii::{self, text, CodePage, Document, Stmt};

const PAGES: [(&str, &[u8]); 4] = [
    ("932", b"932"),
    ("936", b"936"),
    ("949", b"949"),
    ("950", b"950"),
];

/// Text full of characters whose trail byte is 0x5C in that code page, next to real
/// escapes (949 has none: its text is Hangul, the escapes the same).
fn tricky(codeset: &str) -> &'static str {
    match codeset {
        "932" => "A表B ソ\"能\\十\n申 ﾊﾝｶｸ 表",
        "936" => "A乗B 俓\"僜\\刓\n匼 中文 乗",
        "949" => "A한B 글\"자\\요\n 한",
        _ => "A許B 功\"吒\\吭\n沔 中文 許",
    }
}

fn encoding(codeset: &str) -> &'static ascii::Encoding {
    ascii::encoding_for_codeset(codeset).unwrap()
}

fn scene(codeset: &str, body: &[u8]) -> Vec<u8> {
    let mut s = format!(
        "//Maya ASCII 2024 scene\n//Name: cp.ma\n//Codeset: {codeset}\nrequires maya \"2024\";\n"
    )
    .into_bytes();
    s.extend_from_slice(body);
    s
}

#[test]
fn hand_made_files_with_0x5c_trail_bytes_in_each_code_page() {
    for (codeset, _) in PAGES {
        let enc = encoding(codeset);
        let want = tricky(codeset);
        let (bytes, _, bad) = enc.encode(want);
        assert!(!bad, "{codeset}");
        let cp = CodePage::of_encoding(enc);
        let quoted = text::quote_in(&bytes, cp);
        let mut body =
            b"createNode transform -n \"a\";\n\tsetAttr \".nts\" -type \"string\" ".to_vec();
        body.extend_from_slice(&quoted);
        body.extend_from_slice(b";\nfileInfo \"note\" ");
        body.extend_from_slice(&text::quote_in(&enc.encode("表").0, cp));
        body.extend_from_slice(b";\ncreateNode transform -n \"b\";\n");
        let file = scene(codeset, &body);
        let doc = Document::parse(file.clone()).unwrap();
        assert_eq!(doc.code_page(), cp);
        let words: Vec<String> = doc
            .statements()
            .map(|s| String::from_utf8_lossy(s.word()).into_owned())
            .collect();
        assert_eq!(
            words,
            [
                "requires",
                "createNode",
                "setAttr",
                "fileInfo",
                "createNode"
            ],
            "{codeset}"
        );
        let set = doc.statements().nth(2).unwrap().parse().unwrap();
        assert_eq!(set.args[1].decode(enc), want, "{codeset}");
        assert_eq!(doc.to_bytes(), file, "{codeset}: byte-identical");
        // A statement written for this file spells the characters as Maya does.
        let mut doc = doc;
        let stmt = Stmt::new("fileInfo")
            .arg("more")
            .arg(ascii::Value::Str(bytes.to_vec()));
        let id = doc.push(stmt.to_bytes(&doc.style())).unwrap();
        let again = Document::parse(doc.to_bytes()).unwrap();
        let last = again.statements().last().unwrap();
        assert_eq!(last.parse().unwrap().args[1].decode(enc), want, "{codeset}");
        assert!(doc.get(id).is_some());
    }
}

#[test]
fn every_corpus_string_respells_to_its_bytes() {
    let Some(shared) = common::shared() else {
        return;
    };
    let corpus = shared.join("corpus");
    let mut files = Vec::new();
    for dir in ["ma", "ma-anim", "mb-pairs", "malware"] {
        files.extend(common::files_with_suffix(&corpus.join(dir), &[".ma"]));
    }
    let (mut strings, mut non_ascii, mut double_byte_files) = (0usize, 0usize, 0usize);
    for path in &files {
        let doc = ascii::read(path.to_str().unwrap()).unwrap();
        let cp = doc.code_page();
        double_byte_files += usize::from(cp.is_double_byte());
        for s in doc.statements() {
            let Ok(p) = s.parse() else { continue };
            for a in p.args.iter().chain(p.flag_args.iter()) {
                if a.kind != ascii::ArgKind::String {
                    continue;
                }
                let value = a.bytes();
                assert_eq!(
                    text::quote_in(&value, cp),
                    a.raw,
                    "{}:{:?}",
                    path.display(),
                    s.line()
                );
                strings += 1;
                non_ascii += usize::from(!a.raw.is_ascii());
            }
        }
    }
    eprintln!(
        "{strings} strings ({non_ascii} not ASCII) in {} scenes ({double_byte_files} in a double-byte code page) re-spell exactly",
        files.len()
    );
    assert!(files.len() >= 150 && strings >= 50_000 && double_byte_files >= 1);
}

#[test]
fn corpus_scenes_read_back_0x5c_trail_bytes_in_every_code_page() {
    let Some(shared) = common::shared() else {
        return;
    };
    // ASCII-only scenes can take any code page's header; the corpus's 936 scenes keep theirs.
    let mut scenes: Vec<(Vec<u8>, Option<String>)> = Vec::new();
    for path in common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]) {
        let bytes = std::fs::read(&path).unwrap();
        if bytes.is_ascii() && bytes.len() < 200_000 && scenes.len() < 12 {
            scenes.push((bytes, None));
        }
    }
    for path in common::files_with_suffix(&shared.join("corpus/mb-pairs"), &[".ma"]) {
        let bytes = std::fs::read(&path).unwrap();
        if bytes.windows(13).any(|w| w == b"//Codeset: 93") {
            scenes.push((bytes, Some("936".into())));
        }
    }
    let mut checked = 0;
    for (original, own) in &scenes {
        let pages: Vec<&str> = match own {
            Some(c) => vec![c.as_str()],
            None => PAGES.iter().map(|(c, _)| *c).collect(),
        };
        for codeset in pages {
            let enc = encoding(codeset);
            let cp = CodePage::of_encoding(enc);
            let text_in = tricky(codeset);
            let mut file = relabel(original, codeset);
            let before = Document::parse(file.clone()).unwrap().len();
            let (bytes, _, _) = enc.encode(text_in);
            // Appended where Maya puts fileInfo: anywhere works for the scanner.
            file.extend_from_slice(b"fileInfo \"mayaio\" ");
            file.extend_from_slice(&text::quote_in(&bytes, cp));
            file.extend_from_slice(b";\n");
            let doc = Document::parse(file.clone()).unwrap();
            assert_eq!(doc.len(), before + 1, "{codeset}");
            let last = doc.statements().last().unwrap().parse().unwrap();
            assert_eq!(last.args[1].decode(enc), text_in, "{codeset}");
            assert_eq!(doc.to_bytes(), file);
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked}");
}

/// The scene with its `//Codeset:` line saying `codeset` (added after the first line when
/// it has none).
fn relabel(bytes: &[u8], codeset: &str) -> Vec<u8> {
    let text = String::from_utf8_lossy(bytes);
    let mut out = Vec::new();
    let mut done = false;
    for (i, line) in bytes.split_inclusive(|&b| b == b'\n').enumerate() {
        if line.starts_with(b"//Codeset:") {
            out.extend_from_slice(format!("//Codeset: {codeset}\n").as_bytes());
            done = true;
        } else {
            out.extend_from_slice(line);
        }
        if i == 0 && !text.contains("//Codeset:") && !done {
            out.extend_from_slice(format!("//Codeset: {codeset}\n").as_bytes());
            done = true;
        }
    }
    out
}

/// The two ways a 0x5C trail byte can stand in a file: as it is (Maya's spelling: escapes
/// are made per character, before the text is converted to the code page) and doubled
/// (what a writer that escapes byte by byte makes of it: `表` as `95 5C 5C`). Both files
/// read and write back byte for byte, whatever is edited around them; Maya's spelling
/// decodes to the text, and so does the doubled one where the doubled byte is followed by
/// a plain character (`\B` reads as `B`). The doubled spelling before the closing quote is
/// ambiguous (`95 5C 5C 22` is `表"` per byte, `表\"` per character): strictly it does not
/// end the string, leniently the bytes are kept as they are. See docs/code-pages.md.
#[test]
fn both_spellings_of_a_0x5c_trail_byte_round_trip_byte_for_byte() {
    for (codeset, table) in [("932", "表"), ("936", "乗"), ("950", "許")] {
        let enc = encoding(codeset);
        let (t, _, bad) = enc.encode(table);
        assert!(!bad && t.len() == 2 && t[1] == 0x5c, "{codeset}");
        let lead = t[0];
        let line = |spelled: &[u8]| {
            let mut b = b"\tsetAttr \".nts\" -type \"string\" \"A".to_vec();
            b.extend_from_slice(spelled);
            b.extend_from_slice(b"B\";\n");
            b
        };
        let maya = [lead, 0x5c];
        let doubled = [lead, 0x5c, 0x5c];
        for (spelling, spelled) in [("as is", &maya[..]), ("doubled", &doubled[..])] {
            let mut body = b"createNode transform -n \"a\";\n".to_vec();
            body.extend_from_slice(&line(spelled));
            body.extend_from_slice(b"createNode transform -n \"b\";\n\tsetAttr \".tx\" 1;\n");
            let file = scene(codeset, &body);
            for lenient in [false, true] {
                let doc = if lenient {
                    Document::parse_lenient(file.clone()).unwrap()
                } else {
                    Document::parse(file.clone()).unwrap()
                };
                assert_eq!(
                    doc.to_bytes(),
                    file,
                    "{codeset} {spelling} lenient={lenient}"
                );
                let set = doc.statements().nth(2).unwrap().parse().unwrap();
                assert_eq!(
                    set.args[1].decode(enc),
                    format!("A{table}B"),
                    "{codeset} {spelling}"
                );
            }
            // An edit elsewhere keeps the string's bytes exactly.
            let mut doc = Document::parse(file.clone()).unwrap();
            let last = doc.statements().last().unwrap().id();
            doc.replace(last, b"setAttr \".tx\" 2;").unwrap();
            let out = doc.to_bytes();
            assert!(
                out.windows(line(spelled).len()).any(|w| w == line(spelled)),
                "{codeset} {spelling}: string bytes changed"
            );
            assert_eq!(out.len(), file.len(), "{codeset} {spelling}");
        }
        // Doubled before the closing quote: strictly the string does not end there (per
        // character it is an escaped quote); leniently every byte is kept.
        let mut body =
            b"createNode transform -n \"a\";\n\tsetAttr \".nts\" -type \"string\" \"A".to_vec();
        body.extend_from_slice(&doubled);
        body.extend_from_slice(b"\";\ncreateNode transform -n \"b\";\n");
        let file = scene(codeset, &body);
        let lenient = Document::parse_lenient(file.clone()).unwrap();
        assert_eq!(lenient.to_bytes(), file, "{codeset} doubled at the end");
    }
}

/// The scene layer reads the same strings per character too (issue 15): the setAttr value
/// decoder and the loader's light statement reader were per byte, so in a cp932 scene
/// `"A表B"` read back as `A稗` and a node named `表` (its `-n "\x95\x5c"` swallowing the
/// quote) vanished from the scene. Every code page, through `Scene::get` and `Node::read`.
#[test]
fn scene_values_and_node_names_with_0x5c_trail_bytes_read_per_character() {
    use mayaio::scene::{Scene, ValueUnits};
    use mayaio::value::Value;
    for (codeset, _) in PAGES {
        let enc = encoding(codeset);
        let cp = CodePage::of_encoding(enc);
        let want = tricky(codeset);
        let name = match codeset {
            "932" => "表",
            "936" => "乗",
            "949" => "한",
            _ => "許",
        };
        let q = |s: &str| text::quote_in(&enc.encode(s).0, cp);
        let mut body = b"createNode transform -n ".to_vec();
        body.extend_from_slice(&q(name));
        body.extend_from_slice(
            b";\n\taddAttr -ci true -sn \"note\" -ln \"note\" -dt \"string\";\n",
        );
        body.extend_from_slice(b"\tsetAttr \".note\" -type \"string\" ");
        body.extend_from_slice(&q(want));
        body.extend_from_slice(b";\n\tsetAttr \".tx\" 3;\ncreateNode transform -n \"child\" -p ");
        body.extend_from_slice(&q(name));
        body.extend_from_slice(b";\nconnectAttr ");
        body.extend_from_slice(&q(&format!("{name}.tx")));
        body.extend_from_slice(b" \"child.ty\";\n");
        let file = scene(codeset, &body);
        // `check` parses each statement in the file's code page too (it reported a false
        // syntax error at `-n "表"`).
        let report = ascii::check(&Document::parse(file.clone()).unwrap());
        assert!(report.is_valid(), "{codeset}: {:?}", report.problems);
        let scene = Scene::parse(file).unwrap();
        let node = scene.get(name).unwrap_or_else(|e| panic!("{codeset}: {e}"));
        let note = node.read("note", ValueUnits::File).unwrap().value;
        match note {
            Some(Value::String(t)) => assert_eq!(t.text(), want, "{codeset}"),
            other => panic!("{codeset}: {other:?}"),
        }
        assert!(matches!(
            node.read("tx", ValueUnits::File).unwrap().value,
            Some(Value::Float { value, .. }) if value == 3.0
        ));
        let child = scene.get("child").unwrap();
        assert_eq!(
            child.parent().map(|p| p.name().to_string()).as_deref(),
            Some(name),
            "{codeset}"
        );
        assert_eq!(scene.connection_count(), 1, "{codeset}");
    }
}

/// The two statement reads outside the scene loader that parsed per byte (issue 15 review):
/// `stats`' node-type count and the re-parenting of a descendant when a node is deleted. A
/// name ending in a 0x5C trail byte before the type or the `-p` flag hid both.
#[test]
fn stats_and_delete_read_names_with_0x5c_trail_bytes_per_character() {
    use mayaio::scene::Scene;
    for (codeset, _) in PAGES {
        if codeset == "949" {
            continue; // no 0x5C trail bytes in 949
        }
        let enc = encoding(codeset);
        let cp = CodePage::of_encoding(enc);
        let name = match codeset {
            "932" => "表",
            "936" => "乗",
            _ => "許",
        };
        let q = |s: &str| text::quote_in(&enc.encode(s).0, cp);
        // stats: the statement must parse whole for its type to count.
        let mut body = b"createNode joint -n ".to_vec();
        body.extend_from_slice(&q(name));
        body.extend_from_slice(b";\n");
        let file = scene(codeset, &body);
        let mut reader = ascii::StatementReader::new(&file[..]);
        let stats = mayaio::report::ascii::Stats::read(&mut reader, "cp.ma").unwrap();
        assert_eq!(
            stats.node_types.get("joint"),
            Some(&1),
            "{codeset}: {stats:?}"
        );
        // delete: `d` is instanced under V and S (created later); deleting V moves d's
        // block after S, and d's child, whose `-p` names the path through V, is named
        // afresh.
        let mut body = b"createNode transform -n \"V\";\ncreateNode transform -n \"d\" -p \"V\";\ncreateNode transform -n ".to_vec();
        body.extend_from_slice(&q(name));
        body.extend_from_slice(b" -p \"|V|d\";\ncreateNode transform -n \"S\";\nparent -s -nc -r -add \"|V|d\" \"S\";\n");
        let file = scene(codeset, &body);
        let mut s = Scene::parse(file).unwrap();
        s.delete_node("V")
            .unwrap_or_else(|e| panic!("{codeset}: {e}"));
        let out = s.to_bytes();
        let again = Scene::parse(out.clone()).unwrap_or_else(|e| panic!("{codeset}: {e}"));
        let child = again.get(name).unwrap_or_else(|e| panic!("{codeset}: {e}"));
        assert_eq!(
            child.parent().map(|p| p.name().to_string()).as_deref(),
            Some("d"),
            "{codeset}: {}",
            String::from_utf8_lossy(&out)
        );
        assert!(
            !out.windows(4).any(|w| w == b"|V|d"),
            "{codeset}: a path through the deleted node is left: {}",
            String::from_utf8_lossy(&out)
        );
    }
}
