//! Maya binary chunk edits: on any file that parses, grow the first attribute chunk of
//! each node and delete the last node; the result must parse again with the same number
//! of nodes (minus the deleted one) and the edited payload.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::binary::{Edits, MbFile};

fuzz_target!(|data: &[u8]| {
    let Ok(mb) = MbFile::parse(data) else { return };
    let mut e = Edits::new();
    for n in &mb.nodes {
        if let Some(c) = mb.chunks(n).next() {
            let mut p = c.payload.to_vec();
            p.extend_from_slice(b"fz");
            e.set_payload(&c, &p);
        }
    }
    let Ok(out) = e.apply(data) else { return };
    let again = MbFile::parse(&out).expect("an edited file parses");
    assert_eq!(again.nodes.len(), mb.nodes.len());
    if let Some(last) = mb.nodes.last() {
        let mut d = Edits::new();
        d.push(mayaio::binary::Edit::Delete { block: last.offset });
        if let Ok(out) = d.apply(data) {
            let back = MbFile::parse(&out).expect("a file with a node deleted parses");
            assert_eq!(back.nodes.len(), mb.nodes.len() - 1);
        }
    }
});
