//! Decoding one setAttr statement: flags, plug and value.
//!
//! The value's type comes, in order, from `-type`, from the type of the chunk before
//! (continuation chunks of a big array drop `-type`: [`DecodeContext::inherited_type`]),
//! from the attribute's definition (the file's `addAttr` first, then the schema). Untyped
//! numbers on an attribute nobody defines come back as [`Value::Untyped`] with
//! [`SetAttr::unknown_attribute`] set: their meaning is never guessed.

use std::borrow::Cow;
use std::collections::HashMap;

use super::cursor::{err, Cursor, DResult, DecodeError, Next};
use super::data;
use super::plug::PlugPath;
use super::refedits;
use super::{
    AttrDef, AttrKind, Column, ColumnKind, Elements, EnumValue, Numbers, Numeric, NumericKind,
    Opaque, Sparse, Text, UnitKind, Value, Xform,
};
use crate::ascii::command::Command;
use crate::ascii::schema::Schema;
use crate::ascii::Statement;
use crate::units::Units;
use crate::Result;

/// The file's own attribute definitions (`addAttr`) of the node a statement acts on.
pub trait DynamicAttrs {
    /// The definition named `name` (long or short), if the node has one.
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>>;
}

/// No dynamic attributes.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoDynamicAttrs;

impl DynamicAttrs for NoDynamicAttrs {
    fn attribute(&self, _: &str) -> Option<Cow<'_, AttrDef>> {
        None
    }
}

impl DynamicAttrs for [AttrDef] {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self.iter().find(|d| d.is_named(name)).map(Cow::Borrowed)
    }
}

impl DynamicAttrs for Vec<AttrDef> {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self.as_slice().attribute(name)
    }
}

/// A map from long and/or short names.
impl DynamicAttrs for HashMap<String, AttrDef> {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self.get(name)
            .or_else(|| self.values().find(|d| d.is_named(name)))
            .map(Cow::Borrowed)
    }
}

/// A closure returning owned definitions.
impl<F: Fn(&str) -> Option<AttrDef>> DynamicAttrs for F {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self(name).map(Cow::Owned)
    }
}

/// What decoding needs besides the statement.
#[derive(Clone, Copy)]
pub struct DecodeContext<'a> {
    /// The type of the node the statement acts on (`None`: unknown, e.g. a `select -ne`
    /// of a node from a reference).
    pub node_type: Option<&'a str>,
    pub schema: &'a Schema,
    pub dynamic: &'a dyn DynamicAttrs,
    /// The file's `currentUnit` at this statement.
    pub units: &'a Units,
    /// The `-type` of the previous chunk of the same attribute, for continuation chunks.
    pub inherited_type: Option<&'a str>,
    /// The code page of strings; `None`: the statement's document's (UTF-8 for bytes).
    pub encoding: Option<&'static encoding_rs::Encoding>,
}

impl std::fmt::Debug for DecodeContext<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DecodeContext")
            .field("node_type", &self.node_type)
            .field("units", &self.units)
            .field("inherited_type", &self.inherited_type)
            .finish()
    }
}

static NO_DYNAMIC: NoDynamicAttrs = NoDynamicAttrs;

impl<'a> DecodeContext<'a> {
    /// A context with the given schema and units, no node type, no dynamic attributes.
    pub fn new(schema: &'a Schema, units: &'a Units) -> Self {
        DecodeContext {
            node_type: None,
            schema,
            dynamic: &NO_DYNAMIC,
            units,
            inherited_type: None,
            encoding: None,
        }
    }

    pub fn with_node_type(mut self, node_type: Option<&'a str>) -> Self {
        self.node_type = node_type;
        self
    }

    pub fn with_dynamic(mut self, dynamic: &'a dyn DynamicAttrs) -> Self {
        self.dynamic = dynamic;
        self
    }

    pub fn with_inherited_type(mut self, t: Option<&'a str>) -> Self {
        self.inherited_type = t;
        self
    }

    pub fn with_encoding(mut self, e: &'static encoding_rs::Encoding) -> Self {
        self.encoding = Some(e);
        self
    }

    /// The definition of a plug's attribute: dynamic first, then the schema.
    pub fn resolve(&self, plug: &PlugPath) -> Option<Cow<'a, AttrDef>> {
        let leaf = plug.leaf();
        if let Some(d) = self.dynamic.attribute(leaf) {
            return Some(d);
        }
        let node_type = self.node_type.unwrap_or("node");
        if plug.segments.len() <= 1 {
            return self.schema.attribute(node_type, leaf).map(Cow::Borrowed);
        }
        self.schema
            .attribute(node_type, &plug.names())
            .map(Cow::Borrowed)
    }
}

/// Where a value's type came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TypeSource {
    /// `-type` in the statement.
    Explicit,
    /// The previous chunk's `-type`.
    Inherited,
    /// The file's `addAttr`.
    Dynamic,
    /// The schema.
    Schema,
    /// Nobody: the value is [`Value::Untyped`] or absent.
    None,
}

