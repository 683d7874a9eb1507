//! Telling file kinds apart by content (and by name only when content says nothing).
//!
//! One entry point for every face (CLI, Python, viewer, batch): [`sniff`] reads a bounded
//! prefix of an input once, through the decompression layer (a `.ma.gz` or `.Z` is seen
//! decompressed), and returns a [`Sniffed`]: the kind, the compression and the bytes it
//! read. Those same bytes are handed on ([`Sniffed::into_reader`], [`Sniffed::into_data`],
//! [`Sniffed::into_opener`]), so standard input, pipes and FIFOs are never read twice and
//! `-` works wherever a file name does. The rule itself, for bytes already in memory, is
//! [`detect`]; it looks at [`SNIFF_LEN`] bytes at most.

use std::io::{self, Read};
use std::sync::Arc;

use crate::iff::tag::Tag;
use crate::image::convert::FileFormat;
use crate::io::{Compression, Data, Opener};

/// How many leading (decompressed) bytes [`sniff`] reads and [`detect`] looks at.
pub const SNIFF_LEN: usize = 64 << 10;

/// What a file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FileKind {
    /// Maya ASCII scene (`//Maya ASCII` header, possibly after a UTF-8 byte-order mark or
    /// blank lines, or a `.ma` name).
    MayaAscii,
    /// Maya binary scene (`FOR4`/`FOR8` group of type `Maya`, or a `.mb` name).
    MayaBinary,
    /// Maya IFF image (`FOR4 ... CIMG`, or an `.iff` name).
    IffImage,
    /// Any other IFF / flib structured file (nCache, ILBM, ...).
    Iff,
    /// A picture in a format other than Maya's IFF (PNG, TIFF, EXR, JPEG, PPM/PGM), by
    /// its magic bytes or its name: mayaio writes these but does not read them.
    Image,
    /// `.anim` animation file.
    Anim,
    /// ATOM animation file (`atomVersion` first, or an `.atom` name).
    Atom,
    /// `.mov` channel file (numbers only; recognised by name).
    Mov,
    Unknown,
}

impl FileKind {
    pub fn name(self) -> &'static str {
        match self {
            FileKind::MayaAscii => "maya-ascii",
            FileKind::MayaBinary => "maya-binary",
            FileKind::IffImage => "iff-image",
            FileKind::Iff => "iff",
            FileKind::Image => "image",
            FileKind::Anim => "anim",
            FileKind::Atom => "atom",
            FileKind::Mov => "mov",
            FileKind::Unknown => "unknown",
        }
    }
}

/// The kind of a (decompressed) file from its first bytes and its name: the one rule
/// [`sniff`] applies. At most [`SNIFF_LEN`] bytes of `bytes` are looked at, so a whole
/// file may be passed. Content decides first; the name only when content says nothing.
pub fn detect(name: &str, bytes: &[u8]) -> FileKind {
    let head = &bytes[..bytes.len().min(SNIFF_LEN)];
    if starts_like_scene(head) {
        return FileKind::MayaAscii;
    }
    if head.len() >= 12 && Tag::from_slice(&head[..4]).is_some_and(|t| t.group_kind().is_some()) {
        let type_at = |off: usize| head.get(off..off + 4);
        let types = [type_at(8), type_at(16)];
        if types.iter().flatten().any(|t| *t == b"CIMG") {
            return FileKind::IffImage;
        }
        if types.iter().flatten().any(|t| *t == b"Maya") {
            return FileKind::MayaBinary;
        }
        return FileKind::Iff;
    }
    match image_magic(head) {
        Some(FileFormat::Iff) => return FileKind::Iff,
        Some(_) => return FileKind::Image,
        None => {}
    }
    match first_statement(head) {
        Some("animVersion") => return FileKind::Anim,
        Some("atomVersion") => return FileKind::Atom,
        _ => {}
    }
    let lower = name.to_ascii_lowercase();
    let lower = lower
        .strip_suffix(".gz")
        .or_else(|| lower.strip_suffix(".z"))
        .unwrap_or(&lower);
    let by_suffix = [
        (".anim", FileKind::Anim),
        (".atom", FileKind::Atom),
        (".ma", FileKind::MayaAscii),
        (".mb", FileKind::MayaBinary),
        (".iff", FileKind::IffImage),
        (".mov", FileKind::Mov),
    ];
    if let Some((_, kind)) = by_suffix.iter().find(|(s, _)| lower.ends_with(s)) {
        return *kind;
    }
    if FileFormat::from_name(lower).is_some() {
        return FileKind::Image;
    }
    FileKind::Unknown
}

