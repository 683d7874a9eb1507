//! The bitmap header (`TBHD`): size, pixel aspect, channel flags, sample size, tile count,
//! compression and origin, in its 24-byte (old) and 32-byte forms.

use crate::error::Error;

/// `ILH_RGB`: red, green and blue samples.
pub const FLAG_RGB: u32 = 0x01;
/// `ILH_Alpha`: an alpha (mask) sample.
pub const FLAG_ALPHA: u32 = 0x02;
/// `ILH_Zbuffer`: a 32-bit float depth buffer in `ZBUF` tiles.
pub const FLAG_ZBUFFER: u32 = 0x04;
/// `ILH_Abuffer`: an A-buffer; no known writer produces it.
pub const FLAG_ABUFFER: u32 = 0x08;
/// `ILH_Black`: one luminance ("black") sample instead of RGB: a grayscale picture.
pub const FLAG_BLACK: u32 = 0x10;
/// Bits the IL library reserves for texture-mapping data (`ILH_Reserved`).
pub const FLAG_RESERVED_MAPPING: u32 = 0xffff_0000;

/// Which samples each pixel has besides depth, in the order every API returns them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Channels {
    /// No colour samples: a depth map or shadow map (Z only).
    None,
    Rgb,
    Rgba,
    /// Luminance only (`ILH_Black`).
    Gray,
    GrayAlpha,
    /// A matte: alpha only.
    Alpha,
}

impl Channels {
    /// Samples per pixel in `RGBA` tiles.
    pub fn count(self) -> usize {
        match self {
            Channels::None => 0,
            Channels::Gray | Channels::Alpha => 1,
            Channels::GrayAlpha => 2,
            Channels::Rgb => 3,
            Channels::Rgba => 4,
        }
    }

    /// Channel names in API order (the file stores them reversed).
    pub fn names(self) -> &'static [&'static str] {
        match self {
            Channels::None => &[],
            Channels::Rgb => &["R", "G", "B"],
            Channels::Rgba => &["R", "G", "B", "A"],
            Channels::Gray => &["Y"],
            Channels::GrayAlpha => &["Y", "A"],
            Channels::Alpha => &["A"],
        }
    }

    pub fn has_alpha(self) -> bool {
        matches!(self, Channels::Rgba | Channels::GrayAlpha | Channels::Alpha)
    }

    /// Index of the alpha channel in API order.
    pub fn alpha_index(self) -> Option<usize> {
        self.has_alpha().then(|| self.count() - 1)
    }

    /// The header flag bits for these channels (without `ILH_Zbuffer`).
    pub fn flags(self) -> u32 {
        match self {
            Channels::None => 0,
            Channels::Rgb => FLAG_RGB,
            Channels::Rgba => FLAG_RGB | FLAG_ALPHA,
            Channels::Gray => FLAG_BLACK,
            Channels::GrayAlpha => FLAG_BLACK | FLAG_ALPHA,
            Channels::Alpha => FLAG_ALPHA,
        }
    }

    /// The channels for `count` interleaved samples: 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA.
    pub fn for_count(count: usize) -> Option<Channels> {
        Some(match count {
            0 => Channels::None,
            1 => Channels::Gray,
            2 => Channels::GrayAlpha,
            3 => Channels::Rgb,
            4 => Channels::Rgba,
            _ => return None,
        })
    }

    /// Parses names such as `RGBA`, `RGB`, `Y`, `YA`, `A` (case-insensitive; `L`/`gray`
    /// for `Y`).
    pub fn parse(text: &str) -> Option<Channels> {
        Some(match text.to_ascii_lowercase().as_str() {
            "" | "none" | "z" => Channels::None,
            "rgb" => Channels::Rgb,
            "rgba" => Channels::Rgba,
            "y" | "l" | "gray" | "grey" => Channels::Gray,
            "ya" | "la" | "gray-alpha" | "grayalpha" => Channels::GrayAlpha,
            "a" | "alpha" => Channels::Alpha,
            _ => return None,
        })
    }

    pub fn label(self) -> &'static str {
        match self {
            Channels::None => "none",
            Channels::Rgb => "RGB",
            Channels::Rgba => "RGBA",
            Channels::Gray => "Y",
            Channels::GrayAlpha => "YA",
            Channels::Alpha => "A",
        }
    }
}

/// Bits per colour sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Bits {
    #[serde(rename = "8")]
    Eight,
    #[serde(rename = "16")]
    Sixteen,
}

impl Bits {
    pub fn bytes(self) -> usize {
        match self {
            Bits::Eight => 1,
            Bits::Sixteen => 2,
        }
    }

