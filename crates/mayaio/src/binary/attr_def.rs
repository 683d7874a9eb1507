//! Dynamic attribute definitions (`addAttr`) of a Maya binary scene: the `ATTR` chunks.
//!
//! Layout, established on the corpus: every `addAttr` of the `mb-pairs` twins against the
//! `ATTR` chunk of the same node and long name (Maya 2015 saves), the 2014 save of
//! `rig_example_01` (whose twin is a later re-save) and the 32-bit `FOR4` files of `mb-more/`
//! (Maya 8.5 to 2013, checked against the same attributes' `addAttr` in other corpus `.ma`
//! files: `dss`, `lifespanPP0`, `UDP3DSMAX` ...). All big-endian; an `ATTR` chunk has no
//! plug, its data starts with the class.
//!
//! | field | bytes |
//! | --- | --- |
//! | class | 4: `aDBL` double, `aFLT` float, `aBOL` bool, `aLI1` long, `aSI1` short, `aENM` enum, `aMSG` message, `aTYP` typed (`-dt`), `aCPD` compound, `aFL2` `aFL3` `aDB3` float2, float3, double3 |
//! | flags | u16 `BC` in files up to Maya 2012; u32 `0A BC` since 2013 (told apart by the u32 after: in a u16 layout it is the children count, 1 to 65535; in a u32 layout it is `BC` then zeros, 0 or at least 65536). `A` is 0 up to Maya 2014 |
//! | children | u32: 1, or the number of children of a compound (`-nc`) |
//! | data types | `aTYP`, `aMSG`: one tag (the data's chunk tag: `STR ` string, `STR#`, `DBL#`, `ATAL` attributeAlias ..., or `aMSG`); other classes: u32 count, then that many tags (`FLT3 DBL3 SRT3 LNG3` for a float3), 0 for a scalar |
//! | long name, short name | NUL-terminated each |
//! | nice name | NUL-terminated, when `B & 0x80` |
//! | enum names | NUL-terminated (`A:B:C`), class `aENM` |
//! | parent | NUL-terminated, when `C & 0x20` |
//! | reserved | 4: zero since Maya 2013; older files leave other bytes there (`W000`, `UNKN`, bytes of a name) |
//! | min, max | f64 each, when `C & 0x02`, `C & 0x04` |
//! | soft min, soft max | f64 each, when `B & 0x08`, `B & 0x10` |
//! | default | `DBLE` and an f64, when `C & 0x08` |
//!
//! Flag bits and the `addAttr` flags they write (in the order Maya writes them):
//!
//! | bit | flag |
//! | --- | --- |
//! | `A & 0x20` clear | `-s false` (storable) |
//! | `C & 0x80` | `-is true` (internalSet) |
//! | `A & 0x40` clear | `-dcb 0` (disconnectBehaviour delete: constraint weights) |
//! | `C & 0x40` | `-ci true` (cachedInternally) |
//! | `B & 0x20` | `-h true` (hidden) |
//! | `B & 0x04` | `-uac` (usedAsColor) |
//! | `B & 0x40` | `-k true` (keyable; in the 2013/2014 saves of OMTK's rigs set on every attribute with a nice name, whose value chunks are keyable too, where the 2015 rebuilds write neither) |
//! | `C & 0x01` | `-m` (multi) |
//! | `C & 0x10` | a compound (`-nc` from the children count) |
//! | `B & 0x02` | set on every `aENM` |
//!
//! `A` is `0xf8` with every default (bits `0x80 0x10 0x08` are always set where `A` is not 0);
//! a chunk with bits this table does not name, a class or data type it does not know, or
//! bytes left over comes back as `None` ([`parse`]) and is reported, not written. Up to
//! Maya 2014 (`A` = 0) nothing in the chunk says `-s false` or `-dcb`: such attributes are
//! written storable, without `-dcb` ([`DynamicAttr::pre_2015`]; the `.ma` of other saves
//! write `-s false` on `lifespanPP` and on OMTK's message attributes, which these chunks
//! do not tell apart). Numbers are written as the doubles they are (`-dv
//! 0.33000001311302185` for a float attribute, as Maya writes it).

use crate::ascii::format::{Stmt, Value as Arg};
use crate::ascii::value::AddAttrFlags;
use crate::schema::AttrDef;

