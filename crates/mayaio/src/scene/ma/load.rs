//! The .ma layer's loader: one pass over a document's statements in order, feeding the
//! scene model through its builder ([`crate::scene::build::ModelBuilder`]). Each statement
//! is one record; its id is the statement id.
//!
//! Only the structural statements are parsed (createNode, rename, select, parent,
//! connectAttr, relationship, file, requires, currentUnit, fileInfo, lockNode); a setAttr
//! contributes only its plug's node part, found with the allocation-free lexer without
//! reading its value ([`crate::ascii::light`]). Values are decoded when asked for.

use crate::ascii::command::Command;
use crate::ascii::light;
use crate::ascii::parse::Parsed;
use crate::ascii::{Document, Statement, StatementId};
use crate::diagnostic::Code;
use crate::error::{Diagnostic, Severity};
use crate::scene::build::{
    ModelBuilder, ParentMode, CONNECT_FORCE, CONNECT_LOCK, CONNECT_NEXT_AVAILABLE,
};
use crate::scene::references::{PreloadRecord, Reference};
use crate::scene::Requirement;
use crate::units::{AngularUnit, LinearUnit, TimeUnit, Units};

/// Feeds every statement of `doc` to the builder, in file order.
pub(crate) fn load(doc: &Document, b: &mut ModelBuilder<'_>) {
    let creates = doc
        .statements()
        .filter(|s| s.command() == Command::CreateNode)
        .count();
    b.reserve(creates + 64, doc.len().saturating_sub(creates));
    let mut units = Units::default();
    for s in doc.statements() {
        statement(&s, b, &mut units);
    }
}

/// Feeds one statement to the builder (`units`: those in force before it).
pub(crate) fn statement(s: &Statement<'_>, b: &mut ModelBuilder<'_>, units: &mut Units) {
    let id = s.id();
    match s.command() {
        Command::SetAttr => {
            let plug = light::first_arg(Command::SetAttr, s.text(), s.document().code_page());
            match plug.as_deref() {
                // An absolute plug (`setAttr "pCube1.tx" 1;`) names its node itself.
                Some(p) if !p.starts_with(b".") && !p.is_empty() => {
                    let node = crate::names::split_plug(p).0;
                    b.attribute(id, Some(node));
                }
                _ => b.attribute(id, None),
            }
        }
        Command::ConnectAttr | Command::DisconnectAttr => link(s, b),
        Command::CreateNode => create_node(s, b),
        Command::Rename => rename(s, b),
        Command::Select => {
            let name = parsed(s, b).and_then(|p| p.args.first().map(|a| a.bytes().into_owned()));
            match name {
                Some(n) => {
                    b.select(id, &n);
                }
                None => b.set_current(crate::scene::model::NONE),
            }
        }
        Command::AddAttr | Command::Instanceable => b.member_of_current(id, s.command().name()),
        Command::LockNode => lock_node(s, b),
        Command::Parent => parent(s, b),
        Command::Relationship => {
            let Some(p) = parsed(s, b) else { return };
            let names: Vec<Vec<u8>> = p
                .args
                .iter()
                .skip(1)
                .map(|a| a.bytes().into_owned())
                .collect();
            match names.split_first() {
                Some((owner, members)) => b.relationship(id, owner, members),
                None => b.problem(
                    id,
                    Severity::Error,
                    Code::RelationshipArguments,
                    "relationship needs a type and an owner",
                ),
            }
        }
        Command::File => file(s, b),
        Command::Requires => {
            if let Some(p) = parsed(s, b) {
                b.requires(requirement(id, &p));
            }
        }
        Command::CurrentUnit => {
            if let Some(p) = parsed(s, b) {
                *units = current_unit(&p, units.clone(), b, id);
                b.units(id, units.clone());
            }
        }
        Command::FileInfo => {
            if let Some(p) = parsed(s, b) {
                file_info(id, &p, b);
            }
        }
        Command::DataStructure | Command::ApplyMetadata => {}
        Command::Other => b.foreign(id),
    }
}

