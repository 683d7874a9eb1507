//! A perfect hash over a fixed key set (hash and displace, as CHD): the built-in tables'
//! lookups by name or id without a hash map built at start-up. The same code makes the
//! tables at build time (`build.rs` includes this file) and for user-extended tables at
//! run time. std only.
//!
//! `get` answers a candidate index for any key; the caller compares the key stored at that
//! index (a key outside the set lands on some index too). The keys themselves are kept in a
//! [`StrTable`]: one text and the end offset of each string, no pointer per string, so that a
//! static table needs no relocation when the loader maps the executable (a table of `&str`
//! costs the loader a write, and a copy-on-write page, per string at start-up).

use std::borrow::Cow;

/// A perfect hash of `slots.len()` keys.
#[derive(Debug, Clone)]
pub struct Phf {
    pub seed: u64,
    /// Per bucket: the displacement pair `(d1, d2)`.
    pub disps: Cow<'static, [(u32, u32)]>,
    /// Per slot: the index of the key that hashes there.
    pub slots: Cow<'static, [u32]>,
}

const K: u64 = 0x9e37_79b9_7f4a_7c15;

fn fmix(mut h: u64) -> u64 {
    h ^= h >> 33;
    h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
    h ^= h >> 33;
    h = h.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    h ^ (h >> 33)
}

/// The three hashes of a key: (bucket, f1, f2).
#[inline]
fn hashes(seed: u64, key: &[u8]) -> (u32, u32, u32) {
    let mut h = seed ^ (key.len() as u64).wrapping_mul(K);
    let mut chunks = key.chunks_exact(8);
    for c in &mut chunks {
        let mut w = [0u8; 8];
        w.copy_from_slice(c);
        h = (h ^ u64::from_le_bytes(w)).wrapping_mul(K).rotate_left(29);
    }
    let rest = chunks.remainder();
    if !rest.is_empty() {
        let mut w = [0u8; 8];
        w[..rest.len()].copy_from_slice(rest);
        h = (h ^ u64::from_le_bytes(w)).wrapping_mul(K).rotate_left(29);
    }
    let a = fmix(h);
    let b = fmix(h ^ K);
    ((a >> 32) as u32, a as u32, b as u32)
}

#[inline]
fn displace(f1: u32, f2: u32, d1: u32, d2: u32) -> u32 {
    d2.wrapping_add(f1.wrapping_mul(d1)).wrapping_add(f2)
}

impl Phf {
    /// The hash of no keys.
    pub fn empty() -> Phf {
        Phf {
            seed: 0,
            disps: Cow::Borrowed(&[]),
            slots: Cow::Borrowed(&[]),
        }
    }

    /// The candidate index of `key` (None only when there are no keys).
    #[inline]
    pub fn get(&self, key: &[u8]) -> Option<u32> {
        let n = self.slots.len() as u32;
        let buckets = self.disps.len() as u32;
        if n == 0 || buckets == 0 {
            return None;
        }
        let (g, f1, f2) = hashes(self.seed, key);
        let &(d1, d2) = self.disps.get((g % buckets) as usize)?;
        self.slots
            .get((displace(f1, f2, d1, d2) % n) as usize)
            .copied()
    }

    /// A perfect hash of `keys` (distinct; index `i` is `keys[i]`).
    pub fn build<K: AsRef<[u8]>>(keys: &[K]) -> Phf {
        if keys.is_empty() {
            return Phf::empty();
        }
        let mut seed = 0x6d61_7961_696f_0001u64;
        loop {
            if let Some(p) = Phf::try_build(seed, keys) {
                return p;
            }
            seed = seed.wrapping_add(K);
        }
    }

