//! Telling file kinds apart by content (and by name only when content says nothing).

use crate::iff::tag::Tag;

/// What a file is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FileKind {
    /// Maya ASCII scene (`//Maya ASCII` header, or a `.ma` name).
    MayaAscii,
    /// Maya binary scene (`FOR4`/`FOR8` group of type `Maya`).
    MayaBinary,
    /// Maya IFF image (`FOR4 ... CIMG`).
    IffImage,
    /// Any other IFF / flib structured file (nCache, ILBM, ...).
    Iff,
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
            FileKind::Anim => "anim",
            FileKind::Atom => "atom",
            FileKind::Mov => "mov",
            FileKind::Unknown => "unknown",
        }
    }
}

/// Detects the kind of a (decompressed) file from its first bytes and its name.
pub fn detect(name: &str, head: &[u8]) -> FileKind {
    if head.starts_with(b"//Maya ASCII") {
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
    let lower = name.to_ascii_lowercase();
    let lower = lower
        .strip_suffix(".gz")
        .or_else(|| lower.strip_suffix(".z"))
        .unwrap_or(&lower);
    match first_statement(head) {
        Some("animVersion") => return FileKind::Anim,
        Some("atomVersion") => return FileKind::Atom,
        _ => {}
    }
    if lower.ends_with(".anim") {
        return FileKind::Anim;
    }
    if lower.ends_with(".atom") {
        return FileKind::Atom;
    }
    if lower.ends_with(".ma") {
        return FileKind::MayaAscii;
    }
    if lower.ends_with(".mov") {
        return FileKind::Mov;
    }
    FileKind::Unknown
}

/// The keyword that starts the first line after comments, when it is `animVersion` (an
/// `.anim` file) or `atomVersion` (an ATOM file).
fn first_statement(head: &[u8]) -> Option<&'static str> {
    let text = String::from_utf8_lossy(&head[..head.len().min(4096)]);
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
}