/// One `addAttr` definition.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicAttr {
    /// `-at` type (`double`, `message` ...); `None` for a typed (`-dt`) attribute.
    pub attribute_type: Option<&'static str>,
    /// `-dt` type (`string` ...).
    pub data_type: Option<&'static str>,
    pub long_name: Vec<u8>,
    pub short_name: Vec<u8>,
    pub nice_name: Option<Vec<u8>>,
    /// `-en`.
    pub enum_names: Option<Vec<u8>>,
    pub parent: Option<Vec<u8>>,
    /// `-nc` of a compound.
    pub children: Option<u32>,
    pub multi: bool,
    pub keyable: bool,
    pub storable: bool,
    pub hidden: bool,
    pub internal_set: bool,
    pub cached_internally: bool,
    pub used_as_color: bool,
    /// `-dcb 0`.
    pub disconnect_delete: bool,
    /// A Maya 2014 or older chunk (flags without the `A` byte).
    pub pre_2015: bool,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub soft_min: Option<f64>,
    pub soft_max: Option<f64>,
    pub default: Option<f64>,
}

struct Cursor<'a> {
    d: &'a [u8],
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let (a, b) = (self.d.get(..n)?, self.d.get(n..)?);
        self.d = b;
        Some(a)
    }

    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_be_bytes(self.take(4)?.try_into().ok()?))
    }

    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_be_bytes(self.take(8)?.try_into().ok()?))
    }

    fn cstr(&mut self) -> Option<&'a [u8]> {
        let n = self.d.iter().position(|&b| b == 0)?;
        let s = self.take(n)?;
        self.take(1)?;
        Some(s)
    }

    fn f64_if(&mut self, yes: bool) -> Option<Option<f64>> {
        if yes {
            self.f64().map(Some)
        } else {
            Some(None)
        }
    }
}

/// The `-at` type of a class; `None` for `aTYP` (typed) and unknown classes.
fn attribute_type(class: &[u8]) -> Option<&'static str> {
    Some(match class {
        b"aDBL" => "double",
        b"aFLT" => "float",
        b"aBOL" => "bool",
        b"aLI1" => "long",
        b"aSI1" => "short",
        b"aENM" => "enum",
        b"aMSG" => "message",
        b"aCPD" => "compound",
        b"aFL2" => "float2",
        b"aFL3" => "float3",
        b"aDB3" => "double3",
        _ => return None,
    })
}

/// The `-dt` type of a typed attribute's data tag.
fn data_type(tag: &[u8]) -> Option<&'static str> {
    Some(match tag {
        b"STR " => "string",
        b"STR#" => "stringArray",
        b"DBL#" => "doubleArray",
        b"I32#" => "Int32Array",
        b"VEC#" => "vectorArray",
        b"PNT#" => "pointArray",
        b"MATR" => "matrix",
        b"ATAL" => "attributeAlias",
        _ => return None,
    })
}

/// Bits of `A` always set where `A` is not 0, and the two that vary.
/// The `ATTR` flag bits (the module docs' table), named once for the reader here and the
/// writer (`crate::scene::mb::write`).
pub(crate) mod bits {
    /// `A`: bits always set where `A` is not 0, and every bit `A` is known to use.
    pub const A_SET: u8 = 0x98;
    pub const A_KNOWN: u8 = 0xf8;
    pub const A_STORABLE: u8 = 0x20;
    pub const A_DISCONNECT_KEEP: u8 = 0x40;
    pub const B_NICE_NAME: u8 = 0x80;
    pub const B_KEYABLE: u8 = 0x40;
    pub const B_HIDDEN: u8 = 0x20;
    pub const B_SOFT_MAX: u8 = 0x10;
    pub const B_SOFT_MIN: u8 = 0x08;
    pub const B_USED_AS_COLOR: u8 = 0x04;
    pub const B_ENUM: u8 = 0x02;
    pub const B_UNKNOWN: u8 = 0x01;
    pub const C_INTERNAL_SET: u8 = 0x80;
    pub const C_CACHED_INTERNALLY: u8 = 0x40;
    pub const C_PARENT: u8 = 0x20;
    pub const C_COMPOUND: u8 = 0x10;
    pub const C_DEFAULT: u8 = 0x08;
    pub const C_MAX: u8 = 0x04;
    pub const C_MIN: u8 = 0x02;
    pub const C_MULTI: u8 = 0x01;
}
use bits::*;

