//! A small fast hasher for the hash-consing table (FxHash, as in rustc), to avoid SipHash's cost
//! on the hot construction path without an extra dependency. Keys are our own node ids, so
//! HashDoS resistance is not needed.

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};

/// FxHash: multiply-rotate over machine words.
#[derive(Default, Clone, Copy)]
pub(crate) struct FxHasher {
    hash: u64,
}

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl FxHasher {
    #[inline]
    fn add(&mut self, word: u64) {
        self.hash = (self.hash.rotate_left(5) ^ word).wrapping_mul(SEED);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        for chunk in bytes.chunks(8) {
            let mut word = [0u8; 8];
            word[..chunk.len()].copy_from_slice(chunk);
            self.add(u64::from_le_bytes(word));
        }
    }
    #[inline]
    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }
    #[inline]
    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }
    #[inline]
    fn write_i32(&mut self, i: i32) {
        self.add(u64::from(i as u32));
    }
    #[inline]
    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.hash
    }
}

pub(crate) type FxBuild = BuildHasherDefault<FxHasher>;
pub(crate) type FxMap<K, V> = HashMap<K, V, FxBuild>;

/// A dense map from node ids to `u32` values over ids `0..n` (zero-initialised memory, so a
/// large but sparsely used table costs nothing until touched). Faster than hashing on the
/// traversal paths, where keys are the ids of one expression.
#[derive(Clone, Debug, Default)]
pub(crate) struct IdMap {
    v: Vec<u32>,
}

use super::node::Id;

impl IdMap {
    /// A map for keys below `bound`.
    pub(crate) fn with_bound(bound: usize) -> IdMap {
        IdMap { v: vec![0; bound] }
    }

    #[inline]
    pub(crate) fn get(&self, k: Id) -> Option<u32> {
        match self.v.get(k.index()) {
            Some(&x) if x != 0 => Some(x - 1),
            _ => None,
        }
    }

    #[inline]
    pub(crate) fn get_id(&self, k: Id) -> Option<Id> {
        self.get(k).map(Id)
    }

    #[inline]
    pub(crate) fn contains(&self, k: Id) -> bool {
        self.get(k).is_some()
    }

    #[inline]
    pub(crate) fn insert(&mut self, k: Id, val: u32) {
        let i = k.index();
        if i >= self.v.len() {
            self.v.resize(i + 1, 0);
        }
        self.v[i] = val.saturating_add(1);
    }
}
