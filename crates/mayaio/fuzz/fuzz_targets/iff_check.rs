//! The checker never panics, reports offsets inside the input, and agrees with the strict
//! reader about whether the file is valid.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::error::Severity;
use mayaio::iff;

fuzz_target!(|data: &[u8]| {
    let report = iff::check(data);
    for p in &report.problems {
        assert!(p.location.offset <= data.len() as u64, "offset outside input: {p}");
    }
    let strict_ok = iff::parse(data).is_ok();
    let has_errors = report.problems.iter().any(|p| p.severity == Severity::Error);
    assert_eq!(strict_ok, !has_errors, "check and parse disagree");
});
