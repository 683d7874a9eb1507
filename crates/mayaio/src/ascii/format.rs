//! Writing statements in Maya's own style: values spelled as Maya spells them (shortest
//! round-trip doubles, `yes/no` for setAttr booleans, `on/off` for its flags, `true/false`
//! elsewhere), long lists of numbers wrapped onto `\t\t` continuation lines (strings never
//! are: Maya keeps a string on its line whatever its length), strings over 1000 bytes split
//! into `( "..." + "..." )` pieces after a newline, ` ;` after typed numeric values. Big
//! arrays are chunked into several statements by the value writer
//! ([`super::value::write`]).

use super::codepage::CodePage;
use super::command::Command;
use super::text;

/// A value to write.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A string (bytes in the file's code page), written quoted and escaped.
    Str(Vec<u8>),
    Int(i64),
    /// A double, written with the shortest digits that round-trip.
    Float(f64),
    /// A boolean, spelled as the command's Maya style wants.
    Bool(bool),
    /// A bareword written as is (`centimeter`, `:time1`, polyFaces' `f`).
    Word(String),
    /// Token text written verbatim (an argument copied from another statement).
    Raw(Vec<u8>),
}

impl From<&str> for Value {
    fn from(s: &str) -> Self {
        Value::Str(s.as_bytes().to_vec())
    }
}

impl From<String> for Value {
    fn from(s: String) -> Self {
        Value::Str(s.into_bytes())
    }
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Float(v)
    }
}

impl From<i64> for Value {
    fn from(v: i64) -> Self {
        Value::Int(v)
    }
}

impl From<i32> for Value {
    fn from(v: i32) -> Self {
        Value::Int(v as i64)
    }
}

impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Bool(v)
    }
}

/// One part of a statement, in order.
#[derive(Debug, Clone, PartialEq)]
pub enum Part {
    /// A flag (name without the dash) and its arguments.
    Flag(String, Vec<Value>),
    /// A positional argument.
    Arg(Value),
}

/// A statement to write: command word, then flags and arguments in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Stmt {
    pub word: String,
    pub parts: Vec<Part>,
}

/// Layout choices; the defaults are Maya's.
#[derive(Debug, Clone)]
pub struct Style {
    /// Line break bytes (`\n`, or `\r\n` for a CRLF file).
    pub newline: Vec<u8>,
    /// Wrap a value list before a value that would pass this column.
    pub wrap_column: usize,
    /// Split strings longer than this into `+` pieces (after a newline when there is one).
    pub string_piece: usize,
    /// The file's code page: strings are escaped per character of it (a double-byte
    /// character's trail byte 0x5C is written as it is, as Maya writes it).
    pub code_page: CodePage,
    /// How a double ([`Token::Float`]) is spelled.
    pub doubles: Doubles,
    /// Maya's `.ma` as it writes a scene (the `.mb` converter): a numeric compound of a
    /// plug without an index (`setAttr ".t" -type "double3" ...`) is never wrapped,
    /// whatever its length (in the corpus `.ma` files every one up to 112 columns is on
    /// one line, but for 4 `.rsrr` of one file).
    pub maya_layout: bool,
}

/// The spelling of a double value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Doubles {
    /// The shortest digits that read back ([`text::format_f64_into`]): for values of no
    /// known origin, and for an f32 read back from Maya's digits (they are its shortest).
    #[default]
    Shortest,
    /// Maya's own spelling of an attribute's double value, `%.8g` if it reads back, else
    /// `%.17g` ([`text::format_f64_maya_into`]); curve and surface data in `%.17g`.
    Maya(text::Ties),
    /// `%.17g` ([`text::format_f64_17g_into`]).
    Full(text::Ties),
}

impl Doubles {
    /// Appends `value` in this spelling.
    pub fn write(self, value: f64, out: &mut Vec<u8>) {
        match self {
            Doubles::Shortest => text::format_f64_into(value, out),
            Doubles::Maya(ties) => text::format_f64_maya_into(value, ties, out),
            Doubles::Full(ties) => text::format_f64_17g_into(value, ties, out),
        }
    }

