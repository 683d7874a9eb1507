//! `mayaio set FILE NODE.ATTR VALUE... -o OUT`: sets an attribute through the lossless
//! writer. The values are typed by the attribute (the value the file has, the file's
//! `addAttr`, the schema, or `--type`) and written as Maya writes them; the statement that
//! sets exactly this attribute has its values replaced, otherwise a new setAttr goes at the
//! end of the node's block. Every other byte of the file stays as it was; the new
//! statement is decoded again before anything is written, and the output is atomic.

use clap::Args;
use mayaio::ascii::format::Value as Arg;
use mayaio::ascii::scene::{Node, Scene};
use mayaio::ascii::schema::AttrKind;
use mayaio::ascii::value::{decode_set_attr, AttrDef, DecodeContext, UnitKind, Value};
use mayaio::ascii::Command;
use serde::Serialize;

use super::LoadArgs;
use crate::common::{print_json, CmdResult, Ctx, Failure};

#[derive(Args, Debug)]
pub struct SetArgs {
    pub file: String,
    /// `node.attribute` (long or short name; elements such as `vt[3]` too).
    pub plug: String,
    /// The value as Maya's setAttr takes it: `1 2 3` for a double3, `on` / `off` / `1` /
    /// `0` for a bool, an index or label for an enum, one argument for a string, the
    /// elements (or Maya's count first) for arrays.
    #[arg(required = true, allow_negative_numbers = true, num_args = 1..)]
    pub values: Vec<String>,
    /// Where to write (`-` is stdout); atomic for paths. Never the input, unless
    /// `--in-place`.
    #[arg(short, long, value_name = "OUT")]
    pub output: Option<String>,
    /// Rewrite the input file itself (atomically).
    #[arg(long)]
    pub in_place: bool,
    /// The value's type (`double3`, `string`, `doubleArray` ...) when the attribute does
    /// not say (unknown or plug-in attributes).
    #[arg(long = "type", value_name = "TYPE")]
    pub type_name: Option<String>,
    /// The numbers are in internal units (cm, radians, seconds): converted to the file's
    /// `currentUnit`.
    #[arg(long)]
    pub internal: bool,
    /// Print what changed (statements and lines) as JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub load: LoadArgs,
}

/// What the new value is, as far as writing it goes.
#[derive(Debug, Clone)]
struct Target {
    /// The type name (`double3`, `bool`, `string`, ...), None: unknown (numbers as written).
    type_name: Option<String>,
    kind: Option<AttrKind>,
    unit: UnitKind,
    enum_names: Vec<(i64, String)>,
    /// `-type` to write (data types and numeric compounds).
    type_flag: Option<String>,
}

fn usage(msg: impl Into<String>) -> Failure {
    Failure::Usage(msg.into())
}

/// Decides the type: `--type`, else the value the file has, else the definition.
fn target(args: &SetArgs, node: &Node<'_>, attr_name: &str) -> Result<Target, Failure> {
    let dynamic = node.dynamic_attributes();
    let def: Option<AttrDef> =
        super::get::definition(node, &dynamic, attr_name).map(|d| d.into_owned());
    let existing = super::get::find_attr(node, &dynamic, attr_name);
    let existing_value = match &existing {
        Some(a) => a.value().ok().flatten(),
        None => None,
    };
    let explicit = existing.as_ref().and_then(|a| a.flags().type_name);
    let type_name = args
        .type_name
        .clone()
        .or_else(|| explicit.clone())
        .or_else(|| {
            existing_value
                .as_ref()
                .filter(|v| !matches!(v, Value::Untyped(_) | Value::Opaque(_)))
                .map(|v| v.type_name().to_string())
        })
        .or_else(|| def.as_ref().map(|d| d.type_name.clone()));
    let kind = type_name.as_deref().map(AttrKind::of_type);
    let unit = match &existing_value {
        Some(Value::Float { unit, .. }) => *unit,
        Some(Value::Numeric(n)) => n.unit,
        _ => def.as_ref().map_or(UnitKind::None, |d| d.unit),
    };
    let type_flag = match kind {
        Some(AttrKind::Data | AttrKind::String | AttrKind::Matrix) => type_name.clone(),
        // Numeric compounds: keep how the file writes them (Maya writes `-type double3`).
        Some(AttrKind::NumericCompound) => match &existing {
            Some(_) => explicit.clone(),
            None => type_name.clone(),
        },
        _ => None,
    };
    Ok(Target {
        type_name,
        kind,
        unit,
        enum_names: def.map(|d| d.enum_names).unwrap_or_default(),
        type_flag,
    })
}

