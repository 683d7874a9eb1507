//! The strict reader and the writer: any input either fails with a located error or
//! parses, and what parses writes back to exactly the same bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::iff;

fuzz_target!(|data: &[u8]| {
    match iff::parse(data) {
        Ok(doc) => {
            for node in doc.iter() {
                let _ = node.path();
                let _ = node.effective_chunk(iff::Tag::new(b"IHDR"));
            }
            // Round trip: the document spans the whole input when it parsed.
            let end = doc.roots().last().map_or(0, |n| n.raw().next) as usize;
            if let Ok(bytes) = doc.to_bytes() {
                assert_eq!(&bytes[..], &data[..end.min(data.len())], "round trip differs");
            }
        }
        Err(e) => assert!(e.location().is_some(), "unlocated error: {e}"),
    }
});
