//! How names resolve, precomputed: node type name -> type index, attribute name (long or
//! short) -> the (type, attribute) pairs that carry it, and per type the set of types on its
//! inheritance chain as a bit set. A lookup hashes the two names once each and keeps the one
//! candidate on the chain (names are unique along a chain: the schema's checks enforce it).
//!
//! The same code makes the shipped schema's index at build time (`build.rs` includes this
//! file and writes the result as static tables) and a user-extended schema's at run time.
//! std only.

use std::borrow::Cow;
use std::collections::HashMap;

use super::phf::{Phf, StrTable};

/// No parent.
pub const NONE: u32 = u32::MAX;

/// The resolution index of a schema.
#[derive(Debug, Clone)]
pub struct Index {
    pub type_hash: Phf,
    /// Node type names, in schema order (the type index).
    pub type_names: StrTable,
    /// Per type: its parent's index, or [`NONE`].
    pub parents: Cow<'static, [u32]>,
    /// `u64` words per type in `chains`.
    pub chain_words: usize,
    /// Per type, `chain_words` words: bit `j` set when type `j` is the type or an ancestor.
    pub chains: Cow<'static, [u64]>,
    pub name_hash: Phf,
    /// Every long and short attribute name of every type.
    pub names: StrTable,
    /// Per name `i`, its candidates are `candidates[starts[i]..starts[i + 1]]`.
    pub starts: Cow<'static, [u32]>,
    /// (type index, attribute index in that type's own list).
    pub candidates: Cow<'static, [(u32, u32)]>,
}

/// What the index is made from: each type's name, parent and own attributes' names.
pub struct TypeNames<'a> {
    pub name: &'a str,
    pub parent: Option<&'a str>,
    /// (long, short) per own attribute, in order.
    pub attributes: Vec<(&'a str, &'a str)>,
}

impl Index {
    /// The index of `types` (a parent unknown or a cycle ends the chain there).
    pub fn build(types: &[TypeNames<'_>]) -> Index {
        let n = types.len();
        let mut by_name: HashMap<&str, u32> = HashMap::new();
        for (i, t) in types.iter().enumerate() {
            by_name.entry(t.name).or_insert(i as u32);
        }
        let parents: Vec<u32> = types
            .iter()
            .map(|t| {
                t.parent
                    .and_then(|p| by_name.get(p).copied())
                    .unwrap_or(NONE)
            })
            .collect();
        let words = n.div_ceil(64).max(1);
        let mut chains = vec![0u64; n * words];
        for i in 0..n {
            let mut current = i as u32;
            let mut steps = 0;
            while current != NONE && steps <= n {
                let c = current as usize;
                chains[i * words + c / 64] |= 1 << (c % 64);
                current = parents[c];
                steps += 1;
            }
        }
        let mut name_ids: HashMap<&str, usize> = HashMap::new();
        let mut names: Vec<&str> = Vec::new();
        let mut per_name: Vec<Vec<(u32, u32)>> = Vec::new();
        for (ti, t) in types.iter().enumerate() {
            for (ai, &(long, short)) in t.attributes.iter().enumerate() {
                for label in [long, short] {
                    let id = *name_ids.entry(label).or_insert_with(|| {
                        names.push(label);
                        per_name.push(Vec::new());
                        names.len() - 1
                    });
                    let slot = (ti as u32, ai as u32);
                    if per_name[id].last() != Some(&slot) {
                        per_name[id].push(slot);
                    }
                }
            }
        }
        let mut starts = Vec::with_capacity(names.len() + 1);
        let mut candidates = Vec::new();
        starts.push(0);
        for c in per_name {
            candidates.extend(c);
            starts.push(candidates.len() as u32);
        }
        let type_names: Vec<&str> = types.iter().map(|t| t.name).collect();
        Index {
            type_hash: Phf::build(&type_names),
            type_names: StrTable::new(&type_names),
            parents: Cow::Owned(parents),
            chain_words: words,
            chains: Cow::Owned(chains),
            name_hash: Phf::build(&names),
            names: StrTable::new(&names),
            starts: Cow::Owned(starts),
            candidates: Cow::Owned(candidates),
        }
    }

    /// The index of a node type.
    #[inline]
    pub fn type_index(&self, name: &str) -> Option<u32> {
        let i = self.type_hash.get(name.as_bytes())?;
        (self.type_names.get(i as usize)? == name).then_some(i)
    }

    /// True when type `ancestor` is type `t` or one of its ancestors.
    #[inline]
    pub fn in_chain(&self, t: u32, ancestor: u32) -> bool {
        let a = ancestor as usize;
        self.chains
            .get(t as usize * self.chain_words + a / 64)
            .is_some_and(|w| w >> (a % 64) & 1 == 1)
    }

    /// The (type, attribute) that `name` (long or short) means on type `t`.
    #[inline]
    pub fn resolve(&self, t: u32, name: &str) -> Option<(u32, u32)> {
        let i = self.name_hash.get(name.as_bytes())? as usize;
        if self.names.get(i)? != name {
            return None;
        }
        let (&from, &to) = (self.starts.get(i)?, self.starts.get(i + 1)?);
        self.candidates
            .get(from as usize..to as usize)?
            .iter()
            .find(|&&(owner, _)| self.in_chain(t, owner))
            .copied()
    }

    /// The parent of type `t`.
    #[inline]
    pub fn parent(&self, t: u32) -> Option<u32> {
        self.parents.get(t as usize).copied().filter(|&p| p != NONE)
    }

    pub fn type_count(&self) -> usize {
        self.type_names.len()
    }
}
