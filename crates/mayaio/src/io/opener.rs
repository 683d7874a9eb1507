//! Opening logical names for reading, and the switches that allow running commands.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use super::compress::Compression;
use super::inflate::{self, Limits};
use super::logical::LogicalName;
use super::mmap::{self, Mapping};
use super::output::Output;
use super::process::{self, ChildReader};
use super::search_path::SearchPath;

/// A whole source in memory: read into a buffer, or a guarded memory map (see
/// [`super::mmap`]).
pub enum Data {
    Owned(Vec<u8>),
    Mapped(Mapping),
    /// Bytes an [`Opener`] serves for a name (read once, handed on without a copy).
    Shared(std::sync::Arc<Vec<u8>>),
}

impl std::ops::Deref for Data {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        match self {
            Data::Owned(v) => v,
            Data::Mapped(m) => m.bytes(),
            Data::Shared(v) => v,
        }
    }
}

impl AsRef<[u8]> for Data {
    fn as_ref(&self) -> &[u8] {
        self
    }
}

impl std::fmt::Debug for Data {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let kind = match self {
            Data::Owned(_) => "Owned",
            Data::Mapped(_) => "Mapped",
            Data::Shared(_) => "Shared",
        };
        write!(f, "Data::{kind}({} bytes)", self.len())
    }
}

impl Data {
    /// The bytes as an owned vector (copies a mapping).
    pub fn into_vec(self) -> Vec<u8> {
        match self {
            Data::Owned(v) => v,
            Data::Mapped(m) => m.bytes().to_vec(),
            Data::Shared(v) => std::sync::Arc::try_unwrap(v).unwrap_or_else(|v| v.to_vec()),
        }
    }

    /// Fails when the file shrank (or its device failed) while it was mapped: the bytes
    /// read since are zeros, not the file's. Every reader that takes `Data` calls this
    /// when it is done.
    pub fn check(&self) -> crate::Result<()> {
        match self {
            Data::Mapped(m) if m.is_damaged() => Err(mmap::changed_error(m.name())),
            _ => Ok(()),
        }
    }
}

/// Opens logical names. Defaults are safe: no commands, no remote access.
#[derive(Debug, Clone)]
pub struct Opener {
    allow_exec: bool,
    allow_remote: bool,
    search_path: SearchPath,
    filter: Option<String>,
    mmap_threshold: u64,
    limits: Limits,
    force: bool,
    /// Names served from bytes already read (see [`Opener::with_content`]).
    content: Vec<Served>,
}

/// A name served from bytes already read.
#[derive(Debug, Clone)]
struct Served {
    name: String,
    bytes: std::sync::Arc<Vec<u8>>,
    /// The bytes are a regular file's whole content as it is on disk (not decompressed,
    /// not a stream): its size is theirs ([`Opener::with_file_content`]).
    file: bool,
}

impl Default for Opener {
    fn default() -> Self {
        Opener {
            allow_exec: false,
            allow_remote: false,
            search_path: SearchPath::new(),
            filter: None,
            mmap_threshold: 1 << 20,
            limits: Limits::default(),
            force: false,
            content: Vec::new(),
        }
    }
}

impl Opener {
    pub fn new() -> Self {
        Self::default()
    }

    /// Allows `pipe:` names and external filters to run shell commands.
    pub fn allow_exec(mut self, yes: bool) -> Self {
        self.allow_exec = yes;
        self
    }

    /// Allows `host:path` names to run `ssh`.
    pub fn allow_remote(mut self, yes: bool) -> Self {
        self.allow_remote = yes;
        self
    }

    /// Sets the search path for relative names (`FLsetpath`).
    pub fn search_path(mut self, path: SearchPath) -> Self {
        self.search_path = path;
        self
    }

    /// Passes every source through `cmd` (read from its stdin, result from its stdout)
    /// before parsing — flib's `FLfilter`. Needs [`Opener::allow_exec`].
    pub fn filter(mut self, cmd: impl Into<String>) -> Self {
        self.filter = Some(cmd.into());
        self
    }

    /// Files at least this large are memory-mapped by [`Opener::read`]; `u64::MAX` never
    /// maps. Default 1 MiB.
    pub fn mmap_threshold(mut self, bytes: u64) -> Self {
        self.mmap_threshold = bytes;
        self
    }