/// A decoded setAttr statement.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SetAttr {
    pub plug: PlugPath,
    /// `-s`: the multi's size.
    pub size: Option<u64>,
    /// The value's type: `-type`, inherited, or the attribute definition's.
    pub type_name: Option<String>,
    pub type_source: TypeSource,
    pub value: Option<Value>,
    /// `-k on/off`.
    pub keyable: Option<bool>,
    /// `-l on/off`.
    pub lock: Option<bool>,
    /// `-cb on/off`.
    pub channel_box: Option<bool>,
    /// `-av`.
    pub altered: bool,
    /// `-ch N` (capacity hint: Maya writes the face-vertex count of polyFaces chunks).
    pub capacity_hint: Option<u64>,
    /// `-ca on/off`.
    pub caching: Option<bool>,
    /// `-c`.
    pub clamp: bool,
    /// Flags setAttr does not have, as written (kept, never interpreted).
    pub unknown_flags: Vec<String>,
    /// True when neither the schema nor the file defines the attribute.
    pub unknown_attribute: bool,
    /// Long name of the resolved attribute.
    pub attribute: Option<String>,
    /// True when the attribute is the file's own (`addAttr`).
    pub dynamic: bool,
}

impl SetAttr {
    /// The value in internal units (cm, radians, seconds).
    pub fn internal_value(&self, units: &Units) -> Option<Value> {
        self.value.as_ref().map(|v| v.to_internal(units))
    }
}

/// Decodes a setAttr statement of a document.
pub fn decode_set_attr(stmt: &Statement<'_>, ctx: &DecodeContext<'_>) -> Result<SetAttr> {
    let mut ctx = *ctx;
    if ctx.encoding.is_none() {
        ctx.encoding = Some(stmt.document().encoding());
    }
    let text = stmt.text();
    decode_text(text, &ctx)
        .map_err(|e| crate::Error::format_at(stmt.location_of(e.offset), e.expected, e.found))
}

/// Decodes setAttr statement text (command word to `;`); errors are located by byte offset
/// in `text`, line and column counted from its start.
pub fn decode_set_attr_bytes(text: &[u8], ctx: &DecodeContext<'_>) -> Result<SetAttr> {
    decode_text(text, ctx).map_err(|e| {
        let (line, col) = crate::ascii::document::line_col(text, e.offset);
        crate::Error::format_at(
            crate::Location::text(e.offset as u64, line, col),
            e.expected,
            e.found,
        )
    })
}

fn decode_text(text: &[u8], ctx: &DecodeContext<'_>) -> std::result::Result<SetAttr, DecodeError> {
    let mut c = Cursor::new(text, 0);
    let (at, word) = c.word("setAttr")?;
    if word != b"setAttr" {
        return err(
            at,
            "a setAttr statement",
            crate::error::describe_bytes(word),
        );
    }
    let mut out = SetAttr {
        plug: PlugPath {
            node: None,
            segments: Vec::new(),
        },
        size: None,
        type_name: None,
        type_source: TypeSource::None,
        value: None,
        keyable: None,
        lock: None,
        channel_box: None,
        altered: false,
        capacity_hint: None,
        caching: None,
        clamp: false,
        unknown_flags: Vec::new(),
        unknown_attribute: false,
        attribute: None,
        dynamic: false,
    };
    let mut explicit_type: Option<String> = None;
    let mut plug = None;
    // Flags and the plug, up to the first value.
    loop {
        if c.peek_flag().is_some() {
            flag(&mut c, &mut out, &mut explicit_type)?;
            continue;
        }
        match c.peek() {
            Next::End | Next::Semicolon => break,
            _ if plug.is_some() => break,
            Next::String | Next::Bare | Next::Paren => {
                let (start, _, s) = c.string("the attribute (\".attr\")", true)?;
                let s = String::from_utf8_lossy(&s).into_owned();
                let p = PlugPath::parse(&s)
                    .or_else(|e| err(start + 1 + e.offset, e.expected, e.found))?;
                plug = Some((start, p));
            }
            _ => {
                let found = c.describe_next();
                return err(c.pos, "the attribute (\".attr\")", found);
            }
        }
    }
    let Some((plug_at, plug)) = plug else {
        let found = c.describe_next();
        return err(c.pos, "the attribute (\".attr\")", found);
    };
    out.plug = plug;
    let value_start = c.pos;
    let def = ctx.resolve(&out.plug);
    if let Some(d) = &def {
        out.attribute = Some(d.long.clone());
        out.dynamic = d.dynamic;
    }
    let encoding = ctx.encoding.unwrap_or(encoding_rs::UTF_8);

    // Values, then any flags written after them (MEL allows it); a late -type means the
    // values must be read again with it.
    let has_values = !c.at_values_end();
    let mut value = None;
    if has_values {
        value = Some(decode_value(
            &mut c,
            &out,
            def.as_deref(),
            explicit_type.as_deref(),
            ctx,
            encoding,
            plug_at,
        )?);
    }
    let before_late = explicit_type.clone();
    while c.peek_flag().is_some() {
        let flag_at = c.pos;
        flag(&mut c, &mut out, &mut explicit_type)?;
        if explicit_type != before_late && has_values {
            let mut again = Cursor::new(text, value_start);
            again.end = flag_at;
            value = Some(decode_value(
                &mut again,
                &out,
                def.as_deref(),
                explicit_type.as_deref(),
                ctx,
                encoding,
                plug_at,
            )?);
            again.skip_space();
            if again.pos < flag_at {
                let found = again.describe_next();
                return err(again.pos, "no more values", found);
            }
        }
        if !c.at_values_end() {
            let found = c.describe_next();
            return err(c.pos, "a flag or ';' after the values", found);
        }
    }
    c.finish()?;
    // What the type is and where it came from.
    let (type_name, source) = match (explicit_type, ctx.inherited_type, &def) {
        (Some(t), _, _) => (Some(t), TypeSource::Explicit),
        (None, Some(t), _) if has_values => (Some(t.to_string()), TypeSource::Inherited),
        (None, _, Some(d)) => (
            Some(d.type_name.clone()),
            if d.dynamic {
                TypeSource::Dynamic
            } else {
                TypeSource::Schema
            },
        ),
        _ => (None, TypeSource::None),
    };
    out.type_name = type_name;
    out.type_source = source;
    out.unknown_attribute = def.is_none();
    out.value = value;
    Ok(out)
}