    pub fn bits(self) -> u32 {
        match self {
            Bits::Eight => 8,
            Bits::Sixteen => 16,
        }
    }

    /// The largest sample value.
    pub fn max_value(self) -> u32 {
        match self {
            Bits::Eight => 0xff,
            Bits::Sixteen => 0xffff,
        }
    }
}

/// How the header says tiles are compressed (each tile decides for itself in practice:
/// see [`super::tiles::Encoding`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Compression {
    None,
    Rle,
}

impl Compression {
    pub fn code(self) -> u32 {
        match self {
            Compression::None => 0,
            Compression::Rle => 1,
        }
    }

    pub fn parse(text: &str) -> Option<Compression> {
        match text.to_ascii_lowercase().as_str() {
            "none" | "raw" | "0" => Some(Compression::None),
            "rle" | "1" => Some(Compression::Rle),
            _ => None,
        }
    }
}

/// The `TBHD` chunk, field by field.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Header {
    pub width: u32,
    pub height: u32,
    /// Pixel aspect ratio numerator and denominator (`0/0` means square pixels).
    pub aspect_num: u16,
    pub aspect_den: u16,
    /// The raw flag word (`ILH_*`).
    pub flags: u32,
    /// 0 for 8-bit samples, 1 for 16-bit.
    pub bytes: u16,
    /// Tile count as declared.
    pub tiles: u16,
    /// The raw compression code (0 none, 1 RLE; 2 QRL and 3 QR4 are rejected).
    pub compression_code: u32,
    /// Origin (`orgx`, `orgy`); absent in the old 24-byte header.
    pub origin: Option<(i32, i32)>,
    /// 24 or 32.
    pub size: u32,
}

/// What the header describes, checked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Format {
    pub width: u32,
    pub height: u32,
    pub channels: Channels,
    pub bits: Bits,
    pub depth: bool,
    pub compression: Compression,
}

impl Format {
    /// Bytes of one pixel in an `RGBA` tile.
    pub fn colour_pixel_bytes(&self) -> usize {
        self.channels.count() * self.bits.bytes()
    }

    /// Pixels in the image.
    pub fn pixel_count(&self) -> u64 {
        u64::from(self.width) * u64::from(self.height)
    }
}