    /// How much a decompressed stream or a source of unknown size may produce (default:
    /// the process-wide [`super::set_default_limits`]).
    pub fn limits(mut self, limits: Limits) -> Self {
        self.limits = limits;
        self
    }

    /// Lets outputs replace read-only files (keeping their mode), as `--force` does.
    pub fn force(mut self, yes: bool) -> Self {
        self.force = yes;
        self
    }

    /// Serves `name` from `bytes` (its decompressed content) instead of reading its
    /// source again: an input read once ([`crate::detect::sniff`]) handed on, so standard
    /// input and pipes are never read twice. Each call adds a name (a name given again
    /// is served from the latest bytes).
    pub fn with_content(self, name: &str, bytes: std::sync::Arc<Vec<u8>>) -> Self {
        self.serve(name, bytes, false)
    }

    /// [`Opener::with_content`] for bytes that are the whole of the regular, uncompressed
    /// file `name` as read from disk: whoever reads it next also learns its size and first
    /// bytes from them ([`Opener::served_file`]) instead of stat-ing and opening it again.
    pub fn with_file_content(self, name: &str, bytes: std::sync::Arc<Vec<u8>>) -> Self {
        self.serve(name, bytes, true)
    }

    fn serve(mut self, name: &str, bytes: std::sync::Arc<Vec<u8>>, file: bool) -> Self {
        self.content.retain(|s| s.name != name);
        self.content.push(Served {
            name: name.to_string(),
            bytes,
            file,
        });
        self
    }

    fn content_of(&self, name: &str) -> Option<&std::sync::Arc<Vec<u8>>> {
        self.content
            .iter()
            .find(|s| s.name == name)
            .map(|s| &s.bytes)
    }

    /// The bytes of `name` when they are served as a whole regular file's content
    /// ([`Opener::with_file_content`]): its size on disk is their length.
    pub fn served_file(&self, name: &str) -> Option<&[u8]> {
        self.content
            .iter()
            .find(|s| s.name == name && s.file)
            .map(|s| s.bytes.as_slice())
    }

    pub fn get_limits(&self) -> Limits {
        self.limits
    }

    pub fn exec_allowed(&self) -> bool {
        self.allow_exec
    }

    pub fn remote_allowed(&self) -> bool {
        self.allow_remote
    }

    pub fn get_search_path(&self) -> &SearchPath {
        &self.search_path
    }

    /// Parses a name and resolves relative paths against the search path.
    pub fn resolve(&self, name: &str) -> crate::Result<LogicalName> {
        let logical = LogicalName::parse(name)?;
        Ok(match logical {
            LogicalName::Path(p) => LogicalName::Path(self.resolve_path(p)),
            LogicalName::Mmap(p) => LogicalName::Mmap(self.resolve_path(p)),
            other => other,
        })
    }

    fn resolve_path(&self, p: PathBuf) -> PathBuf {
        // Without a search path a name is itself (no stat to find that out).
        if self.search_path.is_empty() {
            return p;
        }
        self.search_path.resolve(&p).unwrap_or(p)
    }

    fn check_exec(&self, name: &str) -> crate::Result<()> {
        if self.allow_exec {
            Ok(())
        } else {
            Err(crate::Error::NotPermitted(format!(
                "{name}: running commands is disabled; enable it explicitly (--allow-exec) to use pipe: names and filters"
            )))
        }
    }

    fn check_remote(&self, name: &str) -> crate::Result<()> {
        if self.allow_remote {
            Ok(())
        } else {
            Err(crate::Error::NotPermitted(format!(
                "{name}: remote access through ssh is disabled; enable it explicitly (--allow-remote)"
            )))
        }
    }