/// The bytes of a setAttr statement's plug token (quotes included), without parsing it.
pub fn peek_plug_token(text: &[u8]) -> Option<&[u8]> {
    let mut c = Cursor::new(text, 0);
    c.word("setAttr").ok()?;
    loop {
        if let Some(name) = c.peek_flag() {
            c.bareword();
            let arity = Command::SetAttr.flag(name).map_or(0, |s| s.arity);
            for _ in 0..arity {
                c.skip_token().ok()?;
            }
            continue;
        }
        let (_, raw, _) = c.string("the attribute", true).ok()?;
        return Some(raw);
    }
}

/// The plug of a setAttr statement, read without decoding its value (`None` when the
/// statement has none or it does not parse).
pub fn peek_plug(text: &[u8]) -> Option<PlugPath> {
    let mut c = Cursor::new(text, 0);
    c.word("setAttr").ok()?;
    loop {
        if let Some(name) = c.peek_flag() {
            c.bareword();
            let arity = Command::SetAttr.flag(name).map_or(0, |s| s.arity);
            for _ in 0..arity {
                c.skip_token().ok()?;
            }
            continue;
        }
        let (_, _, s) = c.string("the attribute", true).ok()?;
        return PlugPath::parse(&String::from_utf8_lossy(&s)).ok();
    }
}

fn flag(c: &mut Cursor<'_>, out: &mut SetAttr, explicit_type: &mut Option<String>) -> DResult<()> {
    let (at, w) = c.word("a flag")?;
    let name = &w[1..];
    let Some(spec) = Command::SetAttr.flag(name) else {
        out.unknown_flags
            .push(String::from_utf8_lossy(name).into_owned());
        return Ok(());
    };
    match spec.short {
        "typ" => {
            let (_, _, t) = c.string("a type name", true)?;
            *explicit_type = Some(String::from_utf8_lossy(&t).into_owned());
        }
        "s" => {
            let n = c.i64("a size")?;
            out.size =
                Some(u64::try_from(n).or_else(|_| err(at, "a non-negative size", n.to_string()))?);
        }
        "ch" => {
            let n = c.i64("a capacity hint")?;
            out.capacity_hint = Some(
                u64::try_from(n)
                    .or_else(|_| err(at, "a non-negative capacity hint", n.to_string()))?,
            );
        }
        "k" => out.keyable = Some(c.bool("on or off")?),
        "l" => out.lock = Some(c.bool("on or off")?),
        "cb" => out.channel_box = Some(c.bool("on or off")?),
        "ca" => out.caching = Some(c.bool("on or off")?),
        "av" => out.altered = true,
        "c" => out.clamp = true,
        _ => {
            for _ in 0..spec.arity {
                c.skip_token()?;
            }
        }
    }
    Ok(())
}

