//! Outputs: atomic file replacement, streams, commands, and compression on commit.
//!
//! Replacing a file keeps what the user had:
//! - a symlink is written through: the file it points to is replaced (created, when the
//!   link dangles) and the link stays a link;
//! - the mode, and the owner and group where the system allows it (root, or a group the
//!   user is in), are those of the file replaced; new files get 0666 & ~umask;
//! - a read-only target (no write permission bits, or not writable by this user) is
//!   refused, as the shell's `>` would refuse it, unless [`super::Opener::force`] says
//!   otherwise (the mode is kept then too);
//! - a target with several hard links is replaced under this name only: the other names
//!   keep the old content, and a warning says so;
//! - a target that changed (size, modification time, inode) since this process read it,
//!   or since the output was opened, is not replaced: the write fails and says so, so that
//!   two jobs on shared storage cannot silently undo each other's work;
//! - temporary files are named, registered and removed as [`super::temp`] describes.
//!
//! Durability costs two flushes, the minimum for an atomic replace that survives a crash:
//! the temporary file's data and metadata (`File::sync_all`) before the rename, so that the
//! name can never point at a file whose bytes are not on disk, and, on Unix, the directory
//! after it, so that the rename itself is on disk when `commit` returns. Where the system
//! allows less or more:
//! - Linux: `fsync` of the file (`fdatasync` would skip only its timestamps: no faster for
//!   a new file, measured at stop 24) and of the directory.
//! - macOS: Rust's `sync_all` is `fcntl(F_FULLFSYNC)` (plain `fsync` there does not wait
//!   for the drive's cache), for the file and for the directory.
//! - Windows: `sync_all` is `FlushFileBuffers`; a directory cannot be opened as a file
//!   through `std`, so its flush is skipped: the rename (`MoveFileExW`) is as durable as
//!   NTFS's metadata journal makes it.
//!
//! An output made of one source's bytes with a few ranges replaced (`repath -o` of a
//! large `.ma`) can be written while the replacements are still being found:
//! [`Output::write_spliced`] hands the pieces to a writer thread, which hashes them when
//! asked and, on Linux, flushes each 8 MB to disk as it goes (`File::sync_data`), so that
//! the commit's `sync_all` has little left (stop 25: 3-20 ms instead of ~90 ms for 52 MB).
//! `sync_file_range(SYNC_FILE_RANGE_WRITE)` kicks instead were measured (same write, a
//! Python model): they start the writeback without waiting, but the final flush still
//! waited 75-78 ms, against 7-11 ms after step-wise `fdatasync`; so `std` it is.
//!
//! Replacing a large file also frees the old one's blocks when its last name goes, which
//! is inside the rename (on a filesystem mounted with online `discard`, 25-55 ms for 52 MB
//! on the project's VM): the price of replacing it, not of the write. It cannot leave the
//! command's time: a second hard link taken first makes the rename cheap (0.02 ms) but
//! its unlink then costs the same (28 ms), a descriptor kept open moves it to the close
//! (30 ms) or to the process's exit, and dropping the old file's cached pages first
//! (`posix_fadvise(DONTNEED)`, 3 ms) saves only ~6 ms of it (measured at stop 25).

use std::io::{self, BufWriter, Cursor, Seek, SeekFrom, Write};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use super::compress::Compression;
use super::logical::LogicalName;
use super::process::{self, ChildWriter};
use super::stamp::{self, Stamp};
use super::temp::{self, TempFile};

/// A stream sink (standard output, a descriptor, a device or FIFO) with a block buffer of
/// its own: standard output is line-buffered, and a raw file is not buffered at all, so
/// without it a statement of many lines is as many write(2) calls (155,000 for 20 MB of
/// `.ma`). [`Output::commit`] flushes it.
fn stream(w: impl Write + Send + 'static) -> Sink {
    Sink::Stream(Box::new(BufWriter::with_capacity(1 << 16, w)))
}

enum Sink {
    /// A temporary file beside `target`, renamed over it on commit.
    Atomic(Box<Atomic>),
    Stream(Box<dyn Write + Send>),
    Child(ChildWriter),
}

