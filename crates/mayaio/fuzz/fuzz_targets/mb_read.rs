//! Maya binary reader: parse any bytes as an .mb and decode every attribute chunk; a
//! located error or a value, never a panic, hang or unbounded allocation.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::ascii::schema::Schema;
use mayaio::binary::value::{decode, ValueContext};
use mayaio::binary::{MbFile, TypeIds};

fuzz_target!(|data: &[u8]| {
    let Ok(mb) = MbFile::parse(data) else { return };
    let units = mayaio::units::Units::default();
    for n in &mb.nodes {
        let ctx = ValueContext {
            schema: Schema::builtin(),
            node_type: mb.type_name(n, TypeIds::builtin()),
            units: &units,
            encoding: encoding_rs::UTF_8,
            ticks: mb.ticks_per_second(),
        };
        for c in mb.chunks(n) {
            let _ = decode(&c, &ctx);
        }
    }
    let _ = mb.header.requires();
    let _ = mb.header.file_info();
});
