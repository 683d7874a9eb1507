//! Hand-written files for each lexical surprise of real Maya ASCII files, and bad input:
//! every problem is a located error, never a panic, a hang or unbounded memory.

use mayaio::ascii::{self, ArgKind, Command, Document, StatementReader};

fn doc(text: &[u8]) -> Document {
    Document::parse(text.to_vec()).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_lexical_surprises_of_real_files() {
    let text = b"//Maya ASCII 2024 scene\n\
/* a block comment; with \"quotes\" */\n\
createNode transform -n \"a\"; // trailing comment;\n\
\tsetAttr \".t\" -type \"double3\" 1e+20 -1e+30 3.4028234663852886e+38 ;\n\
\tsetAttr \".s\" -type \"string\" \"tab\\there \\\"quoted\\\" back\\\\slash\";\n\
\tsetAttr \".b\" -type \"string\" (\n\t\t\"first \" \n\t\t+ \"second\");\n\
\tsetAttr \".v\" yes; setAttr \".w\" off; setAttr \".x\" true; setAttr \".y\" 0;\n\
\tsetAttr \".p\" -type \"pluginData\" { \"a\", { 1, 2 }; };\n\
connectAttr \"a.t\" \"b.t\" -na;\n";
    let d = doc(text);
    assert_eq!(d.to_bytes(), text);
    let s: Vec<_> = d.statements().collect();
    assert_eq!(s.len(), 10);
    let t = s[1].parse().unwrap();
    let nums: Vec<f64> = t.args[1..].iter().map(|a| a.to_f64().unwrap()).collect();
    assert_eq!(nums, vec![1e20, -1e30, 3.4028234663852886e38]);
    assert_eq!(
        &*s[2].parse().unwrap().args[1].bytes(),
        b"tab\there \"quoted\" back\\slash"
    );
    let b = s[3].parse().unwrap();
    assert_eq!(b.args[1].kind, ArgKind::Concat);
    assert_eq!(&*b.args[1].bytes(), b"first second");
    let bools: Vec<Option<bool>> = s[4..8]
        .iter()
        .map(|x| x.parse().unwrap().args[1].to_bool())
        .collect();
    assert_eq!(
        bools,
        vec![Some(true), Some(false), Some(true), Some(false)]
    );
    assert_eq!(s[8].parse().unwrap().args[1].kind, ArgKind::Braces);
    let c = s[9].parse().unwrap();
    assert_eq!(c.flags[0].position, 2);
    for x in &s[1..9] {
        assert_eq!(x.node_context().unwrap().id(), s[0].id());
    }
}

#[test]
fn statements_over_a_megabyte() {
    let mut text = b"//Maya ASCII 2024 scene\ncreateNode mesh -n \"m\";\n\tsetAttr -s 300000 \".vt[0:299999]\" ".to_vec();
    for i in 0..300_000 {
        text.extend_from_slice(format!(" {}.5 -1 0", i).as_bytes());
        if i % 6 == 5 {
            text.extend_from_slice(b"\n\t\t");
        }
    }
    text.extend_from_slice(b";\n");
    assert!(text.len() > 3 << 20);
    let d = doc(&text);
    assert_eq!(d.to_bytes(), text);
    let p = d.get(1).unwrap().parse().unwrap();
    assert_eq!(p.args.len(), 900_001);
    assert_eq!(p.args[900_000 - 2].to_f64(), Some(299_999.5));
}

#[test]
fn code_pages_decode_and_raw_bytes_stay() {
    // "テスト" in Shift-JIS, in a file that says codeset 932.
    let sjis = b"\x83\x65\x83\x58\x83\x67";
    let mut text = b"//Maya ASCII 2016 scene\n//Codeset: 932\ncreateNode transform -n \"a\";\n\tsetAttr \".notes\" -type \"string\" \"".to_vec();
    text.extend_from_slice(sjis);
    text.extend_from_slice(b"\";\n");
    let d = doc(&text);
    assert_eq!(d.to_bytes(), text);
    let p = d.get(1).unwrap().parse().unwrap();
    assert_eq!(&*p.args[1].bytes(), sjis);
    assert_eq!(p.args[1].decode(d.encoding()), "テスト");
    // Cyrillic in 1251.
    let text =
        b"//Maya ASCII 2016 scene\n//Codeset: 1251\nfileInfo \"a\" \"\xcf\xf0\xe8\xe2\xe5\xf2\";\n";
    let d = doc(text);
    let p = d.get(0).unwrap().parse().unwrap();
    assert_eq!(p.args[1].decode(d.encoding()), "Привет");
    assert_eq!(d.to_bytes(), text);
}

#[test]
fn files_without_footer_units_or_final_newline_and_long_flag_names() {
    let text = b"//Maya ASCII 2024 scene\r\nrequires maya \"2024\";\r\ncreateNode transform -name \"a\" -parent \"|w\" -shared;\r\n\tsetAttr -keyable off -lock on \".v\" no;\r\n\taddAttr -cachedInternally true -shortName \"x\" -longName \"xx\" -attributeType \"double\";\r\nconnectAttr -nextAvailable \"a.x\" \"b.y\";";
    let d = doc(text);
    assert_eq!(d.to_bytes(), text);
    assert_eq!(d.newline(), ascii::Newline::CrLf);
    let c = d.get(1).unwrap().parse().unwrap();
    assert_eq!(&*c.flag_value("n").unwrap().bytes(), b"a");
    assert_eq!(&*c.flag_value("p").unwrap().bytes(), b"|w");
    assert!(c.has_flag("s"));
    let s = d.get(2).unwrap().parse().unwrap();
    assert_eq!(s.flag_value("k").unwrap().to_bool(), Some(false));
    assert_eq!(s.args.len(), 2);
    let a = d.get(3).unwrap().parse().unwrap();
    assert_eq!(a.unknown_flags().count(), 0);
    assert_eq!(&*a.flag_value("at").unwrap().bytes(), b"double");
    assert!(d.get(4).unwrap().parse().unwrap().has_flag("na"));
    assert_eq!(d.trailing_trivia(), b"");
}

#[test]
fn gzip_files_read_and_write() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("scene.ma.gz");
    let text = b"//Maya ASCII 2024 scene\ncreateNode transform -n \"a\";\n// End of scene.ma\n";
    mayaio::io::write(path.to_str().unwrap(), text).unwrap();
    let mut d = ascii::read(path.to_str().unwrap()).unwrap();
    assert_eq!(d.to_bytes(), text);
    d.push("setAttr \"a.v\" no;").unwrap();
    d.write(path.to_str().unwrap()).unwrap();
    let again = ascii::read(path.to_str().unwrap()).unwrap();
    assert_eq!(again.len(), 2);
    let mut streamed = Vec::new();
    let mut r = StatementReader::open(path.to_str().unwrap()).unwrap();
    while let Some(s) = r.next_statement().unwrap() {
        streamed.push(s.command);
    }
    assert_eq!(streamed, vec![Command::CreateNode, Command::SetAttr]);
}