/// An input whose first bytes were read once and looked at: its kind, its compression,
/// and those bytes, handed on to whatever reads the input next.
pub struct Sniffed {
    /// What the input is ([`detect`] over the prefix and the name).
    pub kind: FileKind,
    /// The compression of the source (the prefix is already decompressed).
    pub compression: Compression,
    name: String,
    head: Vec<u8>,
    /// The unread rest; `None` when the prefix is the whole input.
    rest: Option<Box<dyn Read + Send>>,
    /// A regular file: reading it again by name gives the same bytes.
    regular: bool,
}

impl std::fmt::Debug for Sniffed {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Sniffed")
            .field("name", &self.name)
            .field("kind", &self.kind)
            .field("compression", &self.compression)
            .field("head", &self.head.len())
            .field("complete", &self.rest.is_none())
            .finish()
    }
}

/// Reads the first [`SNIFF_LEN`] decompressed bytes of `name` through `opener` (once:
/// short reads of pipes are retried until the prefix is full or the input ends) and tells
/// what the input is.
pub fn sniff(opener: &Opener, name: &str) -> crate::Result<Sniffed> {
    let (stream, head) = opener.stream_head(name, SNIFF_LEN)?;
    sniff_stream(name, stream, head)
}

/// `head`: the prefix already read by the opener (a regular file), else None.
fn sniff_stream(
    name: &str,
    stream: crate::io::Stream,
    head: Option<Vec<u8>>,
) -> crate::Result<Sniffed> {
    let mut reader = stream.reader;
    let head = match head {
        Some(head) => head,
        None => {
            let mut head = Vec::with_capacity(SNIFF_LEN.min(1 << 16));
            (&mut reader)
                .take(SNIFF_LEN as u64)
                .read_to_end(&mut head)
                .map_err(|e| crate::Error::io(name, e))?;
            head
        }
    };
    let complete = head.len() < SNIFF_LEN;
    Ok(Sniffed {
        kind: detect(name, &head),
        compression: stream.compression,
        name: name.to_string(),
        head,
        rest: (!complete).then_some(reader),
        regular: stream.regular,
    })
}

impl Sniffed {
    /// The name the input was opened by.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// True when the bytes read are the whole (decompressed) input.
    pub fn is_whole(&self) -> bool {
        self.rest.is_none()
    }

    /// A regular file: reading it again by name gives the same bytes (a stream, a pipe
    /// or a device does not: hand on [`Sniffed::into_data`] instead).
    pub fn is_regular(&self) -> bool {
        self.regular
    }

    /// The bytes read (decompressed; at most [`SNIFF_LEN`], fewer when the input is
    /// shorter).
    pub fn head(&self) -> &[u8] {
        &self.head
    }

    /// The picture format of an [`FileKind::Image`] (or IFF) input, by its magic bytes or
    /// its name.
    pub fn image_format(&self) -> Option<FileFormat> {
        image_magic(&self.head).or_else(|| FileFormat::from_name(&self.name))
    }

    /// What the input is, in words for a message: the kind's name, with the picture
    /// format for an image (`image (png)`).
    pub fn describe(&self) -> String {
        match (self.kind, self.image_format()) {
            (FileKind::Image, Some(f)) => format!("image ({})", f.name()),
            (kind, _) => kind.name().to_string(),
        }
    }

    /// The whole input again as a stream: the prefix, then the unread rest.
    pub fn into_reader(self) -> Box<dyn Read + Send> {
        let head = io::Cursor::new(self.head);
        match self.rest {
            Some(rest) => Box::new(head.chain(rest)),
            None => Box::new(head),
        }
    }

