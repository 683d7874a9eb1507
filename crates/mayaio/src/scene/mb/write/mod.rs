//! Maya ASCII -> Maya binary: a `.ma` scene written as the 64-bit `FOR8` `.mb` Maya
//! 2014-2018 writes (`mayaio convert scene.ma scene.mb`, Python `mayaio.convert`).
//!
//! The scene's statements are walked in file order, which is the order Maya writes both
//! forms of a scene in (every pair of `mb-pairs/`):
//!
//! - the header group ([`header`]) from the `.ma` header, `requires`, `currentUnit` and
//!   `fileInfo`;
//! - one group per `createNode` (group type: the node type's id, [`crate::binary::TypeIds`];
//!   its `CREA` chunk, [`node`]) or `select -ne` (`SLCT`), holding the node's `addAttr`
//!   definitions (`ATTR`, [`attr`]) and `setAttr` values ([`value`]) in statement order;
//! - `LIS8 CONS` holding one `FOR8 CONN` with the `relationship` (`RELA`) and `connectAttr`
//!   (`CWFL`) records in statement order;
//! - the closing header group.
//!
//! A `setAttr` is one chunk (`plug NUL, flags, payload`); with `-s N` it is preceded by a
//! `FLGS` chunk of the multi's plug holding N, and a `setAttr` with flags and no value is a
//! `FLGS` chunk with no payload. The chunk flags: `0x20` always, `0x01` locked (`-l on`),
//! `0x04` keyable (`-k`, else the schema's keyable of an attribute that is not a compound;
//! never for a dynamic one), `0x08` the multi's size, `0x10` `-cb on`.
//!
//! Whatever has no `.mb` form here is listed in the [`WriteReport`] (a count per kind and
//! the first places), never dropped silently: references (`file -r`), `lockNode`,
//! `parent`, `disconnectAttr`, selections other than `select -ne`, values of types with
//! no chunk layout (meshes' `polyFaces`, NURBS surfaces, plug-in data ...), node types with
//! no known id. Every value chunk is read back by the `.mb` reader before it is written.

pub mod attr;
pub mod blocks;
pub mod header;
pub mod mesh;
pub mod names;
pub mod node;
pub mod report;
pub mod value;

use crate::ascii::command::Command;
use crate::ascii::value::{decode_set_attr, parse_add_attr};
use crate::ascii::Statement;
use crate::error::{Error, Result};
use crate::iff::{Tag, Width};
use crate::scene::Scene;
use crate::schema::{AttrDef, AttrKind, Schema};
use crate::units::Units;
use crate::value::{DecodeContext, SetAttr};

use crate::binary::value::ValueContext;
use crate::binary::TypeIds;
use blocks::Blocks;
pub use report::{Skipped, WriteReport};

/// Ticks a second Maya 2016+ writes in `TDUR`.
const TDUR_TICKS: u64 = 141_120_000;

/// One node group being written: its head chunk and its attribute chunks, flushed when
/// the next block starts (a `rename -uid` later in the block changes the `CREA`).
struct Group {
    type_id: Tag,
    selected: bool,
    name: Vec<u8>,
    /// The node's full path ([`names::Names`]).
    key: Vec<u8>,
    parent: Option<Vec<u8>>,
    shared: bool,
    type_name: Option<String>,
    uuid: Option<[u8; 16]>,
    dynamic: Vec<AttrDef>,
    chunks: Vec<(Tag, Vec<u8>)>,
    /// The last value chunk while it is an element range later statements may continue.
    pending: Option<Pending>,
    /// A mesh's geometry statements, made one `MESH` chunk at the end of the block.
    mesh: mesh::MeshParts,
    /// (attribute, type) of the last value: the type a continuation statement
    /// (`.fc[500:999]` after `.fc[0:499] -type "polyFaces"`) inherits.
    last_type: Option<(Option<String>, String)>,
}

impl Group {
    fn new(type_id: Tag, selected: bool, name: Vec<u8>, key: Vec<u8>) -> Group {
        Group {
            type_id,
            selected,
            name,
            key,
            parent: None,
            shared: false,
            type_name: None,
            uuid: None,
            dynamic: Vec::new(),
            chunks: Vec::new(),
            pending: None,
            mesh: mesh::MeshParts::default(),
            last_type: None,
        }
    }

    /// Adds a value chunk, merged into the one before when it continues its element range
    /// (`uvst[0].uvsp[0:249]` then `[250:499]`: Maya's `.mb` has one `uvsp[0:2207]`). The
    /// open range is kept apart ([`Pending`]) and appended to, so that a run of N
    /// statements costs the size of their values, not N copies of it.
    fn push_value(&mut self, tag: Tag, data: Vec<u8>) {
        if matches!(
            &tag.0,
            b"DBLE" | b"DBL2" | b"DBL3" | b"DBL4" | b"FLT2" | b"FLT3"
        ) {
            if let Some((base, a, b, flags, at)) = split_range(&data) {
                if let Some(p) = &mut self.pending {
                    if p.tag == tag
                        && p.base == base
                        && p.flags == flags
                        && p.b.checked_add(1) == Some(a)
                    {
                        p.payload
                            .extend_from_slice(data.get(at..).unwrap_or_default());
                        p.b = b;
                        return;
                    }
                }
                self.settle();
                self.pending = Some(Pending {
                    tag,
                    base,
                    a,
                    b,
                    flags,
                    payload: data.get(at..).unwrap_or_default().to_vec(),
                });
                return;
            }
        }
        self.settle();
        self.chunks.push((tag, data));
    }

    /// Closes the open range: its chunk goes after the ones before it.
    fn settle(&mut self) {
        if let Some(p) = self.pending.take() {
            let mut out = p.base;
            out.extend_from_slice(format!("[{}:{}]", p.a, p.b).as_bytes());
            out.push(0);
            out.push(p.flags);
            out.extend_from_slice(&p.payload);
            self.chunks.push((p.tag, out));
        }
    }
}

/// A value chunk of an element range `X[a:b]` still open to the statements that continue
/// it.
struct Pending {
    tag: Tag,
    /// The plug without its last range (`uvst[0].uvsp`).
    base: Vec<u8>,
    a: u64,
    b: u64,
    flags: u8,
    payload: Vec<u8>,
}