struct Atomic {
    temp: BufWriter<TempFile>,
    target: PathBuf,
    /// How the target looked when it was read (or when the output was opened); None when
    /// it did not exist.
    before: Option<Stamp>,
}

impl Write for TempFile {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file.write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()
    }
}

impl Seek for TempFile {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.file.seek(pos)
    }
}

/// Where a writer's bytes go. Nothing reaches a path until [`Output::commit`]; dropping an
/// uncommitted output discards it and leaves any existing file as it was.
pub struct Output {
    name: String,
    sink: Option<Sink>,
    /// Compressed outputs collect the plain bytes here (seekable) and compress on commit.
    staged: Option<(Compression, Cursor<Vec<u8>>)>,
    filter: Option<String>,
}

/// Follows a chain of symlinks to the path that is finally written (which may not exist:
/// a dangling link is written through, creating its target).
pub(crate) fn link_target(p: &Path) -> io::Result<PathBuf> {
    let mut current = p.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let next = std::fs::read_link(&current)?;
                current = if next.is_absolute() {
                    next
                } else {
                    current.parent().map(|d| d.join(&next)).unwrap_or(next)
                };
            }
            _ => return Ok(current),
        }
    }
    Err(io::Error::other(format!(
        "{}: too many levels of symbolic links",
        p.display()
    )))
}

/// True when this user may not write `meta`'s file at `path` (no write bits at all, or the
/// system says no).
fn read_only(path: &Path, meta: &std::fs::Metadata) -> bool {
    if meta.permissions().readonly() {
        return true;
    }
    #[cfg(unix)]
    {
        !writable(path)
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        false
    }
}

#[cfg(unix)]
#[allow(unsafe_code)]
fn writable(path: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let Ok(c) = std::ffi::CString::new(path.as_os_str().as_bytes()) else {
        return true;
    };
    // SAFETY: a valid NUL-terminated path; faccessat only reads it.
    unsafe { libc::faccessat(libc::AT_FDCWD, c.as_ptr(), libc::W_OK, libc::AT_EACCESS) == 0 }
}

/// Gives the temporary file the target's mode, and its owner and group where allowed.
fn keep_attributes(temp: &TempFile, target: &Path, meta: &std::fs::Metadata) -> io::Result<()> {
    temp.file.set_permissions(meta.permissions())?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        let (uid, gid) = (meta.uid(), meta.gid());
        let mine = temp.file.metadata()?;
        if (mine.uid(), mine.gid()) != (uid, gid)
            && std::os::unix::fs::fchown(&temp.file, Some(uid), Some(gid)).is_err()
            && std::os::unix::fs::fchown(&temp.file, None, Some(gid)).is_err()
        {
            temp::warn(&format!(
                "{}: the new file belongs to this user, not to the owner of the file it replaced (uid {uid}, gid {gid})",
                target.display()
            ));
        }
        // chown may clear set-id bits: put the mode back.
        temp.file.set_permissions(meta.permissions())?;
    }
    Ok(())
}

