//! Value access on the scene model: one place that maps the bindings onto the library's
//! attribute decoding (`Attr::decode` / `Attr::value`, `Node::mesh`), so that the classes
//! never decode statements themselves.

use mayaio::scene::mesh::Mesh;
use mayaio::scene::value::{SetAttr, Value};
use mayaio::scene::{Attr, Node};

/// The attribute's setAttr groups (chunks of one plug concatenated), in file order.
pub fn decode(attr: &Attr<'_>) -> mayaio::Result<Vec<SetAttr>> {
    attr.decode()
}

/// The attribute's value (the last setAttr of exactly this attribute wins, as in Maya).
pub fn value(attr: &Attr<'_>) -> mayaio::Result<Option<Value>> {
    attr.value()
}

/// The polygon mesh of a mesh node, None for other nodes and meshes without own data.
pub fn mesh(node: &Node<'_>) -> mayaio::Result<Option<Mesh>> {
    node.mesh()
}
