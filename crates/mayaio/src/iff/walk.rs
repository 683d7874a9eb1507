//! The generic structured-file parser (flib's `FLparse`): one pass over the blocks of a
//! byte slice, calling a [`Visitor`] at the start of each group, for each chunk and at the
//! end of each group. Every other reader in [`crate::iff`] is built on it.
//!
//! The walker never allocates in proportion to declared sizes and never recurses: it keeps
//! an explicit stack, bounded by [`WalkOptions::max_depth`]. When it meets a problem it
//! tells the visitor, which either stops the walk (the default: the first problem is an
//! error) or lets it recover (the checker), by clamping a block to its parent or by giving
//! up on the rest of the current group.

use crate::diagnostic::Code;
use std::ops::Range;

use super::header::{detect_width, round_up, RawHeader, SizeField, Width};
use super::tag::{GroupKind, Tag};
use crate::error::{describe_bytes, Diagnostic, Location, Severity};

/// What the walker does next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    Continue,
    /// From [`Visitor::group_start`]: walk over the group without reporting its contents.
    SkipChildren,
    Stop,
}

/// Options of a walk.
#[derive(Debug, Clone, Copy)]
pub struct WalkOptions {
    /// Header width; `None` detects it from the first block.
    pub width: Option<Width>,
    /// Deepest group nesting accepted.
    pub max_depth: u32,
}

impl Default for WalkOptions {
    fn default() -> Self {
        WalkOptions {
            width: None,
            max_depth: 256,
        }
    }
}

/// A block header as the walker saw it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Header {
    pub tag: Tag,
    /// Offset of the header.
    pub offset: u64,
    pub reserved: [u8; 4],
    pub size: SizeField,
    /// The size field's raw value (special values have several spellings).
    pub raw_size: u64,
}

/// The start of a group.
#[derive(Debug, Clone, Copy)]
pub struct GroupStart {
    pub header: Header,
    pub kind: GroupKind,
    pub align: u8,
    pub type_tag: Tag,
    /// 0 for top-level blocks.
    pub depth: u32,
    /// Offset of the first child.
    pub content_offset: u64,
    /// One past the group's last byte as declared (clamped to its parent); `None` for
    /// groups of unknown size, whose end is their `GEND`.
    pub declared_end: Option<u64>,
}

/// The end of a group.
#[derive(Debug, Clone)]
pub struct GroupEnd {
    pub start: GroupStart,
    /// Where the children ended (the `GEND` marker's offset, if any).
    pub content_end: u64,
    /// The `GEND` marker, with its optional compatibility word.
    pub marker: Option<Range<u64>>,
    /// Offset of the next block.
    pub next: u64,
}

/// A data chunk.
#[derive(Debug, Clone)]
pub struct Chunk<'a> {
    pub header: Header,
    pub data: &'a [u8],
    pub data_offset: u64,
    pub depth: u32,
    /// The alignment inherited from the enclosing group.
    pub align: u8,
    /// The `EOVC` marker of a fifo chunk.
    pub marker: Option<Range<u64>>,
    /// Padding after the data (or after the marker).
    pub pad: Range<u64>,
    /// Offset of the next block.
    pub next: u64,
}

/// Callbacks of a walk. Every method has a default, so visitors implement what they need.
pub trait Visitor<'a> {
    fn group_start(&mut self, _group: &GroupStart) -> Flow {
        Flow::Continue
    }
    fn group_end(&mut self, _group: &GroupEnd) -> Flow {
        Flow::Continue
    }
    fn chunk(&mut self, _chunk: &Chunk<'a>) -> Flow {
        Flow::Continue
    }
    /// A problem; the default stops the walk.
    fn problem(&mut self, _problem: Diagnostic) -> Flow {
        Flow::Stop
    }
}

/// How a walk ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Walked {
    pub width: Width,
    /// Offset where the walk ended.
    pub end: u64,
    /// True when a visitor stopped it.
    pub stopped: bool,
    /// True for a file Maya wrote itself (see [`is_maya_file`]).
    pub maya: bool,
}

/// True when the first block is a group of a type Maya's own files use at the top (`Maya`
/// scenes, nCache: [`Tag::is_maya_file_type`]). In those files any four bytes are a valid
/// group type (a node type id) and, inside groups, a valid chunk tag (a plug-in data type
/// id).
pub fn is_maya_file(data: &[u8], width: Width) -> bool {
    let h = width.header_len();
    RawHeader::read(data, 0, width).is_some_and(|r| r.tag.group_kind().is_some())
        && data
            .get(h..h + 4)
            .and_then(Tag::from_slice)
            .is_some_and(|t| t.is_maya_file_type())
}