    /// The spelling of the numbers of curve, surface and mesh data (`-type "nurbsCurve"`
    /// ...): Maya writes those in `%.17g`.
    pub fn data(self) -> Doubles {
        match self {
            Doubles::Maya(ties) => Doubles::Full(ties),
            other => other,
        }
    }
}

impl Default for Style {
    fn default() -> Self {
        Style {
            newline: b"\n".to_vec(),
            wrap_column: 100,
            string_piece: 1000,
            code_page: CodePage::SingleByte,
            doubles: Doubles::Shortest,
            maya_layout: false,
        }
    }
}

/// The numeric compound types a `-type` names (`double3`, `float2`, `long3` ...).
fn numeric_compound_type(type_name: &[u8]) -> bool {
    matches!(
        type_name,
        b"double2"
            | b"double3"
            | b"double4"
            | b"float2"
            | b"float3"
            | b"long2"
            | b"long3"
            | b"short2"
            | b"short3"
    )
}

/// Types whose values Maya ends with ` ;` (numeric compounds and arrays).
fn spaced_terminator(type_name: &[u8]) -> bool {
    numeric_compound_type(type_name)
        || matches!(
            type_name,
            b"Int32Array"
                | b"doubleArray"
                | b"floatArray"
                | b"pointArray"
                | b"vectorArray"
                | b"stringArray"
                | b"attributeAlias"
                | b"dataPolyComponent"
                | b"newParticles"
                | b"reflectanceRGB"
                | b"spectrumRGB"
        )
}

impl Stmt {
    pub fn new(word: impl Into<String>) -> Stmt {
        Stmt {
            word: word.into(),
            // Most statements have a few parts (flags, the plug, a value): one allocation.
            parts: Vec::with_capacity(4),
        }
    }

    /// Adds a flag with its arguments.
    pub fn flag<V: Into<Value>>(mut self, name: &str, args: impl IntoIterator<Item = V>) -> Stmt {
        let name = name.trim_start_matches('-').to_string();
        self.parts
            .push(Part::Flag(name, args.into_iter().map(Into::into).collect()));
        self
    }

    /// Adds a flag without arguments.
    pub fn switch(self, name: &str) -> Stmt {
        self.flag::<Value>(name, [])
    }

    /// Adds a positional argument.
    pub fn arg(mut self, v: impl Into<Value>) -> Stmt {
        self.parts.push(Part::Arg(v.into()));
        self
    }

    /// Adds positional arguments.
    pub fn args<V: Into<Value>>(mut self, vs: impl IntoIterator<Item = V>) -> Stmt {
        self.parts
            .extend(vs.into_iter().map(|v| Part::Arg(v.into())));
        self
    }

