//! Bounded streams: decompression (gzip, `.Z`) and sources of unknown size (pipes,
//! devices, standard input) never produce more than the caller allows.
//!
//! A decompression bomb is a small file that inflates to a huge one (a 182 KB `.Z` of
//! 4 GB, a 9 MB `.ma.gz` of 2 GiB), and `/dev/zero` is an endless input. Both are cut off
//! by [`Limits`]: at most [`Limits::max_inflate`] bytes from any such stream (default
//! 4 GiB), and at most [`Limits::max_ratio`] decompressed bytes per compressed byte
//! (default 100:1; real Maya files reach about 10:1), once more than 16 MiB came out. The
//! error names the source, the limit and the compressed byte where it was crossed.
//! Decompression is a stream everywhere: no compressed file is held whole in memory.
//!
//! Process-wide defaults ([`set_default_limits`]) are what [`super::Opener::new`] starts
//! from; the CLI sets them from `--max-inflate` / `--max-inflate-ratio`, Python with
//! `mayaio.set_inflate_limits`.

use std::io::{self, Read};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use super::compress::{Compression, GzipReader};
use super::lzw::{LzwFault, LzwReader};

/// Default [`Limits::max_inflate`]: 4 GiB.
pub const DEFAULT_MAX_INFLATE: u64 = 4 << 30;
/// Default [`Limits::max_ratio`].
pub const DEFAULT_MAX_RATIO: u64 = 100;
/// Largest single read through a bounded stream.
const STEP: usize = 4 << 20;
/// Output below this size is never refused for its ratio (small files compress well).
pub const RATIO_FLOOR: u64 = 16 << 20;

static MAX_INFLATE: AtomicU64 = AtomicU64::new(DEFAULT_MAX_INFLATE);
static MAX_RATIO: AtomicU64 = AtomicU64::new(DEFAULT_MAX_RATIO);

/// How much a stream may produce. 0 means no limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Most bytes a decompressed stream, or a source whose size is not known in advance
    /// (pipe, device, standard input, `pipe:`), may produce.
    pub max_inflate: u64,
    /// Most decompressed bytes per compressed byte (checked past [`RATIO_FLOOR`]).
    pub max_ratio: u64,
}

impl Default for Limits {
    /// The process-wide defaults (see [`set_default_limits`]).
    fn default() -> Self {
        Limits {
            max_inflate: MAX_INFLATE.load(Ordering::Relaxed),
            max_ratio: MAX_RATIO.load(Ordering::Relaxed),
        }
    }
}

impl Limits {
    /// No limits at all (trusted inputs only).
    pub const UNLIMITED: Limits = Limits {
        max_inflate: 0,
        max_ratio: 0,
    };

    /// These limits, raised so that `len` bytes (a regular file's known size) fit.
    pub(crate) fn or_at_least(self, len: u64) -> Limits {
        let max_inflate = match self.max_inflate {
            0 => 0,
            m => m.max(len.saturating_add(1)),
        };
        Limits {
            max_inflate,
            ..self
        }
    }

    /// Parses a size such as `4GiB`, `500M`, `1000000`, `0` (no limit) or `none`.
    pub fn parse_size(text: &str) -> Option<u64> {
        let t = text.trim();
        if t.eq_ignore_ascii_case("none") || t.eq_ignore_ascii_case("unlimited") {
            return Some(0);
        }
        let split = t
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(t.len());
        let (number, unit) = t.split_at(split);
        let n: f64 = number.parse().ok()?;
        let unit = unit.trim().to_ascii_lowercase();
        let scale: f64 = match unit.trim_end_matches('b').trim_end_matches('i') {
            "" => 1.0,
            "k" => 1024.0,
            "m" => 1024.0 * 1024.0,
            "g" => 1024.0 * 1024.0 * 1024.0,
            "t" => 1024.0 * 1024.0 * 1024.0 * 1024.0,
            _ => return None,
        };
        let bytes = n * scale;
        (0.0..1.8e19).contains(&bytes).then_some(bytes as u64)
    }
}

/// Sets the limits every new [`super::Opener`] starts from (the CLI's options).
pub fn set_default_limits(limits: Limits) {
    MAX_INFLATE.store(limits.max_inflate, Ordering::Relaxed);
    MAX_RATIO.store(limits.max_ratio, Ordering::Relaxed);
}

