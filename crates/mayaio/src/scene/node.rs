//! The [`Node`] view: a node's identity, place in the DAG, member statements and
//! attributes (found through the plugs of its setAttr statements; values stay in the
//! statements until asked for).

use super::model::{self, NodeId, Origin, ResolveError, NONE};
use super::plug::{plug_matches, split_first_component};
pub(crate) use super::runs::plug_of;
use super::{shorten, Scene, AMBIGUOUS_LISTED, AMBIGUOUS_NAME_BYTES, AMBIGUOUS_PATH_LEVELS};
use crate::ascii::command::Command;
use crate::ascii::parse::Arg;
use crate::ascii::{Statement, StatementId};
use crate::names;

/// Finding nodes: by id, by name (as Maya resolves names), by type and name glob.
impl Scene {
    /// Every live node in load order.
    pub fn nodes(&self) -> impl Iterator<Item = Node<'_>> + '_ {
        (0..self.model.nodes.len() as NodeId)
            .filter(|&id| self.model.live(id))
            .map(|id| Node { scene: self, id })
    }

    /// Nodes of a type (exact type name, or any type when None) whose leaf name matches a
    /// glob (`*`, `?`; matched against the name with its namespace).
    pub fn ls(&self, type_name: Option<&str>, name_glob: Option<&str>) -> Vec<Node<'_>> {
        let type_id = match type_name {
            Some(t) => match self.model.type_id(t.as_bytes()) {
                Some(id) => Some(id),
                None => return Vec::new(),
            },
            None => None,
        };
        self.nodes()
            .filter(|n| type_id.is_none_or(|t| self.model.nodes[n.id as usize].type_id == t))
            .filter(|n| {
                name_glob.is_none_or(|g| {
                    let name = &self.model.nodes[n.id as usize].name;
                    names::glob_match(g.as_bytes(), name)
                        || (g.contains('|')
                            && n.paths()
                                .iter()
                                .any(|p| names::glob_match(g.as_bytes(), p.as_bytes())))
                })
            })
            .collect()
    }

    /// The node with this id (None for unknown or deleted ids).
    pub fn node(&self, id: NodeId) -> Option<Node<'_>> {
        self.model.live(id).then_some(Node { scene: self, id })
    }

    /// Resolves a name as Maya does: `|a|b`, `a|b`, `b`, `ns:b`, `:b`.
    pub fn resolve(&self, name: &str) -> Result<NodeId, ResolveError> {
        let encoding = self.layer.encoding();
        if name.is_ascii() || encoding == encoding_rs::UTF_8 {
            return self.model.resolve(name.as_bytes());
        }
        // Names are stored in the file's code page (`箱` is 0x94 0xA0 in cp932).
        let (bytes, _, unmappable) = encoding.encode(name);
        if unmappable {
            return Err(ResolveError::NotFound);
        }
        self.model.resolve(&bytes)
    }

    /// The node a name resolves to, or a located-free error that says why not.
    pub fn get(&self, name: &str) -> crate::Result<Node<'_>> {
        match self.resolve(name) {
            Ok(id) => Ok(Node { scene: self, id }),
            Err(ResolveError::NotFound) => Err(crate::Error::Invalid(format!(
                "no node named '{name}' in the scene"
            ))),
            Err(ResolveError::Invalid) => Err(crate::Error::Invalid(format!(
                "'{name}' is not a valid node name"
            ))),
            Err(ResolveError::Ambiguous(ids)) => {
                Err(crate::Error::Invalid(self.ambiguous_message(name, &ids)))
            }
        }
    }

    /// Why `name` does not resolve when several nodes match: at most
    /// [`AMBIGUOUS_LISTED`] of them, each path cut to its last [`AMBIGUOUS_PATH_LEVELS`]
    /// levels and the name to [`AMBIGUOUS_NAME_BYTES`] bytes, so that the message stays
    /// short whatever the depth of the DAG or the length of the name (issue 17).
    pub fn ambiguous_message(&self, name: &str, ids: &[NodeId]) -> String {
        let paths: Vec<String> = ids
            .iter()
            .take(AMBIGUOUS_LISTED)
            .map(|&id| {
                let (p, whole) = Node { scene: self, id }.path_within(AMBIGUOUS_PATH_LEVELS);
                let p = shorten(&p, AMBIGUOUS_NAME_BYTES).into_owned();
                if whole {
                    p
                } else {
                    format!("...|{p}")
                }
            })
            .collect();
        let more = ids.len().saturating_sub(AMBIGUOUS_LISTED);
        format!(
            "more than one node matches '{}' ({} nodes): {}{}",
            shorten(name, AMBIGUOUS_NAME_BYTES),
            ids.len(),
            paths.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        )
    }

    /// The node a name resolves to, when exactly one does.
    pub fn find(&self, name: &str) -> Option<Node<'_>> {
        self.resolve(name).ok().map(|id| Node { scene: self, id })
    }

    /// Node counts by type, for nodes this file creates.
    pub fn created_type_counts(&self) -> std::collections::BTreeMap<String, usize> {
        let mut counts = std::collections::BTreeMap::new();
        for n in self.nodes().filter(|n| n.origin() == Origin::Created) {
            *counts
                .entry(n.type_name().unwrap_or("?").to_string())
                .or_default() += 1;
        }
        counts
    }

    /// The number of nodes this file creates (live createNode statements).
    pub fn created_count(&self) -> usize {
        self.nodes()
            .filter(|n| n.origin() == Origin::Created)
            .count()
    }
}

