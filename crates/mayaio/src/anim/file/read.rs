//! Reading `.anim` files.
//!
//! Strict mode (the default) accepts exactly what the format description allows and what
//! Maya writes — comments, any whitespace, CRLF line ends, double-quoted names, braces on
//! their own lines — and refuses anything else with the line and column of the problem.
//! Lenient mode accepts what game-tool exporters and hand edits produce, the way Maya's
//! own importer does, and reports each deviation as a located warning:
//!
//! | deviation | lenient reading |
//! |---|---|
//! | no `animVersion`, or an unknown one | version 1.1 (1.0 for versions below 1.1) |
//! | a statement without its `;` | ends at the end of the line |
//! | unknown keyword | the statement is skipped |
//! | unknown unit, input, output or infinity word | the default (as Maya) |
//! | unknown tangent type | `spline` for `smooth`, `step` for `constant`, else `auto` |
//! | a key line with the other version's field count | read with that layout |
//! | a key line with fields missing or extra | missing ones default, extra ones are ignored |
//! | a key with a NaN or infinite number | the key is dropped |
//! | `weighted` in a 1.0 file, header keywords after the first `anim` | accepted |
//! | negative tangent weight | its absolute value |
//! | missing closing braces at the end | closed |
//!
//! Both modes warn about `global` tangent types (read as `auto`, Maya's default), keys
//! out of time order (sorted, as Maya's importer sorts them) and units the file leaves
//! unstated (the defaults of [`ReadOptions::default_units`] apply).

use super::lexer::{Kind, Lexer, Token};
use super::{AnimFile, Entry, FileCurve, Header, OutputUnit};
use crate::anim::curve::{Curve, CurveSettings};
use crate::anim::key::{Key, Tangent};
use crate::anim::tangents::TangentOptions;
use crate::anim::types::{Infinity, InputKind, OutputKind, TangentType};
use crate::diagnostic::Code;
use crate::error::{Diagnostic, Location, Severity};
use crate::units::{AngularUnit, LinearUnit, TimeUnit, Units};
use crate::{Error, Result};

/// The header fields `.anim` and ATOM share, borrowed from either header for
/// [`Parser::shared_header`].
pub(in crate::anim) struct HeaderUnits<'h> {
    pub time_unit: &'h mut Option<TimeUnit>,
    pub linear_unit: &'h mut Option<LinearUnit>,
    pub angular_unit: &'h mut Option<AngularUnit>,
    pub start_time: &'h mut Option<f64>,
    pub end_time: &'h mut Option<f64>,
    pub start_unitless: &'h mut Option<f64>,
    pub end_unitless: &'h mut Option<f64>,
}

/// A [`HeaderUnits`] over the fields of either header (they have the same names).
macro_rules! header_units {
    ($h:expr) => {
        HeaderUnits {
            time_unit: &mut $h.time_unit,
            linear_unit: &mut $h.linear_unit,
            angular_unit: &mut $h.angular_unit,
            start_time: &mut $h.start_time,
            end_time: &mut $h.end_time,
            start_unitless: &mut $h.start_unitless,
            end_unitless: &mut $h.end_unitless,
        }
    };
}

impl<'h> HeaderUnits<'h> {
    fn of_anim(h: &'h mut Header) -> Self {
        header_units!(h)
    }

    pub(in crate::anim) fn of_atom(h: &'h mut crate::anim::atom::AtomHeader) -> Self {
        header_units!(h)
    }
}

/// How forgiving the reader is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strictness {
    /// Refuse anything off the format (with line:column).
    #[default]
    Strict,
    /// Accept common deviations, with warnings.
    Lenient,
}

/// Options of [`read`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ReadOptions {
    pub strictness: Strictness,
    /// Units for files that do not state them (Maya uses the scene's UI units; the
    /// default is Maya's default, film / cm / degrees).
    pub default_units: Units,
    /// Parameters of computed tangent types.
    pub tangents: TangentOptions,
}

impl ReadOptions {
    pub fn lenient() -> Self {
        ReadOptions {
            strictness: Strictness::Lenient,
            ..ReadOptions::default()
        }
    }
}

/// Reads the `.anim` file `name` (any [`crate::io`] logical name; `.gz` and `.Z` by
/// content). Returns the file and the warnings; errors and warnings name the source.
pub fn read(name: &str, options: &ReadOptions) -> Result<(AnimFile, Vec<Diagnostic>)> {
    let data = crate::io::read(name)?;
    let (file, mut diags) = read_bytes(&data, options).map_err(|e| e.with_source(name))?;
    data.check()?;
    for d in &mut diags {
        d.location.source.get_or_insert_with(|| name.to_string());
    }
    Ok((file, diags))
}

