//! Reference edits: add a reference, point one at another file, remove one. The model
//! follows through the loader's own path: a new reference goes through the builder (and
//! is loaded when the scene's options load references), a retargeted one is unloaded and
//! resolved (and loaded) again, a removed one leaves with its nodes.

use std::collections::HashSet;

use super::{invalid, EditReport, NewReference};
use crate::ascii::command::Command;
use crate::ascii::edit;
use crate::ascii::format::{Stmt, Value};
use crate::ascii::{text, StatementId};
use crate::names;
use crate::scene::model::{NodeId, NONE};
use crate::scene::references::{PreloadRecord, Reference};
use crate::scene::Scene;
use crate::Result;

impl Scene {
    /// Adds a file reference (preload record, `file -r`, and its reference node), loaded
    /// (with its nodes) when the scene's options load references.
    pub fn add_reference(&mut self, new: &NewReference) -> Result<EditReport> {
        let ns = new.namespace.strip_prefix(':').unwrap_or(&new.namespace);
        if !names::is_valid_namespace(ns.as_bytes()) {
            return Err(invalid(format!(
                "'{}' is not a valid namespace",
                new.namespace
            )));
        }
        if self.find_reference(ns).is_some() {
            return Err(invalid(format!("a reference with namespace '{ns}' exists")));
        }
        let rfn = new
            .reference_node
            .clone()
            .unwrap_or_else(|| format!("{}RN", ns.replace(':', "_")));
        if !names::is_valid_node_name(rfn.as_bytes())
            || !self.model.named(rfn.as_bytes()).is_empty()
        {
            return Err(invalid(format!(
                "'{rfn}' cannot be the reference node's name"
            )));
        }
        let file_type = new.file_type.clone().unwrap_or_else(|| {
            if new.path.to_ascii_lowercase().ends_with(".mb") {
                "mayaBinary".into()
            } else {
                "mayaAscii".into()
            }
        });
        let options = new.options.clone().unwrap_or_else(|| "v=0;".into());
        let path = self.encode(&new.path);
        let record = |reference: bool| {
            let mut s = Stmt::new("file");
            if reference {
                s = s.switch("r");
            } else {
                s = s.flag("rdi", [Value::Int(1)]);
            }
            s = s.flag("ns", [ns]);
            if reference && new.deferred {
                s = s.flag("dr", [Value::Int(1)]);
            }
            s.flag("rfn", [rfn.as_str()])
                .flag("op", [options.as_str()])
                .flag("typ", [file_type.as_str()])
                .arg(Value::Str(path.clone()))
        };
        let mut report = EditReport::default();
        let pre = self.stmt_text(&record(false));
        let refr = self.stmt_text(&record(true));
        let last_file = edit::header_end(self.document(), &[Command::File]);
        let a = edit::insert_after_or_start(self.doc_mut(), last_file, pre)?;
        let b = self.doc_mut().insert_after(a, refr)?;
        report.inserted.extend([a, b]);
        let node = Stmt::new("createNode")
            .arg(Value::Word("reference".into()))
            .flag("n", [rfn.as_str()]);
        let node_text = self.stmt_text(&node);
        let doc = self.document();
        let anchor = edit::create_section_end(doc)
            .or_else(|| edit::node_section_end(doc))
            .unwrap_or(b);
        let c = self.doc_mut().insert_after(anchor, node_text)?;
        let ed = format!(
            "setAttr \".ed\" -type \"dataReferenceEdits\" {}{}\t\t{}{}\t\t{} 0;",
            String::from_utf8_lossy(self.document().newline().bytes()),
            "",
            String::from_utf8_lossy(&text::quote(rfn.as_bytes())),
            String::from_utf8_lossy(self.document().newline().bytes()),
            String::from_utf8_lossy(&text::quote(rfn.as_bytes())),
        );
        let d = self.doc_mut().insert_after(c, ed)?;
        let e = self.doc_mut().insert_after(d, "lockNode -l 1 ;")?;
        report.inserted.extend([c, d, e]);
        // The tables, as loading would make them from these statements.
        let opener = crate::io::Opener::new();
        let mut builder = self.builder(&opener);
        builder.preload(PreloadRecord {
            statement: a,
            depth: 1,
            namespace: Some(ns.to_string()),
            reference_node: Some(rfn.clone()),
            path: new.path.clone(),
            deferred: false,
        });
        builder.reference(Reference::new(
            b,
            new.path.clone(),
            Some(ns.to_string()),
            Some(rfn.clone()),
            Some(file_type),
            Some(options),
            new.deferred,
        ));
        let node = builder.new_node(c, b"reference", rfn.as_bytes(), NONE, false);
        builder.set_current(node);
        builder.attribute(d, None);
        builder.lock(e, &[], true);
        Ok(self.edited(report))
    }