/// Decodes the values at the cursor.
fn decode_value(
    c: &mut Cursor<'_>,
    out: &SetAttr,
    def: Option<&AttrDef>,
    explicit_type: Option<&str>,
    ctx: &DecodeContext<'_>,
    encoding: &'static encoding_rs::Encoding,
    plug_at: usize,
) -> DResult<Value> {
    let plug = &out.plug;
    let count = if plug.has_range() {
        match plug.element_count() {
            Some(n) => Some(n),
            None => {
                return err(
                    plug_at,
                    "a plug without [*] when values are given",
                    plug.to_string(),
                )
            }
        }
    } else {
        None
    };
    let type_name = explicit_type.or(ctx.inherited_type);
    if let Some(t) = type_name {
        let typed = explicit_type.is_some();
        return typed_values(c, t, count, def, plug, typed, ctx, encoding);
    }
    let Some(def) = def else {
        return untyped(c);
    };
    if count.is_none() {
        if let Some(v) = scalar(c, def)? {
            return Ok(v);
        }
    }
    match def.kind {
        k if k.is_numeric() || k == AttrKind::Compound => match columns(def, ctx) {
            // `.wl[0:421].w`: a range of elements whose leaf is itself a multi, written
            // sparse: per element a count, then (index, values) pairs.
            Some(cols)
                if def.multi
                    && count.is_some()
                    && plug.segments.last().is_some_and(|s| s.indices.is_empty()) =>
            {
                sparse_elements(c, &def.type_name, cols, count.unwrap_or(0), plug)
            }
            Some(cols) if def.long == "colorSetPoints" => {
                let cols = color_set_columns(c, cols, count.unwrap_or(1));
                numeric_elements(c, &def.type_name, cols, count, plug, false, def)
            }
            Some(cols) => numeric_elements(c, &def.type_name, cols, count, plug, false, def),
            None => untyped(c),
        },
        AttrKind::Message | AttrKind::Generic => untyped(c),
        _ => typed_values(
            c,
            &def.type_name,
            count,
            Some(def),
            plug,
            false,
            ctx,
            encoding,
        ),
    }
}

/// One untyped scalar (the common `setAttr ".tx" 5;`), without building columns.
fn scalar(c: &mut Cursor<'_>, def: &AttrDef) -> DResult<Option<Value>> {
    let v = match def.kind {
        AttrKind::Bool => Value::Bool(c.bool("a boolean (yes/no)")?),
        AttrKind::Int => Value::Int(c.i64("an integer")?),
        AttrKind::Enum => {
            let index = c.i64("an enum index")?;
            Value::Enum(EnumValue {
                index,
                name: def.enum_name(index).map(str::to_string),
            })
        }
        AttrKind::Float => Value::Float {
            value: c.f64("a number")?,
            unit: def.unit,
        },
        _ => return Ok(None),
    };
    if !c.at_values_end() {
        let found = c.describe_next();
        return err(
            c.pos,
            format!("the end of the value (one {})", def.type_name),
            found,
        );
    }
    Ok(Some(v))
}

/// The numbers of one element of `def`, leaf by leaf (None when a leaf is not numeric).
fn columns(def: &AttrDef, ctx: &DecodeContext<'_>) -> Option<Vec<Column>> {
    let mut out = Vec::new();
    leaf_columns(def, ctx, &mut out, 0)?;
    Some(out)
}

fn column_kind(kind: AttrKind) -> ColumnKind {
    match kind {
        AttrKind::Bool => ColumnKind::Bool,
        AttrKind::Int => ColumnKind::Int,
        AttrKind::Enum => ColumnKind::Enum,
        _ => ColumnKind::Float,
    }
}

fn leaf_columns(
    def: &AttrDef,
    ctx: &DecodeContext<'_>,
    out: &mut Vec<Column>,
    depth: usize,
) -> Option<()> {
    if depth > 8 || out.len() > 64 {
        return None;
    }
    match def.kind {
        AttrKind::Bool | AttrKind::Int | AttrKind::Enum | AttrKind::Float => out.push(Column {
            name: def.long.clone(),
            kind: column_kind(def.kind),
            unit: def.unit,
        }),
        AttrKind::NumericCompound | AttrKind::Compound => {
            let kids: Vec<Cow<'_, AttrDef>> = def
                .children
                .iter()
                .filter_map(|name| {
                    ctx.dynamic
                        .attribute(name)
                        .map(|d| Cow::Owned(d.into_owned()))
                        .or_else(|| {
                            ctx.schema
                                .attribute(ctx.node_type.unwrap_or("node"), name)
                                .map(Cow::Borrowed)
                        })
                })
                .collect();
            let full = kids.len() == def.children.len() && !kids.is_empty();
            if full {
                for k in kids {
                    if k.multi {
                        return None;
                    }
                    leaf_columns(&k, ctx, out, depth + 1)?;
                }
            } else {
                // No children known: a numeric compound still has its type's width.
                let kind = NumericKind::parse(&def.type_name)?;
                for i in 0..kind.len() {
                    out.push(Column {
                        name: i.to_string(),
                        kind: if kind.is_int() {
                            ColumnKind::Int
                        } else {
                            ColumnKind::Float
                        },
                        unit: def.unit,
                    });
                }
            }
        }
        _ => return None,
    }
    Some(())
}

fn untyped(c: &mut Cursor<'_>) -> DResult<Value> {
    let start = c.pos;
    let mut v = Vec::new();
    while !c.at_values_end() {
        let save = c.pos;
        if c.peek() == Next::Bare {
            if let Some((_, w)) = c.bareword() {
                if let Some(x) = super::cursor::parse_number(w) {
                    v.push(x);
                    continue;
                }
                if let Some(b) = crate::ascii::text::parse_bool(w) {
                    v.push(if b { 1.0 } else { 0.0 });
                    continue;
                }
            }
        }
        // Not a number: keep the whole value as bytes.
        c.pos = save;
        while !c.at_values_end() {
            c.skip_token()?;
        }
        return Ok(Value::Opaque(Box::new(Opaque {
            type_name: String::new(),
            raw: raw_between(c, start),
        })));
    }
    Ok(Value::Untyped(v))
}

