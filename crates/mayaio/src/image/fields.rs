//! `FLDS`: the IL library's image fields (`ILgetfield` / `ILsetfield`), such as the data
//! window mental ray records.
//!
//! Each field is a 4-byte id, a big-endian u32 size and the data. The id's last byte is
//! the IL type code: its low nibble is the element size (1 byte, 2 half, 4 word or float,
//! 8 double) and 0x10 marks a permanent field. Fields are read with 4-byte padding (the
//! image form's alignment) or, failing that, without padding; anything else is kept as
//! raw bytes with a warning. The chunk is always written back byte for byte.

use crate::error::Diagnostic;

/// One field.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Field {
    /// The 4-byte id (the first three bytes name it, the last is the type code).
    pub id: [u8; 4],
    pub data: Vec<u8>,
    /// Offset of the field's id in the file.
    pub offset: u64,
}

impl Field {
    /// The printable part of the id (its first three bytes).
    pub fn name(&self) -> String {
        self.id[..3]
            .iter()
            .map(|&b| {
                if (0x20..0x7f).contains(&b) {
                    b as char
                } else {
                    '?'
                }
            })
            .collect::<String>()
            .trim_end()
            .to_string()
    }

    pub fn type_code(&self) -> u8 {
        self.id[3]
    }

    /// Element size from the type code: 1, 2, 4 or 8 (0 when the code names none).
    pub fn element_size(&self) -> usize {
        match self.id[3] & 0x0f {
            n @ (1 | 2 | 4 | 8) => usize::from(n),
            _ => 0,
        }
    }

    pub fn permanent(&self) -> bool {
        self.id[3] & 0x10 != 0
    }

    /// The elements as numbers, big-endian: integers for 1 and 2 bytes, floats for 4 and
    /// 8 (4-byte words may also be integers: see [`Field::words`]).
    pub fn numbers(&self) -> Vec<f64> {
        let n = self.element_size();
        if n == 0 || !self.data.len().is_multiple_of(n) {
            return Vec::new();
        }
        self.data
            .chunks_exact(n)
            .map(|c| match n {
                1 => f64::from(c[0]),
                2 => f64::from(u16::from_be_bytes([c[0], c[1]])),
                4 => f64::from(f32::from_be_bytes([c[0], c[1], c[2], c[3]])),
                _ => f64::from_be_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]),
            })
            .collect()
    }

    /// 4-byte elements as signed integers.
    pub fn words(&self) -> Vec<i32> {
        if self.element_size() != 4 || !self.data.len().is_multiple_of(4) {
            return Vec::new();
        }
        self.data
            .chunks_exact(4)
            .map(|c| i32::from_be_bytes([c[0], c[1], c[2], c[3]]))
            .collect()
    }
}

impl serde::Serialize for Field {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("name", &self.name())?;
        m.serialize_entry("type_code", &self.type_code())?;
        m.serialize_entry("element_size", &self.element_size())?;
        m.serialize_entry("permanent", &self.permanent())?;
        m.serialize_entry("offset", &self.offset)?;
        m.serialize_entry("size", &self.data.len())?;
        m.serialize_entry("numbers", &self.numbers())?;
        if self.element_size() == 4 {
            m.serialize_entry("words", &self.words())?;
        }
        if self.element_size() == 1
            && self
                .data
                .iter()
                .all(|b| (0x20..0x7f).contains(b) || *b == 0)
        {
            m.serialize_entry("text", &super::metadata::chunk_text(&self.data))?;
        }
        m.end()
    }
}

/// The parsed `FLDS` chunk.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Fields {
    pub fields: Vec<Field>,
    /// True when the bytes split into fields exactly.
    pub parsed: bool,
    /// The chunk data as stored.
    #[serde(skip)]
    pub raw: Vec<u8>,
}

fn split(data: &[u8], base: u64, align: usize) -> Option<Vec<Field>> {
    let mut out = Vec::new();
    let mut pos = 0usize;
    while pos < data.len() {
        let head = data.get(pos..pos + 8)?;
        let id = [head[0], head[1], head[2], head[3]];
        let size = u32::from_be_bytes([head[4], head[5], head[6], head[7]]) as usize;
        let body = data.get(pos + 8..(pos + 8).checked_add(size)?)?;
        out.push(Field {
            id,
            data: body.to_vec(),
            offset: base + pos as u64,
        });
        pos = (pos + 8 + size).div_ceil(align) * align;
    }
    (pos == data.len()).then_some(out)
}

impl Fields {
    /// Parses `FLDS` data that starts at file offset `offset`.
    pub fn parse(data: &[u8], offset: u64, warnings: &mut Vec<Diagnostic>) -> Fields {
        let fields = split(data, offset, 4).or_else(|| split(data, offset, 1));
        if fields.is_none() {
            warnings.push(Diagnostic::warning(
                "unparsed-fields",
                offset,
                format!(
                    "FLDS ({} bytes) does not split into id/size/data fields; kept as raw bytes",
                    data.len()
                ),
            ));
        }
        Fields {
            parsed: fields.is_some(),
            fields: fields.unwrap_or_default(),
            raw: data.to_vec(),
        }
    }

    /// Builds the chunk from fields (4-byte padded).
    pub fn from_fields(fields: Vec<Field>) -> Fields {
        let mut raw = Vec::new();
        for f in &fields {
            raw.extend_from_slice(&f.id);
            raw.extend_from_slice(&(f.data.len() as u32).to_be_bytes());
            raw.extend_from_slice(&f.data);
            while raw.len() % 4 != 0 {
                raw.push(0);
            }
        }
        Fields {
            fields,
            parsed: true,
            raw,
        }
    }

    /// The chunk data (the stored bytes, unchanged).
    pub fn encode(&self) -> Vec<u8> {
        self.raw.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_fields_and_keeps_bytes() {
        let window = Field {
            id: *b"DWN\x14",
            data: [0i32, 0, 639, 479]
                .iter()
                .flat_map(|v| v.to_be_bytes())
                .collect(),
            offset: 0,
        };
        let name = Field {
            id: *b"NAM\x01",
            data: b"beauty".to_vec(),
            offset: 0,
        };
        let built = Fields::from_fields(vec![window, name]);
        let mut w = Vec::new();
        let parsed = Fields::parse(&built.raw, 1000, &mut w);
        assert!(parsed.parsed && w.is_empty());
        assert_eq!(parsed.fields[0].words(), [0, 0, 639, 479]);
        assert!(parsed.fields[0].permanent());
        assert_eq!(parsed.fields[1].name(), "NAM");
        assert_eq!(parsed.fields[1].offset, 1000 + 24);
        assert_eq!(parsed.encode(), built.raw);
        let junk = Fields::parse(&[1, 2, 3], 0, &mut w);
        assert!(!junk.parsed && w.len() == 1);
        assert_eq!(junk.encode(), [1, 2, 3]);
    }
}
