//! Maya binary reader: parse any bytes as an .mb and decode every attribute chunk (and
//! every `MESH` chunk into its statements); a located error or a value, never a panic,
//! hang or unbounded allocation.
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
            if &c.tag.0 == b"MESH" {
                // Several plugs from one chunk: the converter's own hook.
                let style = mayaio::ascii::format::Style::default();
                let _ = mayaio::binary::mesh::to_stmts(&c, mb.units().linear, &style);
            }
        }
    }
    let _ = mb.header.requires();
    let _ = mb.header.file_info();
});