/// A node of a [`Scene`]. Cheap to copy.
#[derive(Clone, Copy)]
pub struct Node<'s> {
    pub(crate) scene: &'s Scene,
    pub(crate) id: NodeId,
}

impl std::fmt::Debug for Node<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Node")
            .field("id", &self.id)
            .field("name", &self.name())
            .field("type", &self.type_name())
            .field("origin", &self.origin())
            .finish()
    }
}

impl PartialEq for Node<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.scene, other.scene) && self.id == other.id
    }
}

/// The flags setAttr statements gave an attribute (the last statement that sets each wins).
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct AttrFlags {
    pub keyable: Option<bool>,
    pub locked: Option<bool>,
    pub channel_box: Option<bool>,
    pub altered_value: bool,
    /// `-s`: the multi's size.
    pub size: Option<i64>,
    /// `-type` (continuation chunks inherit it from the first).
    pub type_name: Option<String>,
}

/// An attribute of a node as the file sets it: the setAttr statements (in file order)
/// whose plug is this attribute or an element or child of it.
#[derive(Clone)]
pub struct Attr<'s> {
    pub node: Node<'s>,
    /// The attribute as asked for.
    pub name: String,
    /// The attribute's other name (a dynamic attribute's short or long name).
    pub alias: Option<String>,
    pub statements: Vec<Statement<'s>>,
}

impl std::fmt::Debug for Attr<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Attr")
            .field("node", &self.node.name())
            .field("name", &self.name)
            .field("statements", &self.statements.len())
            .finish()
    }
}

impl<'s> Attr<'s> {
    /// True when a statement's plug is exactly this attribute (by either name).
    fn sets_exactly(&self, s: &Statement<'_>) -> bool {
        plug_of(s).is_some_and(|p| {
            plug_matches(&p, self.name.as_bytes(), true)
                || self
                    .alias
                    .as_deref()
                    .is_some_and(|a| plug_matches(&p, a.as_bytes(), true))
        })
    }

    /// Flags (`-k -l -cb -av -s -type`) as the statements set them.
    pub fn flags(&self) -> AttrFlags {
        let mut f = AttrFlags::default();
        for s in &self.statements {
            let Ok(p) = s.parse() else { continue };
            let bool_flag = |name: &str| p.flag_value(name).and_then(Arg::to_bool);
            if let Some(v) = bool_flag("keyable") {
                f.keyable = Some(v);
            }
            if let Some(v) = bool_flag("lock") {
                f.locked = Some(v);
            }
            if let Some(v) = bool_flag("channelBox") {
                f.channel_box = Some(v);
            }
            f.altered_value |= p.has_flag("alteredValue");
            if let Some(v) = p.flag_value("size").and_then(Arg::to_i64) {
                f.size.get_or_insert(v);
            }
            if let Some(t) = p.flag_value("type") {
                f.type_name
                    .get_or_insert_with(|| String::from_utf8_lossy(&t.bytes()).into_owned());
            }
        }
        f
    }