fn number(s: &str) -> Result<f64, Failure> {
    s.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| usage(format!("'{s}' is not a number")))
}

fn integer(s: &str) -> Result<i64, Failure> {
    s.parse::<i64>()
        .map_err(|_| usage(format!("'{s}' is not an integer")))
}

fn boolean(s: &str) -> Result<bool, Failure> {
    match s.to_ascii_lowercase().as_str() {
        "1" | "on" | "true" | "yes" => Ok(true),
        "0" | "off" | "false" | "no" => Ok(false),
        _ => Err(usage(format!(
            "'{s}' is not a boolean (on/off, true/false, 1/0)"
        ))),
    }
}

/// Maya writes arrays with their count first; accept the values alone too.
fn with_count<'v>(values: &'v [String], per: usize, what: &str) -> Result<&'v [String], Failure> {
    if let Some((first, rest)) = values.split_first() {
        if first.parse::<usize>().ok() == Some(rest.len() / per.max(1))
            && rest.len().is_multiple_of(per.max(1))
        {
            return Ok(rest);
        }
    }
    if !values.len().is_multiple_of(per.max(1)) {
        return Err(usage(format!(
            "a {what} wants {per} numbers per element, got {}",
            values.len()
        )));
    }
    Ok(values)
}

/// The setAttr arguments for the values, by the target type.
fn arguments(
    t: &Target,
    values: &[String],
    scene: &Scene,
    internal: bool,
) -> Result<Vec<Arg>, Failure> {
    let units = scene.units();
    // Numbers given in internal units go back to the file's units.
    let scale = |v: f64| {
        if internal && t.unit != UnitKind::None {
            v / t.unit.factor(&units)
        } else {
            v
        }
    };
    let encode = |s: &str| scene.document().encoding().encode(s).0.into_owned();
    let exactly = |n: usize| {
        if values.len() == n {
            Ok(())
        } else {
            Err(usage(format!(
                "{} wants {n} value{}, got {}",
                t.type_name.as_deref().unwrap_or("this attribute"),
                if n == 1 { "" } else { "s" },
                values.len()
            )))
        }
    };
    let type_name = t.type_name.as_deref().unwrap_or("");
    match t.kind {
        Some(AttrKind::Bool) => {
            exactly(1)?;
            Ok(vec![Arg::Bool(boolean(&values[0])?)])
        }
        Some(AttrKind::Int) => {
            exactly(1)?;
            Ok(vec![Arg::Int(integer(&values[0])?)])
        }
        Some(AttrKind::Enum) => {
            exactly(1)?;
            let v = &values[0];
            let index = match v.parse::<i64>() {
                Ok(i) => i,
                Err(_) => t
                    .enum_names
                    .iter()
                    .find(|(_, n)| n == v)
                    .map(|(i, _)| *i)
                    .ok_or_else(|| {
                        let names: Vec<&str> =
                            t.enum_names.iter().map(|(_, n)| n.as_str()).collect();
                        usage(format!(
                            "'{v}' is not one of the enum's labels ({})",
                            names.join(", ")
                        ))
                    })?,
            };
            Ok(vec![Arg::Int(index)])
        }
        Some(AttrKind::Float) => {
            exactly(1)?;
            Ok(vec![Arg::Float(scale(number(&values[0])?))])
        }
        Some(AttrKind::NumericCompound) => {
            let n = mayaio::ascii::value::NumericKind::parse(type_name).map_or(3, |k| k.len());
            exactly(n)?;
            let int =
                mayaio::ascii::value::NumericKind::parse(type_name).is_some_and(|k| k.is_int());
            values
                .iter()
                .map(|v| {
                    Ok(if int {
                        Arg::Int(integer(v)?)
                    } else {
                        Arg::Float(scale(number(v)?))
                    })
                })
                .collect()
        }
        Some(AttrKind::String) => {
            exactly(1)?;
            Ok(vec![Arg::Str(encode(&values[0]))])
        }
        Some(AttrKind::Matrix) => {
            if values.first().map(String::as_str) == Some("xform") {
                let mut out = vec![Arg::Str(b"xform".to_vec())];
                for v in &values[1..] {
                    out.push(Arg::Float(number(v)?));
                }
                return Ok(out);
            }
            exactly(16)?;
            values.iter().map(|v| Ok(Arg::Float(number(v)?))).collect()
        }
        Some(AttrKind::Data) => data_arguments(type_name, values, &encode),
        // Message, compound, generic, or nobody knows: numbers as given, else one string.
        _ => {
            if values.iter().all(|v| number(v).is_ok()) {
                Ok(values.iter().map(|v| as_number_arg(v)).collect())
            } else if values.len() == 1 {
                Ok(vec![Arg::Str(encode(&values[0]))])
            } else {
                Err(usage(
                    "the attribute's type is unknown: give --type (for example --type string)",
                ))
            }
        }
    }
}