fn raw_between(c: &Cursor<'_>, start: usize) -> Vec<u8> {
    let s = &c.text[start.min(c.pos)..c.pos];
    let trimmed_end = s
        .iter()
        .rposition(|b| !b.is_ascii_whitespace())
        .map_or(0, |i| i + 1);
    let trimmed_start = s
        .iter()
        .position(|b| !b.is_ascii_whitespace())
        .unwrap_or(trimmed_end);
    s[trimmed_start..trimmed_end].to_vec()
}

fn sparse_elements(
    c: &mut Cursor<'_>,
    type_name: &str,
    cols: Vec<Column>,
    n: u64,
    plug: &PlugPath,
) -> DResult<Value> {
    let width = cols.len();
    if n > (c.end.saturating_sub(c.pos) as u64) / 2 + 1 {
        return err(c.pos, format!("{n} elements"), "fewer bytes than that");
    }
    let mut counts = Vec::with_capacity(n as usize);
    let mut indices = Vec::new();
    let mut values = Vec::new();
    for _ in 0..n {
        let k = c.count("the number of entries of an element", 2 * (width + 1))?;
        counts.push(k as u32);
        for _ in 0..k {
            let at = c.pos;
            let i = c.i64("an entry index")?;
            indices.push(
                u64::try_from(i)
                    .or_else(|_| err(at, "a non-negative entry index", i.to_string()))?,
            );
            for col in &cols {
                values.push(match col.kind {
                    ColumnKind::Bool => f64::from(u8::from(c.bool("a boolean")?)),
                    _ => c.f64("a number")?,
                });
            }
        }
    }
    if !c.at_values_end() {
        let found = c.describe_next();
        return err(
            c.pos,
            format!("the end of the values ({n} sparse elements)"),
            found,
        );
    }
    let ranges = plug
        .segments
        .iter()
        .rev()
        .find_map(|s| s.index().filter(|i| i.is_range()).and_then(|i| i.bounds()))
        .map_or_else(Vec::new, |b| vec![b]);
    Ok(Value::Sparse(Box::new(Sparse {
        type_name: type_name.to_string(),
        ranges,
        counts,
        indices,
        width,
        columns: cols,
        values,
    })))
}

/// Colour set points carry only the channels of the set's representation (`.rprt`: 1
/// alpha, 3 RGB, 4 RGBA), which another statement sets; the number of values per element
/// tells which.
fn color_set_columns(c: &Cursor<'_>, cols: Vec<Column>, n: u64) -> Vec<Column> {
    if cols.len() != 4 || n == 0 {
        return cols;
    }
    let mut probe = c.clone();
    let mut values = 0u64;
    while !probe.at_values_end() && probe.bareword().is_some() {
        values += 1;
    }
    match values.is_multiple_of(n).then(|| values / n) {
        Some(1) => cols.into_iter().skip(3).collect(),
        Some(3) => cols.into_iter().take(3).collect(),
        _ => cols,
    }
}

/// Reads `width * count` numbers into elements (or one value when the plug has no range).
fn numeric_elements(
    c: &mut Cursor<'_>,
    type_name: &str,
    cols: Vec<Column>,
    count: Option<u64>,
    plug: &PlugPath,
    typed: bool,
    def: &AttrDef,
) -> DResult<Value> {
    let width = cols.len();
    let start = c.pos;
    let n = count.unwrap_or(1);
    // Each number takes at least two bytes (a digit and a separator).
    let room = (c.end.saturating_sub(c.pos)) / 2 + 1;
    let total = n.saturating_mul(width as u64);
    if total > room as u64 {
        return err(
            start,
            format!("{total} values ({width} for each of {n} elements)"),
            "fewer bytes than that",
        );
    }
    let total = total as usize;
    let all_int = cols.iter().all(|k| k.kind != ColumnKind::Float);
    let data = if all_int {
        let mut v = Vec::with_capacity(total);
        for i in 0..total {
            let col = &cols[i % width];
            let x = match col.kind {
                ColumnKind::Bool => i64::from(c.bool("a boolean (yes/no)")?),
                _ => c.i64("an integer")?,
            };
            v.push(x);
        }
        Numbers::Int(v)
    } else {
        let mut v = Vec::with_capacity(total);
        for i in 0..total {
            let col = &cols[i % width];
            let x = match col.kind {
                ColumnKind::Bool => f64::from(u8::from(c.bool("a boolean (yes/no)")?)),
                _ => c.f64("a number")?,
            };
            v.push(x);
        }
        Numbers::Float(v)
    };
    if !c.at_values_end() {
        let found = c.describe_next();
        return err(
            c.pos,
            format!("the end of the values ({total} = {n} x {width} given)"),
            found,
        );
    }
    if count.is_none() {
        // One value.
        if let (1, Some(col)) = (width, cols.first()) {
            let x = data.get(0).unwrap_or(0.0);
            return Ok(match col.kind {
                ColumnKind::Bool => Value::Bool(x != 0.0),
                ColumnKind::Int => Value::Int(x as i64),
                ColumnKind::Enum => Value::Enum(EnumValue {
                    index: x as i64,
                    name: def.enum_name(x as i64).map(str::to_string),
                }),
                ColumnKind::Float => Value::Float {
                    value: x,
                    unit: col.unit,
                },
            });
        }
        if let Some(kind) = NumericKind::parse(type_name).filter(|k| k.len() == width) {
            let mut values = [0.0; 4];
            for (i, slot) in values.iter_mut().enumerate().take(width) {
                *slot = data.get(i).unwrap_or(0.0);
            }
            let unit = cols.first().map_or(UnitKind::None, |k| k.unit);
            return Ok(Value::Numeric(Numeric { kind, values, unit }));
        }
    }
    let ranges = match plug.last_index().and_then(|i| i.bounds()) {
        Some(b) => vec![b],
        None => Vec::new(),
    };
    Ok(Value::Elements(Box::new(Elements {
        type_name: type_name.to_string(),
        typed,
        ranges,
        count: n as usize,
        width,
        columns: cols,
        data,
    })))
}

