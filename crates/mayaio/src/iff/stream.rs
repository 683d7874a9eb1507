//! Reading structured files from a stream, one block at a time, in constant memory: for
//! pipes (including fifo files with `EOVC`/`GEND` markers) and for huge files read
//! through [`std::io::Read`] (+ [`std::io::Seek`] to skip data without reading it).
//!
//! The stream reader is strict: the first problem is an error, located by byte offset.

use std::collections::VecDeque;
use std::io::{self, Read, Seek, SeekFrom};

use super::header::{detect_width, round_up, RawHeader, SizeField, Width};
use super::tag::{GroupKind, Tag};
use crate::error::describe_bytes;

/// A byte source that can skip forward.
pub trait Source: Read {
    fn skip(&mut self, n: u64) -> io::Result<()>;
}

/// A source without seeking: skipping reads and discards.
pub struct Sequential<R>(pub R);

impl<R: Read> Read for Sequential<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.0.read(buf)
    }
}

impl<R: Read> Source for Sequential<R> {
    fn skip(&mut self, n: u64) -> io::Result<()> {
        let copied = io::copy(&mut (&mut self.0).take(n), &mut io::sink())?;
        if copied < n {
            return Err(io::ErrorKind::UnexpectedEof.into());
        }
        Ok(())
    }
}

/// A seekable source: skipping seeks.
pub struct Seekable<R>(pub R);

impl<R: Read> Read for Seekable<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.0.read(buf)
    }
}

impl<R: Read + Seek> Source for Seekable<R> {
    fn skip(&mut self, n: u64) -> io::Result<()> {
        let n = i64::try_from(n).map_err(|_| io::Error::from(io::ErrorKind::InvalidInput))?;
        self.0.seek(SeekFrom::Current(n))?;
        Ok(())
    }
}

/// One step of a streamed file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    GroupStart {
        tag: Tag,
        kind: GroupKind,
        type_tag: Tag,
        offset: u64,
        size: SizeField,
        depth: u32,
    },
    /// A chunk header; its data follows ([`StreamReader::read_data`] or skip it by asking
    /// for the next event).
    Chunk {
        tag: Tag,
        offset: u64,
        data_offset: u64,
        size: SizeField,
        depth: u32,
    },
    GroupEnd {
        tag: Tag,
        type_tag: Tag,
        depth: u32,
    },
}

struct Frame {
    tag: Tag,
    type_tag: Tag,
    align: u8,
    /// Absolute end for known sizes.
    end: Option<u64>,
    header_offset: u64,
}

struct Pending {
    tag: Tag,
    header_offset: u64,
    /// Known remaining data bytes, or `None` for fifo data up to `EOVC`.
    remaining: Option<u64>,
    align: u8,
}

/// A pull parser over a [`Source`].
pub struct StreamReader<S: Source> {
    src: S,
    width: Option<Width>,
    pos: u64,
    ahead: VecDeque<u8>,
    stack: Vec<Frame>,
    pending: Option<Pending>,
    max_depth: u32,
}

impl<R: Read> StreamReader<Sequential<R>> {
    /// Reads a stream that cannot seek.
    pub fn new(reader: R) -> Self {
        Self::from_source(Sequential(reader))
    }
}

impl<R: Read + Seek> StreamReader<Seekable<R>> {
    /// Reads a seekable input; skipped data is seeked over.
    pub fn seekable(reader: R) -> Self {
        Self::from_source(Seekable(reader))
    }
}

fn err(offset: u64, expected: impl Into<String>, found: impl Into<String>) -> crate::Error {
    crate::Error::format(offset, expected, found)
}

impl<S: Source> StreamReader<S> {
    pub fn from_source(src: S) -> Self {
        StreamReader {
            src,
            width: None,
            pos: 0,
            ahead: VecDeque::new(),
            stack: Vec::new(),
            pending: None,
            max_depth: 256,
        }
    }

    /// Forces the header width instead of detecting it.
    pub fn with_width(mut self, width: Width) -> Self {
        self.width = Some(width);
        self
    }

    /// The width (known after the first event).
    pub fn width(&self) -> Option<Width> {
        self.width
    }

    /// Bytes consumed so far.
    pub fn position(&self) -> u64 {
        self.pos
    }

    fn io_err(&self, e: io::Error) -> crate::Error {
        crate::Error::io("IFF stream", e)
    }

    /// Fills the look-ahead to at least `n` bytes if the stream has them.
    fn fill(&mut self, n: usize) -> crate::Result<()> {
        let mut buf = [0u8; 8192];
        while self.ahead.len() < n {
            let want = (n - self.ahead.len()).max(4096).min(buf.len());
            match self.src.read(&mut buf[..want]) {
                Ok(0) => break,
                Ok(k) => self.ahead.extend(&buf[..k]),
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(self.io_err(e)),
            }
        }
        Ok(())
    }

    fn take(&mut self, n: usize) -> crate::Result<Option<Vec<u8>>> {
        self.fill(n)?;
        if self.ahead.len() < n {
            return Ok(None);
        }
        let v: Vec<u8> = self.ahead.drain(..n).collect();
        self.pos += n as u64;
        Ok(Some(v))
    }

