//! The scene over a Maya binary file ([`crate::binary`]): how a `.mb` becomes a scene
//! ([`source`], `load`: straight from the chunks), its values answered from the chunks
//! (`values`), and the scene's side of the edits that are mirrored byte-exactly into the
//! `.mb` chunks (`edit`, `header`); a scene written as a new `.mb` ([`mod@write`], from the
//! scene model of a `.ma`). The chunk-level code
//! itself stays in [`crate::binary`], which knows nothing of the scene model.

mod edit;
mod header;
pub(crate) mod load;
pub mod source;
pub(crate) mod values;
pub mod write;
