//! The stable split of a file list into shards.
//!
//! A file's shard comes from its key alone (the path relative to its input root, `/`
//! separators; see [`super::discover`]), never from the machine, the order of discovery
//! or a mapped path: the first 8 bytes of the SHA-256 of the key's UTF-8 bytes, read as a
//! big-endian integer, modulo `N`, plus one. Windows and Linux workers that list the same
//! tree under different mount points therefore split it alike, and `N` tasks cover every
//! file exactly once.

use sha2::{Digest, Sha256};

/// Shard `index` of `count` (1-based: `1/4` .. `4/4`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    pub index: u32,
    pub count: u32,
}

impl Shard {
    /// The whole list as one shard.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Does the file with this key belong to this shard?
    pub fn contains(&self, key: &str) -> bool {
        shard_of(key, self.count) == self.index
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// Parses `I/N` with `1 <= I <= N`.
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = || format!("a shard is I/N with 1 <= I <= N (for example 2/8), not '{s}'");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u32 = i.trim().parse().map_err(|_| bad())?;
        let count: u32 = n.trim().parse().map_err(|_| bad())?;
        if index == 0 || count == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// The shard (1-based) of a key among `count` shards.
pub fn shard_of(key: &str, count: u32) -> u32 {
    let digest = Sha256::digest(key.as_bytes());
    let mut first = [0u8; 8];
    first.copy_from_slice(&digest[..8]);
    (u64::from_be_bytes(first) % u64::from(count.max(1))) as u32 + 1
}

/// The digest of a list of keys: SHA-256 over each key followed by a NUL byte, in the
/// order given (lists are sorted by key), as hex.
pub fn list_digest<'a>(keys: impl IntoIterator<Item = &'a str>) -> String {
    let mut hasher = Sha256::new();
    for key in keys {
        hasher.update(key.as_bytes());
        hasher.update([0u8]);
    }
    super::hex(&hasher.finalize())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_and_display() {
        let s: Shard = "2/7".parse().unwrap();
        assert_eq!(s, Shard { index: 2, count: 7 });
        assert_eq!(s.to_string(), "2/7");
        for bad in ["0/3", "4/3", "1/0", "x/2", "3", ""] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }

    #[test]
    fn stable_values() {
        // Fixed by the definition: changing them would re-split every farm's lists.
        let d = Sha256::digest(b"scenes/a.ma");
        let want = u64::from_be_bytes(d[..8].try_into().unwrap()) % 7 + 1;
        assert_eq!(u64::from(shard_of("scenes/a.ma", 7)), want);
        assert_eq!(shard_of("anything", 1), 1);
        assert_eq!(
            list_digest([]),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
    }

    #[test]
    fn every_key_in_exactly_one_shard() {
        let keys: Vec<String> = (0..500).map(|i| format!("dir{}/f{i}.ma", i % 13)).collect();
        for n in [1u32, 2, 7] {
            let mut seen = vec![0u32; keys.len()];
            for i in 1..=n {
                let shard = Shard { index: i, count: n };
                for (k, key) in keys.iter().enumerate() {
                    if shard.contains(key) {
                        seen[k] += 1;
                    }
                }
            }
            assert!(seen.iter().all(|&c| c == 1), "N = {n}");
        }
        // A split that uses every shard: no shard of 7 is empty for 500 keys.
        for i in 1..=7 {
            assert!(keys.iter().any(|k| shard_of(k, 7) == i));
        }
    }
}
