//! The node/attribute schema: what Maya's node types are, which attributes each introduces,
//! and what an untyped number in a `.ma` file means for each attribute (its type, unit,
//! compound structure, enum labels, default). The data is `data/schema/maya-nodes.json`
//! (see its README), made into static tables at build time (`build.rs`, `builtin`): a
//! process sets nothing up, and a node type's definitions are made on the first lookup that
//! lands on it. Users extend or correct it with files in the same format, merged in order
//! over the shipped one (read at run time by the same `json` reading).
//!
//! Lookups go through the inheritance chain (`joint` -> `transform` -> `dagNode` -> ... ->
//! `node`) by long or short name, and accept child paths (`"t.tx"`, `"uvst[0].uvsp"`). Node
//! types the schema does not know still resolve the attributes of `node`, which every Maya
//! node type (plug-ins included) derives from; anything else on them is unknown.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use crate::error::Location;
use crate::{Error, Result};

mod builtin;
mod index;
mod json;
pub(crate) mod phf;

use builtin::AttrRaw;
use index::{Index, TypeNames};
use json::{AttrJson, FileJson, RawDefault, TypeJson};

/// The name the shipped schema has in [`Schema::sources`].
const BUILTIN_NAME: &str = "<builtin maya-nodes.json>";

/// Which unit an attribute's untyped numbers are written in (the file's `currentUnit`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum UnitKind {
    /// Unitless.
    #[default]
    None,
    /// Distance: internal unit centimetres.
    Linear,
    /// Angle: internal unit radians.
    Angular,
    /// Time: internal unit seconds.
    Time,
}

impl UnitKind {
    /// Parses the schema's spelling (`linear`, `angular`, `time`).
    pub fn parse(name: &str) -> Option<UnitKind> {
        match name {
            "linear" => Some(UnitKind::Linear),
            "angular" => Some(UnitKind::Angular),
            "time" => Some(UnitKind::Time),
            "none" | "" => Some(UnitKind::None),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            UnitKind::None => "none",
            UnitKind::Linear => "linear",
            UnitKind::Angular => "angular",
            UnitKind::Time => "time",
        }
    }

    /// Internal units per file unit: multiply a value as written by this to get
    /// centimetres, radians or seconds.
    pub fn factor(self, units: &crate::units::Units) -> f64 {
        match self {
            UnitKind::None => 1.0,
            UnitKind::Linear => units.linear.to_cm(),
            UnitKind::Angular => units.angular.to_rad(),
            UnitKind::Time => units.time.seconds(),
        }
    }

    /// The unit an attribute type always has (`doubleLinear` is linear ...), if any.
    pub fn of_type(type_name: &str) -> Option<UnitKind> {
        match type_name {
            "doubleLinear" | "floatLinear" | "distance" => Some(UnitKind::Linear),
            "doubleAngle" | "floatAngle" | "angle" => Some(UnitKind::Angular),
            "time" => Some(UnitKind::Time),
            _ => None,
        }
    }
}

/// What kind of value an attribute type holds, for decoding untyped numbers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AttrKind {
    Bool,
    /// `byte`, `char`, `short`, `long` (and `int64`).
    Int,
    Enum,
    /// `float`, `double` and their linear/angular/time forms.
    Float,
    /// `float2 float3 double2 double3 double4 long2 long3 short2 short3`.
    NumericCompound,
    /// A compound with children (`compound`).
    Compound,
    String,
    Matrix,
    Message,
    Generic,
    /// A data type (`mesh`, `nurbsCurve`, `Int32Array`, `polyFaces` ...).
    Data,
}