/// Human form of a byte count for messages (`4 GiB`, `1048576 bytes`).
pub(crate) fn show_size(n: u64) -> String {
    const UNITS: [(u64, &str); 3] = [(1 << 30, "GiB"), (1 << 20, "MiB"), (1 << 10, "KiB")];
    for (scale, unit) in UNITS {
        if n >= scale && n.is_multiple_of(scale) {
            return format!("{} {unit}", n / scale);
        }
    }
    format!("{n} bytes")
}

/// A located error carried inside an `io::Error` (so that it survives `Read`); unwrapped
/// again by [`crate::Error::io`].
pub(crate) fn located(e: crate::Error) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidData, e)
}

/// Counts the bytes read through it (shared with the [`Bounded`] reader above).
struct Counted<R> {
    inner: R,
    count: Arc<AtomicU64>,
}

impl<R: Read> Read for Counted<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.count.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
}

/// A reader that fails once it produced more than the limits allow, and that locates the
/// decoder's own errors (compressed byte offset, decompressed bytes so far).
pub struct Bounded<R> {
    inner: R,
    name: String,
    kind: Compression,
    limits: Limits,
    produced: u64,
    consumed: Option<Arc<AtomicU64>>,
}

impl<R: Read> Bounded<R> {
    fn consumed(&self) -> u64 {
        self.consumed
            .as_ref()
            .map_or(self.produced, |c| c.load(Ordering::Relaxed))
    }

    fn over(&self) -> Option<crate::Error> {
        let limits = self.limits;
        let what = match self.kind {
            Compression::None => "bytes from a stream",
            _ => "decompressed bytes",
        };
        if limits.max_inflate > 0 && self.produced > limits.max_inflate {
            return Some(
                crate::Error::format(
                    self.consumed(),
                    format!(
                        "at most {} {what} (the --max-inflate limit; raise it to read this file)",
                        show_size(limits.max_inflate)
                    ),
                    "more",
                )
                .with_source(&self.name),
            );
        }
        let consumed = self.consumed().max(1);
        if self.kind != Compression::None
            && limits.max_ratio > 0
            && self.produced > RATIO_FLOOR
            && self.produced / consumed > limits.max_ratio
        {
            return Some(
                crate::Error::format(
                    consumed,
                    format!(
                        "at most {}:1 decompressed to compressed bytes (the --max-inflate-ratio limit; a decompression bomb?)",
                        limits.max_ratio
                    ),
                    format!("{} bytes from {consumed}", self.produced),
                )
                .with_source(&self.name),
            );
        }
        None
    }

    fn decoder_error(&self, e: io::Error) -> io::Error {
        if e.get_ref()
            .is_some_and(|inner| inner.downcast_ref::<crate::Error>().is_some())
        {
            return e;
        }
        let lzw = e
            .get_ref()
            .and_then(|inner| inner.downcast_ref::<LzwFault>());
        let (offset, found) = match lzw {
            Some(fault) => (fault.offset, fault.what.clone()),
            None => (self.consumed(), e.to_string()),
        };
        let expected = match self.kind {
            Compression::Gzip => "a valid gzip stream",
            Compression::Lzw => "a valid compress (.Z) stream",
            Compression::None => return e,
        };
        located(
            crate::Error::format(
                offset,
                expected,
                format!(
                    "{found} (compressed byte {offset}, after {} decompressed bytes)",
                    self.produced
                ),
            )
            .with_source(&self.name),
        )
    }
}

impl<R: Read> Read for Bounded<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        // Small steps, so that a limit is crossed by at most one step's bytes.
        let mut room = buf.len().min(STEP);
        if self.limits.max_inflate > 0 {
            let left = (self.limits.max_inflate + 1).saturating_sub(self.produced);
            room = room.min(usize::try_from(left).unwrap_or(usize::MAX).max(1));
        }
        let n = self
            .inner
            .read(&mut buf[..room])
            .map_err(|e| self.decoder_error(e))?;
        self.produced += n as u64;
        if let Some(e) = self.over() {
            return Err(located(e));
        }
        Ok(n)
    }
}

/// A stream of unknown size, cut off past `limits.max_inflate`.
pub(crate) fn bounded_stream<R: Read>(inner: R, name: &str, limits: Limits) -> Bounded<R> {
    Bounded {
        inner,
        name: name.to_string(),
        kind: Compression::None,
        limits,
        produced: 0,
        consumed: None,
    }
}