    /// The plug each statement writes, as written (without the leading dot).
    pub fn plugs(&self) -> Vec<String> {
        self.statements
            .iter()
            .filter_map(|s| plug_of(s))
            .map(|p| String::from_utf8_lossy(&p).into_owned())
            .collect()
    }

    /// The value arguments of every statement, in order (the plug left out).
    pub fn raw_values(&self) -> Vec<Vec<u8>> {
        let mut out = Vec::new();
        for s in &self.statements {
            if let Ok(p) = s.parse() {
                out.extend(p.args.iter().skip(1).map(|a| a.raw.to_vec()));
            }
        }
        out
    }

    /// The numbers of the last statement that sets exactly this attribute (untyped and
    /// numeric-compound values), as written (file units).
    pub fn numbers(&self) -> Option<Vec<f64>> {
        let s = self
            .statements
            .iter()
            .rev()
            .find(|s| self.sets_exactly(s) && s.parse().is_ok_and(|p| p.args.len() > 1))?;
        let p = s.parse().ok()?;
        p.args
            .iter()
            .skip(1)
            .map(|a| a.to_f64().or_else(|| a.to_bool().map(f64::from)))
            .collect()
    }

    /// The string value of the last statement that sets exactly this attribute (decoded
    /// with the file's code page).
    pub fn string(&self) -> Option<String> {
        let s =
            self.statements.iter().rev().find(|s| {
                plug_of(s).is_some_and(|p| plug_matches(&p, self.name.as_bytes(), true))
            })?;
        let p = s.parse().ok()?;
        let a = p.args.get(1).filter(|a| a.is_string())?;
        Some(a.decode(s.document().encoding()))
    }
}

/// The long and short names of dynamic attribute definitions, as
/// [`Node::dynamic_attribute_names`] gives them.
pub(crate) fn dynamic_names(defs: &[crate::schema::AttrDef]) -> Vec<(String, Option<String>)> {
    defs.iter()
        .map(|d| {
            let short = (!d.short.is_empty()).then(|| d.short.clone());
            let long = if d.long.is_empty() {
                d.short.clone()
            } else {
                d.long.clone()
            };
            (long, short)
        })
        .collect()
}

