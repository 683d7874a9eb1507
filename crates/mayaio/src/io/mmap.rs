//! The crate's one `unsafe` exception: memory maps that survive their file shrinking.
//!
//! Reading a large file through a memory map is what keeps a 1 GB scan at page-cache speed
//! (copying it into the process with `read` costs about three times the scan on the
//! project's VM, see BENCHMARKS.md). But a plain mapping is a trap: when another process
//! truncates the file while it is mapped, touching a page past the new end raises `SIGBUS`
//! and the process dies (`mayaio info` exits 135, a Python interpreter disappears).
//!
//! A *guarded* mapping closes that trap. Every mapping is registered (its address range,
//! in a fixed table of lock-free slots) and a `SIGBUS` handler is installed in front of
//! whatever handler was there. When a fault hits a registered range, the handler replaces
//! the rest of the mapping — from the faulting page to its end — with anonymous zero pages
//! (`mmap(MAP_FIXED)`), marks the mapping as damaged and returns: the read is retried and
//! sees zeros. The reader finishes on bytes that are not the file's, so every reader that
//! takes [`super::Data`] calls [`super::Data::check`] when it is done, which turns the mark
//! into an error naming the file ("changed while it was read"); the CLI also checks every
//! mapping at exit ([`damaged_inputs`]). Faults outside registered ranges go to the
//! previous handler (Rust's stack-overflow handler, Python's `faulthandler`, a fuzzer's),
//! or, when there was none, to the default action.
//!
//! What the handler relies on: `mmap` is a plain system call on Linux and macOS (glibc,
//! musl and libSystem take no locks in it), although POSIX does not list it as
//! async-signal-safe; the handler touches only atomics. The handler is re-installed in
//! front whenever a mapping is made, so a handler installed later (`faulthandler.enable()`)
//! cannot shadow it. When all slots are taken the file is read into memory instead.
//!
//! Elsewhere (not Unix) mappings are not made by default: files are read into memory
//! (Windows refuses to truncate a mapped file, but a vanishing network file still faults).
//! `mmap:` names map without a guard there, as the caller asked.
//!
//! `fuzz/fuzz_targets/mapped_truncation.rs` truncates mapped files at fuzzed offsets while
//! a reader runs on another thread.

use std::fs::File;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// A read-only mapping of a whole file, guarded against truncation where supported.
pub struct Mapping {
    map: memmap2::Mmap,
    slot: Option<usize>,
    name: String,
}

impl Mapping {
    /// The mapped bytes (zeros where the file vanished under the mapping).
    pub fn bytes(&self) -> &[u8] {
        &self.map
    }

    /// True when a fault replaced part of the mapping: the bytes are not the file's.
    pub fn is_damaged(&self) -> bool {
        self.slot
            .is_some_and(|i| SLOTS[i].damaged.load(Ordering::Acquire))
    }

    /// The file's name, for messages.
    pub fn name(&self) -> &str {
        &self.name
    }
}

impl Drop for Mapping {
    fn drop(&mut self) {
        if let Some(i) = self.slot {
            if SLOTS[i].damaged.load(Ordering::Acquire) {
                record_damage(&self.name);
            }
            SLOTS[i].release();
        }
    }
}

/// One registered mapping: `[start, end)`; `start == 0` is a free slot.
struct Slot {
    start: AtomicUsize,
    end: AtomicUsize,
    damaged: AtomicBool,
}

impl Slot {
    const fn new() -> Slot {
        Slot {
            start: AtomicUsize::new(0),
            end: AtomicUsize::new(0),
            damaged: AtomicBool::new(false),
        }
    }

    fn release(&self) {
        self.end.store(0, Ordering::Release);
        self.damaged.store(false, Ordering::Release);
        self.start.store(0, Ordering::Release);
    }
}

/// Mappings open at once; more are read into memory instead.
const SLOT_COUNT: usize = 256;

#[allow(clippy::declare_interior_mutable_const)]
const FREE: Slot = Slot::new();
static SLOTS: [Slot; SLOT_COUNT] = [FREE; SLOT_COUNT];
/// Faults handled since the process started.
static FAULTS: AtomicUsize = AtomicUsize::new(0);
/// Names of damaged mappings that were dropped (recorded outside the handler).
static DAMAGED: Mutex<Vec<String>> = Mutex::new(Vec::new());

fn record_damage(name: &str) {
    if let Ok(mut list) = DAMAGED.lock() {
        if !list.iter().any(|n| n == name) && list.len() < 1000 {
            list.push(name.to_string());
        }
    }
}

