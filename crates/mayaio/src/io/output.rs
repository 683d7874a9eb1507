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
//! [`Output::write_spliced`] hands the pieces to a writer thread, which hashes the output
//! when asked (the source is hashed on a thread of its own, so the two SHA-256 run side by
//! side) and, on Linux, has a flusher thread `fdatasync` (`File::sync_data`) what was
//! written each 4 MB behind it, so that the disk writes while the writer copies and the
//! commit's `sync_all` has little left. Measured (stop 26, 52 MB, a model and the command):
//! the writer waiting for its own `fdatasync` every 8 MB (stop 25) kept the disk idle while
//! it copied, and the writer, not the scan, set the time; `sync_file_range(WRITE)` kicks
//! (stop 25) left 75-78 ms to the final flush. Copying the unchanged spans in the kernel
//! (`copy_file_range` from the source file) and preallocating the output (`fallocate`)
//! were measured with the same model (load ~5) and gave nothing over `write` from the
//! mapping: the in-kernel copy 25-46 ms against 26-49 ms, 104-136 ms against 93-122 ms
//! with its flush; preallocated 78-124 ms in all. Neither is used.
//!
//! Replacing a large file also frees the old one's blocks when its last name goes; on a
//! filesystem mounted with online `discard` and no journal (the project's VM) that is a
//! synchronous discard of every block, 25-55 ms for 52 MB. It cannot leave the command's
//! time without leaving a file or a process behind (stop 25: a second hard link moves it
//! to the unlink, a kept descriptor to its close). On Linux the commit holds a large
//! replaced file open across the rename and closes it beside the directory's flush, so
//! that the two overlap (see `hold_replaced`); `--in-place` unmaps its input first, so
//! that the replaced input is freed there too.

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

/// Replaced files at least this large are held open across the rename (Linux, local
/// filesystems), so that freeing them is not inside the rename.
#[cfg_attr(not(target_os = "linux"), allow(dead_code))]
const HOLD_REPLACED: u64 = 4 << 20;

/// The file a commit replaces, opened so that the rename does not free it (Linux, a
/// regular file of [`HOLD_REPLACED`] bytes or more on a local filesystem; None otherwise,
/// and when it cannot be opened: the rename frees it then, as before).
///
/// Freeing a large file when its last name goes is inside the rename that replaces it; on a
/// filesystem mounted with online `discard` and no journal (the project's VM) that is a
/// synchronous discard, 25-55 ms for 52 MB (stop 25). Held open, the rename is cheap and
/// the descriptor's close frees it instead, which [`Output::commit`] does beside the
/// directory's flush; nothing outlives the commit. Network filesystems are left out: NFS
/// keeps a renamed-over file that is still open as a `.nfs*` file ("silly rename") until it
/// is closed, an extra round trip for no gain (the server frees it).
fn hold_replaced(target: &Path, meta: &std::fs::Metadata) -> Option<std::fs::File> {
    #[cfg(target_os = "linux")]
    {
        if !meta.is_file() || meta.len() < HOLD_REPLACED {
            return None;
        }
        let f = std::fs::File::open(target).ok()?;
        local_filesystem(&f).then_some(f)
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = (target, meta);
        None
    }
}

