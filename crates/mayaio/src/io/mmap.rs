//! The crate's only `unsafe`: mapping a file into memory.
//!
//! Mapping is unsafe because another process may truncate or rewrite the file while it is
//! mapped; reads of a truncated mapping fault. mayaio maps only files it was asked to read
//! and never writes through a mapping; readers that must be immune to concurrent writers
//! use [`super::Opener::mmap_threshold`] `= u64::MAX` to read into memory instead.

use std::fs::File;

/// Maps a whole file read-only.
#[allow(unsafe_code)]
pub(crate) fn map(file: &File) -> std::io::Result<memmap2::Mmap> {
    // SAFETY: the mapping is read-only and private to this process; the documented risk
    // (external truncation during use) is the caller's choice, see the module docs.
    unsafe { memmap2::Mmap::map(file) }
}
