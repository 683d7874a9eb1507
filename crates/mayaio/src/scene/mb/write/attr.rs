//! An `addAttr` statement as its `ATTR` chunk: the layout of [`crate::binary::attr_def`]
//! (read there, written here), in the Maya 2013+ form (u32 flags `0A BC`; `A` = 0 for a
//! Maya 2014 save, as Maya 2014 writes it, `0xf8` less the `-s false` / `-dcb 0` bits
//! since 2015).
//!
//! Found on the corpus (every `ATTR` of the 64-bit `.mb` files): the numeric scalar classes
//! (`aDBL aFLT aBOL aLI1 aSI1 aENM`) always carry a default (`C & 0x08`, `DBLE` and the
//! `-dv` or 0); `aFL2` `aFL3` `aDB3` are compounds (`C & 0x10`) of 2 or 3 children with the
//! data tags `FLT2 DBL2 LNG2 SRT2`, `FLT3 DBL3 SRT3 LNG3`, `DBL3 FLT3 SRT3 LNG3`; the
//! scalars have a tag count of 0; `aTYP` one data tag, `aMSG` the tag `aMSG`.

use crate::binary::attr_def::bits::*;
use crate::schema::{AttrDef, DefaultValue};

/// The class, the data tags of an attribute type (`-at`/`-dt`); `None` when this writer
/// has no class for it.
fn class(type_name: &str) -> Option<(&'static [u8; 4], &'static [u8])> {
    Some(match type_name {
        "double" => (b"aDBL", &[]),
        "float" => (b"aFLT", &[]),
        "bool" => (b"aBOL", &[]),
        "long" => (b"aLI1", &[]),
        "short" => (b"aSI1", &[]),
        "enum" => (b"aENM", &[]),
        "message" => (b"aMSG", b"aMSG"),
        "compound" => (b"aCPD", &[]),
        "float2" => (b"aFL2", b"FLT2DBL2LNG2SRT2"),
        "float3" => (b"aFL3", b"FLT3DBL3SRT3LNG3"),
        "double3" => (b"aDB3", b"DBL3FLT3SRT3LNG3"),
        "string" => (b"aTYP", b"STR "),
        "stringArray" => (b"aTYP", b"STR#"),
        "doubleArray" => (b"aTYP", b"DBL#"),
        "Int32Array" => (b"aTYP", b"I32#"),
        "vectorArray" => (b"aTYP", b"VEC#"),
        "pointArray" => (b"aTYP", b"PNT#"),
        "matrix" => (b"aTYP", b"MATR"),
        "attributeAlias" => (b"aTYP", b"ATAL"),
        _ => return None,
    })
}

/// Flags of an `addAttr` the definition does not keep (read from its statement).
#[derive(Debug, Clone, Copy, Default)]
pub struct Extra {
    pub internal_set: bool,
    pub cached_internally: bool,
    pub disconnect_delete: bool,
}

/// Why an `addAttr` has no `ATTR` chunk here.
pub fn unsupported(def: &AttrDef, year: u32) -> Option<String> {
    if class(&def.type_name).is_none() {
        return Some(format!(
            "no ATTR class is confirmed for -at/-dt {:?}",
            def.type_name
        ));
    }
    if !def.readable || !def.writable {
        return Some("-r/-w false have no confirmed ATTR bit".into());
    }
    if def.used_as_filename {
        return Some("-uaf has no confirmed ATTR bit".into());
    }
    if def.index_matters.is_some() {
        return Some("-im has no confirmed ATTR bit".into());
    }
    if year < 2015 && !def.storable {
        return Some("-s false cannot be written in a Maya 2014 ATTR chunk".into());
    }
    let nul = |s: &str| s.as_bytes().contains(&0);
    if nul(&def.long)
        || nul(&def.short)
        || def.nice_name.as_deref().is_some_and(nul)
        || def.parent.as_deref().is_some_and(nul)
        || def.enum_names.iter().any(|(_, l)| nul(l))
    {
        return Some("a name with a NUL byte".into());
    }
    None
}