    fn try_build<K: AsRef<[u8]>>(seed: u64, keys: &[K]) -> Option<Phf> {
        let n = keys.len();
        let buckets = n.div_ceil(4);
        let hashed: Vec<(u32, u32, u32)> = keys.iter().map(|k| hashes(seed, k.as_ref())).collect();
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); buckets];
        for (i, &(g, _, _)) in hashed.iter().enumerate() {
            members[(g % buckets as u32) as usize].push(i);
        }
        let mut order: Vec<usize> = (0..buckets).collect();
        order.sort_by_key(|&b| std::cmp::Reverse(members[b].len()));
        let mut slots = vec![u32::MAX; n];
        let mut mark = vec![0u64; n];
        let mut generation = 0u64;
        let mut disps = vec![(0u32, 0u32); buckets];
        let mut taken: Vec<usize> = Vec::new();
        for b in order {
            if members[b].is_empty() {
                continue;
            }
            let mut placed = false;
            'search: for d1 in 0..n as u32 {
                for d2 in 0..n as u32 {
                    generation += 1;
                    taken.clear();
                    let mut ok = true;
                    for &k in &members[b] {
                        let (_, f1, f2) = hashed[k];
                        let s = (displace(f1, f2, d1, d2) % n as u32) as usize;
                        if slots[s] != u32::MAX || mark[s] == generation {
                            ok = false;
                            break;
                        }
                        mark[s] = generation;
                        taken.push(s);
                    }
                    if ok {
                        for (&k, &s) in members[b].iter().zip(&taken) {
                            slots[s] = k as u32;
                        }
                        disps[b] = (d1, d2);
                        placed = true;
                        break 'search;
                    }
                }
            }
            if !placed {
                return None;
            }
        }
        Some(Phf {
            seed,
            disps: Cow::Owned(disps),
            slots: Cow::Owned(slots),
        })
    }
}

/// Strings as one text and the end offset of each in it: string `i` is
/// `text[ends[i - 1]..ends[i]]` (from 0 for the first). Static (generated) and owned (built at
/// run time) tables are the same form.
#[derive(Debug, Clone)]
pub struct StrTable {
    pub text: Cow<'static, str>,
    /// Per string, the offset in `text` where it ends (ascending).
    pub ends: Cow<'static, [u32]>,
}

impl StrTable {
    /// The table of `items`, in order.
    pub fn new<S: AsRef<str>>(items: &[S]) -> StrTable {
        let mut text = String::new();
        let mut ends = Vec::with_capacity(items.len());
        for s in items {
            text.push_str(s.as_ref());
            ends.push(u32::try_from(text.len()).expect("a string table under 4 GiB"));
        }
        StrTable {
            text: Cow::Owned(text),
            ends: Cow::Owned(ends),
        }
    }

    /// String `i`.
    #[inline]
    pub fn get(&self, i: usize) -> Option<&str> {
        let end = *self.ends.get(i)? as usize;
        let start = match i {
            0 => 0,
            _ => *self.ends.get(i - 1)? as usize,
        };
        self.text.get(start..end)
    }

    /// Every string, in order.
    pub fn iter(&self) -> impl Iterator<Item = &str> + '_ {
        (0..self.len()).filter_map(|i| self.get(i))
    }

    pub fn len(&self) -> usize {
        self.ends.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_finds_itself() {
        let keys: Vec<String> = (0..3000).map(|i| format!("attr{i}")).collect();
        let p = Phf::build(&keys);
        for (i, k) in keys.iter().enumerate() {
            assert_eq!(p.get(k.as_bytes()), Some(i as u32));
        }
        assert!(Phf::empty().get(b"x").is_none());
        let one = Phf::build(&["node"]);
        assert_eq!(one.get(b"node"), Some(0));
        assert_eq!(
            one.get(b"other"),
            Some(0),
            "a miss lands on a slot the caller checks"
        );
    }

    #[test]
    fn str_table_gives_back_each_string() {
        let items = ["translate", "", "t", "double3", "\u{e9}t\u{e9}"];
        let t = StrTable::new(&items);
        assert_eq!(t.len(), items.len());
        for (i, s) in items.iter().enumerate() {
            assert_eq!(t.get(i), Some(*s));
        }
        assert_eq!(t.get(items.len()), None);
        assert_eq!(t.iter().collect::<Vec<_>>(), items);
        let empty = StrTable::new::<&str>(&[]);
        assert_eq!(empty.len(), 0);
        assert_eq!(empty.get(0), None);
        // A bad offset (a hand-made table) answers None, never panics.
        let bad = StrTable {
            text: Cow::Borrowed("ab"),
            ends: Cow::Borrowed(&[1, 9]),
        };
        assert_eq!(bad.get(0), Some("a"));
        assert_eq!(bad.get(1), None);
    }
}
