//! One level of decoding, bounded: base64 runs (standard and URL-safe alphabets) and zlib
//! streams, to show and match what a payload hides. Nothing decoded is ever run.

use std::io::Read;

use base64::engine::general_purpose::{GeneralPurpose, GeneralPurposeConfig};
use base64::engine::DecodePaddingMode;
use base64::Engine;

/// Shortest run of base64 characters treated as a payload.
pub const MIN_RUN: usize = 40;
/// Most decoded bytes kept per payload.
pub const MAX_OUT: usize = 4 << 20;

/// A decoded payload.
#[derive(Debug, Clone)]
pub struct Decoded {
    /// Offset of the encoded run in the text it came from.
    pub at: usize,
    /// Length of the encoded run.
    pub len: usize,
    /// `base64`, `base64+zlib` or `zlib`.
    pub how: &'static str,
    pub bytes: Vec<u8>,
    /// The output was cut at [`MAX_OUT`].
    pub truncated: bool,
}

/// The base64 characters of either alphabet (and `=`), as a table: one load per byte.
const B64: [bool; 256] = {
    let mut t = [false; 256];
    let mut b = 0;
    while b < 256 {
        let c = b as u8;
        t[b] = c.is_ascii_alphanumeric() || matches!(c, b'+' | b'/' | b'-' | b'_' | b'=');
        b += 1;
    }
    t
};

fn is_b64(b: u8) -> bool {
    B64[b as usize]
}

fn engine() -> GeneralPurpose {
    let config = GeneralPurposeConfig::new()
        .with_decode_padding_mode(DecodePaddingMode::Indifferent)
        .with_decode_allow_trailing_bits(true);
    GeneralPurpose::new(&base64::alphabet::STANDARD, config)
}

fn engine_url() -> GeneralPurpose {
    let config = GeneralPurposeConfig::new()
        .with_decode_padding_mode(DecodePaddingMode::Indifferent)
        .with_decode_allow_trailing_bits(true);
    GeneralPurpose::new(&base64::alphabet::URL_SAFE, config)
}

/// Runs of base64 characters of at least [`MIN_RUN`] bytes: (start, end).
pub fn base64_runs(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < text.len() {
        if !is_b64(text[i]) {
            i += 1;
            continue;
        }
        let start = i;
        while i < text.len() && is_b64(text[i]) {
            i += 1;
        }
        if i - start >= MIN_RUN && looks_encoded(&text[start..i]) {
            out.push((start, i));
        }
    }
    out
}

/// Not an identifier or a word: base64 of real data mixes cases and digits.
fn looks_encoded(run: &[u8]) -> bool {
    let upper = run.iter().filter(|b| b.is_ascii_uppercase()).count();
    let lower = run.iter().filter(|b| b.is_ascii_lowercase()).count();
    let digit = run.iter().filter(|b| b.is_ascii_digit()).count();
    upper * 10 >= run.len() && lower * 10 >= run.len() && (digit > 0 || run.len() > 200)
}

/// The fraction of a value that is base64 runs (a payload store when high).
pub fn base64_share(text: &[u8]) -> f64 {
    if text.is_empty() {
        return 0.0;
    }
    let n: usize = base64_runs(text).iter().map(|(s, e)| e - s).sum();
    n as f64 / text.len() as f64
}

/// Decodes a base64 run (either alphabet; padding optional), bounded.
pub fn base64(run: &[u8]) -> Option<Vec<u8>> {
    // Decode at most what yields MAX_OUT bytes (whole quanta).
    let cap = (MAX_OUT / 3 * 4).min(run.len());
    let run = &run[..cap - cap % 4];
    let trimmed: &[u8] = {
        let end = run.iter().rposition(|&b| b != b'=').map_or(0, |p| p + 1);
        &run[..end]
    };
    let url = trimmed.iter().any(|&b| b == b'-' || b == b'_');
    let std = trimmed.iter().any(|&b| b == b'+' || b == b'/');
    if url && std {
        return None;
    }
    if url {
        engine_url().decode(trimmed).ok()
    } else {
        engine().decode(trimmed).ok()
    }
}