/// `plug NUL flags payload` of `X[a:b]` (a <= b): `X`, a, b, the flags and where the
/// payload starts; `None` for any other chunk.
fn split_range(d: &[u8]) -> Option<(Vec<u8>, u64, u64, u8, usize)> {
    let nul = d.iter().position(|&b| b == 0)?;
    let plug = std::str::from_utf8(d.get(..nul)?).ok()?;
    let body = plug.strip_suffix(']')?;
    let open = body.rfind('[')?;
    let (a, b) = body.get(open + 1..)?.split_once(':')?;
    let (a, b): (u64, u64) = (a.parse().ok()?, b.parse().ok()?);
    if b < a {
        return None;
    }
    Some((
        body.as_bytes().get(..open)?.to_vec(),
        a,
        b,
        *d.get(nul + 1)?,
        nul + 2,
    ))
}

/// The writer's state over one scene.
struct Writer<'s> {
    scene: &'s Scene,
    schema: &'s Schema,
    types: &'s TypeIds,
    /// The units in effect at the statement being written (each `currentUnit` changes
    /// them): every statement is decoded in its own units into Maya's internal ones.
    units: Units,
    /// The header's units (`LUNI AUNI TUNI`): the first `currentUnit`'s.
    header_units: Units,
    year: u32,
    report: WriteReport,
    out: Blocks,
    group: Option<Group>,
    /// True while the statements of a node that is not written go by.
    skipping: bool,
    cons: Vec<(Tag, Vec<u8>)>,
    created: usize,
    /// The nodes met, written or not (by full path), and their dynamic attributes not
    /// written: the statements on them are not written either.
    names: names::Names,
}

/// The place of a statement for the report: `line N` and the node.
fn place(stmt: &Statement<'_>, node: Option<&[u8]>) -> String {
    let line = stmt.line().map_or(String::new(), |l| format!("line {l}"));
    match node {
        Some(n) => format!("{} ({line})", String::from_utf8_lossy(n)),
        None => line,
    }
}

impl<'s> Writer<'s> {
    fn flush(&mut self) {
        let Some(mut g) = self.group.take() else {
            return;
        };
        g.settle();
        if !g.mesh.is_empty() {
            match g
                .mesh
                .payload(self.year)
                .and_then(|p| g.mesh.read_back(&p).map(|()| p))
            {
                Ok(p) => {
                    let at = g.mesh.at.unwrap_or(g.chunks.len()).min(g.chunks.len());
                    let data = crate::binary::edit::attr_data(b"o", 0x20, &p);
                    g.chunks.insert(at, (Tag::new(b"MESH"), data));
                    self.report.values += 1;
                }
                Err(why) => {
                    for place in &g.mesh.places {
                        self.report
                            .skip("mesh geometry statement", place.clone(), why.clone());
                    }
                }
            }
        }
        self.out.open(false, g.type_id);
        if g.selected {
            self.out.chunk(Tag::new(b"SLCT"), &g.name);
            self.report.selections += 1;
        } else {
            let t = g.type_name.as_deref().unwrap_or("");
            let flags = node::crea_flags(
                self.schema,
                t,
                g.shared,
                g.parent.is_some(),
                g.uuid.is_some(),
            );
            let data = node::crea(flags, &g.name, g.parent.as_deref(), g.uuid.as_ref());
            self.out.chunk(Tag::new(b"CREA"), &data);
            self.report.nodes += 1;
            self.created += 1;
        }
        for (tag, data) in &g.chunks {
            self.out.chunk(*tag, data);
        }
        self.out.close();
    }

    fn statement(&mut self, stmt: &Statement<'s>) {
        let cmd = stmt.command();
        match cmd {
            Command::Requires | Command::FileInfo => {}
            Command::CurrentUnit => {
                // The statements after it are decoded in its units (the chunks hold
                // internal units); the header's units are the first `currentUnit`'s, so
                // a later one that changes them has no `.mb` form.
                if let Some((_, u)) = self
                    .scene
                    .unit_changes
                    .iter()
                    .find(|(s, _)| *s == stmt.id())
                {
                    self.units = u.clone();
                }
                if self.units != self.header_units {
                    self.report.skip(
                        "currentUnit change",
                        place(stmt, None),
                        "a .mb has one set of units (LUNI/AUNI/TUNI, the first currentUnit's): the values after it are stored in internal units and read back in the header's units",
                    );
                }
            }
            Command::CreateNode => self.create_node(stmt),
            Command::Select => self.select(stmt),
            Command::SetAttr | Command::AddAttr | Command::Rename if self.skipping => {
                self.report.skip(
                    "statement of a node not written",
                    place(stmt, None),
                    "its node has no .mb group (see the node's own entry)",
                );
            }
            Command::SetAttr => self.set_attr(stmt),
            Command::AddAttr => self.add_attr(stmt),
            Command::Rename => self.rename(stmt),
            Command::ConnectAttr => self.connect(stmt),
            Command::Relationship => self.relationship(stmt),
            Command::File => self.report.skip(
                "file (reference)",
                place(stmt, None),
                "no .mb reference layout (FREF/REFE) is confirmed on any corpus file",
            ),
            Command::LockNode => self.report.skip(
                "lockNode",
                place(stmt, self.group.as_ref().map(|g| g.name.as_slice())),
                "the .mb form of lockNode is not confirmed on any corpus pair",
            ),
            Command::Parent => self.report.skip(
                "parent",
                place(stmt, None),
                "parent -add / -s (instances: PING/PRNT) is not written yet",
            ),
            Command::DisconnectAttr => self.report.skip(
                "disconnectAttr",
                place(stmt, None),
                "no .mb form is confirmed",
            ),
            Command::DataStructure | Command::ApplyMetadata | Command::Instanceable => {
                self.report.skip(
                    &String::from_utf8_lossy(stmt.word()),
                    place(stmt, None),
                    "no .mb form is confirmed",
                )
            }
            Command::Other => self.report.skip(
                "other MEL statement",
                place(stmt, None),
                "a .mb holds no MEL outside script nodes",
            ),
        }
    }

