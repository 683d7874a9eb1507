//! The scene model over a Maya binary file: what [`crate::scene::Scene`] reads when the
//! bytes are a `.mb`.
//!
//! Today a `.mb` reaches the model through its Maya ASCII form: the file is parsed
//! ([`MbFile::parse`]), written as `.ma` text in memory ([`crate::binary::to_ma`]) and read by the
//! `.ma` layer, so that nodes, types, the DAG, typed values, connections, requires and
//! fileInfo are exactly those of the `.ma` reader. What the conversion cannot carry yet
//! (opaque geometry, `addAttr` definitions, unknown node types) is added to the scene's
//! problems, located at the `.mb` byte offset. Such a scene's layer
//! ([`crate::binary::layer::MbLayer`]) holds the `.mb` bytes beside their `.ma` form: the edits
//! with a chunk-level form change both, byte-exact, and the scene writes `.mb` bytes under
//! a `.mb` name, the `.ma` form under a `.ma` one. The next step is a binary layer feeding
//! the model builder straight from the chunks (see `NOTES-mb.md`).

use crate::ascii::{Document, ReadOptions};
use crate::error::{Diagnostic, Error, Result};
use crate::io::Data;
use crate::schema::Schema;

use crate::binary::file::MbFile;
use crate::binary::type_ids::TypeIds;

/// A document for the scene model, and the problems met on the way (for a `.mb`: what the
/// conversion could not carry, located in the `.mb`).
pub struct SceneSource {
    pub document: Document,
    pub problems: Vec<Diagnostic>,
    /// True when the bytes were a Maya binary file.
    pub binary: bool,
    /// The `.mb` bytes (for a Maya binary file).
    pub mb: Option<Data>,
}

impl SceneSource {
    /// The scene layer: the `.ma` document, or for a `.mb` its bytes with their `.ma` form.
    pub fn into_layer(self) -> (crate::scene::Layer, Vec<Diagnostic>) {
        let layer = match self.mb {
            Some(mb) => crate::scene::Layer::Binary(Box::new(crate::binary::layer::MbLayer::new(
                self.document,
                mb,
            ))),
            None => crate::scene::Layer::Ascii(self.document),
        };
        (layer, self.problems)
    }
}

/// The document of `data`: the `.ma` text itself, or for a `.mb` its conversion. `name`
/// names the source in errors and problems.
pub fn document_of(data: Data, name: Option<&str>, read: &ReadOptions) -> Result<SceneSource> {
    let named = |e: Error| match name {
        Some(n) => e.with_source(n),
        None => e,
    };
    if !crate::binary::is_mb(&data) {
        let doc = Document::parse_with(data, read).map_err(named)?;
        return Ok(SceneSource {
            document: match name {
                Some(n) => doc.with_name(n),
                None => doc,
            },
            problems: Vec::new(),
            binary: false,
            mb: None,
        });
    }
    let mb = MbFile::parse(&data).map_err(named)?;
    let label = name.map_or_else(
        || "scene.ma".to_string(),
        |n| {
            let file = std::path::Path::new(n)
                .file_name()
                .map_or_else(|| n.to_string(), |f| f.to_string_lossy().into_owned());
            format!("{file}.ma")
        },
    );
    let (text, report) = crate::binary::to_ma(&mb, &label, Schema::builtin(), TypeIds::builtin())?;
    let mut problems = mb.problems.clone();
    problems.extend(report.problems);
    if let Some(n) = name {
        for p in &mut problems {
            if p.location.source.is_none() {
                p.location.source = Some(n.to_string());
            }
        }
    }
    let doc = Document::parse_with(text, read).map_err(named)?;
    Ok(SceneSource {
        document: match name {
            Some(n) => doc.with_name(n),
            None => doc,
        },
        problems,
        binary: true,
        mb: Some(data),
    })
}

/// Reads the document of a scene file (`.ma`, `.ma.gz`, `.mb`, `.mb.gz`).
pub fn read_source(
    opener: &crate::io::Opener,
    name: &str,
    read: &ReadOptions,
) -> Result<SceneSource> {
    let data = opener.read(name)?;
    document_of(data, Some(name), read)
}

/// Refuses to write `.ma` text under a Maya binary name (`.mb`, `.mb.gz`).
pub fn check_output_name(name: &str) -> Result<()> {
    let l = name.to_ascii_lowercase();
    if l.ends_with(".mb") || l.ends_with(".mb.gz") {
        return Err(Error::Invalid(format!(
            "{name}: writing a scene as Maya binary is not supported; write .ma, or edit the .mb with `mayaio set` (byte-exact chunk edits)"
        )));
    }
    Ok(())
}
