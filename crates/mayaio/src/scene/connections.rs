//! Connections and relationships: per node or plug, and traversal upstream or downstream
//! with depth and type filters.

use std::collections::VecDeque;

use super::model::{self, ConnData, NONE};
use super::node::Node;
use super::plug::plug_matches;
use super::references::plug_attrs;
use super::{Reference, Scene};
use crate::ascii::{Document, Statement};
use crate::names;

/// The statement of a connection, following references down to the file that holds it.
fn statement_of<'s>(
    doc: &'s Document,
    refs: &'s [Reference],
    c: &ConnData,
) -> Option<Statement<'s>> {
    if c.reference == NONE {
        return doc.get(c.stmt);
    }
    let child = refs.get(c.reference as usize)?.scene.as_deref()?;
    let inner = child.model.connections.get(c.source as usize)?;
    statement_of(child.document(), &child.references, inner)
}

/// Which way to follow connections.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Towards sources (what drives this).
    Upstream,
    /// Towards destinations (what this drives).
    Downstream,
    /// Both ways.
    Both,
}

/// One connection `src.attr -> dst.attr`.
#[derive(Clone)]
pub struct Connection<'s> {
    pub(crate) scene: &'s Scene,
    pub(crate) index: u32,
}

impl std::fmt::Debug for Connection<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Connection({} -> {})",
            self.source_plug(),
            self.destination_plug()
        )
    }
}

impl<'s> Connection<'s> {
    fn data(&self) -> &'s ConnData {
        &self.scene.model.connections[self.index as usize]
    }

    /// Index among the scene's connections (stable).
    pub fn index(&self) -> u32 {
        self.index
    }

    pub fn source(&self) -> Node<'s> {
        Node {
            scene: self.scene,
            id: self.data().src,
        }
    }

    pub fn destination(&self) -> Node<'s> {
        Node {
            scene: self.scene,
            id: self.data().dst,
        }
    }

    /// The connectAttr statement (in this file or a referenced one).
    pub fn statement(&self) -> Option<Statement<'s>> {
        statement_of(self.scene.document(), &self.scene.references, self.data())
    }

    fn attrs(&self) -> (String, String) {
        match plug_attrs(&self.scene.layer, &self.scene.references, self.data()) {
            Some((a, b)) => (self.scene.decode(&a), self.scene.decode(&b)),
            None => (String::new(), String::new()),
        }
    }

    /// The source attribute as written (`outColor`, `wm[0]`).
    pub fn source_attr(&self) -> String {
        self.attrs().0
    }

    pub fn destination_attr(&self) -> String {
        self.attrs().1
    }

    /// `node.attr` with the node's shortest unique name.
    pub fn source_plug(&self) -> String {
        format!("{}.{}", self.source().short_name(), self.source_attr())
    }

    pub fn destination_plug(&self) -> String {
        format!(
            "{}.{}",
            self.destination().short_name(),
            self.destination_attr()
        )
    }

    /// `-na`.
    pub fn next_available(&self) -> bool {
        self.data().flags & model::NEXT_AVAILABLE != 0
    }

    /// `-f`.
    pub fn force(&self) -> bool {
        self.data().flags & model::FORCE != 0
    }

    /// `-l on`.
    pub fn locked(&self) -> bool {
        self.data().flags & model::LOCK != 0
    }

    /// The reference that made this connection (None: this file).
    pub fn reference_index(&self) -> Option<usize> {
        let r = self.data().reference;
        (r != NONE).then_some(r as usize)
    }
}

/// A `relationship` statement.
#[derive(Debug, Clone)]
pub struct Relationship<'s> {
    pub statement: Statement<'s>,
    /// `link`, `shadowLink`, `ignore` ...
    pub kind: String,
    pub owner: Option<Node<'s>>,
    pub members: Vec<Node<'s>>,
}

/// Limits of a traversal.
#[derive(Debug, Clone, Default)]
pub struct TraverseOptions {
    /// Hops to follow (0: no limit).
    pub max_depth: usize,
    /// Report only nodes of these types (the traversal still passes through others).
    pub types: Vec<String>,
    /// Start from this attribute of the start node only (`t`, `outColor`); the hops
    /// after the first follow whole nodes.
    pub attr: Option<String>,
}

/// A node reached by a traversal, how far away, and the connection that led there.
#[derive(Debug, Clone)]
pub struct Hop<'s> {
    pub node: Node<'s>,
    pub depth: usize,
    pub via: Connection<'s>,
}

impl Scene {
    /// Every live connection (this file's and loaded references').
    pub fn connections(&self) -> impl Iterator<Item = Connection<'_>> + '_ {
        self.model
            .connections
            .iter()
            .enumerate()
            .filter(|(_, c)| c.flags & model::CONN_DELETED == 0)
            .map(|(i, _)| Connection {
                scene: self,
                index: i as u32,
            })
    }