    fn create_node(&mut self, stmt: &Statement<'s>) {
        self.flush();
        self.skipping = false;
        let Ok(p) = stmt.parse() else {
            self.skipping = true;
            self.report.skip(
                "createNode",
                place(stmt, None),
                "the statement does not parse",
            );
            return;
        };
        let Some(t) = p.args.first().map(|a| a.bytes().into_owned()) else {
            self.skipping = true;
            self.report
                .skip("createNode", place(stmt, None), "no node type");
            return;
        };
        let type_name = String::from_utf8_lossy(&t).into_owned();
        let name = p.flag_value("n").map(|a| a.bytes().into_owned());
        let parent = p.flag_value("p").map(|a| a.bytes().into_owned());
        let Some(name) = name else {
            self.skipping = true;
            self.report.skip(
                "createNode without -n",
                place(stmt, None),
                "a .mb node needs its name",
            );
            return;
        };
        // The node's full path, and whether its parent was written.
        let (key, parent_written) = match &parent {
            Some(pn) => match self.names.resolve(pn) {
                Some((full, w)) => ([full, b"|", &names::normalize(&name)].concat(), w),
                None => {
                    let pn = names::normalize(pn);
                    let bar = if pn.first() == Some(&b'|') { "" } else { "|" };
                    (
                        [bar.as_bytes(), &pn, b"|", &names::normalize(&name)].concat(),
                        true,
                    )
                }
            },
            None if self.schema.is_a(&type_name, "dagNode") => {
                ([b"|".as_slice(), &names::normalize(&name)].concat(), true)
            }
            None => (names::normalize(&name), true),
        };
        if !parent_written || name.contains(&0) || parent.as_ref().is_some_and(|p| p.contains(&0)) {
            self.skipping = true;
            self.names.add(key, false);
            let why = if parent_written {
                "a name or parent with a NUL byte"
            } else {
                "its parent (-p) is not written"
            };
            self.report
                .skip("createNode", place(stmt, Some(name.as_slice())), why);
            return;
        }
        for f in &p.flags {
            if !(f.is("n") || f.is("p") || f.is("s")) {
                self.report.skip(
                    &format!("createNode -{}", f.short()),
                    place(stmt, Some(name.as_slice())),
                    "no confirmed CREA bit for this flag",
                );
            }
        }
        let Some(type_id) = self.types.id(&type_name) else {
            self.skipping = true;
            self.names.add(key, false);
            self.report.skip(
                &format!("node of type {type_name}"),
                place(stmt, Some(name.as_slice())),
                "the node type has no id in the type id table",
            );
            return;
        };
        self.names.add(key.clone(), true);
        let mut g = Group::new(type_id, false, name, key);
        g.parent = parent;
        g.shared = p.has_flag("s");
        g.type_name = Some(type_name);
        self.group = Some(g);
    }

    fn select(&mut self, stmt: &Statement<'s>) {
        self.flush();
        self.skipping = false;
        let parsed = stmt.parse().ok();
        let ne = parsed.as_ref().is_some_and(|p| p.has_flag("ne"));
        let names: Vec<Vec<u8>> = parsed
            .as_ref()
            .map(|p| p.args.iter().map(|a| a.bytes().into_owned()).collect())
            .unwrap_or_default();
        let (true, [name]) = (ne, names.as_slice()) else {
            self.skipping = true;
            self.report.skip(
                "select (other than select -ne NODE)",
                place(stmt, None),
                "only select -ne blocks have a .mb form (SLCT)",
            );
            return;
        };
        if name.contains(&0) || self.names.is_not_written(name) {
            self.skipping = true;
            let why = if name.contains(&0) {
                "a name with a NUL byte"
            } else {
                "its node is not written (see the node's own entry)"
            };
            self.report
                .skip("select -ne", place(stmt, Some(name.as_slice())), why);
            return;
        }
        let key = self.names.key(name);
        let found = self.scene.find(&String::from_utf8_lossy(name));
        let type_name = found
            .as_ref()
            .and_then(|n| n.type_name())
            .map(str::to_string);
        let dynamic = found.map(|n| n.dynamic_attributes()).unwrap_or_default();
        let mut g = Group::new(Tag::new(b"SLCT"), true, name.clone(), key);
        g.type_name = type_name;
        g.dynamic = dynamic;
        self.group = Some(g);
    }

    fn rename(&mut self, stmt: &Statement<'s>) {
        let p = stmt.parse().ok();
        let uid = p.as_ref().filter(|p| p.has_flag("uid"));
        let Some(g) = self.group.as_mut().filter(|_| uid.is_some()) else {
            self.report.skip(
                "rename",
                place(stmt, None),
                "only rename -uid in a node block has a .mb form",
            );
            return;
        };
        let text = uid
            .and_then(|p| p.args.last())
            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
            .unwrap_or_default();
        match node::uuid_bytes(&text) {
            Some(u) if !g.selected => g.uuid = Some(u),
            _ => {
                let n = g.name.clone();
                self.report.skip(
                    "rename -uid",
                    place(stmt, Some(n.as_slice())),
                    "not a UUID of a created node",
                );
            }
        }
    }