/// Reads `.anim` text from memory.
pub fn read_bytes(bytes: &[u8], options: &ReadOptions) -> Result<(AnimFile, Vec<Diagnostic>)> {
    let mut parser = Parser::new(bytes, options);
    let file = parser.file()?;
    Ok((file, parser.diags))
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Version {
    V10,
    V11,
}

/// How a statement ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(in crate::anim) enum End {
    /// At its `;` (consumed).
    Semi,
    /// Before a `{` or `}` (not consumed).
    Brace,
    /// At the end of its line (lenient only).
    Line,
    Eof,
}

pub(in crate::anim) struct Stmt<'a> {
    pub words: Vec<Token<'a>>,
    pub end: End,
}

/// No statement of the format comes near this; longer ones are refused in both modes so
/// that a file without separators cannot make the reader hold more than a line's worth.
const MAX_WORDS: usize = 256;

/// `.anim`'s own header keywords (besides the shared ones).
const HEADER_KEYWORDS: [&str; 2] = ["animVersion", "mayaVersion"];

/// The header keywords `.anim` and ATOM share, which [`Parser::shared_header`] reads.
const SHARED_HEADER_KEYWORDS: [&str; 7] = [
    "timeUnit",
    "linearUnit",
    "angularUnit",
    "startTime",
    "endTime",
    "startUnitless",
    "endUnitless",
];

/// True when `word` is one of a format's `own` header keywords or one both share.
pub(in crate::anim) fn is_header_keyword(word: &[u8], own: &[&str]) -> bool {
    own.iter()
        .chain(&SHARED_HEADER_KEYWORDS)
        .any(|k| k.as_bytes() == word)
}

/// The `.anim` grammar's reader, which ATOM files ([`crate::anim::atom`]) share: the same
/// lexer, statements, located errors and `animData` blocks.
pub(in crate::anim) struct Parser<'a> {
    lexer: Lexer<'a>,
    /// The next token (one token of lookahead is all the grammar needs).
    next: Option<Token<'a>>,
    /// The file's first token, where a missing `animVersion` is reported.
    first: Option<Token<'a>>,
    /// A statement buffer handed back after use (key lines would otherwise allocate one
    /// each).
    spare: Vec<Token<'a>>,
    pub strict: bool,
    options: &'a ReadOptions,
    pub diags: Vec<Diagnostic>,
    pub eof: Location,
    version: Version,
}

/// The raw settings of one animData block, interpreted once the block is read.
#[derive(Default)]
struct RawSettings<'a> {
    input: Option<Token<'a>>,
    output: Option<Token<'a>>,
    weighted: Option<bool>,
    input_unit: Option<Token<'a>>,
    output_unit: Option<Token<'a>>,
    tangent_angle_unit: Option<Token<'a>>,
    pre: Option<Token<'a>>,
    post: Option<Token<'a>>,
}

impl<'a> Parser<'a> {
    pub(in crate::anim) fn new(bytes: &'a [u8], options: &'a ReadOptions) -> Self {
        let line = 1 + memchr::memchr_iter(b'\n', bytes).count() as u32;
        let line_start = memchr::memrchr(b'\n', bytes).map_or(0, |i| i + 1);
        let mut lexer = Lexer::new(bytes);
        let next = lexer.next();
        Parser {
            lexer,
            first: next.clone(),
            next,
            spare: Vec::new(),
            strict: options.strictness == Strictness::Strict,
            options,
            diags: Vec::new(),
            eof: Location::text(
                bytes.len() as u64,
                line,
                (bytes.len() - line_start + 1) as u32,
            ),
            version: Version::V11,
        }
    }

    // ---- plumbing -------------------------------------------------------------------

