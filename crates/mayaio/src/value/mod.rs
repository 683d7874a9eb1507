//! Typed attribute values, independent of the file layer that stores them: what an
//! attribute holds once decoded (a `setAttr` statement of a .ma file or an attribute chunk
//! of a .mb file), and the decoded record of one assignment ([`SetAttr`]).
//!
//! - [`plug`]: plug paths with indices and ranges (`.uvst[0].uvsp[0:249]`);
//! - [`attr`]: what decoding needs ([`DecodeContext`]: the schema, the file's `addAttr`
//!   definitions, units, code page) and what it gives ([`SetAttr`]);
//! - [`data`]: the data types (polyFaces, nurbsCurve/Surface/Trimface, mesh, lattice,
//!   componentList, attributeAlias, dataPolyComponent ...); [`refedits`]: the reference
//!   edit records of `dataReferenceEdits` and `sceneEdits`;
//! - [`merge`]: an attribute written in pieces (big arrays in chunks), joined.
//!
//! The .ma layer decodes these from text and renders them back
//! ([`crate::ascii::value`]). Numbers keep the file's units (what `currentUnit` said);
//! [`Value::to_internal`] gives centimetres, radians and seconds. Bulk data is contiguous
//! (`Vec<f64>`, `Vec<i32>` ...).

pub mod attr;
pub mod data;
pub mod input;
pub(crate) mod matrix;
pub mod merge;
pub mod plug;
pub mod refedits;
pub mod script;
mod text;

pub use crate::schema::{AttrDef, AttrKind, UnitKind};
pub use attr::{link_children, DecodeContext, DynamicAttrs, NoDynamicAttrs, SetAttr, TypeSource};
pub use data::{
    AttributeAlias, Component, ComponentList, Lattice, MeshData, NurbsCurve, NurbsSurface,
    NurbsTrimface, PolyComponentData, PolyFaces, TrimBoundary, TrimEdge,
};
pub use input::{InputItem, ValueInput};
pub use plug::{Index, PlugError, PlugPath, Segment};
pub use refedits::{EditArg, RefEdit, RefEditKind, ReferenceEdits, SceneEdit, SceneEdits};
pub use text::Text;

use crate::units::Units;
use matrix::{quaternion, rotation, RotateOrder, Transformation};

/// The numeric compound types.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum NumericKind {
    Short2,
    Short3,
    Long2,
    Long3,
    Float2,
    Float3,
    Double2,
    Double3,
    Double4,
}

impl NumericKind {
    pub fn parse(type_name: &str) -> Option<NumericKind> {
        Some(match type_name {
            "short2" => NumericKind::Short2,
            "short3" => NumericKind::Short3,
            "long2" => NumericKind::Long2,
            "long3" => NumericKind::Long3,
            "float2" => NumericKind::Float2,
            "float3" => NumericKind::Float3,
            "double2" => NumericKind::Double2,
            "double3" => NumericKind::Double3,
            "double4" => NumericKind::Double4,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            NumericKind::Short2 => "short2",
            NumericKind::Short3 => "short3",
            NumericKind::Long2 => "long2",
            NumericKind::Long3 => "long3",
            NumericKind::Float2 => "float2",
            NumericKind::Float3 => "float3",
            NumericKind::Double2 => "double2",
            NumericKind::Double3 => "double3",
            NumericKind::Double4 => "double4",
        }
    }

    /// How many numbers.
    #[allow(clippy::len_without_is_empty)] // a numeric kind always has 2 to 4 numbers
    pub fn len(self) -> usize {
        match self {
            NumericKind::Short2
            | NumericKind::Long2
            | NumericKind::Float2
            | NumericKind::Double2 => 2,
            NumericKind::Double4 => 4,
            _ => 3,
        }
    }

    /// True for the integer kinds (`short2` ... `long3`).
    pub fn is_int(self) -> bool {
        matches!(
            self,
            NumericKind::Short2 | NumericKind::Short3 | NumericKind::Long2 | NumericKind::Long3
        )
    }
}

/// A numeric compound value (`double3`, `float2`, `long3` ...), in the file's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Numeric {
    pub kind: NumericKind,
    /// The first [`NumericKind::len`] entries are the values (only those are serialized).
    pub values: [f64; 4],
    pub unit: UnitKind,
}

/// Serialized as `{kind, values, unit}` with only the numbers the compound holds.
impl serde::Serialize for Numeric {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("Numeric", 3)?;
        st.serialize_field("kind", &self.kind)?;
        st.serialize_field("values", self.as_slice())?;
        st.serialize_field("unit", &self.unit)?;
        st.end()
    }
}

impl Numeric {
    pub fn as_slice(&self) -> &[f64] {
        &self.values[..self.kind.len()]
    }
}

