//! A new value from a user, typed by the attribute it is for: the words of a command line
//! (`1 2 3`, `xzy`, `on`, `3 a b c`), or the numbers, booleans and strings of a script,
//! resolved against the attribute's definition (the file's `addAttr`, the schema, the type
//! the file already writes, or a type given explicitly) into a typed [`Value`]. Anything
//! that does not fit (a count that is wrong for the type, `nan`, an enum label the
//! attribute does not have) is an error naming what was expected.
//!
//! Layer-independent: the layer renders the value (the .ma layer through
//! [`crate::ascii::value::write`]). Data types whose values are records rather than
//! numbers (polyFaces, nurbsCurve, mesh, componentList ...) are left to the layer's own
//! text syntax (`Typed::LayerText`).

use super::{
    AttrDef, AttrKind, Column, ColumnKind, Elements, EnumValue, Numbers, Numeric, NumericKind,
    Text, UnitKind, Value,
};
use crate::{Error, Result};

/// A new value for [`crate::scene::Scene::set_value`].
#[derive(Debug, Clone, PartialEq)]
pub enum ValueInput {
    /// A typed value (as [`crate::scene::Attr::value`] gives them), in the file's units:
    /// checked against the attribute and written as it is.
    Value(Value),
    /// What a user typed or a script passed, in order: resolved against the attribute.
    Items(Vec<InputItem>),
}

impl ValueInput {
    /// Command-line words (`["1", "2", "3"]`, `["xzy"]`).
    pub fn words<S: Into<String>>(words: impl IntoIterator<Item = S>) -> ValueInput {
        ValueInput::Items(
            words
                .into_iter()
                .map(|w| InputItem::Text(w.into()))
                .collect(),
        )
    }
}

/// One item of a [`ValueInput::Items`].
#[derive(Debug, Clone, PartialEq)]
pub enum InputItem {
    /// Text: a number (`1.5`, `-2`, `1e3`), a boolean (`on`, `yes`, `true`, `1`), an
    /// enum label, a string value, a record word of a data type (`f`, `mu`).
    Text(String),
    /// Bytes of a string in the file's code page, as they are.
    Bytes(Vec<u8>),
    Int(i64),
    Float(f64),
    Bool(bool),
}

impl InputItem {
    fn describe(&self) -> String {
        match self {
            InputItem::Text(t) => format!("'{t}'"),
            InputItem::Bytes(b) => format!("{} bytes", b.len()),
            InputItem::Int(i) => i.to_string(),
            InputItem::Float(f) => f.to_string(),
            InputItem::Bool(b) => b.to_string(),
        }
    }

    /// The item as a finite number (text parsed; booleans are not numbers here).
    fn number(&self) -> Result<f64> {
        let v = match self {
            InputItem::Int(i) => *i as f64,
            InputItem::Float(f) => *f,
            InputItem::Text(t) => t
                .trim()
                .parse::<f64>()
                .map_err(|_| bad(format!("'{t}' is not a number")))?,
            other => return Err(bad(format!("{} is not a number", other.describe()))),
        };
        if !v.is_finite() {
            return Err(bad(format!(
                "{} is not a finite number: Maya files cannot hold nan or inf",
                self.describe()
            )));
        }
        Ok(v)
    }

    fn integer(&self) -> Result<i64> {
        match self {
            InputItem::Int(i) => Ok(*i),
            InputItem::Text(t) => t
                .trim()
                .parse::<i64>()
                .map_err(|_| bad(format!("'{t}' is not an integer"))),
            InputItem::Float(f) if f.fract() == 0.0 && f.abs() < 9.0e15 => Ok(*f as i64),
            other => Err(bad(format!("{} is not an integer", other.describe()))),
        }
    }

    fn boolean(&self) -> Result<bool> {
        match self {
            InputItem::Bool(b) => Ok(*b),
            InputItem::Int(0) => Ok(false),
            InputItem::Int(1) => Ok(true),
            InputItem::Text(t) => match t.trim().to_ascii_lowercase().as_str() {
                "1" | "on" | "true" | "yes" => Ok(true),
                "0" | "off" | "false" | "no" => Ok(false),
                _ => Err(bad(format!(
                    "'{t}' is not a boolean (on/off, yes/no, true/false, 1/0)"
                ))),
            },
            other => Err(bad(format!("{} is not a boolean", other.describe()))),
        }
    }

    fn is_number(&self) -> bool {
        self.number().is_ok()
    }
}

fn bad(msg: String) -> Error {
    Error::Invalid(msg)
}