fn as_number_arg(v: &str) -> Arg {
    match v.parse::<i64>() {
        Ok(i) => Arg::Int(i),
        Err(_) => Arg::Float(v.parse::<f64>().unwrap_or(0.0)),
    }
}

fn data_arguments(
    type_name: &str,
    values: &[String],
    encode: &dyn Fn(&str) -> Vec<u8>,
) -> Result<Vec<Arg>, Failure> {
    let numbers = |per: usize, what: &str, int: bool| -> Result<Vec<Arg>, Failure> {
        let elems = with_count(values, per, what)?;
        let mut out = vec![Arg::Int((elems.len() / per) as i64)];
        for v in elems {
            out.push(if int {
                Arg::Int(integer(v)?)
            } else {
                Arg::Float(number(v)?)
            });
        }
        Ok(out)
    };
    match type_name {
        "doubleArray" | "floatArray" => numbers(1, type_name, false),
        "Int32Array" | "Int64Array" => numbers(1, type_name, true),
        "pointArray" => numbers(4, type_name, false),
        "vectorArray" => numbers(3, type_name, false),
        "matrixArray" => numbers(16, type_name, false),
        "stringArray" => {
            let elems = match values.split_first() {
                Some((first, rest)) if first.parse::<usize>().ok() == Some(rest.len()) => rest,
                _ => values,
            };
            let mut out = vec![Arg::Int(elems.len() as i64)];
            out.extend(elems.iter().map(|s| Arg::Str(encode(s))));
            Ok(out)
        }
        // polyFaces records start with barewords (f, h, mf, mh, mu, mc, fc).
        "polyFaces" => Ok(values
            .iter()
            .map(|v| {
                if number(v).is_ok() {
                    Arg::Raw(v.as_bytes().to_vec())
                } else {
                    Arg::Word(v.clone())
                }
            })
            .collect()),
        // Other data: numbers as written, anything else a string.
        _ => Ok(values
            .iter()
            .map(|v| {
                if number(v).is_ok() {
                    Arg::Raw(v.as_bytes().to_vec())
                } else {
                    Arg::Str(encode(v))
                }
            })
            .collect()),
    }
}

#[derive(Serialize)]
struct SetJson {
    input: String,
    output: String,
    node: String,
    attribute: String,
    value_type: Option<String>,
    /// Lines (in the output) of statements whose values were replaced.
    changed_lines: Vec<u32>,
    /// Lines of new statements.
    inserted_lines: Vec<u32>,
}

