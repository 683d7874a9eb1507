//! The file layer under a scene: what stores the scene's records (statements of a .ma
//! file today; chunks of a .mb file next) and what the model asks of it.
//!
//! The model never holds a layer's bytes. It holds [`RecordId`]s: small ids the layer
//! hands out for its records (for the .ma layer, the document's [`StatementId`]s; for the
//! .mb layer, indices into its table of chunk offsets). Everything the model needs from
//! the records afterwards — where one is (for located problems), the two plugs of a
//! connection record, an attribute's value — it asks the layer for, by id, when needed.
//! See [`crate::scene`] for the whole boundary.

use std::borrow::Cow;

use crate::ascii::{Document, StatementId};
use crate::error::Location;

/// A layer's id for one of its records: a statement (`.ma`) or a chunk (`.mb`). The model
/// stores these instead of the records themselves; ids of records added by edits are new
/// ids, never reused.
pub type RecordId = u32;

/// The two plugs (`node.attr`) of a connection record: source, destination.
pub type PlugPair<'a> = (Cow<'a, [u8]>, Cow<'a, [u8]>);

/// The scene's file layer.
// The ASCII document is the common layer and stays inline; the binary one is boxed.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum Layer {
    /// A Maya ASCII document: every statement with its bytes, lossless.
    Ascii(Document),
    /// A Maya binary file: its bytes and the `.ma` form the model reads
    /// ([`crate::binary::layer`]).
    Binary(Box<crate::binary::layer::MbLayer>),
}

/// What loading (and edits that add records) asks of a layer about its records.
pub(crate) trait Records {
    /// Where a record is (file, byte offset, line:column for text).
    fn location(&self, record: RecordId) -> Location;
    /// The two plugs (`node.attr`) of a connection record, unescaped, as written.
    fn link_plugs(&self, record: RecordId) -> Option<PlugPair<'_>>;
}

impl Layer {
    /// The Maya ASCII document, when this is the .ma layer.
    pub fn document(&self) -> Option<&Document> {
        match self {
            Layer::Ascii(d) => Some(d),
            Layer::Binary(m) => Some(m.ma()),
        }
    }

    /// The name the layer was read from.
    pub fn name(&self) -> Option<&str> {
        match self {
            Layer::Ascii(d) => d.name(),
            Layer::Binary(m) => m.name(),
        }
    }

    /// The code page of the layer's strings and names.
    pub fn encoding(&self) -> &'static encoding_rs::Encoding {
        match self {
            Layer::Ascii(d) => d.encoding(),
            // The `.ma` form of a `.mb` is UTF-8 (`to_ma` writes `//Codeset: UTF-8`).
            Layer::Binary(_) => encoding_rs::UTF_8,
        }
    }

    /// True once an edit changed the layer.
    pub fn is_modified(&self) -> bool {
        match self {
            Layer::Ascii(d) => d.is_modified(),
            Layer::Binary(m) => m.is_modified() || m.diverged(),
        }
    }

    /// The bytes of the (possibly edited) layer: untouched records exactly as read. For a
    /// `.mb`: its bytes; once an edit without a `.mb` form changed the scene
    /// ([`crate::binary::layer::MbLayer::diverged`]), the `.ma` form's.
    pub fn to_bytes(&self) -> Vec<u8> {
        match self {
            Layer::Ascii(d) => d.to_bytes(),
            Layer::Binary(m) if m.diverged() => m.ma().to_bytes(),
            Layer::Binary(m) => m.bytes().to_vec(),
        }
    }

    /// Writes the layer atomically (`.gz` names compressed).
    pub fn write(&self, name: &str) -> crate::Result<()> {
        match self {
            Layer::Ascii(d) => d.write(name),
            Layer::Binary(m) => m.write(name),
        }
    }
}

impl Records for Layer {
    fn location(&self, record: RecordId) -> Location {
        match self {
            Layer::Ascii(d) => d
                .get(record as StatementId)
                .map(|s| s.location())
                .unwrap_or_default(),
            Layer::Binary(m) => m
                .ma()
                .get(record as StatementId)
                .map(|s| s.location())
                .unwrap_or_default(),
        }
    }

    fn link_plugs(&self, record: RecordId) -> Option<PlugPair<'_>> {
        let doc = match self {
            Layer::Ascii(d) => d,
            Layer::Binary(m) => m.ma(),
        };
        crate::ascii::light::link_of(doc, record).map(|l| (l.src, l.dst))
    }
}
