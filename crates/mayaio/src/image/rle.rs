//! The IL library's run-length code, one byte plane at a time.
//!
//! A packet starts with a header byte `h`: `count = (h & 0x7f) + 1`; when `h & 0x80` the
//! next byte repeats `count` times, otherwise `count` literal bytes follow. A tile holds
//! one stream per byte plane, concatenated; each decodes to exactly one plane and packets
//! never cross planes.
//!
//! The encoder packs exactly as Maya and OpenImageIO do (so that files are byte-identical
//! to theirs): a run starts wherever the next two bytes are equal and takes the longest
//! run (at most 128); otherwise a literal extends until just before the next three equal
//! bytes, or to 128 bytes. The decoder accepts any valid packing (Photoshop's differs).

/// Why a stream did not decode to whole planes. Offsets are relative to the stream start.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RleError {
    /// A packet at `offset` would write `count` bytes into a plane with `room` left.
    Overrun {
        offset: usize,
        plane: usize,
        count: usize,
        room: usize,
    },
    /// The stream ended at `offset` with `filled` of `plane_len` bytes of `plane` decoded.
    Truncated {
        offset: usize,
        plane: usize,
        filled: usize,
        plane_len: usize,
    },
}

impl RleError {
    pub fn offset(&self) -> usize {
        match *self {
            RleError::Overrun { offset, .. } | RleError::Truncated { offset, .. } => offset,
        }
    }

    /// (expected, found) texts for a located error.
    pub fn describe(&self) -> (String, String) {
        match *self {
            RleError::Overrun {
                plane, count, room, ..
            } => (
                format!("an RLE packet that fits byte plane {plane} ({room} bytes left)"),
                format!("a packet of {count} bytes"),
            ),
            RleError::Truncated {
                plane,
                filled,
                plane_len,
                ..
            } => (
                format!("RLE data for {plane_len} bytes of byte plane {plane}"),
                format!("the end of the tile after {filled} bytes"),
            ),
        }
    }
}

/// Decodes consecutive planes of `plane_len` bytes into `dst` (whose length is a multiple
/// of `plane_len`). Returns the number of stream bytes used.
pub fn decode_planes(src: &[u8], dst: &mut [u8], plane_len: usize) -> Result<usize, RleError> {
    if plane_len == 0 {
        return Ok(0);
    }
    let mut pos = 0usize;
    for (plane, out) in dst.chunks_exact_mut(plane_len).enumerate() {
        let mut filled = 0usize;
        while filled < plane_len {
            let truncated = RleError::Truncated {
                offset: pos,
                plane,
                filled,
                plane_len,
            };
            let Some(&h) = src.get(pos) else {
                return Err(truncated);
            };
            let count = usize::from(h & 0x7f) + 1;
            let room = plane_len - filled;
            if count > room {
                return Err(RleError::Overrun {
                    offset: pos,
                    plane,
                    count,
                    room,
                });
            }
            if h & 0x80 != 0 {
                let Some(&v) = src.get(pos + 1) else {
                    return Err(truncated);
                };
                out[filled..filled + count].fill(v);
                pos += 2;
            } else {
                let Some(lit) = src.get(pos + 1..pos + 1 + count) else {
                    return Err(truncated);
                };
                out[filled..filled + count].copy_from_slice(lit);
                pos += 1 + count;
            }
            filled += count;
        }
    }
    Ok(pos)
}

/// The smallest stream that can decode to `planes` planes of `plane_len` bytes: one
/// two-byte run packet per 128 bytes.
pub fn min_encoded_len(planes: usize, plane_len: usize) -> u64 {
    planes as u64 * 2 * (plane_len as u64).div_ceil(128)
}

const LO: u64 = 0x0101_0101_0101_0101;
const HI: u64 = 0x8080_8080_8080_8080;

/// Eight bytes from `s[i..]`, little-endian.
fn word(s: &[u8], i: usize) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&s[i..i + 8]);
    u64::from_le_bytes(b)
}

/// Index of the first zero byte of `v` (exact for the first one), if any.
fn first_zero_byte(v: u64) -> Option<usize> {
    let found = v.wrapping_sub(LO) & !v & HI;
    (found != 0).then(|| found.trailing_zeros() as usize / 8)
}

/// How many bytes from the start of `s` equal `v`.
fn run_length(s: &[u8], v: u8) -> usize {
    let pattern = LO * u64::from(v);
    let mut i = 0;
    while i + 8 <= s.len() {
        let diff = word(s, i) ^ pattern;
        if diff != 0 {
            return i + diff.trailing_zeros() as usize / 8;
        }
        i += 8;
    }
    i + s[i..].iter().take_while(|&&b| b == v).count()
}

/// Where the first three equal bytes start in `s`, eight positions at a time.
fn first_triple(s: &[u8]) -> Option<usize> {
    let mut i = 0;
    while i + 10 <= s.len() {
        let (a, b, c) = (word(s, i), word(s, i + 1), word(s, i + 2));
        if let Some(k) = first_zero_byte((a ^ b) | (b ^ c)) {
            return Some(i + k);
        }
        i += 8;
    }
    s[i..]
        .windows(3)
        .position(|w| w[0] == w[1] && w[1] == w[2])
        .map(|k| i + k)
}

