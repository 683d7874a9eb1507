//! The scene model, above the file layers as OpenUSD's Usd sits over Sdf: nodes (type,
//! name, UUID, shared and lock state, member records), the DAG (parents, instancing, full
//! and shortest-unique paths, Maya's name resolution), connections and relationships,
//! references (optionally loaded recursively), value typing (the layer-independent
//! [`value`] types, the [`schema`]), script nodes (listed, never run), world matrices,
//! meshes, reports, and semantic edits that go through the layer so that every untouched
//! byte stays as it was.
//!
//! # A scene backed by a layer
//!
//! A [`Scene`] is the model over one [`Layer`]: today the lossless Maya ASCII document
//! ([`crate::ascii`], `Layer::Ascii`), next the chunk tree of a Maya binary file
//! (`Layer::Binary`, `crate::binary`). The model holds no bytes of the layer; it holds
//! [`RecordId`]s, the layer's ids of its records (statement ids for .ma; indices into a
//! table of chunk offsets for .mb). Four things cross the boundary, and nothing else:
//!
//! 1. **Loading: the layer feeds the model through one builder.** The layer's loader
//!    walks its records in file order and calls `build::ModelBuilder` (crate-internal):
//!    - `create_node(record, type_name, name, parent_name, shared) -> NodeId` (a .ma
//!      `createNode`; a .mb node group's `CREA` chunk: flags, name, parent) — the node
//!      becomes the current one; `select(record, name)` opens a block for an existing
//!      node (`select -ne`; a .mb `SLCT` group); `set_current(id)`;
//!    - `attribute(record, node_name: Option<&[u8]>)`: an attribute value record of the
//!      named node or of the current one (a `setAttr`; a .mb attribute chunk `DBLE`,
//!      `DBL3`, `STR `, `CMPD` ...). Only the record id is kept: the value is decoded by
//!      the layer when asked for (point 2);
//!    - `member_of_current(record, what)`, `member(node, record)`: other records of a
//!      node (`addAttr`, dynamic attribute definitions);
//!    - `uuid(record)` / `uuid_of(node, record)`, `rename(record, target, new)`,
//!      `lock(record, targets, on)`;
//!    - `parent(record, children, parent, ParentMode::{Move, Add, Remove})`;
//!    - `connect(record, src_plug, dst_plug, flags)` and `disconnect(record, src, dst)`
//!      (`connectAttr`/`disconnectAttr`; .mb `CWFL` chunks of the `CONS` list: mode byte,
//!      source and destination plugs), `relationship(record, owner, members)` (`RELA`);
//!    - `preload(PreloadRecord)` and `reference(Reference) -> index` (`file -rdi` /
//!      `file -r`; .mb `FREF`): the builder resolves the path ([`resolve`]) and loads the
//!      referenced file, recursively, when the load options ask, whatever its layer;
//!    - `requires(Requirement)` (.mb `PLUG` in `HEAD`), `file_info(record, key, value)` /
//!      `remove_file_info(key)` (`FINF`), `units(record, Units)` (`LUNI`/`AUNI`/`TUNI`),
//!      `foreign(record)` (records outside the format: kept, never run),
//!      `problem(record, severity, code, message)` / `diagnostic(d)`;
//!    - `finish()` once at the end.
//!
//!    The builder asks the layer, through the `layer::Records` trait, only where a
//!    record is (`location`, for located problems) and the two plugs of a connection
//!    record (`link_plugs`, to match a disconnection). The .ma loader is
//!    `scene::ma::load` (over a [`crate::ascii`] document); a .mb loader is the same shape.
//! 2. **Values: decoded lazily by the layer**, into the layer-independent
//!    [`value::SetAttr`] (plug, flags, typed [`value::Value`]) with a
//!    [`value::DecodeContext`] (the schema, the node's `addAttr` definitions, the units in
//!    force, the code page). Chunks of one attribute are joined by [`value::merge`].
//! 3. **Edits: planned on the model, rendered by the layer.** Every edit (module `edit`)
//!    checks and plans against the model, renders the change into the layer (for .ma,
//!    statements spliced or written in Maya's style by [`crate::ascii::value::write`] and
//!    the document's editor; for .mb, chunks rewritten with the sizes above them fixed),
//!    then brings the model up to date through the same builder (new records) and the
//!    model's mutation methods (removals, renames) — the only writers of the tables;
//!    indexes derived from the tables are dropped by every change and made again on use.
//!    The typed value edit is [`Scene::set_value`]: a [`ValueInput`] (a typed value, or
//!    words and numbers from a user) typed by the attribute's definition
//!    ([`value::input`]), rendered, re-decoded and checked before the layer changes.
//! 4. **Bytes out:** [`Layer::to_bytes`] and [`Layer::write`]; an unedited layer writes
//!    its input exactly.
//!
//! A few accessors are the .ma layer's own and say so: [`Scene::document`], the
//! `Statement`s of [`Node::statements`] and [`Attr::statements`], statement lines in
//! reports. With a second layer they return the .ma form only for .ma scenes.
//!
//! # Modules
//!
//! [`layer`] (the boundary), `build` (the builder), `model` (the tables and their
//! mutation API), [`plug`] (attribute names in plugs: a leaf
//! every other module uses), [`defaults`] (default nodes and DAG types), `node` (the
//! [`Node`] view), `dag` (paths), `connections` (queries and traversal), [`references`]
//! (references and recursive loading), [`resolve`] (the path resolver: variables, root
//! mappings, search paths, confinement, untrusted mode), `scripts`, [`xform`] (world
//! matrices), [`mesh`], `values` (decoding on the model), [`report`] (`info` and `refs`),
//! `edit` (the edits); `ma` (the .ma loader) and [`mb`] (a .mb read through its .ma form,
//! and the scene's side of the edits mirrored into its chunks): the scene's side of each
//! file layer, which knows nothing of the scene.
//!
//! Below the file layers, shared with them and re-exported here at their old paths:
//! [`names`] (node name syntax), [`value`] and [`schema`] (value types and attribute
//! definitions).