impl<'s> Node<'s> {
    /// This node as the `.mb` chunk reader takes it.
    pub(crate) fn mb_ref(&self) -> super::mb::values::NodeRef<'s> {
        super::mb::values::NodeRef {
            scene: self.scene,
            id: self.id,
            name: self.name_bytes(),
            origin: self.origin(),
            type_name: self.type_name(),
        }
    }

    pub fn id(&self) -> NodeId {
        self.id
    }

    pub fn scene(&self) -> &'s Scene {
        self.scene
    }

    fn data(&self) -> &'s model::NodeData {
        &self.scene.model.nodes[self.id as usize]
    }

    /// The leaf name with its namespace, as bytes in the file's code page.
    pub fn name_bytes(&self) -> &'s [u8] {
        &self.data().name
    }

    /// The leaf name with its namespace (`ns:pCube1`).
    pub fn name(&self) -> String {
        self.scene.decode(self.name_bytes())
    }

    /// The namespace (`ns`; empty for the root namespace).
    pub fn namespace(&self) -> String {
        self.scene.decode(names::namespace(self.name_bytes()))
    }

    /// The node type (`transform`), None when the file never says (nodes of unloaded
    /// references).
    pub fn type_name(&self) -> Option<&'s str> {
        let t = self.scene.model.type_name(self.id)?;
        std::str::from_utf8(t).ok()
    }

    pub fn origin(&self) -> Origin {
        self.data().origin
    }

    /// The reference this node comes from (loaded or not).
    pub fn reference(&self) -> Option<&'s super::Reference> {
        let r = self.data().reference;
        (r != NONE).then(|| self.scene.references.get(r as usize))?
    }

    /// Index of [`Node::reference`] in [`Scene::references`].
    pub fn reference_index(&self) -> Option<usize> {
        let r = self.data().reference;
        (r != NONE).then_some(r as usize)
    }

    /// For a referenced node: the same node in the referenced scene.
    pub fn source(&self) -> Option<Node<'s>> {
        let d = self.data();
        if d.origin != Origin::Referenced || d.source == NONE {
            return None;
        }
        let child = self
            .scene
            .references
            .get(d.reference as usize)?
            .scene
            .as_deref()?;
        child.node(d.source)
    }

    /// The createNode statement.
    pub fn create_statement(&self) -> Option<Statement<'s>> {
        let c = self.data().create;
        (c != NONE).then(|| self.scene.document().get(c))?
    }

    /// `-s`: Maya does not create it again when a node of that name and parent exists.
    pub fn is_shared(&self) -> bool {
        self.data().has(model::SHARED)
    }

    /// `lockNode -l 1`.
    pub fn is_locked(&self) -> bool {
        self.data().has(model::LOCKED)
    }

    /// True for DAG nodes (transforms, shapes).
    pub fn is_dag(&self) -> bool {
        self.data().has(model::DAG)
    }

    /// The UUID from `rename -uid` (in this file, else in the referenced file).
    pub fn uuid(&self) -> Option<String> {
        let u = self.data().uuid;
        if u == NONE {
            return self.source().and_then(|s| s.uuid());
        }
        // A `.mb` node's from its block (no `.ma` form made).
        if let Some(u) =
            super::mb::values::MbValues::of(self.scene).and_then(|m| m.uuid(&self.mb_ref()))
        {
            return u;
        }
        let s = self.scene.document().get(u)?;
        let p = s.parse().ok()?;
        p.args
            .first()
            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
    }

    /// The first DAG parent (None under the world or for DG nodes).
    pub fn parent(&self) -> Option<Node<'s>> {
        self.parents().into_iter().next()
    }

    /// Every DAG parent (several for instanced nodes).
    pub fn parents(&self) -> Vec<Node<'s>> {
        self.scene
            .model
            .parents(self.id)
            .into_iter()
            .map(|id| Node {
                scene: self.scene,
                id,
            })
            .collect()
    }

    /// DAG children in creation order.
    pub fn children(&self) -> Vec<Node<'s>> {
        let d = self.scene.child_lists();
        let i = self.id as usize;
        let (a, b) = (d.start[i] as usize, d.start[i + 1] as usize);
        d.ids[a..b]
            .iter()
            .map(|&id| Node {
                scene: self.scene,
                id,
            })
            .collect()
    }

    /// This node's member statements in this file, in order: the statements of its block
    /// (setAttr, addAttr, rename -uid, lockNode ...), the select statements that open
    /// other blocks for it, setAttrs that name it, parent statements that move it.
    pub fn statements(&self) -> Vec<Statement<'s>> {
        let doc = self.scene.document();
        let mut ids: Vec<StatementId> = self.scene.model.members(self.id).collect();
        if self.scene.document().is_modified()
            && self.scene.model.extra_members.contains_key(&self.id)
        {
            // Edits may have added statements out of id order: sort by document order.
            let order = crate::ascii::edit::positions(doc, &ids);
            let mut with: Vec<(usize, StatementId)> = order.into_iter().zip(ids).collect();
            with.sort_unstable();
            ids = with.into_iter().map(|(_, id)| id).collect();
        }
        ids.into_iter().filter_map(|id| doc.get(id)).collect()
    }

    /// The setAttr statements that apply to this node, in the order Maya runs them: a
    /// referenced node's own (from its file) first, then this file's.
    pub fn set_attr_statements(&self) -> Vec<Statement<'s>> {
        let mut out = self
            .source()
            .map(|s| s.set_attr_statements())
            .unwrap_or_default();
        out.extend(
            self.statements()
                .into_iter()
                .filter(|s| s.command() == Command::SetAttr),
        );
        out
    }

    /// The addAttr statements that define this node's dynamic attributes.
    pub fn add_attr_statements(&self) -> Vec<Statement<'s>> {
        let mut out = self
            .source()
            .map(|s| s.add_attr_statements())
            .unwrap_or_default();
        out.extend(
            self.statements()
                .into_iter()
                .filter(|s| s.command() == Command::AddAttr),
        );
        out
    }

    /// The long and short names of the dynamic attributes (`addAttr -ln -sn`).
    pub fn dynamic_attribute_names(&self) -> Vec<(String, Option<String>)> {
        self.add_attr_statements()
            .iter()
            .filter_map(|s| {
                let p = s.parse().ok()?;
                let s_ = |f: &str| {
                    p.flag_value(f)
                        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
                };
                let long = s_("longName").or_else(|| s_("shortName"))?;
                Some((long, s_("shortName")))
            })
            .collect()
    }

    /// Every spelling of an attribute path: as given, then with its first name's other
    /// spelling (long or short) from the file's `addAttr` or the schema (`imageName` and
    /// `imn`, `translate[0]`... and `t[0]`...).
    pub fn spellings(&self, name: &str) -> Vec<String> {
        self.spellings_with(name, &self.dynamic_attribute_names())
    }

    /// [`Node::spellings`] with the node's dynamic attribute names given.
    pub(crate) fn spellings_with(
        &self,
        name: &str,
        dynamic: &[(String, Option<String>)],
    ) -> Vec<String> {
        let want = name.strip_prefix('.').unwrap_or(name);
        let split = want.find(['.', '[']).unwrap_or(want.len());
        let (head, rest) = want.split_at(split);
        let mut others: Vec<String> = Vec::new();
        for (long, short) in dynamic.iter().cloned() {
            if long == head {
                others.extend(short);
            } else if short.as_deref() == Some(head) {
                others.push(long);
            }
        }
        if others.is_empty() {
            let schema = self.scene.schema();
            if let Some(d) = schema.attribute(self.type_name().unwrap_or("node"), head) {
                others.push(d.long.clone());
                others.push(d.short.clone());
            }
        }
        let mut out = vec![want.to_string()];
        for other in others {
            let s = format!("{other}{rest}");
            if !other.is_empty() && other != head && !out.contains(&s) {
                out.push(s);
            }
        }
        out
    }

    /// The attribute `name` (long or short, `t` / `translate`, `imn` / `imageName`,
    /// elements `vt[3]`, children `uvst[0].uvsp`) as the file sets it; None when no
    /// statement sets it.
    pub fn attr(&self, name: &str) -> Option<Attr<'s>> {
        let spellings = self.spellings(name);
        let statements: Vec<Statement<'s>> = self
            .set_attr_statements()
            .into_iter()
            .filter(|s| {
                plug_of(s).is_some_and(|p| {
                    spellings
                        .iter()
                        .any(|w| plug_matches(&p, w.as_bytes(), false))
                })
            })
            .collect();
        let mut spellings = spellings.into_iter();
        let name = spellings.next().unwrap_or_default();
        (!statements.is_empty()).then(|| Attr {
            node: *self,
            name,
            alias: spellings.next(),
            statements,
        })
    }

    /// Every attribute the file sets on this node, by first component of the plug (`t`,
    /// `vt`, `uvst`), in order of first appearance.
    pub fn attributes(&self) -> Vec<Attr<'s>> {
        let mut order: Vec<Vec<u8>> = Vec::new();
        let mut groups: Vec<Vec<Statement<'s>>> = Vec::new();
        for s in self.set_attr_statements() {
            let Some(p) = plug_of(&s) else { continue };
            let head = split_first_component(&p).0.to_vec();
            match order.iter().position(|h| *h == head) {
                Some(i) => groups[i].push(s),
                None => {
                    order.push(head);
                    groups.push(vec![s]);
                }
            }
        }
        order
            .into_iter()
            .zip(groups)
            .map(|(name, statements)| Attr {
                node: *self,
                name: String::from_utf8_lossy(&name).into_owned(),
                alias: None,
                statements,
            })
            .collect()
    }
}
