//! Conversion between Maya IFF and PNG, TIFF, OpenEXR, PPM/PGM and JPEG (imgcvt's job),
//! through the `image` and `exr` crates; plus depth pictures and side-by-side previews.
//!
//! - Colour samples keep their bit depth where the target can hold it (PNG, TIFF, PPM:
//!   8 or 16; JPEG: 8; EXR: 32-bit float, so 8- and 16-bit values come back exactly).
//! - Depth becomes a float channel named `Z` in EXR (the stored values, unchanged) and a
//!   `ZBUF` buffer in IFF. Other formats cannot hold it: ask for a depth picture (near =
//!   white, far = dark gray, nothing hit = black) with [`DepthOutput::Picture`] or
//!   [`ConvertOptions::depth_to`].
//! - Alpha is copied as it is; Maya renders are premultiplied while PNG, TIFF and JPEG
//!   readers usually expect straight alpha: [`ConvertOptions::unpremultiply`] converts.
//! - Rows are top-down everywhere (the IFF reader and writer flip).

use std::io::Cursor;

use crate::error::Error;
use crate::io::Opener;

use super::encode::{self, WriteOptions};
use super::file::ImageFile;
use super::header::{Bits, Channels, Compression};
use super::metadata::Metadata;
use super::pixels::{DepthStats, Image, Samples};

/// A file format `convert` reads or writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FileFormat {
    Iff,
    Png,
    Tiff,
    Exr,
    Ppm,
    Pgm,
    Jpeg,
}

impl FileFormat {
    /// The format a file name's extension names (`.gz` / `.Z` suffixes are looked past).
    pub fn from_name(name: &str) -> Option<FileFormat> {
        let lower = name.to_ascii_lowercase();
        let lower = lower
            .strip_suffix(".gz")
            .or_else(|| lower.strip_suffix(".z"))
            .unwrap_or(&lower);
        let ext = lower.rsplit_once('.').map(|(_, e)| e)?;
        Self::parse(ext)
    }

    /// Parses a format name (`png`, `tif`, `jpg`, ...).
    pub fn parse(text: &str) -> Option<FileFormat> {
        Some(match text.to_ascii_lowercase().as_str() {
            "iff" | "maya" => FileFormat::Iff,
            "png" => FileFormat::Png,
            "tif" | "tiff" => FileFormat::Tiff,
            "exr" => FileFormat::Exr,
            "ppm" | "pnm" => FileFormat::Ppm,
            "pgm" => FileFormat::Pgm,
            "jpg" | "jpeg" => FileFormat::Jpeg,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            FileFormat::Iff => "iff",
            FileFormat::Png => "png",
            FileFormat::Tiff => "tiff",
            FileFormat::Exr => "exr",
            FileFormat::Ppm => "ppm",
            FileFormat::Pgm => "pgm",
            FileFormat::Jpeg => "jpeg",
        }
    }

    /// The format of some bytes, by their magic numbers.
    pub fn sniff(head: &[u8]) -> Option<FileFormat> {
        Some(match head {
            [b'F', b'O', b'R', b'4' | b'M', ..] | [b'C', b'A', b'T', ..] => FileFormat::Iff,
            [0x89, b'P', b'N', b'G', ..] => FileFormat::Png,
            [b'I', b'I', 42, 0, ..] | [b'M', b'M', 0, 42, ..] => FileFormat::Tiff,
            [0x76, 0x2f, 0x31, 0x01, ..] => FileFormat::Exr,
            [0xff, 0xd8, 0xff, ..] => FileFormat::Jpeg,
            [b'P', b'5', ..] | [b'P', b'2', ..] => FileFormat::Pgm,
            [b'P', b'6', ..] | [b'P', b'3', ..] => FileFormat::Ppm,
            _ => return None,
        })
    }
}

/// What to do with depth when converting.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DepthOutput {
    /// Keep Z where the target can hold it (IFF, EXR), drop it elsewhere.
    #[default]
    Keep,
    /// Write the depth as a normalised grayscale picture instead of the colour.
    Picture,
    /// Leave depth out.
    Drop,
}

/// How to convert.
#[derive(Debug, Clone)]
pub struct ConvertOptions {
    /// Output format; by default from the output name's extension.
    pub format: Option<FileFormat>,
    /// Output bits per sample (default: the source's, 16 for float sources).
    pub bits: Option<Bits>,
    pub depth: DepthOutput,
    /// Also write a depth picture to this file.
    pub depth_to: Option<String>,
    /// Distances mapped to white and dark gray in depth pictures (default: the nearest
    /// and farthest hit).
    pub depth_range: Option<(f64, f64)>,
    /// IFF output compression.
    pub compression: Compression,
    pub premultiply: bool,
    pub unpremultiply: bool,
    /// JPEG quality, 1..=100.
    pub jpeg_quality: u8,
    pub threads: Option<usize>,
}