pub(crate) mod build;
pub(crate) mod connections;
mod dag;
pub use crate::names::defaults;
mod edit;
mod index;
pub mod layer;
pub(crate) mod ma;
pub mod mb;
pub mod mesh;
pub(crate) mod model;
pub(crate) mod node;
pub mod plug;
pub mod references;
pub mod report;
pub mod resolve;
mod runs;
#[cfg(test)]
mod scaling_tests;
mod scripts;
mod values;
pub mod xform;

// The layer-neutral vocabulary moved below the file layers; its old paths keep working.
pub use crate::{names, schema, value};

use std::path::{Path, PathBuf};

pub use connections::{Connection, Direction, Hop, Relationship, TraverseOptions};
pub use dag::{MAX_PATHS, OUTPUT_PATH_LEVELS, SHORT_NAME_MAX_LEVELS};
pub use edit::{
    ConnectOptions, EditReport, InputItem, NewNode, NewReference, ReparentOptions, SetOptions,
    ValueInput,
};
pub use layer::{Layer, RecordId};
pub use model::{NodeId, Origin, ResolveError};
pub use node::{Attr, AttrFlags, Node};
pub use references::{
    Reference, ReferenceMode, ReferenceStatus, RootMapping, SearchOptions as ReferenceSearch,
};
pub use scripts::{ScriptNode, ScriptTiming};
pub use values::{DecodedValues, Reading, ValueAt, ValueReader, ValueUnits, Values};

use crate::ascii::{Document, ReadOptions, StatementId};
use crate::error::Diagnostic;
use crate::units::Units;

/// Nodes listed by an ambiguous-name error ([`Scene::ambiguous_message`]).
pub const AMBIGUOUS_LISTED: usize = 6;
/// Path levels shown per node in an ambiguous-name error.
pub const AMBIGUOUS_PATH_LEVELS: usize = 8;
/// Bytes of a name or path shown in an ambiguous-name error (the rest is elided).
pub const AMBIGUOUS_NAME_BYTES: usize = 256;