/// Decodes values of a named type, `count` elements when the plug has a range.
#[allow(clippy::too_many_arguments)]
fn typed_values(
    c: &mut Cursor<'_>,
    type_name: &str,
    count: Option<u64>,
    def: Option<&AttrDef>,
    plug: &PlugPath,
    typed: bool,
    ctx: &DecodeContext<'_>,
    encoding: &'static encoding_rs::Encoding,
) -> DResult<Value> {
    // Numeric types: contiguous elements.
    if let Some(kind) = NumericKind::parse(type_name) {
        let unit = def.map_or(UnitKind::None, |d| d.unit);
        let child_cols = def
            .and_then(|d| columns(d, ctx))
            .filter(|c| c.len() == kind.len());
        let cols = child_cols.unwrap_or_else(|| {
            (0..kind.len())
                .map(|i| Column {
                    name: i.to_string(),
                    kind: if kind.is_int() {
                        ColumnKind::Int
                    } else {
                        ColumnKind::Float
                    },
                    unit,
                })
                .collect()
        });
        let fallback = AttrDef::new("", "", type_name);
        return numeric_elements(
            c,
            type_name,
            cols,
            count,
            plug,
            typed,
            def.unwrap_or(&fallback),
        );
    }
    let scalar = AttrKind::of_type(type_name);
    if matches!(
        scalar,
        AttrKind::Bool | AttrKind::Int | AttrKind::Enum | AttrKind::Float
    ) {
        let mut d = def
            .cloned()
            .unwrap_or_else(|| AttrDef::new("", "", type_name));
        d.kind = scalar;
        if let Some(u) = UnitKind::of_type(type_name) {
            d.unit = u;
        }
        let cols = vec![Column {
            name: d.long.clone(),
            kind: column_kind(scalar),
            unit: d.unit,
        }];
        return numeric_elements(c, type_name, cols, count, plug, typed, &d);
    }
    // Types that set one value per statement whatever the plug says.
    match type_name {
        "polyFaces" => return Ok(Value::PolyFaces(Box::new(data::poly_faces(c)?))),
        "dataReferenceEdits" => {
            return Ok(Value::ReferenceEdits(Box::new(refedits::reference_edits(
                c, encoding,
            )?)))
        }
        "sceneEdits" => {
            return Ok(Value::SceneEdits(Box::new(refedits::scene_edits(
                c, encoding,
            )?)))
        }
        _ => {}
    }
    let n = count.unwrap_or(1);
    if count.is_some() && n > (c.end.saturating_sub(c.pos) as u64) / 2 + 1 {
        return err(c.pos, format!("{n} values"), "fewer bytes than that");
    }
    let mut list = Vec::with_capacity(if count.is_some() { n as usize } else { 1 });
    for _ in 0..n {
        let v = one_typed(c, type_name, encoding)?;
        let opaque = v.is_opaque();
        list.push(v);
        if opaque {
            break;
        }
    }
    if !c.at_values_end() {
        let found = c.describe_next();
        return err(c.pos, format!("the end of the {type_name} value"), found);
    }
    if count.is_none() || list.len() == 1 && matches!(list.first(), Some(Value::Opaque(_))) {
        return Ok(list.pop().unwrap_or(Value::List(Vec::new())));
    }
    Ok(Value::List(list))
}

fn numbers_n(c: &mut Cursor<'_>, n: usize, what: &str) -> DResult<Vec<f64>> {
    let mut v = Vec::with_capacity(n);
    for _ in 0..n {
        v.push(c.f64(what)?);
    }
    Ok(v)
}

fn text_value(c: &mut Cursor<'_>, encoding: &'static encoding_rs::Encoding) -> DResult<Text> {
    let (_, _, s) = c.string("a string", false)?;
    Ok(Text::new(s.into_owned(), encoding))
}

