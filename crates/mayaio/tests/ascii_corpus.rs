//! The shared corpus of real Maya-written .ma files: lossless round trips, every statement
//! parsed, the validator quiet, single edits local, streaming and parallel reads identical.

mod common;

use std::path::PathBuf;

use mayaio::ascii::{self, Command, Document, ReadOptions, StatementReader, Value};

fn corpus() -> Vec<PathBuf> {
    let Some(shared) = common::shared() else {
        return Vec::new();
    };
    let files = common::files_with_suffix(&shared.join("corpus/ma"), &[".ma"]);
    assert_eq!(
        files.len(),
        167,
        "the shared corpus should hold 167 .ma files"
    );
    files
}

fn read(path: &PathBuf) -> (Vec<u8>, Document) {
    let bytes = std::fs::read(path).unwrap();
    let doc = ascii::read(path.to_str().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    (bytes, doc)
}

#[test]
fn every_file_round_trips_byte_for_byte() {
    for path in corpus() {
        let (bytes, doc) = read(&path);
        assert_eq!(doc.to_bytes(), bytes, "{}", path.display());
        assert!(doc.header().has_signature, "{}", path.display());
        assert!(!doc.is_empty());
        // A forced edit that changes nothing semantically still reproduces the bytes:
        // replacing a statement by its own text.
        let mut doc = doc;
        let last = doc.ids().last().copied().unwrap();
        let text = doc.get(last).unwrap().text().to_vec();
        doc.replace(last, &text).unwrap();
        assert!(doc.is_modified());
        assert_eq!(doc.to_bytes(), bytes, "{}", path.display());
    }
}

#[test]
fn every_statement_parses_and_every_value_decodes() {
    let mut statements = 0usize;
    let mut by_command = std::collections::BTreeMap::new();
    for path in corpus() {
        let (bytes, doc) = read(&path);
        let encoding = doc.encoding();
        for s in doc.statements() {
            let p = s.parse().unwrap_or_else(|e| panic!("{e}"));
            assert_ne!(p.command, Command::Other, "{}", s.location());
            assert_eq!(
                p.unknown_flags().count(),
                0,
                "{} {:?}",
                s.location(),
                String::from_utf8_lossy(s.text())
            );
            for a in p.args.iter().chain(p.flag_args.iter()) {
                let _ = a.decode(encoding);
                if a.kind == ascii::ArgKind::Number {
                    assert!(a.to_f64().is_some(), "{}", s.location());
                }
            }
            *by_command.entry(p.command).or_insert(0usize) += 1;
            statements += 1;
        }
        assert_eq!(doc.to_bytes(), bytes);
    }
    if statements > 0 {
        assert!(statements > 60_000, "{statements}");
        assert!(by_command[&Command::SetAttr] > 40_000);
    }
}

#[test]
fn the_validator_finds_only_the_real_problems_of_maya_written_files() {
    let mut found = Vec::new();
    let mut script_nodes = 0;
    for path in corpus() {
        let (_, doc) = read(&path);
        let report = ascii::check(&doc);
        // Every script node is reported (info), none invented (issue 15).
        let scripts = doc
            .statements()
            .filter(|s| {
                s.command() == Command::CreateNode
                    && s.parse()
                        .is_ok_and(|p| p.args.first().is_some_and(|a| &*a.bytes() == b"script"))
            })
            .count();
        let reported = report
            .problems
            .iter()
            .filter(|p| p.code == "script-node")
            .count();
        if report.problems.len() < 1000 {
            assert_eq!(reported, scripts, "{}", path.display());
        }
        script_nodes += scripts;
        for p in &report.problems {
            if p.severity == mayaio::error::Severity::Error {
                let file = path.file_name().unwrap().to_string_lossy().into_owned();
                found.push((file, p.location.line, p.code, p.message.clone()));
            }
        }
    }
    if found.is_empty() && corpus().is_empty() {
        return;
    }
    assert!(script_nodes >= 20, "{script_nodes} script nodes");
    // Three files of the corpus were trimmed by hand after Maya saved them: they connect to
    // nodes they never create (the node editor's bookmark node, USD layer nodes). Maya
    // reports each of these connectAttr as a failure on open; nothing else is wrong.
    let lines: Vec<_> = found
        .iter()
        .map(|f| (f.0.as_str(), f.1.unwrap_or(0)))
        .collect();
    let mut want = vec![];
    want.extend([240, 241, 243, 244].map(|l| ("UsdExportPrefTest.ma", l)));
    want.extend([181, 181, 182, 182, 183, 183].map(|l| ("top_layer.ma", l)));
    want.extend([3913, 3915].map(|l| ("anim_001.ma", l)));
    assert_eq!(lines, want, "{found:#?}");
    assert!(found.iter().all(|f| f.2 == "used-before-created"));
    assert!(found[0].3.contains("MayaNodeEditorSavedTabsInfo"));
}

#[test]
fn one_edit_changes_only_that_statement() {
    for path in corpus() {
        let (bytes, mut doc) = read(&path);
        // The first setAttr with a single number: bump it.
        let target = doc.statements().find_map(|s| {
            if s.command() != Command::SetAttr {
                return None;
            }
            let p = s.parse().ok()?;
            (p.args.len() == 2 && p.flags.is_empty())
                .then(|| p.args[1].to_f64())
                .flatten()
                .map(|v| (s.id(), s.span().unwrap(), p.args[0].bytes().into_owned(), v))
        });
        let Some((id, span, attr, value)) = target else {
            continue;
        };
        let attr = String::from_utf8(attr).unwrap();
        doc.set_args(id, &[Value::from(attr.as_str()), Value::Float(value + 0.5)])
            .unwrap();
        let out = doc.to_bytes();
        let (start, end) = (span.start as usize, span.end as usize);
        assert_eq!(&out[..start], &bytes[..start], "{}", path.display());
        let tail = bytes.len() - end;
        assert_eq!(
            &out[out.len() - tail..],
            &bytes[end..],
            "{}",
            path.display()
        );
        let new_text = &out[start..out.len() - tail];
        let expected = format!(
            "setAttr \"{attr}\" {};",
            ascii::text::format_f64(value + 0.5)
        );
        assert_eq!(String::from_utf8_lossy(new_text), expected);
        let again = Document::parse(out).unwrap();
        assert_eq!(again.len(), doc.len());
        let edited = again.get(id).unwrap().parse().unwrap();
        assert_eq!(edited.args[1].to_f64(), Some(value + 0.5));
    }
}

#[test]
fn gzip_crlf_streaming_and_parallel_reads_agree() {
    let dir = tempfile::tempdir().unwrap();
    let mut all = Vec::new();
    for path in corpus() {
        let (bytes, doc) = read(&path);
        // .ma.gz: written compressed, read back to the same document bytes.
        let gz = dir.path().join("x.ma.gz");
        doc.write(gz.to_str().unwrap()).unwrap();
        let on_disk = std::fs::read(&gz).unwrap();
        assert_eq!(&on_disk[..2], b"\x1f\x8b");
        assert_eq!(ascii::read(gz.to_str().unwrap()).unwrap().to_bytes(), bytes);
        // CRLF copies keep their line breaks.
        let crlf: Vec<u8> = bytes
            .iter()
            .flat_map(|&b| {
                if b == b'\n' {
                    vec![b'\r', b'\n']
                } else {
                    vec![b]
                }
            })
            .collect();
        let crlf_doc = Document::parse(crlf.clone()).unwrap();
        assert_eq!(crlf_doc.len(), doc.len());
        assert_eq!(crlf_doc.to_bytes(), crlf);
        // Streaming gives the same statements and rebuilds the input.
        let mut reader = StatementReader::new(&bytes[..]);
        let mut rebuilt = Vec::new();
        let mut ids = doc.statements();
        while let Some(s) = reader.next_statement().unwrap() {
            let d = ids.next().unwrap();
            assert_eq!(s.text, d.text());
            assert_eq!(s.line, d.line().unwrap() as u64);
            rebuilt.extend_from_slice(s.leading);
            rebuilt.extend_from_slice(s.text);
        }
        assert!(ids.next().is_none());
        rebuilt.extend_from_slice(reader.trailing());
        assert_eq!(rebuilt, bytes);
        all.extend_from_slice(&bytes);
    }
    if all.is_empty() {
        return;
    }
    // The corpus concatenated, read sequentially and on several threads.
    let seq = Document::parse_with(
        all.clone(),
        &ReadOptions {
            lenient: false,
            threads: 1,
        },
    )
    .unwrap();
    for threads in [2, 4] {
        let par = Document::parse_with(
            all.clone(),
            &ReadOptions {
                lenient: false,
                threads,
            },
        )
        .unwrap();
        assert_eq!(par.len(), seq.len());
        for (a, b) in par.statements().zip(seq.statements()) {
            assert_eq!(a.span(), b.span());
            assert_eq!(a.line(), b.line());
            assert_eq!(a.command(), b.command());
            assert_eq!(
                a.node_context().map(|c| c.id()),
                b.node_context().map(|c| c.id())
            );
        }
        assert_eq!(par.to_bytes(), all);
    }
}

/// Rebuilding a statement from its parsed parts with the formatter gives Maya's own bytes
/// for one-line statements: the layout rules (spacing, ` ;` after typed values, two spaces
/// before untyped multi values) are Maya's.
#[test]
fn the_formatter_writes_one_line_statements_as_maya_does() {
    use mayaio::ascii::{Part, Stmt, Style};
    let (mut same, mut total) = (0usize, 0usize);
    let mut differ = Vec::new();
    for path in corpus() {
        let (_, doc) = read(&path);
        for s in doc.statements() {
            if s.text().contains(&b'\n') {
                continue;
            }
            let p = s.parse().unwrap();
            // Parts in written order: flags sit before the positional argument they precede.
            let mut parts = Vec::new();
            let flag_part = |f| {
                let values = p
                    .args_of(f)
                    .iter()
                    .map(|v| Value::Raw(v.raw.to_vec()))
                    .collect();
                Part::Flag(String::from_utf8_lossy(f.name).into_owned(), values)
            };
            let mut flags = p.flags.iter().peekable();
            for (i, a) in p.args.iter().enumerate() {
                while let Some(f) = flags.next_if(|f| f.position <= i) {
                    parts.push(flag_part(f));
                }
                let v = if a.kind == ascii::ArgKind::String {
                    Value::Str(a.bytes().into_owned())
                } else {
                    Value::Raw(a.raw.to_vec())
                };
                parts.push(Part::Arg(v));
            }
            parts.extend(flags.map(flag_part));
            let stmt = Stmt {
                word: String::from_utf8_lossy(p.word).into_owned(),
                parts,
            };
            let style = Style {
                wrap_column: usize::MAX,
                ..Style::default()
            };
            total += 1;
            if stmt.to_bytes(&style) == s.text() {
                same += 1;
            } else if differ.len() < 10 {
                let text = String::from_utf8_lossy(s.text()).into_owned();
                let head: String = text.chars().take(40).collect();
                if !differ.iter().any(|d: &String| d.starts_with(&head)) {
                    differ.push(text);
                }
            }
        }
    }
    if total == 0 {
        return;
    }
    let rate = same as f64 / total as f64;
    eprintln!(
        "formatter: {same}/{total} one-line statements identical; first differences: {differ:#?}"
    );
    assert!(
        rate > 0.99,
        "{same}/{total} identical; for example {differ:#?}"
    );
}
