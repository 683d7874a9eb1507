//! Value access on the scene model: one place that maps the bindings onto the library's
//! attribute decoding, so that the classes above never decode statements themselves.

use mayaio::ascii::mesh::Mesh;
use mayaio::ascii::scene::{Attr, Node};
use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::{decode_chunks, DecodeContext, SetAttr, Value};

fn context<'a>(node: &Node<'a>, units: &'a mayaio::units::Units) -> DecodeContext<'a> {
    DecodeContext::new(Schema::builtin(), units).with_node_type(node.type_name())
}

/// The attribute's setAttr groups (chunks of one plug concatenated), in file order.
pub fn decode(attr: &Attr<'_>) -> mayaio::Result<Vec<SetAttr>> {
    let scene = attr.node.scene();
    let mut out = Vec::new();
    let mut group: Vec<mayaio::ascii::Statement<'_>> = Vec::new();
    let mut base: Option<String> = None;
    let flush = |group: &mut Vec<mayaio::ascii::Statement<'_>>, out: &mut Vec<SetAttr>| {
        if let Some(first) = group.first() {
            let units = scene.units_at(first.id());
            let ctx = context(&attr.node, &units);
            out.push(decode_chunks(group.drain(..), &ctx)?);
        }
        mayaio::Result::Ok(())
    };
    for s in &attr.statements {
        let plug =
            mayaio::ascii::value::peek_plug(s.text()).map(|p| p.without_last_index().to_string());
        if plug != base {
            flush(&mut group, &mut out)?;
            base = plug;
        }
        group.push(s.clone());
    }
    flush(&mut group, &mut out)?;
    Ok(out)
}

/// The attribute's value: the last group's (what Maya ends up with).
pub fn value(attr: &Attr<'_>) -> mayaio::Result<Option<Value>> {
    Ok(decode(attr)?.into_iter().rev().find_map(|s| s.value))
}

/// The polygon mesh of a mesh node, None for other nodes and meshes without own data.
pub fn mesh(node: &Node<'_>) -> mayaio::Result<Option<Mesh>> {
    if node.type_name() != Some("mesh") {
        return Ok(None);
    }
    let mut decoded = Vec::new();
    for a in node.attributes() {
        if matches!(a.name.as_str(), "vt" | "pt" | "ed" | "fc" | "n" | "uvst") {
            decoded.extend(decode(&a)?);
        }
    }
    if decoded.is_empty() {
        return Ok(None);
    }
    Mesh::from_set_attrs(decoded.iter()).map(Some)
}