/// `text` cut to about `max` bytes on a character boundary: its start and end around
/// `...(N bytes)...` (borrowed when it is short enough already).
pub(crate) fn shorten(text: &str, max: usize) -> std::borrow::Cow<'_, str> {
    if text.len() <= max {
        return std::borrow::Cow::Borrowed(text);
    }
    let half = max / 2;
    let mut a = half;
    while !text.is_char_boundary(a) {
        a -= 1;
    }
    let mut b = text.len() - half;
    while !text.is_char_boundary(b) {
        b += 1;
    }
    format!("{}...({} bytes)...{}", &text[..a], text.len(), &text[b..]).into()
}

/// How to load a scene.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// How the statements are read (lenient tail, threads).
    pub read: ReadOptions,
    /// Which references to load (none by default: they are listed, not read).
    pub references: ReferenceMode,
    /// Where referenced files are looked for, and how their paths are rewritten.
    pub search: ReferenceSearch,
    /// Most levels of nested references to load (0 means the default, 32).
    pub max_depth: usize,
    /// The attribute definitions values are typed with (`None`: the built-in schema).
    pub schema: Option<std::sync::Arc<crate::schema::Schema>>,
}

/// A `requires` statement.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Requirement {
    pub statement: StatementId,
    /// `maya` or the plug-in's name.
    pub plugin: String,
    pub version: String,
    pub node_types: Vec<String>,
    pub data_types: Vec<String>,
}

/// A `fileInfo` statement.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct FileInfo {
    pub statement: StatementId,
    pub key: String,
    pub value: String,
}

/// A Maya scene: the model (nodes, DAG, connections, references ...) over its file layer.
pub struct Scene {
    layer: Layer,
    pub(crate) model: model::Model,
    pub(crate) references: Vec<Reference>,
    pub(crate) requires: Vec<Requirement>,
    pub(crate) file_info: Vec<FileInfo>,
    /// `currentUnit` statements in document order with the units they set.
    pub(crate) unit_changes: Vec<(StatementId, Units)>,
    pub(crate) problems: Vec<Diagnostic>,
    /// Statements outside the Maya ASCII grammar (kept, never run).
    pub(crate) foreign: Vec<StatementId>,
    pub(crate) options: LoadOptions,
    /// The file this scene was read from (references resolve relative to it).
    pub(crate) path: Option<PathBuf>,
    /// Files being loaded above this one (for reference cycles).
    pub(crate) ancestry: Vec<PathBuf>,
    /// Kept for compatibility (always 0): edits bring the tables up to date in place and
    /// never renumber nodes.
    pub(crate) generation: u64,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("name", &self.layer.name())
            .field("nodes", &self.node_count())
            .field("connections", &self.model.connections.len())
            .field("references", &self.references.len())
            .finish()
    }
}

/// Reads a scene (references listed, not loaded).
pub fn read(name: &str) -> crate::Result<Scene> {
    Scene::read(name)
}

impl Scene {
    /// Reads a scene from a logical name with default options.
    pub fn read(name: &str) -> crate::Result<Scene> {
        Scene::read_with(&crate::io::Opener::new(), name, &LoadOptions::default())
    }

    /// Reads a scene; references are loaded as `options` ask.
    pub fn read_with(
        opener: &crate::io::Opener,
        name: &str,
        options: &LoadOptions,
    ) -> crate::Result<Scene> {
        // A .mb's model is built from its chunks (`mb::load`).
        let src = crate::scene::mb::source::open(opener, name, &options.read)?;
        let path = Path::new(name);
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let scene = Scene::from_parsed(src, options, Some(path), Vec::new(), opener)?;
        scene.check_unchanged(name)?;
        Ok(scene)
    }

    /// The build reads the bytes again after the scan (names, plugs, references): a file
    /// that shrank under its memory map meanwhile was read, in part, as zeros. An error
    /// naming the file (or the loaded reference), not a scene built on zeros.
    fn check_unchanged(&self, name: &str) -> crate::Result<()> {
        let bytes = match &self.layer {
            Layer::Ascii(d) => d.source(),
            Layer::Binary(m) => m.bytes(),
        };
        crate::io::check_bytes(bytes, name)?;
        for r in &self.references {
            if let Some(child) = &r.scene {
                let shown = r.resolved.as_deref().map(Path::display);
                child.check_unchanged(&shown.map_or_else(|| r.path.clone(), |p| p.to_string()))?;
            }
        }
        Ok(())
    }

