//! Values of one attribute written in pieces, joined: a big array's chunks
//! (`.vt[0:165]`, `.vt[166:331]` ...), polyFaces chunks, single elements set one by one.
//! Layer-independent: each layer decodes the pieces, [`append`] joins them.

use super::plug::Index;
use super::Value;

/// Appends a chunk's value to the values so far.
pub fn append(acc: &mut Option<Value>, next: Option<Value>) -> std::result::Result<(), String> {
    let Some(next) = next else { return Ok(()) };
    let Some(current) = acc else {
        *acc = Some(next);
        return Ok(());
    };
    match (current, next) {
        (Value::Elements(a), Value::Elements(b)) if a.width == b.width => a.append(&b),
        (Value::PolyFaces(a), Value::PolyFaces(b)) => a.append(&b),
        (Value::List(a), Value::List(b)) => a.extend(b),
        (Value::List(a), b) => a.push(b),
        (Value::Untyped(a), Value::Untyped(b)) => a.extend(b),
        (Value::Int32Array(a), Value::Int32Array(b)) => a.extend(b),
        (Value::DoubleArray(a), Value::DoubleArray(b)) => a.extend(b),
        (cur, b) => {
            // Single values of the same type (.pt[3] then .pt[7]) become a list.
            if std::mem::discriminant(cur) == std::mem::discriminant(&b) {
                let a = std::mem::replace(cur, Value::List(Vec::new()));
                *cur = Value::List(vec![a, b]);
            } else {
                return Err(format!(
                    "a chunk that continues the {} value",
                    cur.type_name()
                ));
            }
        }
    }
    Ok(())
}

/// A numeric compound set on one index (`.pt[3] -type "float3" ...`) as a one-element
/// range, so that chunks of singles concatenate into one [`super::Elements`].
pub fn single_as_elements(plug: &super::PlugPath, v: Value) -> Value {
    match (&v, plug.last_index()) {
        (Value::Numeric(n), Some(Index::Single(i))) => {
            let cols = (0..n.kind.len())
                .map(|k| super::Column {
                    name: k.to_string(),
                    kind: if n.kind.is_int() {
                        super::ColumnKind::Int
                    } else {
                        super::ColumnKind::Float
                    },
                    unit: n.unit,
                })
                .collect();
            Value::Elements(Box::new(super::Elements {
                type_name: n.kind.name().to_string(),
                typed: true,
                ranges: vec![(i, i)],
                count: 1,
                width: n.kind.len(),
                columns: cols,
                data: super::Numbers::Float(n.as_slice().to_vec()),
            }))
        }
        _ => v,
    }
}
