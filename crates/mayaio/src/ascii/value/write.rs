//! Values back to setAttr statements, in Maya's style: flags in Maya's order (`-s -ch -av
//! -l -k -cb`), `-type` where Maya writes it, numbers with the shortest digits that read
//! back the same, geometry laid out one record per `\t\t` line, and big element ranges
//! split into chunks of about 500 numbers (166 float3 elements, 250 float2 ...) with `-s`
//! and `-type` on the first chunk only, as Maya writes them.

use super::{ColumnKind, Elements, Numbers, PlugPath, SetAttr, Value};
use crate::ascii::format::{Part, Stmt, StmtWriter, Style, Token};
use crate::ascii::text;
use crate::value::data::{NurbsCurve, PolyFaces};
use crate::value::refedits::{EditArg, RefEdit};

/// Flags and layout for [`set_attr_stmts`].
#[derive(Debug, Clone, Default)]
pub struct WriteOptions {
    /// `-s`: written on the first statement.
    pub size: Option<u64>,
    pub keyable: Option<bool>,
    pub lock: Option<bool>,
    pub channel_box: Option<bool>,
    pub altered: bool,
    /// `-ch` for polyFaces (computed from the faces when `None`).
    pub capacity_hint: Option<u64>,
    /// Numbers per chunk of an element range (0: Maya's 500).
    pub chunk_values: usize,
    /// Faces per polyFaces chunk (0: Maya's 500).
    pub chunk_faces: usize,
    /// Write `-type` on numeric element ranges even when the value was read untyped.
    pub force_type: bool,
    /// polyFaces split into several statements: `-ch` is on a size statement written
    /// before them (`setAttr -s 1877 -ch 7420 ".fc"`, as Maya does), not on each chunk,
    /// and `-type "polyFaces"` only on the first (`.fc[500:999]` has none, as in Maya's).
    pub capacity_on_size: bool,
    /// One space between an untyped multi element and its values where the statement
    /// writer would put two (see [`StmtSink::single_space`]): Maya's `.ma` writes one
    /// after a size statement of the element's multi (`setAttr -s 2 ".wl[0].w";` then
    /// `setAttr ".wl[0].w[2]" 0.56;`) and before bools (`setAttr -s 22 ".g[0:21]" yes
    /// no`). Set by the `.mb` converter only.
    pub single_space: bool,
}

impl WriteOptions {
    /// The flags of a decoded statement (to write its value back changed).
    pub fn from_set_attr(s: &SetAttr) -> WriteOptions {
        WriteOptions {
            size: s.size,
            keyable: s.keyable,
            lock: s.lock,
            channel_box: s.channel_box,
            altered: s.altered,
            capacity_hint: None,
            ..WriteOptions::default()
        }
    }
}

impl SetAttr {
    /// This statement again (flags, plug, value) in Maya's style.
    pub fn to_stmts(&self, style: &Style) -> Vec<Stmt> {
        let mut out = Vec::new();
        self.write_into(&mut out, style);
        out
    }

    /// [`Self::to_stmts`] sent to `sink`.
    pub fn write_into<S: StmtSink + ?Sized>(&self, sink: &mut S, style: &Style) {
        let opts = WriteOptions::from_set_attr(self);
        let plug = self.plug.to_string();
        match &self.value {
            Some(v) => set_attr_into(sink, &self.plug, &plug, v, &opts, style),
            None => {
                head(
                    sink,
                    Token::Str(plug.as_bytes()),
                    &opts,
                    true,
                    self.capacity_hint,
                );
                sink.end();
            }
        }
    }
}

impl Value {
    /// The setAttr statement(s) that set `plug` to this value.
    pub fn to_stmt(&self, plug: &PlugPath, style: &Style) -> Vec<Stmt> {
        set_attr_stmts(plug, self, &WriteOptions::default(), style)
    }
}

