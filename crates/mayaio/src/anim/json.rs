//! `.anim` files as JSON, and back: every header field, every entry, every key with its
//! tangent types and vectors. Times are seconds and values internal units (cm, radians,
//! seconds), as in the curve model; the file's own units are kept in the header and per
//! curve so that converting back writes the same units.

use serde::{Deserialize, Serialize};

use super::curve::{Curve, CurveSettings};
use super::file::{AnimFile, Entry, EntryPlace, FileCurve, Header, OutputUnit};
use super::key::{Key, Tangent};
use super::types::{Infinity, InputKind, OutputKind, TangentType};
use crate::units::{AngularUnit, TimeUnit};
use crate::{Error, Result};

/// The JSON document's `format` field.
pub const FORMAT: &str = "mayaio-anim";

#[derive(Debug, Serialize, Deserialize)]
struct JsonFile {
    format: String,
    version: u32,
    /// A reminder of the units of every time and value below.
    #[serde(default)]
    internal_units: InternalUnits,
    header: Header,
    entries: Vec<JsonEntry>,
}

#[derive(Debug, Serialize, Deserialize)]
struct InternalUnits {
    time: String,
    linear: String,
    angular: String,
}

impl Default for InternalUnits {
    fn default() -> Self {
        InternalUnits {
            time: "sec".into(),
            linear: "cm".into(),
            angular: "rad".into(),
        }
    }
}

#[derive(Debug, Serialize, Deserialize)]
struct JsonEntry {
    #[serde(flatten)]
    place: EntryPlace,
    curve: Option<JsonCurve>,
}

#[derive(Debug, Serialize, Deserialize)]
struct JsonCurve {
    #[serde(default)]
    input: InputKind,
    #[serde(default)]
    output: OutputKind,
    #[serde(default)]
    weighted: bool,
    #[serde(default)]
    pre_infinity: Infinity,
    #[serde(default)]
    post_infinity: Infinity,
    #[serde(default)]
    input_unit: Option<String>,
    #[serde(default)]
    output_unit: Option<String>,
    #[serde(default)]
    tangent_angle_unit: Option<String>,
    keys: Vec<JsonKey>,
}

#[derive(Debug, Serialize, Deserialize)]
struct JsonKey {
    time: f64,
    value: f64,
    in_type: TangentType,
    out_type: TangentType,
    #[serde(default = "flat")]
    in_tangent: [f64; 2],
    #[serde(default = "flat")]
    out_tangent: [f64; 2],
    #[serde(default)]
    tangents_locked: bool,
    #[serde(default)]
    weights_locked: bool,
    #[serde(default)]
    breakdown: bool,
}

fn flat() -> [f64; 2] {
    [1.0, 0.0]
}

fn document(file: &AnimFile) -> JsonFile {
    JsonFile {
        format: FORMAT.into(),
        version: 1,
        internal_units: InternalUnits::default(),
        header: file.header.clone(),
        entries: file.entries.iter().map(entry_to_json).collect(),
    }
}

/// The file as a JSON value.
pub fn to_value(file: &AnimFile) -> serde_json::Value {
    serde_json::to_value(document(file)).unwrap_or(serde_json::Value::Null)
}

/// The file as pretty JSON text: the text of [`to_value`], written straight from the
/// document (no tree of values in between; keys keep their order either way).
pub fn to_string(file: &AnimFile) -> String {
    let mut s = serde_json::to_string_pretty(&document(file)).unwrap_or_default();
    s.push('\n');
    s
}

fn entry_to_json(e: &Entry) -> JsonEntry {
    JsonEntry {
        place: e.place(),
        curve: e.curve.as_ref().map(|fc| {
            let c = &fc.curve;
            JsonCurve {
                input: c.input(),
                output: c.output(),
                weighted: c.is_weighted(),
                pre_infinity: c.pre_infinity(),
                post_infinity: c.post_infinity(),
                input_unit: fc.input_unit.as_ref().map(|u| u.name().to_string()),
                output_unit: fc.output_unit.as_ref().map(|u| u.name()),
                tangent_angle_unit: fc.tangent_angle_unit.map(|u| u.name().to_string()),
                keys: c
                    .keys()
                    .iter()
                    .map(|k| JsonKey {
                        time: k.time,
                        value: k.value,
                        in_type: k.in_type,
                        out_type: k.out_type,
                        in_tangent: [k.in_tangent.x, k.in_tangent.y],
                        out_tangent: [k.out_tangent.x, k.out_tangent.y],
                        tangents_locked: k.tangents_locked,
                        weights_locked: k.weights_locked,
                        breakdown: k.breakdown,
                    })
                    .collect(),
            }
        }),
    }
}