impl Header {
    /// Parses `TBHD` data; `offset` is where the data starts in the file (for errors).
    pub fn parse(data: &[u8], offset: u64) -> crate::Result<Header> {
        if data.len() != 24 && data.len() != 32 {
            return Err(Error::format(
                offset,
                "a TBHD chunk of 24 or 32 bytes",
                format!("{} bytes", data.len()),
            ));
        }
        let u32_at =
            |i: usize| u32::from_be_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]);
        let u16_at = |i: usize| u16::from_be_bytes([data[i], data[i + 1]]);
        Ok(Header {
            width: u32_at(0),
            height: u32_at(4),
            aspect_num: u16_at(8),
            aspect_den: u16_at(10),
            flags: u32_at(12),
            bytes: u16_at(16),
            tiles: u16_at(18),
            compression_code: u32_at(20),
            origin: (data.len() == 32).then(|| (u32_at(24) as i32, u32_at(28) as i32)),
            size: data.len() as u32,
        })
    }

    /// Encodes the header (24 bytes without an origin, else 32).
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(32);
        out.extend_from_slice(&self.width.to_be_bytes());
        out.extend_from_slice(&self.height.to_be_bytes());
        out.extend_from_slice(&self.aspect_num.to_be_bytes());
        out.extend_from_slice(&self.aspect_den.to_be_bytes());
        out.extend_from_slice(&self.flags.to_be_bytes());
        out.extend_from_slice(&self.bytes.to_be_bytes());
        out.extend_from_slice(&self.tiles.to_be_bytes());
        out.extend_from_slice(&self.compression_code.to_be_bytes());
        if let Some((x, y)) = self.origin {
            out.extend_from_slice(&(x as u32).to_be_bytes());
            out.extend_from_slice(&(y as u32).to_be_bytes());
        }
        out
    }

    /// Pixel aspect ratio as a number (`0/0` and `n/0` mean square pixels).
    pub fn pixel_aspect(&self) -> f64 {
        if self.aspect_den == 0 || self.aspect_num == 0 {
            1.0
        } else {
            f64::from(self.aspect_num) / f64::from(self.aspect_den)
        }
    }

    /// Checks the header and works out the format. `offset` is the TBHD data offset.
    pub fn format(&self, offset: u64) -> crate::Result<Format> {
        if self.width == 0 || self.height == 0 {
            return Err(Error::format(
                offset,
                "a width and height of at least 1",
                format!("{}x{}", self.width, self.height),
            ));
        }
        // Tile coordinates are 16-bit: nothing wider or taller can be stored.
        if self.width > 65536 || self.height > 65536 {
            return Err(Error::format(
                offset,
                "a width and height of at most 65536 (tile coordinates are 16-bit)",
                format!("{}x{}", self.width, self.height),
            ));
        }
        let flags = self.flags;
        if flags & FLAG_ABUFFER != 0 {
            return Err(Error::unsupported(
                offset + 12,
                "an A-buffer image (TBHD flag 0x08)",
            ));
        }
        let rgb = flags & FLAG_RGB != 0;
        let alpha = flags & FLAG_ALPHA != 0;
        let black = flags & FLAG_BLACK != 0;
        let channels = match (rgb, black, alpha) {
            (true, true, _) => {
                return Err(Error::format(
                    offset + 12,
                    "either RGB (0x01) or grayscale (0x10) channel flags",
                    format!("flags 0x{flags:08x} with both"),
                ))
            }
            (true, false, false) => Channels::Rgb,
            (true, false, true) => Channels::Rgba,
            (false, true, false) => Channels::Gray,
            (false, true, true) => Channels::GrayAlpha,
            (false, false, true) => Channels::Alpha,
            (false, false, false) => Channels::None,
        };
        let depth = flags & FLAG_ZBUFFER != 0;
        if channels == Channels::None && !depth {
            return Err(Error::format(
                offset + 12,
                "channel flags naming RGB, grayscale, alpha or Z",
                format!("flags 0x{flags:08x}"),
            ));
        }
        let bits = match self.bytes {
            0 => Bits::Eight,
            1 => Bits::Sixteen,
            n => {
                return Err(Error::format(
                    offset + 16,
                    "a sample size code of 0 (8-bit) or 1 (16-bit)",
                    n.to_string(),
                ))
            }
        };
        let compression = match self.compression_code {
            0 => Compression::None,
            1 => Compression::Rle,
            2 => return Err(Error::unsupported(offset + 20, "QRL compression (code 2)")),
            3 => return Err(Error::unsupported(offset + 20, "QR4 compression (code 3)")),
            n => {
                return Err(Error::format(
                    offset + 20,
                    "a compression code of 0 (none) or 1 (RLE)",
                    n.to_string(),
                ))
            }
        };
        Ok(Format {
            width: self.width,
            height: self.height,
            channels,
            bits,
            depth,
            compression,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tbhd(w: u32, h: u32, flags: u32, bytes: u16, compression: u32) -> Vec<u8> {
        Header {
            width: w,
            height: h,
            aspect_num: 1,
            aspect_den: 1,
            flags,
            bytes,
            tiles: 1,
            compression_code: compression,
            origin: Some((0, 0)),
            size: 32,
        }
        .encode()
    }

    #[test]
    fn parses_both_sizes_and_round_trips() {
        let data = tbhd(640, 480, 7, 1, 1);
        let h = Header::parse(&data, 20).unwrap();
        assert_eq!(h.encode(), data);
        let f = h.format(20).unwrap();
        assert_eq!(f.channels, Channels::Rgba);
        assert!(f.depth);
        assert_eq!(f.bits, Bits::Sixteen);
        let old = Header::parse(&data[..24], 20).unwrap();
        assert_eq!(old.origin, None);
        assert_eq!(old.encode(), data[..24]);
        assert!(Header::parse(&data[..20], 20).is_err());
    }

    #[test]
    fn channel_flags() {
        let f = |flags| {
            Header::parse(&tbhd(2, 2, flags, 0, 1), 0)
                .unwrap()
                .format(0)
        };
        assert_eq!(f(0x10).unwrap().channels, Channels::Gray);
        assert_eq!(f(0x12).unwrap().channels, Channels::GrayAlpha);
        assert_eq!(f(0x02).unwrap().channels, Channels::Alpha);
        assert_eq!(f(0x04).unwrap().channels, Channels::None);
        assert!(f(0x11).is_err());
        assert!(f(0).is_err());
        assert!(matches!(f(0x08), Err(Error::Unsupported { .. })));
    }

    #[test]
    fn rejects_unimplemented_compression_clearly() {
        let e = Header::parse(&tbhd(2, 2, 3, 0, 2), 40)
            .unwrap()
            .format(40)
            .unwrap_err();
        assert_eq!(e.location().unwrap().offset, 60);
        assert!(e.to_string().contains("QRL"));
        assert!(Header::parse(&tbhd(2, 2, 3, 2, 0), 0)
            .unwrap()
            .format(0)
            .is_err());
    }
}