    /// The `-type` of a setAttr, if any (unquoted).
    fn type_name(&self) -> Option<std::borrow::Cow<'_, [u8]>> {
        use std::borrow::Cow;
        self.parts.iter().find_map(|p| match p {
            Part::Flag(n, v) if n == "type" || n == "typ" => match v.first() {
                Some(Value::Str(s)) => Some(Cow::Borrowed(s.as_slice())),
                Some(Value::Raw(r)) => Some(text::unescape(r)),
                Some(Value::Word(w)) => Some(Cow::Borrowed(w.as_bytes())),
                _ => None,
            },
            _ => None,
        })
    }

    fn has_flag(&self, names: &[&str]) -> bool {
        self.parts
            .iter()
            .any(|p| matches!(p, Part::Flag(n, _) if names.contains(&n.as_str())))
    }

    /// Maya puts two spaces between an untyped multi element and its values
    /// (`setAttr -s 8 ".vt[0:7]"  -5 -5 10`), except on the continuation chunks of a
    /// range, which carry no `-s`.
    fn double_space_after_attr(&self, command: Command, typed: bool) -> bool {
        if command != Command::SetAttr || typed {
            return false;
        }
        let attr = self.parts.iter().find_map(|p| match p {
            Part::Arg(Value::Str(s)) => Some(s.as_slice()),
            _ => None,
        });
        let Some(attr) = attr else { return false };
        AttrShape::of(attr).double_space(self.has_flag(&["s", "size"]))
    }

    /// The statement's text in Maya's style (no indentation before the command word).
    pub fn to_bytes(&self, style: &Style) -> Vec<u8> {
        let mut out = Vec::with_capacity(64);
        self.write_into(&mut out, style);
        out
    }

    /// Appends [`Stmt::to_bytes`] to `out`, rendering every token in place (nothing is
    /// allocated but `out`'s growth), through the one statement writer [`StmtWriter`].
    pub fn write_into(&self, out: &mut Vec<u8>, style: &Style) {
        let mut w = StmtWriter::begin(out, &self.word);
        // The layout facts come from the whole statement (a `-type` may follow values).
        let type_name = match w.command {
            Command::SetAttr => self.type_name(),
            _ => None,
        };
        let double_space = self.double_space_after_attr(w.command, type_name.is_some());
        w.preset(type_name.as_deref(), double_space);
        for part in &self.parts {
            match part {
                Part::Flag(name, values) => {
                    w.flag(out, name);
                    for v in values {
                        w.flag_value(out, style, v.token());
                    }
                }
                Part::Arg(v) => w.arg(out, style, v.token()),
            }
        }
        w.finish(out);
    }
}

