//! The ATOM reader on arbitrary bytes, strict and lenient: never a panic, hang or runaway
//! allocation; what reads writes back and reads again (strictly) to the same nodes and
//! entries; the `.anim` conversion accounts for every entry; curves evaluate to numbers.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::anim::atom;
use mayaio::anim::file::{ReadOptions, WriteOptions};

fuzz_target!(|data: &[u8]| {
    for options in [ReadOptions::default(), ReadOptions::lenient()] {
        let Ok((parsed, _)) = atom::read_bytes(data, &options) else {
            continue;
        };
        for c in parsed.curves() {
            let curve = &c.curve.curve;
            if let Some((a, b)) = curve.time_range() {
                for t in [a - 1.0, a, (a + b) / 2.0, b, b + 1e-9] {
                    if t.is_finite() {
                        assert!(!curve.evaluate(t).is_nan(), "NaN at {t}");
                    }
                }
            }
        }
        let (anim, conv) = parsed.to_anim_file();
        let (curves, statics, cached) = parsed.counts();
        assert!(anim.curves().count() + conv.skipped.len() >= curves + statics + cached);
        // Names and header text that cannot be written are refused; the rest round-trips.
        let Ok(bytes) = atom::to_bytes(&parsed, &WriteOptions::default()) else {
            continue;
        };
        let (again, _) = atom::read_bytes(&bytes, &ReadOptions::default()).unwrap_or_else(|e| {
            panic!(
                "written file does not read back: {e}\n{}",
                String::from_utf8_lossy(&bytes)
            )
        });
        assert_eq!(again.nodes.len(), parsed.nodes.len());
        assert_eq!(again.counts(), parsed.counts());
    }
});