    fn add_attr(&mut self, stmt: &Statement<'s>) {
        let Some(g) = self.group.as_mut() else {
            self.report
                .skip("addAttr", place(stmt, None), "outside a node block");
            return;
        };
        let node = g.name.clone();
        let a = match parse_add_attr(stmt) {
            Ok(a) => a,
            Err(e) => {
                // Its setAttrs and connections are not written either.
                if let Ok(p) = stmt.parse() {
                    let name = |f: &str| {
                        p.flag_value(f)
                            .map(|v| String::from_utf8_lossy(&v.bytes()).into_owned())
                            .unwrap_or_default()
                    };
                    self.names
                        .add_unwritten_attr(&g.key, [&name("ln"), &name("sn")]);
                }
                self.report.skip(
                    "addAttr",
                    place(stmt, Some(node.as_slice())),
                    format!("{e}"),
                );
                return;
            }
        };
        if !a.targets.is_empty() || !a.unknown_flags.is_empty() {
            self.names
                .add_unwritten_attr(&g.key, [&a.def.long, &a.def.short]);
            self.report.skip(
                "addAttr",
                place(stmt, Some(node.as_slice())),
                "addAttr on named nodes or with unknown flags",
            );
            return;
        }
        let parsed = stmt.parse().ok();
        let flag = |name: &str| {
            parsed
                .as_ref()
                .and_then(|p| p.flag_value(name))
                .map(|v| v.bytes().into_owned())
        };
        let truthy = |v: Option<Vec<u8>>| {
            v.is_some_and(|b| matches!(b.as_slice(), b"true" | b"on" | b"yes" | b"1"))
        };
        let extra = attr::Extra {
            internal_set: truthy(flag("is")),
            cached_internally: truthy(flag("ci")),
            disconnect_delete: flag("dcb").is_some_and(|b| b == b"0"),
        };
        // A child of a parent not written is not written either.
        let orphan = a
            .def
            .parent
            .as_ref()
            .is_some_and(|p| self.names.unwritten_attr(&g.key, p.as_bytes()).is_some());
        let data = if orphan {
            None
        } else {
            attr::encode(&a.def, extra, self.year)
        };
        match data {
            Some(data) => {
                g.settle();
                g.chunks.push((Tag::new(b"ATTR"), data));
                g.dynamic.push(a.def);
                self.report.definitions += 1;
            }
            None => {
                let why = if orphan {
                    "its parent attribute (-p) is not written".to_string()
                } else {
                    attr::unsupported(&a.def, self.year)
                        .unwrap_or_else(|| "no ATTR chunk for it".to_string())
                };
                let what = format!("{}.{}", String::from_utf8_lossy(&node), a.def.long);
                // Kept for decoding the setAttrs on it, which are then reported.
                self.names
                    .add_unwritten_attr(&g.key, [&a.def.long, &a.def.short]);
                g.dynamic.push(a.def);
                self.report
                    .skip("addAttr", format!("{what} ({})", place(stmt, None)), why);
            }
        }
    }

    fn set_attr(&mut self, stmt: &Statement<'s>) {
        let Some(mut g) = self.group.take() else {
            self.report
                .skip("setAttr", place(stmt, None), "outside a node block");
            return;
        };
        self.set_attr_in(&mut g, stmt);
        self.group = Some(g);
    }

    /// [`Writer::set_attr`] with the node's group at hand.
    fn set_attr_in(&mut self, g: &mut Group, stmt: &Statement<'s>) {
        let node = g.name.clone();
        let doc = stmt.document();
        let ctx = DecodeContext::new(self.schema, &self.units)
            .with_node_type(g.type_name.as_deref())
            .with_dynamic(&g.dynamic)
            .with_encoding(doc.encoding());
        let mut s = match decode_set_attr(stmt, &ctx) {
            Ok(s) => s,
            Err(e) => {
                self.report.skip(
                    "setAttr",
                    place(stmt, Some(node.as_slice())),
                    format!("does not decode: {e}"),
                );
                return;
            }
        };
        // A continuation statement: the type of the statement before on the same
        // attribute.
        if let Some((attr, t)) = &g.last_type {
            let untyped = matches!(s.value, Some(crate::value::Value::Untyped(_)) | None)
                || s.type_source == crate::value::TypeSource::None;
            if untyped && s.value.is_some() && *attr == s.attribute {
                if let Ok(again) = decode_set_attr(stmt, &ctx.with_inherited_type(Some(t))) {
                    s = again;
                }
            }
        }
        let at = || {
            format!(
                "{}.{} ({})",
                String::from_utf8_lossy(&node),
                s.plug.attribute_path(),
                place(stmt, None)
            )
        };
        if s.plug.node.is_some() {
            self.report.skip(
                "setAttr of another node",
                at(),
                "a .mb value chunk belongs to its node's group",
            );
            return;
        }
        if let Some(a) = self
            .names
            .unwritten_attr(&g.key, s.plug.attribute_path().as_bytes())
        {
            self.report.skip(
                "setAttr of an attribute not written",
                at(),
                format!("its addAttr ({a}) has no ATTR chunk (see the addAttr entry)"),
            );
            return;
        }
        let def = ctx.resolve(&s.plug).map(|d| d.into_owned());
        let node_type = g.type_name.clone();
        let mut vctx = ValueContext::new(self.schema, node_type.as_deref(), &self.units)
            .with_ticks((self.year >= 2016).then_some(TDUR_TICKS));
        vctx.encoding = doc.encoding();
        for flag in unsupported_flags(&s) {
            self.report.skip(
                &format!("setAttr {flag}"),
                at(),
                "no chunk flag bit is confirmed for it: the value is written without it",
            );
        }
        let plug = s.plug.attribute_path();
        let flags = chunk_flags(&s, def.as_ref());
        let last_type = s.type_name.clone().map(|t| (s.attribute.clone(), t));
        if g.type_name.as_deref() == Some("mesh")
            && mesh_statement(g, &s, &at(), self.units.linear.to_cm())
        {
            g.last_type = last_type;
            return;
        }
        let mut chunks = Vec::new();
        if let Some(n) = s.size {
            let Ok(n) = u32::try_from(n) else {
                self.report.skip("setAttr -s", at(), "a size past 2^32");
                return;
            };
            let multi = strip_last_index(&plug);
            chunks.push((
                Tag::new(b"FLGS"),
                crate::binary::edit::attr_data(multi.as_bytes(), flags | 0x08, &n.to_be_bytes()),
            ));
        }
        match &s.value {
            None if s.size.is_none() => chunks.push((
                Tag::new(b"FLGS"),
                crate::binary::edit::attr_data(plug.as_bytes(), flags, &[]),
            )),
            None => {}
            Some(v) => {
                match value::encode_checked(v, def.as_ref(), plug.as_bytes(), flags, &vctx) {
                    Ok((tag, payload)) => chunks.push((
                        tag,
                        crate::binary::edit::attr_data(plug.as_bytes(), flags, &payload),
                    )),
                    Err(why) => {
                        let what = format!("{} value", v.type_name());
                        let why = match why {
                            value::NotWritten::NoLayout => {
                                "no .mb chunk layout for this data type here".to_string()
                            }
                            value::NotWritten::NoRoundTrip => {
                                "the chunk made does not read back as the value".to_string()
                            }
                        };
                        self.report.skip(&what, at(), why);
                        return;
                    }
                }
            }
        }
        self.report.values += 1;
        g.last_type = last_type;
        for (tag, data) in chunks {
            g.push_value(tag, data);
        }
    }

