//! Round trip through edits: parse -> edit (replace each statement by its own text, set the
//! arguments of one, insert, delete) -> write -> parse gives the expected statements.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::ascii::{Document, ReadOptions, Value};

fuzz_target!(|data: &[u8]| {
    let Ok(doc) = Document::parse(data.to_vec()) else {
        return;
    };
    // The parallel scan agrees with the sequential one.
    let par = Document::parse_with(data.to_vec(), &ReadOptions { lenient: false, threads: 3 })
        .expect("parallel read of a readable input");
    assert_eq!(par.ids(), doc.ids());
    for (a, b) in par.statements().zip(doc.statements()) {
        assert_eq!((a.span(), a.line()), (b.span(), b.line()));
    }

    let mut edited = Document::parse(data.to_vec()).expect("read twice");
    let ids = edited.ids();
    for &id in &ids {
        let s = edited.get(id).expect("live");
        let (text, parses) = (s.text().to_vec(), s.parse().is_ok());
        // New text must parse; a statement that parses is accepted as its own replacement.
        match edited.replace(id, &text) {
            Ok(()) => assert!(parses, "replace accepted text that does not parse"),
            Err(e) => assert!(!parses, "own text refused: {e}"),
        }
    }
    assert_eq!(edited.to_bytes(), data, "self-replacement changed bytes");

    let Some(&first) = ids.first() else { return };
    let parsed_ok = edited.get(first).expect("live").parse().is_ok();
    if parsed_ok {
        edited
            .set_args(first, &[Value::from("x.y"), Value::Float(1.5), Value::Bool(true)])
            .expect("set_args on a parsed statement");
    }
    let new = edited.insert_after(first, "setAttr \".z\" -type \"string\" \"a\\\"b\";").expect("insert");
    edited.insert_before(first, "requires maya \"2024\";").expect("insert");
    if let Some(&last) = ids.last() {
        if last != first {
            edited.delete(last).expect("delete");
        }
    }
    let out = edited.to_bytes();
    let again = Document::parse(out).expect("edited output re-reads");
    let want: Vec<Vec<u8>> = edited.statements().map(|s| s.text().to_vec()).collect();
    let got: Vec<Vec<u8>> = again.statements().map(|s| s.text().to_vec()).collect();
    assert_eq!(got, want, "edited statements differ after re-reading");
    assert!(edited.get(new).is_some());
});
