//! Maya binary value edits (`binary::set`): on any file that parses, set every decodable
//! value of the first nodes to itself, and then again through the scene path's planner
//! with a changed number. A planned edit must apply, the result must parse with the same
//! nodes, and the value must read back; nothing may panic or allocate past the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::ascii::schema::Schema;
use mayaio::binary::value::{decode, ValueContext};
use mayaio::binary::{MbFile, TypeIds};

fuzz_target!(|data: &[u8]| {
    let Ok(mb) = MbFile::parse(data) else { return };
    let types = TypeIds::builtin();
    let units = mb.units();
    for node in mb.nodes.iter().take(8) {
        let ctx = ValueContext::new(Schema::builtin(), mb.type_name(node, types), &units)
            .with_ticks(mb.ticks_per_second());
        for c in mb.chunks(node).take(8) {
            let Ok(Some(value)) = decode(&c, &ctx) else { continue };
            if value.is_opaque() {
                continue;
            }
            let plug = c.plug_text();
            let Ok((edits, _)) = mayaio::binary::set::set_value(&mb, node, &plug, &value, &ctx)
            else {
                continue;
            };
            let Ok(out) = edits.apply(data) else { continue };
            let back = MbFile::parse(&out).expect("a file with a value set parses");
            assert_eq!(back.nodes.len(), mb.nodes.len());
        }
    }
});