fn located_error(text: &[u8]) -> (u32, u32, String) {
    let e = Document::parse(text.to_vec()).unwrap_err();
    let loc = e.location().unwrap().clone();
    (loc.line.unwrap(), loc.column.unwrap(), e.to_string())
}

#[test]
fn bad_input_gives_located_errors() {
    let (l, c, m) = located_error(b"//Maya\nsetAttr \".a\" 1;\n  setAttr \".b\" \"never closed;\n");
    assert_eq!((l, c), (3, 16), "{m}");
    assert!(m.contains("'\"'"), "{m}");
    let (l, c, _) = located_error(b"//Maya\nsetAttr \".a\" 1;\n/* open\n");
    assert_eq!((l, c), (3, 1));
    let (l, c, m) = located_error(b"//Maya\nsetAttr \".a\" 1;\nsetAttr \".b\" 2");
    assert_eq!((l, c), (3, 1));
    assert!(m.contains("';'"), "{m}");
    let (l, _, _) = located_error(b"//Maya\nsetAttr \".p\" -type \"x\" {\n{ 1 };\n");
    assert_eq!(l, 2);
    // NUL bytes: the scan keeps the bytes, the parse of that statement fails, located.
    let d = doc(b"//Maya\nsetAttr \".a\" \x00 1;\n");
    let e = d.get(0).unwrap().parse().unwrap_err();
    let loc = e.location().unwrap();
    assert_eq!((loc.line, loc.column, loc.offset), (Some(2), Some(14), 20));
    // Lenient reading keeps every byte.
    let broken = b"//Maya\nsetAttr \".a\" 1;\nsetAttr \".b\" \"x\n".to_vec();
    let d = Document::parse_lenient(broken.clone()).unwrap();
    assert_eq!(d.to_bytes(), broken);
    let report = ascii::check(&d);
    assert_eq!(report.problems[0].code, "unexpected-end");
    assert_eq!(report.problems[0].location.line, Some(3));
}

#[test]
fn huge_tokens_and_deep_nesting_are_bounded() {
    // A 100 MB single string token.
    let mut text = b"//Maya\nsetAttr \".x\" -type \"string\" \"".to_vec();
    text.resize(text.len() + (100 << 20), b'a');
    text.extend_from_slice(b"\";\n");
    let d = doc(&text);
    assert_eq!(d.len(), 1);
    assert_eq!(
        d.get(0).unwrap().parse().unwrap().args[1].raw.len(),
        (100 << 20) + 2
    );
    // The same token unterminated: located at its opening quote.
    text.truncate(text.len() - 3);
    let (l, c, _) = located_error(&text);
    assert_eq!((l, c), (2, 29));
    drop(text);
    // A 100 MB bareword without ';'.
    let mut text = b"//Maya\nsetAttr ".to_vec();
    text.resize(text.len() + (100 << 20), b'b');
    assert!(Document::parse(text).is_err());
    // Deeply nested braces and parentheses: no recursion.
    let depth = 200_000;
    let mut text = b"//Maya\nsetAttr \".p\" -type \"t\" ".to_vec();
    text.extend_from_slice(&vec![b'{'; depth]);
    text.extend_from_slice(&vec![b'}'; depth]);
    text.extend_from_slice(b";\nfoo ");
    text.extend_from_slice(&vec![b'('; depth]);
    text.extend_from_slice(&vec![b')'; depth]);
    text.extend_from_slice(b";\n");
    let d = doc(&text);
    assert_eq!(d.len(), 2);
    assert_eq!(
        d.get(0).unwrap().parse().unwrap().args[1].kind,
        ArgKind::Braces
    );
    assert_eq!(
        d.get(1).unwrap().parse().unwrap().args[0].kind,
        ArgKind::Group
    );
    assert_eq!(d.to_bytes(), text);
}