/// What a value is for: the attribute's type and what goes with it.
#[derive(Debug, Clone)]
pub(crate) struct Target<'a> {
    /// Maya's type name (`double3`, `enum`, `string`, `doubleArray` ...); None: nobody
    /// knows (numbers are written as given).
    pub type_name: Option<String>,
    /// The definition typing it (its enum labels, unit, children), if any.
    pub def: Option<&'a AttrDef>,
    /// The columns of one element (leaf attributes of a compound), when known.
    pub columns: Option<Vec<Column>>,
    /// The number of elements the plug names (`.vt[0:7]` is 8), None for one value.
    pub elements: Option<u64>,
    /// The unit of the numbers, and the factor that turns internal units into the file's
    /// (1 unless the numbers were given in internal units).
    pub unit: UnitKind,
    pub to_file: f64,
    /// The file's code page, for strings given as text.
    pub encoding: &'static encoding_rs::Encoding,
    /// True when element ranges are written with `-type` (as the file already does).
    pub typed_elements: bool,
}

/// The result of typing items.
pub(crate) enum Typed {
    Value(Value),
    /// A data type whose values are records in the layer's own syntax: the layer parses
    /// the items.
    LayerText,
}

/// Items left to the layer's own value syntax (records of a data type): words that read
/// as nan or inf there are refused, as every number is.
fn layer_text(items: &[InputItem]) -> Result<Typed> {
    for i in items {
        if let InputItem::Text(t) = i {
            if t.trim().parse::<f64>().is_ok_and(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "'{t}' is not a finite number: Maya files cannot hold nan or inf"
                )));
            }
        }
    }
    Ok(Typed::LayerText)
}

fn wrong_count(what: &str, want: usize, got: usize) -> Error {
    bad(format!(
        "{what} wants {want} value{}, got {got}",
        if want == 1 { "" } else { "s" }
    ))
}

/// Maya writes arrays with their count first; accept the values alone too. A count is
/// recognised only in text (a script's numbers are values).
fn strip_count(items: &[InputItem], per: usize) -> &[InputItem] {
    if let Some((InputItem::Text(first), rest)) = items.split_first() {
        let per = per.max(1);
        if first.trim().parse::<usize>().ok() == Some(rest.len() / per)
            && rest.len().is_multiple_of(per)
        {
            return rest;
        }
    }
    items
}

fn numbers(items: &[InputItem], scale: f64) -> Result<Vec<f64>> {
    items.iter().map(|i| Ok(i.number()? * scale)).collect()
}

