//! Outputs: atomic file replacement, streams, commands, and compression on commit.

use std::io::{self, BufWriter, Cursor, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::compress::Compression;
use super::logical::LogicalName;
use super::process::{self, ChildWriter};

enum Sink {
    /// A temporary file beside `target`, renamed over it on commit.
    Atomic {
        temp: BufWriter<tempfile::NamedTempFile>,
        target: PathBuf,
    },
    Stream(Box<dyn Write + Send>),
    Child(ChildWriter),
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

impl Output {
    pub(crate) fn open(logical: &LogicalName, filter: Option<String>) -> crate::Result<Output> {
        let name = logical.to_string();
        let io_err = |e: io::Error| crate::Error::io(name.clone(), e);
        let sink = match logical {
            LogicalName::Path(p) | LogicalName::Mmap(p)
                if std::fs::metadata(p).is_ok_and(|m| !m.is_file() && !m.is_dir()) =>
            {
                // A device, FIFO or socket (`/dev/null`, a named pipe): renaming a temp
                // file over it would replace the device with a plain file, so the bytes
                // go to it directly, as a stream.
                Sink::Stream(Box::new(
                    std::fs::OpenOptions::new()
                        .write(true)
                        .open(p)
                        .map_err(io_err)?,
                ))
            }
            LogicalName::Path(p) | LogicalName::Mmap(p) => {
                let target = real_target(p);
                let dir = match target.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
                    _ => PathBuf::from("."),
                };
                let mut builder = tempfile::Builder::new();
                builder.prefix(".mayaio-").suffix(".tmp");
                // New files get the usual 0666 & ~umask, not the temp file's private 0600
                // (files that already exist keep their own mode, see `commit`).
                #[cfg(unix)]
                {
                    use std::os::unix::fs::PermissionsExt;
                    builder.permissions(std::fs::Permissions::from_mode(0o666));
                }
                let temp = builder.tempfile_in(&dir).map_err(io_err)?;
                Sink::Atomic {
                    temp: BufWriter::with_capacity(1 << 16, temp),
                    target,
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
    /// target atomically (keeping the permissions of the file it replaces).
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
            Sink::Atomic { temp, target } => {
                let temp = temp.into_inner().map_err(|e| io_err(e.into_error()))?;
                temp.as_file().sync_all().map_err(io_err)?;
                if let Ok(meta) = std::fs::metadata(&target) {
                    std::fs::set_permissions(temp.path(), meta.permissions()).map_err(io_err)?;
                }
                temp.persist(&target).map_err(|e| io_err(e.error))?;
            }
            Sink::Stream(mut w) => w.flush().map_err(io_err)?,
            Sink::Child(c) => c.finish().map_err(io_err)?,
        }
        Ok(())
    }
}

/// Writing through a symlink replaces the file it points to, not the link.
fn real_target(p: &Path) -> PathBuf {
    match std::fs::symlink_metadata(p) {
        Ok(m) if m.file_type().is_symlink() => {
            std::fs::canonicalize(p).unwrap_or_else(|_| p.into())
        }
        _ => p.to_path_buf(),
    }
}

fn sink_writer(sink: &mut Sink) -> &mut dyn Write {
    match sink {
        Sink::Atomic { temp, .. } => temp,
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
            Some(Sink::Atomic { temp, .. }) => temp.seek(pos),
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
}