    fn skip(&mut self, n: u64) -> crate::Result<()> {
        let from_ahead = (self.ahead.len() as u64).min(n);
        self.ahead.drain(..from_ahead as usize);
        let rest = n - from_ahead;
        if rest > 0 {
            self.src.skip(rest).map_err(|e| {
                if e.kind() == io::ErrorKind::UnexpectedEof {
                    err(self.pos, format!("{n} more bytes"), "end of input")
                } else {
                    self.io_err(e)
                }
            })?;
        }
        self.pos += n;
        Ok(())
    }

    fn width_now(&mut self) -> crate::Result<Width> {
        if let Some(w) = self.width {
            return Ok(w);
        }
        self.fill(24)?;
        let head: Vec<u8> = self.ahead.iter().copied().collect();
        // Without the file size, judge a 64-bit size by the type tag that follows it.
        let w = detect_width(&head);
        self.width = Some(w);
        Ok(w)
    }

    fn parent_align(&self) -> u8 {
        self.stack.last().map_or(2, |f| f.align)
    }

    /// The next event, or `None` at a clean end of input.
    pub fn next_event(&mut self) -> crate::Result<Option<Event>> {
        let width = self.width_now()?;
        let h = width.header_len();
        if self.pending.is_some() {
            self.finish_chunk(None)?;
        }
        if let Some(f) = self.stack.last() {
            if f.end == Some(self.pos) {
                return Ok(self.close_group(width));
            }
        }
        let at = self.pos;
        self.fill(h)?;
        if self.ahead.is_empty() && self.stack.is_empty() {
            return Ok(None);
        }
        let Some(raw) = self.take(h)? else {
            let found = format!("{} bytes", self.ahead.len());
            return Err(err(at, format!("a {h}-byte block header"), found));
        };
        let Some(raw) = RawHeader::read(&raw, 0, width) else {
            return Err(err(at, "a block header", "end of input"));
        };
        if !raw.tag.is_valid() {
            return Err(err(at, "a block tag", describe_bytes(&raw.tag.0)));
        }
        let room = match self.stack.last().and_then(|f| f.end) {
            Some(end) => end.saturating_sub(self.pos),
            None => u64::MAX / 2,
        };
        let size = SizeField::classify(raw.raw_size, room, width);
        if raw.tag == Tag::GEND {
            if self.stack.is_empty() {
                return Err(err(at, "a block", "GEND outside any group"));
            }
            // Optional compatibility word after `GEND 0`.
            let word = width.size_len();
            self.fill(word)?;
            if self.ahead.len() >= word {
                let value = self
                    .ahead
                    .iter()
                    .take(word)
                    .fold(0u64, |a, &b| (a << 8) | u64::from(b));
                if SizeField::is_unknown_marker(value) {
                    self.skip(word as u64)?;
                }
            }
            let closed = self.close_group(width);
            return Ok(closed);
        }
        let depth = self.stack.len() as u32;
        if let Some(kind) = raw.tag.group_kind() {
            if depth >= self.max_depth {
                return Err(err(
                    at,
                    format!("groups nested at most {} deep", self.max_depth),
                    "deeper nesting",
                ));
            }
            let Some(t) = self.take(4)? else {
                return Err(err(at + h as u64, "a group type", "end of input"));
            };
            let type_tag = Tag([t[0], t[1], t[2], t[3]]);
            let align = raw.tag.group_alignment().unwrap_or(2);
            if let Some(parent) = self.stack.last() {
                if align < parent.align {
                    return Err(err(
                        at,
                        format!("a group aligned at least {} bytes", parent.align),
                        format!("{}", raw.tag),
                    ));
                }
            }
            let end = match size {
                SizeField::Known(n) if n < 4 => {
                    return Err(err(at, "a group size of at least 4", n.to_string()))
                }
                SizeField::Known(n) if n > room => {
                    return Err(err(
                        at,
                        format!("a size that fits the parent ({room} bytes)"),
                        n.to_string(),
                    ))
                }
                SizeField::Known(n) => Some(at + h as u64 + n),
                _ => None,
            };
            self.stack.push(Frame {
                tag: raw.tag,
                type_tag,
                align,
                end,
                header_offset: at,
            });
            return Ok(Some(Event::GroupStart {
                tag: raw.tag,
                kind,
                type_tag,
                offset: at,
                size,
                depth,
            }));
        }
        let remaining = match size {
            SizeField::Known(n) if n > room => {
                return Err(err(
                    at,
                    format!("chunk data that fits the parent ({room} bytes)"),
                    n.to_string(),
                ))
            }
            SizeField::Known(n) => Some(n),
            SizeField::Fifo | SizeField::Unknown => None,
            SizeField::File => {
                return Err(err(
                    at,
                    "a chunk size",
                    "szFile (never back-patched) in a stream",
                ))
            }
        };
        self.pending = Some(Pending {
            tag: raw.tag,
            header_offset: at,
            remaining,
            align: self.parent_align(),
        });
        Ok(Some(Event::Chunk {
            tag: raw.tag,
            offset: at,
            data_offset: self.pos,
            size,
            depth,
        }))
    }