impl Target<'_> {
    fn kind(&self) -> Option<AttrKind> {
        self.type_name.as_deref().map(AttrKind::of_type)
    }

    fn what(&self) -> &str {
        self.type_name.as_deref().unwrap_or("this attribute")
    }

    fn scale(&self) -> f64 {
        if self.unit == UnitKind::None {
            1.0
        } else {
            self.to_file
        }
    }

    fn text(&self, item: &InputItem) -> Result<Text> {
        match item {
            InputItem::Text(t) => {
                if t.contains('\0') {
                    return Err(bad("a string cannot hold a NUL character".into()));
                }
                Ok(Text::new(
                    self.encoding.encode(t).0.into_owned(),
                    self.encoding,
                ))
            }
            InputItem::Bytes(b) => Ok(Text::new(b.clone(), self.encoding)),
            other => Err(bad(format!(
                "a {} value is text, not {}",
                self.what(),
                other.describe()
            ))),
        }
    }

    fn enum_value(&self, item: &InputItem) -> Result<EnumValue> {
        let def = self.def;
        let label = |i: i64| def.and_then(|d| d.enum_name(i)).map(str::to_string);
        if let Ok(index) = item.integer() {
            return Ok(EnumValue {
                index,
                name: label(index),
            });
        }
        let InputItem::Text(word) = item else {
            return Err(bad(format!("{} is not an enum value", item.describe())));
        };
        match def.and_then(|d| d.enum_index(word.trim())) {
            Some(index) => Ok(EnumValue {
                index,
                name: Some(word.trim().to_string()),
            }),
            None => {
                let labels: Vec<&str> = def
                    .map(|d| d.enum_names.iter().map(|(_, n)| n.as_str()).collect())
                    .unwrap_or_default();
                Err(bad(if labels.is_empty() {
                    format!("'{word}' is not an index, and the enum's labels are unknown")
                } else {
                    format!(
                        "'{word}' is not one of the enum's labels ({})",
                        labels.join(", ")
                    )
                }))
            }
        }
    }

    fn one<'i>(&self, items: &'i [InputItem]) -> Result<&'i InputItem> {
        match items {
            [one] => Ok(one),
            _ => Err(wrong_count(self.what(), 1, items.len())),
        }
    }

    /// The columns of one element of a numeric attribute.
    fn element_columns(&self) -> Option<Vec<Column>> {
        if let Some(c) = &self.columns {
            return Some(c.clone());
        }
        let t = self.type_name.as_deref()?;
        if let Some(k) = NumericKind::parse(t) {
            return Some(
                (0..k.len())
                    .map(|i| Column {
                        name: i.to_string(),
                        kind: if k.is_int() {
                            ColumnKind::Int
                        } else {
                            ColumnKind::Float
                        },
                        unit: self.unit,
                    })
                    .collect(),
            );
        }
        let kind = match AttrKind::of_type(t) {
            AttrKind::Bool => ColumnKind::Bool,
            AttrKind::Int => ColumnKind::Int,
            AttrKind::Enum => ColumnKind::Enum,
            AttrKind::Float => ColumnKind::Float,
            _ => return None,
        };
        Some(vec![Column {
            name: self.def.map_or_else(|| "0".into(), |d| d.long.clone()),
            kind,
            unit: self.unit,
        }])
    }

    /// Several elements of a numeric attribute (`.vt[0:7]` with 24 numbers).
    fn elements(&self, items: &[InputItem], count: u64) -> Result<Value> {
        let cols = self.element_columns().ok_or_else(|| {
            bad(format!(
                "{} cannot be set over an index range (give one element)",
                self.what()
            ))
        })?;
        let width = cols.len().max(1);
        let want = (count as usize).saturating_mul(width);
        if items.len() != want {
            return Err(bad(format!(
                "{count} elements of {} want {want} values ({width} each), got {}",
                self.what(),
                items.len()
            )));
        }
        let all_int = cols.iter().all(|c| c.kind != ColumnKind::Float);
        let data = if all_int {
            let mut v = Vec::with_capacity(want);
            for (i, item) in items.iter().enumerate() {
                let col = &cols[i % width];
                v.push(match col.kind {
                    ColumnKind::Bool => i64::from(item.boolean()?),
                    ColumnKind::Enum => self.enum_value(item)?.index,
                    _ => item.integer()?,
                });
            }
            Numbers::Int(v)
        } else {
            let mut v = Vec::with_capacity(want);
            for (i, item) in items.iter().enumerate() {
                let col = &cols[i % width];
                v.push(match col.kind {
                    ColumnKind::Bool => f64::from(u8::from(item.boolean()?)),
                    ColumnKind::Float if col.unit != UnitKind::None => {
                        item.number()? * self.to_file
                    }
                    _ => item.number()?,
                });
            }
            Numbers::Float(v)
        };
        Ok(Value::Elements(Box::new(Elements {
            type_name: self.type_name.clone().unwrap_or_default(),
            typed: self.typed_elements && self.type_name.is_some(),
            ranges: Vec::new(),
            count: count as usize,
            width,
            columns: cols,
            data,
        })))
    }

    /// Types `items`.
    pub fn items(&self, items: &[InputItem]) -> Result<Typed> {
        if items.is_empty() {
            return Err(bad(format!("no value given for {}", self.what())));
        }
        // No Maya file can hold nan or inf, whatever the type (found by fuzzing: a type
        // nobody defines took `nan` as a record word and wrote it).
        if let Some(bad_item) = items
            .iter()
            .find(|i| matches!(i, InputItem::Float(f) if !f.is_finite()))
        {
            return Err(bad(format!(
                "{} is not a finite number: Maya files cannot hold nan or inf",
                bad_item.describe()
            )));
        }
        if let Some(n) = self.elements {
            if self
                .kind()
                .is_some_and(|k| k.is_numeric() || k == AttrKind::Compound)
                || self.columns.is_some()
            {
                return self.elements(items, n).map(Typed::Value);
            }
        }
        let type_name = self.type_name.as_deref().unwrap_or("");
        let scale = self.scale();
        let value = match self.kind() {
            Some(AttrKind::Bool) => Value::Bool(self.one(items)?.boolean()?),
            Some(AttrKind::Int) => Value::Int(self.one(items)?.integer()?),
            Some(AttrKind::Enum) => Value::Enum(self.enum_value(self.one(items)?)?),
            Some(AttrKind::Float) => Value::Float {
                value: self.one(items)?.number()? * scale,
                unit: self.unit,
            },
            Some(AttrKind::NumericCompound) => {
                let (kind, n) = match NumericKind::parse(type_name) {
                    Some(k) => (Some(k), k.len()),
                    // reflectance / spectrum compounds: three numbers.
                    None => (None, 3),
                };
                if items.len() != n {
                    return Err(wrong_count(type_name, n, items.len()));
                }
                match kind {
                    Some(kind) => {
                        let mut values = [0.0; 4];
                        for (slot, item) in values.iter_mut().zip(items) {
                            *slot = if kind.is_int() {
                                item.integer()? as f64
                            } else {
                                item.number()? * scale
                            };
                        }
                        Value::Numeric(Numeric {
                            kind,
                            values,
                            unit: self.unit,
                        })
                    }
                    None => Value::Untyped(numbers(items, scale)?),
                }
            }
            Some(AttrKind::String) => Value::String(self.text(self.one(items)?)?),
            Some(AttrKind::Matrix) => {
                if items.len() == 16 {
                    let mut m = [0.0; 16];
                    for (slot, item) in m.iter_mut().zip(items) {
                        *slot = item.number()?;
                    }
                    Value::Matrix(Box::new(m))
                } else {
                    // `"xform" ...` (37 values): the layer's matrix syntax.
                    return layer_text(items);
                }
            }
            Some(AttrKind::Data) => match type_name {
                "doubleArray" => Value::DoubleArray(numbers(strip_count(items, 1), 1.0)?),
                "floatArray" => Value::FloatArray(
                    numbers(strip_count(items, 1), 1.0)?
                        .into_iter()
                        .map(|v| v as f32)
                        .collect(),
                ),
                "Int32Array" | "int32Array" => Value::Int32Array(
                    strip_count(items, 1)
                        .iter()
                        .map(|i| {
                            let v = i.integer()?;
                            i32::try_from(v)
                                .map_err(|_| bad(format!("{v} is not a 32-bit integer")))
                        })
                        .collect::<Result<_>>()?,
                ),
                "Int64Array" | "int64Array" => Value::Int64Array(
                    strip_count(items, 1)
                        .iter()
                        .map(InputItem::integer)
                        .collect::<Result<_>>()?,
                ),
                "pointArray" | "vectorArray" | "matrixArray" => {
                    let per = match type_name {
                        "pointArray" => 4,
                        "vectorArray" => 3,
                        _ => 16,
                    };
                    let values = strip_count(items, per);
                    if !values.len().is_multiple_of(per) {
                        return Err(bad(format!(
                            "a {type_name} wants {per} numbers per element, got {}",
                            values.len()
                        )));
                    }
                    let v = numbers(values, 1.0)?;
                    match per {
                        4 => Value::PointArray(v),
                        3 => Value::VectorArray(v),
                        _ => Value::MatrixArray(v),
                    }
                }
                "stringArray" => {
                    let values = match items.split_first() {
                        Some((InputItem::Text(first), rest))
                            if first.trim().parse::<usize>().ok() == Some(rest.len()) =>
                        {
                            rest
                        }
                        _ => items,
                    };
                    Value::StringArray(values.iter().map(|i| self.text(i)).collect::<Result<_>>()?)
                }
                _ => return layer_text(items),
            },
            Some(AttrKind::Compound) => match self.element_columns() {
                Some(cols) if cols.len() == items.len() => Value::Untyped(numbers(items, 1.0)?),
                Some(cols) => return Err(wrong_count(type_name, cols.len(), items.len())),
                None => return layer_text(items),
            },
            // Message, generic, or nobody knows: numbers as given, else one string.
            Some(AttrKind::Message | AttrKind::Generic) | None => {
                if items.iter().all(InputItem::is_number) {
                    Value::Untyped(numbers(items, 1.0)?)
                } else if let [one @ (InputItem::Text(_) | InputItem::Bytes(_))] = items {
                    Value::String(self.text(one)?)
                } else {
                    return Err(bad(
                        "the attribute's type is unknown: give its type (for example string \
                         or double3)"
                            .into(),
                    ));
                }
            }
        };
        Ok(Typed::Value(value))
    }

    /// Checks a typed value against the attribute (its type, its count of elements).
    pub fn check(&self, v: Value) -> Result<Value> {
        if let Some(t) = self.type_name.as_deref() {
            let same = v.type_name() == t
                || matches!(
                    (AttrKind::of_type(t), &v),
                    (AttrKind::Float, Value::Float { .. })
                        | (AttrKind::Int, Value::Int(_))
                        | (AttrKind::Bool, Value::Bool(_))
                        | (AttrKind::Enum, Value::Enum(_) | Value::Int(_))
                        | (AttrKind::Matrix, Value::Matrix(_) | Value::Xform(_))
                        | (_, Value::Elements(_) | Value::Untyped(_))
                );
            if !same {
                return Err(bad(format!(
                    "a {} value cannot be set on a {t} attribute",
                    v.type_name()
                )));
            }
        }
        let finite = v.numbers().is_none_or(|n| n.iter().all(|x| x.is_finite()));
        if !finite {
            return Err(bad(
                "the value holds nan or inf, which Maya files cannot hold".into(),
            ));
        }
        Ok(match v {
            Value::Int(i) if self.kind() == Some(AttrKind::Enum) => Value::Enum(EnumValue {
                index: i,
                name: self.def.and_then(|d| d.enum_name(i)).map(str::to_string),
            }),
            v => v,
        })
    }
}