/// Every input whose mapping was damaged by a concurrent truncation (or an I/O error of the
/// device) since the process started, including mappings still open.
pub fn damaged_inputs() -> Vec<String> {
    let mut names = DAMAGED.lock().map(|l| l.clone()).unwrap_or_default();
    if FAULTS.load(Ordering::Acquire) > 0 && names.is_empty() {
        names.push("an input file".to_string());
    }
    names
}

/// True when `bytes` lie in a mapping that a fault damaged (the file shrank under it).
/// Readers generic over their byte source use this where [`super::Data::check`] is not
/// at hand.
pub fn is_damaged(bytes: &[u8]) -> bool {
    if FAULTS.load(Ordering::Acquire) == 0 || bytes.is_empty() {
        return false;
    }
    let (start, end) = (
        bytes.as_ptr() as usize,
        bytes.as_ptr() as usize + bytes.len(),
    );
    SLOTS.iter().any(|s| {
        let (a, b) = (
            s.start.load(Ordering::Acquire),
            s.end.load(Ordering::Acquire),
        );
        a != 0 && start < b && a < end && s.damaged.load(Ordering::Acquire)
    })
}

/// [`is_damaged`] as an error naming `name`.
pub fn check_bytes(bytes: &[u8], name: &str) -> crate::Result<()> {
    if is_damaged(bytes) {
        return Err(changed_error(name));
    }
    Ok(())
}

pub(crate) fn changed_error(name: &str) -> crate::Error {
    crate::Error::io(
        name,
        std::io::Error::other(
            "the file changed (it shrank) while it was being read: what was read is not the file; read it again",
        ),
    )
}

/// How many faults the guard turned into zero pages (0 on a quiet run).
pub fn guarded_faults() -> usize {
    FAULTS.load(Ordering::Acquire)
}

/// Maps `file` (named `name` in messages) read-only, guarded on Unix. `None` when no
/// guard slot is free (or guards do not exist here): the caller reads the file instead.
pub(crate) fn map_guarded(file: &File, name: &str) -> std::io::Result<Option<Mapping>> {
    #[cfg(unix)]
    {
        let map = map_unguarded(file)?;
        if map.is_empty() {
            return Ok(Some(Mapping {
                map,
                slot: None,
                name: name.to_string(),
            }));
        }
        let start = map.as_ptr() as usize;
        let end = start + map.len();
        for (i, slot) in SLOTS.iter().enumerate() {
            if slot
                .start
                .compare_exchange(0, start, Ordering::AcqRel, Ordering::Acquire)
                .is_ok()
            {
                slot.damaged.store(false, Ordering::Release);
                slot.end.store(end, Ordering::Release);
                guard::install();
                return Ok(Some(Mapping {
                    map,
                    slot: Some(i),
                    name: name.to_string(),
                }));
            }
        }
        Ok(None)
    }
    #[cfg(not(unix))]
    {
        let _ = (file, name);
        Ok(None)
    }
}

/// Lets go of the resident pages that lie wholly inside `bytes`, when `bytes` are part of
/// a guarded mapping (a front-to-back reader done with them: if touched again they are
/// read from the file again, the same bytes). Owned bytes, unguarded mappings and systems
/// without the guard are left alone. Linux frees the pages at once (`MADV_DONTNEED`);
/// other Unix systems may take it as a hint only.
pub fn release(bytes: &[u8]) {
    #[cfg(unix)]
    {
        let start = bytes.as_ptr() as usize;
        let end = start + bytes.len();
        let mapped = SLOTS.iter().any(|s| {
            let (a, b) = (
                s.start.load(Ordering::Acquire),
                s.end.load(Ordering::Acquire),
            );
            a != 0 && a <= start && end <= b && !s.damaged.load(Ordering::Acquire)
        });
        if mapped {
            guard::dont_need(start, end);
        }
    }
    #[cfg(not(unix))]
    let _ = bytes;
}

/// Maps without a guard (`mmap:` names where no guard exists).
#[allow(unsafe_code)]
pub(crate) fn map_unguarded(file: &File) -> std::io::Result<memmap2::Mmap> {
    // SAFETY: the mapping is read-only and private; mayaio never writes through it. A
    // concurrent truncation is handled by the guard (Unix) or is the caller's explicit
    // choice (`mmap:` elsewhere), see the module docs.
    let map = unsafe { memmap2::Mmap::map(file) }?;
    // Every reader of a whole-file mapping goes front to back: ask for large readahead
    // (a cold file on shared storage streams in ahead of the scan). Only a hint.
    #[cfg(unix)]
    let _ = map.advise(memmap2::Advice::Sequential);
    Ok(map)
}

