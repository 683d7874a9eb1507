//! The .mov reader on arbitrary bytes: never a panic; what reads writes back and reads
//! again to the same numbers, exactly.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::anim::mov::{self, MovWriteOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(parsed) = mov::read_bytes(data) else {
        return;
    };
    let bytes = mov::to_bytes(&parsed, &MovWriteOptions::default());
    let again = mov::read_bytes(&bytes).expect("written .mov reads back");
    assert_eq!(again, parsed);
    let _ = mov::to_bytes(&parsed, &MovWriteOptions { precision: Some(3) });
});