    /// Reads a whole source, decompressing `.gz` / `.Z` (by content), after the filter.
    /// Regular files at least [`Opener::mmap_threshold`] large are mapped (guarded against
    /// truncation); compressed files and streams are decompressed as they are read, within
    /// the [`Limits`].
    pub fn read(&self, name: &str) -> crate::Result<Data> {
        if let Some(bytes) = self.content_of(name) {
            return Ok(Data::Shared(bytes.clone()));
        }
        let logical = self.resolve(name)?;
        let display = logical.to_string();
        if self.filter.is_none() {
            match &logical {
                LogicalName::Path(p) => {
                    return self.read_file(p, &logical, &display, self.mmap_threshold)
                }
                LogicalName::Mmap(p) => return self.read_file(p, &logical, &display, 0),
                _ => {}
            }
        }
        let raw = match &self.filter {
            Some(cmd) => {
                self.check_exec(&display)?;
                let input = match &logical {
                    LogicalName::Path(p) | LogicalName::Mmap(p) => {
                        let file = File::open(p).map_err(|e| crate::Error::io(&display, e))?;
                        inflate::read_all(
                            inflate::bounded_stream(file, &display, self.limits),
                            &display,
                            0,
                        )?
                    }
                    _ => self.read_stream(&logical, &display)?,
                };
                process::filter(process::shell(cmd), &display, &input)?
            }
            None => self.read_stream(&logical, &display)?,
        };
        self.expect_suffix(&logical, &display, &raw)?;
        match Compression::sniff(&raw) {
            Compression::None => Ok(Data::Owned(raw)),
            kind => Ok(Data::Owned(inflate::read_all(
                inflate::inflate(&raw[..], kind, &display, self.limits),
                &display,
                raw.len().saturating_mul(4),
            )?)),
        }
    }

    /// A stream source read whole, bounded by the limits.
    fn read_stream(&self, logical: &LogicalName, display: &str) -> crate::Result<Vec<u8>> {
        let raw = self.raw_reader(logical, display)?;
        inflate::read_all(
            inflate::bounded_stream(raw, display, self.limits),
            display,
            0,
        )
    }

    /// A file: mapped when large (and not compressed), read when small, streamed through
    /// the limits when it is compressed or not a regular file (a device, a FIFO).
    fn read_file(
        &self,
        path: &Path,
        logical: &LogicalName,
        display: &str,
        map_from: u64,
    ) -> crate::Result<Data> {
        let io_err = |e: io::Error| crate::Error::io(display, e);
        let file = File::open(path).map_err(io_err)?;
        self.read_open_file(file, path, logical, display, map_from)
    }

    fn read_open_file(
        &self,
        file: File,
        path: &Path,
        logical: &LogicalName,
        display: &str,
        map_from: u64,
    ) -> crate::Result<Data> {
        let io_err = |e: io::Error| crate::Error::io(display, e);
        let meta = file.metadata().map_err(io_err)?;
        if !meta.is_file() {
            let raw = inflate::read_all(
                inflate::bounded_stream(file, display, self.limits),
                display,
                0,
            )?;
            self.expect_suffix(logical, display, &raw)?;
            return match Compression::sniff(&raw) {
                Compression::None => Ok(Data::Owned(raw)),
                kind => Ok(Data::Owned(inflate::read_all(
                    inflate::inflate(&raw[..], kind, display, self.limits),
                    display,
                    0,
                )?)),
            };
        }
        super::stamp::remember(path, &meta);
        let len = meta.len();
        let mut head = [0u8; 2];
        let got = read_head(&file, &mut head).map_err(io_err)?;
        let head = &head[..got];
        self.expect_suffix(logical, display, head)?;
        let kind = Compression::sniff(head);
        if kind != Compression::None {
            let hint = usize::try_from(len).unwrap_or(0).saturating_mul(4);
            let hint = hint.min(usize::try_from(self.limits.max_inflate).unwrap_or(usize::MAX));
            let stream = inflate::inflate(
                BufReader::with_capacity(1 << 16, file),
                kind,
                display,
                self.limits,
            );
            return Ok(Data::Owned(inflate::read_all(stream, display, hint)?));
        }
        if len >= map_from {
            let mapping = if map_from == 0 {
                Some(mmap::map_named(&file, display).map_err(io_err)?)
            } else {
                mmap::map_guarded(&file, display).map_err(io_err)?
            };
            if let Some(m) = mapping {
                return Ok(Data::Mapped(m));
            }
        }
        // A regular file that keeps growing is still cut off at the limit.
        let hint = usize::try_from(len).unwrap_or(0);
        let v = inflate::read_all(
            inflate::bounded_stream(file, display, self.limits.or_at_least(len)),
            display,
            hint,
        )?;
        Ok(Data::Owned(v))
    }

