//! Scanner, lexer, parser, validator and stream on any bytes: located errors or success,
//! never a panic; the lenient reader always writes back exactly the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::ascii::{self, Document, StatementReader};

fuzz_target!(|data: &[u8]| {
    match Document::parse(data.to_vec()) {
        Ok(doc) => {
            for s in doc.statements() {
                match s.parse() {
                    Ok(p) => {
                        for a in p.args.iter().chain(p.flag_args.iter()) {
                            let _ = a.bytes();
                            let _ = a.decode(doc.encoding());
                            let _ = a.to_f64();
                            let _ = a.to_bool();
                        }
                    }
                    Err(e) => assert!(e.location().is_some(), "unlocated error: {e}"),
                }
                let _ = s.node_name();
                let _ = s.column();
            }
            let _ = ascii::check(&doc);
        }
        Err(e) => assert!(e.location().is_some(), "unlocated error: {e}"),
    }
    let lenient = Document::parse_lenient(data.to_vec()).expect("lenient reads accept any bytes");
    assert_eq!(lenient.to_bytes(), data, "lenient round trip differs");
    let _ = ascii::check(&lenient);
    // The stream gives the same statements, and rebuilds the input when it succeeds.
    let mut reader = StatementReader::new(data);
    let mut rebuilt = Vec::new();
    let mut ids = lenient.statements();
    loop {
        match reader.next_statement() {
            Ok(Some(s)) => {
                let d = ids.next().expect("the stream found more statements");
                assert_eq!(s.text, d.text());
                rebuilt.extend_from_slice(s.leading);
                rebuilt.extend_from_slice(s.text);
            }
            Ok(None) => {
                rebuilt.extend_from_slice(reader.trailing());
                assert_eq!(rebuilt, data, "stream round trip differs");
                break;
            }
            Err(e) => {
                assert!(e.location().is_some(), "unlocated error: {e}");
                break;
            }
        }
    }
});