/// The decompressed stream of `raw` (compressed as `kind`), bounded.
pub(crate) fn inflate<'a, R: Read + Send + 'a>(
    raw: R,
    kind: Compression,
    name: &str,
    limits: Limits,
) -> Box<dyn Read + Send + 'a> {
    let count = Arc::new(AtomicU64::new(0));
    let counted = Counted {
        inner: raw,
        count: count.clone(),
    };
    let decoder: Box<dyn Read + Send + 'a> = match kind {
        Compression::None => return Box::new(bounded_stream(counted, name, limits)),
        Compression::Gzip => Box::new(GzipReader::new(counted)),
        Compression::Lzw => Box::new(LzwReader::new(counted)),
    };
    Box::new(Bounded {
        inner: decoder,
        name: name.to_string(),
        kind,
        limits,
        produced: 0,
        consumed: Some(count),
    })
}

/// Reads a whole (bounded) stream into memory.
pub(crate) fn read_all(mut r: impl Read, name: &str, hint: usize) -> crate::Result<Vec<u8>> {
    let mut out = Vec::with_capacity(hint);
    r.read_to_end(&mut out)
        .map_err(|e| crate::Error::io(name, e))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inflate_all(packed: &[u8], kind: Compression, limits: Limits) -> crate::Result<Vec<u8>> {
        read_all(inflate(packed, kind, "bomb.gz", limits), "bomb.gz", 0)
    }

    #[test]
    fn sizes_parse() {
        assert_eq!(Limits::parse_size("4GiB"), Some(4 << 30));
        assert_eq!(Limits::parse_size("500M"), Some(500 << 20));
        assert_eq!(Limits::parse_size("1.5k"), Some(1536));
        assert_eq!(Limits::parse_size("123"), Some(123));
        assert_eq!(Limits::parse_size("none"), Some(0));
        assert_eq!(Limits::parse_size("x"), None);
        assert_eq!(Limits::parse_size("5 parsecs"), None);
    }

    #[test]
    fn bombs_stop_at_the_limits_without_inflating_everything() {
        // 64 MiB of zeros: about 64 KiB of gzip, 1000:1.
        let plain = vec![0u8; 64 << 20];
        for kind in [Compression::Gzip, Compression::Lzw] {
            let packed = kind.compress(&plain);
            let ratio_only = Limits {
                max_inflate: 0,
                max_ratio: 100,
            };
            let e = inflate_all(&packed, kind, ratio_only).unwrap_err();
            let text = e.to_string();
            assert!(text.contains("bomb.gz") && text.contains("100:1"), "{text}");
            let size_only = Limits {
                max_inflate: 1 << 20,
                max_ratio: 0,
            };
            let e = inflate_all(&packed, kind, size_only).unwrap_err();
            assert!(e.to_string().contains("1 MiB"), "{e}");
            assert!(matches!(e, crate::Error::Format(_)), "{e:?}");
            let all = inflate_all(&packed, kind, Limits::UNLIMITED).unwrap();
            assert_eq!(all.len(), plain.len());
        }
    }

    #[test]
    fn corrupt_gzip_is_located_past_byte_zero() {
        let plain: Vec<u8> = (0..400_000u32).flat_map(|i| i.to_le_bytes()).collect();
        let mut packed = Compression::Gzip.compress(&plain);
        let mid = packed.len() / 2;
        for b in &mut packed[mid..mid + 64] {
            *b ^= 0x5a;
        }
        let e = inflate_all(&packed, Compression::Gzip, Limits::UNLIMITED).unwrap_err();
        let loc = e.location().expect("located").offset;
        assert!(loc > 0, "{e}");
        assert!(e.to_string().contains("decompressed bytes"), "{e}");
    }

    #[test]
    fn endless_streams_are_cut_off() {
        let zeros = std::io::repeat(0).take(10 << 20);
        let limits = Limits {
            max_inflate: 1 << 20,
            max_ratio: 0,
        };
        let e = read_all(bounded_stream(zeros, "/dev/zero", limits), "/dev/zero", 0).unwrap_err();
        assert!(e.to_string().contains("/dev/zero"), "{e}");
    }
}