struct Frame {
    start: GroupStart,
    /// Children may not go past this.
    limit: u64,
    /// Offset after the group, known up front for sized groups.
    next: Option<u64>,
    parent_align: u8,
    seen_form: bool,
    silent: bool,
    gend: Option<Range<u64>>,
}

/// Walks `data`, calling `visitor`.
pub fn walk<'a, V: Visitor<'a>>(data: &'a [u8], options: &WalkOptions, visitor: &mut V) -> Walked {
    let width = options.width.unwrap_or_else(|| detect_width(data));
    Walker {
        data,
        width,
        h: width.header_len() as u64,
        options,
        maya: is_maya_file(data, width),
    }
    .run(visitor)
}

struct Walker<'a, 'o> {
    data: &'a [u8],
    width: Width,
    h: u64,
    options: &'o WalkOptions,
    /// A file Maya wrote: type ids as group types and data type ids as chunk tags.
    maya: bool,
}

macro_rules! report {
    ($v:expr, $sev:expr, $code:expr, $off:expr, $($msg:tt)*) => {
        if $v.problem(Diagnostic::new($sev, $code, Location::at($off), format!($($msg)*))) == Flow::Stop {
            return true;
        }
    };
}

impl<'a> Walker<'a, '_> {
    fn run<V: Visitor<'a>>(&self, v: &mut V) -> Walked {
        let mut stack: Vec<Frame> = Vec::new();
        let mut pos: u64 = 0;
        let total = self.data.len() as u64;
        if total == 0 {
            let stopped = v.problem(Diagnostic::error(
                Code::EmptyFile,
                0,
                "expected an IFF block header, found end of input",
            )) == Flow::Stop;
            return self.done(0, stopped);
        }
        loop {
            let limit = stack.last().map_or(total, |f| f.limit);
            if pos >= limit {
                let Some(frame) = stack.pop() else { break };
                if self.close(frame, pos, &mut stack, &mut pos, v) {
                    return self.done(pos, true);
                }
                continue;
            }
            if self.step(&mut stack, &mut pos, limit, v) {
                return self.done(pos, true);
            }
        }
        self.done(pos, false)
    }

    fn done(&self, end: u64, stopped: bool) -> Walked {
        Walked {
            width: self.width,
            end,
            stopped,
            maya: self.maya,
        }
    }

    fn silent(stack: &[Frame]) -> bool {
        stack.last().is_some_and(|f| f.silent)
    }

    /// Closes a group whose children ended at `at`. Returns true to stop.
    fn close<V: Visitor<'a>>(
        &self,
        frame: Frame,
        at: u64,
        stack: &mut [Frame],
        pos: &mut u64,
        v: &mut V,
    ) -> bool {
        let offset = frame.start.header.offset;
        let parent_limit = stack.last().map_or(self.data.len() as u64, |f| f.limit);
        let next = match (frame.next, &frame.gend) {
            (Some(n), _) => n,
            (None, Some(marker)) => self.after_group(offset, marker.end - offset - self.h, frame.parent_align),
            (None, None) => {
                report!(
                    v,
                    Severity::Error,
                    Code::NoGend,
                    offset,
                    "group {} {} of unknown size has no GEND marker before the end of its parent at byte {}",
                    frame.start.header.tag,
                    frame.start.type_tag,
                    at
                );
                at
            }
        }
        .min(parent_limit);
        *pos = next;
        if frame.silent && Self::silent(stack) {
            return false;
        }
        let content_end = frame.gend.as_ref().map_or(at, |m| m.start);
        let end = GroupEnd {
            start: frame.start,
            content_end,
            marker: frame.gend,
            next,
        };
        v.group_end(&end) == Flow::Stop
    }

    /// Offset after a group of `size` bytes whose header is at `offset`.
    fn after_group(&self, offset: u64, size: u64, parent_align: u8) -> u64 {
        let body = match self.width {
            // 64-bit groups advance by exactly 16 + size (their sizes are 4 mod 8).
            Width::Bits64 => size,
            Width::Bits32 => round_up(size, parent_align).unwrap_or(u64::MAX),
        };
        offset.saturating_add(self.h).saturating_add(body)
    }

    /// Handles one block at `pos`. Returns true to stop.
    fn step<V: Visitor<'a>>(
        &self,
        stack: &mut Vec<Frame>,
        pos: &mut u64,
        limit: u64,
        v: &mut V,
    ) -> bool {
        let at = *pos;
        let remaining = limit - at;
        let depth = stack.len() as u32;
        if remaining < self.h {
            let rest = &self.data[at as usize..limit as usize];
            if stack.is_empty() {
                let sev = if rest.iter().all(|&b| b == 0) {
                    Severity::Warning
                } else {
                    Severity::Error
                };
                report!(
                    v,
                    sev,
                    Code::TrailingBytes,
                    at,
                    "{} bytes after the last block ({})",
                    remaining,
                    describe_bytes(rest)
                );
            } else {
                report!(
                    v, Severity::Error, Code::TruncatedHeader, at,
                    "expected a {}-byte block header, found {} bytes before the end of the enclosing group",
                    self.h, remaining
                );
            }
            *pos = limit;
            return false;
        }
        let Some(raw) = RawHeader::read(self.data, at as usize, self.width) else {
            *pos = limit;
            return false;
        };
        // Inside a Maya file's groups a chunk tag may be a plug-in data type's id.
        // (The tag is tested only where it matters: most blocks of a Maya file are chunks
        // inside groups.)
        if (!self.maya || stack.is_empty()) && !raw.tag.is_valid() {
            let code = if stack.is_empty() && at > 0 {
                Code::TrailingBytes
            } else {
                Code::BadTag
            };
            report!(
                v,
                Severity::Error,
                code,
                at,
                "expected a block tag (four printable ASCII characters), found {}",
                describe_bytes(&raw.tag.0)
            );
            *pos = limit;
            return false;
        }
        let room = remaining - self.h;
        let size = SizeField::classify(raw.raw_size, room, self.width);
        let header = Header {
            tag: raw.tag,
            offset: at,
            reserved: raw.reserved,
            size,
            raw_size: raw.raw_size,
        };
        if raw.tag == Tag::GEND {
            return self.gend(stack, pos, limit, raw.raw_size, v);
        }
        if let Some(kind) = raw.tag.group_kind() {
            return self.group(stack, pos, limit, header, kind, depth, v);
        }
        self.chunk(stack, pos, limit, header, depth, v)
    }

    fn gend<V: Visitor<'a>>(
        &self,
        stack: &mut [Frame],
        pos: &mut u64,
        limit: u64,
        raw_size: u64,
        v: &mut V,
    ) -> bool {
        let at = *pos;
        let Some(frame) = stack.last_mut() else {
            report!(
                v,
                Severity::Error,
                Code::StrayGend,
                at,
                "GEND outside any group"
            );
            *pos = at + self.h;
            return false;
        };
        if raw_size != 0 && !SizeField::is_unknown_marker(raw_size) {
            report!(
                v,
                Severity::Warning,
                Code::GendSize,
                at,
                "GEND with size {raw_size}; expected 0 or szUnknown"
            );
        }
        let mut end = at + self.h;
        // Old flib wrote `GEND 0` followed by a szUnknown word; take it with the marker.
        let word = self.width.size_len() as u64;
        if end + word <= limit {
            let w = &self.data[end as usize..(end + word) as usize];
            let value = w.iter().fold(0u64, |acc, &b| (acc << 8) | u64::from(b));
            if SizeField::is_unknown_marker(value) {
                end += word;
            }
        }
        if frame.next.is_some() && end < frame.limit {
            report!(
                v,
                Severity::Error,
                Code::DataAfterGend,
                end,
                "{} bytes after GEND inside group {} {}",
                frame.limit - end,
                frame.start.header.tag,
                frame.start.type_tag
            );
        }
        frame.gend = Some(at..end);
        // Closing happens in the main loop once `pos` reaches the limit.
        frame.limit = end;
        *pos = end;
        false
    }

    #[allow(clippy::too_many_arguments)]
    fn group<V: Visitor<'a>>(
        &self,
        stack: &mut Vec<Frame>,
        pos: &mut u64,
        limit: u64,
        header: Header,
        kind: GroupKind,
        depth: u32,
        v: &mut V,
    ) -> bool {
        let at = *pos;
        let tag = header.tag;
        let align = tag.group_alignment().unwrap_or(2);
        if depth >= self.options.max_depth {
            report!(
                v,
                Severity::Error,
                Code::TooDeep,
                at,
                "groups nested deeper than {} levels",
                self.options.max_depth
            );
            *pos = limit;
            return false;
        }
        if limit - at < self.h + 4 {
            report!(
                v,
                Severity::Error,
                Code::TruncatedHeader,
                at,
                "expected a group type after the {tag} header, found end of the enclosing block"
            );
            *pos = limit;
            return false;
        }
        let type_off = (at + self.h) as usize;
        let type_tag = Tag([
            self.data[type_off],
            self.data[type_off + 1],
            self.data[type_off + 2],
            self.data[type_off + 3],
        ]);
        // In a Maya file a node's group type is its type id: any four bytes.
        if !type_tag.is_valid() && !self.maya {
            report!(
                v,
                Severity::Error,
                Code::BadGroupType,
                at + self.h,
                "expected a group type for {tag}, found {}",
                describe_bytes(&type_tag.0)
            );
        }
        let parent_align = stack.last().map_or(2, |f| f.start.align);
        if let Some(parent) = stack.last_mut() {
            if align < parent.start.align {
                report!(
                    v, Severity::Error, Code::Alignment, at,
                    "{tag} ({align}-byte aligned) inside {} ({}-byte aligned): a group may not align less than its parent",
                    parent.start.header.tag, parent.start.align
                );
            }
            match (kind, parent.start.kind) {
                (GroupKind::Prop, GroupKind::List) if parent.seen_form => {
                    report!(
                        v,
                        Severity::Error,
                        Code::PropAfterForm,
                        at,
                        "PROP {type_tag} after a FORM in LIST {}: properties must come first",
                        parent.start.type_tag
                    );
                }
                (GroupKind::Prop, GroupKind::List) => {}
                (GroupKind::Prop, _) => {
                    report!(
                        v,
                        Severity::Error,
                        Code::MisplacedProp,
                        at,
                        "PROP {type_tag} inside {} {}: PROP belongs directly in a LIST",
                        parent.start.header.tag,
                        parent.start.type_tag
                    );
                }
                (_, GroupKind::Prop) => {
                    report!(
                        v,
                        Severity::Error,
                        Code::GroupInProp,
                        at,
                        "{tag} {type_tag} inside PROP {}: a PROP holds only data chunks",
                        parent.start.type_tag
                    );
                }
                _ => {}
            }
            if kind != GroupKind::Prop {
                parent.seen_form = true;
            }
        } else if kind == GroupKind::Prop {
            report!(
                v,
                Severity::Error,
                Code::MisplacedProp,
                at,
                "PROP {type_tag} at the top level: PROP belongs directly in a LIST"
            );
        }
        let (group_limit, next, declared_end) = match header.size {
            SizeField::Known(n) if n < 4 => {
                report!(
                    v,
                    Severity::Error,
                    Code::GroupTooSmall,
                    at,
                    "{tag} size {n} cannot hold its 4-byte type"
                );
                *pos = (at + self.h + n).min(limit);
                return false;
            }
            SizeField::Known(n) => {
                let room = limit - at - self.h;
                let mut end = at.saturating_add(self.h).saturating_add(n);
                if n > room {
                    let (code, whose) = Self::overrun_names(stack, at, "its parent");
                    report!(
                        v,
                        Severity::Error,
                        code,
                        at,
                        "{tag} {type_tag} declares {n} bytes but only {room} remain in {whose}"
                    );
                    end = limit;
                }
                let next = self.after_group(at, n, parent_align).min(limit);
                (end, Some(next), Some(end))
            }
            _ => (limit, None, None),
        };
        let start = GroupStart {
            header,
            kind,
            align,
            type_tag,
            depth,
            content_offset: at + self.h + 4,
            declared_end,
        };
        let parent_silent = Self::silent(stack);
        let mut silent = parent_silent;
        if !parent_silent {
            match v.group_start(&start) {
                Flow::Stop => return true,
                Flow::SkipChildren => silent = true,
                Flow::Continue => {}
            }
        }
        // Skipped groups of known size need not be walked at all.
        if silent && !parent_silent {
            if let Some(n) = next {
                let end = GroupEnd {
                    start,
                    content_end: group_limit,
                    marker: None,
                    next: n,
                };
                *pos = n;
                return v.group_end(&end) == Flow::Stop;
            }
        }
        stack.push(Frame {
            start,
            limit: group_limit,
            next,
            parent_align,
            seen_form: false,
            silent,
            gend: None,
        });
        *pos = at + self.h + 4;
        false
    }

    #[allow(clippy::too_many_arguments)]
    fn chunk<V: Visitor<'a>>(
        &self,
        stack: &[Frame],
        pos: &mut u64,
        limit: u64,
        header: Header,
        depth: u32,
        v: &mut V,
    ) -> bool {
        let at = *pos;
        let tag = header.tag;
        let align = stack.last().map_or(2, |f| f.start.align);
        if let Some(parent) = stack.last() {
            if matches!(parent.start.kind, GroupKind::Cat | GroupKind::List)
                && tag != Tag::PATH
                && tag != Tag::INCL
            {
                report!(
                    v,
                    Severity::Warning,
                    Code::ChunkInCollection,
                    at,
                    "data chunk {tag} directly inside {} {}: collections hold groups",
                    parent.start.header.tag,
                    parent.start.type_tag
                );
            }
        }
        let data_start = at + self.h;
        let (data_end, marker, body_end) = match header.size {
            SizeField::Known(n) => {
                let room = limit - data_start;
                if n > room {
                    let (code, whose) = Self::overrun_names(stack, at, "its parent");
                    let code = if code == Code::SizePastParent {
                        Code::TruncatedData
                    } else {
                        code
                    };
                    report!(
                        v,
                        Severity::Error,
                        code,
                        at,
                        "chunk {tag} declares {n} bytes of data but only {room} remain in {whose}"
                    );
                    (limit, None, limit)
                } else {
                    (data_start + n, None, data_start + n)
                }
            }
            SizeField::Fifo | SizeField::Unknown => match self.find_eovc(data_start, limit) {
                Some(m) => (m, Some(m..m + self.h), m + self.h),
                None => {
                    report!(v, Severity::Error, Code::NoEovc, at, "fifo chunk {tag} of unknown size has no EOVC end marker before byte {limit}");
                    *pos = limit;
                    return false;
                }
            },
            SizeField::File => {
                report!(
                    v, Severity::Error, Code::UnpatchedSize, at,
                    "chunk {tag} has size szFile (never back-patched) and no end marker: its end cannot be found"
                );
                *pos = limit;
                return false;
            }
        };
        let padded = round_up(body_end - at, align).map_or(u64::MAX, |n| at.saturating_add(n));
        let next = padded.min(limit);
        if padded > limit
            && body_end <= limit
            && !(stack.is_empty() && limit == self.data.len() as u64)
        {
            report!(
                v, Severity::Warning, Code::MissingPadding, body_end,
                "chunk {tag} needs {} pad bytes for {align}-byte alignment but its group ends first",
                padded - limit
            );
        }
        *pos = next;
        if Self::silent(stack) {
            return false;
        }
        let c = Chunk {
            header,
            data: &self.data[data_start as usize..data_end as usize],
            data_offset: data_start,
            depth,
            align,
            marker,
            pad: body_end.min(next)..next,
            next,
        };
        v.chunk(&c) == Flow::Stop
    }

    /// A top-level block after the first that does not fit the file is most likely
    /// trailing garbage, not a real block: name it so.
    fn overrun_names(stack: &[Frame], at: u64, parent: &'static str) -> (Code, &'static str) {
        if stack.is_empty() && at > 0 {
            (
                Code::TrailingBytes,
                "the file (trailing bytes after the last complete block?)",
            )
        } else if stack.is_empty() {
            (Code::SizePastParent, "the file")
        } else {
            (Code::SizePastParent, parent)
        }
    }

    /// Finds `EOVC szUnknown` at or after `from`.
    fn find_eovc(&self, from: u64, limit: u64) -> Option<u64> {
        let hay = &self.data[from as usize..limit as usize];
        let h = self.h as usize;
        let mut start = 0;
        while let Some(i) = memchr::memmem::find(&hay[start..], b"EOVC") {
            let p = start + i;
            if let Some(raw) = RawHeader::read(hay, p, self.width) {
                if SizeField::is_unknown_marker(raw.raw_size) {
                    return Some(from + p as u64);
                }
            }
            if p + h > hay.len() {
                return None;
            }
            start = p + 1;
        }
        None
    }
}