/// Parses an `ATTR` chunk's data (the class and the rest). `None` for layouts this
/// module does not know (see the module doc).
pub fn parse(data: &[u8]) -> Option<DynamicAttr> {
    let mut c = Cursor { d: data };
    let class = c.take(4)?;
    let after = data.get(6..10)?;
    let short_flags = (1..=0xffff).contains(&u32::from_be_bytes(after.try_into().ok()?));
    let (a, b, f) = if short_flags {
        let f = c.take(2)?;
        (0, f[0], f[1])
    } else {
        let f = c.take(4)?;
        if f[0] != 0 {
            return None;
        }
        (f[1], f[2], f[3])
    };
    if a != 0 && (a & A_SET != A_SET || a & !A_KNOWN != 0) {
        return None;
    }
    let enum_class = class == b"aENM";
    // B bit 0x01 and 0x02 outside an enum are not known.
    if b & B_UNKNOWN != 0 || (b & B_ENUM != 0) != enum_class {
        return None;
    }
    let children = c.u32()?;
    let (attribute_type, data_type) = match class {
        b"aTYP" => (None, Some(data_type(c.take(4)?)?)),
        b"aMSG" => {
            if c.take(4)? != b"aMSG" {
                return None;
            }
            (Some("message"), None)
        }
        _ => {
            let n = c.u32()? as usize;
            c.take(n.checked_mul(4)?)?;
            (Some(attribute_type(class)?), None)
        }
    };
    let compound = f & C_COMPOUND != 0;
    if compound != (children != 1 || class == b"aCPD") {
        return None;
    }
    let long_name = c.cstr()?.to_vec();
    let short_name = c.cstr()?.to_vec();
    let nice_name = if b & B_NICE_NAME != 0 {
        Some(c.cstr()?.to_vec())
    } else {
        None
    };
    let enum_names = if enum_class {
        Some(c.cstr()?.to_vec())
    } else {
        None
    };
    let parent = if f & C_PARENT != 0 {
        Some(c.cstr()?.to_vec())
    } else {
        None
    };
    c.take(4)?;
    let min = c.f64_if(f & C_MIN != 0)?;
    let max = c.f64_if(f & C_MAX != 0)?;
    let soft_min = c.f64_if(b & B_SOFT_MIN != 0)?;
    let soft_max = c.f64_if(b & B_SOFT_MAX != 0)?;
    let default = if f & C_DEFAULT != 0 {
        if c.take(4)? != b"DBLE" {
            return None;
        }
        Some(c.f64()?)
    } else {
        None
    };
    if !c.d.is_empty() || long_name.is_empty() || short_name.is_empty() {
        return None;
    }
    Some(DynamicAttr {
        attribute_type,
        data_type,
        long_name,
        short_name,
        nice_name,
        enum_names,
        parent,
        children: compound.then_some(children),
        multi: f & C_MULTI != 0,
        keyable: b & B_KEYABLE != 0,
        storable: a == 0 || a & A_STORABLE != 0,
        hidden: b & B_HIDDEN != 0,
        internal_set: f & C_INTERNAL_SET != 0,
        cached_internally: f & C_CACHED_INTERNALLY != 0,
        used_as_color: b & B_USED_AS_COLOR != 0,
        disconnect_delete: a != 0 && a & A_DISCONNECT_KEEP == 0,
        pre_2015: a == 0,
        min,
        max,
        soft_min,
        soft_max,
        default,
    })
}

impl DynamicAttr {
    /// The flags of its `addAttr` statement ([`DynamicAttr::to_stmt`]) as the `.ma`
    /// reader reads them from that text (names as text, a zero default not written, the
    /// flags the reader keeps no record of left out: `-is -dcb -ci`), with no text made.
    pub fn flags(&self) -> AddAttrFlags {
        let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
        let mut f = AddAttrFlags::default();
        let d = &mut f.def;
        d.storable = self.storable;
        d.hidden = self.hidden;
        d.used_as_color = self.used_as_color;
        d.keyable = self.keyable;
        d.multi = self.multi;
        d.nice_name = self.nice_name.as_deref().map(text);
        d.min = self.min;
        d.max = self.max;
        d.soft_min = self.soft_min;
        d.soft_max = self.soft_max;
        d.number_of_children = self.children;
        d.parent = self.parent.as_deref().map(text);
        f.long = Some(text(&self.long_name));
        f.short = Some(text(&self.short_name));
        f.type_name = self.attribute_type.or(self.data_type).map(str::to_string);
        f.enum_spec = self.enum_names.as_deref().map(text);
        f.default = self.default.filter(|&v| v != 0.0);
        f
    }

    /// The definition it makes: its [`DynamicAttr::flags`] typed by the `.ma` reader's
    /// one typing of an addAttr ([`AddAttrFlags::typed`]); the same definition the `.ma`
    /// reader makes of its statement.
    pub fn definition(&self) -> Option<AttrDef> {
        self.flags().typed()
    }

