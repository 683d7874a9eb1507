//! Transparent compression: gzip (`.gz`) through flate2, Unix compress (`.Z`) through
//! [`super::lzw`].

/// A whole-stream compression.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Compression {
    None,
    /// gzip, `.gz`.
    Gzip,
    /// Unix `compress`, `.Z`.
    Lzw,
}

/// Multi-member gzip reader (what `gzip -d` accepts).
pub type GzipReader<R> = flate2::read::MultiGzDecoder<R>;

impl Compression {
    /// The compression a file name asks for by its suffix.
    pub fn from_name(name: &str) -> Compression {
        if name.ends_with(".gz") {
            Compression::Gzip
        } else if name.ends_with(".Z") {
            Compression::Lzw
        } else {
            Compression::None
        }
    }

    /// The compression the first bytes show. Neither magic can start an uncompressed IFF,
    /// Maya ASCII or .anim file, so sniffing is safe.
    pub fn sniff(head: &[u8]) -> Compression {
        match head {
            [0x1f, 0x8b, ..] => Compression::Gzip,
            [0x1f, 0x9d, ..] => Compression::Lzw,
            _ => Compression::None,
        }
    }

    /// Compresses a whole buffer.
    pub fn compress(self, data: &[u8]) -> Vec<u8> {
        match self {
            Compression::None => data.to_vec(),
            Compression::Gzip => {
                use std::io::Write;
                let mut enc =
                    flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::default());
                // Writing to a Vec cannot fail.
                let _ = enc.write_all(data);
                enc.finish().unwrap_or_default()
            }
            Compression::Lzw => super::lzw::compress_lzw(data),
        }
    }

    /// Decompresses a whole buffer within the default [`super::Limits`]; errors are located
    /// (compressed byte offset).
    pub fn decompress(self, data: &[u8], name: &str) -> crate::Result<Vec<u8>> {
        match self {
            Compression::None => Ok(data.to_vec()),
            kind => super::inflate::read_all(
                super::inflate::inflate(data, kind, name, super::Limits::default()),
                name,
                data.len().saturating_mul(4),
            ),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gzip_round_trip_and_sniff() {
        let data = b"//Maya ASCII 2024 scene\n".repeat(100);
        for kind in [Compression::Gzip, Compression::Lzw] {
            let packed = kind.compress(&data);
            assert_eq!(Compression::sniff(&packed), kind);
            assert_eq!(kind.decompress(&packed, "x").unwrap(), data);
        }
        assert_eq!(Compression::from_name("a.ma.gz"), Compression::Gzip);
        assert_eq!(Compression::from_name("a.iff.Z"), Compression::Lzw);
        assert_eq!(Compression::from_name("a.z"), Compression::None);
        assert!(Compression::Gzip.decompress(b"\x1f\x8bjunk", "j").is_err());
    }
}