/// A value token borrowed from wherever it lives: what [`Value`] holds, without owning it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Token<'a> {
    Str(&'a [u8]),
    /// A string with nothing to escape (ASCII letters, digits and `_.[]:`: a plug as
    /// Maya writes it, [`crate::binary`]'s canonical chunk plugs), written between quotes
    /// as it is: the bytes a [`Token::Str`] of it gives, without looking for escapes.
    Plain(&'a [u8]),
    Int(i64),
    Float(f64),
    Bool(bool),
    Word(&'a str),
    Raw(&'a [u8]),
    /// An f32 of a `.mb` as the double Maya's spelling of it reads back as, written from
    /// its digits ([`text::format_f32_maya_f64_into`]; `point`: a mesh's vertex or UV
    /// coordinate): the bytes a [`Token::Float`] of that double gives.
    F32 {
        value: f32,
        point: bool,
    },
}

impl Value {
    /// The value as a borrowed token.
    pub fn token(&self) -> Token<'_> {
        match self {
            Value::Str(s) => Token::Str(s),
            Value::Int(i) => Token::Int(*i),
            Value::Float(f) => Token::Float(*f),
            Value::Bool(b) => Token::Bool(*b),
            Value::Word(w) => Token::Word(w),
            Value::Raw(r) => Token::Raw(r),
        }
    }
}

impl Token<'_> {
    /// The owned value.
    pub fn to_value(self) -> Value {
        match self {
            Token::Str(s) | Token::Plain(s) => Value::Str(s.to_vec()),
            Token::Int(i) => Value::Int(i),
            Token::Float(f) => Value::Float(f),
            Token::Bool(b) => Value::Bool(b),
            Token::Word(w) => Value::Word(w.to_string()),
            Token::Raw(r) => Value::Raw(r.to_vec()),
            Token::F32 { value, point } => Value::Float(text::maya_f32_value(value, point)),
        }
    }
}

/// What the attribute argument of a setAttr says about the layout: it ends with an index,
/// and that index is a range.
#[derive(Debug, Clone, Copy, Default)]
struct AttrShape {
    indexed: bool,
    range: bool,
    /// An index anywhere in the plug (`.tg[0].tot`).
    any_index: bool,
}

impl AttrShape {
    fn of(attr: &[u8]) -> AttrShape {
        if !attr.ends_with(b"]") {
            return AttrShape {
                any_index: attr.contains(&b'['),
                ..AttrShape::default()
            };
        }
        let last_index = attr.rsplit(|&b| b == b'[').next().unwrap_or_default();
        AttrShape {
            indexed: true,
            range: last_index.contains(&b':'),
            any_index: true,
        }
    }

    fn double_space(self, sized: bool) -> bool {
        self.indexed && (!self.range || sized)
    }
}

/// The setAttr layout facts a `-type` gives: typed, ends with ` ;`, a string array.
#[derive(Debug, Clone, Copy, Default)]
struct Typing {
    typed: bool,
    spaced: bool,
    string_array: bool,
    /// A numeric compound (`double3`, `float2` ...).
    compound: bool,
}

impl Typing {
    fn of(type_name: Option<&[u8]>) -> Typing {
        Typing {
            typed: type_name.is_some(),
            spaced: type_name.is_some_and(spaced_terminator),
            string_array: type_name == Some(b"stringArray"),
            compound: type_name.is_some_and(numeric_compound_type),
        }
    }
}

/// The one statement writer: a statement written token by token straight into a byte
/// buffer, in Maya's style (wrapping, the two spaces after an untyped multi element, the
/// ` ;` of typed numeric values). [`Stmt::write_into`] drives it from a built statement;
/// writers that know their statement as they go (the setAttr renderer's
/// [`StmtSink`](crate::ascii::value::StmtSink) over bytes) drive it directly, with no
/// statement built. Flags that decide the layout (`-s`, `-type`) must then come before
/// the values, as Maya writes them.
#[derive(Debug)]
pub struct StmtWriter {
    command: Command,
    line: LineWriter,
    seen_positional: bool,
    /// Set from the whole statement ([`Stmt::write_into`]): the flags seen do not change it.
    preset: bool,
    typing: Typing,
    double_space: Option<bool>,
    sized: bool,
    attr: Option<AttrShape>,
    /// The flag being written, when it is `-type` and has no value yet.
    type_flag_open: bool,
}

impl StmtWriter {
    /// Starts a statement at the end of `out` (the command word).
    pub fn begin(out: &mut Vec<u8>, word: &str) -> StmtWriter {
        let command = Command::from_word(word.as_bytes());
        let line = LineWriter {
            line_start: out.len(),
            // The document indents node statements by one tab; count it for wrapping.
            indent: if command.acts_on_current_node() { 8 } else { 0 },
            doubled: false,
        };
        out.extend_from_slice(word.as_bytes());
        StmtWriter {
            command,
            line,
            seen_positional: false,
            preset: false,
            typing: Typing::default(),
            double_space: None,
            sized: false,
            attr: None,
            type_flag_open: false,
        }
    }

    fn preset(&mut self, type_name: Option<&[u8]>, double_space: bool) {
        self.preset = true;
        self.typing = Typing::of(type_name);
        self.double_space = Some(double_space);
    }

    /// One space between the plug and the values, whatever the statement's shape
    /// (Maya's `.ma` after a size statement of the element's multi, and before bools).
    pub fn single_space(&mut self) {
        self.double_space = Some(false);
    }

    /// Writes ` -name` (name without the dash); its values follow with [`Self::flag_value`].
    pub fn flag(&mut self, out: &mut Vec<u8>, name: &str) {
        let name = match name.as_bytes().first() {
            Some(b'-') => name.trim_start_matches('-'),
            _ => name,
        };
        out.extend_from_slice(b" -");
        out.extend_from_slice(name.as_bytes());
        self.type_flag_open = false;
        if !self.preset {
            match name {
                "s" | "size" => self.sized = true,
                "type" | "typ" if self.command == Command::SetAttr && !self.typing.typed => {
                    self.type_flag_open = true
                }
                _ => {}
            }
        }
    }

    /// Writes one value of the flag just written.
    pub fn flag_value(&mut self, out: &mut Vec<u8>, style: &Style, v: Token<'_>) {
        if std::mem::take(&mut self.type_flag_open) {
            let name = match v {
                Token::Str(s) | Token::Plain(s) => Some(std::borrow::Cow::Borrowed(s)),
                Token::Raw(r) => Some(text::unescape(r)),
                Token::Word(w) => Some(std::borrow::Cow::Borrowed(w.as_bytes())),
                _ => None,
            };
            if name.is_some() {
                self.typing = Typing::of(name.as_deref());
            }
        }
        self.line.value(out, style, v, self.command, true, false);
    }

    /// Writes a flag and its values.
    pub fn flag_with(&mut self, out: &mut Vec<u8>, style: &Style, name: &str, vs: &[Token<'_>]) {
        self.flag(out, name);
        for &v in vs {
            self.flag_value(out, style, v);
        }
    }

    /// Writes a positional argument.
    #[inline]
    pub fn arg(&mut self, out: &mut Vec<u8>, style: &Style, v: Token<'_>) {
        self.type_flag_open = false;
        if self.seen_positional && !self.line.doubled {
            let double = match self.double_space {
                Some(d) => d,
                None => {
                    self.command == Command::SetAttr
                        && !self.typing.typed
                        && self.attr.is_some_and(|a| a.double_space(self.sized))
                }
            };
            if double {
                out.push(b' ');
                self.line.doubled = true;
            }
        }
        if self.attr.is_none() {
            if let Token::Str(s) | Token::Plain(s) = v {
                self.attr = Some(AttrShape::of(s));
            }
        }
        // Maya never moves a string onto a continuation line, nor (as it writes a scene)
        // a value of an unindexed numeric compound.
        let wrappable = self.seen_positional
            && !matches!(v, Token::Str(_) | Token::Plain(_))
            && !(style.maya_layout
                && self.typing.compound
                && self.attr.is_some_and(|a| !a.any_index));
        self.line
            .value(out, style, v, self.command, false, wrappable);
        self.seen_positional = true;
    }

    /// Writes a positional argument with no space before it (a polyFaces body that
    /// starts with its line break, after the plug of a continuation chunk: Maya's
    /// `setAttr ".fc[500:999]"` ends there).
    pub fn arg_unspaced(&mut self, out: &mut Vec<u8>, style: &Style, v: Token<'_>) {
        let at = out.len();
        self.arg(out, style, v);
        if out.get(at) == Some(&b' ') && out.get(at + 1) == style.newline.first() {
            out.remove(at);
        }
    }

    /// Ends the statement (its terminator; no line break).
    pub fn finish(self, out: &mut Vec<u8>) {
        let spaced = match self.command {
            Command::SetAttr => self.typing.spaced,
            Command::Parent | Command::LockNode => true,
            _ => false,
        };
        if spaced {
            out.push(b' ');
            // Maya ends string arrays with two spaces (each element carries its own).
            if self.typing.string_array {
                out.push(b' ');
            }
        }
        out.push(b';');
    }
}

/// Tracks the current line while appending tokens, to wrap like Maya.
#[derive(Debug)]
struct LineWriter {
    line_start: usize,
    indent: usize,
    doubled: bool,
}

impl LineWriter {
    /// Appends a space and the value's token. Values may wrap after the first positional
    /// argument (the attribute), never before: a token that would pass the wrap column
    /// moves onto a `\t\t` continuation line.
    #[inline]
    fn value(
        &mut self,
        out: &mut Vec<u8>,
        style: &Style,
        v: Token<'_>,
        command: Command,
        in_flag: bool,
        wrappable: bool,
    ) {
        let at = out.len();
        let column = at - self.line_start + self.indent;
        out.push(b' ');
        // A multi-line rendering (a split string, raw text) carries its own line breaks.
        if render_into(v, command, in_flag, style, out) {
            if let Some(last_nl) = memchr::memrchr(b'\n', &out[at + 1..]) {
                self.line_start = at + 1 + last_nl + 1;
                self.indent = 0;
                return;
            }
        }
        let token_len = out.len() - at - 1;
        if wrappable && column + token_len + 1 > style.wrap_column {
            // The token moves onto a continuation line: the line break goes before it.
            let brk = style.newline.len() + 2;
            let end = out.len();
            out.resize(end + brk, b'\t');
            out.copy_within(at..end, at + brk);
            out[at..at + style.newline.len()].copy_from_slice(&style.newline);
            out[at + style.newline.len()..at + brk].fill(b'\t');
            self.line_start = at + brk;
            self.indent = 16;
        }
    }
}

/// Appends a value's token text; true when that text may hold a line break (a string split
/// into pieces, raw text), false when it cannot (numbers, booleans, a string quoted on its
/// line: its line breaks are escaped).
fn render_into(
    v: Token<'_>,
    command: Command,
    in_flag: bool,
    style: &Style,
    out: &mut Vec<u8>,
) -> bool {
    match v {
        Token::Str(s) => return quote_long(s, style, out),
        Token::Plain(s) => {
            out.push(b'"');
            out.extend_from_slice(s);
            out.push(b'"');
        }
        Token::Int(i) => out.extend_from_slice(itoa::Buffer::new().format(i).as_bytes()),
        Token::Float(f) => style.doubles.write(f, out),
        Token::F32 { value, point } => text::format_f32_maya_f64_into(value, point, out),
        Token::Bool(b) => out.extend_from_slice(match (command, in_flag, b) {
            (Command::SetAttr, false, true) => b"yes",
            (Command::SetAttr, false, false) => b"no",
            (Command::SetAttr, true, true) => b"on",
            (Command::SetAttr, true, false) => b"off",
            (_, _, true) => b"true",
            (_, _, false) => b"false",
        }),
        Token::Word(w) => {
            out.extend_from_slice(w.as_bytes());
            return true;
        }
        Token::Raw(r) => {
            out.extend_from_slice(r);
            return true;
        }
    }
    false
}

/// Quotes a string; one longer than the style's piece size becomes `(\n\t\t"a"\n\t\t+ "b")`
/// with pieces ending after a newline where possible, as Maya writes script nodes. True when
/// the text may hold a line break: split, or quoted in a double-byte code page (whose
/// characters are copied as they are).
fn quote_long(s: &[u8], style: &Style, out: &mut Vec<u8>) -> bool {
    // Maya cuts only after newlines: a long string without one stays on one line.
    if s.len() <= style.string_piece || piece_end(s, style.string_piece) == s.len() {
        text::quote_into_in(s, out, style.code_page);
        return style.code_page.is_double_byte();
    }
    out.push(b'(');
    let mut rest = s;
    let mut first = true;
    while !rest.is_empty() {
        let cut = piece_end(rest, style.string_piece);
        out.extend_from_slice(&style.newline);
        out.extend_from_slice(if first { b"\t\t" } else { b"\t\t+ " });
        text::quote_into_in(&rest[..cut], out, style.code_page);
        rest = &rest[cut..];
        first = false;
    }
    out.push(b')');
    true
}

/// Where the next piece of a long string ends: after the first newline at or past `size`
/// bytes, else at the end (Maya cuts only after newlines: in the corpus every piece of
/// every split string ends with one, however far past 1000 bytes it comes). A newline is
/// never the trail byte of a double-byte character, so no code page is split either.
fn piece_end(s: &[u8], size: usize) -> usize {
    if s.len() <= size {
        return s.len();
    }
    match memchr::memchr(b'\n', &s[size..]) {
        Some(i) => size + i + 1,
        None => s.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text_of(s: &Stmt) -> String {
        String::from_utf8(s.to_bytes(&Style::default())).unwrap()
    }

    #[test]
    #[allow(clippy::excessive_precision)]
    fn writes_like_maya() {
        let s = Stmt::new("setAttr")
            .arg(".t")
            .flag("type", ["double3"])
            .args([0.0, 1000.1, -4.2066309562858749e-16]);
        assert_eq!(
            text_of(&s),
            "setAttr \".t\" -type \"double3\" 0 1000.1 -4.206630956285875e-16 ;"
        );
        let s = Stmt::new("setAttr").flag("k", [false]).arg(".v").arg(false);
        assert_eq!(text_of(&s), "setAttr -k off \".v\" no;");
        let s = Stmt::new("setAttr")
            .arg(".imn")
            .flag("type", ["string"])
            .arg("say \"hi\"\n");
        assert_eq!(
            text_of(&s),
            "setAttr \".imn\" -type \"string\" \"say \\\"hi\\\"\\n\";"
        );
        let s = Stmt::new("addAttr").flag("ci", [true]).flag("sn", ["a"]);
        assert_eq!(text_of(&s), "addAttr -ci true -sn \"a\";");
        let s = Stmt::new("connectAttr").arg("a.o").arg("b.i").switch("na");
        assert_eq!(text_of(&s), "connectAttr \"a.o\" \"b.i\" -na;");
        let s = Stmt::new("parent").switch("s").arg("|a").arg("b");
        assert_eq!(text_of(&s), "parent -s \"|a\" \"b\" ;");
    }

    #[test]
    fn wraps_long_value_lists_and_splits_long_strings() {
        let values: Vec<Value> = (0..60).map(|i| Value::Float(i as f64 * 0.125)).collect();
        let s = Stmt::new("setAttr").arg(".vt[0:19]").args(values);
        let t = text_of(&s);
        assert!(t.contains("\n\t\t "), "{t}");
        for line in t.split('\n') {
            assert!(line.len() <= 100, "{line}");
        }
        let script: String = (0..300).map(|i| format!("print {i};\n")).collect();
        let s = Stmt::new("setAttr")
            .arg(".b")
            .flag("type", ["string"])
            .arg(script.as_str());
        let t = text_of(&s);
        assert!(
            t.starts_with("setAttr \".b\" -type \"string\" (\n\t\t\"print 0;\\n"),
            "{t}"
        );
        assert!(t.contains("\\n\"\n\t\t+ \"print"));
        assert!(t.ends_with("\");"));
        // The pieces join back to the value.
        let p = super::super::parse::parse(t.as_bytes()).unwrap();
        assert_eq!(&*p.args[1].bytes(), script.as_bytes());
    }

    #[test]
    fn strings_stay_on_their_line() {
        // A path past the wrap column: Maya writes it on the setAttr's own line.
        let path = format!(
            "/studio/projects/{}/sourceimages/plate.exr",
            "shot".repeat(30)
        );
        let s = Stmt::new("setAttr")
            .arg(".ftn")
            .flag("type", ["string"])
            .arg(path.as_str());
        let t = text_of(&s);
        assert_eq!(t, format!("setAttr \".ftn\" -type \"string\" \"{path}\";"));
        // A long string without a newline stays on the statement's line, as Maya writes
        // it (every such line in the corpus; Maya cuts only after newlines).
        let long = "x".repeat(2500);
        let s = Stmt::new("setAttr")
            .arg(".nts")
            .flag("type", ["string"])
            .arg(long.as_str());
        let t = text_of(&s);
        assert_eq!(t, format!("setAttr \".nts\" -type \"string\" \"{long}\";"));
        // String arrays do not wrap either.
        let names: Vec<Value> = (0..30)
            .map(|i| Value::Str(format!("name{i}").into_bytes()))
            .collect();
        let s = Stmt::new("setAttr")
            .arg(".otfna")
            .flag("type", ["stringArray"])
            .arg(Value::Int(30))
            .args(names);
        assert!(!text_of(&s).contains('\n'));
    }
}