impl Output {
    pub(crate) fn open(
        logical: &LogicalName,
        filter: Option<String>,
        force: bool,
    ) -> crate::Result<Output> {
        let name = logical.to_string();
        let io_err = |e: io::Error| crate::Error::io(name.clone(), e);
        let sink = match logical {
            LogicalName::Path(p) | LogicalName::Mmap(p) => {
                let target = link_target(p).map_err(io_err)?;
                match std::fs::metadata(&target) {
                    Ok(m) if m.is_dir() => {
                        return Err(crate::Error::Invalid(format!("{name}: is a directory")))
                    }
                    // A device, FIFO or socket (`/dev/null`, a named pipe): renaming a
                    // temp file over it would replace the device with a plain file, so
                    // the bytes go to it directly, as a stream.
                    Ok(m) if !m.is_file() => stream(
                        std::fs::OpenOptions::new()
                            .write(true)
                            .open(&target)
                            .map_err(io_err)?,
                    ),
                    existing => {
                        let before = match &existing {
                            Ok(meta) => {
                                if !force && read_only(&target, meta) {
                                    return Err(crate::Error::NotPermitted(format!(
                                        "{name}: the file is read-only; not replaced (--force replaces it, keeping its mode)"
                                    )));
                                }
                                Some(stamp::recall(&target).unwrap_or_else(|| Stamp::of(meta)))
                            }
                            Err(_) => None,
                        };
                        let dir = match target.parent() {
                            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                            _ => PathBuf::from("."),
                        };
                        temp::report_stale(&dir);
                        let file_name = target.file_name().unwrap_or_default().to_os_string();
                        let temp = TempFile::create(&dir, &file_name).map_err(io_err)?;
                        Sink::Atomic(Box::new(Atomic {
                            temp: BufWriter::with_capacity(1 << 16, temp),
                            target: temp::absolute(&target),
                            before,
                        }))
                    }
                }
            }
            LogicalName::Dash | LogicalName::Stdout => stream(io::stdout()),
            LogicalName::Stderr => Sink::Stream(Box::new(io::stderr())),
            LogicalName::Fd(n) => stream(
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(format!("/dev/fd/{n}"))
                    .map_err(io_err)?,
            ),
            LogicalName::Stdin => {
                return Err(crate::Error::Invalid(format!("{name}: cannot be written")))
            }
            LogicalName::Pipe(cmd) => Sink::Child(ChildWriter::start(process::shell(cmd), &name)?),
            LogicalName::Remote { user, host, path } => {
                let remote = format!("cat > {}", process::shell_quote(path));
                Sink::Child(ChildWriter::start(
                    process::ssh(user.as_deref(), host, &remote),
                    &name,
                )?)
            }
        };
        let compression = logical
            .file_name()
            .map(|n| Compression::from_name(&n))
            .unwrap_or(Compression::None);
        let staged = (compression != Compression::None || filter.is_some())
            .then(|| (compression, Cursor::new(Vec::new())));
        Ok(Output {
            name,
            sink: Some(sink),
            staged,
            filter,
        })
    }

    /// The logical name, for messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// True when [`Seek`] works (files and compressed outputs); false for streams.
    pub fn is_seekable(&self) -> bool {
        self.staged.is_some() || matches!(self.sink, Some(Sink::Atomic { .. }))
    }

    /// Finishes the output: compresses, filters, flushes, and for paths replaces the
    /// target atomically (keeping its mode and owner; refusing when it changed since it
    /// was read; see the module docs).
    pub fn commit(mut self) -> crate::Result<()> {
        let name = self.name.clone();
        let io_err = |e: io::Error| crate::Error::io(name.clone(), e);
        let mut sink = self
            .sink
            .take()
            .ok_or_else(|| crate::Error::Invalid("output already committed".into()))?;
        if let Some((compression, cursor)) = self.staged.take() {
            let mut bytes = compression.compress(&cursor.into_inner());
            if let Some(cmd) = &self.filter {
                bytes = process::filter(process::shell(cmd), &name, &bytes)?;
            }
            sink_writer(&mut sink).write_all(&bytes).map_err(io_err)?;
        }
        match sink {
            Sink::Atomic(atomic) => {
                let Atomic {
                    temp,
                    target,
                    before,
                } = *atomic;
                let temp = temp.into_inner().map_err(|e| io_err(e.into_error()))?;
                temp.file.sync_all().map_err(io_err)?;
                let now = std::fs::metadata(&target).ok();
                let changed = match (&before, &now) {
                    (Some(then), Some(meta)) => then.change(&Stamp::of(meta)),
                    (Some(_), None) => Some("it was deleted".to_string()),
                    (None, Some(_)) => Some("another process created it".to_string()),
                    (None, None) => None,
                };
                if let Some(what) = changed {
                    return Err(crate::Error::io(
                        &name,
                        io::Error::other(format!(
                            "the file changed since it was read ({what}): not replaced, so that the other change is not lost"
                        )),
                    ));
                }
                if let Some(meta) = &now {
                    keep_attributes(&temp, &target, meta).map_err(io_err)?;
                    #[cfg(unix)]
                    {
                        use std::os::unix::fs::MetadataExt;
                        if meta.nlink() > 1 {
                            temp::warn(&format!(
                                "{name} had {} hard links: replaced under this name only; the other names keep the old content",
                                meta.nlink()
                            ));
                        }
                    }
                }
                temp.persist(&target).map_err(io_err)?;
                #[cfg(unix)]
                if let Some(dir) = target.parent() {
                    if let Ok(d) = std::fs::File::open(dir) {
                        let _ = d.sync_all();
                    }
                }
                if let Ok(meta) = std::fs::metadata(&target) {
                    stamp::remember(&target, &meta);
                }
            }
            Sink::Stream(mut w) => w.flush().map_err(io_err)?,
            Sink::Child(c) => c.finish().map_err(io_err)?,
        }
        Ok(())
    }
}