    fn close_group(&mut self, width: Width) -> Option<Event> {
        let f = self.stack.pop()?;
        // 32-bit groups pad to the parent's alignment; 64-bit groups are never padded.
        if width == Width::Bits32 {
            let used = self.pos - f.header_offset;
            let align = self
                .parent_align()
                .max(if self.stack.is_empty() { f.align } else { 2 });
            if let Some(p) = round_up(used, align) {
                let pad = p - used;
                let limit = self.stack.last().and_then(|g| g.end).unwrap_or(u64::MAX);
                if pad > 0 && self.pos + pad <= limit {
                    let _ = self.skip(pad);
                }
            }
        }
        Some(Event::GroupEnd {
            tag: f.tag,
            type_tag: f.type_tag,
            depth: self.stack.len() as u32,
        })
    }

    /// Reads the data of the chunk just announced. Memory grows only with bytes actually
    /// read, whatever the header claims.
    pub fn read_data(&mut self) -> crate::Result<Vec<u8>> {
        let mut out = Vec::new();
        self.finish_chunk(Some(&mut out))?;
        Ok(out)
    }

    /// Reads (into `out`) or skips (`None`) the rest of the pending chunk and its padding.
    fn finish_chunk(&mut self, mut out: Option<&mut Vec<u8>>) -> crate::Result<()> {
        let Some(p) = self.pending.take() else {
            return Err(crate::Error::Invalid(
                "no chunk data to read: ask for the next event".into(),
            ));
        };
        let width = self.width.unwrap_or(Width::Bits32);
        let h = width.header_len() as u64;
        match p.remaining {
            Some(n) => match out.as_deref_mut() {
                Some(buf) => {
                    let mut left = n;
                    while left > 0 {
                        let step = left.min(1 << 16) as usize;
                        let Some(bytes) = self.take(step)? else {
                            return Err(err(
                                self.pos,
                                format!("{left} more bytes of chunk {}", p.tag),
                                "end of input",
                            ));
                        };
                        buf.extend_from_slice(&bytes);
                        left -= step as u64;
                    }
                }
                None => self.skip(n)?,
            },
            None => self.scan_to_eovc(&p, out, width)?,
        }
        let used = self.pos - p.header_offset;
        let padded = round_up(used, p.align).unwrap_or(used);
        let pad = padded - used;
        let limit = self.stack.last().and_then(|f| f.end).unwrap_or(u64::MAX);
        if pad > 0 && self.pos + pad <= limit {
            self.fill(pad as usize)?;
            if self.ahead.len() as u64 >= pad {
                self.skip(pad)?;
            } else if !self.stack.is_empty() {
                return Err(err(self.pos, format!("{pad} pad bytes"), "end of input"));
            }
        }
        let _ = h;
        Ok(())
    }

    fn scan_to_eovc(
        &mut self,
        p: &Pending,
        mut out: Option<&mut Vec<u8>>,
        width: Width,
    ) -> crate::Result<()> {
        let h = width.header_len();
        loop {
            self.fill(h + 4096)?;
            if self.ahead.len() < h {
                return Err(err(
                    self.pos,
                    format!("an EOVC marker ending fifo chunk {}", p.tag),
                    "end of input",
                ));
            }
            let (a, b) = self.ahead.as_slices();
            let window: Vec<u8> = a.iter().chain(b.iter()).copied().collect();
            let mut search_from = 0;
            let mut found = None;
            while let Some(i) = memchr::memmem::find(&window[search_from..], b"EOVC") {
                let at = search_from + i;
                if at + h > window.len() {
                    break;
                }
                if RawHeader::read(&window, at, width)
                    .is_some_and(|r| SizeField::is_unknown_marker(r.raw_size))
                {
                    found = Some(at);
                    break;
                }
                search_from = at + 1;
            }
            if let Some(at) = found {
                if let Some(buf) = out.as_deref_mut() {
                    buf.extend_from_slice(&window[..at]);
                }
                self.skip((at + h) as u64)?;
                return Ok(());
            }
            // Keep the last h-1 bytes: a marker may straddle the refill.
            let keep = h - 1;
            let consumed = window.len().saturating_sub(keep);
            if let Some(buf) = out.as_deref_mut() {
                buf.extend_from_slice(&window[..consumed]);
            }
            self.skip(consumed as u64)?;
            let before = self.ahead.len();
            self.fill(before + 4096)?;
            if self.ahead.len() == before {
                return Err(err(
                    self.pos,
                    format!("an EOVC marker ending fifo chunk {}", p.tag),
                    "end of input",
                ));
            }
        }
    }
}

impl<S: Source> Iterator for StreamReader<S> {
    type Item = crate::Result<Event>;

    fn next(&mut self) -> Option<Self::Item> {
        self.next_event().transpose()
    }
}