impl Default for ConvertOptions {
    fn default() -> Self {
        ConvertOptions {
            format: None,
            bits: None,
            depth: DepthOutput::Keep,
            depth_to: None,
            depth_range: None,
            compression: Compression::Rle,
            premultiply: false,
            unpremultiply: false,
            jpeg_quality: 95,
            threads: None,
        }
    }
}

/// A picture read by [`load`].
#[derive(Debug, Clone)]
pub struct Loaded {
    pub image: Image,
    pub format: FileFormat,
    /// IFF metadata, carried over to IFF outputs.
    pub metadata: Option<Metadata>,
    /// Warnings from the reader.
    pub warnings: Vec<crate::error::Diagnostic>,
}

fn image_error(name: &str, e: impl std::fmt::Display) -> Error {
    Error::format(0, "a readable picture", format!("{name}: {e}")).with_source(name)
}

/// Reads any supported picture (by content) from a logical file name.
pub fn load(opener: &Opener, name: &str) -> crate::Result<Loaded> {
    let data = opener.read(name)?;
    load_bytes(&data, name)
}

/// Reads any supported picture from bytes; `name` is used in messages only.
pub fn load_bytes(data: &[u8], name: &str) -> crate::Result<Loaded> {
    match FileFormat::sniff(data) {
        Some(FileFormat::Iff) => {
            let mut file = ImageFile::new(data).map_err(|e| e.with_source(name))?;
            file.set_source(name);
            let image = file.read().map_err(|e| e.with_source(name))?;
            let info = file.info();
            Ok(Loaded {
                image,
                format: FileFormat::Iff,
                metadata: Some(info.metadata),
                warnings: info.warnings,
            })
        }
        Some(FileFormat::Exr) => exr_io::load_exr(data, name),
        format => {
            let reader = image::ImageReader::new(Cursor::new(data))
                .with_guessed_format()
                .map_err(|e| image_error(name, e))?;
            let dynamic = reader.decode().map_err(|e| image_error(name, e))?;
            Ok(Loaded {
                image: from_dynamic(dynamic)?,
                format: format.unwrap_or(FileFormat::Png),
                metadata: None,
                warnings: Vec::new(),
            })
        }
    }
}

fn quantize(v: f32, bits: Bits) -> u32 {
    let max = bits.max_value() as f32;
    if v.is_nan() {
        return 0;
    }
    (v.clamp(0.0, 1.0) * max).round() as u32
}

fn from_floats(values: &[f32], bits: Bits) -> Samples {
    match bits {
        Bits::Eight => Samples::U8(values.iter().map(|&v| quantize(v, bits) as u8).collect()),
        Bits::Sixteen => Samples::U16(values.iter().map(|&v| quantize(v, bits) as u16).collect()),
    }
}

/// An `image` crate picture as an [`Image`] (floats become 16-bit).
pub fn from_dynamic(d: image::DynamicImage) -> crate::Result<Image> {
    use image::DynamicImage as D;
    let (w, h) = (d.width(), d.height());
    let (channels, samples) = match d {
        D::ImageLuma8(b) => (Channels::Gray, Samples::U8(b.into_raw())),
        D::ImageLumaA8(b) => (Channels::GrayAlpha, Samples::U8(b.into_raw())),
        D::ImageRgb8(b) => (Channels::Rgb, Samples::U8(b.into_raw())),
        D::ImageRgba8(b) => (Channels::Rgba, Samples::U8(b.into_raw())),
        D::ImageLuma16(b) => (Channels::Gray, Samples::U16(b.into_raw())),
        D::ImageLumaA16(b) => (Channels::GrayAlpha, Samples::U16(b.into_raw())),
        D::ImageRgb16(b) => (Channels::Rgb, Samples::U16(b.into_raw())),
        D::ImageRgba16(b) => (Channels::Rgba, Samples::U16(b.into_raw())),
        D::ImageRgb32F(b) => (Channels::Rgb, from_floats(&b.into_raw(), Bits::Sixteen)),
        D::ImageRgba32F(b) => (Channels::Rgba, from_floats(&b.into_raw(), Bits::Sixteen)),
        other => (Channels::Rgba, Samples::U16(other.into_rgba16().into_raw())),
    };
    Image::new(w, h, channels, samples)
}