    fn connect(&mut self, stmt: &Statement<'s>) {
        let Ok(p) = stmt.parse() else {
            self.report
                .skip("connectAttr", place(stmt, None), "does not parse");
            return;
        };
        let [src, dst] = p.args.as_slice() else {
            self.report.skip(
                "connectAttr",
                place(stmt, None),
                "needs a source and a destination",
            );
            return;
        };
        for f in &p.flags {
            if !f.is("na") {
                self.report.skip(
                    &format!("connectAttr -{}", f.short()),
                    place(stmt, None),
                    "no confirmed CWFL bit for this flag: connected without it",
                );
            }
        }
        if [src, dst]
            .iter()
            .any(|a| self.names.is_not_written(names::plug_node(&a.bytes())))
        {
            self.report.skip(
                "connectAttr of a node not written",
                place(stmt, None),
                "one of its nodes has no .mb group",
            );
            return;
        }
        for a in [src, dst] {
            let b = a.bytes();
            let node = names::plug_node(&b);
            let path = b.get(node.len()..).unwrap_or_default();
            if let Some(attr) = self.names.unwritten_attr(&self.names.key(node), path) {
                self.report.skip(
                    "connectAttr of an attribute not written",
                    place(stmt, None),
                    format!("its addAttr ({attr}) has no ATTR chunk (see the addAttr entry)"),
                );
                return;
            }
        }
        let mut d = vec![u8::from(p.has_flag("na"))];
        for a in [src, dst] {
            let b = a.bytes();
            if b.contains(&0) {
                self.report
                    .skip("connectAttr", place(stmt, None), "a plug with a NUL byte");
                return;
            }
            d.extend_from_slice(&b);
            d.push(0);
        }
        self.cons.push((Tag::new(b"CWFL"), d));
        self.report.connections += 1;
    }

    fn relationship(&mut self, stmt: &Statement<'s>) {
        let Ok(p) = stmt.parse() else {
            self.report
                .skip("relationship", place(stmt, None), "does not parse");
            return;
        };
        let args: Vec<Vec<u8>> = p.args.iter().map(|a| a.bytes().into_owned()).collect();
        if args.len() < 2 || !p.flags.is_empty() || args.iter().any(|a| a.contains(&0)) {
            self.report.skip(
                "relationship",
                place(stmt, None),
                "only relationship \"name\" node plugs... has a RELA form",
            );
            return;
        }
        let mut d = Vec::new();
        d.extend_from_slice(&args[0]);
        d.push(0);
        d.extend_from_slice(&args[1]);
        d.push(0);
        d.extend_from_slice(&((args.len() - 2) as u32).to_be_bytes());
        for a in &args[2..] {
            d.extend_from_slice(a);
            d.push(0);
        }
        self.cons.push((Tag::new(b"RELA"), d));
        self.report.relationships += 1;
    }
}

/// Takes a mesh's geometry statement into its `MESH` chunk (true), or notes the UV set a
/// `MESH` repeats and lets the statement be written (false). `to_cm`: the factor from the
/// statement's linear unit to the centimetres the `MESH` holds.
fn mesh_statement(g: &mut Group, s: &SetAttr, at: &str, to_cm: f64) -> bool {
    use crate::value::plug::Index;
    use crate::value::Value;
    let m = &mut g.mesh;
    let start = match s.plug.last_index() {
        Some(Index::Range(a, _)) | Some(Index::Single(a)) => Some(a),
        _ => None,
    };
    let path = s.plug.attribute_path();
    if path == "uvst[0].uvsn" {
        if let Some(Value::String(t)) = &s.value {
            m.uv_name = Some(t.bytes.clone());
        }
        return false;
    }
    if path.starts_with("uvst[0].uvsp") {
        if let Some(v) = s.value.as_ref().and_then(|v| v.numbers()) {
            if !mesh::MeshParts::append(&mut m.uvs, start, 2, &v) {
                m.broken = Some("UV coordinates out of order".into());
            }
        }
        return false;
    }
    let attr = s.attribute.as_deref().unwrap_or_default();
    let normals = s.plug.segments.len() == 1 && matches!(s.plug.leaf(), "n" | "normals");
    let kind = match attr {
        _ if normals => 5,
        "vrts" => 1,
        "edge" => 2,
        "face" => 3,
        "creaseData" | "creaseVertexData" | "holeFaceData" | "pinData" => 4,
        _ => return false,
    };
    if m.at.is_none() {
        // The MESH goes after the chunks before its first statement.
        g.settle();
        g.mesh.at = Some(g.chunks.len());
    }
    let m = &mut g.mesh;
    m.places.push(at.to_string());
    let ok = match (kind, &s.value) {
        (_, None) => true,
        (1, Some(v)) => v.numbers().is_some_and(|v| {
            let cm: Vec<f64> = v.iter().map(|x| x * to_cm).collect();
            mesh::MeshParts::append(&mut m.vertices, start, 3, &cm)
        }),
        (2, Some(v)) => v
            .numbers()
            .is_some_and(|v| mesh::MeshParts::append(&mut m.edges, start, 3, &v)),
        (5, Some(v)) => v
            .numbers()
            .is_some_and(|v| mesh::MeshParts::append(&mut m.normals, start, 3, &v)),
        (3, Some(Value::PolyFaces(f))) => m.append_faces(f),
        (4, Some(Value::DataPolyComponent(d))) => d.indices.is_empty() && d.values.is_empty(),
        _ => false,
    };
    if !ok && m.broken.is_none() {
        m.broken = Some(format!(
            "the .{path} statement does not fit the MESH chunk (order, holes, colours or data)"
        ));
    }
    true
}

/// `a[0].b[3]` -> `a[0].b`; a plug without a last index as it is.
fn strip_last_index(plug: &str) -> String {
    match plug.strip_suffix(']').and_then(|p| p.rfind('[')) {
        Some(i) => plug[..i].to_string(),
        None => plug.to_string(),
    }
}