/// The same file by device and inode (links and other spellings included), or the same
/// name (also when the file does not exist yet).
fn same_file(a: &str, b: &str) -> bool {
    a == b || mayaio::io::same_file(a, b)
}

pub fn set(ctx: &Ctx, args: SetArgs) -> CmdResult {
    let output = match (&args.output, args.in_place) {
        (Some(o), false) if same_file(o, &args.file) => {
            return Err(usage(format!(
                "-o {o} is the input file: use --in-place to rewrite it"
            )))
        }
        (Some(o), _) => o.clone(),
        (None, true) => args.file.clone(),
        (None, false) => return Err(usage("give -o OUT (- for stdout) or --in-place")),
    };
    if args.json && output == "-" {
        return Err(usage(
            "--json prints a report on stdout: write the scene with -o FILE",
        ));
    }
    let mut scene = super::load(ctx, &args.file, &args.load)?;
    let (node_name, attr_name) = super::split_plug(&args.plug)?;
    let (node_path, target, values) = {
        let node = scene.get(node_name)?;
        let target = target(&args, &node, attr_name)?;
        let values = arguments(&target, &args.values, &scene, args.internal)?;
        (node.short_name(), target, values)
    };
    // A string for an attribute nobody types still needs Maya's `-type "string"`.
    let type_flag = target.type_flag.clone().or_else(|| {
        (target.kind.is_none() && matches!(values.as_slice(), [Arg::Str(_)]))
            .then(|| "string".to_string())
    });
    let report = scene.set_attr(&node_path, attr_name, type_flag.as_deref(), &values)?;
    let written = verify(&scene, &node_path, &report)?;
    if crate::mb_cmd::is_mb_file(ctx, &args.file)? {
        // A .mb scene is edited in its own chunks, byte-exact; the scene typed the value.
        return crate::mb_cmd::set_mb(ctx, &args.file, &output, &node_path, &written, args.json);
    }
    let lines = |ids: &[mayaio::ascii::StatementId]| -> Vec<u32> {
        ids.iter()
            .filter_map(|&id| scene.document().get(id).and_then(|s| s.line()))
            .collect()
    };
    let summary = SetJson {
        input: args.file.clone(),
        output: output.clone(),
        node: node_path.clone(),
        attribute: attr_name.to_string(),
        value_type: target.type_name.clone(),
        changed_lines: lines(&report.changed),
        inserted_lines: lines(&report.inserted),
    };
    let mut out = super::Sink::create(ctx, &output)?;
    scene
        .document()
        .write_to(&mut out)
        .map_err(|e| mayaio::Error::io(&output, e))?;
    out.commit()?;
    if args.json {
        print_json(&summary)?;
    }
    Ok(())
}

/// Decodes the statements the edit wrote: a value that does not read back is refused
/// before anything is written.
fn verify(
    scene: &Scene,
    node: &str,
    report: &mayaio::ascii::scene::EditReport,
) -> Result<Vec<mayaio::ascii::value::SetAttr>, Failure> {
    let mut written = Vec::new();
    let node = scene.get(node)?;
    let dynamic = node.dynamic_attributes();
    let schema = scene.schema();
    for &id in report.changed.iter().chain(&report.inserted) {
        let Some(s) = scene.document().get(id) else {
            continue;
        };
        if s.command() != Command::SetAttr {
            continue;
        }
        let units = scene.units_at(id);
        let ctx = DecodeContext::new(schema, &units)
            .with_node_type(node.type_name())
            .with_dynamic(&dynamic);
        match decode_set_attr(&s, &ctx) {
            Ok(v) => written.push(v),
            Err(e) => {
                return Err(usage(format!(
                    "the new value does not read back ({e}); nothing written: \
                     check the values, or give --type"
                )))
            }
        }
    }
    Ok(written)
}