    /// The scene of a document (references listed, not loaded).
    pub fn from_document(doc: Document) -> Scene {
        Scene::from_document_with(doc, &LoadOptions::default(), None)
    }

    /// The scene of a document; `path` is where it lives (references resolve relative to
    /// it; without one they resolve through the search options only).
    pub fn from_document_with(doc: Document, options: &LoadOptions, path: Option<&Path>) -> Scene {
        Scene::load(
            Layer::Ascii(doc),
            options,
            path.map(Path::to_path_buf),
            Vec::new(),
            &crate::io::Opener::new(),
        )
    }

    /// Parses bytes into a scene.
    pub fn parse(bytes: impl Into<crate::io::Data>) -> crate::Result<Scene> {
        Scene::parse_with(bytes, &LoadOptions::default())
    }

    /// Parses bytes (`.ma` text, or a `.mb`) into a scene with `options`.
    pub fn parse_with(
        bytes: impl Into<crate::io::Data>,
        options: &LoadOptions,
    ) -> crate::Result<Scene> {
        let src = crate::scene::mb::source::source_of(bytes.into(), None, &options.read)?;
        let opener = crate::io::Opener::new();
        let scene = Scene::from_parsed(src, options, None, Vec::new(), &opener)?;
        scene.check_unchanged("<input>")?;
        Ok(scene)
    }

    /// The scene of a parsed source (`.ma` document or `.mb` bytes), references loaded as
    /// `options` ask.
    pub(crate) fn from_parsed(
        src: mb::source::Source,
        options: &LoadOptions,
        path: Option<std::path::PathBuf>,
        ancestry: Vec<std::path::PathBuf>,
        opener: &crate::io::Opener,
    ) -> crate::Result<Scene> {
        match src {
            mb::source::Source::Ascii(doc) => Ok(Scene::load(
                Layer::Ascii(doc),
                options,
                path,
                ancestry,
                opener,
            )),
            mb::source::Source::Binary { data, name } => {
                let layer = crate::binary::layer::MbLayer::lazy(data, name, options.read.clone());
                Scene::load_mb(layer, options, path, ancestry, opener)
            }
        }
    }

    /// The scene of `.mb` bytes built through their `.ma` form (`.ma` text read by the
    /// `.ma` reader), as every `.mb` scene was before the direct loader (`mb::load`): kept
    /// as the oracle the direct load is tested against.
    #[doc(hidden)]
    pub fn parse_through_ma(
        bytes: impl Into<crate::io::Data>,
        options: &LoadOptions,
    ) -> crate::Result<Scene> {
        let src = mb::source::document_of(bytes.into(), None, &options.read)?;
        Ok(Scene::from_source(src, options, None))
    }

    /// The scene of a read source (a `.ma` document, or a `.mb` with its `.ma` form).
    pub(crate) fn from_source(
        src: crate::scene::mb::source::SceneSource,
        options: &LoadOptions,
        path: Option<PathBuf>,
    ) -> Scene {
        let (layer, problems) = src.into_layer();
        let mut scene = Scene::load(layer, options, path, Vec::new(), &crate::io::Opener::new());
        scene.problems.extend(problems);
        scene
    }

    /// The scene of a layer: the layer's loader feeds the model through the builder.
    pub(crate) fn load(
        layer: Layer,
        options: &LoadOptions,
        path: Option<PathBuf>,
        ancestry: Vec<PathBuf>,
        opener: &crate::io::Opener,
    ) -> Scene {
        let mut scene = Scene::empty(layer, options, path, ancestry);
        scene.build(opener);
        scene
    }