/// An enum value: the index as written and its label when the definition has one.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct EnumValue {
    pub index: i64,
    pub name: Option<String>,
}

/// A transformation written as `-type "matrix" "xform" ...` (37 values).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Xform {
    pub scale: [f64; 3],
    /// In radians (the values are Maya's internal units, whatever `currentUnit` says).
    pub rotate: [f64; 3],
    /// 0 xyz, 1 yzx, 2 zxy, 3 xzy, 4 yxz, 5 zyx.
    pub rotate_order: i64,
    pub translate: [f64; 3],
    /// xy, xz, yz.
    pub shear: [f64; 3],
    pub scale_pivot: [f64; 3],
    pub scale_pivot_translate: [f64; 3],
    pub rotate_pivot: [f64; 3],
    pub rotate_pivot_translate: [f64; 3],
    /// Quaternion x y z w.
    pub rotate_orient: [f64; 4],
    /// Quaternion x y z w.
    pub joint_orient: [f64; 4],
    pub inverse_parent_scale: [f64; 3],
    pub compensate_for_parent_scale: bool,
}

impl Xform {
    /// The 37 values in file order.
    pub fn to_values(&self) -> Vec<f64> {
        let mut v = Vec::with_capacity(37);
        v.extend_from_slice(&self.scale);
        v.extend_from_slice(&self.rotate);
        v.push(self.rotate_order as f64);
        for a in [
            &self.translate,
            &self.shear,
            &self.scale_pivot,
            &self.scale_pivot_translate,
            &self.rotate_pivot,
            &self.rotate_pivot_translate,
        ] {
            v.extend_from_slice(a);
        }
        v.extend_from_slice(&self.rotate_orient);
        v.extend_from_slice(&self.joint_orient);
        v.extend_from_slice(&self.inverse_parent_scale);
        v.push(if self.compensate_for_parent_scale {
            1.0
        } else {
            0.0
        });
        v
    }

    /// The local matrix (row vectors, Maya's convention `p' = p M`, translation in the last
    /// row): `Sp^-1 S Sh Sp Spt Rp^-1 Ro R Jo Rp Rpt T`, where `Ro` and `Jo` are the
    /// orientation quaternions and `R` the Euler rotation in `rotate_order`.
    pub fn to_matrix(&self) -> [f64; 16] {
        let order = RotateOrder::from_code(self.rotate_order).unwrap_or(RotateOrder::Xyz);
        let m = Transformation {
            scale_pivot: self.scale_pivot,
            scale: self.scale,
            shear: self.shear,
            scale_pivot_translate: self.scale_pivot_translate,
            rotate_pivot: self.rotate_pivot,
            orient: quaternion(self.rotate_orient),
            rotate: rotation(self.rotate, order),
            after_rotate: Some(quaternion(self.joint_orient)),
            rotate_pivot_translate: self.rotate_pivot_translate,
            translate: self.translate,
        }
        .matrix();
        std::array::from_fn(|i| m[i / 4][i % 4])
    }
}

/// The numbers of a multi-element range, contiguous.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum Numbers {
    /// Every column is integral (bool, int, enum).
    Int(Vec<i64>),
    Float(Vec<f64>),
}

impl Numbers {
    pub fn len(&self) -> usize {
        match self {
            Numbers::Int(v) => v.len(),
            Numbers::Float(v) => v.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Value `i` as a double.
    pub fn get(&self, i: usize) -> Option<f64> {
        match self {
            Numbers::Int(v) => v.get(i).map(|&x| x as f64),
            Numbers::Float(v) => v.get(i).copied(),
        }
    }

    /// Every value as doubles (a copy for integer data).
    pub fn to_f64(&self) -> Vec<f64> {
        match self {
            Numbers::Int(v) => v.iter().map(|&x| x as f64).collect(),
            Numbers::Float(v) => v.clone(),
        }
    }

    fn extend(&mut self, other: &Numbers) {
        match (self, other) {
            (Numbers::Int(a), Numbers::Int(b)) => a.extend_from_slice(b),
            (Numbers::Float(a), Numbers::Float(b)) => a.extend_from_slice(b),
            (a, b) => {
                let mut f = a.to_f64();
                f.extend(b.to_f64());
                *a = Numbers::Float(f);
            }
        }
    }
}

/// What one number of an element means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ColumnKind {
    Bool,
    Int,
    Enum,
    Float,
}

/// One number of an element: the leaf attribute it sets, its kind and unit.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Column {
    /// Long name of the leaf attribute (`vrtx`, `keyTime` ...), or the element type's
    /// position (`0`, `1` ...) when the definition has no children.
    pub name: String,
    pub kind: ColumnKind,
    pub unit: UnitKind,
}