fn sink_writer(sink: &mut Sink) -> &mut dyn Write {
    match sink {
        Sink::Atomic(a) => &mut a.temp,
        Sink::Stream(w) => w,
        Sink::Child(c) => c,
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if let Some((_, cursor)) = &mut self.staged {
            return cursor.write(buf);
        }
        match &mut self.sink {
            Some(s) => sink_writer(s).write(buf),
            None => Err(io::Error::other("output already committed")),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        if let Some((_, cursor)) = &mut self.staged {
            return cursor.write_all(buf);
        }
        match &mut self.sink {
            Some(s) => sink_writer(s).write_all(buf),
            None => Err(io::Error::other("output already committed")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        if self.staged.is_some() {
            return Ok(());
        }
        match &mut self.sink {
            Some(s) => sink_writer(s).flush(),
            None => Ok(()),
        }
    }
}

impl Seek for Output {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        if let Some((_, cursor)) = &mut self.staged {
            return cursor.seek(pos);
        }
        match &mut self.sink {
            Some(Sink::Atomic(a)) => a.temp.seek(pos),
            _ => Err(io::Error::new(
                io::ErrorKind::Unsupported,
                format!("{} is not seekable", self.name),
            )),
        }
    }
}

/// Bytes written between two flushes to disk of a spliced output (Linux).
const WRITE_BACK_STEP: usize = 8 << 20;
/// Unchanged source bytes a [`Splicer`] gathers before handing them to its writer.
const COPY_BATCH: usize = 1 << 20;

/// One piece of a spliced output, in order.
enum Piece {
    /// Bytes of the source, as they are.
    Copy(Range<usize>),
    /// A range of the source replaced by new bytes.
    Replace(Range<usize>, Vec<u8>),
}

/// How [`Output::write_spliced`] writes.
#[derive(Debug, Clone, Copy, Default)]
pub struct SpliceOptions {
    /// The SHA-256 of the source and of the output, computed by the writer as the bytes
    /// go out.
    pub hashes: bool,
    /// Write only when something is replaced: nothing is written before the first
    /// replacement, and with none the output is dropped, not committed (`--in-place` of a
    /// file that does not change leaves it alone).
    pub only_if_changed: bool,
}

/// What [`Output::write_spliced`] did.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Spliced {
    /// The output was committed.
    pub committed: bool,
    /// Replacements made.
    pub replacements: usize,
    /// With [`SpliceOptions::hashes`], when the bytes were written: lower-case hex SHA-256
    /// of the source and of the output.
    pub source_sha256: Option<String>,
    pub output_sha256: Option<String>,
}

/// The producing side of [`Output::write_spliced`]: says, in source order, up to where the
/// output is the source's bytes and which ranges of the source are replaced.
pub struct Splicer {
    len: usize,
    tx: mpsc::Sender<Vec<Piece>>,
    batch: Vec<Piece>,
    /// Source bytes before `pos` are in `batch` or with the writer.
    pos: usize,
    /// Source bytes from `pos` to `known` are unchanged, not yet batched.
    known: usize,
    /// Nothing is handed over before the first replacement.
    hold: bool,
    replacements: usize,
}

impl Splicer {
    /// The output has the source's bytes up to `end` (past the last replacement).
    pub fn copy_to(&mut self, end: usize) {
        self.known = self.known.max(end.min(self.len));
        if !self.hold && self.known - self.pos >= COPY_BATCH {
            self.batch.push(Piece::Copy(self.pos..self.known));
            self.pos = self.known;
            self.send();
        }
    }

    /// The source's `range` is replaced by `bytes`; the source's bytes before it (since the
    /// previous replacement) are copied. Ranges come in source order, after what
    /// [`Splicer::copy_to`] said is unchanged.
    pub fn replace(&mut self, range: Range<usize>, bytes: Vec<u8>) -> crate::Result<()> {
        if range.start < self.known || range.start > range.end || range.end > self.len {
            return Err(crate::Error::Invalid(format!(
                "a replacement of bytes {}..{} out of order (the output is written up to byte {})",
                range.start, range.end, self.known
            )));
        }
        if range.start > self.pos {
            self.batch.push(Piece::Copy(self.pos..range.start));
        }
        self.batch.push(Piece::Replace(range.clone(), bytes));
        (self.pos, self.known) = (range.end, range.end);
        self.hold = false;
        self.replacements += 1;
        self.send();
        Ok(())
    }

    /// The rest of the source, unchanged.
    fn finish(&mut self) {
        if !self.hold && self.pos < self.len {
            self.batch.push(Piece::Copy(self.pos..self.len));
        }
        (self.pos, self.known) = (self.len, self.len);
        self.send();
    }

    fn send(&mut self) {
        if !self.batch.is_empty() {
            // A writer that stopped says why when it is joined.
            let _ = self.tx.send(std::mem::take(&mut self.batch));
        }
    }
}

/// The writer thread of [`Output::write_spliced`]: writes the pieces as they come, hashing
/// them when asked, and flushes each [`WRITE_BACK_STEP`] to disk (Linux) so that the commit's
/// final flush has little left.
fn write_pieces(
    out: &mut Output,
    source: &[u8],
    pieces: mpsc::Receiver<Vec<Piece>>,
    hashes: bool,
) -> io::Result<Option<(sha2::Sha256, sha2::Sha256)>> {
    use sha2::Digest;
    let mut hashers = hashes.then(|| (sha2::Sha256::new(), sha2::Sha256::new()));
    let mut unflushed = 0usize;
    let range = |r: &Range<usize>| {
        source
            .get(r.clone())
            .ok_or_else(|| io::Error::other("a spliced range past the end of its source"))
    };
    for batch in pieces {
        for piece in batch {
            let (old, new) = match &piece {
                Piece::Copy(r) => (range(r)?, None),
                Piece::Replace(r, bytes) => (range(r)?, Some(bytes.as_slice())),
            };
            if let Some((before, after)) = &mut hashers {
                before.update(old);
                after.update(new.unwrap_or(old));
            }
            for chunk in new.unwrap_or(old).chunks(WRITE_BACK_STEP) {
                out.write_all(chunk)?;
                unflushed += chunk.len();
                if unflushed >= WRITE_BACK_STEP {
                    out.write_back()?;
                    unflushed = 0;
                }
            }
        }
    }
    Ok(hashers)
}

impl Output {
    /// Writes an output made of one source's bytes with some ranges replaced, from a second
    /// thread while `produce` finds the replacements (giving them to the [`Splicer`] in
    /// source order), then commits it as [`Output::commit`] does: the write, and on Linux
    /// most of its flush to disk, overlap the work that finds what to write.
    ///
    /// Nothing is committed when `produce` fails, when the writer fails, when a memory-mapped
    /// source shrank meanwhile (its bytes were not the file's), or, with
    /// [`SpliceOptions::only_if_changed`], when nothing was replaced: the output is dropped
    /// then, its temporary file removed.
    ///
    /// Flushing while writing, each 8 MB from the writer thread: Linux `fdatasync`
    /// (`File::sync_data`) of what was written; elsewhere nothing before the commit's
    /// flush (macOS's `sync_data` is a full `F_FULLFSYNC` of the drive's cache, not
    /// measured here as a step-wise flush; Windows' `FlushFileBuffers` likewise).
    pub fn write_spliced<T>(
        self,
        source: &[u8],
        options: SpliceOptions,
        produce: impl FnOnce(&mut Splicer) -> crate::Result<T>,
    ) -> crate::Result<(T, Spliced)> {
        let name = self.name.clone();
        let (tx, rx) = mpsc::channel();
        let (produced, replacements, written) = std::thread::scope(|s| {
            let writer = s.spawn(move || {
                let mut out = self;
                let hashes = write_pieces(&mut out, source, rx, options.hashes);
                (out, hashes)
            });
            let mut splicer = Splicer {
                len: source.len(),
                tx,
                batch: Vec::new(),
                pos: 0,
                known: 0,
                hold: options.only_if_changed,
                replacements: 0,
            };
            let produced = produce(&mut splicer);
            if produced.is_ok() {
                splicer.finish();
            }
            let replacements = splicer.replacements;
            // Dropping the splicer ends the writer's pieces.
            drop(splicer);
            (produced, replacements, writer.join())
        });
        let Ok((out, hashes)) = written else {
            return Err(crate::Error::io(
                &name,
                io::Error::other("the writer thread stopped"),
            ));
        };
        let value = produced?;
        let hashers = hashes.map_err(|e| crate::Error::io(&name, e))?;
        if super::mmap::is_damaged(source) {
            return Err(crate::Error::io(
                &name,
                io::Error::other("the source changed (it shrank) while it was being read"),
            ));
        }
        let mut done = Spliced {
            replacements,
            ..Spliced::default()
        };
        if options.only_if_changed && replacements == 0 {
            return Ok((value, done));
        }
        if let Some((before, after)) = hashers {
            use sha2::Digest;
            done.source_sha256 = Some(crate::io::hex(&before.finalize()));
            done.output_sha256 = Some(crate::io::hex(&after.finalize()));
        }
        out.commit()?;
        done.committed = true;
        Ok((value, done))
    }

    /// Flushes what was written so far to disk (Linux, files only), so that the commit has
    /// less to flush.
    fn write_back(&mut self) -> io::Result<()> {
        #[cfg(target_os = "linux")]
        if self.staged.is_none() {
            if let Some(Sink::Atomic(a)) = &mut self.sink {
                a.temp.flush()?;
                a.temp.get_ref().file.sync_data()?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::Opener;
    use super::*;

    #[test]
    fn uncommitted_output_leaves_the_original() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("scene.ma");
        std::fs::write(&p, b"original").unwrap();
        {
            let mut out = Opener::new().create(p.to_str().unwrap()).unwrap();
            out.write_all(b"half-writ").unwrap();
            // dropped without commit: a failed write
        }
        assert_eq!(std::fs::read(&p).unwrap(), b"original");
        let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(leftovers.len(), 1, "temporary file was not removed");
        let mut out = Opener::new().create(p.to_str().unwrap()).unwrap();
        assert!(out.is_seekable());
        out.write_all(b"new bytes").unwrap();
        out.seek(SeekFrom::Start(0)).unwrap();
        out.write_all(b"NEW").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"NEW bytes");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn devices_are_written_in_place_never_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let mut out = Opener::new().create("/dev/null").unwrap();
        assert!(!out.is_seekable());
        out.write_all(b"discarded").unwrap();
        out.commit().unwrap();
        let meta = std::fs::metadata("/dev/null").unwrap();
        assert!(meta.file_type().is_char_device(), "/dev/null was replaced");
    }

    #[cfg(unix)]
    #[test]
    fn keeps_permissions_and_writes_through_symlinks() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.ma");
        std::fs::write(&real, b"x").unwrap();
        std::fs::set_permissions(&real, std::fs::Permissions::from_mode(0o640)).unwrap();
        let link = dir.path().join("link.ma");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        super::super::write(link.to_str().unwrap(), b"updated").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read(&real).unwrap(), b"updated");
        let mode = std::fs::metadata(&real).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        let fresh = dir.path().join("fresh.ma");
        super::super::write(fresh.to_str().unwrap(), b"new").unwrap();
        let mode = std::fs::metadata(&fresh).unwrap().permissions().mode() & 0o777;
        assert_ne!(
            mode & 0o044,
            0,
            "new files should be readable by others (mode {mode:o})"
        );
    }

    #[cfg(unix)]
    #[test]
    fn read_only_targets_are_refused_unless_forced_and_keep_their_mode() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("locked.ma");
        std::fs::write(&p, b"mine").unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o444)).unwrap();
        let name = p.to_str().unwrap();
        let e = Opener::new().create(name).err().expect("refused");
        assert!(matches!(e, crate::Error::NotPermitted(_)), "{e}");
        assert!(e.to_string().contains("read-only"), "{e}");
        assert_eq!(std::fs::read(&p).unwrap(), b"mine");
        let mut out = Opener::new().force(true).create(name).unwrap();
        out.write_all(b"forced").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"forced");
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o444);
    }

    #[cfg(unix)]
    #[test]
    fn dangling_symlinks_are_written_through_and_stay_links() {
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("link.ma");
        std::os::unix::fs::symlink("sub/../real.ma", &link).unwrap();
        std::fs::create_dir(dir.path().join("sub")).unwrap();
        super::super::write(link.to_str().unwrap(), b"through").unwrap();
        let meta = std::fs::symlink_metadata(&link).unwrap();
        assert!(meta.file_type().is_symlink(), "the link was replaced");
        assert_eq!(
            std::fs::read(dir.path().join("real.ma")).unwrap(),
            b"through"
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_split_hard_link_is_reported() {
        use std::sync::atomic::{AtomicUsize, Ordering};
        static SEEN: AtomicUsize = AtomicUsize::new(0);
        fn count(m: &str) {
            if m.contains("hard links") {
                SEEN.fetch_add(1, Ordering::SeqCst);
            }
        }
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.ma");
        let b = dir.path().join("b.ma");
        std::fs::write(&a, b"old").unwrap();
        std::fs::hard_link(&a, &b).unwrap();
        super::super::temp::set_warning_handler(count);
        super::super::write(a.to_str().unwrap(), b"new").unwrap();
        super::super::temp::set_warning_handler(|m| eprintln!("mayaio: warning: {m}"));
        assert!(SEEN.load(Ordering::SeqCst) >= 1);
        assert_eq!(std::fs::read(&a).unwrap(), b"new");
        assert_eq!(std::fs::read(&b).unwrap(), b"old");
    }

    #[test]
    fn a_file_changed_since_it_was_read_is_not_replaced() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("shared.ma");
        std::fs::write(&p, b"version 1").unwrap();
        let name = p.to_str().unwrap();
        let read = Opener::new().read(name).unwrap();
        assert_eq!(&*read, b"version 1");
        // Another job rewrites it meanwhile.
        std::fs::write(&p, b"version 2 by someone else").unwrap();
        let mut out = Opener::new().create(name).unwrap();
        out.write_all(b"version 1, edited").unwrap();
        let e = out.commit().unwrap_err();
        assert!(e.to_string().contains("changed since it was read"), "{e}");
        assert_eq!(std::fs::read(&p).unwrap(), b"version 2 by someone else");
        // Read again: the write goes through.
        let _ = Opener::new().read(name).unwrap();
        super::super::write(name, b"version 3").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"version 3");
        // Changed between open and commit (no read first).
        let q = dir.path().join("raced.ma");
        std::fs::write(&q, b"a").unwrap();
        let mut out = Opener::new().create(q.to_str().unwrap()).unwrap();
        std::fs::write(&q, b"bb").unwrap();
        out.write_all(b"c").unwrap();
        assert!(out.commit().is_err());
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert!(
            names.iter().all(|n| !n.ends_with(".tmp")),
            "temporary files left: {names:?}"
        );
    }

    #[test]
    fn temporary_files_are_named_for_their_target_and_stale_ones_found() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("scene.ma");
        let out = Opener::new().create(p.to_str().unwrap()).unwrap();
        let open = super::super::temp::open_temp_files();
        let mine: Vec<_> = open
            .iter()
            .filter(|t| t.parent() == Some(dir.path()))
            .collect();
        assert_eq!(mine.len(), 1, "{open:?}");
        let file_name = mine[0].file_name().unwrap().to_str().unwrap().to_string();
        assert!(file_name.starts_with(&format!(".mayaio-{}-", std::process::id())));
        assert!(file_name.ends_with("-scene.ma.tmp"), "{file_name}");
        // Our own open temp file is not stale; one of a process that is gone is.
        assert!(super::super::stale_temp_files(dir.path()).is_empty());
        let dead = dir.path().join(".mayaio-4000000-0badf00d-scene.ma.tmp");
        std::fs::write(&dead, b"partial").unwrap();
        assert_eq!(super::super::stale_temp_files(dir.path()), vec![dead]);
        drop(out);
        assert!(!mine[0].exists(), "dropped output left its temporary file");
    }

    /// Files in `dir` (the temporary files of an output included).
    fn names_in(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn spliced_outputs_are_the_source_with_its_replacements_and_hashed() {
        use sha2::Digest;
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.ma");
        let name = p.to_str().unwrap();
        // Larger than a copy batch and a flush step, so that both happen.
        let mut source = b"head \"C:/a.png\" middle \"C:/b.png\" ".to_vec();
        source.extend(std::iter::repeat_n(b'x', WRITE_BACK_STEP + 3 * COPY_BATCH));
        source.extend_from_slice(b" \"C:/c.png\" tail");
        let at = |needle: &[u8]| {
            let i = memchr::memmem::find(&source, needle).unwrap();
            i..i + needle.len()
        };
        let (a, b, c) = (at(b"C:/a.png"), at(b"C:/b.png"), at(b"C:/c.png"));
        let options = SpliceOptions {
            hashes: true,
            only_if_changed: false,
        };
        let out = Opener::new().create(name).unwrap();
        let (v, done) = out
            .write_spliced(&source, options, |sp| {
                sp.replace(a.clone(), b"/mnt/a.png".to_vec())?;
                sp.copy_to(b.start);
                sp.replace(b.clone(), b"B".to_vec())?;
                for end in (b.end..c.start).step_by(4096) {
                    sp.copy_to(end);
                }
                // Out of order: refused, nothing else changes.
                assert!(sp.replace(a.clone(), Vec::new()).is_err());
                sp.replace(c.clone(), b"/mnt/c.png".to_vec())?;
                Ok(7)
            })
            .unwrap();
        assert_eq!(v, 7);
        let mut expected = source[..a.start].to_vec();
        expected.extend_from_slice(b"/mnt/a.png");
        expected.extend_from_slice(&source[a.end..b.start]);
        expected.extend_from_slice(b"B");
        expected.extend_from_slice(&source[b.end..c.start]);
        expected.extend_from_slice(b"/mnt/c.png");
        expected.extend_from_slice(&source[c.end..]);
        let written = std::fs::read(&p).unwrap();
        assert!(written == expected, "the spliced bytes differ");
        let hex = |b: &[u8]| crate::io::hex(&sha2::Sha256::digest(b));
        assert_eq!(done.replacements, 3);
        assert!(done.committed);
        assert_eq!(done.source_sha256, Some(hex(&source)));
        assert_eq!(done.output_sha256, Some(hex(&expected)));
        assert_eq!(names_in(dir.path()), vec!["out.ma".to_string()]);
    }

    #[test]
    fn a_spliced_output_that_fails_midway_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("old.ma"), b"old bytes").unwrap();
        let source = vec![b'y'; 3 * COPY_BATCH + 10];
        for target in ["new.ma", "old.ma"] {
            let p = dir.path().join(target);
            let out = Opener::new().create(p.to_str().unwrap()).unwrap();
            let e = out
                .write_spliced(&source, SpliceOptions::default(), |sp| {
                    sp.copy_to(2 * COPY_BATCH);
                    sp.replace(2 * COPY_BATCH + 1..2 * COPY_BATCH + 2, b"z".to_vec())?;
                    Err::<(), _>(crate::Error::Invalid("a rule failed".into()))
                })
                .unwrap_err();
            assert!(e.to_string().contains("a rule failed"), "{e}");
            assert_eq!(names_in(dir.path()), vec!["old.ma".to_string()], "{target}");
            assert_eq!(
                std::fs::read(dir.path().join("old.ma")).unwrap(),
                b"old bytes"
            );
        }
        // Nothing replaced with only_if_changed: not written, not committed.
        let p = dir.path().join("old.ma");
        let out = Opener::new().create(p.to_str().unwrap()).unwrap();
        let options = SpliceOptions {
            hashes: true,
            only_if_changed: true,
        };
        let ((), done) = out
            .write_spliced(&source, options, |sp| {
                sp.copy_to(source.len());
                Ok(())
            })
            .unwrap();
        assert_eq!(done, Spliced::default());
        assert_eq!(names_in(dir.path()), vec!["old.ma".to_string()]);
        assert_eq!(std::fs::read(&p).unwrap(), b"old bytes");
    }
}