    /// Reads a file whose name came from inside a file (an IFF `INCL` or `PATH`, a scene's
    /// reference, a texture path): always a plain path — never `pipe:`, `host:`, `fd:` or
    /// any other logical name, whatever the opener allows — and only a regular file (a
    /// device, FIFO or socket is refused without blocking). Size and decompression are
    /// bounded by the limits as for any other read.
    pub fn read_content_path(&self, path: &Path) -> crate::Result<Data> {
        let display = path.display().to_string();
        let file = open_regular(path).map_err(|e| crate::Error::io(&display, e))?;
        let logical = LogicalName::Path(path.to_path_buf());
        self.read_open_file(file, path, &logical, &display, self.mmap_threshold)
    }

    fn expect_suffix(
        &self,
        logical: &LogicalName,
        display: &str,
        head: &[u8],
    ) -> crate::Result<()> {
        let by_name = logical
            .file_name()
            .map(|n| Compression::from_name(&n))
            .unwrap_or(Compression::None);
        if by_name != Compression::None && Compression::sniff(head) != by_name {
            return Err(crate::Error::format(
                0,
                format!("{by_name:?} data, as the file name's suffix says"),
                crate::error::describe_bytes(&head[..head.len().min(4)]),
            )
            .with_source(display));
        }
        Ok(())
    }

    /// A streaming reader of the decompressed source (constant memory, within the limits).
    pub fn reader(&self, name: &str) -> crate::Result<Box<dyn Read + Send>> {
        Ok(self.stream(name)?.reader)
    }

    /// [`Opener::reader`], and what the source was: its compression (by content) and
    /// whether it is a regular file that can be read again by name.
    pub(crate) fn stream(&self, name: &str) -> crate::Result<Stream> {
        Ok(self.stream_head(name, 0)?.0)
    }

    /// [`Opener::stream`]; for a regular, uncompressed file also its first `want` bytes
    /// (fewer when it is shorter), read straight into the returned buffer, the stream
    /// going on after them. The prefix of a small file is then read once, into its own
    /// buffer, not into the stream's buffer and copied out ([`crate::detect::sniff`]).
    /// None: nothing was read ahead.
    pub(crate) fn stream_head(
        &self,
        name: &str,
        want: usize,
    ) -> crate::Result<(Stream, Option<Vec<u8>>)> {
        if let Some(bytes) = self.content_of(name) {
            let stream = Stream {
                compression: Compression::None,
                regular: false,
                reader: Box::new(io::Cursor::new(SharedBytes(bytes.clone()))),
            };
            return Ok((stream, None));
        }
        let logical = self.resolve(name)?;
        let display = logical.to_string();
        // A file's own metadata (the fstat of the open file) says whether it is regular.
        let (mut raw, regular): (Box<dyn Read + Send>, bool) = match &self.filter {
            Some(_) => (
                Box::new(io::Cursor::new(self.read(name)?.into_vec())),
                false,
            ),
            None => self.raw_reader_of(&logical, &display)?,
        };
        if want > 0 && regular {
            let mut head = Vec::with_capacity(want);
            (&mut raw)
                .take(want as u64)
                .read_to_end(&mut head)
                .map_err(|e| crate::Error::io(display.clone(), e))?;
            if Compression::sniff(&head) == Compression::None {
                self.expect_suffix(&logical, &display, &head[..head.len().min(HEAD)])?;
                let stream = Stream {
                    compression: Compression::None,
                    regular,
                    reader: Box::new(BufReader::new(raw)),
                };
                return Ok((stream, Some(head)));
            }
            // Compressed: the bytes read go first into the decompression below.
            raw = Box::new(io::Cursor::new(head).chain(raw));
        }
        Ok((self.stream_of(&logical, &display, raw, regular)?, None))
    }