/// The chunk flags of a setAttr (see the module docs).
fn chunk_flags(s: &SetAttr, def: Option<&AttrDef>) -> u8 {
    let mut f = 0x20u8;
    if s.lock == Some(true) {
        f |= 0x01;
    }
    // Maya writes the bit on scalars and strings (`.v`, `.uvst[0].uvsn`), not on
    // compounds (`.t`, `.cp[0:6]`) whose children carry it.
    let scalar = |d: &AttrDef| !matches!(d.kind, AttrKind::NumericCompound | AttrKind::Compound);
    let keyable = match s.keyable {
        Some(k) => k,
        None => def.is_some_and(|d| !d.dynamic && d.keyable && scalar(d)),
    };
    if keyable {
        f |= 0x04;
    }
    if s.channel_box == Some(true) {
        f |= 0x10;
    }
    f
}

/// setAttr flags a chunk has no bit for.
fn unsupported_flags(s: &SetAttr) -> Vec<String> {
    let mut v = Vec::new();
    if s.altered {
        v.push("-av".to_string());
    }
    if s.caching.is_some() {
        v.push("-ca".to_string());
    }
    if s.clamp {
        v.push("-c".to_string());
    }
    if s.lock == Some(false) {
        v.push("-l off".to_string());
    }
    if s.channel_box == Some(false) {
        v.push("-cb off".to_string());
    }
    for u in &s.unknown_flags {
        v.push(format!("-{u}"));
    }
    v
}

/// The version a scene's `.mb` says (`VERS`): the `.ma` header's, else `requires maya`.
fn version_of(scene: &Scene) -> String {
    scene
        .document()
        .header()
        .version
        .clone()
        .or_else(|| {
            scene
                .requires()
                .iter()
                .find(|r| r.plugin == "maya")
                .map(|r| r.version.clone())
        })
        .unwrap_or_else(|| "2018".to_string())
}

/// `fileInfo` key/value pairs.
type FileInfo = Vec<(Vec<u8>, Vec<u8>)>;

/// The `fileInfo` key/value pairs the header holds, in statement order (`fileInfo -rm
/// "key"` removes the key set before), and the `requires` statements that are not
/// `requires PLUGIN VERSION [flags]`; every `fileInfo` or `requires` statement not written
/// is reported.
fn file_info(
    scene: &Scene,
    report: &mut WriteReport,
) -> (
    FileInfo,
    std::collections::HashSet<crate::ascii::StatementId>,
) {
    let read: std::collections::HashSet<_> = scene.requires().iter().map(|r| r.statement).collect();
    let mut bad = std::collections::HashSet::new();
    // `FINF` holds the `.ma`'s text as written, escapes and all (`...(Build 9200)\n`).
    let raw = |a: &crate::ascii::parse::Arg<'_>| a.pieces().flatten().copied().collect::<Vec<u8>>();
    let mut out: Vec<(Vec<u8>, Vec<u8>)> = Vec::new();
    for st in scene.document().statements() {
        match st.command() {
            Command::Requires => {
                let ok = st.parse().is_ok_and(|p| p.args.len() == 2) && read.contains(&st.id());
                if !ok {
                    bad.insert(st.id());
                    report.skip(
                        "requires",
                        place(&st, None),
                        "not a requires PLUGIN VERSION statement",
                    );
                }
            }
            Command::FileInfo => {
                let Ok(p) = st.parse() else {
                    report.skip("fileInfo", place(&st, None), "the statement does not parse");
                    continue;
                };
                let remove = p.flag_value("rm").map(raw);
                match (remove, p.flags.len(), p.args.as_slice()) {
                    (Some(k), 1, []) => out.retain(|(key, _)| *key != k),
                    (None, 0, [k, v]) => {
                        let (k, v) = (raw(k), raw(v));
                        if k.contains(&0) || v.contains(&0) {
                            report.skip(
                                "fileInfo",
                                place(&st, None),
                                "a key or value with a NUL byte",
                            );
                        } else {
                            out.push((k, v));
                        }
                    }
                    _ => report.skip(
                        "fileInfo",
                        place(&st, None),
                        "neither fileInfo KEY VALUE nor fileInfo -rm KEY",
                    ),
                }
            }
            _ => {}
        }
    }
    (out, bad)
}

/// Writes `scene` (a `.ma` scene) as `.mb` bytes; what could not be written is in the
/// report. Errors only for a scene that is not a Maya ASCII one (a `.mb` scene: its
/// bytes are already what is asked for).
pub fn ma_to_mb(scene: &Scene) -> Result<(Vec<u8>, WriteReport)> {
    ma_to_mb_with(scene, TypeIds::builtin())
}

/// [`ma_to_mb`] with a type id table (`--type-ids` user files).
pub fn ma_to_mb_with(scene: &Scene, types: &TypeIds) -> Result<(Vec<u8>, WriteReport)> {
    if matches!(scene.layer(), crate::scene::layer::Layer::Binary(_)) {
        return Err(Error::Invalid(
            "the scene is a .mb already: ma -> mb takes a Maya ASCII scene".into(),
        ));
    }
    let version = version_of(scene);
    let year = header::year(&version);
    let mut w = Writer {
        scene,
        schema: scene.schema(),
        types,
        units: Units::default(),
        header_units: scene
            .unit_changes
            .first()
            .map(|(_, u)| u.clone())
            .unwrap_or_default(),
        year,
        report: WriteReport {
            version: version.clone(),
            width: "FOR8",
            ..WriteReport::default()
        },
        out: Blocks::new(Width::Bits64),
        group: None,
        skipping: false,
        cons: Vec::new(),
        created: 0,
        names: Default::default(),
    };
    if year < 2014 {
        w.report.notes.push(format!(
            "Maya {version} wrote 32-bit FOR4 files: this one is the 64-bit FOR8 of Maya 2014 and later"
        ));
    }
    let (file_info, bad_requires) = file_info(scene, &mut w.report);
    let requires: Vec<header::Requires> = scene
        .requires()
        .iter()
        .filter(|r| r.plugin != "maya" && !bad_requires.contains(&r.statement))
        .map(|r| header::Requires {
            plugin: r.plugin.clone().into_bytes(),
            version: r.version.clone().into_bytes(),
            node_types: r.node_types.clone(),
            data_types: r.data_types.clone(),
            line: scene
                .document()
                .get(r.statement)
                .and_then(|s| s.line())
                .unwrap_or(0),
        })
        .collect();
    let header = scene.document().header().clone();
    w.out.open(false, Tag::new(b"Maya"));
    header::write_head(
        &mut w.out,
        &header::HeaderIn {
            version: &version,
            last_modified: header.last_modified.as_deref(),
            units: &w.header_units,
            file_info: &file_info,
            requires: &requires,
        },
        types,
        &mut w.report,
    );
    for stmt in scene.document().statements() {
        w.statement(&stmt);
    }
    w.flush();
    if !w.cons.is_empty() {
        w.out.open(true, Tag::new(b"CONS"));
        w.out.open(false, Tag::new(b"CONN"));
        for (tag, data) in std::mem::take(&mut w.cons) {
            w.out.chunk(tag, &data);
        }
        w.out.close();
        w.out.close();
    }
    header::write_tail(&mut w.out, w.created);
    w.out.close();
    Ok((w.out.finish(), w.report))
}