/// True for the local filesystems whose freeing [`hold_replaced`] moves (ext2/3/4, XFS,
/// Btrfs, F2FS, tmpfs).
#[cfg(target_os = "linux")]
#[allow(unsafe_code)]
fn local_filesystem(f: &std::fs::File) -> bool {
    use std::os::fd::AsRawFd;
    const LOCAL: [i64; 5] = [0xEF53, 0x5846_5342, 0x9123_683E, 0xF2F5_2010, 0x0102_1994];
    // SAFETY: fstatfs fills the zeroed struct it is given, for an open descriptor.
    let mut st: libc::statfs = unsafe { std::mem::zeroed() };
    if unsafe { libc::fstatfs(f.as_raw_fd(), &mut st) } != 0 {
        return false;
    }
    #[allow(clippy::unnecessary_cast)]
    LOCAL.contains(&(st.f_type as i64))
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
                let replaced = now.as_ref().and_then(|m| hold_replaced(&target, m));
                temp.persist(&target).map_err(io_err)?;
                // The replaced file is freed (its last name is gone) beside the directory's
                // flush, when it was held open; both are done when commit returns.
                std::thread::scope(|s| {
                    if let Some(old) = replaced {
                        s.spawn(move || drop(old));
                    }
                    #[cfg(unix)]
                    if let Some(dir) = target.parent() {
                        if let Ok(d) = std::fs::File::open(dir) {
                            let _ = d.sync_all();
                        }
                    }
                });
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

/// Bytes written between two kicks of a spliced output's flusher (Linux).
const WRITE_BACK_STEP: usize = 4 << 20;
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
    /// With [`SpliceOptions::hashes`]: lower-case hex SHA-256 of the source, and of the
    /// output when it was written (None with nothing replaced and
    /// [`SpliceOptions::only_if_changed`]: the output would be the source).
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
/// the output when asked, and (Linux) has a flusher thread take each [`WRITE_BACK_STEP`]
/// written to disk behind it, so that the commit's final flush has little left and the
/// writer never waits for the disk.
fn write_pieces(
    out: &mut Output,
    source: &[u8],
    pieces: mpsc::Receiver<Vec<Piece>>,
    hash: bool,
) -> io::Result<Option<sha2::Sha256>> {
    use sha2::Digest;
    let mut hasher = hash.then(sha2::Sha256::new);
    let range = |r: &Range<usize>| {
        source
            .get(r.clone())
            .ok_or_else(|| io::Error::other("a spliced range past the end of its source"))
    };
    let behind = out.flush_behind_handle();
    std::thread::scope(|s| {
        let (kick, kicks) = mpsc::channel::<()>();
        let flusher = behind.map(|file| s.spawn(move || flush_behind(&file, &kicks)));
        let mut unflushed = 0usize;
        let written = (|| {
            for batch in pieces {
                for piece in batch {
                    let bytes = match &piece {
                        Piece::Copy(r) => range(r)?,
                        Piece::Replace(r, bytes) => {
                            range(r)?;
                            bytes.as_slice()
                        }
                    };
                    if let Some(h) = &mut hasher {
                        h.update(bytes);
                    }
                    for chunk in bytes.chunks(WRITE_BACK_STEP) {
                        out.write_all(chunk)?;
                        unflushed += chunk.len();
                        if flusher.is_some() && unflushed >= WRITE_BACK_STEP {
                            // In the kernel before the flusher is told.
                            out.flush()?;
                            let _ = kick.send(());
                            unflushed = 0;
                        }
                    }
                }
            }
            Ok(())
        })();
        // The flusher stops once told there is nothing more (the commit flushes the rest).
        drop(kick);
        let flushed = match flusher {
            Some(f) => f
                .join()
                .unwrap_or_else(|_| Err(io::Error::other("the flusher thread stopped"))),
            None => Ok(()),
        };
        written.and(flushed)
    })?;
    Ok(hasher)
}

/// The flusher of a spliced output (Linux): `fdatasync` of what was written whenever the
/// writer says another [`WRITE_BACK_STEP`] is in the kernel, one flush for every kick that
/// came while the previous one ran, none once the writer is done (the commit's `fsync`
/// follows). It runs beside the writer, so the disk writes while the writer copies. An
/// error fails the output: the descriptor shares the file's error state, so the commit's
/// own `fsync` might not see it again.
fn flush_behind(file: &std::fs::File, kicks: &mpsc::Receiver<()>) -> io::Result<()> {
    while kicks.recv().is_ok() {
        loop {
            match kicks.try_recv() {
                Ok(()) => continue,
                Err(mpsc::TryRecvError::Empty) => break,
                Err(mpsc::TryRecvError::Disconnected) => return Ok(()),
            }
        }
        file.sync_data()?;
    }
    Ok(())
}

impl Output {
    /// Writes an output made of one source's bytes with some ranges replaced, from a second
    /// thread while `produce` finds the replacements (giving them to the [`Splicer`] in
    /// source order): the write, its hashes and on Linux most of its flush to disk overlap
    /// the work that finds what to write. [`SplicedOutput::commit`] then commits it as
    /// [`Output::commit`] does; the source need not live until then (a memory-mapped input
    /// that the commit replaces, `--in-place`, can be unmapped first, so that the replaced
    /// file is freed beside the commit's directory flush, see [`Output::commit`]).
    ///
    /// Nothing is written or committed when `produce` fails, when the writer fails, when a
    /// memory-mapped source shrank meanwhile (its bytes were not the file's), or, with
    /// [`SpliceOptions::only_if_changed`], when nothing was replaced: the output is dropped
    /// then, its temporary file removed.
    ///
    /// Threads: the writer; with [`SpliceOptions::hashes`] a hasher of the source (the
    /// writer hashes the output, so the two SHA-256 run side by side); on Linux a flusher
    /// behind the writer (`fdatasync`, `File::sync_data`, each 4 MB written;
    /// elsewhere nothing before the commit's flush: macOS's `sync_data` is a full
    /// `F_FULLFSYNC` of the drive's cache and Windows' `FlushFileBuffers` likewise, neither
    /// measured as a step-wise flush).
    pub fn write_spliced<T>(
        self,
        source: &[u8],
        options: SpliceOptions,
        produce: impl FnOnce(&mut Splicer) -> crate::Result<T>,
    ) -> crate::Result<(T, SplicedOutput)> {
        use sha2::Digest;
        let name = self.name.clone();
        let (tx, rx) = mpsc::channel();
        let (produced, replacements, written, source_sha256) = std::thread::scope(|s| {
            let writer = s.spawn(move || {
                let mut out = self;
                let hashes = write_pieces(&mut out, source, rx, options.hashes);
                (out, hashes)
            });
            let source_hash = options
                .hashes
                .then(|| s.spawn(|| crate::io::hex(&sha2::Sha256::digest(source))));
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
            let source_sha256 = source_hash.map(|h| {
                // A hashing thread cannot fail; were it to, hash here instead.
                h.join()
                    .unwrap_or_else(|_| crate::io::hex(&sha2::Sha256::digest(source)))
            });
            (produced, replacements, writer.join(), source_sha256)
        });
        let Ok((out, hashes)) = written else {
            return Err(crate::Error::io(
                &name,
                io::Error::other("the writer thread stopped"),
            ));
        };
        let value = produced?;
        let hasher = hashes.map_err(|e| crate::Error::io(&name, e))?;
        if super::mmap::is_damaged(source) {
            return Err(crate::Error::io(
                &name,
                io::Error::other("the source changed (it shrank) while it was being read"),
            ));
        }
        let mut done = Spliced {
            replacements,
            source_sha256,
            ..Spliced::default()
        };
        if options.only_if_changed && replacements == 0 {
            return Ok((value, SplicedOutput { out: None, done }));
        }
        done.output_sha256 = hasher.map(|h| crate::io::hex(&h.finalize()));
        Ok((
            value,
            SplicedOutput {
                out: Some(out),
                done,
            },
        ))
    }

    /// A second descriptor of the temporary file for [`flush_behind`] (Linux, uncompressed
    /// files only; None elsewhere: no flush before the commit's).
    fn flush_behind_handle(&self) -> Option<std::fs::File> {
        #[cfg(target_os = "linux")]
        if self.staged.is_none() {
            if let Some(Sink::Atomic(a)) = &self.sink {
                return a.temp.get_ref().file.try_clone().ok();
            }
        }
        None
    }
}

/// A spliced output, written and checked ([`Output::write_spliced`]), not yet committed.
/// Dropping it discards it (the temporary file is removed).
#[must_use = "a spliced output is discarded unless committed"]
pub struct SplicedOutput {
    /// None: nothing to commit ([`SpliceOptions::only_if_changed`] with no replacement).
    out: Option<Output>,
    done: Spliced,
}

impl SplicedOutput {
    /// What was written (not yet committed).
    pub fn spliced(&self) -> &Spliced {
        &self.done
    }

    /// Commits the output ([`Output::commit`]); with nothing to commit, does nothing
    /// ([`Spliced::committed`] false).
    pub fn commit(self) -> crate::Result<Spliced> {
        let SplicedOutput { out, mut done } = self;
        if let Some(out) = out {
            out.commit()?;
            done.committed = true;
        }
        Ok(done)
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
        let (v, pending) = out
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
        // Written, not yet committed: only the temporary file is there.
        assert!(!p.exists());
        assert!(!pending.spliced().committed);
        let done = pending.commit().unwrap();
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
            let Err(e) = out.write_spliced(&source, SpliceOptions::default(), |sp| {
                sp.copy_to(2 * COPY_BATCH);
                sp.replace(2 * COPY_BATCH + 1..2 * COPY_BATCH + 2, b"z".to_vec())?;
                Err::<(), _>(crate::Error::Invalid("a rule failed".into()))
            }) else {
                panic!("a failing producer was committed");
            };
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
        let ((), pending) = out
            .write_spliced(&source, options, |sp| {
                sp.copy_to(source.len());
                Ok(())
            })
            .unwrap();
        let done = pending.commit().unwrap();
        assert!(!done.committed);
        assert_eq!(done.replacements, 0);
        // The source's hash is there (it was hashed beside the scan); no output's.
        let hex = |b: &[u8]| crate::io::hex(&<sha2::Sha256 as sha2::Digest>::digest(b));
        assert_eq!(done.source_sha256, Some(hex(&source)));
        assert_eq!(done.output_sha256, None);
        assert_eq!(names_in(dir.path()), vec!["old.ma".to_string()]);
        assert_eq!(std::fs::read(&p).unwrap(), b"old bytes");
    }

    #[test]
    fn a_written_spliced_output_dropped_uncommitted_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("old.ma");
        std::fs::write(&p, b"old bytes").unwrap();
        let source = vec![b'q'; WRITE_BACK_STEP + COPY_BATCH];
        let out = Opener::new().create(p.to_str().unwrap()).unwrap();
        let ((), pending) = out
            .write_spliced(&source, SpliceOptions::default(), |sp| {
                sp.replace(5..6, b"Q".to_vec())
            })
            .unwrap();
        assert_eq!(pending.spliced().replacements, 1);
        drop(pending);
        assert_eq!(names_in(dir.path()), vec!["old.ma".to_string()]);
        assert_eq!(std::fs::read(&p).unwrap(), b"old bytes");
    }

    /// A compressed target is staged and compressed at the commit: no flusher (its
    /// fallback is the commit's single flush), same bytes.
    #[test]
    fn a_spliced_compressed_output_is_written_without_a_flusher() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.ma.gz");
        let source: Vec<u8> = (0..WRITE_BACK_STEP + 5)
            .map(|i| b"abc \"C:/x\";\n"[i % 12])
            .collect();
        let out = Opener::new().create(p.to_str().unwrap()).unwrap();
        assert!(out.flush_behind_handle().is_none());
        let at = memchr::memmem::find(&source, b"C:/x").unwrap();
        let ((), pending) = out
            .write_spliced(&source, SpliceOptions::default(), |sp| {
                sp.replace(at..at + 4, b"/mnt/x".to_vec())
            })
            .unwrap();
        assert!(pending.commit().unwrap().committed);
        let mut expected = source[..at].to_vec();
        expected.extend_from_slice(b"/mnt/x");
        expected.extend_from_slice(&source[at + 4..]);
        let read = Opener::new().read(p.to_str().unwrap()).unwrap();
        assert!(*read == expected[..], "the decompressed output differs");
        assert_eq!(names_in(dir.path()), vec!["out.ma.gz".to_string()]);
    }

    /// A large replaced file is held open across the rename (Linux, local filesystems) and
    /// freed beside the directory's flush; small ones, and other systems, are not held.
    /// Either way the commit replaces it whole and leaves nothing behind.
    #[test]
    fn a_large_replaced_file_is_freed_beside_the_commit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("big.ma");
        let old = vec![b'o'; HOLD_REPLACED as usize + 1];
        std::fs::write(&p, &old).unwrap();
        let meta = std::fs::metadata(&p).unwrap();
        let held = hold_replaced(&p, &meta);
        #[cfg(target_os = "linux")]
        if let Ok(f) = std::fs::File::open(&p) {
            assert_eq!(held.is_some(), local_filesystem(&f));
        }
        #[cfg(not(target_os = "linux"))]
        assert!(held.is_none());
        drop(held);
        std::fs::write(dir.path().join("small.ma"), b"s").unwrap();
        let small = dir.path().join("small.ma");
        assert!(hold_replaced(&small, &std::fs::metadata(&small).unwrap()).is_none());
        // An open reader of the old file keeps its bytes; the name gets the new ones.
        let mut reader = std::fs::File::open(&p).unwrap();
        let mut out = Opener::new().create(p.to_str().unwrap()).unwrap();
        out.write_all(b"new").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"new");
        let mut kept = Vec::new();
        io::Read::read_to_end(&mut reader, &mut kept).unwrap();
        assert!(kept == old, "the old file's bytes changed under its reader");
        let mut names = names_in(dir.path());
        names.sort();
        assert_eq!(names, vec!["big.ma".to_string(), "small.ma".to_string()]);
    }
}
