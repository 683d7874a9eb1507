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
//! Replacing a large file also frees the old one's blocks inside the rename (on a
//! filesystem mounted with online `discard`, ~40 ms for 52 MB on the project's VM): the
//! price of replacing it, not of the write.

use std::io::{self, BufWriter, Cursor, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::compress::Compression;
use super::logical::LogicalName;
use super::process::{self, ChildWriter};
use super::stamp::{self, Stamp};
use super::temp::{self, TempFile};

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
                    Ok(m) if !m.is_file() => Sink::Stream(Box::new(
                        std::fs::OpenOptions::new()
                            .write(true)
                            .open(&target)
                            .map_err(io_err)?,
                    )),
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
            LogicalName::Dash | LogicalName::Stdout => Sink::Stream(Box::new(io::stdout())),
            LogicalName::Stderr => Sink::Stream(Box::new(io::stderr())),
            LogicalName::Fd(n) => Sink::Stream(Box::new(
                std::fs::OpenOptions::new()
                    .write(true)
                    .open(format!("/dev/fd/{n}"))
                    .map_err(io_err)?,
            )),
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
}