/// The elements a statement with an index range sets (`.vt[0:7]`, `.ktv[0:5]`,
/// `.uvst[0].uvsp[0:249]`), `width` numbers each, back to back.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Elements {
    /// The element type (`float3`, `long3`, `compound`, `double`, `enum` ...).
    pub type_name: String,
    /// True when written with `-type`.
    pub typed: bool,
    /// The ranges of the plug's last index, in file order (several after concatenating
    /// chunks); a plug with ranges on several segments covers their product (see
    /// [`PlugPath::expand`]).
    pub ranges: Vec<(u64, u64)>,
    pub count: usize,
    pub width: usize,
    pub columns: Vec<Column>,
    pub data: Numbers,
}

impl Elements {
    /// The element indices, in order (from [`Elements::ranges`]).
    pub fn indices(&self) -> impl Iterator<Item = u64> + '_ {
        self.ranges.iter().flat_map(|&(a, b)| a..=b)
    }

    /// Element `i`'s numbers as doubles.
    pub fn element(&self, i: usize) -> Option<Vec<f64>> {
        (i < self.count).then(|| {
            (0..self.width)
                .filter_map(|k| self.data.get(i * self.width + k))
                .collect()
        })
    }

    /// Appends another chunk of the same attribute.
    pub fn append(&mut self, other: &Elements) {
        self.ranges.extend_from_slice(&other.ranges);
        self.count += other.count;
        self.data.extend(&other.data);
    }
}

/// A range of elements whose leaf attribute is itself a multi, written sparse
/// (`setAttr ".wl[0:421].w" 1 0 1 ...`: skin weights per vertex): per element a count of
/// entries, each an index and `width` numbers.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Sparse {
    pub type_name: String,
    /// The ranges of the ranged index (the outer multi's elements).
    pub ranges: Vec<(u64, u64)>,
    /// Entries per element.
    pub counts: Vec<u32>,
    /// Each entry's index in the inner multi.
    pub indices: Vec<u64>,
    pub width: usize,
    pub columns: Vec<Column>,
    /// `width` numbers per entry.
    pub values: Vec<f64>,
}

/// A value that is kept as bytes: plug-in data types and unknown payloads.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Opaque {
    pub type_name: String,
    /// The value's bytes as written (from its first token to before the `;`).
    #[serde(skip)]
    pub raw: Vec<u8>,
}

/// A decoded attribute value.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "type", content = "value", rename_all = "camelCase")]
pub enum Value {
    Bool(bool),
    /// `byte`, `char`, `short`, `long`.
    Int(i64),
    /// `float`, `double`, `doubleLinear`, `doubleAngle`, `time` ...: in the file's unit.
    Float {
        value: f64,
        unit: UnitKind,
    },
    Enum(EnumValue),
    String(Text),
    Numeric(Numeric),
    /// 16 values, row by row.
    Matrix(Box<[f64; 16]>),
    Xform(Box<Xform>),
    Int32Array(Vec<i32>),
    Int64Array(Vec<i64>),
    DoubleArray(Vec<f64>),
    FloatArray(Vec<f32>),
    /// x y z w per point.
    PointArray(Vec<f64>),
    /// x y z per vector.
    VectorArray(Vec<f64>),
    StringArray(Vec<Text>),
    /// 16 values per matrix.
    MatrixArray(Vec<f64>),
    ComponentList(ComponentList),
    AttributeAlias(AttributeAlias),
    NurbsCurve(Box<NurbsCurve>),
    NurbsSurface(Box<NurbsSurface>),
    NurbsTrimface(Box<NurbsTrimface>),
    PolyFaces(Box<PolyFaces>),
    Mesh(Box<MeshData>),
    Lattice(Box<Lattice>),
    DataPolyComponent(Box<PolyComponentData>),
    ReferenceEdits(Box<ReferenceEdits>),
    SceneEdits(Box<SceneEdits>),
    Sphere(f64),
    Cone {
        angle: f64,
        cap: f64,
    },
    ReflectanceRgb([f64; 3]),
    SpectrumRgb([f64; 3]),
    /// Several numeric elements of a multi (`.vt[0:7]`).
    Elements(Box<Elements>),
    /// Sparse entries of a range of multi elements (`.wl[0:421].w`).
    Sparse(Box<Sparse>),
    /// Several non-numeric elements (`.fn[0:1] -type "string" "a" "b"`).
    List(Vec<Value>),
    /// Numbers for an attribute nobody defines (booleans as 1/0): meaning unknown.
    Untyped(Vec<f64>),
    Opaque(Box<Opaque>),
}