    /// The number of connectAttr statements of this file that are in effect.
    pub fn own_connection_count(&self) -> usize {
        self.model
            .connections
            .iter()
            .filter(|c| c.flags & model::CONN_DELETED == 0 && c.reference == NONE)
            .count()
    }

    /// The `relationship` statements.
    pub fn relationships(&self) -> Vec<Relationship<'_>> {
        self.model
            .relationships
            .iter()
            .filter(|r| !r.deleted)
            .filter_map(|r| {
                let statement = self.document().get(r.stmt)?;
                let kind = statement
                    .parse()
                    .ok()
                    .and_then(|p| p.args.first().map(|a| self.decode(&a.bytes())))
                    .unwrap_or_default();
                Some(Relationship {
                    statement,
                    kind,
                    owner: self.node(r.owner),
                    members: r.members.iter().filter_map(|&m| self.node(m)).collect(),
                })
            })
            .collect()
    }

    /// Connections into or out of a plug (`pCube1.t`) or a whole node (`pCube1`).
    pub fn plug_connections(
        &self,
        plug: &str,
        direction: Direction,
    ) -> crate::Result<Vec<Connection<'_>>> {
        let (node, attr) = names::split_plug(plug.as_bytes());
        let node = self.get(&String::from_utf8_lossy(node))?;
        let attr = (!attr.is_empty()).then(|| String::from_utf8_lossy(attr).into_owned());
        Ok(node.connections(direction, attr.as_deref()))
    }

    /// Follows connections from a node: breadth first, each node once.
    pub fn traverse<'s>(
        &'s self,
        start: Node<'s>,
        direction: Direction,
        options: &TraverseOptions,
    ) -> Vec<Hop<'s>> {
        let mut out = Vec::new();
        let mut seen = vec![false; self.model.nodes.len()];
        seen[start.id as usize] = true;
        let mut queue: VecDeque<(Node<'s>, usize)> = VecDeque::new();
        queue.push_back((start, 0));
        let wanted = |n: &Node<'_>| {
            options.types.is_empty()
                || n.type_name()
                    .is_some_and(|t| options.types.iter().any(|w| w == t))
        };
        while let Some((node, depth)) = queue.pop_front() {
            if options.max_depth > 0 && depth >= options.max_depth {
                continue;
            }
            let attr = if depth == 0 {
                options.attr.as_deref()
            } else {
                None
            };
            for c in node.connections(direction, attr) {
                let next = if c.destination().id == node.id && direction != Direction::Downstream {
                    c.source()
                } else {
                    c.destination()
                };
                let next = if next.id == node.id { c.source() } else { next };
                if std::mem::replace(&mut seen[next.id as usize], true) {
                    continue;
                }
                if wanted(&next) {
                    out.push(Hop {
                        node: next,
                        depth: depth + 1,
                        via: c.clone(),
                    });
                }
                queue.push_back((next, depth + 1));
            }
        }
        out
    }
}

impl<'s> Node<'s> {
    fn adjacent(&self, incoming: bool) -> Vec<Connection<'s>> {
        let d = self.scene.connection_lists();
        let (start, ids) = if incoming {
            (&d.in_start, &d.in_ids)
        } else {
            (&d.out_start, &d.out_ids)
        };
        let i = self.id as usize;
        let (a, b) = (start[i] as usize, start[i + 1] as usize);
        ids[a..b]
            .iter()
            .map(|&index| Connection {
                scene: self.scene,
                index,
            })
            .collect()
    }

    /// Connections into this node.
    pub fn incoming(&self) -> Vec<Connection<'s>> {
        self.adjacent(true)
    }

    /// Connections out of this node.
    pub fn outgoing(&self) -> Vec<Connection<'s>> {
        self.adjacent(false)
    }

    /// Connections in a direction, optionally only those at attribute `attr` (long or
    /// short name; elements and children of it count).
    pub fn connections(&self, direction: Direction, attr: Option<&str>) -> Vec<Connection<'s>> {
        let mut out = Vec::new();
        if direction != Direction::Downstream {
            out.extend(self.incoming().into_iter().filter(|c| {
                attr.is_none_or(|a| {
                    plug_matches(c.destination_attr().as_bytes(), a.as_bytes(), false)
                })
            }));
        }
        if direction != Direction::Upstream {
            out.extend(self.outgoing().into_iter().filter(|c| {
                attr.is_none_or(|a| plug_matches(c.source_attr().as_bytes(), a.as_bytes(), false))
            }));
        }
        out
    }

    /// The node connected into `attr` (the source of its incoming connection), if any.
    pub fn input(&self, attr: &str) -> Option<Connection<'s>> {
        self.connections(Direction::Upstream, Some(attr))
            .into_iter()
            .next()
    }
}