    /// The whole (decompressed) input in memory. A large uncompressed regular file is read
    /// again by name through `opener` (so it can be memory-mapped); anything else is the
    /// prefix followed by the rest of the one stream.
    pub fn into_data(self, opener: &Opener) -> crate::Result<Data> {
        let Some(mut rest) = self.rest else {
            return Ok(Data::Owned(self.head));
        };
        if self.regular && self.compression == Compression::None {
            return opener.read(&self.name);
        }
        let mut all = self.head;
        rest.read_to_end(&mut all)
            .map_err(|e| crate::Error::io(&self.name, e))?;
        Ok(Data::Owned(all))
    }

    /// An opener (otherwise `opener`) under which this input's name reads the bytes
    /// already read: whatever reads the input next by name (another command, a scene
    /// loader) gets them without reading a stream twice. A regular file longer than the
    /// prefix is read again by name (so that it can be memory-mapped).
    pub fn into_opener(self, opener: &Opener) -> crate::Result<Opener> {
        if self.regular && self.rest.is_some() {
            return Ok(opener.clone());
        }
        let name = self.name.clone();
        let file = self.regular && self.compression == Compression::None;
        let bytes = Arc::new(self.into_data(opener)?.into_vec());
        Ok(if file {
            opener.clone().with_file_content(&name, bytes)
        } else {
            opener.clone().with_content(&name, bytes)
        })
    }
}

/// True when the text starts like a Maya ASCII scene: `//Maya ASCII` (or `//Maya 20..`),
/// `requires maya` or `createNode `, after an optional UTF-8 byte-order mark and blank
/// space.
fn starts_like_scene(head: &[u8]) -> bool {
    let b = head.strip_prefix(BOM).unwrap_or(head);
    let start = b
        .iter()
        .position(|c| !c.is_ascii_whitespace())
        .unwrap_or(b.len());
    let b = &b[start..];
    b.starts_with(b"//Maya ASCII")
        || b.starts_with(b"//Maya 20")
        || b.starts_with(b"requires maya")
        || b.starts_with(b"createNode ")
}

/// The UTF-8 byte-order mark some editors put before `//Maya ASCII`.
pub const BOM: &[u8] = b"\xEF\xBB\xBF";

/// A picture format's magic bytes (the text formats PPM/PGM only with the blank that
/// follows their magic, so that text starting `P3` is not a picture).
fn image_magic(head: &[u8]) -> Option<FileFormat> {
    match FileFormat::sniff(head)? {
        FileFormat::Ppm | FileFormat::Pgm
            if !head.get(2).is_some_and(|c| c.is_ascii_whitespace()) =>
        {
            None
        }
        f => Some(f),
    }
}