impl Value {
    /// The Maya type name of the value (`double3`, `polyFaces`, `string` ...).
    pub fn type_name(&self) -> &str {
        match self {
            Value::Bool(_) => "bool",
            Value::Int(_) => "long",
            Value::Float { .. } => "double",
            Value::Enum(_) => "enum",
            Value::String(_) => "string",
            Value::Numeric(n) => n.kind.name(),
            Value::Matrix(_) | Value::Xform(_) => "matrix",
            Value::Int32Array(_) => "Int32Array",
            Value::Int64Array(_) => "Int64Array",
            Value::DoubleArray(_) => "doubleArray",
            Value::FloatArray(_) => "floatArray",
            Value::PointArray(_) => "pointArray",
            Value::VectorArray(_) => "vectorArray",
            Value::StringArray(_) => "stringArray",
            Value::MatrixArray(_) => "matrixArray",
            Value::ComponentList(_) => "componentList",
            Value::AttributeAlias(_) => "attributeAlias",
            Value::NurbsCurve(_) => "nurbsCurve",
            Value::NurbsSurface(_) => "nurbsSurface",
            Value::NurbsTrimface(_) => "nurbsTrimface",
            Value::PolyFaces(_) => "polyFaces",
            Value::Mesh(_) => "mesh",
            Value::Lattice(_) => "lattice",
            Value::DataPolyComponent(_) => "dataPolyComponent",
            Value::ReferenceEdits(_) => "dataReferenceEdits",
            Value::SceneEdits(_) => "sceneEdits",
            Value::Sphere(_) => "sphere",
            Value::Cone { .. } => "cone",
            Value::ReflectanceRgb(_) => "reflectanceRGB",
            Value::SpectrumRgb(_) => "spectrumRGB",
            Value::Elements(e) => &e.type_name,
            Value::Sparse(e) => &e.type_name,
            Value::List(v) => v.first().map_or("list", Value::type_name),
            Value::Untyped(_) => "untyped",
            Value::Opaque(o) => &o.type_name,
        }
    }

    /// True for plug-in and unknown payloads kept as bytes.
    pub fn is_opaque(&self) -> bool {
        matches!(self, Value::Opaque(_))
    }

    /// The value as a double, for scalar numbers (bool as 1/0, enum as its index).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Value::Bool(b) => Some(if *b { 1.0 } else { 0.0 }),
            Value::Int(i) => Some(*i as f64),
            Value::Float { value, .. } => Some(*value),
            Value::Enum(e) => Some(e.index as f64),
            Value::Sphere(r) => Some(*r),
            Value::Untyped(v) if v.len() == 1 => v.first().copied(),
            _ => None,
        }
    }

    /// The numbers of a scalar, numeric compound or element range, as doubles.
    pub fn numbers(&self) -> Option<Vec<f64>> {
        match self {
            Value::Numeric(n) => Some(n.as_slice().to_vec()),
            Value::Elements(e) => Some(e.data.to_f64()),
            Value::Untyped(v) => Some(v.clone()),
            Value::Matrix(m) => Some(m.to_vec()),
            Value::ReflectanceRgb(c) | Value::SpectrumRgb(c) => Some(c.to_vec()),
            Value::DoubleArray(v) => Some(v.clone()),
            other => other.as_f64().map(|v| vec![v]),
        }
    }

    /// The text of a string value.
    pub fn as_str(&self) -> Option<std::borrow::Cow<'_, str>> {
        match self {
            Value::String(t) => Some(t.text()),
            _ => None,
        }
    }

    /// The same value with every unit-bearing number in internal units (cm, radians,
    /// seconds) instead of the file's `units`. Values without units come back unchanged.
    pub fn to_internal(&self, units: &Units) -> Value {
        self.scaled(units, false)
    }

    /// The inverse of [`Value::to_internal`]: internal units to the file's `units`.
    pub fn to_file_units(&self, units: &Units) -> Value {
        self.scaled(units, true)
    }

    fn scaled(&self, units: &Units, inverse: bool) -> Value {
        let f = |u: UnitKind| {
            let k = u.factor(units);
            if inverse {
                1.0 / k
            } else {
                k
            }
        };
        match self {
            Value::Float { value, unit } if *unit != UnitKind::None => Value::Float {
                value: value * f(*unit),
                unit: *unit,
            },
            Value::Numeric(n) if n.unit != UnitKind::None => {
                let mut m = *n;
                let k = f(n.unit);
                for v in m.values.iter_mut() {
                    *v *= k;
                }
                Value::Numeric(m)
            }
            Value::Elements(e) if e.columns.iter().any(|c| c.unit != UnitKind::None) => {
                let factors: Vec<f64> = e.columns.iter().map(|c| f(c.unit)).collect();
                let mut data = e.data.to_f64();
                if e.width > 0 {
                    for (i, v) in data.iter_mut().enumerate() {
                        *v *= factors[i % e.width];
                    }
                }
                let mut out = (**e).clone();
                out.data = Numbers::Float(data);
                Value::Elements(Box::new(out))
            }
            Value::List(v) => Value::List(v.iter().map(|x| x.scaled(units, inverse)).collect()),
            other => other.clone(),
        }
    }
}