    /// The decompressed stream of a source opened as `raw`.
    fn stream_of(
        &self,
        logical: &LogicalName,
        display: &str,
        raw: Box<dyn Read + Send>,
        regular: bool,
    ) -> crate::Result<Stream> {
        let mut buffered = BufReader::with_capacity(1 << 16, raw);
        // The first bytes say the compression (and must match the name's suffix).
        let head = buffered
            .fill_buf()
            .map_err(|e| crate::Error::io(display, e))?;
        let head = head[..head.len().min(HEAD)].to_vec();
        if self.filter.is_none() {
            self.expect_suffix(logical, display, &head)?;
        }
        let compression = Compression::sniff(&head);
        let reader: Box<dyn Read + Send> = match compression {
            // A regular file's size is known; anything else is bounded.
            Compression::None if regular => Box::new(buffered),
            kind => Box::new(BufReader::new(inflate::inflate(
                buffered,
                kind,
                display,
                self.limits,
            ))),
        };
        Ok(Stream {
            compression,
            regular,
            reader,
        })
    }

    fn raw_reader(
        &self,
        logical: &LogicalName,
        display: &str,
    ) -> crate::Result<Box<dyn Read + Send>> {
        Ok(self.raw_reader_of(logical, display)?.0)
    }

    /// [`Opener::raw_reader`], and whether the source is a regular file (by the metadata
    /// of the file opened: one stat).
    fn raw_reader_of(
        &self,
        logical: &LogicalName,
        display: &str,
    ) -> crate::Result<(Box<dyn Read + Send>, bool)> {
        let io_err = |e: io::Error| crate::Error::io(display.to_string(), e);
        let reader: Box<dyn Read + Send> = match logical {
            LogicalName::Path(p) | LogicalName::Mmap(p) => {
                let file = File::open(p).map_err(io_err)?;
                let regular = match file.metadata() {
                    Ok(meta) => {
                        super::stamp::remember(p, &meta);
                        meta.is_file()
                    }
                    Err(_) => false,
                };
                return Ok((Box::new(file), regular));
            }
            LogicalName::Dash | LogicalName::Stdin => Box::new(io::stdin()),
            LogicalName::Fd(n) => Box::new(File::open(format!("/dev/fd/{n}")).map_err(io_err)?),
            LogicalName::Stdout | LogicalName::Stderr => {
                return Err(crate::Error::Invalid(format!("{display}: cannot be read")))
            }
            LogicalName::Pipe(cmd) => {
                self.check_exec(display)?;
                Box::new(ChildReader::start(process::shell(cmd), display)?)
            }
            LogicalName::Remote { user, host, path } => {
                self.check_remote(display)?;
                let remote = format!("cat -- {}", process::shell_quote(path));
                Box::new(ChildReader::start(
                    process::ssh(user.as_deref(), host, &remote),
                    display,
                )?)
            }
        };
        Ok((reader, false))
    }

    /// Creates an output. Paths are written atomically; `.gz` / `.Z` names are compressed.
    pub fn create(&self, name: &str) -> crate::Result<Output> {
        self.create_logical(LogicalName::parse(name)?)
    }

    /// Creates an output at a path, whatever its bytes (a name that is not UTF-8 is
    /// written as it is, never read as a logical name): [`Opener::create`] for a path.
    pub fn create_path(&self, path: &Path) -> crate::Result<Output> {
        self.create_logical(LogicalName::Path(path.to_path_buf()))
    }

    fn create_logical(&self, logical: LogicalName) -> crate::Result<Output> {
        let display = logical.to_string();
        match &logical {
            LogicalName::Pipe(_) => self.check_exec(&display)?,
            LogicalName::Remote { .. } => self.check_remote(&display)?,
            _ => {}
        }
        if self.filter.is_some() {
            self.check_exec(&display)?;
        }
        Output::open(&logical, self.filter.clone(), self.force)
    }
}

/// How many first bytes of a stream [`Opener::stream`] looks at (compression, suffix).
const HEAD: usize = 16;

/// Served bytes as a cursor's buffer (shared, not copied).
struct SharedBytes(std::sync::Arc<Vec<u8>>);

impl AsRef<[u8]> for SharedBytes {
    fn as_ref(&self) -> &[u8] {
        &self.0
    }
}

/// A decompressed stream and what its source was (see [`Opener::stream`]).
pub(crate) struct Stream {
    /// The compression of the source, by its first bytes.
    pub(crate) compression: Compression,
    /// A regular file (not a stream, a device or a filter's output): reading it again by
    /// name gives the same bytes.
    pub(crate) regular: bool,
    pub(crate) reader: Box<dyn Read + Send>,
}