impl AttrKind {
    /// Classifies a Maya attribute or data type name.
    pub fn of_type(type_name: &str) -> AttrKind {
        match type_name {
            "bool" | "boolean" => AttrKind::Bool,
            "byte" | "char" | "short" | "long" | "int" | "int64" | "integer" | "addr" => {
                AttrKind::Int
            }
            "enum" => AttrKind::Enum,
            "float" | "double" | "doubleLinear" | "doubleAngle" | "floatLinear" | "floatAngle"
            | "time" | "distance" | "angle" => AttrKind::Float,
            "float2" | "float3" | "double2" | "double3" | "double4" | "long2" | "long3"
            | "short2" | "short3" | "reflectance" | "spectrum" => AttrKind::NumericCompound,
            "compound" => AttrKind::Compound,
            "string" => AttrKind::String,
            "matrix" | "fltMatrix" | "floatMatrix" => AttrKind::Matrix,
            "message" => AttrKind::Message,
            "generic" => AttrKind::Generic,
            _ => AttrKind::Data,
        }
    }

    /// True for kinds whose values are plain numbers (scalars or numeric compounds).
    pub fn is_numeric(self) -> bool {
        matches!(
            self,
            AttrKind::Bool
                | AttrKind::Int
                | AttrKind::Enum
                | AttrKind::Float
                | AttrKind::NumericCompound
        )
    }
}

/// A default value, in internal units for attributes with a unit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum DefaultValue {
    Bool(bool),
    Int(i64),
    Float(f64),
    String(String),
}

/// One attribute: from the schema, or a dynamic attribute made by `addAttr`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct AttrDef {
    pub long: String,
    pub short: String,
    /// Maya's attribute or data type name (`double3`, `doubleLinear`, `polyFaces` ...).
    pub type_name: String,
    pub kind: AttrKind,
    pub unit: UnitKind,
    pub multi: bool,
    /// Long name of the compound this attribute is a child of.
    pub parent: Option<String>,
    /// Long names of the children of a compound.
    pub children: Vec<String>,
    pub default: Option<DefaultValue>,
    /// Enum index to label, ascending.
    pub enum_names: Vec<(i64, String)>,
    pub keyable: bool,
    pub storable: bool,
    pub readable: bool,
    pub writable: bool,
    pub used_as_color: bool,
    pub used_as_filename: bool,
    /// True for attributes defined in the file (`addAttr`).
    pub dynamic: bool,
    /// `addAttr` extras (None for schema attributes).
    pub nice_name: Option<String>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub soft_min: Option<f64>,
    pub soft_max: Option<f64>,
    pub hidden: bool,
    pub index_matters: Option<bool>,
    /// `addAttr -nc`: how many children a compound announces.
    pub number_of_children: Option<u32>,
}

impl AttrDef {
    /// A plain definition (used by tests and builders): not multi, no unit unless the type
    /// implies one, storable, readable and writable.
    pub fn new(long: &str, short: &str, type_name: &str) -> AttrDef {
        AttrDef {
            long: long.to_string(),
            short: short.to_string(),
            type_name: type_name.to_string(),
            kind: AttrKind::of_type(type_name),
            unit: UnitKind::of_type(type_name).unwrap_or_default(),
            multi: false,
            parent: None,
            children: Vec::new(),
            default: None,
            enum_names: Vec::new(),
            keyable: false,
            storable: true,
            readable: true,
            writable: true,
            used_as_color: false,
            used_as_filename: false,
            dynamic: false,
            nice_name: None,
            min: None,
            max: None,
            soft_min: None,
            soft_max: None,
            hidden: false,
            index_matters: None,
            number_of_children: None,
        }
    }

    /// True when `name` is this attribute's long or short name.
    pub fn is_named(&self, name: &str) -> bool {
        self.long == name || self.short == name
    }

    /// The label of an enum index.
    pub fn enum_name(&self, index: i64) -> Option<&str> {
        self.enum_names
            .iter()
            .find(|(i, _)| *i == index)
            .map(|(_, n)| n.as_str())
    }

    /// The index of an enum label.
    pub fn enum_index(&self, name: &str) -> Option<i64> {
        self.enum_names
            .iter()
            .find(|(_, n)| n == name)
            .map(|(i, _)| *i)
    }
}