/// Appends the packets of one plane to `out`.
pub fn encode_plane(src: &[u8], out: &mut Vec<u8>) {
    let mut p = 0usize;
    while p < src.len() {
        let rest = &src[p..(p + 128).min(src.len())];
        if rest.len() > 1 && rest[0] == rest[1] {
            let count = run_length(rest, rest[0]);
            out.push(0x80 | (count - 1) as u8);
            out.push(rest[0]);
            p += count;
        } else {
            // A literal stops before three equal bytes so that they can start a run (a
            // triple only counts when it ends inside this packet's 128-byte window).
            let count = first_triple(rest).unwrap_or(rest.len());
            out.push((count - 1) as u8);
            out.extend_from_slice(&rest[..count]);
            p += count;
        }
    }
}

/// Appends the encoding of every plane; the planes are `src` in `plane_len` pieces.
pub fn encode_planes(src: &[u8], plane_len: usize, out: &mut Vec<u8>) {
    if plane_len == 0 {
        return;
    }
    for plane in src.chunks(plane_len) {
        encode_plane(plane, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn enc(src: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        encode_plane(src, &mut out);
        out
    }

    fn dec(src: &[u8], len: usize) -> Vec<u8> {
        let mut out = vec![0; len];
        assert_eq!(decode_planes(src, &mut out, len).unwrap(), src.len());
        out
    }

    #[test]
    fn packs_like_maya() {
        // A pair starts a run; a literal stops before a triple.
        assert_eq!(enc(&[5, 5, 1, 2]), [0x81, 5, 0x01, 1, 2]);
        assert_eq!(enc(&[1, 2, 3, 3, 3]), [0x01, 1, 2, 0x82, 3]);
        // A pair inside a literal stays literal.
        assert_eq!(enc(&[1, 2, 2, 3]), [0x03, 1, 2, 2, 3]);
        assert_eq!(enc(&[7]), [0x00, 7]);
        assert_eq!(enc(&[]), [] as [u8; 0]);
        // Runs and literals stop at 128.
        let run = enc(&[9; 300]);
        assert_eq!(run, [0xff, 9, 0xff, 9, 0xab, 9]);
        let lit: Vec<u8> = (0..200u32).map(|i| (i * 7 % 251) as u8).collect();
        let packed = enc(&lit);
        assert_eq!(packed[0], 0x7f);
        assert_eq!(packed[129], 200 - 128 - 1);
        assert_eq!(dec(&packed, 200), lit);
    }

    #[test]
    fn round_trips_noise() {
        let mut x = 0x1234_5678u32;
        for len in [1usize, 2, 3, 127, 128, 129, 4096] {
            let data: Vec<u8> = (0..len)
                .map(|_| {
                    x ^= x << 13;
                    x ^= x >> 17;
                    x ^= x << 5;
                    // Few values, so that runs and triples are common.
                    (x % 3) as u8
                })
                .collect();
            assert_eq!(dec(&enc(&data), len), data);
        }
    }

    /// The packing rule written out byte by byte, as a reference for the fast scanner.
    fn reference(src: &[u8]) -> Vec<u8> {
        let mut out = Vec::new();
        let mut p = 0;
        while p < src.len() {
            let max = (src.len() - p).min(128);
            if max > 1 && src[p] == src[p + 1] {
                let mut n = 2;
                while n < max && src[p + n] == src[p] {
                    n += 1;
                }
                out.extend([0x80 | (n - 1) as u8, src[p]]);
                p += n;
            } else {
                let mut n = 1;
                while n < max {
                    if n >= 2 && src[p + n - 2] == src[p + n - 1] && src[p + n - 1] == src[p + n] {
                        n -= 2;
                        break;
                    }
                    n += 1;
                }
                out.push((n - 1) as u8);
                out.extend_from_slice(&src[p..p + n]);
                p += n;
            }
        }
        out
    }

    #[test]
    fn fast_scanner_packs_like_the_reference() {
        let mut x = 0x9e37_79b9u32;
        for len in 0..600usize {
            for alphabet in [2u32, 3, 7, 256] {
                let data: Vec<u8> = (0..len)
                    .map(|i| {
                        x ^= x << 13;
                        x ^= x >> 17;
                        x ^= x << 5;
                        if i % 50 < 20 {
                            9
                        } else {
                            (x % alphabet) as u8
                        }
                    })
                    .collect();
                assert_eq!(
                    enc(&data),
                    reference(&data),
                    "len {len} alphabet {alphabet}"
                );
            }
        }
    }

    #[test]
    fn rejects_overruns_and_truncation() {
        let mut out = [0u8; 8];
        // A run of 5 into a plane of 4 crosses the plane boundary.
        let e = decode_planes(&[0x84, 1], &mut out, 4).unwrap_err();
        assert_eq!(
            e,
            RleError::Overrun {
                offset: 0,
                plane: 0,
                count: 5,
                room: 4
            }
        );
        let e = decode_planes(&[0x83, 1, 0x02, 1], &mut out, 4).unwrap_err();
        assert!(matches!(e, RleError::Truncated { plane: 1, .. }));
        assert_eq!(e.offset(), 2);
        assert_eq!(min_encoded_len(4, 4096), 4 * 2 * 32);
    }
}
