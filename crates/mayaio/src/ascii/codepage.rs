//! Double-byte code pages, as far as reading Maya ASCII cares: where a character ends.
//!
//! In the double-byte code pages Maya writes on Windows — 932 (Shift_JIS), 936 (GBK),
//! 949 (Unified Hangul) and 950 (Big5) — a lead byte (0x81 and up) starts a two-byte
//! character whose second byte may be any of 0x40..0x7E in 932, 936 and 950, and so may
//! be `\` (0x5C): `表` is `95 5C` in Shift_JIS. A string must therefore be read per
//! character of the file's code page, or the trail byte of `表` escapes whatever follows
//! it (`"A表B"` reads back as `A稗`, the bytes `95 42`) and a `表` before the closing quote
//! swallows the quote.
//!
//! Maya escapes per character: it holds strings as Unicode (UTF-8 since Maya 2011) and
//! escapes `"`, `\`, newline, tab and carriage return before converting the text to the
//! file's code page, so the trail byte of `表` is written as it is (`"A\x95\x5cB"`), and a
//! real backslash after it is `\\` as everywhere. (Inferred from that design and from
//! Maya's reader, which decodes the code page before it parses; no public file with such
//! a character was found to confirm it byte for byte.) Reading here follows the same rule: a lead byte followed
//! by a valid trail byte is one character and never an escape; a backslash escapes the
//! whole character after it. A lead byte followed by something that cannot be a trail
//! byte (a quote, a line end) stands alone, as Windows' `IsDBCSLeadByte` tokenising does.
//!
//! | code page | lead bytes | trail bytes | `\` can be a trail byte |
//! |---|---|---|---|
//! | 932 Shift_JIS | 81–9F, E0–FC | 40–7E, 80–FC | yes (`表 ソ 能 十 ...`) |
//! | 936 GBK | 81–FE | 40–7E, 80–FE | yes (`乗 俓 僜 ...`) |
//! | 949 UHC | 81–FE | 41–5A, 61–7A, 81–FE | no |
//! | 950 Big5 | 81–FE | 40–7E, A1–FE | yes (`許 功 吒 ...`) |
//!
//! No trail byte is ever `"`, `;`, `/` or a line end, so only escapes inside strings change.

use encoding_rs::Encoding;

/// How a file's code page groups bytes into characters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum CodePage {
    /// UTF-8 and every single-byte code page: a backslash is always one byte and no
    /// multi-byte character contains the byte 0x5C.
    #[default]
    SingleByte,
    /// 932: Shift_JIS (Windows-31J).
    ShiftJis,
    /// 936: GBK.
    Gbk,
    /// 949: Unified Hangul Code.
    Uhc,
    /// 950: Big5.
    Big5,
}

impl CodePage {
    /// The code page of a file whose strings are in `encoding` (see
    /// [`super::header::encoding_for_codeset`]).
    pub fn of_encoding(encoding: &'static Encoding) -> CodePage {
        if encoding == encoding_rs::SHIFT_JIS {
            CodePage::ShiftJis
        } else if encoding == encoding_rs::GBK || encoding == encoding_rs::GB18030 {
            CodePage::Gbk
        } else if encoding == encoding_rs::EUC_KR {
            CodePage::Uhc
        } else if encoding == encoding_rs::BIG5 {
            CodePage::Big5
        } else {
            CodePage::SingleByte
        }
    }

    /// True for the four double-byte code pages.
    #[inline]
    pub fn is_double_byte(self) -> bool {
        self != CodePage::SingleByte
    }

    #[inline]
    fn is_lead(self, b: u8) -> bool {
        match self {
            CodePage::SingleByte => false,
            CodePage::ShiftJis => matches!(b, 0x81..=0x9F | 0xE0..=0xFC),
            CodePage::Gbk | CodePage::Uhc | CodePage::Big5 => matches!(b, 0x81..=0xFE),
        }
    }

    #[inline]
    fn is_trail(self, b: u8) -> bool {
        match self {
            CodePage::SingleByte => false,
            CodePage::ShiftJis => matches!(b, 0x40..=0x7E | 0x80..=0xFC),
            CodePage::Gbk => matches!(b, 0x40..=0x7E | 0x80..=0xFE),
            CodePage::Uhc => matches!(b, 0x41..=0x5A | 0x61..=0x7A | 0x81..=0xFE),
            CodePage::Big5 => matches!(b, 0x40..=0x7E | 0xA1..=0xFE),
        }
    }

    /// The length in bytes of the character starting at `data[i]`: 2 for a lead byte
    /// followed by a trail byte, else 1 (0 at or past the end).
    #[inline]
    pub fn char_len(self, data: &[u8], i: usize) -> usize {
        match data.get(i) {
            None => 0,
            Some(&b) if self.is_lead(b) && data.get(i + 1).is_some_and(|&t| self.is_trail(t)) => 2,
            Some(_) => 1,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn characters_and_their_trail_bytes() {
        // 表 in Shift_JIS is 95 5C; in GBK 乗 is 81 5C; in Big5 許 is B3 5C.
        let (sjis, _, _) = encoding_rs::SHIFT_JIS.encode("A表B");
        assert_eq!(&*sjis, b"A\x95\x5cB");
        assert_eq!(CodePage::ShiftJis.char_len(&sjis, 1), 2);
        assert_eq!(CodePage::SingleByte.char_len(&sjis, 1), 1);
        let (gbk, _, _) = encoding_rs::GBK.encode("乗");
        assert_eq!(&*gbk, b"\x81\x5c");
        assert_eq!(CodePage::Gbk.char_len(&gbk, 0), 2);
        let (big5, _, _) = encoding_rs::BIG5.encode("許");
        assert_eq!(&*big5, b"\xb3\x5c");
        assert_eq!(CodePage::Big5.char_len(&big5, 0), 2);
        // UHC has no 0x5C trail byte; half-width katakana are single bytes in 932.
        assert_eq!(CodePage::Uhc.char_len(b"\x81\x5c", 0), 1);
        assert_eq!(CodePage::ShiftJis.char_len(b"\xb1\x5c", 0), 1);
        // A lead byte before a quote stands alone; so does one at the end.
        assert_eq!(CodePage::ShiftJis.char_len(b"\x95\"", 0), 1);
        assert_eq!(CodePage::ShiftJis.char_len(b"\x95", 0), 1);
        assert_eq!(CodePage::ShiftJis.char_len(b"", 0), 0);
        assert_eq!(
            CodePage::of_encoding(encoding_rs::SHIFT_JIS),
            CodePage::ShiftJis
        );
        assert_eq!(
            CodePage::of_encoding(encoding_rs::WINDOWS_1252),
            CodePage::SingleByte
        );
        assert_eq!(
            CodePage::of_encoding(encoding_rs::UTF_8),
            CodePage::SingleByte
        );
    }
}
