//! Running one per-file command over thousands of files: the parts every face shares.
//!
//! - [`discover`]: inputs (files, directory trees with globs and excludes, file lists,
//!   frozen lists) to one sorted, deduplicated list of [`discover::Entry`] (a *key*, the
//!   path relative to its input root with `/` separators, and the path as given).
//! - [`shard`]: the stable split of that list into `N` shards by a hash of each key, and the
//!   digest of a list that shard headers carry.
//! - [`record`]: the JSON-lines records of a run (header, one record per file, summary),
//!   their statuses and exit codes. The schema is `docs/schemas/batch-record.schema.json`.
//! - [`merge`]: combining shard outputs, checking that none is missing or duplicated.
//! - [`resume`]: the files an earlier (interrupted) output already reports.
//! - [`mapping`]: path-mapping rules (Open Job Description's session rules, `FROM=TO`)
//!   applied at run time, after sharding, through the library's root-mapping engine.
//!
//! Running the command on each file and supervising worker processes are the CLI's job
//! (`mayaio batch`); Python's `mayaio.batch.map` uses the same pieces.

pub mod discover;
pub mod mapping;
pub mod merge;
pub mod record;
pub mod resume;
pub mod shard;

/// The version of the record format (`schema_version` in every record).
pub const SCHEMA_VERSION: u32 = 1;

/// Lower-case hexadecimal (the io layer's, which hashes what it writes).
pub(crate) use crate::io::hex;

/// The SHA-256 of a file's bytes, as hex, read in 1 MiB blocks (constant memory).
pub fn sha256_file(path: &std::path::Path) -> crate::Result<String> {
    use sha2::Digest;
    use std::io::Read;
    let name = || path.display().to_string();
    let mut file = std::fs::File::open(path).map_err(|e| crate::Error::io(name(), e))?;
    let mut hasher = sha2::Sha256::new();
    let mut buf = vec![0u8; 1 << 20];
    loop {
        let n = match file.read(&mut buf) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(crate::Error::io(name(), e)),
        };
        hasher.update(&buf[..n]);
    }
    Ok(hex(&hasher.finalize()))
}
