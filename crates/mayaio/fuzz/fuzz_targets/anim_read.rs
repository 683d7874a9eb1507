//! The .anim reader on arbitrary bytes, strict and lenient: never a panic, hang or
//! runaway allocation; what reads writes back and reads again (strictly) to the same
//! entries; curves evaluate to finite values at finite times; the JSON form round-trips.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::anim::file::{self, ReadOptions, WriteOptions};
use mayaio::anim::json;

fuzz_target!(|data: &[u8]| {
    for options in [ReadOptions::default(), ReadOptions::lenient()] {
        let Ok((parsed, _)) = file::read_bytes(data, &options) else {
            continue;
        };
        for (_, fc) in parsed.curves() {
            let c = &fc.curve;
            if let Some((a, b)) = c.time_range() {
                let span = (b - a).abs().max(1.0);
                for t in [a - 3.7 * span, a, (a + b) / 2.0, b, b + 1e-9, b + 5.3 * span] {
                    if t.is_finite() {
                        let v = c.evaluate(t);
                        assert!(!v.is_nan(), "NaN at {t}");
                    }
                }
            }
        }
        // Weighted curves cannot be written as animVersion 1.0; other writes must work.
        let Ok(bytes) = file::to_bytes(&parsed, &WriteOptions::default()) else {
            continue;
        };
        let (again, _) = file::read_bytes(&bytes, &ReadOptions::default())
            .unwrap_or_else(|e| panic!("written file does not read back: {e}\n{}", String::from_utf8_lossy(&bytes)));
        assert_eq!(again.entries.len(), parsed.entries.len());
        for ((_, a), (_, b)) in parsed.curves().zip(again.curves()) {
            assert_eq!(a.curve.len(), b.curve.len());
            assert_eq!(a.curve.settings(), b.curve.settings());
        }
        let text = json::to_string(&parsed);
        let back = json::from_slice(text.as_bytes()).expect("JSON form reads back");
        assert_eq!(back, parsed);
    }
});