    /// The `addAttr` statement as Maya writes it in a `.ma`.
    pub fn to_stmt(&self) -> Stmt {
        let mut s = Stmt::new("addAttr");
        if !self.storable {
            s = s.flag("s", [Arg::Bool(false)]);
        }
        if self.internal_set {
            s = s.flag("is", [Arg::Bool(true)]);
        }
        if self.disconnect_delete {
            s = s.flag("dcb", [Arg::Int(0)]);
        }
        if self.cached_internally {
            s = s.flag("ci", [Arg::Bool(true)]);
        }
        if self.hidden {
            s = s.flag("h", [Arg::Bool(true)]);
        }
        if self.used_as_color {
            s = s.switch("uac");
        }
        if self.keyable {
            s = s.flag("k", [Arg::Bool(true)]);
        }
        if self.multi {
            s = s.switch("m");
        }
        s = s
            .flag("sn", [Arg::Str(self.short_name.clone())])
            .flag("ln", [Arg::Str(self.long_name.clone())]);
        if let Some(n) = &self.nice_name {
            s = s.flag("nn", [Arg::Str(n.clone())]);
        }
        if let Some(v) = self.default.filter(|&v| v != 0.0) {
            s = s.flag("dv", [Arg::Float(v)]);
        }
        for (name, v) in [
            ("min", self.min),
            ("max", self.max),
            ("smn", self.soft_min),
            ("smx", self.soft_max),
        ] {
            if let Some(v) = v {
                s = s.flag(name, [Arg::Float(v)]);
            }
        }
        if let Some(e) = &self.enum_names {
            s = s.flag("en", [Arg::Str(e.clone())]);
        }
        s = match (self.attribute_type, self.data_type) {
            (Some(t), _) => s.flag("at", [Arg::Str(t.as_bytes().to_vec())]),
            (None, Some(t)) => s.flag("dt", [Arg::Str(t.as_bytes().to_vec())]),
            (None, None) => s,
        };
        if let Some(n) = self.children {
            s = s.flag("nc", [Arg::Int(i64::from(n))]);
        }
        if let Some(p) = &self.parent {
            s = s.flag("p", [Arg::Str(p.clone())]);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ascii::format::Style;

    fn text(d: &[u8]) -> String {
        let a = parse(d).unwrap();
        let t = String::from_utf8(a.to_stmt().to_bytes(&Style::default())).unwrap();
        // The definition without text is the `.ma` reader's of the statement.
        let read = AttrDef::from_add_attr_bytes(t.as_bytes()).unwrap();
        assert_eq!(a.definition(), Some(read), "{t}");
        t
    }

    #[test]
    fn a_constraint_weight_of_maya_2015() {
        let d = b"aDBL\x00\xb8\x40\x4a\x00\x00\x00\x01\x00\x00\x00\x00jnt_spineW0\x00w0\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00DBLE\x3f\xf0\x00\x00\x00\x00\x00\x00";
        assert_eq!(
            text(d),
            "addAttr -dcb 0 -ci true -k true -sn \"w0\" -ln \"jnt_spineW0\" -dv 1 -min 0 -at \"double\";"
        );
    }

    #[test]
    fn a_multi_message_a_string_and_an_old_float() {
        let d = b"aMSG\x00\xd8\x80\x41\x00\x00\x00\x01aMSGchildren\x00children\x00children\x00\x00\x00\x00\x00";
        assert_eq!(
            text(d),
            "addAttr -s false -ci true -m -sn \"children\" -ln \"children\" -nn \"children\" -at \"message\";"
        );
        let d = b"aTYP\x00\xf8\x20\x40\x00\x00\x00\x01STR defaultSurfaceShader\x00dss\x00\x00\x00\x00\x00";
        assert_eq!(
            text(d),
            "addAttr -ci true -h true -sn \"dss\" -ln \"defaultSurfaceShader\" -dt \"string\";"
        );
        // Maya 2009: u16 flags, bytes of a name in the reserved field, a soft max.
        let d = b"aFLT\x10J\x00\x00\x00\x01\x00\x00\x00\x00miShadingSamples\x00msh\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00@ \x00\x00\x00\x00\x00\x00DBLE\x00\x00\x00\x00\x00\x00\x00\x00";
        assert_eq!(
            text(d),
            "addAttr -ci true -sn \"msh\" -ln \"miShadingSamples\" -min 0 -smx 8 -at \"float\";"
        );
        assert!(parse(b"aXYZ\x00\x00\x00\x00").is_none());
        assert!(parse(b"aDBL\x00\xf8").is_none());
        // A byte left over.
        let mut d = d.to_vec();
        d.push(0);
        assert!(parse(&d).is_none());
    }
}