/// One value of a data or string type.
fn one_typed(
    c: &mut Cursor<'_>,
    type_name: &str,
    encoding: &'static encoding_rs::Encoding,
) -> DResult<Value> {
    Ok(match type_name {
        "string" => Value::String(text_value(c, encoding)?),
        "matrix" | "fltMatrix" => matrix(c)?,
        "Int32Array" | "int32Array" => {
            let n = c.count("an element count", 2)?;
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                let at = c.pos;
                let x = c.i64("an integer")?;
                v.push(i32::try_from(x).or_else(|_| err(at, "a 32-bit integer", x.to_string()))?);
            }
            Value::Int32Array(v)
        }
        "Int64Array" | "int64Array" => {
            let n = c.count("an element count", 2)?;
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                v.push(c.i64("an integer")?);
            }
            Value::Int64Array(v)
        }
        "doubleArray" => {
            let n = c.count("an element count", 2)?;
            Value::DoubleArray(numbers_n(c, n, "a number")?)
        }
        "floatArray" => {
            let n = c.count("an element count", 2)?;
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                v.push(c.f64("a number")? as f32);
            }
            Value::FloatArray(v)
        }
        "pointArray" => {
            let n = c.count("a point count", 8)?;
            Value::PointArray(numbers_n(c, 4 * n, "a point coordinate (x y z w)")?)
        }
        "vectorArray" => {
            let n = c.count("a vector count", 6)?;
            Value::VectorArray(numbers_n(c, 3 * n, "a vector coordinate")?)
        }
        "matrixArray" => {
            let n = c.count("a matrix count", 32)?;
            Value::MatrixArray(numbers_n(c, 16 * n, "a matrix value")?)
        }
        "stringArray" => {
            let n = c.count("a string count", 2)?;
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                v.push(text_value(c, encoding)?);
            }
            Value::StringArray(v)
        }
        "componentList" => Value::ComponentList(data::component_list(c)?),
        "attributeAlias" => Value::AttributeAlias(data::attribute_alias(c, encoding)?),
        "nurbsCurve" => Value::NurbsCurve(Box::new(data::nurbs_curve(c)?)),
        "nurbsSurface" => Value::NurbsSurface(Box::new(data::nurbs_surface(c)?)),
        "nurbsTrimface" => Value::NurbsTrimface(Box::new(data::nurbs_trimface(c)?)),
        "mesh" => Value::Mesh(Box::new(data::mesh_data(c)?)),
        "lattice" => Value::Lattice(Box::new(data::lattice(c)?)),
        "dataPolyComponent" => Value::DataPolyComponent(Box::new(data::poly_component(c)?)),
        "sphere" => Value::Sphere(c.f64("a radius")?),
        "cone" => Value::Cone {
            angle: c.f64("a cone angle")?,
            cap: c.f64("a cone cap")?,
        },
        "reflectanceRGB" | "spectrumRGB" => {
            let v = [
                c.f64("a red value")?,
                c.f64("a green value")?,
                c.f64("a blue value")?,
            ];
            if type_name == "reflectanceRGB" {
                Value::ReflectanceRgb(v)
            } else {
                Value::SpectrumRgb(v)
            }
        }
        other => {
            // Plug-in and unknown data types: the bytes, as written.
            let start = c.pos;
            while !c.at_values_end() {
                c.skip_token()?;
            }
            Value::Opaque(Box::new(Opaque {
                type_name: other.to_string(),
                raw: raw_between(c, start),
            }))
        }
    })
}