/// Reads up to `buf.len()` bytes from the start of `file` without moving its position.
fn read_head(file: &File, buf: &mut [u8]) -> io::Result<usize> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileExt;
        let mut got = 0;
        while got < buf.len() {
            match file.read_at(&mut buf[got..], got as u64)? {
                0 => break,
                n => got += n,
            }
        }
        Ok(got)
    }
    #[cfg(not(unix))]
    {
        use std::io::{Seek, SeekFrom};
        let mut f: &File = file;
        let got = Read::read(&mut f, buf)?;
        Seek::seek(&mut f, SeekFrom::Start(0))?;
        Ok(got)
    }
}

/// Opens `path` for reading only if it is a regular file; a FIFO does not block the open
/// (non-blocking open, then refused), nor does a device.
pub(crate) fn open_regular(path: &Path) -> io::Result<File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY);
    }
    let file = options.open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            "not a regular file (devices, FIFOs and sockets named inside files are not opened)",
        ));
    }
    Ok(file)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn reads_plain_gz_and_z_by_content() {
        let dir = tempfile::tempdir().unwrap();
        let data = b"FOR4\0\0\0\x04TEST".repeat(50);
        for (file, kind) in [
            ("a.iff", Compression::None),
            ("a.iff.gz", Compression::Gzip),
            ("a.iff.Z", Compression::Lzw),
        ] {
            let p = dir.path().join(file);
            let name = p.to_str().unwrap();
            super::super::write(name, &data).unwrap();
            let on_disk = std::fs::read(&p).unwrap();
            assert_eq!(Compression::sniff(&on_disk), kind, "{file}");
            assert_eq!(&*Opener::new().read(name).unwrap(), &data[..], "{file}");
            let mut streamed = Vec::new();
            Opener::new()
                .reader(name)
                .unwrap()
                .read_to_end(&mut streamed)
                .unwrap();
            assert_eq!(streamed, data, "{file}");
            let mapped = Opener::new().read(&format!("mmap:{name}")).unwrap();
            assert_eq!(Compression::sniff(&mapped), Compression::None);
        }
    }

    #[test]
    fn suffix_without_matching_content_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("x.ma.gz");
        std::fs::write(&p, b"//Maya ASCII").unwrap();
        let e = Opener::new().read(p.to_str().unwrap()).unwrap_err();
        assert!(e.to_string().contains("x.ma.gz"), "{e}");
    }

    #[test]
    fn commands_are_refused_unless_enabled() {
        let e = Opener::new().read("pipe:echo hi").unwrap_err();
        assert!(matches!(e, crate::Error::NotPermitted(_)), "{e}");
        let e = Opener::new().read("farmhost:/x.iff").unwrap_err();
        assert!(matches!(e, crate::Error::NotPermitted(_)), "{e}");
        let e = Opener::new().filter("cat").read("whatever").unwrap_err();
        assert!(matches!(
            e,
            crate::Error::Io { .. } | crate::Error::NotPermitted(_)
        ));
        let out = Opener::new()
            .allow_exec(true)
            .read("pipe:printf hi")
            .unwrap();
        assert_eq!(&*out, b"hi");
        let failed = Opener::new().allow_exec(true).read("pipe:exit 3");
        assert!(failed.is_err());
    }

    #[test]
    fn filter_and_pipe_output() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.txt");
        std::fs::write(&p, b"abc").unwrap();
        let got = Opener::new()
            .allow_exec(true)
            .filter("tr a-z A-Z")
            .read(p.to_str().unwrap())
            .unwrap();
        assert_eq!(&*got, b"ABC");
        let target = dir.path().join("piped.txt");
        let mut out = Opener::new()
            .allow_exec(true)
            .create(&format!("pipe:cat > '{}'", target.display()))
            .unwrap();
        out.write_all(b"xyz").unwrap();
        out.commit().unwrap();
        assert_eq!(std::fs::read(&target).unwrap(), b"xyz");
    }

    #[test]
    fn search_path_resolves_relative_names() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("inc.iff"), b"data").unwrap();
        let opener = Opener::new().search_path(SearchPath::parse(dir.path().to_str().unwrap()));
        assert_eq!(&*opener.read("inc.iff").unwrap(), b"data");
        assert!(Opener::new().read("inc-does-not-exist.iff").is_err());
    }
}
