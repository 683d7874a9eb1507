//! Logical file names and the plumbing under every reader and writer.
//!
//! This is flib's kernel (`FLopen` and friends) in safe Rust. A *logical name* says where
//! bytes come from or go to; [`Opener`] turns it into bytes, a reader or a writer:
//!
//! | name                 | meaning                                                        |
//! |----------------------|----------------------------------------------------------------|
//! | `path/to/file`       | an ordinary file (a guarded memory map when large, see [`mmap`]) |
//! | `-`                  | standard input when reading, standard output when writing       |
//! | `stdin` `stdout` `stderr` | the standard streams                                     |
//! | `fd:N`               | open file descriptor N (through `/dev/fd/N`)                   |
//! | `mmap:path`          | the file, memory-mapped                                        |
//! | `name.Z`, `name.gz`  | Unix `compress` / gzip, (de)compressed transparently           |
//! | `pipe:cmd args`      | the standard output (input) of a shell command — opt-in        |
//! | `host:path`, `user@host:path` | a file on another machine through `ssh` — opt-in      |
//!
//! flib's `mem:addr` (a raw address) has no safe meaning; in-memory buffers are passed as
//! slices and `Vec`s through the API instead, and the string `mem:...` is refused.
//! Running commands (`pipe:`, external filters, `ssh`) is off unless the caller enables it
//! with [`Opener::allow_exec`] / [`Opener::allow_remote`]; nothing is ever run otherwise.
//!
//! Writes to paths are atomic: bytes go to a temporary file beside the target, which
//! replaces the target only on [`Output::commit`]. A failed or abandoned write leaves the
//! original untouched.

mod compress;
mod inflate;
mod logical;
mod lzw;
pub mod mmap;
mod opener;
mod output;
mod process;
mod search_path;
mod stamp;
pub mod temp;

pub use compress::{Compression, GzipReader};
pub use inflate::{
    set_default_limits, Limits, DEFAULT_MAX_INFLATE, DEFAULT_MAX_RATIO, RATIO_FLOOR,
};
pub use logical::LogicalName;
pub use lzw::{compress_lzw, decompress_lzw, LzwReader};
pub use mmap::{check_bytes, damaged_inputs, guarded_faults, Mapping};
pub(crate) use opener::Stream;
pub use opener::{Data, Opener};
pub use output::{Output, SpliceOptions, Spliced, SplicedOutput, Splicer};
pub use search_path::SearchPath;
pub use stamp::{ensure_in_place, ensure_not_input, file_path, same_file, same_path};
pub use temp::{cleanup_on_signals, set_warning_handler, stale_temp_files};

/// Lower-case hexadecimal (hashes in reports: sha256 of inputs and outputs).
pub(crate) fn hex(bytes: &[u8]) -> String {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    let mut s = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        s.push(DIGITS[usize::from(b >> 4)] as char);
        s.push(DIGITS[usize::from(b & 15)] as char);
    }
    s
}

/// Reads a whole source with default (safe) options: paths, `-`, `fd:N`, `mmap:`, `.Z`/`.gz`.
pub fn read(name: &str) -> crate::Result<Data> {
    Opener::new().read(name)
}

/// Creates an output with default options; for paths the write is atomic.
pub fn create(name: &str) -> crate::Result<Output> {
    Opener::new().create(name)
}

/// Writes `bytes` to `name` atomically (for paths), compressing by suffix.
pub fn write(name: &str, bytes: &[u8]) -> crate::Result<()> {
    use std::io::Write;
    let mut out = create(name)?;
    out.write_all(bytes)
        .map_err(|e| crate::Error::io(name, e))?;
    out.commit()
}