/// Where the setAttr renderer sends its statements, token by token: built as [`Stmt`]s
/// (`Vec<Stmt>`), or written straight into `.ma` bytes ([`ByteSink`]) through the one
/// statement writer, with nothing built in between.
pub trait StmtSink {
    /// Starts a statement.
    fn begin(&mut self, word: &str);
    /// A flag (name without the dash) and its values.
    fn flag(&mut self, name: &str, args: &[Token<'_>]);
    /// A positional argument.
    fn arg(&mut self, v: Token<'_>);
    /// Ends the statement.
    fn end(&mut self);
    /// False for a sink that only counts statements: the renderer then skips making the
    /// values' text (a polyFaces body, a chunk's plug), with the same statements and split.
    fn tokens(&self) -> bool {
        true
    }
    /// The statement begun has one space between its plug and its values, whatever the
    /// writer's own rule (sinks that keep no layout ignore it).
    fn single_space(&mut self) {}
    /// A positional argument written with no space before it (a polyFaces body that
    /// starts with its own line break); sinks that keep no layout take it as any.
    fn arg_unspaced(&mut self, v: Token<'_>) {
        self.arg(v);
    }
}

impl StmtSink for Vec<Stmt> {
    fn begin(&mut self, word: &str) {
        self.push(Stmt::new(word));
    }

    fn flag(&mut self, name: &str, args: &[Token<'_>]) {
        if let Some(s) = self.last_mut() {
            s.parts.push(Part::Flag(
                name.trim_start_matches('-').to_string(),
                args.iter().map(|a| a.to_value()).collect(),
            ));
        }
    }

    fn arg(&mut self, v: Token<'_>) {
        if let Some(s) = self.last_mut() {
            s.parts.push(Part::Arg(v.to_value()));
        }
    }

    fn end(&mut self) {}
}

/// Statements written into `.ma` bytes as they are rendered, each after `indent` and
/// followed by a line break (a node member: `indent` is a tab).
pub struct ByteSink<'o, 's> {
    pub out: &'o mut Vec<u8>,
    pub style: &'s Style,
    pub indent: &'static [u8],
    writer: Option<StmtWriter>,
    drain: Option<Drain<'o>>,
}

/// Where a [`ByteSink`] hands its bytes on between statements once it holds `at` bytes or
/// more (`to`: given the buffer, it takes what it writes), so a long value (a mesh's
/// thousands of statements) is never held whole.
pub struct Drain<'o> {
    pub at: usize,
    pub to: &'o mut DrainFn<'o>,
}

/// What a [`Drain`] hands the bytes to.
pub type DrainFn<'o> = dyn FnMut(&mut Vec<u8>) + 'o;

impl<'o, 's> ByteSink<'o, 's> {
    pub fn new(out: &'o mut Vec<u8>, style: &'s Style, indent: &'static [u8]) -> Self {
        ByteSink {
            out,
            style,
            indent,
            writer: None,
            drain: None,
        }
    }

    /// [`Self::new`], handing the bytes on to `drain` between statements.
    pub fn draining(mut self, drain: Option<Drain<'o>>) -> Self {
        self.drain = drain;
        self
    }
}

impl StmtSink for ByteSink<'_, '_> {
    fn begin(&mut self, word: &str) {
        self.end();
        if let Some(d) = &mut self.drain {
            if self.out.len() >= d.at {
                (d.to)(self.out);
            }
        }
        // A tab or nothing: pushed, not copied.
        for &b in self.indent {
            self.out.push(b);
        }
        self.writer = Some(StmtWriter::begin(self.out, word));
    }

    fn flag(&mut self, name: &str, args: &[Token<'_>]) {
        if let Some(w) = &mut self.writer {
            w.flag_with(self.out, self.style, name, args);
        }
    }

    fn arg(&mut self, v: Token<'_>) {
        if let Some(w) = &mut self.writer {
            w.arg(self.out, self.style, v);
        }
    }

    fn end(&mut self) {
        if let Some(w) = self.writer.take() {
            w.finish(self.out);
            self.out.extend_from_slice(&self.style.newline);
        }
    }

    fn single_space(&mut self) {
        if let Some(w) = &mut self.writer {
            w.single_space();
        }
    }

    fn arg_unspaced(&mut self, v: Token<'_>) {
        if let Some(w) = &mut self.writer {
            w.arg_unspaced(self.out, self.style, v);
        }
    }
}

/// Starts a setAttr of `plug` (its text's token) with its flags in Maya's order.
fn head<S: StmtSink + ?Sized>(
    sink: &mut S,
    plug: Token<'_>,
    opts: &WriteOptions,
    first: bool,
    capacity: Option<u64>,
) {
    sink.begin("setAttr");
    if first {
        if let Some(n) = opts.size {
            sink.flag("s", &[Token::Int(n as i64)]);
        }
    }
    if let Some(ch) = capacity {
        sink.flag("ch", &[Token::Int(ch as i64)]);
    }
    if opts.altered {
        sink.flag("av", &[]);
    }
    if let Some(l) = opts.lock {
        sink.flag("l", &[Token::Bool(l)]);
    }
    if let Some(k) = opts.keyable {
        sink.flag("k", &[Token::Bool(k)]);
    }
    if let Some(cb) = opts.channel_box {
        sink.flag("cb", &[Token::Bool(cb)]);
    }
    if opts.single_space {
        sink.single_space();
    }
    sink.arg(plug);
}

/// [`head`] and `-type t`.
fn typed_head<S: StmtSink + ?Sized>(sink: &mut S, plug: Token<'_>, opts: &WriteOptions, t: &str) {
    head(sink, plug, opts, true, None);
    sink.flag("type", &[Token::Str(t.as_bytes())]);
}

fn num(v: f64) -> Token<'static> {
    Token::Float(v)
}

fn args<'a, S: StmtSink + ?Sized>(sink: &mut S, vs: impl IntoIterator<Item = Token<'a>>) {
    for v in vs {
        sink.arg(v);
    }
}

/// A number of curve, surface or mesh data ([`crate::ascii::format::Doubles::data`]).
fn push_f64(out: &mut Vec<u8>, v: f64, style: &Style) {
    style.doubles.data().write(v, out);
}

/// Appends numbers separated by spaces, wrapping onto `\t\t` lines past ~100 columns.
fn push_numbers(out: &mut Vec<u8>, values: impl IntoIterator<Item = f64>, style: &Style) {
    let mut line_len = 16;
    for v in values {
        let before = out.len();
        out.push(b' ');
        push_f64(out, v, style);
        line_len += out.len() - before;
        if line_len > style.wrap_column {
            // Move the number just written onto a new continuation line.
            let token: Vec<u8> = out[before + 1..].to_vec();
            out.truncate(before);
            out.extend_from_slice(&style.newline);
            out.extend_from_slice(b"\t\t ");
            out.extend_from_slice(&token);
            line_len = 17 + token.len();
        }
    }
}

fn nl(out: &mut Vec<u8>, style: &Style) {
    out.extend_from_slice(&style.newline);
    out.extend_from_slice(b"\t\t");
}

fn yes_no(b: bool) -> &'static [u8] {
    if b {
        b"yes"
    } else {
        b"no"
    }
}

fn curve_text(out: &mut Vec<u8>, c: &NurbsCurve, style: &Style) {
    nl(out, style);
    out.extend_from_slice(format!("{} {} {} ", c.degree, c.spans, c.form).as_bytes());
    out.extend_from_slice(yes_no(c.rational));
    out.extend_from_slice(format!(" {}", c.dimension).as_bytes());
    nl(out, style);
    out.extend_from_slice(c.knots.len().to_string().as_bytes());
    push_numbers(out, c.knots.iter().copied(), style);
    nl(out, style);
    out.extend_from_slice(c.cv_count().to_string().as_bytes());
    for cv in c.cvs.chunks(c.stride().max(1)) {
        nl(out, style);
        for (i, &v) in cv.iter().enumerate() {
            if i > 0 {
                out.push(b' ');
            }
            push_f64(out, v, style);
        }
    }
    nl(out, style);
}

fn poly_faces_text(p: &PolyFaces, faces: std::ops::Range<usize>, style: &Style) -> (Vec<u8>, u64) {
    let mut out = Vec::new();
    let mut capacity = 0u64;
    let mut itoa = itoa::Buffer::new();
    let mut ids = |out: &mut Vec<u8>, v: &[i32]| {
        out.extend_from_slice(itoa.format(v.len()).as_bytes());
        for &x in v {
            out.push(b' ');
            out.extend_from_slice(itoa.format(x).as_bytes());
        }
    };
    for f in faces {
        for (k, l) in p.face_loops(f).enumerate() {
            let edges = p.loop_edges(l);
            capacity += edges.len() as u64;
            nl(&mut out, style);
            out.extend_from_slice(if k == 0 { b"f " } else { b"h " });
            ids(&mut out, edges);
            let (a, b) = (p.loop_starts[l] as usize, p.loop_starts[l + 1] as usize);
            let sets = p.uv_sets.iter().map(|(set, v)| (&b"mu"[..], Some(*set), v));
            let colors = p
                .color_sets
                .iter()
                .map(|(set, v)| (&b"mc"[..], Some(*set), v));
            let face_colors = p.face_colors.iter().map(|v| (&b"fc"[..], None, v));
            for (word, set, v) in sets.chain(colors).chain(face_colors) {
                if let Some(slice) = v.get(a..b) {
                    if slice.iter().all(|&x| x >= 0) && !slice.is_empty() {
                        nl(&mut out, style);
                        out.extend_from_slice(word);
                        out.push(b' ');
                        if let Some(set) = set {
                            out.extend_from_slice(itoa::Buffer::new().format(set).as_bytes());
                            out.push(b' ');
                        }
                        ids(&mut out, slice);
                    }
                }
            }
        }
    }
    (out, capacity)
}

fn quoted(out: &mut Vec<u8>, bytes: &[u8]) {
    text::quote_into(bytes, out);
}

fn edit_text(out: &mut Vec<u8>, e: &RefEdit, style: &Style) {
    nl(out, style);
    out.extend_from_slice(e.kind.code().to_string().as_bytes());
    for a in &e.args {
        out.push(b' ');
        match a {
            EditArg::Text { text: t, .. } => quoted(out, &t.bytes),
            EditArg::Int { value, .. } => out.extend_from_slice(value.to_string().as_bytes()),
        }
    }
}

fn element_args<S: StmtSink + ?Sized>(sink: &mut S, e: &Elements, range: std::ops::Range<usize>) {
    for i in range {
        for k in 0..e.width {
            let idx = i * e.width + k;
            let kind = e.columns.get(k).map_or(ColumnKind::Float, |c| c.kind);
            let v = match &e.data {
                Numbers::Int(d) => d.get(idx).map(|&x| x as f64).unwrap_or(0.0),
                Numbers::Float(d) => d.get(idx).copied().unwrap_or(0.0),
            };
            sink.arg(match kind {
                ColumnKind::Bool => Token::Bool(v != 0.0),
                ColumnKind::Int | ColumnKind::Enum => Token::Int(v as i64),
                ColumnKind::Float => num(v),
            });
        }
    }
}

/// The statement(s) setting `plug` to `value`.
pub fn set_attr_stmts(
    plug: &PlugPath,
    value: &Value,
    opts: &WriteOptions,
    style: &Style,
) -> Vec<Stmt> {
    let mut out = Vec::new();
    set_attr_into(&mut out, plug, &plug.to_string(), value, opts, style);
    out
}

/// [`set_attr_stmts`] sent to `sink` (`plug_text` is `plug` as text, `plug.to_string()`):
/// the one setAttr renderer.
pub fn set_attr_into<S: StmtSink + ?Sized>(
    sink: &mut S,
    plug: &PlugPath,
    plug_text: &str,
    value: &Value,
    opts: &WriteOptions,
    style: &Style,
) {
    set_attr_token_into(
        sink,
        plug,
        Token::Str(plug_text.as_bytes()),
        value,
        opts,
        style,
    )
}

/// Whether [`set_attr_into`] reads `plug`'s path for `value` (its element ranges and
/// chunks); for every other value only the plug's text is written.
pub fn reads_plug_path(value: &Value) -> bool {
    matches!(
        value,
        Value::List(_) | Value::PolyFaces(_) | Value::Elements(_)
    )
}

/// [`set_attr_into`] with the plug's text as a token ([`Token::Plain`] for a plug known
/// to need no escapes: the chunk's own text of a `.mb`).
pub fn set_attr_token_into<S: StmtSink + ?Sized>(
    sink: &mut S,
    plug: &PlugPath,
    plug_text: Token<'_>,
    value: &Value,
    opts: &WriteOptions,
    style: &Style,
) {
    let p = plug_text;
    let raw = |sink: &mut S, t: &str, body: &[u8]| {
        typed_head(sink, p, opts, t);
        sink.arg(Token::Raw(body));
        sink.end();
    };
    match value {
        Value::Bool(b) => {
            head(sink, p, opts, true, None);
            sink.arg(Token::Bool(*b));
        }
        Value::Int(i) => {
            head(sink, p, opts, true, None);
            sink.arg(Token::Int(*i));
        }
        Value::Float { value, .. } => {
            head(sink, p, opts, true, None);
            sink.arg(num(*value));
        }
        Value::Enum(e) => {
            head(sink, p, opts, true, None);
            sink.arg(Token::Int(e.index));
        }
        Value::Untyped(v) => {
            head(sink, p, opts, true, None);
            args(sink, v.iter().map(|&x| num(x)));
        }
        Value::String(t) => {
            typed_head(sink, p, opts, "string");
            sink.arg(Token::Str(&t.bytes));
        }
        Value::Numeric(n) => {
            typed_head(sink, p, opts, n.kind.name());
            let int = n.kind.is_int();
            args(
                sink,
                n.as_slice()
                    .iter()
                    .map(|&x| if int { Token::Int(x as i64) } else { num(x) }),
            );
        }
        Value::Matrix(m) => {
            typed_head(sink, p, opts, "matrix");
            args(sink, m.iter().map(|&x| num(x)));
        }
        Value::Xform(x) => {
            let v = x.to_values();
            typed_head(sink, p, opts, "matrix");
            sink.arg(Token::Str(b"xform"));
            for (i, &n) in v.iter().enumerate() {
                sink.arg(match i {
                    6 => Token::Int(n as i64),
                    36 => Token::Bool(n != 0.0),
                    _ => num(n),
                });
            }
        }
        Value::Int32Array(v) => {
            typed_head(sink, p, opts, "Int32Array");
            sink.arg(Token::Int(v.len() as i64));
            args(sink, v.iter().map(|&x| Token::Int(x as i64)));
        }
        Value::Int64Array(v) => {
            typed_head(sink, p, opts, "Int64Array");
            sink.arg(Token::Int(v.len() as i64));
            args(sink, v.iter().map(|&x| Token::Int(x)));
        }
        Value::DoubleArray(v) => {
            typed_head(sink, p, opts, "doubleArray");
            sink.arg(Token::Int(v.len() as i64));
            args(sink, v.iter().map(|&x| num(x)));
        }
        Value::FloatArray(v) => {
            typed_head(sink, p, opts, "floatArray");
            sink.arg(Token::Int(v.len() as i64));
            args(sink, v.iter().map(|&x| num(x as f64)));
        }
        Value::PointArray(v) | Value::VectorArray(v) | Value::MatrixArray(v) => {
            let per = match value {
                Value::PointArray(_) => 4,
                Value::VectorArray(_) => 3,
                _ => 16,
            };
            typed_head(sink, p, opts, value.type_name());
            sink.arg(Token::Int((v.len() / per) as i64));
            args(sink, v.iter().map(|&x| num(x)));
        }
        Value::StringArray(v) => {
            typed_head(sink, p, opts, "stringArray");
            sink.arg(Token::Int(v.len() as i64));
            args(sink, v.iter().map(|t| Token::Str(&t.bytes)));
        }
        Value::ComponentList(c) => {
            typed_head(sink, p, opts, "componentList");
            sink.arg(Token::Int(c.components.len() as i64));
            args(
                sink,
                c.components.iter().map(|x| Token::Str(x.text.as_bytes())),
            );
        }
        Value::AttributeAlias(a) => {
            let mut body = vec![b'{'];
            for (i, (alias, attr)) in a.pairs.iter().enumerate() {
                if i > 0 {
                    body.push(b',');
                }
                quoted(&mut body, &alias.bytes);
                body.push(b',');
                quoted(&mut body, &attr.bytes);
            }
            body.push(b'}');
            return raw(sink, "attributeAlias", &body);
        }
        Value::NurbsCurve(c) => {
            let mut body = Vec::new();
            curve_text(&mut body, c, style);
            return raw(sink, "nurbsCurve", &body);
        }
        Value::NurbsSurface(s) => {
            let mut b = Vec::new();
            nl(&mut b, style);
            b.extend_from_slice(
                format!("{} {} {} {} ", s.u_degree, s.v_degree, s.u_form, s.v_form).as_bytes(),
            );
            b.extend_from_slice(yes_no(s.rational));
            b.push(b' ');
            for knots in [&s.u_knots, &s.v_knots] {
                nl(&mut b, style);
                b.extend_from_slice(knots.len().to_string().as_bytes());
                push_numbers(&mut b, knots.iter().copied(), style);
            }
            nl(&mut b, style);
            match s.trim {
                Some(true) => b.extend_from_slice(b"\"TRIM\""),
                Some(false) => b.extend_from_slice(b"\"NOTRIM\""),
                None => {}
            }
            nl(&mut b, style);
            b.extend_from_slice(s.cv_count().to_string().as_bytes());
            for cv in s.cvs.chunks(s.stride()) {
                nl(&mut b, style);
                for (i, &v) in cv.iter().enumerate() {
                    if i > 0 {
                        b.push(b' ');
                    }
                    push_f64(&mut b, v, style);
                }
            }
            nl(&mut b, style);
            nl(&mut b, style);
            return raw(sink, "nurbsSurface", &b);
        }
        Value::NurbsTrimface(t) => {
            let mut b = Vec::new();
            b.extend_from_slice(yes_no(t.flip_normal));
            b.extend_from_slice(format!(" {}", t.boundaries.len()).as_bytes());
            for bd in &t.boundaries {
                nl(&mut b, style);
                b.extend_from_slice(format!("{} {}", bd.kind, bd.edges.len()).as_bytes());
                nl(&mut b, style);
                for f in &bd.edge_flags {
                    b.extend_from_slice(format!("{f} ").as_bytes());
                }
                for e in &bd.edges {
                    nl(&mut b, style);
                    b.extend_from_slice(e.curves.len().to_string().as_bytes());
                    for c in &e.curves {
                        curve_text(&mut b, c, style);
                    }
                    nl(&mut b, style);
                    push_f64(&mut b, e.tolerance, style);
                    b.extend_from_slice(format!(" {} {}", e.reversed, e.continuity).as_bytes());
                    nl(&mut b, style);
                    b.extend_from_slice(e.param_curves.len().to_string().as_bytes());
                    for c in &e.param_curves {
                        curve_text(&mut b, c, style);
                    }
                    nl(&mut b, style);
                    push_f64(&mut b, e.tail[0], style);
                    b.push(b' ');
                    push_f64(&mut b, e.tail[1], style);
                }
            }
            nl(&mut b, style);
            return raw(sink, "nurbsTrimface", &b);
        }
        Value::Mesh(m) => {
            let mut b = Vec::new();
            let section = |b: &mut Vec<u8>, name: &str, per: usize, v: &[f64]| {
                nl(b, style);
                b.extend_from_slice(format!("\"{name}\" {}", v.len() / per).as_bytes());
                push_numbers(b, v.iter().copied(), style);
            };
            section(&mut b, "v", 3, &m.vertices);
            section(&mut b, "vn", 3, &m.normals);
            if !m.uvs.is_empty() {
                section(&mut b, "vt", 2, &m.uvs);
            }
            nl(&mut b, style);
            b.extend_from_slice(format!("\"e\" {}", m.edge_smooth.len()).as_bytes());
            for (i, pair) in m.edges.chunks(2).enumerate() {
                nl(&mut b, style);
                let smooth = m.edge_smooth.get(i).copied().unwrap_or(false);
                b.extend_from_slice(
                    format!(
                        "{} {} \"{}\"",
                        pair.first().unwrap_or(&0),
                        pair.get(1).unwrap_or(&0),
                        if smooth { "smooth" } else { "hard" }
                    )
                    .as_bytes(),
                );
            }
            if let Some(f) = &m.faces {
                b.extend(poly_faces_text(f, 0..f.face_count(), style).0);
            }
            return raw(sink, "mesh", &b);
        }
        Value::Lattice(l) => {
            typed_head(sink, p, opts, "lattice");
            args(sink, l.divisions.iter().map(|&d| Token::Int(d as i64)));
            sink.arg(Token::Int((l.points.len() / 3) as i64));
            args(sink, l.points.iter().map(|&x| num(x)));
        }
        Value::DataPolyComponent(d) => {
            typed_head(sink, p, opts, "dataPolyComponent");
            sink.arg(Token::Word(&d.format));
            sink.arg(Token::Word(&d.component));
            sink.arg(Token::Int(d.indices.len() as i64));
            for (i, v) in d.indices.iter().zip(&d.values) {
                sink.arg(Token::Int(*i));
                sink.arg(num(*v));
            }
        }
        Value::ReferenceEdits(r) => {
            let mut b = Vec::new();
            nl(&mut b, style);
            quoted(&mut b, &r.owner.bytes);
            for sec in &r.sections {
                nl(&mut b, style);
                quoted(&mut b, &sec.reference_node.bytes);
                b.extend_from_slice(format!(" {}", sec.edits.len()).as_bytes());
                for e in &sec.edits {
                    edit_text(&mut b, e, style);
                }
            }
            return raw(sink, "dataReferenceEdits", &b);
        }
        Value::SceneEdits(s) => {
            let mut b = Vec::new();
            nl(&mut b, style);
            quoted(&mut b, &s.manager.bytes);
            nl(&mut b, style);
            b.extend_from_slice(s.assemblies.len().to_string().as_bytes());
            for a in &s.assemblies {
                nl(&mut b, style);
                quoted(&mut b, &a.bytes);
            }
            nl(&mut b, style);
            b.extend_from_slice(s.edits.len().to_string().as_bytes());
            for e in &s.edits {
                let mut one_edit = Vec::new();
                edit_text(&mut one_edit, &e.edit, style);
                nl(&mut b, style);
                b.extend_from_slice(format!("{} {} ", e.flags, e.assembly).as_bytes());
                // Drop the record's own line break.
                let skip = style.newline.len() + 2;
                b.extend_from_slice(one_edit.get(skip..).unwrap_or_default());
            }
            return raw(sink, "sceneEdits", &b);
        }
        Value::Sphere(r) => {
            typed_head(sink, p, opts, "sphere");
            sink.arg(num(*r));
        }
        Value::Cone { angle, cap } => {
            typed_head(sink, p, opts, "cone");
            args(sink, [num(*angle), num(*cap)]);
        }
        Value::ReflectanceRgb(c) | Value::SpectrumRgb(c) => {
            typed_head(sink, p, opts, value.type_name());
            args(sink, c.iter().map(|&x| num(x)));
        }
        Value::Opaque(o) => {
            head(sink, p, opts, true, None);
            if !o.type_name.is_empty() {
                sink.flag("type", &[Token::Str(o.type_name.as_bytes())]);
            }
            if !o.raw.is_empty() {
                sink.arg(Token::Raw(&o.raw));
            }
        }
        Value::List(items) => {
            head(sink, p, opts, true, None);
            if let Some(first) = items.first() {
                sink.flag("type", &[Token::Str(first.type_name().as_bytes())]);
            }
            for it in items {
                let sub = set_attr_stmts(plug, it, &WriteOptions::default(), style);
                for st in &sub {
                    // Every part after the plug (the first positional argument) but -type.
                    let mut seen_plug = false;
                    for part in &st.parts {
                        match part {
                            Part::Arg(a) if seen_plug => sink.arg(a.token()),
                            Part::Arg(_) => seen_plug = true,
                            Part::Flag(..) => {}
                        }
                    }
                }
            }
        }
        Value::Sparse(sp) => {
            head(sink, p, opts, true, None);
            let mut k = 0usize;
            for &n in &sp.counts {
                sink.arg(Token::Int(n as i64));
                for _ in 0..n {
                    sink.arg(Token::Int(sp.indices.get(k).copied().unwrap_or(0) as i64));
                    for w in 0..sp.width {
                        sink.arg(num(sp.values.get(k * sp.width + w).copied().unwrap_or(0.0)));
                    }
                    k += 1;
                }
            }
        }
        Value::PolyFaces(f) => return poly_faces_stmts(sink, plug, f, opts, style),
        Value::Elements(e) => return element_stmts(sink, plug, e, opts),
    }
    sink.end();
}

fn chunk_plug(plug: &PlugPath, first: u64, last: u64) -> String {
    plug.with_last_index(
        if first == last && !plug.last_index().is_some_and(|i| i.is_range()) {
            super::Index::Single(first)
        } else {
            super::Index::Range(first, last)
        },
    )
    .to_string()
}

fn poly_faces_stmts<S: StmtSink + ?Sized>(
    sink: &mut S,
    plug: &PlugPath,
    f: &PolyFaces,
    opts: &WriteOptions,
    style: &Style,
) {
    let per = if opts.chunk_faces == 0 {
        500
    } else {
        opts.chunk_faces
    };
    let n = f.face_count();
    let base = plug
        .last_index()
        .and_then(|i| i.bounds())
        .map_or(0, |b| b.0);
    let mut first = true;
    let mut start = 0;
    loop {
        let end = (start + per).min(n);
        let (body, capacity) = if sink.tokens() {
            poly_faces_text(f, start..end, style)
        } else {
            (Vec::new(), 0)
        };
        let p = if !sink.tokens() {
            String::new()
        } else if n <= per && plug.last_index().is_some() {
            plug.to_string()
        } else {
            chunk_plug(
                plug,
                base + start as u64,
                base + end.max(start + 1) as u64 - 1,
            )
        };
        let ch = opts.capacity_hint.filter(|_| n <= per).unwrap_or(capacity);
        let ch = Some(ch).filter(|_| n <= per || !opts.capacity_on_size);
        head(sink, Token::Str(p.as_bytes()), opts, first, ch);
        // Maya's own split (`capacity_on_size`) types only its first statement, and ends
        // the line of every other right after its plug.
        if first || !opts.capacity_on_size {
            sink.flag("type", &[Token::Str(b"polyFaces")]);
            sink.arg(Token::Raw(&body));
        } else {
            sink.arg_unspaced(Token::Raw(&body));
        }
        sink.end();
        first = false;
        start = end;
        if start >= n {
            break;
        }
    }
}

fn element_stmts<S: StmtSink + ?Sized>(
    sink: &mut S,
    plug: &PlugPath,
    e: &Elements,
    opts: &WriteOptions,
) {
    element_stmts_with(sink, plug, e, opts, |sink, range| {
        element_args(sink, e, range)
    });
}

/// The statements [`set_attr_into`] writes for the element range `e`, with each
/// statement's values (elements `range`) written by `values` instead of from `e.data`
/// (a `.mb` mesh's coordinates as they are in the file: `binary/mesh.rs`).
pub fn element_stmts_with<S: StmtSink + ?Sized>(
    sink: &mut S,
    plug: &PlugPath,
    e: &Elements,
    opts: &WriteOptions,
    mut values: impl FnMut(&mut S, std::ops::Range<usize>),
) {
    let width = e.width.max(1);
    let per = (if opts.chunk_values == 0 {
        500
    } else {
        opts.chunk_values
    } / width)
        .max(1);
    let mut written = 0usize;
    // Indices to write: the element ranges (or 0.. when unknown).
    let whole = [(0, e.count.saturating_sub(1) as u64)];
    let ranges: &[(u64, u64)] = if e.ranges.is_empty() {
        &whole
    } else {
        &e.ranges
    };
    let mut element = 0usize;
    for &(a, b) in ranges {
        let mut first = a;
        while first <= b && element < e.count {
            let len = ((b - first + 1) as usize).min(per).min(e.count - element);
            let last = first + len as u64 - 1;
            if sink.tokens() {
                let p = chunk_plug(plug, first, last);
                head(sink, Token::Str(p.as_bytes()), opts, written == 0, None);
                if written == 0 && (e.typed || opts.force_type) {
                    sink.flag("type", &[Token::Str(e.type_name.as_bytes())]);
                }
                values(sink, element..element + len);
            } else {
                sink.begin("setAttr");
            }
            sink.end();
            written += 1;
            element += len;
            if last == u64::MAX {
                break;
            }
            first = last + 1;
        }
    }
    if written == 0 {
        head(
            sink,
            Token::Str(plug.to_string().as_bytes()),
            opts,
            true,
            None,
        );
        sink.end();
    }
}