/// A guarded mapping of `name`, or the caller's explicit unguarded one.
pub(crate) fn map_named(file: &File, name: &str) -> std::io::Result<Mapping> {
    match map_guarded(file, name)? {
        Some(m) => Ok(m),
        None => Ok(Mapping {
            map: map_unguarded(file)?,
            slot: None,
            name: name.to_string(),
        }),
    }
}

#[cfg(unix)]
#[allow(unsafe_code)]
mod guard {
    //! The `SIGBUS` handler and its installation.

    use super::{FAULTS, SLOTS};
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;

    static PAGE: AtomicUsize = AtomicUsize::new(4096);
    /// The handler that was installed before ours (chained for faults we do not own).
    static PREVIOUS: Mutex<Option<libc::sigaction>> = Mutex::new(None);
    /// Copy of the previous handler readable from the signal handler (no locks there):
    /// the function address, and whether it takes `siginfo` (1) or is plain (2); 0 none.
    static PREV_FN: AtomicUsize = AtomicUsize::new(0);
    static PREV_KIND: AtomicUsize = AtomicUsize::new(0);

    /// Puts our handler in front, remembering whatever was there unless it is ours.
    pub(super) fn install() {
        let Ok(mut previous) = PREVIOUS.lock() else {
            return;
        };
        // SAFETY: sigaction with a null new action only reads the current one.
        let mut current: libc::sigaction = unsafe { std::mem::zeroed() };
        if unsafe { libc::sigaction(libc::SIGBUS, std::ptr::null(), &mut current) } != 0 {
            return;
        }
        if current.sa_sigaction == handler as *const () as usize {
            return;
        }
        // SAFETY: sysconf has no preconditions.
        let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) };
        if page > 0 {
            PAGE.store(page as usize, Ordering::Release);
        }
        let kind = match current.sa_sigaction {
            libc::SIG_DFL | libc::SIG_IGN => 0,
            _ if current.sa_flags & libc::SA_SIGINFO != 0 => 1,
            _ => 2,
        };
        PREV_FN.store(current.sa_sigaction, Ordering::Release);
        PREV_KIND.store(kind, Ordering::Release);
        *previous = Some(current);
        // SAFETY: a zeroed sigaction is valid; the handler is an extern "C" function with
        // the SA_SIGINFO signature, and the mask is initialised by sigemptyset.
        let mut ours: libc::sigaction = unsafe { std::mem::zeroed() };
        ours.sa_sigaction = handler as *const () as usize;
        ours.sa_flags = libc::SA_SIGINFO | libc::SA_ONSTACK | libc::SA_NODEFER;
        unsafe {
            libc::sigemptyset(&mut ours.sa_mask);
            libc::sigaction(libc::SIGBUS, &ours, std::ptr::null_mut());
        }
    }

    /// `MADV_DONTNEED` on the whole pages of `[start, end)`, which lie in a live guarded
    /// mapping ([`super::release`]).
    pub(super) fn dont_need(start: usize, end: usize) {
        let page = PAGE.load(Ordering::Acquire);
        let first = start.div_ceil(page) * page;
        let last = end / page * page;
        if first < last {
            // SAFETY: the range is whole pages of a read-only private file mapping that
            // the caller's borrow keeps alive; nothing writes through it, so dropping its
            // pages only means that a later read faults the file's pages in again.
            unsafe {
                libc::madvise(
                    first as *mut libc::c_void,
                    last - first,
                    libc::MADV_DONTNEED,
                );
            }
        }
    }

    extern "C" fn handler(sig: libc::c_int, info: *mut libc::siginfo_t, ctx: *mut libc::c_void) {
        // SAFETY: the kernel passes a valid siginfo for SA_SIGINFO handlers.
        let addr = if info.is_null() {
            0
        } else {
            unsafe { (*info).si_addr() as usize }
        };
        if addr != 0 && zero_fill(addr) {
            return;
        }
        chain(sig, info, ctx);
    }

    /// Replaces the registered mapping around `addr`, from its page to the mapping's end,
    /// with zero pages. False when `addr` is in no registered mapping.
    fn zero_fill(addr: usize) -> bool {
        let page = PAGE.load(Ordering::Acquire);
        for slot in SLOTS.iter() {
            let start = slot.start.load(Ordering::Acquire);
            if start == 0 || addr < start {
                continue;
            }
            let end = slot.end.load(Ordering::Acquire);
            if addr >= end {
                continue;
            }
            let from = addr & !(page - 1);
            let from = from.max(start & !(page - 1));
            // SAFETY: [from, end) lies inside a live read-only mapping this crate made
            // (registered slots are released before unmapping); replacing its pages with
            // anonymous zero pages of the same protection keeps every reference valid.
            let p = unsafe {
                libc::mmap(
                    from as *mut libc::c_void,
                    end - from,
                    libc::PROT_READ,
                    libc::MAP_PRIVATE | libc::MAP_ANON | libc::MAP_FIXED,
                    -1,
                    0,
                )
            };
            if p == libc::MAP_FAILED {
                return false;
            }
            slot.damaged.store(true, Ordering::Release);
            FAULTS.fetch_add(1, Ordering::AcqRel);
            return true;
        }
        false
    }

    /// Hands a fault we do not own to the previous handler, or to the default action.
    fn chain(sig: libc::c_int, info: *mut libc::siginfo_t, ctx: *mut libc::c_void) {
        let f = PREV_FN.load(Ordering::Acquire);
        match PREV_KIND.load(Ordering::Acquire) {
            1 => {
                // SAFETY: `f` was installed as an SA_SIGINFO handler with this signature.
                let f: extern "C" fn(libc::c_int, *mut libc::siginfo_t, *mut libc::c_void) =
                    unsafe { std::mem::transmute(f) };
                f(sig, info, ctx)
            }
            2 => {
                // SAFETY: `f` was installed as a plain handler with this signature.
                let f: extern "C" fn(libc::c_int) = unsafe { std::mem::transmute(f) };
                f(sig)
            }
            _ => {
                // Default action: returning re-executes the faulting access, which now
                // kills the process as it would have without us.
                // SAFETY: a zeroed sigaction with SIG_DFL restores the default action.
                unsafe {
                    let mut dfl: libc::sigaction = std::mem::zeroed();
                    dfl.sa_sigaction = libc::SIG_DFL;
                    libc::sigemptyset(&mut dfl.sa_mask);
                    libc::sigaction(libc::SIGBUS, &dfl, std::ptr::null_mut());
                }
            }
        }
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    #[test]
    fn released_pages_read_the_same_bytes_and_owned_bytes_are_left_alone() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("released.bin");
        let data: Vec<u8> = (0..3u32 << 20).map(|i| (i % 251) as u8).collect();
        std::fs::write(&p, &data).unwrap();
        let file = File::open(&p).unwrap();
        let m = map_guarded(&file, "released.bin").unwrap().unwrap();
        assert!(m.bytes() == &data[..]);
        release(&m.bytes()[..1 << 20]);
        release(&m.bytes()[12_345..]);
        assert!(m.bytes() == &data[..], "the file's bytes again");
        // Heap bytes are not a mapping: releasing them must not zero them.
        let owned = vec![9u8; 1 << 20];
        release(&owned);
        assert!(owned.iter().all(|&b| b == 9));
    }

    #[test]
    fn a_file_truncated_under_its_mapping_reads_zeros_and_is_marked() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("shrinks.bin");
        let len = 3 << 20;
        std::fs::write(&p, vec![7u8; len]).unwrap();
        let file = File::open(&p).unwrap();
        let m = map_guarded(&file, "shrinks.bin").unwrap().unwrap();
        assert!(!m.is_damaged());
        assert_eq!(m.bytes()[len - 1], 7);
        let before = guarded_faults();
        std::fs::OpenOptions::new()
            .write(true)
            .open(&p)
            .unwrap()
            .set_len(1000)
            .unwrap();
        // Every page past the new end faults once at most; the sum stays defined.
        let sum: u64 = m.bytes().iter().map(|&b| u64::from(b)).sum();
        assert_eq!(
            sum,
            7 * 1000,
            "the surviving prefix is the file's, the rest zeros"
        );
        assert!(m.is_damaged());
        assert!(guarded_faults() > before);
        assert!(
            guarded_faults() - before <= 2,
            "one fault replaces the whole tail"
        );
        drop(m);
        assert!(damaged_inputs().iter().any(|n| n == "shrinks.bin"));
    }
}