/// Inflates a zlib stream, bounded; `None` when it is not one.
pub fn zlib(data: &[u8]) -> Option<(Vec<u8>, bool)> {
    let first = *data.first()?;
    let second = *data.get(1)?;
    if first & 0x0f != 8 || (u16::from(first) << 8 | u16::from(second)) % 31 != 0 {
        return None;
    }
    let mut out = Vec::new();
    let mut dec = flate2::read::ZlibDecoder::new(data).take(MAX_OUT as u64 + 1);
    match dec.read_to_end(&mut out) {
        Ok(_) => {}
        // A cut stream still shows its beginning.
        Err(_) if !out.is_empty() => {}
        Err(_) => return None,
    }
    let truncated = out.len() > MAX_OUT;
    out.truncate(MAX_OUT);
    Some((out, truncated))
}

/// Every payload in `text`: base64 runs (inflated when they hold zlib), at most `limit`.
pub fn payloads(text: &[u8], limit: usize) -> Vec<Decoded> {
    let mut out = Vec::new();
    for (s, e) in base64_runs(text).into_iter().take(limit) {
        let Some(bytes) = base64(&text[s..e]) else {
            continue;
        };
        let cut = (e - s) > MAX_OUT / 3 * 4;
        match zlib(&bytes) {
            Some((inflated, truncated)) => out.push(Decoded {
                at: s,
                len: e - s,
                how: "base64+zlib",
                bytes: inflated,
                truncated: truncated || cut,
            }),
            None => out.push(Decoded {
                at: s,
                len: e - s,
                how: "base64",
                bytes,
                truncated: cut,
            }),
        }
    }
    out
}

/// Folds string concatenation (`"ab" + "cd"`, `'ab' + 'cd'`) so that split markers match.
/// `None` when there is none (nothing is copied then).
pub fn fold_concatenation(text: &[u8]) -> Option<Vec<u8>> {
    let blank = |b: u8| matches!(b, b' ' | b'\t' | b'\r' | b'\n' | b'\\');
    let skip = |mut j: usize| {
        while text.get(j).is_some_and(|&b| blank(b)) {
            j += 1;
        }
        j
    };
    let mut out: Option<Vec<u8>> = None;
    // `text[..copied]` is in `out` (with the joins dropped).
    let mut copied = 0;
    let mut i = 0;
    while let Some(q) = memchr::memchr2(b'"', b'\'', text.get(i..).unwrap_or_default()) {
        let q = i + q;
        // A closing quote, spaces, '+', spaces, an opening quote: drop them all.
        let j = skip(q + 1);
        if text.get(j) == Some(&b'+') {
            let k = skip(j + 1);
            if matches!(text.get(k), Some(b'"' | b'\'')) {
                let o = out.get_or_insert_with(|| Vec::with_capacity(text.len()));
                o.extend_from_slice(text.get(copied..q).unwrap_or_default());
                copied = k + 1;
                i = k + 1;
                continue;
            }
        }
        i = q + 1;
    }
    let mut out = out?;
    out.extend_from_slice(text.get(copied..).unwrap_or_default());
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_and_zlib_one_level() {
        let code = b"import maya.cmds as cmds\nprint('hello world, this is a payload')\n";
        let enc = base64::engine::general_purpose::URL_SAFE.encode(code);
        let text = format!("python(\"exec(base64.urlsafe_b64decode('{enc}'))\")");
        let p = payloads(text.as_bytes(), 8);
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].bytes, code);
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::default());
        std::io::Write::write_all(&mut z, code).unwrap();
        let zb = z.finish().unwrap();
        let enc = base64::engine::general_purpose::STANDARD.encode(&zb);
        let p = payloads(enc.as_bytes(), 8);
        assert_eq!(p[0].how, "base64+zlib");
        assert_eq!(p[0].bytes, code);
        assert!(payloads(b"just_a_long_identifier_name_without_any_mixture_here", 8).is_empty());
    }

    #[test]
    fn concatenation_folds() {
        assert_eq!(
            fold_concatenation(b"x = \"vacc\" + \"ine_gene\"").unwrap(),
            b"x = \"vaccine_gene\""
        );
        assert!(fold_concatenation(b"a + b").is_none());
        assert_eq!(
            fold_concatenation(b"'a' + 'b' \\\n + \"c\" + d \"e\"+\"f").unwrap(),
            b"'abc\" + d \"ef"
        );
        assert!(fold_concatenation(b"\"a\" +").is_none());
    }
}
