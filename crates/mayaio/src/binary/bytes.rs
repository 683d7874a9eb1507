//! Byte tests on the short texts of chunks (plugs, attribute names: ~4-20 bytes), written
//! as word and byte loops: a libc `memcmp`/`memchr` call costs more than the compare on
//! texts this short, and the `.mb` load makes ~70,000 of them a 2.5 MB file (measured by
//! instructions, rig_example_02).

/// Whether `a` and `b` are the same bytes.
#[inline]
pub(crate) fn eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    let (mut wa, mut wb) = (a.chunks_exact(8), b.chunks_exact(8));
    for (x, y) in wa.by_ref().zip(wb.by_ref()) {
        if word_le(x) != word_le(y) {
            return false;
        }
    }
    wa.remainder()
        .iter()
        .zip(wb.remainder())
        .all(|(x, y)| x == y)
}

/// `s` without `prefix`, if it starts with it.
#[inline]
pub(crate) fn strip_prefix<'a>(s: &'a [u8], prefix: &[u8]) -> Option<&'a [u8]> {
    let (head, tail) = s.split_at_checked(prefix.len())?;
    eq(head, prefix).then_some(tail)
}

/// `s` without `suffix`, if it ends with it.
#[inline]
pub(crate) fn strip_suffix<'a>(s: &'a [u8], suffix: &[u8]) -> Option<&'a [u8]> {
    let (head, tail) = s.split_at_checked(s.len().checked_sub(suffix.len())?)?;
    eq(tail, suffix).then_some(head)
}

/// The first NUL byte of `data`: eight bytes a step (for chunk data, whose plug ends
/// within a few words; a string that may run to kilobytes is searched by memchr past its
/// first bytes instead: `value::Reader::cstr`, measured both ways).
pub(crate) fn first_nul(data: &[u8]) -> Option<usize> {
    const LOW: u64 = 0x0101_0101_0101_0101;
    const HIGH: u64 = 0x8080_8080_8080_8080;
    let mut words = data.chunks_exact(8);
    let mut at = 0;
    for w in words.by_ref() {
        let v = word_le(w);
        // The lowest flagged byte is a zero byte (a borrow only flags bytes above one).
        let zero = v.wrapping_sub(LOW) & !v & HIGH;
        if zero != 0 {
            return Some(at + (zero.trailing_zeros() / 8) as usize);
        }
        at += 8;
    }
    words
        .remainder()
        .iter()
        .position(|&b| b == 0)
        .map(|i| at + i)
}

/// Eight bytes as one little-endian word (`w` has eight).
#[inline]
fn word_le(w: &[u8]) -> u64 {
    u64::from_le_bytes(w.try_into().unwrap_or_default())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tests_are_the_slices_own() {
        let texts: Vec<Vec<u8>> = (0..20usize)
            .flat_map(|n| {
                [
                    (0..n).map(|i| b'a' + (i % 26) as u8).collect(),
                    (0..n)
                        .map(|i| {
                            if i + 1 == n {
                                b'z'
                            } else {
                                b'a' + (i % 26) as u8
                            }
                        })
                        .collect::<Vec<u8>>(),
                ]
            })
            .collect();
        for a in &texts {
            for b in &texts {
                assert_eq!(eq(a, b), a == b, "{a:?} {b:?}");
                assert_eq!(
                    strip_prefix(a, b),
                    a.strip_prefix(b.as_slice()),
                    "{a:?} {b:?}"
                );
                assert_eq!(
                    strip_suffix(a, b),
                    a.strip_suffix(b.as_slice()),
                    "{a:?} {b:?}"
                );
            }
        }
    }

    #[test]
    fn first_nul_is_the_byte_loops() {
        // Every place of the first NUL (and none) in lengths 0..80 (past the word loop's
        // bytes, into memchr's), with bytes around it
        // that trip a word test's borrows (0x01, 0x80, 0xff) before and after.
        for len in 0..80usize {
            for fill in [b'a', 0x01, 0x80, 0xff] {
                let mut data = vec![fill; len];
                assert_eq!(first_nul(&data), None, "{len} {fill}");
                for at in 0..len {
                    data.iter_mut().for_each(|b| *b = fill);
                    data[at] = 0;
                    if at + 1 < len {
                        data[at + 1] = 0;
                    }
                    assert_eq!(first_nul(&data), Some(at), "{len} {fill} {at}");
                    data[at + 1..].iter_mut().for_each(|b| *b = 0x01);
                    assert_eq!(first_nul(&data), Some(at), "{len} {fill} {at}");
                }
            }
        }
    }
}
