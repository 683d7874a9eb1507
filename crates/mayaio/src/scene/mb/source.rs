//! The scene model over a Maya binary file: what [`crate::scene::Scene`] reads when the
//! bytes are a `.mb`.
//!
//! A scene's `.mb` is read as a `Source::Binary`: the model is built straight from the
//! chunks (`scene::mb::load`) with the record ids of the statements of the file's Maya
//! ASCII form ([`crate::binary::to_ma`]), so that nodes, types, the DAG, connections,
//! requires and fileInfo are exactly those the `.ma` reader gives for that form; the form
//! itself is made on first need (values, statements, locations: the layer's
//! [`crate::binary::layer::MbLayer::ma`]). What the conversion cannot carry yet (opaque
//! geometry, unknown node types) is added to the scene's problems, located at the `.mb`
//! byte offset. The edits with a chunk-level form change both the `.mb` bytes and the
//! `.ma` form, byte-exact, and the scene writes `.mb` bytes under a `.mb` name, the `.ma`
//! form under a `.ma` one. [`document_of`] (the `.ma` form made at once) is what the
//! dependency scan reads, and
//! [`Scene::parse_through_ma`](crate::scene::Scene::parse_through_ma) the oracle of the
//! direct load.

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
    let label = crate::binary::layer::ma_label(name);
    let (text, report) = crate::binary::to_ma(&mb, &label, Schema::builtin(), TypeIds::builtin())?;
    let mut problems = mb.problems.clone();
    problems.extend(report.problems);
    name_problems(&mut problems, name);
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

/// Problems of a `.mb` read from `name` name it.
pub(crate) fn name_problems(problems: &mut [Diagnostic], name: Option<&str>) {
    if let Some(n) = name {
        for p in problems {
            if p.location.source.is_none() {
                p.location.source = Some(n.to_string());
            }
        }
    }
}

/// What a scene is read from: a `.ma` document, or the bytes of a `.mb` (whose model is
/// built straight from its chunks, `scene::mb::load`, its `.ma` form made on first need;
/// `Scene::from_parsed` makes the scene).
// Short-lived (made and turned into a scene at once), so the document stays inline.
#[allow(clippy::large_enum_variant)]
pub(crate) enum Source {
    Ascii(Document),
    Binary { data: Data, name: Option<String> },
}

/// The source of the bytes `data` (`name` names them in errors and problems).
pub(crate) fn source_of(data: Data, name: Option<&str>, read: &ReadOptions) -> Result<Source> {
    if crate::binary::is_mb(&data) {
        return Ok(Source::Binary {
            data,
            name: name.map(str::to_string),
        });
    }
    let doc = Document::parse_with(data, read).map_err(|e| match name {
        Some(n) => e.with_source(n),
        None => e,
    })?;
    Ok(Source::Ascii(match name {
        Some(n) => doc.with_name(n),
        None => doc,
    }))
}

/// Reads the source of a scene file (`.ma`, `.ma.gz`, `.mb`, `.mb.gz`).
pub(crate) fn open(opener: &crate::io::Opener, name: &str, read: &ReadOptions) -> Result<Source> {
    source_of(opener.read(name)?, Some(name), read)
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