    fn reference_or_err(&self, key: &str) -> Result<usize> {
        self.find_reference(key)
            .ok_or_else(|| invalid(format!("no reference with node, namespace or path '{key}'")))
    }

    /// Points a reference at another file (its `file -r` and preload records); the
    /// reference is resolved again, and loaded again when it was.
    pub fn retarget_reference(&mut self, key: &str, new_path: &str) -> Result<EditReport> {
        let i = self.reference_or_err(key)?;
        let r = &self.references[i];
        let mut stmts = vec![r.statement];
        stmts.extend(r.preload);
        let old_path = r.path.clone();
        let lower = new_path.to_ascii_lowercase();
        let new_type = if lower.ends_with(".mb") {
            Some("mayaBinary")
        } else if lower.ends_with(".ma") || lower.ends_with(".ma.gz") {
            Some("mayaAscii")
        } else {
            None
        };
        let path = self.encode(new_path);
        let mut report = EditReport::default();
        for sid in stmts {
            let edits = {
                let s = self
                    .document()
                    .get(sid)
                    .ok_or_else(|| invalid("statement gone"))?;
                let p = s.parse()?;
                let mut edits = Vec::new();
                if let Some(last) = p.args.last() {
                    if String::from_utf8_lossy(&last.bytes()) == old_path {
                        edits.push((last.span.clone(), text::quote(&path)));
                    }
                }
                if let (Some(t), Some(a)) = (new_type, p.flag_value("type")) {
                    if *a.bytes() != *t.as_bytes() {
                        edits.push((a.span.clone(), text::quote(t.as_bytes())));
                    }
                }
                edits
            };
            if !edits.is_empty() {
                edit::splice(self.doc_mut(), sid, edits)?;
                report.changed.push(sid);
            }
        }
        // The tables: the reference record, unloaded, then resolved (and loaded) afresh.
        self.unload_reference(i);
        let r = &mut self.references[i];
        r.path = new_path.to_string();
        if let (Some(t), Some(_)) = (new_type, &r.file_type) {
            r.file_type = Some(t.to_string());
        }
        for p in &mut r.nested {
            if p.path == old_path {
                p.path = new_path.to_string();
            }
        }
        let opener = crate::io::Opener::new();
        crate::scene::references::load(&mut self.builder(&opener), i);
        Ok(self.edited(report))
    }

    /// Removes a reference: its `file` statements, its reference node, and every statement
    /// of this file that names its nodes (selects and their blocks, connections,
    /// relationships, parent statements).
    pub fn remove_reference(&mut self, key: &str) -> Result<EditReport> {
        let i = self.reference_or_err(key)?;
        let r = &self.references[i];
        let mut doomed: HashSet<StatementId> = HashSet::new();
        doomed.insert(r.statement);
        doomed.extend(r.preload);
        doomed.extend(r.nested.iter().map(|n| n.statement));
        let rfn = r.reference_node.clone();
        let mut nodes: HashSet<NodeId> = (0..self.model.nodes.len() as NodeId)
            .filter(|&n| self.model.live(n) && self.model.nodes[n as usize].reference == i as u32)
            .collect();
        if let Some(rfn) = &rfn {
            if let Ok(id) = self.model.resolve(rfn.as_bytes()) {
                nodes.insert(id);
                let create = self.model.nodes[id as usize].create;
                if create != NONE {
                    doomed.insert(create);
                }
            }
        }
        self.statements_about(&nodes, &mut doomed);
        let report = self.delete_statements(doomed)?;
        // The tables: the reference and everything of it goes.
        self.model.kill_connections_where(|c| {
            c.reference == i as u32 || nodes.contains(&c.src) || nodes.contains(&c.dst)
        });
        self.model.kill_relationships_where(|r| {
            nodes.contains(&r.owner) || r.members.iter().any(|m| nodes.contains(m))
        });
        for &n in &nodes {
            self.model.remove(n);
        }
        self.references.remove(i);
        self.model.forget_reference(i as u32);
        Ok(self.edited(report))
    }
}