/// The statement parsed, or None with an `unparsable-statement` problem.
fn parsed<'d>(s: &Statement<'d>, b: &mut ModelBuilder<'_>) -> Option<Parsed<'d>> {
    match s.parse() {
        Ok(p) => Some(p),
        Err(e) => {
            let mut d = Diagnostic::new(
                Severity::Error,
                Code::UnparsableStatement,
                s.location(),
                e.to_string(),
            );
            if let Some(loc) = e.location() {
                d.location = loc.clone();
            }
            b.diagnostic(d);
            None
        }
    }
}

fn string_arg(p: &Parsed<'_>, i: usize) -> Option<String> {
    p.args
        .get(i)
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
}

fn flag_string(p: &Parsed<'_>, name: &str) -> Option<String> {
    p.flag_value(name)
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
}

/// A `requires` statement as a requirement.
pub(crate) fn requirement(id: StatementId, p: &Parsed<'_>) -> Requirement {
    let list = |flag: &str| -> Vec<String> {
        p.flag_values(flag)
            .flat_map(|args| args.iter())
            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
            .collect()
    };
    Requirement {
        statement: id,
        plugin: string_arg(p, 0).unwrap_or_default(),
        version: string_arg(p, 1).unwrap_or_default(),
        node_types: list("nodeType"),
        data_types: list("dataType"),
    }
}

fn file_info(id: StatementId, p: &Parsed<'_>, b: &mut ModelBuilder<'_>) {
    if let Some(key) = flag_string(p, "remove") {
        b.remove_file_info(&key);
        return;
    }
    if let (Some(key), Some(value)) = (string_arg(p, 0), string_arg(p, 1)) {
        b.file_info(id, key, value);
    }
}

/// The units after a `currentUnit` statement (unknown names are warnings and change
/// nothing).
fn current_unit(
    p: &Parsed<'_>,
    mut units: Units,
    b: &mut ModelBuilder<'_>,
    id: StatementId,
) -> Units {
    if let Some(l) = flag_string(p, "linear") {
        match LinearUnit::parse(&l) {
            Some(u) => units.linear = u,
            None => b.problem(
                id,
                Severity::Warning,
                Code::UnknownUnit,
                format!("unknown linear unit '{l}'"),
            ),
        }
    }
    if let Some(a) = flag_string(p, "angle") {
        match AngularUnit::parse(&a) {
            Some(u) => units.angular = u,
            None => b.problem(
                id,
                Severity::Warning,
                Code::UnknownUnit,
                format!("unknown angular unit '{a}'"),
            ),
        }
    }
    if let Some(t) = flag_string(p, "time") {
        match TimeUnit::parse(&t) {
            Some(u) => units.time = u,
            None => b.problem(
                id,
                Severity::Warning,
                Code::UnknownUnit,
                format!("unknown time unit '{t}'"),
            ),
        }
    }
    units
}

fn create_node(s: &Statement<'_>, b: &mut ModelBuilder<'_>) {
    let Some(c) = light::create_node(s.text(), s.document().code_page()) else {
        // Let the full parser say what is wrong.
        if parsed(s, b).is_some() {
            b.problem(
                s.id(),
                Severity::Error,
                Code::MissingType,
                "createNode without a node type",
            );
        }
        b.set_current(crate::scene::model::NONE);
        return;
    };
    b.create_node(
        s.id(),
        &c.type_name,
        c.name.as_deref(),
        c.parent.as_deref(),
        c.shared,
    );
}

fn rename(s: &Statement<'_>, b: &mut ModelBuilder<'_>) {
    // `rename -uid "..."` is one per node: keep the statement, read the UUID on demand.
    // Maya writes `-uid`; `-uuid` is the same flag's long name.
    let is_uid = memchr::memmem::find(s.text(), b"-uid").is_some()
        || memchr::memmem::find(s.text(), b"-uuid").is_some();
    if is_uid {
        b.uuid(s.id());
        return;
    }
    let Some(p) = parsed(s, b) else { return };
    match p.args.as_slice() {
        [old, new, ..] => b.rename(s.id(), Some(&old.bytes()), &new.bytes()),
        [new] => b.rename(s.id(), None, &new.bytes()),
        [] => {}
    }
}

