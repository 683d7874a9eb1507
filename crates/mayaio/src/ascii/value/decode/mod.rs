//! Decoding one setAttr statement: flags, plug and value.
//!
//! The value's type comes, in order, from `-type`, from the type of the chunk before
//! (continuation chunks of a big array drop `-type`: [`DecodeContext::inherited_type`]),
//! from the attribute's definition (the file's `addAttr` first, then the schema). Untyped
//! numbers on an attribute nobody defines come back as [`Value::Untyped`] with
//! [`SetAttr::unknown_attribute`] set: their meaning is never guessed.
//!
//! Modules: `numbers` (scalars, element ranges, sparse multis, untyped numbers), `typed`
//! (values of a named type: data types, strings, matrices, arrays).

mod numbers;
mod typed;

use super::cursor::{err, Cursor, DResult, DecodeError, Next};
use crate::ascii::codepage::CodePage;
use crate::ascii::command::Command;
use crate::ascii::Statement;
use crate::value::attr::columns;
use crate::value::{AttrDef, AttrKind, DecodeContext, PlugPath, SetAttr, TypeSource, Value};
use crate::Result;
use numbers::{color_set_columns, numeric_elements, scalar, sparse_elements, untyped};
use typed::typed_values;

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
    let cp = ctx
        .encoding
        .map_or(CodePage::SingleByte, CodePage::of_encoding);
    let mut c = Cursor::new(text, 0).in_code_page(cp);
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
    let values = |c: &mut Cursor, out: &SetAttr, explicit: Option<&str>| {
        decode_value(c, out, def.as_deref(), explicit, ctx, encoding, plug_at)
    };
    let mut value = None;
    if has_values {
        value = Some(values(&mut c, &out, explicit_type.as_deref())?);
    }
    let before_late = explicit_type.clone();
    while c.peek_flag().is_some() {
        let flag_at = c.pos;
        flag(&mut c, &mut out, &mut explicit_type)?;
        if explicit_type != before_late && has_values {
            let mut again = Cursor::new(text, value_start).in_code_page(cp);
            again.end = flag_at;
            value = Some(values(&mut again, &out, explicit_type.as_deref())?);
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

/// A setAttr statement's plug as (raw token with its quotes, unescaped bytes), with the
/// flags before it skipped: what [`peek_plug_token`] and [`peek_plug`] read.
fn plug_token(text: &[u8]) -> Option<(&[u8], std::borrow::Cow<'_, [u8]>)> {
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
        let (_, raw, s) = c.string("the attribute", true).ok()?;
        return Some((raw, s));
    }
}

/// The bytes of a setAttr statement's plug token (quotes included), without parsing it.
pub fn peek_plug_token(text: &[u8]) -> Option<&[u8]> {
    plug_token(text).map(|(raw, _)| raw)
}

/// The plug of a setAttr statement, read without decoding its value (`None` when the
/// statement has none or it does not parse).
pub fn peek_plug(text: &[u8]) -> Option<PlugPath> {
    let (_, s) = plug_token(text)?;
    PlugPath::parse(&String::from_utf8_lossy(&s)).ok()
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::Schema;
    use crate::units::Units;
    use crate::value::{EnumValue, Numbers, NumericKind, UnitKind};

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
    fn a_boolean_word_on_an_unknown_attribute_is_a_boolean() {
        // Issue 15: `yes` on an attribute the schema does not know decoded as 1.0.
        for (word, want) in [
            ("yes", true),
            ("no", false),
            ("on", true),
            ("off", false),
            ("true", true),
            ("false", false),
        ] {
            let s = dec(&format!("setAttr \".zzqFlag\" {word};"), "myPluginNode");
            assert!(s.unknown_attribute);
            assert_eq!(s.value, Some(Value::Bool(want)), "{word}");
        }
        // A number stays a number; several words stay what they were.
        let s = dec("setAttr \".zzqFlag\" 1;", "myPluginNode");
        assert_eq!(s.value, Some(Value::Untyped(vec![1.0])));
        let s = dec("setAttr \".zzqFlag\" yes no;", "myPluginNode");
        assert_eq!(s.value, Some(Value::Untyped(vec![1.0, 0.0])));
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