    /// The scene of a `.mb` whose `.ma` form is not made: the model built straight from
    /// the chunks ([`mb::load`]), then the problems of the file and of its `.ma` form.
    pub(crate) fn load_mb(
        layer: crate::binary::layer::MbLayer,
        options: &LoadOptions,
        path: Option<PathBuf>,
        ancestry: Vec<PathBuf>,
        opener: &crate::io::Opener,
    ) -> crate::Result<Scene> {
        let mut scene = Scene::empty(Layer::Binary(Box::new(layer)), options, path, ancestry);
        let problems = {
            let (mut b, layer) = scene.builder_over_layer(opener);
            let Layer::Binary(m) = layer else {
                unreachable!("a .mb scene has a binary layer")
            };
            let name = m.name();
            let named = |e: crate::Error| match name {
                Some(n) => e.with_source(n),
                None => e,
            };
            let file = crate::binary::MbFile::parse(m.bytes()).map_err(named)?;
            let label = crate::binary::layer::ma_label(name);
            let mut problems = mb::load::load(&file, &label, &mut b).map_err(named)?;
            b.finish();
            mb::source::name_problems(&mut problems, name);
            problems
        };
        scene.problems.extend(problems);
        Ok(scene)
    }

    /// A scene over `layer` with an empty model.
    fn empty(
        layer: Layer,
        options: &LoadOptions,
        path: Option<PathBuf>,
        ancestry: Vec<PathBuf>,
    ) -> Scene {
        Scene {
            layer,
            model: model::Model::default(),
            references: Vec::new(),
            requires: Vec::new(),
            file_info: Vec::new(),
            unit_changes: Vec::new(),
            problems: Vec::new(),
            foreign: Vec::new(),
            options: options.clone(),
            path,
            ancestry,
            generation: 0,
        }
    }

    /// Runs the layer's loader over every record.
    fn build(&mut self, opener: &crate::io::Opener) {
        let (mut b, layer) = self.builder_over_layer(opener);
        match layer {
            Layer::Ascii(doc) => crate::scene::ma::load::load(doc, &mut b),
            Layer::Binary(m) => crate::scene::ma::load::load(m.ma(), &mut b),
        }
        b.finish();
    }

    /// The file layer underneath.
    pub fn layer(&self) -> &Layer {
        &self.layer
    }

    pub(crate) fn layer_mut(&mut self) -> &mut Layer {
        &mut self.layer
    }

    /// The Maya ASCII document underneath (statements, bytes, header).
    pub fn document(&self) -> &Document {
        match &self.layer {
            Layer::Ascii(d) => d,
            Layer::Binary(m) => m.ma(),
        }
    }

    /// The document, giving up the scene.
    pub fn into_document(self) -> Document {
        match self.layer {
            Layer::Ascii(d) => d,
            Layer::Binary(m) => m.into_ma(),
        }
    }

    pub(crate) fn doc_mut(&mut self) -> &mut Document {
        match &mut self.layer {
            Layer::Ascii(d) => d,
            Layer::Binary(m) => m.ma_mut(),
        }
    }

    /// The file this scene was read from.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Kept for compatibility: 0. Edits bring the model up to date in place, so node ids
    /// taken before an edit keep naming the same nodes (deleted ones are gone:
    /// [`Scene::node`] gives None).
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The Maya version of the header (`//Maya ASCII 2024 scene`).
    pub fn version(&self) -> Option<&str> {
        if let Layer::Binary(m) = &self.layer {
            // From the HEAD chunk, as the `.ma` form's header gives it (no form made).
            return m.version();
        }
        self.document().header().version.as_deref()
    }

    /// The units in effect at the end of the file (Maya's defaults when there is no
    /// `currentUnit`).
    pub fn units(&self) -> Units {
        self.unit_changes
            .last()
            .map(|(_, u)| u.clone())
            .unwrap_or_default()
    }

    /// The units that apply to statement `id`: those of the last `currentUnit` before it.
    pub fn units_at(&self, id: StatementId) -> Units {
        if self.unit_changes.len() <= 1 || !self.layer.is_modified() {
            return match self.unit_changes.iter().rev().find(|(s, _)| *s < id) {
                Some((_, u)) => u.clone(),
                None if self.unit_changes.len() == 1 && self.layer.is_modified() => {
                    self.unit_changes[0].1.clone()
                }
                None => Units::default(),
            };
        }
        let mut units = Units::default();
        for s in self.document().statements() {
            if s.id() == id {
                break;
            }
            if let Some((_, u)) = self.unit_changes.iter().find(|(c, _)| *c == s.id()) {
                units = u.clone();
            }
        }
        units
    }

    /// The `requires` statements.
    pub fn requires(&self) -> &[Requirement] {
        &self.requires
    }