/// The colour part of an [`Image`] as an `image` crate picture.
pub fn to_dynamic(img: &Image) -> crate::Result<image::DynamicImage> {
    use image::{DynamicImage as D, ImageBuffer};
    let Some(samples) = &img.pixels else {
        return Err(Error::Invalid("the image has no colour channels".into()));
    };
    let (w, h) = (img.width, img.height);
    let bad = || Error::Invalid("sample buffer does not match the image size".into());
    Ok(match (samples, img.channels) {
        (Samples::U8(v), Channels::Gray | Channels::Alpha) => {
            D::ImageLuma8(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (Samples::U8(v), Channels::GrayAlpha) => {
            D::ImageLumaA8(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (Samples::U8(v), Channels::Rgb) => {
            D::ImageRgb8(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (Samples::U8(v), Channels::Rgba) => {
            D::ImageRgba8(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (Samples::U16(v), Channels::Gray | Channels::Alpha) => {
            D::ImageLuma16(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (Samples::U16(v), Channels::GrayAlpha) => {
            D::ImageLumaA16(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (Samples::U16(v), Channels::Rgb) => {
            D::ImageRgb16(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (Samples::U16(v), Channels::Rgba) => {
            D::ImageRgba16(ImageBuffer::from_raw(w, h, v.clone()).ok_or_else(bad)?)
        }
        (_, Channels::None) => return Err(Error::Invalid("no colour channels".into())),
    })
}

/// OpenEXR through the `exr` crate (its prelude would shadow this module's names).
mod exr_io {
    use std::io::Cursor;

    use exr::prelude::*;

    pub(super) fn load_exr(data: &[u8], name: &str) -> crate::Result<super::Loaded> {
        let exr_image = read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_buffered(Cursor::new(data))
            .map_err(|e| super::image_error(name, e))?;
        let layer = exr_image.layer_data;
        let (w, h) = (layer.size.width(), layer.size.height());
        let find = |names: &[&str]| {
            layer.channel_data.list.iter().find(|c| {
                let full = c.name.to_string();
                let last = full
                    .rsplit('.')
                    .next()
                    .unwrap_or(&full)
                    .to_ascii_uppercase();
                names.contains(&last.as_str())
            })
        };
        let values =
            |c: &AnyChannel<FlatSamples>| c.sample_data.values_as_f32().collect::<Vec<f32>>();
        let (r, g, b) = (find(&["R"]), find(&["G"]), find(&["B"]));
        let y = find(&["Y"]);
        let a = find(&["A"]);
        let z = find(&["Z", "DEPTH"]);
        let mut planes: Vec<Vec<f32>> = Vec::new();
        let channels = match (r, g, b, y) {
            (Some(r), Some(g), Some(b), _) => {
                planes.extend([values(r), values(g), values(b)]);
                if a.is_some() {
                    super::Channels::Rgba
                } else {
                    super::Channels::Rgb
                }
            }
            (_, _, _, Some(y)) => {
                planes.push(values(y));
                if a.is_some() {
                    super::Channels::GrayAlpha
                } else {
                    super::Channels::Gray
                }
            }
            _ if a.is_some() => super::Channels::Alpha,
            _ => super::Channels::None,
        };
        if let Some(a) = a {
            planes.push(values(a));
        }
        let n = w * h;
        let pixels = (channels != super::Channels::None).then(|| {
            let nc = planes.len();
            let mut inter = vec![0f32; n * nc];
            for (c, p) in planes.iter().enumerate() {
                for (i, v) in p.iter().enumerate().take(n) {
                    inter[i * nc + c] = *v;
                }
            }
            super::from_floats(&inter, super::Bits::Sixteen)
        });
        let depth = z.map(values);
        if pixels.is_none() && depth.is_none() {
            return Err(super::image_error(
                name,
                "no R/G/B, Y, A or Z channel in the first layer",
            ));
        }
        let image = super::Image {
            width: w as u32,
            height: h as u32,
            channels,
            pixels,
            depth,
        };
        image.validate()?;
        Ok(super::Loaded {
            image,
            format: super::FileFormat::Exr,
            metadata: None,
            warnings: Vec::new(),
        })
    }
}

/// Encodes an [`Image`] as EXR: colour as 32-bit float channels (R G B A, Y, A), depth
/// as a float channel `Z`, block by block ([`super::exr_out`]).
pub fn encode_exr(img: &Image) -> crate::Result<Vec<u8>> {
    let mut out = Cursor::new(Vec::new());
    super::exr_out::write_image(&mut out, img, None)?;
    Ok(out.into_inner())
}

/// A depth buffer as an 8-bit grayscale picture: near = 255, far = 32, nothing hit = 0.
/// `range` gives the distances for near and far (default: the nearest and farthest hit).
pub fn depth_picture(depth: &[f32], range: Option<(f64, f64)>) -> Vec<u8> {
    let (near, far) = range.unwrap_or_else(|| {
        DepthStats::of(depth)
            .and_then(|s| Some((s.nearest?, s.farthest?)))
            .unwrap_or((0.0, 1.0))
    });
    let span = far - near;
    depth
        .iter()
        .map(|&z| match super::pixels::distance(z) {
            None => 0,
            Some(d) if span.abs() < 1e-12 => {
                if d <= near {
                    255
                } else {
                    32
                }
            }
            Some(d) => {
                let t = ((d - near) / span).clamp(0.0, 1.0);
                (255.0 - t * 223.0).round() as u8
            }
        })
        .collect()
}

/// The depth of an image as a grayscale [`Image`] (see [`depth_picture`]).
pub fn depth_image(img: &Image, range: Option<(f64, f64)>) -> crate::Result<Image> {
    let depth = img
        .depth
        .as_ref()
        .ok_or_else(|| Error::Invalid("the image has no depth (Z) buffer".into()))?;
    Image::new(
        img.width,
        img.height,
        Channels::Gray,
        Samples::U8(depth_picture(depth, range)),
    )
}

/// A preview: colour (RGB), alpha and depth as pictures side by side, 8-bit RGB.
pub fn preview(img: &Image, depth_range: Option<(f64, f64)>) -> crate::Result<Image> {
    let (w, h) = (img.width as usize, img.height as usize);
    let mut panels: Vec<Vec<[u8; 3]>> = Vec::new();
    if let Some(samples) = &img.pixels {
        let v = samples.to_u8();
        let nc = img.channels.count();
        let colour: Vec<[u8; 3]> = match img.channels {
            Channels::Rgb | Channels::Rgba => {
                v.chunks_exact(nc).map(|p| [p[0], p[1], p[2]]).collect()
            }
            Channels::Gray | Channels::GrayAlpha => v.chunks_exact(nc).map(|p| [p[0]; 3]).collect(),
            Channels::Alpha | Channels::None => Vec::new(),
        };
        if !colour.is_empty() {
            panels.push(colour);
        }
        if let Some(a) = img.channels.alpha_index() {
            panels.push(v.chunks_exact(nc).map(|p| [p[a]; 3]).collect());
        }
    }
    if let Some(d) = &img.depth {
        panels.push(
            depth_picture(d, depth_range)
                .into_iter()
                .map(|g| [g; 3])
                .collect(),
        );
    }
    let gap = 4usize;
    let total_w = panels.len() * w + (panels.len().saturating_sub(1)) * gap;
    let mut out = vec![64u8; total_w * h * 3];
    for (k, panel) in panels.iter().enumerate() {
        let x0 = k * (w + gap);
        for y in 0..h {
            for x in 0..w {
                let o = (y * total_w + x0 + x) * 3;
                out[o..o + 3].copy_from_slice(&panel[y * w + x]);
            }
        }
    }
    Image::new(total_w as u32, h as u32, Channels::Rgb, Samples::U8(out))
}

/// The image at the bit depth the options ask for (unchanged without one).
fn bits_applied(img: Image, options: &ConvertOptions) -> Image {
    match options.bits {
        Some(bits) => with_bits(&img, bits),
        None => img,
    }
}

/// Premultiplies or unpremultiplies as the options ask.
fn alpha_applied(img: &mut Image, options: &ConvertOptions) {
    if options.premultiply {
        img.premultiply();
    }
    if options.unpremultiply {
        img.unpremultiply();
    }
}

fn with_bits(img: &Image, bits: Bits) -> Image {
    let mut out = img.clone();
    out.pixels = img.pixels.as_ref().map(|p| match bits {
        Bits::Eight => Samples::U8(p.to_u8()),
        Bits::Sixteen => Samples::U16(p.to_u16()),
    });
    out
}

/// Encodes a picture in a format other than IFF.
pub fn encode_other(
    img: &Image,
    format: FileFormat,
    options: &ConvertOptions,
) -> crate::Result<Vec<u8>> {
    let mut img = bits_applied(img.clone(), options);
    if format == FileFormat::Exr {
        return encode_exr(&img);
    }
    if img.pixels.is_none() {
        // A depth map: show it.
        img = depth_image(&img, options.depth_range)?;
    }
    let dynamic = to_dynamic(&img)?;
    let fail =
        |e: image::ImageError| Error::Invalid(format!("{} encoding failed: {e}", format.name()));
    let mut out = Cursor::new(Vec::new());
    match format {
        // Into the Vec itself (PNG needs no seeking), the encoder `write_to` would pick:
        // the compressor's many small writes are then a Vec's, inlined, where a Cursor's
        // `write_all` was a call each in some builds (+21% instructions on a 4k picture).
        FileFormat::Png => dynamic
            .write_with_encoder(image::codecs::png::PngEncoder::new(out.get_mut()))
            .map_err(fail)?,
        FileFormat::Tiff => dynamic
            .write_to(&mut out, image::ImageFormat::Tiff)
            .map_err(fail)?,
        FileFormat::Jpeg => {
            // JPEG holds 8-bit RGB or gray; alpha is dropped (premultiplied colour is the
            // picture over black).
            let flat = match img.channels {
                Channels::Gray | Channels::GrayAlpha | Channels::Alpha => {
                    image::DynamicImage::ImageLuma8(dynamic.to_luma8())
                }
                _ => image::DynamicImage::ImageRgb8(dynamic.to_rgb8()),
            };
            let q = options.jpeg_quality.clamp(1, 100);
            flat.write_with_encoder(image::codecs::jpeg::JpegEncoder::new_with_quality(
                &mut out, q,
            ))
            .map_err(fail)?
        }
        FileFormat::Ppm | FileFormat::Pgm => {
            use image::codecs::pnm::{PnmEncoder, PnmSubtype, SampleEncoding};
            let sixteen = img.bits() == Some(Bits::Sixteen);
            let (subtype, flat) = if format == FileFormat::Pgm {
                let f = if sixteen {
                    image::DynamicImage::ImageLuma16(dynamic.to_luma16())
                } else {
                    image::DynamicImage::ImageLuma8(dynamic.to_luma8())
                };
                (PnmSubtype::Graymap(SampleEncoding::Binary), f)
            } else {
                let f = if sixteen {
                    image::DynamicImage::ImageRgb16(dynamic.to_rgb16())
                } else {
                    image::DynamicImage::ImageRgb8(dynamic.to_rgb8())
                };
                (PnmSubtype::Pixmap(SampleEncoding::Binary), f)
            };
            flat.write_with_encoder(PnmEncoder::new(&mut out).with_subtype(subtype))
                .map_err(fail)?
        }
        FileFormat::Exr | FileFormat::Iff => unreachable_format()?,
    }
    Ok(out.into_inner())
}

fn unreachable_format() -> crate::Result<()> {
    Err(Error::Invalid(
        "internal: IFF and EXR are encoded elsewhere".into(),
    ))
}

/// Writes `img` to `name` in `format` (atomic for paths).
pub fn save(
    opener: &Opener,
    name: &str,
    img: &Image,
    format: FileFormat,
    metadata: Option<&Metadata>,
    options: &ConvertOptions,
) -> crate::Result<()> {
    if format == FileFormat::Iff {
        let img = bits_applied(img.clone(), options);
        let write = WriteOptions {
            compression: options.compression,
            metadata: metadata.cloned().unwrap_or_default(),
            threads: options.threads,
            ..WriteOptions::default()
        };
        return encode::write_with(opener, name, &img, &write);
    }
    let bytes = encode_other(img, format, options)?;
    let mut out = opener.create(name)?;
    std::io::Write::write_all(&mut out, &bytes).map_err(|e| Error::io(name, e))?;
    out.commit()
}

/// What a conversion did.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ConvertReport {
    pub input_format: FileFormat,
    pub output_format: FileFormat,
    pub width: u32,
    pub height: u32,
    /// Depth was present but the output format cannot hold it.
    pub depth_dropped: bool,
    pub depth_picture: Option<String>,
    pub warnings: Vec<crate::error::Diagnostic>,
}

/// Converts `src` to `dst` (formats by content and by extension).
pub fn convert(
    opener: &Opener,
    src: &str,
    dst: &str,
    options: &ConvertOptions,
) -> crate::Result<ConvertReport> {
    if options.premultiply && options.unpremultiply {
        return Err(Error::Invalid(
            "choose premultiply or unpremultiply, not both".into(),
        ));
    }
    crate::io::ensure_not_input(src, dst)?;
    let format = match options.format.or_else(|| FileFormat::from_name(dst)) {
        Some(f) => f,
        None => {
            return Err(Error::Invalid(format!(
                "cannot tell the output format from '{dst}': use an extension (.iff .png .tif .exr .ppm .pgm .jpg) or a format option"
            )))
        }
    };
    let data = opener.read(src)?;
    let streamed = format == FileFormat::Exr
        && options.depth != DepthOutput::Picture
        && options.depth_to.is_none()
        && FileFormat::sniff(&data) == Some(FileFormat::Iff);
    if streamed {
        return iff_to_exr(opener, &data, src, dst, options);
    }
    let loaded = load_bytes(&data, src)?;
    let mut img = loaded.image;
    alpha_applied(&mut img, options);
    let mut depth_picture_path = None;
    if let Some(path) = &options.depth_to {
        let picture = depth_image(&img, options.depth_range)?;
        let f = FileFormat::from_name(path).unwrap_or(FileFormat::Png);
        save(opener, path, &picture, f, None, options)?;
        depth_picture_path = Some(path.clone());
    }
    let has_depth = img.depth.is_some();
    let mut depth_dropped = false;
    let out = match options.depth {
        DepthOutput::Picture => depth_image(&img, options.depth_range)?,
        DepthOutput::Drop if img.pixels.is_some() => Image { depth: None, ..img },
        _ => {
            if has_depth
                && img.pixels.is_some()
                && !matches!(format, FileFormat::Iff | FileFormat::Exr)
            {
                depth_dropped = true;
                Image { depth: None, ..img }
            } else {
                img
            }
        }
    };
    save(opener, dst, &out, format, loaded.metadata.as_ref(), options)?;
    Ok(ConvertReport {
        input_format: loaded.format,
        output_format: format,
        width: out.width,
        height: out.height,
        depth_dropped,
        depth_picture: depth_picture_path,
        warnings: loaded.warnings,
    })
}

/// IFF to EXR without the whole picture in memory: the IFF decoded tile by tile
/// ([`ImageFile::rows`]) and the EXR written block by block ([`super::exr_out`]). The same
/// pixel budget as a whole read applies to the image; what is held at once is the tiles
/// crossing the rows being written and those rows.
fn iff_to_exr(
    opener: &Opener,
    data: &[u8],
    src: &str,
    dst: &str,
    options: &ConvertOptions,
) -> crate::Result<ConvertReport> {
    let mut file = ImageFile::new(data).map_err(|e| e.with_source(src))?;
    file.set_source(src);
    let (width, height) = (file.width(), file.height());
    let read = super::decode::ReadOptions {
        threads: options.threads,
        ..Default::default()
    };
    read.validate(width, height)
        .map_err(|e| e.with_source(src))?;
    let format = &file.structure().format;
    let read = super::decode::ReadOptions {
        // Drop leaves depth out of a colour image, never out of a depth map.
        depth: !(options.depth == DepthOutput::Drop && format.channels != Channels::None),
        ..read
    };
    let mut rows = file.rows(&read).map_err(|e| e.with_source(src))?;
    let layout = super::exr_out::ExrLayout {
        width,
        height,
        channels: rows.channels(),
        depth: rows.has_depth(),
    };
    let next = |y: u32, count: u32| -> crate::Result<Image> {
        if y != rows.position() {
            return Err(Error::Invalid(format!(
                "internal: rows from {y} asked, the IFF is at row {}",
                rows.position()
            )));
        }
        let mut img = rows.next_rows(count).map_err(|e| e.with_source(src))?;
        alpha_applied(&mut img, options);
        Ok(bits_applied(img, options))
    };
    let mut out = opener.create(dst)?;
    if out.is_seekable() {
        super::exr_out::write_exr(&mut out, layout, options.threads, next)?;
    } else {
        let mut bytes = Cursor::new(Vec::new());
        super::exr_out::write_exr(&mut bytes, layout, options.threads, next)?;
        std::io::Write::write_all(&mut out, bytes.get_ref()).map_err(|e| Error::io(dst, e))?;
    }
    out.commit()?;
    Ok(ConvertReport {
        input_format: FileFormat::Iff,
        output_format: FileFormat::Exr,
        width,
        height,
        depth_dropped: false,
        depth_picture: None,
        warnings: file.info().warnings,
    })
}