/// The keyword that starts the first line after comments, when it is `animVersion` (an
/// `.anim` file) or `atomVersion` (an ATOM file).
fn first_statement(head: &[u8]) -> Option<&'static str> {
    let head = head.strip_prefix(BOM).unwrap_or(head);
    let text = String::from_utf8_lossy(head);
    let line = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with("//") && !l.starts_with('#'))?;
    ["animVersion", "atomVersion"]
        .into_iter()
        .find(|k| line.starts_with(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn detects_by_content_first() {
        assert_eq!(
            detect("x.bin", b"//Maya ASCII 2024 scene\n"),
            FileKind::MayaAscii
        );
        assert_eq!(detect("x", b"FOR4\0\0\0\x10CIMGTBHD"), FileKind::IffImage);
        assert_eq!(
            detect("x", b"FOR8\0\0\0\0\0\0\0\0\0\0\0\x10MayaFOR8"),
            FileKind::MayaBinary
        );
        assert_eq!(detect("x", b"FORM\0\0\0\x10ILBMBMHD"), FileKind::Iff);
        assert_eq!(detect("a", b"// c\nanimVersion 1.1;\n"), FileKind::Anim);
        assert_eq!(detect("jump.txt", b"atomVersion 1.0;\n"), FileKind::Atom);
        assert_eq!(detect("jump.atom", b""), FileKind::Atom);
        assert_eq!(detect("x.ma", b"atomVersion 1.0;\n"), FileKind::Atom);
        assert_eq!(detect("walk.mov", b"1 2 3\n"), FileKind::Mov);
        assert_eq!(detect("a.ma.gz", b""), FileKind::MayaAscii);
        assert_eq!(detect("a.txt", b"hello"), FileKind::Unknown);
    }

    #[test]
    fn a_bom_or_blank_lines_do_not_hide_a_scene() {
        assert_eq!(
            detect("x.txt", b"\xEF\xBB\xBF//Maya ASCII 2024 scene\n"),
            FileKind::MayaAscii
        );
        assert_eq!(detect("-", b"\n\n//Maya ASCII 2020\n"), FileKind::MayaAscii);
        assert_eq!(
            detect("-", b"requires maya \"2024\";\n"),
            FileKind::MayaAscii
        );
        assert_eq!(
            detect("-", b"\xEF\xBB\xBFatomVersion 1.0;\n"),
            FileKind::Atom
        );
    }

    #[test]
    fn pictures_and_empty_files_are_what_they_are() {
        assert_eq!(detect("x.ma", b"\x89PNG\r\n\x1a\n\0\0"), FileKind::Image);
        assert_eq!(detect("x.png", b""), FileKind::Image);
        assert_eq!(detect("x.iff", b""), FileKind::IffImage);
        assert_eq!(detect("x.iff", b"FOR4\0\0"), FileKind::Iff);
        assert_eq!(detect("x.mb", b""), FileKind::MayaBinary);
        assert_eq!(detect("x", b"P3 2 2 255\n"), FileKind::Image);
        assert_eq!(detect("x", b"P3x"), FileKind::Unknown);
    }

    fn sniffed(text: &[u8], chunk: usize) -> crate::Result<(Sniffed, Opener)> {
        // A source that hands out `chunk` bytes at a time, like a slow pipe.
        struct Slow(Vec<u8>, usize, usize);
        impl Read for Slow {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                let n = buf.len().min(self.2).min(self.0.len() - self.1);
                buf[..n].copy_from_slice(&self.0[self.1..self.1 + n]);
                self.1 += n;
                Ok(n)
            }
        }
        let stream = crate::io::Stream {
            compression: Compression::None,
            regular: false,
            reader: Box::new(Slow(text.to_vec(), 0, chunk)),
        };
        Ok((sniff_stream("-", stream, None)?, Opener::new()))
    }

    #[test]
    fn a_sniffed_stream_gives_every_byte_back_once() -> Result<(), Box<dyn std::error::Error>> {
        let mut text = b"\xEF\xBB\xBF//Maya ASCII 2024 scene\n".to_vec();
        text.extend((0..200_000u32).map(|i| (i % 251) as u8));
        let (s, opener) = sniffed(&text, 7)?;
        assert_eq!(s.kind, FileKind::MayaAscii);
        assert_eq!(s.head().len(), SNIFF_LEN);
        let mut back = Vec::new();
        s.into_reader().read_to_end(&mut back)?;
        assert_eq!(back, text);
        let (s, _) = sniffed(&text, 4093)?;
        assert_eq!(&*s.into_data(&opener)?, &text[..]);
        let (s, _) = sniffed(&text, 1 << 20)?;
        let shared = s.into_opener(&opener)?;
        assert_eq!(&*shared.read("-")?, &text[..]);
        assert_eq!(&*shared.read("-")?, &text[..]);
        Ok(())
    }

    #[test]
    fn compressed_files_are_sniffed_decompressed() -> Result<(), Box<dyn std::error::Error>> {
        let dir = tempfile::tempdir()?;
        let text = b"\xEF\xBB\xBF//Maya ASCII 2024 scene\nrequires maya \"2024\";\n".repeat(3000);
        let path = dir.path().join("a.ma.gz");
        std::fs::write(&path, Compression::Gzip.compress(&text))?;
        let name = path.to_string_lossy().into_owned();
        let opener = Opener::new();
        let s = sniff(&opener, &name)?;
        assert_eq!(
            (s.kind, s.compression),
            (FileKind::MayaAscii, Compression::Gzip)
        );
        assert_eq!(&*s.into_data(&opener)?, &text[..]);
        Ok(())
    }
}