/// `mayaio convert scene.ma scene.mb`: reads `input` (a Maya ASCII scene, `.ma.gz`
/// decompressed), writes its `.mb` to `output` atomically (committed only when whole;
/// `scene.mb.gz` gzipped). The one function the CLI and Python call. An output that is
/// the input file is refused before anything is read.
pub fn convert(opener: &crate::io::Opener, input: &str, output: &str) -> Result<WriteReport> {
    crate::io::ensure_not_input(input, output)?;
    let data = opener.read(input)?;
    if crate::binary::is_mb(&data) {
        return Err(Error::Invalid(format!(
            "{input} is a Maya binary scene already: ma -> mb takes a Maya ASCII scene"
        )));
    }
    if !data.starts_with(b"//Maya") {
        return Err(Error::format(
            0,
            "a Maya ASCII scene (starting //Maya ASCII)".to_string(),
            crate::error::describe_bytes(data.get(..16).unwrap_or(&data)),
        )
        .with_source(input));
    }
    let scene = Scene::parse(data).map_err(|e| e.with_source(input))?;
    let (bytes, report) = ma_to_mb(&scene)?;
    let mut out = opener.create(output)?;
    std::io::Write::write_all(&mut out, &bytes).map_err(|e| Error::io(output, e))?;
    out.commit()?;
    Ok(report)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `.ma` text (after a 2018 header) as `.mb` bytes and its report.
    fn mb_of(body: &str) -> (Vec<u8>, WriteReport) {
        let text = format!("//Maya ASCII 2018 scene\nrequires maya \"2018\";\n{body}");
        let scene = Scene::parse(text.into_bytes()).unwrap();
        ma_to_mb(&scene).unwrap()
    }

    /// The `.ma` our reader makes of `.mb` bytes.
    fn ma_of(mb: &[u8]) -> String {
        let file = crate::binary::MbFile::parse(mb).unwrap();
        let (ma, _) =
            crate::binary::to_ma(&file, "t.mb", Schema::builtin(), TypeIds::builtin()).unwrap();
        String::from_utf8(ma).unwrap()
    }

    #[test]
    fn each_statement_is_decoded_in_its_units_and_the_header_has_the_first() {
        let (mb, report) = mb_of(
            "currentUnit -l meter -a degree -t film;\n\
             createNode transform -n \"a\";\n\
             \tsetAttr \".t\" -type \"double3\" 1 2 3;\n\
             currentUnit -l centimeter -a degree -t film;\n\
             createNode transform -n \"b\";\n\
             \tsetAttr \".t\" -type \"double3\" 1 2 3;\n",
        );
        let ma = ma_of(&mb);
        assert!(ma.contains("currentUnit -l meter"), "{ma}");
        let a = ma.find("\"a\"").unwrap();
        let b = ma.find("\"b\"").unwrap();
        assert!(ma[a..b].contains("1 2 3"), "{ma}");
        assert!(ma[b..].contains("0.01 0.02 0.03"), "{ma}");
        assert_eq!(report.skipped["currentUnit change"].count, 1);
    }

    #[test]
    fn file_info_removal_is_honoured_and_bad_header_statements_reported() {
        let (mb, report) = mb_of(
            "requires;\n\
             fileInfo \"a\" \"1\";\n\
             fileInfo \"b\" \"2\";\n\
             fileInfo -rm \"a\";\n\
             fileInfo \"c\";\n\
             createNode transform -n \"a\";\n",
        );
        let ma = ma_of(&mb);
        assert!(ma.contains("fileInfo \"b\" \"2\""), "{ma}");
        assert!(!ma.contains("fileInfo \"a\""), "{ma}");
        assert_eq!(report.file_info, 1);
        assert_eq!(report.skipped["fileInfo"].count, 1, "{:?}", report.lines());
        assert_eq!(report.skipped["requires"].count, 1, "{:?}", report.lines());
    }

    #[test]
    fn statements_on_attributes_not_written_are_reported() {
        let (mb, report) = mb_of(
            "createNode transform -n \"a\";\n\
             \taddAttr -ci true -sn \"w\" -ln \"weird\" -at \"doubleLinear\";\n\
             \taddAttr -ci true -sn \"ok\" -ln \"okay\" -at \"double\";\n\
             \tsetAttr \".w\" 5;\n\
             \tsetAttr \".ok\" 6;\n\
             connectAttr \"a.weird\" \"a.tx\";\n\
             connectAttr \"a.ok\" \"a.ty\";\n",
        );
        let lines = report.lines();
        assert_eq!(report.skipped["addAttr"].count, 1, "{lines:?}");
        assert_eq!(
            report.skipped["setAttr of an attribute not written"].count, 1,
            "{lines:?}"
        );
        assert_eq!(
            report.skipped["connectAttr of an attribute not written"].count, 1,
            "{lines:?}"
        );
        assert_eq!(report.connections, 1);
        let ma = ma_of(&mb);
        assert!(!ma.contains("\".w\""), "{ma}");
        assert!(ma.contains("\".ok\" 6"), "{ma}");
    }

    #[test]
    fn nodes_under_or_selecting_nodes_not_written_are_reported_by_full_path() {
        let (mb, report) = mb_of(
            "createNode noSuchType -n \"x\";\n\
             createNode transform -n \"c\";\n\
             createNode noSuchType -n \"a\" -p \"c\";\n\
             createNode transform -n \"b\";\n\
             createNode transform -n \"a\" -p \"b\";\n\
             createNode transform -n \"kid\" -p \"x\";\n\
             select -ne x;\n\
             \tsetAttr \".v\" no;\n\
             connectAttr \"|b|a.tx\" \"b.ty\";\n\
             connectAttr \"|c|a.tx\" \"b.tz\";\n",
        );
        let lines = report.lines();
        assert_eq!(report.skipped["createNode"].count, 1, "{lines:?}");
        assert_eq!(report.skipped["select -ne"].count, 1, "{lines:?}");
        assert_eq!(
            report.skipped["connectAttr of a node not written"].count, 1,
            "{lines:?}"
        );
        assert_eq!(report.connections, 1, "{lines:?}");
        assert_eq!(report.selections, 0);
        assert_eq!(report.nodes, 3);
        let ma = ma_of(&mb);
        assert!(!ma.contains("kid"), "{ma}");
        assert!(ma.contains("connectAttr \"|b|a.tx\""), "{ma}");
    }

    #[test]
    fn names_with_nul_bytes_are_reported() {
        let (_, report) = mb_of(
            "requires \"pl\0g\" \"1\";\n\
             fileInfo \"k\0\" \"v\";\n\
             createNode transform -n \"n\0l\";\n\
             createNode transform -n \"ok\";\n\
             \taddAttr -ci true -sn \"a\0\" -ln \"a\0\" -at \"double\";\n\
             select -ne \"s\0\";\n",
        );
        let lines = report.lines();
        assert_eq!(report.nodes, 1, "{lines:?}");
        for k in ["requires", "fileInfo", "createNode", "select -ne"] {
            assert_eq!(report.skipped[k].count, 1, "{k}: {lines:?}");
        }
        assert_eq!(report.skipped["addAttr"].why, "a name with a NUL byte");
    }

    /// A triangle mesh's statements: `.ed` and `.fc` as given, then `extra`.
    fn triangle(units: &str, ed: &str, fc: &str, extra: &str) -> String {
        format!(
            "{units}createNode transform -n \"t\";\n\
             createNode mesh -n \"tShape\" -p \"t\";\n\
             \tsetAttr \".uvst[0].uvsn\" -type \"string\" \"map1\";\n\
             \tsetAttr -s 3 \".uvst[0].uvsp[0:2]\" -type \"float2\" 0 0 1 0 0 1;\n\
             \tsetAttr -s 3 \".vt[0:2]\"  0 0 0 1 0 0 0 1 0;\n\
             \tsetAttr -s 3 \".ed[0:2]\"  {ed};\n\
             {extra}\
             \tsetAttr -s 1 \".fc[0]\" -type \"polyFaces\" {fc};\n"
        )
    }

    const ED: &str = "0 1 0 1 2 0 2 0 0";
    const FC: &str = "f 3 0 1 2 mu 0 3 0 1 2";

    #[test]
    fn a_triangle_is_one_mesh_chunk() {
        let (mb, report) = mb_of(&triangle("", ED, FC, ""));
        assert!(report.is_complete(), "{:?}", report.lines());
        let ma = ma_of(&mb);
        assert!(ma.contains("\".vt[0:2]\""), "{ma}");
    }

    #[test]
    fn normals_go_in_the_mesh_chunk_and_vertices_are_converted_to_cm() {
        let n = "\tsetAttr -s 3 \".n[0:2]\" -type \"float3\" 1e+20 1e+20 1e+20 0 0 1 0 0 1;\n";
        let (mb, report) = mb_of(&triangle("currentUnit -l meter;\n", ED, FC, n));
        assert!(report.is_complete(), "{:?}", report.lines());
        let ma = ma_of(&mb);
        assert!(
            ma.contains("setAttr -s 3 \".n[0:2]\" -type \"float3\" 1e+20 1e+20 1e+20 0 0 1 0 0 1"),
            "{ma}"
        );
        assert!(ma.contains("\".vt[0:2]\"  0 0 0 1 0 0 0 1 0"), "{ma}");
        // The MESH holds centimetres and the normals: no `n[0:2]` chunk of its own.
        assert!(!mb.windows(5).any(|w| w == b"n[0:2"));
        assert!(mb.windows(4).any(|w| w == 100f32.to_be_bytes()));
    }

    #[test]
    fn continued_ranges_make_one_chunk() {
        // Linear time is shown by the structure (the open range waits in the group and
        // statements append to it: the next test), not by a clock in a test.
        let n = 20_000;
        let mut body = String::from(
            "createNode transform -n \"t\";\ncreateNode mesh -n \"tShape\" -p \"t\";\n",
        );
        for i in 0..n {
            body.push_str(&format!(
                "\tsetAttr \".uvst[0].uvsp[{i}:{i}]\" -type \"float2\" 0.5 {i};\n"
            ));
        }
        let (mb, _) = mb_of(&body);
        let plug = format!("uvst[0].uvsp[0:{}]\0", n - 1);
        assert!(mb.windows(plug.len()).any(|w| w == plug.as_bytes()));
        assert!(!mb.windows(17).any(|w| w == b"uvst[0].uvsp[1:1]"));
    }

    #[test]
    fn a_continued_range_stays_open_until_another_chunk_comes() {
        let mut g = Group::new(Tag::new(b"MESH"), false, b"m".to_vec(), b"|m".to_vec());
        let flt2 = Tag::new(b"FLT2");
        for i in 0..3u64 {
            let plug = format!("uvst[0].uvsp[{i}:{i}]");
            g.push_value(
                flt2,
                crate::binary::edit::attr_data(plug.as_bytes(), 0x20, &[1; 8]),
            );
        }
        assert!(g.chunks.is_empty());
        assert_eq!(g.pending.as_ref().map(|p| p.payload.len()), Some(24));
        g.push_value(
            Tag::new(b"DBLE"),
            crate::binary::edit::attr_data(b"v", 0x20, &[0; 8]),
        );
        assert_eq!(g.chunks.len(), 2);
        let (tag, data) = &g.chunks[0];
        assert_eq!(*tag, flt2);
        assert!(data.starts_with(b"uvst[0].uvsp[0:2]\0\x20"));
        assert_eq!(data.len(), 17 + 2 + 24);
    }
}