/// Reads the JSON form back.
pub fn from_slice(bytes: &[u8]) -> Result<AnimFile> {
    let doc: JsonFile = serde_json::from_slice(bytes).map_err(|e| json_error(bytes, e))?;
    if doc.format != FORMAT {
        return Err(Error::format(
            0,
            format!("\"format\": \"{FORMAT}\""),
            format!("{:?}", doc.format),
        ));
    }
    let mut entries = Vec::with_capacity(doc.entries.len());
    for (i, e) in doc.entries.into_iter().enumerate() {
        let curve = match e.curve {
            None => None,
            Some(c) => Some(
                curve_from_json(c).map_err(|err| Error::Invalid(format!("entry {i}: {err}")))?,
            ),
        };
        entries.push(e.place.into_entry(curve, 0));
    }
    Ok(AnimFile {
        header: doc.header,
        entries,
    })
}

fn curve_from_json(c: JsonCurve) -> Result<FileCurve> {
    let keys = c
        .keys
        .into_iter()
        .map(|k| Key {
            time: k.time,
            value: k.value,
            in_type: k.in_type,
            out_type: k.out_type,
            in_tangent: Tangent::new(k.in_tangent[0], k.in_tangent[1]),
            out_tangent: Tangent::new(k.out_tangent[0], k.out_tangent[1]),
            tangents_locked: k.tangents_locked,
            weights_locked: k.weights_locked,
            breakdown: k.breakdown,
            in_weight: None,
            out_weight: None,
        })
        .collect();
    let curve = Curve::new(
        keys,
        CurveSettings {
            weighted: c.weighted,
            pre_infinity: c.pre_infinity,
            post_infinity: c.post_infinity,
            input: c.input,
            output: c.output,
            ..CurveSettings::default()
        },
    )?;
    let unit_error = |what: &str, n: &str| Error::Invalid(format!("unknown {what} {n:?}"));
    let input_unit = c
        .input_unit
        .map(|n| TimeUnit::parse(&n).ok_or_else(|| unit_error("input unit", &n)))
        .transpose()?;
    let output_unit = c
        .output_unit
        .map(|n| OutputUnit::parse(c.output, &n).ok_or_else(|| unit_error("output unit", &n)))
        .transpose()?;
    let tangent_angle_unit = c
        .tangent_angle_unit
        .map(|n| AngularUnit::parse(&n).ok_or_else(|| unit_error("tangent angle unit", &n)))
        .transpose()?;
    Ok(FileCurve {
        curve,
        input_unit,
        output_unit,
        tangent_angle_unit,
    })
}

/// A located error from serde_json's line and column (its message without them).
fn json_error(bytes: &[u8], e: serde_json::Error) -> Error {
    let (line, column) = (e.line().max(1), e.column().max(1));
    let line_start = if line == 1 {
        0
    } else {
        memchr::memchr_iter(b'\n', bytes)
            .nth(line - 2)
            .map_or(bytes.len(), |i| i + 1)
    };
    let offset = (line_start + column - 1).min(bytes.len());
    let message = e.to_string();
    let what = message
        .split(" at line ")
        .next()
        .unwrap_or(&message)
        .to_string();
    Error::format_at(
        crate::error::Location::text(offset as u64, line as u32, column as u32),
        "mayaio-anim JSON",
        what,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::file::{read_bytes, ReadOptions};

    #[test]
    fn anim_to_json_and_back() {
        let text = "animVersion 1.1;\nmayaVersion 2024;\ntimeUnit ntsc;\nanim rotate.rotateY rotateY ball 0 1 1;\nanimData {\n  output angular;\n  weighted 1;\n  outputUnit rad;\n  preInfinity cycle;\n  keys {\n    1 0 fixed automix 1 0 1 30 0.5;\n    12 1.5 autoease linear 0 0 0;\n  }\n}\nanim ghost 1 0 0;\n";
        let (file, _) = read_bytes(text.as_bytes(), &ReadOptions::default()).unwrap();
        let json = to_string(&file);
        // Written straight from the document, the text is that of the value tree.
        let tree = serde_json::to_string_pretty(&to_value(&file)).unwrap();
        assert_eq!(json, tree + "\n");
        assert!(
            json.contains("\"in_type\": \"fixed\"") && json.contains("\"out_type\": \"automix\"")
        );
        assert!(json.contains("\"channel\": \"ball.rotateY\""));
        let back = from_slice(json.as_bytes()).unwrap();
        assert_eq!(back, file);
        assert!(from_slice(
            b"{\"format\": \"other\", \"version\": 1, \"header\": {}, \"entries\": []}"
        )
        .is_err());
        let e = from_slice(b"{\n  \"format\": 3\n}").unwrap_err();
        let loc = e.location().unwrap();
        assert_eq!((loc.line, loc.column), (Some(2), Some(13)), "{e}");
        assert!(from_slice(b"[1, 2").is_err());
    }
}
