//! Maya binary scenes (`.mb`): the second file layer under the scene model, on top of
//! [`crate::iff`].
//!
//! A Maya binary file is one `FOR4 Maya` (Maya <= 2013, 32-bit headers, 4-byte alignment)
//! or `FOR8 Maya` (64-bit headers, 8-byte alignment) group holding, in order:
//!
//! - `FOR* HEAD`: `VERS`, `UVER`, `MADE`, `CHNG` (last saved), `ICON`, `INFO`, `OBJN`,
//!   `INCL`, `LUNI`/`TUNI`/`AUNI` (the `currentUnit`), `TDUR`, `FINF` (fileInfo: key NUL
//!   value NUL), `PLUG` (requires: plug-in NUL version NUL and, since 2014, the
//!   `-nodeType`/`-dataType` flags as MEL text);
//! - one `FOR*` group per created node, whose group type is the node type's id
//!   ([`type_ids`]): a `CREA` chunk (flags, name NUL, parent NUL when it has one, and the
//!   16-byte UUID since Maya 2016), then one chunk per attribute value or definition;
//! - one `FOR* SLCT` group per `select -ne` block: a `SLCT` chunk with the node name, then
//!   attribute chunks;
//! - `LIS* CONS` / `FOR* CONN`: connections (`CWFL`) and relationships (`RELA`);
//! - a closing `FOR* HEAD` (`OBJN`, `INCL`, `BCSZ`).
//!
//! An attribute chunk is `plug NUL, flags u8, payload`; its tag is the value's layout
//! ([`value::ChunkKind`]). Values are decoded on access ([`value::decode`]); the file
//! keeps only offsets, the bytes are borrowed.
//!
//! Entry points: [`MbFile::parse`] (any Maya-written .mb, `.mb.gz` after
//! [`crate::io`] decompression), [`edit`] (byte-exact chunk edits with every enclosing
//! size fixed). A `.ma` scene written as a `.mb` is the scene model's side
//! (`crate::scene::mb::write`): this layer knows nothing of the scene.

pub mod attr_def;
mod bytes;
mod compound;
pub mod convert;
pub mod edit;
pub mod file;
pub mod geometry;
pub mod header_edit;
pub mod layer;
pub mod mesh;
pub mod refs;
pub mod set;
pub mod type_ids;
pub mod value;

pub use convert::{convert_file, to_ma, to_ma_into, ConvertReport};
pub use edit::{Edit, Edits};
pub use file::{AttrChunk, Connection, Header, MbFile, MbNode, NodeKind, Relationship};
pub use type_ids::{describe as describe_type_id, TypeEntry, TypeIds};
pub use value::ChunkKind;

/// True when `data` starts like a Maya binary scene (`FOR4`/`FOR8` ... `Maya`).
pub fn is_mb(data: &[u8]) -> bool {
    (data.starts_with(b"FOR4") && data.get(8..12) == Some(b"Maya"))
        || (data.starts_with(b"FOR8") && data.get(16..20) == Some(b"Maya"))
}