fn matrix(c: &mut Cursor<'_>) -> DResult<Value> {
    if c.peek() == Next::String {
        let (at, _, s) = c.string("\"xform\"", false)?;
        if &*s != b"xform" {
            return err(
                at,
                "16 numbers or \"xform\"",
                crate::error::describe_bytes(&s),
            );
        }
        let v = |c: &mut Cursor<'_>| -> DResult<[f64; 3]> {
            Ok([c.f64("a number")?, c.f64("a number")?, c.f64("a number")?])
        };
        let q = |c: &mut Cursor<'_>| -> DResult<[f64; 4]> {
            Ok([
                c.f64("a number")?,
                c.f64("a number")?,
                c.f64("a number")?,
                c.f64("a number")?,
            ])
        };
        let scale = v(c)?;
        let rotate = v(c)?;
        let rotate_order = c.i64("a rotate order (0 to 5)")?;
        let translate = v(c)?;
        let shear = v(c)?;
        let scale_pivot = v(c)?;
        let scale_pivot_translate = v(c)?;
        let rotate_pivot = v(c)?;
        let rotate_pivot_translate = v(c)?;
        let rotate_orient = q(c)?;
        let joint_orient = q(c)?;
        let inverse_parent_scale = v(c)?;
        let compensate_for_parent_scale = c.bool("the compensateForParentScale flag (yes/no)")?;
        return Ok(Value::Xform(Box::new(Xform {
            scale,
            rotate,
            rotate_order,
            translate,
            shear,
            scale_pivot,
            scale_pivot_translate,
            rotate_pivot,
            rotate_pivot_translate,
            rotate_orient,
            joint_orient,
            inverse_parent_scale,
            compensate_for_parent_scale,
        })));
    }
    let mut m = [0.0; 16];
    for slot in m.iter_mut() {
        *slot = c.f64("a matrix value (16 numbers)")?;
    }
    Ok(Value::Matrix(Box::new(m)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ctx_for<'a>(schema: &'a Schema, units: &'a Units, node_type: &'a str) -> DecodeContext<'a> {
        DecodeContext::new(schema, units).with_node_type(Some(node_type))
    }

    fn dec(text: &str, node_type: &str) -> SetAttr {
        let units = Units::default();
        let ctx = ctx_for(Schema::builtin(), &units, node_type);
        decode_set_attr_bytes(text.as_bytes(), &ctx).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    #[test]
    fn scalars_and_compounds_from_the_schema() {
        let s = dec("setAttr \".tx\" 5;", "transform");
        assert_eq!(
            s.value,
            Some(Value::Float {
                value: 5.0,
                unit: UnitKind::Linear
            })
        );
        assert_eq!(s.attribute.as_deref(), Some("translateX"));
        assert_eq!(s.type_source, TypeSource::Schema);
        let s = dec("setAttr \".ro\" 3;", "joint");
        assert_eq!(
            s.value,
            Some(Value::Enum(EnumValue {
                index: 3,
                name: Some("xzy".into())
            }))
        );
        let s = dec("setAttr -k off \".v\" no;", "transform");
        assert_eq!(
            (s.value, s.keyable),
            (Some(Value::Bool(false)), Some(false))
        );
        let s = dec("setAttr \".t\" -type \"double3\" 1 2 3 ;", "transform");
        match s.value {
            Some(Value::Numeric(n)) => {
                assert_eq!(
                    (n.kind, n.as_slice(), n.unit),
                    (NumericKind::Double3, &[1.0, 2.0, 3.0][..], UnitKind::Linear)
                );
            }
            other => panic!("{other:?}"),
        }
        let s = dec("setAttr -s 2 \".ktv[0:1]\"  1 0.5 24 1;", "animCurveTL");
        let Some(Value::Elements(e)) = s.value else {
            panic!()
        };
        assert_eq!((e.count, e.width, e.ranges.clone()), (2, 2, vec![(0, 1)]));
        assert_eq!(e.columns[0].unit, UnitKind::Time);
        assert_eq!(e.columns[1].unit, UnitKind::Linear);
        assert_eq!(e.data, Numbers::Float(vec![1.0, 0.5, 24.0, 1.0]));
        assert_eq!(s.size, Some(2));
        let s = dec("setAttr \".ed[0:1]\" 0 1 0 1 2 1;", "mesh");
        let Some(Value::Elements(e)) = s.value else {
            panic!()
        };
        assert_eq!(e.data, Numbers::Int(vec![0, 1, 0, 1, 2, 1]));
    }

    #[test]
    fn unknown_attributes_are_not_guessed() {
        let s = dec("setAttr \".zzq\" 1 2 yes;", "transform");
        assert!(s.unknown_attribute);
        assert_eq!(s.value, Some(Value::Untyped(vec![1.0, 2.0, 1.0])));
        let s = dec("setAttr \".zzq\" -type \"double3\" 1 2 3;", "transform");
        assert!(s.unknown_attribute);
        assert!(matches!(s.value, Some(Value::Numeric(_))));
        let s = dec("setAttr \".zzq[0:2]\" 4 5 6;", "transform");
        assert_eq!(s.value, Some(Value::Untyped(vec![4.0, 5.0, 6.0])));
        // Continuation chunks inherit the type.
        let units = Units::default();
        let ctx =
            ctx_for(Schema::builtin(), &units, "myPlugin").with_inherited_type(Some("float2"));
        let s = decode_set_attr_bytes(b"setAttr \".zz[2:3]\" 1 2 3 4;", &ctx).unwrap();
        assert_eq!(s.type_source, TypeSource::Inherited);
        assert!(matches!(s.value, Some(Value::Elements(ref e)) if e.count == 2 && e.width == 2));
    }

    #[test]
    fn errors_are_located() {
        let units = Units::default();
        let ctx = ctx_for(Schema::builtin(), &units, "transform");
        let e = decode_set_attr_bytes(b"setAttr \".t\" -type \"double3\" 1 x 3;", &ctx)
            .unwrap_err()
            .to_string();
        assert!(e.contains("1:32"), "{e}");
        let e = decode_set_attr_bytes(b"setAttr \".t\" -type \"double3\" 1 2 3 4;", &ctx)
            .unwrap_err()
            .to_string();
        assert!(e.contains("1:36"), "{e}");
        assert!(decode_set_attr_bytes(b"setAttr -k on;", &ctx).is_err());
        assert!(decode_set_attr_bytes(b"setAttr \".vt[5:1]\" 1;", &ctx).is_err());
        let e = decode_set_attr_bytes(b"setAttr \".v[0:999999999]\" 1;", &ctx)
            .unwrap_err()
            .to_string();
        assert!(e.contains("fewer bytes"), "{e}");
    }
}