fn lock_node(s: &Statement<'_>, b: &mut ModelBuilder<'_>) {
    let Some(p) = parsed(s, b) else { return };
    let lock = p
        .flag_value("lock")
        .is_none_or(|a| a.to_bool() != Some(false));
    let targets: Vec<Vec<u8>> = p.args.iter().map(|a| a.bytes().into_owned()).collect();
    b.lock(s.id(), &targets, lock);
}

fn parent(s: &Statement<'_>, b: &mut ModelBuilder<'_>) {
    let Some(p) = parsed(s, b) else { return };
    let world = p.has_flag("world");
    let mode = if p.has_flag("removeObject") {
        ParentMode::Remove
    } else if p.has_flag("addObject") {
        ParentMode::Add
    } else {
        ParentMode::Move
    };
    let names: Vec<Vec<u8>> = p.args.iter().map(|a| a.bytes().into_owned()).collect();
    let (children, parent_name) = if world || mode == ParentMode::Remove {
        (&names[..], None)
    } else {
        match names.split_last() {
            Some((last, rest)) if !rest.is_empty() => (rest, Some(last.as_slice())),
            _ => {
                b.problem(
                    s.id(),
                    Severity::Error,
                    Code::ParentArguments,
                    "parent needs a child and a parent (or -w)",
                );
                return;
            }
        }
    };
    b.parent(s.id(), children, parent_name, mode);
}

fn link(s: &Statement<'_>, b: &mut ModelBuilder<'_>) {
    let command = s.command();
    let Some(l) = light::link(command, s.text(), s.document().code_page()) else {
        // Let the full parser say what is wrong.
        if parsed(s, b).is_some() {
            b.problem(
                s.id(),
                Severity::Error,
                Code::LinkArguments,
                format!("{command} needs two plugs"),
            );
        }
        return;
    };
    if command == Command::DisconnectAttr {
        b.disconnect(s.id(), &l.src, &l.dst);
        return;
    }
    let mut flags = 0;
    if l.next_available {
        flags |= CONNECT_NEXT_AVAILABLE;
    }
    if l.force {
        flags |= CONNECT_FORCE;
    }
    if l.lock == Some(true) {
        flags |= CONNECT_LOCK;
    }
    b.connect(s.id(), &l.src, &l.dst, flags);
}

/// A `file` statement: a preload record (`-rdi`) or a reference (`-r`); other `file`
/// commands are ignored.
fn file(s: &Statement<'_>, b: &mut ModelBuilder<'_>) {
    let Some(p) = parsed(s, b) else { return };
    let path = p
        .args
        .last()
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
        .unwrap_or_default();
    let deferred = p
        .flag_value("deferReference")
        .and_then(|a| a.to_bool())
        .unwrap_or(false);
    if let Some(depth) = p.flag_value("referenceDepthInfo") {
        let depth = depth.to_i64().unwrap_or(1).clamp(0, u32::MAX as i64) as u32;
        b.preload(PreloadRecord {
            statement: s.id(),
            depth,
            namespace: flag_string(&p, "namespace"),
            reference_node: flag_string(&p, "referenceNode"),
            path,
            deferred,
        });
        return;
    }
    if !p.has_flag("reference") {
        return;
    }
    let mut reference = Reference::new(
        s.id(),
        path,
        flag_string(&p, "namespace"),
        flag_string(&p, "referenceNode"),
        flag_string(&p, "type"),
        flag_string(&p, "options"),
        deferred,
    );
    reference.prefix = flag_string(&p, "renamingPrefix");
    b.reference(reference);
}