/// One node type.
#[derive(Debug, Clone)]
pub struct NodeType {
    pub name: String,
    /// The type it derives from (`None` for `node`).
    pub parent: Option<String>,
    pub is_abstract: bool,
    /// The plug-in that registers it.
    pub plugin: Option<String>,
    /// The attributes this type introduces.
    pub attributes: Vec<AttrDef>,
}

/// The schema.
#[derive(Debug, Clone)]
pub struct Schema {
    types: Types,
    index: Cow<'static, Index>,
    /// The index of `node`, which unknown node types resolve through.
    node: Option<u32>,
    sources: Vec<String>,
}

/// Where a schema's node types live.
#[derive(Debug, Clone)]
enum Types {
    /// The shipped tables, each type made on first use.
    Builtin,
    /// A schema with user files merged in.
    Owned(Vec<NodeType>),
}

/// A file being merged: its name and text, to locate problems in it.
struct SourceText<'a> {
    name: Cow<'a, str>,
    text: &'a str,
}

impl SourceText<'_> {
    fn location_of_offset(&self, offset: usize) -> Location {
        let offset = offset.min(self.text.len());
        let before = &self.text.as_bytes()[..offset];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let col = match memchr::memrchr(b'\n', before) {
            Some(nl) => offset - nl,
            None => offset + 1,
        };
        let mut loc = Location::text(offset as u64, line as u32, col as u32);
        loc.source = Some(self.name.to_string());
        loc
    }

    /// Where `"key"` (a JSON object key) first appears after `after`, else the file start.
    fn location_of_key(&self, key: &str, after: usize) -> Location {
        let needle = format!("\"{key}\"");
        let start = after.min(self.text.len());
        let offset = self.text[start..]
            .find(&needle)
            .map(|i| start + i)
            .or_else(|| self.text.find(&needle))
            .unwrap_or(0);
        self.location_of_offset(offset)
    }

    fn offset_of_key(&self, key: &str) -> usize {
        self.text.find(&format!("\"{key}\"")).unwrap_or(0)
    }

    fn type_error(
        &self,
        type_name: &str,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> Error {
        Error::format_at(self.location_of_key(type_name, 0), expected, found)
    }

    fn attr_error(
        &self,
        type_name: &str,
        attr: &str,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> Error {
        let after = self.offset_of_key(type_name);
        let loc = match self.text[after.min(self.text.len())..].find(&format!("\"{attr}\"")) {
            Some(i) => self.location_of_offset(after + i),
            None => self.location_of_key(type_name, 0),
        };
        Error::format_at(loc, expected, found)
    }
}

/// What is wrong with an attribute entry: (expected, found).
type Problem = (&'static str, String);

/// An attribute entry as written -> its definition (the one conversion, for the shipped
/// tables and for user files alike).
fn attr_def(a: &AttrRaw<'_>) -> std::result::Result<AttrDef, Problem> {
    let mut def = AttrDef::new(a.long, a.short, a.type_name);
    if let Some(u) = a.unit {
        def.unit = UnitKind::parse(u)
            .ok_or_else(|| ("a unit of linear, angular or time", format!("{u:?}")))?;
    }
    def.multi = a.multi.unwrap_or(false);
    def.parent = a.parent.map(str::to_string);
    def.children = a.children.iter().map(|c| c.to_string()).collect();
    def.keyable = a.keyable.unwrap_or(false);
    def.storable = a.storable.unwrap_or(true);
    def.readable = a.readable.unwrap_or(true);
    def.writable = a.writable.unwrap_or(true);
    def.used_as_color = a.used_as_color.unwrap_or(false);
    def.used_as_filename = a.used_as_filename.unwrap_or(false);
    if !a.enum_names.is_empty() {
        let mut out = Vec::with_capacity(a.enum_names.len());
        for &(index, label) in a.enum_names {
            let i: i64 = index
                .parse()
                .map_err(|_| ("an enum index (decimal integer)", format!("{index:?}")))?;
            out.push((i, label.to_string()));
        }
        out.sort_by_key(|(i, _)| *i);
        def.enum_names = out;
    }
    def.default = match a.default {
        RawDefault::None => None,
        RawDefault::Bool(b) => Some(DefaultValue::Bool(b)),
        RawDefault::Number { int, float } => Some(match int {
            Some(i) if def.kind != AttrKind::Float => DefaultValue::Int(i),
            _ => DefaultValue::Float(float),
        }),
        RawDefault::Str(s) => Some(DefaultValue::String(s.to_string())),
    };
    Ok(def)
}

fn attr_from_json(src: &SourceText<'_>, owner: &str, a: &AttrJson) -> Result<AttrDef> {
    let default = a.raw_default();
    let children: Vec<&str> = a.children.iter().flatten().map(String::as_str).collect();
    let enum_names = a.enum_pairs();
    let raw = AttrRaw {
        long: &a.long,
        short: &a.short,
        type_name: &a.type_name,
        unit: a.unit.as_deref(),
        multi: a.multi,
        parent: a.parent.as_deref(),
        children: &children,
        default: default.unwrap_or(RawDefault::None),
        enum_names: &enum_names,
        keyable: a.keyable,
        storable: a.storable,
        readable: a.readable,
        writable: a.writable,
        used_as_color: a.used_as_color,
        used_as_filename: a.used_as_filename,
    };
    let def = attr_def(&raw)
        .map_err(|(expected, found)| src.attr_error(owner, &a.long, expected, found))?;
    match default {
        Ok(_) => Ok(def),
        Err(v) => Err(src.attr_error(
            owner,
            &a.long,
            "a default that is a boolean, number or string",
            v.to_string(),
        )),
    }
}

impl Schema {
    /// The shipped schema: static tables, nothing parsed (see the `builtin` module).
    pub fn builtin() -> &'static Schema {
        static BUILT: OnceLock<Schema> = OnceLock::new();
        BUILT.get_or_init(|| Schema::of(Types::Builtin, Cow::Borrowed(builtin::index())))
    }

    fn of(types: Types, index: Cow<'static, Index>) -> Schema {
        Schema {
            types,
            node: index.type_index("node"),
            index,
            sources: vec![BUILTIN_NAME.to_string()],
        }
    }

    /// The shipped schema with user files merged over it in order (see the schema README:
    /// new types are added, known ones have their keys replaced and attributes merged by
    /// long name). Problems are located in the offending file.
    pub fn with_user_files(paths: &[PathBuf]) -> Result<Schema> {
        let mut texts = Vec::with_capacity(paths.len());
        for p in paths {
            let bytes = std::fs::read(p).map_err(|e| Error::io(p.display().to_string(), e))?;
            let text = String::from_utf8(bytes).map_err(|e| {
                let off = e.utf8_error().valid_up_to();
                let mut loc = Location::at(off as u64);
                loc.source = Some(p.display().to_string());
                Error::format_at(loc, "UTF-8 JSON", "bytes that are not UTF-8")
            })?;
            texts.push((p.as_path(), text));
        }
        let mut sources: Vec<(Cow<'_, str>, &str)> = Vec::new();
        for (p, t) in &texts {
            sources.push((Cow::Owned(display(p)), t.as_str()));
        }
        Schema::merged(builtin::all_types(), true, &sources)
    }

    /// The shipped schema with schema documents given as text (name, JSON) merged over it.
    pub fn with_user_texts(docs: &[(&str, &str)]) -> Result<Schema> {
        let sources: Vec<(Cow<'_, str>, &str)> =
            docs.iter().map(|(n, t)| (Cow::Borrowed(*n), *t)).collect();
        Schema::merged(builtin::all_types(), true, &sources)
    }

    /// Schema documents merged in order over nothing, the first one named as the shipped
    /// file: the shipped JSON read at run time, the oracle of the static tables (tests).
    #[doc(hidden)]
    pub fn from_json_texts(docs: &[(&str, &str)]) -> Result<Schema> {
        let sources: Vec<(Cow<'_, str>, &str)> =
            docs.iter().map(|(n, t)| (Cow::Borrowed(*n), *t)).collect();
        Schema::merged(Vec::new(), false, &sources)
    }

    /// `sources` merged in order over `types` (the shipped ones when `over_builtin`), each
    /// checked after its merge.
    fn merged(
        mut types: Vec<NodeType>,
        over_builtin: bool,
        sources: &[(Cow<'_, str>, &str)],
    ) -> Result<Schema> {
        let mut by_name: HashMap<String, u32> = types
            .iter()
            .enumerate()
            .map(|(i, t)| (t.name.clone(), i as u32))
            .collect();
        let mut names = Vec::new();
        if over_builtin {
            names.push(BUILTIN_NAME.to_string());
        }
        for (name, text) in sources {
            let src = SourceText {
                name: name.clone(),
                text,
            };
            merge_file(&src, &mut types, &mut by_name)?;
            check(&src, &types, &by_name)?;
            names.push(name.to_string());
        }
        let index = Index::build(
            &types
                .iter()
                .map(|t| TypeNames {
                    name: &t.name,
                    parent: t.parent.as_deref(),
                    attributes: t
                        .attributes
                        .iter()
                        .map(|a| (a.long.as_str(), a.short.as_str()))
                        .collect(),
                })
                .collect::<Vec<_>>(),
        );
        let mut schema = Schema::of(Types::Owned(types), Cow::Owned(index));
        schema.sources = names;
        Ok(schema)
    }

    /// The files merged into this schema, shipped one first.
    pub fn sources(&self) -> &[String] {
        &self.sources
    }

    /// Type `i` (made on first use for the shipped tables).
    fn type_at(&self, i: u32) -> Option<&NodeType> {
        match &self.types {
            Types::Builtin => builtin::node_type(i),
            Types::Owned(v) => v.get(i as usize),
        }
    }

    /// True when the schema describes `node_type`.
    pub fn knows(&self, node_type: &str) -> bool {
        self.index.type_index(node_type).is_some()
    }

    /// A node type's entry.
    pub fn node_type(&self, node_type: &str) -> Option<&NodeType> {
        self.type_at(self.index.type_index(node_type)?)
    }

    /// Every node type, in file order.
    pub fn node_types(&self) -> impl Iterator<Item = &NodeType> {
        (0..self.index.type_count() as u32).filter_map(|i| self.type_at(i))
    }

    /// `node_type` and its ancestors, nearest first (empty for unknown types).
    pub fn type_chain(&self, node_type: &str) -> Vec<&str> {
        let mut out = Vec::new();
        let mut current = self.index.type_index(node_type);
        while let Some(i) = current {
            let Some(name) = self.index.type_names.get(i as usize) else {
                break;
            };
            if out.len() > self.index.type_count() {
                break;
            }
            out.push(name.as_ref());
            current = self.index.parent(i);
        }
        out
    }

    /// True when `node_type` is `base` or derives from it.
    pub fn is_a(&self, node_type: &str, base: &str) -> bool {
        node_type == base
            || match (
                self.index.type_index(node_type),
                self.index.type_index(base),
            ) {
                (Some(t), Some(b)) => self.index.in_chain(t, b),
                _ => false,
            }
    }

    fn slot(&self, node_type: &str, name: &str) -> Option<&AttrDef> {
        // Every node type derives from `node`, plug-in types included.
        let t = self.index.type_index(node_type).or(self.node)?;
        let (owner, a) = self.index.resolve(t, name)?;
        match &self.types {
            Types::Builtin => builtin::attribute(owner, a),
            Types::Owned(v) => v.get(owner as usize)?.attributes.get(a as usize),
        }
    }

    /// The attribute `name` of `node_type`: a long or short name found through the
    /// inheritance chain, or a child path (`"t.tx"`, `"uvst[0].uvsp"`, `".ktv[3].kv"`)
    /// whose last name must be a child (at any depth) of the names before it.
    pub fn attribute(&self, node_type: &str, name: &str) -> Option<&AttrDef> {
        let name = name.strip_prefix('.').unwrap_or(name);
        if !name.contains(['.', '[']) {
            return self.slot(node_type, name);
        }
        let mut previous: Option<&AttrDef> = None;
        for segment in name.split('.') {
            let base = segment.split('[').next().unwrap_or(segment);
            if base.is_empty() {
                return None;
            }
            let def = self.slot(node_type, base)?;
            if let Some(p) = previous {
                if !self.is_descendant(node_type, def, &p.long) {
                    return None;
                }
            }
            previous = Some(def);
        }
        previous
    }

    /// True when `def` lies under the compound `ancestor` (long name).
    fn is_descendant(&self, node_type: &str, def: &AttrDef, ancestor: &str) -> bool {
        let mut current = def.parent.as_deref();
        let mut steps = 0;
        while let Some(p) = current {
            if p == ancestor {
                return true;
            }
            steps += 1;
            if steps > 64 {
                return false;
            }
            current = self.slot(node_type, p).and_then(|d| d.parent.as_deref());
        }
        false
    }

    /// The children of a compound attribute of `node_type`, in order.
    pub fn children(&self, node_type: &str, def: &AttrDef) -> Vec<&AttrDef> {
        def.children
            .iter()
            .filter_map(|c| self.slot(node_type, c))
            .collect()
    }

    /// Every attribute `node_type` has, its own last (inherited first, in chain order).
    pub fn attributes(&self, node_type: &str) -> Vec<&AttrDef> {
        let mut out = Vec::new();
        for t in self.type_chain(node_type).into_iter().rev() {
            if let Some(nt) = self.node_type(t) {
                out.extend(nt.attributes.iter());
            }
        }
        out
    }
}

fn display(p: &Path) -> String {
    p.display().to_string()
}

fn merge_file(
    src: &SourceText<'_>,
    types: &mut Vec<NodeType>,
    by_name: &mut HashMap<String, u32>,
) -> Result<()> {
    let file: FileJson = serde_json::from_str(src.text).map_err(|e| {
        let mut loc = Location::text(0, e.line() as u32, e.column() as u32);
        loc.offset = offset_of_line_col(src.text, e.line(), e.column()) as u64;
        loc.source = Some(src.name.to_string());
        Error::format_at(loc, "a mayaio schema document (format 1)", e.to_string())
    })?;
    if file.format != 1 {
        return Err(Error::format_at(
            src.location_of_key("format", 0),
            "schema format 1",
            format!("format {}", file.format),
        ));
    }
    let _ = file.source;
    for (type_name, value) in file.types {
        let entry: TypeJson = serde_json::from_value(value).map_err(|e| {
            src.type_error(
                &type_name,
                "a node type entry (parent, abstract, plugin, attributes)",
                e.to_string(),
            )
        })?;
        let parent = match &entry.parent {
            None => None,
            Some(serde_json::Value::Null) => Some(None),
            Some(serde_json::Value::String(s)) => Some(Some(s.clone())),
            Some(other) => {
                return Err(src.type_error(
                    &type_name,
                    "a parent type name or null",
                    other.to_string(),
                ))
            }
        };
        let mut attributes = Vec::new();
        for a in entry.attributes.unwrap_or_default() {
            attributes.push(attr_from_json(src, &type_name, &a)?);
        }
        match by_name.get(&type_name).copied() {
            Some(i) => {
                let t = &mut types[i as usize];
                if let Some(p) = parent {
                    t.parent = p;
                }
                if let Some(a) = entry.is_abstract {
                    t.is_abstract = a;
                }
                if let Some(p) = entry.plugin {
                    t.plugin = Some(p);
                }
                for a in attributes {
                    match t.attributes.iter_mut().find(|x| x.long == a.long) {
                        Some(slot) => *slot = a,
                        None => t.attributes.push(a),
                    }
                }
            }
            None => {
                let Some(parent) = parent else {
                    return Err(src.type_error(
                        &type_name,
                        "\"parent\" for a new node type",
                        "no parent",
                    ));
                };
                let Some(is_abstract) = entry.is_abstract else {
                    return Err(src.type_error(
                        &type_name,
                        "\"abstract\" for a new node type",
                        "no abstract",
                    ));
                };
                if let Some(p) = &parent {
                    if !by_name.contains_key(p) {
                        return Err(src.type_error(
                            &type_name,
                            "a parent type known by then",
                            format!("unknown parent {p:?}"),
                        ));
                    }
                }
                by_name.insert(type_name.clone(), types.len() as u32);
                types.push(NodeType {
                    name: type_name,
                    parent,
                    is_abstract,
                    plugin: entry.plugin,
                    attributes,
                });
            }
        }
    }
    Ok(())
}

fn offset_of_line_col(text: &str, line: usize, col: usize) -> usize {
    let mut offset = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            return offset + col.saturating_sub(1).min(l.len());
        }
        offset += l.len();
    }
    text.len()
}

/// The checks the README names: parents exist without cycles, exactly one root, names
/// unique along each chain, compound links agree.
fn check(src: &SourceText<'_>, types: &[NodeType], by_name: &HashMap<String, u32>) -> Result<()> {
    for t in types {
        // Parents exist and there is no cycle.
        let mut seen = 0usize;
        let mut current = t.parent.as_deref();
        while let Some(p) = current {
            let Some(&pi) = by_name.get(p) else {
                return Err(src.type_error(
                    &t.name,
                    "a parent type that exists",
                    format!("unknown parent {p:?}"),
                ));
            };
            seen += 1;
            if seen > types.len() {
                return Err(src.type_error(&t.name, "a parent chain without cycles", "a cycle"));
            }
            current = types[pi as usize].parent.as_deref();
        }
        // Compound links agree inside the type.
        for a in &t.attributes {
            for c in &a.children {
                match t.attributes.iter().find(|x| &x.long == c) {
                    Some(child) if child.parent.as_deref() == Some(a.long.as_str()) => {}
                    Some(_) => {
                        return Err(src.attr_error(
                            &t.name,
                            c,
                            format!("child {c:?} to name {:?} as its parent", a.long),
                            "another parent",
                        ))
                    }
                    None => {
                        return Err(src.attr_error(
                            &t.name,
                            &a.long,
                            format!("child {c:?} declared on the same type"),
                            "no such attribute",
                        ))
                    }
                }
            }
            if let Some(p) = &a.parent {
                let ok = t
                    .attributes
                    .iter()
                    .find(|x| &x.long == p)
                    .is_some_and(|owner| owner.children.contains(&a.long));
                if !ok {
                    return Err(src.attr_error(
                        &t.name,
                        &a.long,
                        format!("parent {p:?} on the same type listing it as a child"),
                        "no such link",
                    ));
                }
            }
        }
    }
    // Names are unique along each chain.
    for t in types {
        let mut chain = Vec::new();
        let mut current = Some(t);
        while let Some(c) = current {
            chain.push(c);
            current = c
                .parent
                .as_ref()
                .and_then(|p| by_name.get(p))
                .and_then(|&i| types.get(i as usize));
            if chain.len() > types.len() {
                break;
            }
        }
        let mut seen: HashMap<&str, (&str, &str)> = HashMap::new();
        for owner in chain.iter().rev() {
            for a in &owner.attributes {
                let mut labels = vec![a.long.as_str()];
                if a.short != a.long {
                    labels.push(a.short.as_str());
                }
                for label in labels {
                    if let Some((o, l)) = seen.insert(label, (owner.name.as_str(), a.long.as_str()))
                    {
                        return Err(src.attr_error(
                            &owner.name,
                            &a.long,
                            format!("names unique along {}'s inheritance chain", t.name),
                            format!("{label:?} on {} repeats {o}.{l}", owner.name),
                        ));
                    }
                }
            }
        }
    }
    let roots = types.iter().filter(|t| t.parent.is_none()).count();
    if roots != 1 {
        return Err(Error::format_at(
            src.location_of_offset(0),
            "exactly one root type (node)",
            format!("{roots} types without a parent"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_resolves_through_the_chain() {
        let s = Schema::builtin();
        assert!(s.knows("joint") && s.knows("mesh") && !s.knows("noSuchType"));
        let tx = s.attribute("joint", "tx").unwrap();
        assert_eq!(
            (tx.long.as_str(), tx.unit),
            ("translateX", UnitKind::Linear)
        );
        assert_eq!(s.attribute("joint", "t.tx").unwrap().long, "translateX");
        assert!(s.attribute("joint", "r.tx").is_none());
        assert_eq!(
            s.attribute("mesh", "uvst[0].uvsp").unwrap().long,
            "uvSetPoints"
        );
        assert_eq!(
            s.attribute("mesh", ".uvst[0].uvsp[0:3]").unwrap().type_name,
            "float2"
        );
        let ro = s.attribute("transform", "rotateOrder").unwrap();
        assert_eq!(ro.enum_name(3), Some("xzy"));
        assert_eq!(ro.enum_index("zyx"), Some(5));
        assert_eq!(
            s.attribute("animCurveTA", "kv").unwrap().unit,
            UnitKind::Angular
        );
        assert!(s.is_a("joint", "dagNode") && !s.is_a("mesh", "transform"));
        assert_eq!(s.type_chain("joint")[..2], ["joint", "transform"]);
        assert_eq!(s.type_chain("joint").last(), Some(&"node"));
        // Unknown (plug-in) types still have node's attributes.
        assert_eq!(
            s.attribute("studioThing", "ihi").unwrap().long,
            "isHistoricallyInteresting"
        );
        assert!(s.attribute("studioThing", "tx").is_none());
        assert!(s.attribute("file", "ftn").unwrap().used_as_filename);
    }

    #[test]
    fn user_texts_merge_and_problems_are_located() {
        let doc = r#"{"format": 1, "source": "t", "types": {
            "studioCache": {"parent": "node", "abstract": false, "plugin": "studio",
              "attributes": [{"long": "cachePath", "short": "cp", "type": "string", "usedAsFilename": true}]},
            "mesh": {"attributes": [{"long": "displayRedColorChannel", "short": "drc", "type": "bool"}]}
        }}"#;
        let s = Schema::with_user_texts(&[("studio.json", doc)]).unwrap();
        assert!(s.attribute("studioCache", "cp").unwrap().used_as_filename);
        assert_eq!(s.attribute("mesh", "drc").unwrap().kind, AttrKind::Bool);
        assert_eq!(
            s.node_type("studioCache").unwrap().plugin.as_deref(),
            Some("studio")
        );

        let bad = r#"{"format": 1, "types": {"x": {"parent": "nope", "abstract": false}}}"#;
        let e = Schema::with_user_texts(&[("bad.json", bad)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("bad.json:1:") && e.contains("nope"), "{e}");
        let dup = r#"{"format": 1, "types": {"y": {"parent": "transform", "abstract": false,
            "attributes": [{"long": "myT", "short": "t", "type": "double"}]}}}"#;
        let e = Schema::with_user_texts(&[("dup.json", dup)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("dup.json:2:") && e.contains("repeats"), "{e}");
        let syntax = "{\"format\": 1,\n \"types\": {,}}";
        let e = Schema::with_user_texts(&[("syn.json", syntax)])
            .unwrap_err()
            .to_string();
        assert!(e.contains("syn.json:2:"), "{e}");
    }
}
