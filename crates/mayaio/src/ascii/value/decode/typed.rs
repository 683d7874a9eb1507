//! Values of a named type (`-type`, or the attribute's definition): numeric compounds,
//! scalars, strings, matrices (16 numbers or `"xform"`), typed arrays, and the data types.

use super::super::cursor::{err, Cursor, DResult, Next};
use super::super::{data, refedits};
use super::numbers::{numeric_elements, raw_between};
use crate::value::attr::{column_kind, columns};
use crate::value::{
    AttrDef, AttrKind, Column, ColumnKind, DecodeContext, NumericKind, Opaque, PlugPath, Text,
    UnitKind, Value, Xform,
};

/// Decodes values of a named type, `count` elements when the plug has a range.
#[allow(clippy::too_many_arguments)]
pub(super) fn typed_values(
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

pub(super) fn numbers_n(c: &mut Cursor<'_>, n: usize, what: &str) -> DResult<Vec<f64>> {
    let mut v = Vec::with_capacity(n);
    for _ in 0..n {
        v.push(c.f64(what)?);
    }
    Ok(v)
}

pub(super) fn text_value(
    c: &mut Cursor<'_>,
    encoding: &'static encoding_rs::Encoding,
) -> DResult<Text> {
    let (_, _, s) = c.string("a string", false)?;
    Ok(Text::new(s.into_owned(), encoding))
}

/// One value of a data or string type.
pub(super) fn one_typed(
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

pub(super) fn matrix(c: &mut Cursor<'_>) -> DResult<Value> {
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