    /// The `fileInfo` statements.
    pub fn file_info(&self) -> &[FileInfo] {
        &self.file_info
    }

    /// The value of a `fileInfo` key.
    pub fn file_info_value(&self, key: &str) -> Option<&str> {
        self.file_info
            .iter()
            .rev()
            .find(|f| f.key == key)
            .map(|f| f.value.as_str())
    }

    /// File references (`file -r`), in file order.
    pub fn references(&self) -> &[Reference] {
        &self.references
    }

    /// Problems met while building the model (names that do not resolve, statements that
    /// do not parse, references that could not be loaded). The scene is usable anyway.
    pub fn problems(&self) -> &[Diagnostic] {
        &self.problems
    }

    /// Statements outside the Maya ASCII grammar (Maya would run them as MEL; mayaio keeps
    /// them as bytes).
    pub fn foreign_statements(&self) -> &[StatementId] {
        &self.foreign
    }

    /// Live nodes (created here, default, referenced, or named without being created).
    pub fn node_count(&self) -> usize {
        self.model
            .nodes
            .iter()
            .filter(|n| !n.has(model::DELETED))
            .count()
    }

    /// Decodes file bytes (names, strings) with the file's code page.
    pub(crate) fn decode(&self, bytes: &[u8]) -> String {
        match std::str::from_utf8(bytes) {
            Ok(s) => s.to_string(),
            Err(_) => self.layer.encoding().decode(bytes).0.into_owned(),
        }
    }

    /// Encodes text for the file's code page.
    pub(crate) fn encode(&self, text: &str) -> Vec<u8> {
        self.layer.encoding().encode(text).0.into_owned()
    }

    pub(crate) fn child_lists(&self) -> &model::ChildLists {
        self.model.child_lists()
    }

    pub(crate) fn connection_lists(&self) -> &model::ConnectionLists {
        self.model.connection_lists()
    }

    /// The bytes of the (possibly edited) document.
    pub fn to_bytes(&self) -> Vec<u8> {
        self.layer.to_bytes()
    }

    /// Writes the document atomically (`.gz` names compressed). A `.mb` scene writes its
    /// (chunk-edited) `.mb` bytes, or its `.ma` form under a `.ma`/`.ma.gz` name; a `.ma`
    /// scene refuses `.mb` names.
    pub fn write(&self, name: &str) -> crate::Result<()> {
        self.check_output(name)?;
        let mut out = crate::io::create(name)?;
        self.write_to(&mut out, name)?;
        out.commit()
    }

    /// Writes what [`Scene::write`] writes under `name` to `w` (no compression: `name`
    /// only chooses the form). Every face that writes a scene (the CLI's `-o`, Python's
    /// output files and file objects) calls this; nothing is written when the form is
    /// refused ([`Scene::check_output`]).
    pub fn write_to(&self, w: &mut dyn std::io::Write, name: &str) -> crate::Result<()> {
        let io = |e| crate::Error::io(name, e);
        match &self.layer {
            Layer::Binary(m) if !ma_name(name) => w.write_all(m.checked_bytes(name)?).map_err(io),
            Layer::Binary(m) => m.ma().write_to(&mut &mut *w).map_err(io),
            Layer::Ascii(d) => {
                crate::scene::mb::source::check_output_name(name)?;
                d.write_to(&mut &mut *w).map_err(io)
            }
        }
    }

    /// Refuses an output name before anything is created: a `.ma` scene under a `.mb`
    /// name, or a `.mb` scene an edit left without `.mb` bytes.
    pub fn check_output(&self, name: &str) -> crate::Result<()> {
        match &self.layer {
            Layer::Binary(m) if !ma_name(name) => m.checked_bytes(name).map(|_| ()),
            Layer::Binary(_) => Ok(()),
            Layer::Ascii(_) => crate::scene::mb::source::check_output_name(name),
        }
    }
}

/// A `.ma` / `.ma.gz` output name: a `.mb` scene is written in its `.ma` form.
pub fn ma_name(name: &str) -> bool {
    let l = name.to_ascii_lowercase();
    l.ends_with(".ma") || l.ends_with(".ma.gz")
}