/// The `ATTR` chunk data of a definition; `None` when [`unsupported`].
pub fn encode(def: &AttrDef, extra: Extra, year: u32) -> Option<Vec<u8>> {
    if unsupported(def, year).is_some() {
        return None;
    }
    let (cls, tags) = class(&def.type_name)?;
    let numeric = matches!(
        cls,
        b"aDBL" | b"aFLT" | b"aBOL" | b"aLI1" | b"aSI1" | b"aENM"
    );
    let children: u32 = match cls {
        b"aFL2" => 2,
        b"aFL3" | b"aDB3" => 3,
        b"aCPD" => def.number_of_children.unwrap_or(0),
        _ => 1,
    };
    let compound = children != 1 || cls == b"aCPD";
    let a = if year < 2015 {
        0u8
    } else {
        let mut a = A_SET;
        if def.storable {
            a |= A_STORABLE;
        }
        if !extra.disconnect_delete {
            a |= A_DISCONNECT_KEEP;
        }
        a
    };
    let mut b = 0u8;
    if def.nice_name.is_some() {
        b |= B_NICE_NAME;
    }
    if def.keyable {
        b |= B_KEYABLE;
    }
    if def.hidden {
        b |= B_HIDDEN;
    }
    if def.soft_max.is_some() {
        b |= B_SOFT_MAX;
    }
    if def.soft_min.is_some() {
        b |= B_SOFT_MIN;
    }
    if def.used_as_color {
        b |= B_USED_AS_COLOR;
    }
    if cls == b"aENM" {
        b |= B_ENUM;
    }
    let mut c = 0u8;
    if extra.internal_set {
        c |= C_INTERNAL_SET;
    }
    if extra.cached_internally {
        c |= C_CACHED_INTERNALLY;
    }
    if def.parent.is_some() {
        c |= C_PARENT;
    }
    if compound {
        c |= C_COMPOUND;
    }
    if numeric {
        c |= C_DEFAULT;
    }
    if def.max.is_some() {
        c |= C_MAX;
    }
    if def.min.is_some() {
        c |= C_MIN;
    }
    if def.multi {
        c |= C_MULTI;
    }
    let mut d = Vec::with_capacity(64);
    d.extend_from_slice(cls);
    d.extend_from_slice(&[0, a, b, c]);
    d.extend_from_slice(&children.to_be_bytes());
    match cls {
        b"aTYP" | b"aMSG" => d.extend_from_slice(tags),
        _ => {
            d.extend_from_slice(&((tags.len() / 4) as u32).to_be_bytes());
            d.extend_from_slice(tags);
        }
    }
    cstr(&def.long, &mut d)?;
    cstr(&def.short, &mut d)?;
    if let Some(n) = &def.nice_name {
        cstr(n, &mut d)?;
    }
    if cls == b"aENM" {
        cstr(&enum_spec(&def.enum_names), &mut d)?;
    }
    if let Some(p) = &def.parent {
        cstr(p, &mut d)?;
    }
    d.extend_from_slice(&[0; 4]);
    for x in [def.min, def.max, def.soft_min, def.soft_max]
        .into_iter()
        .flatten()
    {
        d.extend_from_slice(&x.to_be_bytes());
    }
    if numeric {
        let dv = match &def.default {
            Some(DefaultValue::Bool(b)) => f64::from(u8::from(*b)),
            Some(DefaultValue::Int(i)) => *i as f64,
            Some(DefaultValue::Float(f)) => *f,
            _ => 0.0,
        };
        d.extend_from_slice(b"DBLE");
        d.extend_from_slice(&dv.to_be_bytes());
    }
    Some(d)
}

/// `s` NUL-terminated into `d`; `None` for a name holding a NUL.
fn cstr(s: &str, d: &mut Vec<u8>) -> Option<()> {
    if s.as_bytes().contains(&0) {
        return None;
    }
    d.extend_from_slice(s.as_bytes());
    d.push(0);
    Some(())
}

/// `-en` text from the labels: `A:B:C`, `=N` where an index does not follow the one
/// before.
fn enum_spec(names: &[(i64, String)]) -> String {
    let mut next = 0i64;
    let mut parts = Vec::with_capacity(names.len());
    for (i, label) in names {
        if *i == next {
            parts.push(label.clone());
        } else {
            parts.push(format!("{label}={i}"));
        }
        next = i.saturating_add(1);
    }
    parts.join(":")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ascii::value::parse_add_attr_bytes;

    fn round_trip(text: &str, extra: Extra, year: u32) -> crate::binary::attr_def::DynamicAttr {
        let a = parse_add_attr_bytes(text.as_bytes()).unwrap();
        let data = encode(&a.def, extra, year).expect(text);
        let back = crate::binary::attr_def::parse(&data).expect(text);
        assert_eq!(back.definition().unwrap(), a.def, "{text}");
        back
    }

    #[test]
    fn addattr_definitions_read_back() {
        let ci = Extra {
            cached_internally: true,
            ..Extra::default()
        };
        round_trip(
            r#"addAttr -ci true -k true -sn "globalScale" -ln "globalScale" -dv 1 -at "double";"#,
            ci,
            2015,
        );
        round_trip(
            r#"addAttr -ci true -sn "liw" -ln "lockInfluenceWeights" -min 0 -max 1 -at "bool";"#,
            ci,
            2018,
        );
        round_trip(
            r#"addAttr -ci true -sn "_class" -ln "_class" -nn "_class" -dt "string";"#,
            ci,
            2015,
        );
        let b = round_trip(
            r#"addAttr -s false -ci true -m -sn "children" -ln "children" -at "message";"#,
            ci,
            2015,
        );
        assert!(!b.storable && b.multi);
        round_trip(
            r#"addAttr -ci true -sn "enum" -ln "enum" -min 0 -max 1 -en "Green:Blue" -at "enum";"#,
            ci,
            2018,
        );
        round_trip(
            r#"addAttr -ci true -uac -sn "base_color" -ln "base_color" -at "float3" -nc 3;"#,
            ci,
            2018,
        );
        round_trip(
            r#"addAttr -ci true -sn "base_colorR" -ln "base_colorR" -at "float" -p "base_color";"#,
            ci,
            2018,
        );
        let d = Extra {
            disconnect_delete: true,
            ..ci
        };
        let b = round_trip(
            r#"addAttr -dcb 0 -ci true -k true -sn "w0" -ln "jnt_spineW0" -dv 1 -min 0 -at "double";"#,
            d,
            2015,
        );
        assert!(b.disconnect_delete);
    }

    #[test]
    fn the_chunk_of_a_2015_save_is_byte_identical() {
        // rig_example_02.mb: `globalScale` of the `anm_root` node.
        let a = parse_add_attr_bytes(
            br#"addAttr -ci true -k true -sn "globalScale" -ln "globalScale" -dv 1 -at "double";"#,
        )
        .unwrap();
        let extra = Extra {
            cached_internally: true,
            ..Extra::default()
        };
        let mut want = b"aDBL\x00\xf8\x40\x48\x00\x00\x00\x01\x00\x00\x00\x00globalScale\x00globalScale\x00\x00\x00\x00\x00DBLE".to_vec();
        want.extend_from_slice(&1.0f64.to_be_bytes());
        assert_eq!(encode(&a.def, extra, 2015).unwrap(), want);
    }
}