    pub(in crate::anim) fn peek(&self) -> Option<&Token<'a>> {
        self.next.as_ref()
    }

    /// Moves past the next token.
    pub(in crate::anim) fn advance(&mut self) {
        self.next = self.lexer.next();
    }

    /// For a keyword that is the next token: its value read as raw bytes up to the `;` on
    /// its line (comment characters included, for paths), consuming both. `None`, with
    /// nothing consumed, when the line has no `;`.
    pub(in crate::anim) fn raw_value(&mut self, keyword: &Token<'a>) -> Option<&'a [u8]> {
        let from = keyword.offset + keyword.text.len();
        let line_start = keyword.offset + 1 - keyword.column as usize;
        let raw = self
            .lexer
            .raw_to_semicolon(from, keyword.line, line_start)?;
        self.advance();
        Some(raw)
    }

    pub(in crate::anim) fn peek_word(&self) -> Option<&[u8]> {
        self.peek().filter(|t| t.kind == Kind::Word).map(|t| t.text)
    }

    pub(in crate::anim) fn location_of(&self, token: Option<&Token<'a>>) -> Location {
        token.map_or_else(|| self.eof.clone(), |t| t.location())
    }

    pub(in crate::anim) fn describe(token: Option<&Token<'a>>) -> String {
        token.map_or_else(|| "end of file".to_string(), |t| t.describe())
    }

    pub(in crate::anim) fn warn(
        &mut self,
        code: Code,
        location: Location,
        message: impl Into<String>,
    ) {
        self.diags
            .push(Diagnostic::new(Severity::Warning, code, location, message));
    }

    /// Something off the format: an error in strict mode, a warning in lenient mode.
    pub(in crate::anim) fn off_spec(
        &mut self,
        code: Code,
        location: Location,
        expected: &str,
        found: &str,
    ) -> Result<()> {
        if self.strict {
            Err(Error::format_at(location, expected, found))
        } else {
            self.warn(
                code,
                location,
                format!("expected {expected}, found {found}"),
            );
            Ok(())
        }
    }

    /// Reads words up to the statement's `;` (consumed), or to a brace (not consumed).
    /// A statement running past the end of its line is an error in strict mode and ends
    /// there in lenient mode.
    pub(in crate::anim) fn statement(&mut self) -> Result<Stmt<'a>> {
        let mut words = std::mem::take(&mut self.spare);
        words.clear();
        loop {
            let Some(token) = self.peek().cloned() else {
                return Ok(Stmt {
                    words,
                    end: End::Eof,
                });
            };
            if let Some(at) = token.lone_slash_before.clone() {
                // Reported once: clear it on the lookahead token.
                if let Some(next) = self.next.as_mut() {
                    next.lone_slash_before = None;
                }
                self.off_spec(
                    Code::LoneSlash,
                    at,
                    "'//' to start a comment",
                    "a single '/'",
                )?;
            }
            match token.kind {
                Kind::Semi => {
                    self.advance();
                    return Ok(Stmt {
                        words,
                        end: End::Semi,
                    });
                }
                Kind::Open | Kind::Close => {
                    return Ok(Stmt {
                        words,
                        end: End::Brace,
                    })
                }
                Kind::Word => {
                    if words.len() >= MAX_WORDS {
                        return Err(Error::format_at(
                            token.location(),
                            format!("';' (a statement has at most {MAX_WORDS} words)"),
                            token.describe(),
                        ));
                    }
                    if let Some(last) = words.last() {
                        if token.line != last.line {
                            let at = last.end_location();
                            self.off_spec(
                                Code::MissingSemicolon,
                                at,
                                "';' at the end of the line",
                                "a line break",
                            )?;
                            return Ok(Stmt {
                                words,
                                end: End::Line,
                            });
                        }
                    }
                    words.push(token);
                    self.advance();
                }
            }
        }
    }

    /// A statement that must end with `;` (lenient: a missing one was already reported
    /// by [`Parser::statement`], except before a brace or the end of the file).
    pub(in crate::anim) fn require_semi(&mut self, stmt: &Stmt<'a>) -> Result<()> {
        match stmt.end {
            End::Semi | End::Line => Ok(()),
            End::Brace | End::Eof => {
                let next = self.peek().cloned();
                let found = Self::describe(next.as_ref());
                let at = stmt
                    .words
                    .last()
                    .map_or_else(|| self.location_of(next.as_ref()), Token::end_location);
                self.off_spec(Code::MissingSemicolon, at, "';'", &found)
            }
        }
    }

    /// Consumes a `{` or `}` of the expected kind.
    pub(in crate::anim) fn expect_brace(&mut self, kind: Kind) -> Result<()> {
        let want = if kind == Kind::Open { "'{'" } else { "'}'" };
        match self.peek() {
            Some(t) if t.kind == kind => {
                self.advance();
                Ok(())
            }
            other => {
                let (loc, found) = (self.location_of(other), Self::describe(other));
                self.off_spec(Code::MissingBrace, loc, want, &found)
            }
        }
    }

    pub(in crate::anim) fn number(&mut self, token: &Token<'a>, what: &str) -> Result<Option<f64>> {
        let text = std::str::from_utf8(token.text).unwrap_or("");
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Some(x)),
            _ => {
                self.off_spec(
                    Code::BadNumber,
                    token.location(),
                    &format!("{what} (a finite number)"),
                    &token.describe(),
                )?;
                Ok(None)
            }
        }
    }

    pub(in crate::anim) fn integer(&mut self, token: &Token<'a>, what: &str) -> Result<u32> {
        let text = std::str::from_utf8(token.text).unwrap_or("");
        if let Ok(x) = text.parse::<u32>() {
            return Ok(x);
        }
        self.off_spec(
            Code::BadInteger,
            token.location(),
            &format!("{what} (a whole number)"),
            &token.describe(),
        )?;
        Ok(text
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && *x >= 0.0)
            .map_or(0, |x| x.min(u32::MAX as f64) as u32))
    }

    /// The single value word of `keyword value;`.
    pub(in crate::anim) fn one_value(&mut self, stmt: &Stmt<'a>) -> Result<Option<Token<'a>>> {
        self.require_semi(stmt)?;
        let keyword = &stmt.words[0];
        match stmt.words.len() {
            2 => Ok(Some(stmt.words[1].clone())),
            1 => {
                let at = keyword.end_location();
                self.off_spec(
                    Code::MissingValue,
                    at,
                    &format!("a value after {}", keyword.describe()),
                    "nothing",
                )?;
                Ok(None)
            }
            _ => {
                let extra = &stmt.words[2];
                self.off_spec(Code::ExtraValue, extra.location(), "';'", &extra.describe())?;
                Ok(Some(stmt.words[1].clone()))
            }
        }
    }

    // ---- the file -------------------------------------------------------------------

    fn file(&mut self) -> Result<AnimFile> {
        let mut header = Header {
            anim_version: String::new(),
            maya_version: String::new(),
            ..Header::default()
        };
        let mut has_version = false;
        while let Some(word) = self.peek_word() {
            if !is_header_keyword(word, &HEADER_KEYWORDS) {
                break;
            }
            has_version |= word == b"animVersion";
            self.header_statement(&mut header)?;
        }
        if !has_version {
            let next = self.first.clone();
            let (loc, found) = (
                self.location_of(next.as_ref()),
                Self::describe(next.as_ref()),
            );
            self.off_spec(
                Code::MissingVersion,
                loc,
                "animVersion (the first statement)",
                &found,
            )?;
            header.anim_version = super::ANIM_VERSION.to_string();
            self.version = Version::V11;
        }
        self.note_unstated_units(&HeaderUnits::of_anim(&mut header));
        let mut entries = Vec::new();
        while let Some(token) = self.peek().cloned() {
            match token.kind {
                Kind::Word if token.text == b"anim" => entries.extend(self.entry_or_skip(&header)?),
                Kind::Word if is_header_keyword(token.text, &HEADER_KEYWORDS) => {
                    self.off_spec(
                        Code::HeaderInBody,
                        token.location(),
                        "anim (header keywords come first)",
                        &token.describe(),
                    )?;
                    self.header_statement(&mut header)?;
                }
                _ => {
                    self.off_spec(
                        Code::UnknownKeyword,
                        token.location(),
                        "anim",
                        &token.describe(),
                    )?;
                    self.skip_statement();
                }
            }
        }
        Ok(AnimFile { header, entries })
    }

    /// Skips to the end of the current statement (lenient recovery); a lone brace counts
    /// as a statement.
    pub(in crate::anim) fn skip_statement(&mut self) {
        if matches!(
            self.peek().map(|t| t.kind),
            Some(Kind::Open | Kind::Close | Kind::Semi)
        ) {
            self.advance();
            return;
        }
        let _ = self.statement();
    }

    fn header_statement(&mut self, header: &mut Header) -> Result<()> {
        let stmt = self.statement()?;
        let keyword = stmt.words[0].text_lossy();
        if keyword == "mayaVersion" {
            self.require_semi(&stmt)?;
            let text: Vec<String> = stmt.words[1..].iter().map(|t| t.text_lossy()).collect();
            header.maya_version = text.join(" ");
            return Ok(());
        }
        let Some(value) = self.one_value(&stmt)? else {
            return Ok(());
        };
        let text = value.text_lossy();
        match keyword.as_str() {
            "animVersion" => {
                header.anim_version = text.clone();
                self.version = match text.as_str() {
                    "1.0" => Version::V10,
                    "1.1" => Version::V11,
                    _ => {
                        self.off_spec(
                            Code::Version,
                            value.location(),
                            "animVersion 1.0 or 1.1",
                            &value.describe(),
                        )?;
                        match text.parse::<f64>() {
                            Ok(v) if v < 1.1 => Version::V10,
                            _ => Version::V11,
                        }
                    }
                };
            }
            _ => self.shared_header(&keyword, &value, HeaderUnits::of_anim(header))?,
        }
        Ok(())
    }

    /// An info note for each unit the header leaves unstated (the default applies).
    pub(in crate::anim) fn note_unstated_units(&mut self, h: &HeaderUnits<'_>) {
        for (stated, what) in [
            (h.time_unit.is_some(), "timeUnit"),
            (h.linear_unit.is_some(), "linearUnit"),
            (h.angular_unit.is_some(), "angularUnit"),
        ] {
            if !stated {
                self.diags.push(Diagnostic::new(
                    Severity::Info,
                    Code::DefaultUnits,
                    Location::text(0, 1, 1),
                    format!("no {what}: the default applies"),
                ));
            }
        }
    }

    /// The header keywords `.anim` and ATOM share (units and clipboard ranges), read into
    /// either header: one reader of them for both formats.
    pub(in crate::anim) fn shared_header(
        &mut self,
        keyword: &str,
        value: &Token<'a>,
        h: HeaderUnits<'_>,
    ) -> Result<()> {
        match keyword {
            "timeUnit" => {
                *h.time_unit = self.unit(
                    value,
                    TimeUnit::parse,
                    "a time unit (game film pal ntsc show palf ntscf hour min sec millisec ...)",
                )?
            }
            "linearUnit" => {
                *h.linear_unit = self.unit(
                    value,
                    LinearUnit::parse,
                    "a linear unit (mm cm m km in ft yd mi)",
                )?
            }
            "angularUnit" => {
                *h.angular_unit = self.unit(
                    value,
                    AngularUnit::parse,
                    "an angular unit (rad deg min sec)",
                )?
            }
            "startTime" => *h.start_time = self.number(value, "startTime")?,
            "endTime" => *h.end_time = self.number(value, "endTime")?,
            "startUnitless" => *h.start_unitless = self.number(value, "startUnitless")?,
            "endUnitless" => *h.end_unitless = self.number(value, "endUnitless")?,
            _ => {}
        }
        Ok(())
    }

    pub(in crate::anim) fn unit<U>(
        &mut self,
        token: &Token<'a>,
        parse: impl Fn(&str) -> Option<U>,
        expected: &str,
    ) -> Result<Option<U>> {
        let text = token.text_lossy();
        match parse(&text) {
            Some(u) => Ok(Some(u)),
            None => {
                self.off_spec(
                    Code::UnknownUnit,
                    token.location(),
                    expected,
                    &token.describe(),
                )?;
                Ok(None)
            }
        }
    }

    // ---- anim lines -----------------------------------------------------------------

    fn entry(&mut self, header: &Header) -> Result<Entry> {
        let stmt = self.statement()?;
        self.require_semi(&stmt)?;
        let anim = stmt.words[0].clone();
        let rest = &stmt.words[1..];
        let names: Vec<&Token<'a>> = rest
            .iter()
            .take_while(|t| !t.text.first().is_some_and(|b| b.is_ascii_digit()))
            .collect();
        let numbers = &rest[names.len()..];
        let mut ints = [0u32; 3];
        for (i, slot) in ints.iter_mut().enumerate() {
            match numbers.get(i) {
                Some(t) => *slot = self.integer(t, ["row", "child", "attr"][i])?,
                None => {
                    let after = numbers.last().or(names.last().copied()).unwrap_or(&anim);
                    let loc = after.end_location();
                    self.off_spec(
                        Code::FieldCount,
                        loc,
                        "row, child and attr numbers",
                        "fewer",
                    )?;
                    break;
                }
            }
        }
        if let Some(extra) = numbers.get(3) {
            self.off_spec(
                Code::FieldCount,
                extra.location(),
                "';' after row, child and attr",
                &extra.describe(),
            )?;
        }
        if names.len() == 2 || names.len() > 3 {
            let t = names[names.len().min(3) - 1];
            self.off_spec(
                Code::FieldCount,
                t.location(),
                "one name (attribute or node) or three (attribute, leaf, node)",
                &format!("{} names", names.len()),
            )?;
        }
        let name = |i: usize| names.get(i).map(|t| t.text_lossy());
        let has_curve = self.peek_word() == Some(b"animData");
        let mut entry = Entry {
            attribute: None,
            leaf: None,
            node: None,
            row: ints[0],
            child: ints[1],
            attr: ints[2],
            curve: None,
            line: anim.line,
        };
        if has_curve {
            entry.attribute = name(0);
            if names.len() >= 3 {
                entry.leaf = name(1);
                entry.node = name(2);
            } else if names.len() == 2 {
                entry.node = name(1);
            }
            entry.curve = Some(self.anim_data(header)?);
        } else {
            // A placeholder: the name is the node's.
            if names.len() != 1 {
                let next = self.peek().cloned();
                let (loc, found) = (
                    self.location_of(next.as_ref()),
                    Self::describe(next.as_ref()),
                );
                self.off_spec(
                    Code::MissingAnimData,
                    loc,
                    "animData (or a placeholder with one node name)",
                    &found,
                )?;
            }
            entry.node = name(0);
        }
        Ok(entry)
    }

    /// An entry, or `None` for a nameless placeholder (lenient mode drops it: nothing
    /// could refer to it).
    fn entry_or_skip(&mut self, header: &Header) -> Result<Option<Entry>> {
        let entry = self.entry(header)?;
        if entry.curve.is_none() && entry.node.is_none() {
            let at = Location::text(0, entry.line, 1);
            self.warn(
                Code::NamelessPlaceholder,
                at,
                "a placeholder without a node name is dropped",
            );
            return Ok(None);
        }
        Ok(Some(entry))
    }

    // ---- animData blocks ------------------------------------------------------------

    pub(in crate::anim) fn anim_data(&mut self, header: &Header) -> Result<FileCurve> {
        let stmt = self.statement()?; // "animData"
        if stmt.words.len() > 1 {
            self.off_spec(
                Code::ExtraValue,
                stmt.words[1].location(),
                "'{'",
                &stmt.words[1].describe(),
            )?;
        }
        if stmt.end == End::Semi {
            self.off_spec(
                Code::StraySemicolon,
                stmt.words[0].location(),
                "'{' after animData",
                "';'",
            )?;
        }
        self.expect_brace(Kind::Open)?;
        let mut raw = RawSettings::default();
        let mut keys_token = None;
        loop {
            let Some(token) = self.peek().cloned() else {
                let eof = self.eof.clone();
                self.off_spec(
                    Code::MissingBrace,
                    eof,
                    "keys { ... } and '}'",
                    "end of file",
                )?;
                break;
            };
            match token.kind {
                Kind::Close => {
                    self.off_spec(
                        Code::MissingKeys,
                        token.location(),
                        "keys { ... } before the end of animData",
                        "'}'",
                    )?;
                    self.advance();
                    break;
                }
                Kind::Word if token.text == b"keys" => {
                    let stmt = self.statement()?;
                    if stmt.words.len() > 1 || stmt.end == End::Semi {
                        self.off_spec(
                            Code::ExtraValue,
                            stmt.words[0].location(),
                            "'{' after keys",
                            "something else",
                        )?;
                    }
                    self.expect_brace(Kind::Open)?;
                    keys_token = Some(token);
                    break;
                }
                Kind::Word => {
                    let stmt = self.statement()?;
                    let word = stmt.words[0].text_lossy();
                    let slot = match word.as_str() {
                        "input" => &mut raw.input,
                        "output" => &mut raw.output,
                        "inputUnit" => &mut raw.input_unit,
                        "outputUnit" => &mut raw.output_unit,
                        "tangentAngleUnit" => &mut raw.tangent_angle_unit,
                        "preInfinity" => &mut raw.pre,
                        "postInfinity" => &mut raw.post,
                        "weighted" => {
                            if let Some(v) = self.one_value(&stmt)? {
                                if self.version == Version::V10 {
                                    self.off_spec(
                                        Code::WeightedIn10,
                                        stmt.words[0].location(),
                                        "no weighted keyword in an animVersion 1.0 file",
                                        "weighted",
                                    )?;
                                }
                                raw.weighted = Some(self.flag(&v, "weighted (0 or 1)")?);
                            }
                            continue;
                        }
                        _ => {
                            self.off_spec(Code::UnknownKeyword, stmt.words[0].location(), "an animData keyword (input output weighted inputUnit outputUnit tangentAngleUnit preInfinity postInfinity keys)", &stmt.words[0].describe())?;
                            continue;
                        }
                    };
                    let value = self.one_value(&stmt)?;
                    if value.is_some() {
                        *slot = value;
                    }
                }
                Kind::Open | Kind::Semi => {
                    self.off_spec(
                        Code::StrayToken,
                        token.location(),
                        "an animData keyword",
                        &token.describe(),
                    )?;
                    self.advance();
                }
            }
        }
        let settings = self.settings(&raw, header)?;
        let keys = match keys_token {
            Some(_) => self.keys(&settings)?,
            None => Vec::new(),
        };
        let mut keys = keys;
        if keys.windows(2).any(|w| w[1].time < w[0].time) {
            let at = keys_token
                .as_ref()
                .map_or_else(|| self.eof.clone(), |t| t.location());
            self.warn(
                Code::KeysOutOfOrder,
                at,
                "keys are not in time order; they are sorted",
            );
        }
        if keys_token.is_some() {
            // The closing braces of keys and animData.
            self.expect_brace(Kind::Close)?;
            self.expect_brace(Kind::Close)?;
        }
        keys.sort_by(|a, b| a.time.total_cmp(&b.time));
        let curve = Curve::new(keys, settings.curve)?;
        Ok(FileCurve {
            curve,
            input_unit: settings.input_unit,
            output_unit: settings.output_unit,
            tangent_angle_unit: settings.tangent_angle_unit,
        })
    }

    fn flag(&mut self, token: &Token<'a>, expected: &str) -> Result<bool> {
        match token.text {
            b"0" => Ok(false),
            b"1" => Ok(true),
            _ => {
                self.off_spec(Code::BadFlag, token.location(), expected, &token.describe())?;
                // As Maya's importer: only 1 counts as on.
                Ok(token.text_lossy().parse::<f64>() == Ok(1.0))
            }
        }
    }

    fn word_of<T>(
        &mut self,
        token: &Option<Token<'a>>,
        parse: impl Fn(&str) -> Option<T>,
        default: T,
        expected: &str,
    ) -> Result<T> {
        let Some(token) = token else {
            return Ok(default);
        };
        match parse(&token.text_lossy()) {
            Some(v) => Ok(v),
            None => {
                self.off_spec(
                    Code::UnknownWord,
                    token.location(),
                    expected,
                    &token.describe(),
                )?;
                Ok(default)
            }
        }
    }

    fn settings(&mut self, raw: &RawSettings<'a>, header: &Header) -> Result<Settings> {
        let input = self.word_of(
            &raw.input,
            InputKind::parse,
            InputKind::Time,
            "input time or unitless",
        )?;
        let output = self.word_of(
            &raw.output,
            OutputKind::parse,
            OutputKind::Linear,
            "output linear, angular, time or unitless",
        )?;
        let inf = "constant, linear, cycle, cycleRelative or oscillate";
        let pre_infinity = self.word_of(&raw.pre, Infinity::parse, Infinity::Constant, inf)?;
        let post_infinity = self.word_of(&raw.post, Infinity::parse, Infinity::Constant, inf)?;
        let header_units = header.units(&self.options.default_units);
        let input_unit = match (&raw.input_unit, input) {
            (Some(t), InputKind::Time) => self.unit(t, TimeUnit::parse, "a time unit")?,
            (Some(t), InputKind::Unitless) => {
                if t.text != b"unitless" {
                    self.off_spec(
                        Code::UnknownUnit,
                        t.location(),
                        "inputUnit unitless (the input is unitless)",
                        &t.describe(),
                    )?;
                }
                None
            }
            (None, _) => None,
        };
        let output_unit = match &raw.output_unit {
            Some(t) => {
                let expected = format!("a unit of {} values", output.name());
                self.unit(t, |n| OutputUnit::parse(output, n), &expected)?
            }
            None => None,
        };
        let tangent_angle_unit = match &raw.tangent_angle_unit {
            Some(t) => self.unit(t, AngularUnit::parse, "an angular unit (rad deg min sec)")?,
            None => None,
        };
        let units = super::curve_units(
            input,
            output,
            input_unit.as_ref(),
            output_unit.as_ref(),
            tangent_angle_unit,
            &header_units,
        );
        Ok(Settings {
            curve: CurveSettings {
                weighted: raw.weighted.unwrap_or(false),
                pre_infinity,
                post_infinity,
                input,
                output,
                tangents: self.options.tangents,
            },
            input_unit,
            output_unit,
            tangent_angle_unit,
            input_factor: units.input_factor(),
            output_factor: units.output_factor(),
            angle_factor: units.tangent_angle.to_rad(),
            maya2: header.is_maya2(),
        })
    }

    // ---- keys -----------------------------------------------------------------------

    fn keys(&mut self, settings: &Settings) -> Result<Vec<Key>> {
        let mut keys = Vec::new();
        loop {
            match self.peek().map(|t| t.kind) {
                None => {
                    let eof = self.eof.clone();
                    self.off_spec(Code::MissingBrace, eof, "'}' closing keys", "end of file")?;
                    return Ok(keys);
                }
                Some(Kind::Close) => return Ok(keys),
                Some(Kind::Open | Kind::Semi) => {
                    let t = self.peek().cloned();
                    let (loc, found) = (self.location_of(t.as_ref()), Self::describe(t.as_ref()));
                    self.off_spec(Code::StrayToken, loc, "a key", &found)?;
                    self.advance();
                }
                Some(Kind::Word) => {
                    let stmt = self.statement()?;
                    self.require_semi(&stmt)?;
                    if let Some(key) = self.key(&stmt, settings)? {
                        keys.push(key);
                    }
                    self.spare = stmt.words;
                }
            }
        }
    }

    fn tangent_type(&mut self, token: &Token<'a>) -> Result<TangentType> {
        // The common case without allocating: one of Maya's words exactly.
        if let Some(t) = TangentType::ALL
            .iter()
            .find(|t| t.name().as_bytes() == token.text)
        {
            return Ok(*t);
        }
        let text = token.text_lossy();
        if let Some(t) = TangentType::parse(&text) {
            return Ok(t);
        }
        if text == "global" {
            self.warn(
                Code::GlobalTangent,
                token.location(),
                "tangent type global: read as auto, Maya's default",
            );
            return Ok(TangentType::Auto);
        }
        self.off_spec(Code::UnknownTangentType, token.location(), "a tangent type (fixed linear flat step stepnext slow fast spline clamped plateau auto automix autoease autocustom)", &token.describe())?;
        Ok(match text.to_ascii_lowercase().as_str() {
            "smooth" => TangentType::Spline,
            "constant" => TangentType::Step,
            _ => TangentType::Auto,
        })
    }

    fn key(&mut self, stmt: &Stmt<'a>, s: &Settings) -> Result<Option<Key>> {
        let w = &stmt.words;
        if w.len() < 4 {
            let last = &w[w.len() - 1];
            let found = format!("{} fields", w.len());
            self.off_spec(
                Code::FieldCount,
                last.end_location(),
                "time, value, in and out tangent types, and the lock flags",
                &found,
            )?;
            return Ok(None);
        }
        let in_type = self.tangent_type(&w[2])?;
        let out_type = self.tangent_type(&w[3])?;
        let fixed = [in_type, out_type]
            .iter()
            .filter(|t| **t == TangentType::Fixed)
            .count();
        let base = |v: Version| if v == Version::V10 { 6 } else { 7 };
        let expected = base(self.version) + 2 * fixed;
        let other = if self.version == Version::V10 {
            Version::V11
        } else {
            Version::V10
        };
        let mut has_breakdown = self.version == Version::V11;
        if w.len() != expected {
            let version = if self.version == Version::V10 {
                "1.0"
            } else {
                "1.1"
            };
            let what = format!(
                "{expected} fields for this key (animVersion {version}, {fixed} fixed tangents)"
            );
            let at = if w.len() > expected {
                w[expected].location()
            } else {
                w[w.len() - 1].end_location()
            };
            self.off_spec(Code::FieldCount, at, &what, &w.len().to_string())?;
            if w.len() == base(other) + 2 * fixed {
                has_breakdown = other == Version::V11;
            }
        }
        let time = self.field_number(w, 0, "the key's time")?;
        let value = self.field_number(w, 1, "the key's value")?;
        let tangents_locked = self.field_flag(w, 4)?;
        let weights_locked = self.field_flag(w, 5)?;
        let breakdown = has_breakdown && self.field_flag(w, 6)?;
        let mut next = if has_breakdown { 7 } else { 6 };
        let mut tangents = [Tangent::FLAT; 2];
        for (slot, kind) in tangents.iter_mut().zip([in_type, out_type]) {
            if kind == TangentType::Fixed {
                *slot = self.fixed_field(w, next, s)?;
                next += 2;
            }
        }
        let (Some(time), Some(value)) = (time, value) else {
            // Lenient: a key without a usable time or value is dropped (reported above).
            return Ok(None);
        };
        Ok(Some(Key {
            time: time * s.input_factor,
            value: value * s.output_factor,
            in_type,
            out_type,
            in_tangent: tangents[0],
            out_tangent: tangents[1],
            tangents_locked,
            weights_locked,
            breakdown,
            in_weight: None,
            out_weight: None,
        }))
    }

    fn field_number(&mut self, w: &[Token<'a>], i: usize, what: &str) -> Result<Option<f64>> {
        match w.get(i) {
            Some(t) => self.number(t, what),
            None => Ok(None),
        }
    }

    fn field_flag(&mut self, w: &[Token<'a>], i: usize) -> Result<bool> {
        match w.get(i) {
            Some(t) => Ok(self.integer(t, "a lock or breakdown flag (0 or 1)")? != 0),
            None => Ok(false),
        }
    }

    /// The angle and weight at `w[i]`, `w[i + 1]` as a tangent vector (flat when missing).
    fn fixed_field(&mut self, w: &[Token<'a>], i: usize, s: &Settings) -> Result<Tangent> {
        let angle = self.field_number(w, i, "a tangent angle")?;
        let weight = self.field_number(w, i + 1, "a tangent weight")?;
        let (Some(angle), Some(mut weight)) = (angle, weight) else {
            return Ok(Tangent::FLAT);
        };
        if weight < 0.0 {
            let t = &w[i + 1];
            self.off_spec(
                Code::NegativeWeight,
                t.location(),
                "a tangent weight of 0 or more",
                &t.describe(),
            )?;
            weight = -weight;
        }
        Ok(fixed_tangent(angle * s.angle_factor, weight, s))
    }
}

/// An animData block's settings, resolved.
struct Settings {
    curve: CurveSettings,
    input_unit: Option<TimeUnit>,
    output_unit: Option<OutputUnit>,
    tangent_angle_unit: Option<AngularUnit>,
    input_factor: f64,
    output_factor: f64,
    angle_factor: f64,
    maya2: bool,
}

/// The tangent vector (seconds, internal units) of a fixed tangent given as an angle
/// (radians) and a weight. On non-weighted curves the weight only scales the vector, whose
/// direction is all that matters, so a zero weight still keeps the direction.
fn fixed_tangent(angle: f64, weight: f64, s: &Settings) -> Tangent {
    polar_tangent(
        angle,
        weight,
        s.input_factor,
        s.output_factor,
        s.curve.weighted,
        s.maya2,
    )
}

/// The tangent vector of a fixed tangent's angle (radians) and weight, with the curve's
/// unit factors — what the reader computes, which the writer checks its digits against.
pub(super) fn polar_tangent(
    angle: f64,
    weight: f64,
    input_factor: f64,
    output_factor: f64,
    weighted: bool,
    maya2: bool,
) -> Tangent {
    let weight = if !weighted && weight == 0.0 {
        1.0
    } else {
        weight
    };
    let (sin, cos) = angle.sin_cos();
    if maya2 {
        // Maya 2.x: the polar form is already in seconds and internal units.
        return Tangent::new(3.0 * weight * cos, 3.0 * weight * sin);
    }
    Tangent::new(
        3.0 * weight * cos * input_factor,
        3.0 * weight * sin * output_factor,
    )
}

/// The angle (in `angle_unit` radians factor) and weight of a fixed tangent, for writing:
/// the inverse of [`fixed_tangent`].
pub(super) fn angle_and_weight(
    t: Tangent,
    input_factor: f64,
    output_factor: f64,
    maya2: bool,
) -> (f64, f64) {
    let (dx, dy) = if maya2 {
        (t.x / 3.0, t.y / 3.0)
    } else {
        (t.x / 3.0 / input_factor, t.y / 3.0 / output_factor)
    };
    (dy.atan2(dx), dx.hypot(dy))
}

#[cfg(test)]
mod tests;
