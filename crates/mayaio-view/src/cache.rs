//! Decoded frames kept within a memory budget, least recently used dropped first, and
//! decoded ahead of playback: fcheck's frame cache.
//!
//! A frame asked for while another thread decodes it waits for that decode instead of
//! starting a second one. Read-ahead runs on at most [`AHEAD_WORKERS`] background
//! threads; each decode itself uses the library's parallel decoder.

use std::collections::{HashMap, HashSet};
use std::sync::{Arc, Condvar, Mutex};

/// A cache key: (item, frame index).
pub type Key = (usize, usize);

/// A decoded frame, as sent to the page.
pub type Blob = Arc<Vec<u8>>;

/// Background read-ahead threads at most.
pub const AHEAD_WORKERS: usize = 2;

#[derive(Default)]
struct State {
    frames: HashMap<Key, (Blob, u64)>,
    busy: HashSet<Key>,
    bytes: usize,
    clock: u64,
    ahead_running: usize,
    /// Decodes done (a test and the stats line read it).
    decodes: u64,
}

/// The frame cache.
pub struct FrameCache {
    budget: usize,
    state: Mutex<State>,
    ready: Condvar,
}

/// What the cache holds.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct CacheStats {
    pub frames: usize,
    pub bytes: usize,
    pub budget: usize,
    pub decodes: u64,
}

impl FrameCache {
    pub fn new(budget: usize) -> FrameCache {
        FrameCache {
            budget,
            state: Mutex::new(State::default()),
            ready: Condvar::new(),
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    pub fn stats(&self) -> CacheStats {
        let s = self.lock();
        CacheStats {
            frames: s.frames.len(),
            bytes: s.bytes,
            budget: self.budget,
            decodes: s.decodes,
        }
    }

    /// True when the frame is cached.
    pub fn has(&self, key: Key) -> bool {
        self.lock().frames.contains_key(&key)
    }

    /// The frame, decoded by `decode` unless cached or being decoded elsewhere.
    pub fn get_or_decode<E>(
        &self,
        key: Key,
        decode: impl FnOnce() -> Result<Vec<u8>, E>,
    ) -> Result<Blob, E> {
        let mut s = self.lock();
        loop {
            if let Some(hit) = s.frames.get(&key).map(|(b, _)| b.clone()) {
                s.clock += 1;
                let now = s.clock;
                if let Some(entry) = s.frames.get_mut(&key) {
                    entry.1 = now;
                }
                return Ok(hit);
            }
            if !s.busy.contains(&key) {
                break;
            }
            s = self.ready.wait(s).unwrap_or_else(|p| p.into_inner());
        }
        s.busy.insert(key);
        drop(s);
        let result = decode();
        let mut s = self.lock();
        s.busy.remove(&key);
        s.decodes += 1;
        let out = result.map(|bytes| {
            let blob = Arc::new(bytes);
            self.insert(&mut s, key, blob.clone());
            blob
        });
        drop(s);
        self.ready.notify_all();
        out
    }

    fn insert(&self, s: &mut State, key: Key, blob: Blob) {
        s.clock += 1;
        let now = s.clock;
        s.bytes += blob.len();
        if let Some((old, _)) = s.frames.insert(key, (blob, now)) {
            s.bytes -= old.len();
        }
        // Oldest first out, never the frame just decoded.
        while s.bytes > self.budget && s.frames.len() > 1 {
            let Some(oldest) = s
                .frames
                .iter()
                .filter(|(k, _)| **k != key)
                .min_by_key(|(_, (_, used))| *used)
                .map(|(k, _)| *k)
            else {
                break;
            };
            if let Some((b, _)) = s.frames.remove(&oldest) {
                s.bytes -= b.len();
            }
        }
    }

    /// How many frames of about `frame_bytes` each fit in the budget.
    pub fn capacity(&self, frame_bytes: usize) -> usize {
        self.budget / frame_bytes.max(1)
    }

    /// Reserves a read-ahead worker; `false` when all are busy.
    pub fn start_ahead(&self) -> bool {
        let mut s = self.lock();
        if s.ahead_running >= AHEAD_WORKERS {
            return false;
        }
        s.ahead_running += 1;
        true
    }

    pub fn end_ahead(&self) {
        let mut s = self.lock();
        s.ahead_running = s.ahead_running.saturating_sub(1);
    }

    /// True when the frame is neither cached nor being decoded.
    pub fn wanted(&self, key: Key) -> bool {
        let s = self.lock();
        !s.frames.contains_key(&key) && !s.busy.contains(&key)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn budget_and_sharing() {
        let c = FrameCache::new(250);
        for i in 0..5 {
            c.get_or_decode::<()>((0, i), || Ok(vec![0; 100])).unwrap();
        }
        let s = c.stats();
        assert_eq!((s.frames, s.decodes), (2, 5));
        assert!(s.bytes <= 250);
        assert!(c.has((0, 4)) && c.has((0, 3)) && !c.has((0, 0)));
        // A hit does not decode.
        c.get_or_decode::<()>((0, 4), || panic!("decoded twice"))
            .unwrap();
        // Errors are not cached.
        assert!(c.get_or_decode((1, 0), || Err("bad")).is_err());
        assert!(!c.has((1, 0)));
        // Concurrent requests for one frame decode it once.
        let c = Arc::new(FrameCache::new(1 << 20));
        let threads: Vec<_> = (0..8)
            .map(|_| {
                let c = c.clone();
                std::thread::spawn(move || {
                    c.get_or_decode::<()>((2, 0), || {
                        std::thread::sleep(std::time::Duration::from_millis(50));
                        Ok(vec![1; 10])
                    })
                    .unwrap()
                })
            })
            .collect();
        for t in threads {
            assert_eq!(t.join().unwrap().len(), 10);
        }
        assert_eq!(c.stats().decodes, 1);
    }
}
