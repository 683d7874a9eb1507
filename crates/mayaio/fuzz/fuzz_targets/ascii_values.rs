//! Value decoding on arbitrary input: parse (lenient) -> decode every setAttr with the
//! walker, every run of chunks with `decode_chunks`, every mesh node's values with
//! `Mesh::from_set_attrs` -> never panics. Each value that decodes is written back in
//! Maya's style (in place of its statement, so the same node, dynamic attributes and
//! units apply) and must decode again to the same value (for statements that parse: the
//! decoder also reads some that do not, and keeps their opaque payloads as written).
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::scene::mesh::Mesh;
use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::{
    apply_current_unit, decode_chunks, peek_plug, set_attr_stmts, DecodeContext, SetAttr, Walker,
    WriteOptions,
};
use mayaio::ascii::{Command, Document, ReadOptions, StatementId};
use mayaio::units::Units;

/// Compared by their debug text: NaN written back as `nan` is the same NaN. Spans
/// (`span: 147..194`, where a piece of a reference edit stood in its statement) are
/// positions in the text, not part of the value: Maya's spacing and ours differ.
fn same(a: &SetAttr, b: &SetAttr) -> bool {
    without_spans(&format!("{:?}", a.value)) == without_spans(&format!("{:?}", b.value))
}

fn without_spans(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("span: ") {
        out.push_str(&rest[..i]);
        let after = &rest[i + 6..];
        let end = after
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(after.len());
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

fuzz_target!(|data: &[u8]| {
    let options = ReadOptions { lenient: true, threads: 1 };
    let Ok(doc) = Document::parse_with(data.to_vec(), &options) else {
        return;
    };
    let schema = Schema::builtin();
    let mut decoded: Vec<(StatementId, SetAttr)> = Vec::new();
    Walker::new(&doc, schema).for_each(|stmt, r| {
        // The round trip is promised for statements of the grammar; the decoder also reads
        // some that are not (an opaque payload is kept as the tokens it found).
        if let (Ok(s), true) = (r, stmt.parse().is_ok()) {
            decoded.push((stmt.id(), s));
        }
    });
    chunks_and_meshes(&doc, schema);

    // Write every decoded value back in place and decode the document again.
    let style = doc.style();
    let units = Units::default();
    let opts = |s: &SetAttr| WriteOptions {
        // One statement per value, so that it can take its statement's place.
        chunk_values: 1 << 40,
        chunk_faces: 1 << 40,
        ..WriteOptions::from_set_attr(s)
    };
    let mut edited = Document::parse_with(data.to_vec(), &options).expect("read twice");
    let mut rewritten: Vec<(StatementId, &SetAttr)> = Vec::new();
    for (id, s) in &decoded {
        let Some(v) = &s.value else { continue };
        let _ = (v.to_internal(&units), v.to_file_units(&units), v.type_name());
        let stmts = set_attr_stmts(&s.plug, v, &opts(s), &style);
        // Several statements only for sparse element ranges (one per range): each must
        // read back as a statement; the value comparison covers single statements.
        for st in &stmts {
            let text = st.to_bytes(&style);
            if let Err(e) = Document::parse(text.clone()) {
                panic!("written back, {} does not parse: {e}\n{}", s.plug, String::from_utf8_lossy(&text));
            }
        }
        if let [one] = stmts.as_slice() {
            let text = one.to_bytes(&style);
            if let Err(e) = edited.replace(*id, &text) {
                panic!("written back, {} is refused: {e}\n{}", s.plug, String::from_utf8_lossy(&text));
            }
            rewritten.push((*id, s));
        }
    }
    let mut again: std::collections::HashMap<StatementId, SetAttr> = Default::default();
    Walker::new(&edited, schema).for_each(|stmt, r| {
        if let Ok(s) = r {
            again.insert(stmt.id(), s);
        }
    });
    for (id, s) in rewritten {
        let text = edited.get(id).map(|t| String::from_utf8_lossy(t.text()).into_owned());
        let Some(b) = again.get(&id) else {
            panic!("written back, {} no longer decodes: {text:?}", s.plug);
        };
        assert!(same(s, b), "{} changed: {:?} -> {:?}\n{text:?}", s.plug, s.value, b.value);
    }
});

/// Runs of setAttr statements of one attribute (same plug but for the last index) are
/// decoded together; each node's merged values of a mesh node make a mesh.
fn chunks_and_meshes(doc: &Document, schema: &Schema) {
    let mut units = Units::default();
    let mut node_type: Option<String> = None;
    let mut run: Vec<StatementId> = Vec::new();
    let mut run_base: Option<String> = None;
    let mut merged: Vec<SetAttr> = Vec::new();
    let flush_run = |run: &mut Vec<StatementId>, merged: &mut Vec<SetAttr>, t: &Option<String>, u: &Units| {
        if run.is_empty() {
            return;
        }
        let ctx = DecodeContext::new(schema, u).with_node_type(t.as_deref());
        if let Ok(s) = decode_chunks(run.iter().filter_map(|&id| doc.get(id)), &ctx) {
            merged.push(s);
        }
        run.clear();
    };
    let flush_node = |merged: &mut Vec<SetAttr>, t: &Option<String>, u: &Units| {
        if t.as_deref() == Some("mesh") && !merged.is_empty() {
            if let Ok(m) = Mesh::from_set_attrs(merged.iter()) {
                let _ = (m.vertex_count(), m.face_count(), m.edge_count(), m.to_internal(u));
                let faces = merged.iter().find_map(|a| match &a.value {
                    Some(mayaio::ascii::value::Value::PolyFaces(p)) => Some((**p).clone()),
                    _ => None,
                });
                let _ = m.problems(faces.as_ref());
            }
        }
        merged.clear();
    };
    for s in doc.statements() {
        match s.command() {
            Command::CreateNode | Command::Select => {
                flush_run(&mut run, &mut merged, &node_type, &units);
                flush_node(&mut merged, &node_type, &units);
                run_base = None;
                node_type = (s.command() == Command::CreateNode)
                    .then(|| s.parse().ok())
                    .flatten()
                    .and_then(|p| p.args.first().map(|a| String::from_utf8_lossy(&a.bytes()).into_owned()));
            }
            Command::CurrentUnit => {
                let _ = apply_current_unit(&s, &mut units);
            }
            Command::SetAttr => {
                let base = peek_plug(s.text()).map(|p| p.without_last_index().to_string());
                if base.is_none() || base != run_base {
                    flush_run(&mut run, &mut merged, &node_type, &units);
                }
                run.push(s.id());
                run_base = base;
            }
            _ => {}
        }
    }
    flush_run(&mut run, &mut merged, &node_type, &units);
    flush_node(&mut merged, &node_type, &units);
}
