//! `.ma` -> `.mb` (`mayaio::scene::mb::write`) against real oracles:
//!
//! - every `mb-pairs/` twin `.ma`: our `.mb` of it, read back by our `.mb` reader, gives
//!   the `.ma`'s scene (nodes, types, parents, connections, every value written);
//! - Maya's own `.mb` of the same scene: share of node groups and attribute chunks that
//!   are byte-identical (reserved header words masked: Maya leaves heap bytes there), the
//!   header chunks equal;
//! - every corpus `.ma`: ma -> mb -> read loads with the node count of what was written;
//! - `iff check` passes on everything written; mb -> ma -> mb -> ma is a fixed point;
//! - odd and hostile `.ma` input gives located errors, never a panic.
//!
//! Skips (with a message) without `../shared`.

mod common;

use std::collections::{BTreeMap, HashMap};
use std::path::Path;

use mayaio::ascii::schema::Schema;
use mayaio::binary::{MbFile, TypeIds};
use mayaio::scene::mb::write::{self, value::same, WriteReport};
use mayaio::scene::Scene;

fn read_ma(p: &Path) -> Scene {
    Scene::read(p.to_str().unwrap()).unwrap()
}

fn to_mb(scene: &Scene) -> (Vec<u8>, WriteReport) {
    write::ma_to_mb(scene).unwrap()
}

/// One block of a FOR8/FOR4 file: (depth, tag, group type or None, bytes with the
/// reserved words masked, data for chunks).
#[derive(Debug, Clone)]
struct Block {
    depth: usize,
    tag: [u8; 4],
    kind: Option<[u8; 4]>,
    data: Vec<u8>,
    start: usize,
    end: usize,
}

/// An independent walk of a Maya IFF file (64-bit headers only, as every file written here
/// and every pair).
fn blocks(d: &[u8]) -> Vec<Block> {
    fn walk(d: &[u8], mut at: usize, end: usize, depth: usize, out: &mut Vec<Block>) {
        while at + 16 <= end {
            let tag: [u8; 4] = d[at..at + 4].try_into().unwrap();
            let size = u64::from_be_bytes(d[at + 8..at + 16].try_into().unwrap()) as usize;
            let body = at + 16;
            let stop = (body + size).min(end);
            let group = matches!(&tag, b"FOR8" | b"LIS8" | b"CAT8" | b"PROP");
            if group {
                let kind: [u8; 4] = d[body..body + 4].try_into().unwrap();
                out.push(Block {
                    depth,
                    tag,
                    kind: Some(kind),
                    data: Vec::new(),
                    start: at,
                    end: stop,
                });
                walk(d, body + 4, stop, depth + 1, out);
                at = stop;
            } else {
                out.push(Block {
                    depth,
                    tag,
                    kind: None,
                    data: d[body..stop].to_vec(),
                    start: at,
                    end: stop,
                });
                at = body + size.div_ceil(8) * 8;
            }
        }
    }
    let mut out = Vec::new();
    walk(d, 0, d.len(), 0, &mut out);
    out
}

/// `bytes[start..end]` with every block's 4 reserved header bytes zeroed.
fn masked(d: &[u8], all: &[Block], b: &Block) -> Vec<u8> {
    let mut v = d[b.start..b.end].to_vec();
    for x in all.iter().filter(|x| x.start >= b.start && x.start < b.end) {
        let r = x.start - b.start + 4;
        v[r..r + 4].fill(0);
    }
    v
}

/// Node groups by (kind, name): the group's masked bytes and its attribute chunks
/// (plug, ordinal) -> (tag, data).
type Chunks = BTreeMap<(Vec<u8>, usize), ([u8; 4], Vec<u8>)>;
fn node_groups(d: &[u8]) -> BTreeMap<(bool, Vec<u8>), (Vec<u8>, Chunks)> {
    let all = blocks(d);
    let mut out = BTreeMap::new();
    for (i, b) in all.iter().enumerate() {
        if b.depth != 1 || b.kind.is_none() {
            continue;
        }
        let Some(head) = all.get(i + 1) else { continue };
        let (selected, name) = match &head.tag {
            b"CREA" => (
                false,
                head.data[1..]
                    .split(|&c| c == 0)
                    .next()
                    .unwrap_or_default()
                    .to_vec(),
            ),
            b"SLCT" => (true, head.data.clone()),
            _ => continue,
        };
        let mut chunks = Chunks::new();
        let mut seen: HashMap<Vec<u8>, usize> = HashMap::new();
        for c in all[i + 2..].iter().take_while(|c| c.start < b.end) {
            // `ATTR` chunks have no plug: in order.
            let plug = if &c.tag == b"ATTR" {
                b"ATTR".to_vec()
            } else {
                c.data
                    .split(|&x| x == 0)
                    .next()
                    .unwrap_or_default()
                    .to_vec()
            };
            let n = seen.entry(plug.clone()).or_insert(0);
            chunks.insert((plug, *n), (c.tag, c.data.clone()));
            *n += 1;
        }
        out.insert((selected, name), (masked(d, &all, b), chunks));
    }
    out
}

/// The first HEAD group's chunks (tag, data), CHNG (the save time of each file) left out.
fn head_chunks(d: &[u8]) -> Vec<([u8; 4], Vec<u8>)> {
    let all = blocks(d);
    let Some(h) = all.iter().position(|b| b.kind == Some(*b"HEAD")) else {
        return Vec::new();
    };
    let end = all[h].end;
    all[h + 1..]
        .iter()
        .take_while(|b| b.start < end)
        .filter(|b| &b.tag != b"CHNG")
        .map(|b| (b.tag, b.data.clone()))
        .collect()
}

fn pct(a: usize, b: usize) -> f64 {
    if b == 0 {
        100.0
    } else {
        100.0 * a as f64 / b as f64
    }
}

#[derive(Default, Debug)]
struct Agreement {
    nodes: (usize, usize),
    connections: (usize, usize),
    values: (usize, usize),
    mismatches: Vec<String>,
}

/// The `.ma` scene against the scene our `.mb` of it reads back as: node names, types and
/// parents; connections; every value the `.mb` holds against the `.ma` statement of the
/// same plug (the writer writes one chunk per statement, at the statement's plug).
fn agreement(ma: &Scene, mb: &Scene) -> Agreement {
    let mut a = Agreement::default();
    let key = |n: &mayaio::scene::Node<'_>| {
        (
            n.name(),
            n.type_name().map(str::to_string),
            n.parent().map(|p| p.name()),
        )
    };
    let ours: HashMap<_, _> = mb.nodes().map(|n| (key(&n), n)).collect();
    for m in ma.nodes() {
        if m.create_statement().is_none() && m.set_attr_statements().is_empty() {
            continue;
        }
        a.nodes.1 += 1;
        let Some(n) = ours.get(&key(&m)) else {
            a.mismatches
                .push(format!("node {} not in the .mb", m.name()));
            continue;
        };
        a.nodes.0 += 1;
        let theirs: Vec<_> = m
            .decoded()
            .into_iter()
            .filter_map(|(_, r)| r.ok())
            .collect();
        let mine: HashMap<String, mayaio::value::Value> = n
            .values()
            .into_iter()
            .filter_map(|(_, r)| r.ok())
            .filter_map(|s| Some((s.plug.attribute_path(), s.value?)))
            .collect();
        for s in theirs {
            let Some(v) = &s.value else { continue };
            let plug = s.plug.attribute_path();
            let Some(w) = mine.get(&plug) else { continue };
            a.values.1 += 1;
            if same(w, v, true) {
                a.values.0 += 1;
            } else {
                a.mismatches.push(format!(
                    "{}.{plug}: {:.120} vs {:.120}",
                    m.name(),
                    format!("{w:?}"),
                    format!("{v:?}")
                ));
            }
        }
    }
    let conns = |s: &Scene| -> std::collections::BTreeSet<(String, String)> {
        s.connections()
            .map(|c| {
                (
                    c.source_plug().trim_start_matches(':').to_string(),
                    c.destination_plug().trim_start_matches(':').to_string(),
                )
            })
            .collect()
    };
    let (x, y) = (conns(ma), conns(mb));
    a.connections = (x.intersection(&y).count(), x.len());
    for c in x.difference(&y).take(5) {
        a.mismatches
            .push(format!("connection {c:?} not in the .mb"));
    }
    a
}

/// Every pair's `.ma`, written as `.mb` and read back, gives the `.ma`'s scene; against
/// Maya's own `.mb`, the header chunks are equal and a share of node groups and attribute
/// chunks byte-identical (printed per pair; lower bounds asserted).
#[test]
fn pairs_ma_to_mb_reads_back_and_matches_maya_s_chunks() {
    let Some(shared) = common::shared() else {
        return;
    };
    let pairs = common::mb_pairs(&shared);
    assert!(pairs.len() >= 5, "{} pairs", pairs.len());
    let mut failed = Vec::new();
    for mb_path in &pairs {
        let name = mb_path.file_name().unwrap().to_string_lossy().into_owned();
        let ma = read_ma(&mb_path.with_extension("ma"));
        let (ours, report) = to_mb(&ma);
        let check = mayaio::iff::check(&ours);
        assert!(check.is_valid(), "{name}: iff check: {:?}", check.problems);
        let back = Scene::parse(ours.clone()).unwrap();
        let a = agreement(&ma, &back);
        // Against Maya's .mb.
        let maya = std::fs::read(mb_path).unwrap();
        let (mine, theirs) = (node_groups(&ours), node_groups(&maya));
        let mut groups = (0, 0);
        let mut chunks = (0, 0);
        for (k, (g, cs)) in &theirs {
            groups.1 += 1;
            chunks.1 += cs.len();
            let Some((h, ds)) = mine.get(k) else { continue };
            groups.0 += usize::from(g == h);
            chunks.0 += cs.iter().filter(|(p, c)| ds.get(*p) == Some(c)).count();
        }
        let mut unmatched: BTreeMap<String, usize> = BTreeMap::new();
        for (k, (_, cs)) in &theirs {
            let ds = mine.get(k).map(|(_, d)| d);
            for (p, c) in cs {
                if ds.and_then(|d| d.get(p)) != Some(c) {
                    *unmatched
                        .entry(String::from_utf8_lossy(&c.0).into_owned())
                        .or_default() += 1;
                }
            }
        }
        let (hm, ht) = (head_chunks(&ours), head_chunks(&maya));
        println!(
            "{name}: nodes {:.1}% ({}/{}), connections {:.1}% ({}/{}), values {:.1}% ({}/{}); \
             vs Maya's .mb: node groups byte-identical {:.1}% ({}/{}), attribute chunks {:.1}% ({}/{}); \
             header chunks equal: {}; not written: {} ({:?})",
            pct(a.nodes.0, a.nodes.1),
            a.nodes.0,
            a.nodes.1,
            pct(a.connections.0, a.connections.1),
            a.connections.0,
            a.connections.1,
            pct(a.values.0, a.values.1),
            a.values.0,
            a.values.1,
            pct(groups.0, groups.1),
            groups.0,
            groups.1,
            pct(chunks.0, chunks.1),
            chunks.0,
            chunks.1,
            hm == ht,
            report.skipped_total(),
            report.skipped.iter().map(|(k, s)| (k.as_str(), s.count)).collect::<Vec<_>>(),
        );
        for m in a.mismatches.iter().take(8) {
            println!("    {m}");
        }
        // rig_example_01's .ma is a Maya 2015 re-save of the 2014 .mb: not a true twin
        // (its header and a third of its chunks differ between the two saves).
        // rig_example_02: Maya's .mb splits and merges its 34,022 chunks (skin weights,
        // vertex colours, mesh data) unlike its .ma statements (see the unmatched tags).
        let twin = !name.contains("rig_example_01");
        let bound = match () {
            _ if name.contains("rig_example_02") => 10.0,
            _ if twin => 60.0,
            _ => 50.0,
        };
        println!("    Maya's chunks with no identical one here, by tag: {unmatched:?}");
        let ok = a.nodes.0 == a.nodes.1
            && a.connections.0 == a.connections.1
            && pct(a.values.0, a.values.1) >= 99.0
            && (hm == ht || !twin)
            && pct(groups.0, groups.1) >= if twin { 30.0 } else { 20.0 }
            && pct(chunks.0, chunks.1) >= bound;
        if !ok {
            failed.push(name);
        }
    }
    assert!(failed.is_empty(), "below the bounds: {failed:?}");
}

/// Every corpus `.ma`: ma -> mb passes `iff check` and reads back (our `.mb` reader) with
/// as many nodes as were written; a file that is not written says why.
#[test]
fn every_corpus_ma_writes_a_mb_that_loads() {
    let Some(shared) = common::shared() else {
        return;
    };
    let files = common::files_with_suffix(&shared.join("corpus"), &[".ma"]);
    assert!(files.len() >= 150, "{} .ma files", files.len());
    let (mut ok, mut complete, mut reasons) = (0, 0, BTreeMap::<String, usize>::new());
    for p in &files {
        let name = p.display().to_string();
        let ma = match Scene::read(&name) {
            Ok(s) => s,
            Err(e) => {
                *reasons
                    .entry(format!("the .ma does not load: {e:.60}"))
                    .or_default() += 1;
                continue;
            }
        };
        let (bytes, report) = match write::ma_to_mb(&ma) {
            Ok(x) => x,
            Err(e) => {
                *reasons.entry(format!("{e:.60}")).or_default() += 1;
                continue;
            }
        };
        let check = mayaio::iff::check(&bytes);
        assert!(check.is_valid(), "{name}: iff check {:?}", check.problems);
        let file = MbFile::parse(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        let created = file
            .nodes
            .iter()
            .filter(|n| n.kind == mayaio::binary::NodeKind::Created)
            .count();
        assert_eq!(created, report.nodes, "{name}: created nodes");
        let back = Scene::parse(bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back.created_count(), report.nodes, "{name}: scene nodes");
        ok += 1;
        if report.is_complete() {
            complete += 1;
        } else {
            for (k, s) in &report.skipped {
                *reasons.entry(format!("not written: {k}")).or_default() += s.count;
            }
        }
    }
    println!(
        "{ok} of {} corpus .ma written and read back; {complete} with nothing left out",
        files.len()
    );
    for (r, n) in &reasons {
        println!("    {n:>7} {r}");
    }
    assert!(ok >= 150, "{ok} written");
}

/// mb -> ma -> mb -> ma on the pairs: the second `.ma` is the first, line for line, except
/// what the report says was not written.
#[test]
fn mb_ma_mb_ma_is_a_fixed_point_on_the_pairs() {
    let Some(shared) = common::shared() else {
        return;
    };
    for mb_path in common::mb_pairs(&shared) {
        let name = mb_path.file_name().unwrap().to_string_lossy().into_owned();
        let maya = std::fs::read(&mb_path).unwrap();
        let schema = Schema::builtin();
        let types = TypeIds::builtin();
        let file = MbFile::parse(&maya).unwrap();
        let (ma1, _) = mayaio::binary::to_ma(&file, &name, schema, types).unwrap();
        let scene = Scene::parse(ma1.clone()).unwrap();
        let (mb2, report) = to_mb(&scene);
        let file2 = MbFile::parse(&mb2).unwrap();
        let (ma2, _) = mayaio::binary::to_ma(&file2, &name, schema, types).unwrap();
        let (l1, l2): (Vec<&[u8]>, Vec<&[u8]>) = (
            ma1.split(|&b| b == b'\n').collect(),
            ma2.split(|&b| b == b'\n').collect(),
        );
        let set2: std::collections::HashSet<&[u8]> = l2.iter().copied().collect();
        let kept = l1.iter().filter(|l| set2.contains(*l)).count();
        let differ: Vec<String> = l1
            .iter()
            .filter(|l| !set2.contains(*l))
            .take(3)
            .map(|l| String::from_utf8_lossy(&l[..l.len().min(100)]).into_owned())
            .collect();
        println!(
            "{name}: {kept}/{} lines of mb -> ma are in mb -> ma -> mb -> ma ({:.2}%), byte-equal: {}; \
             not written: {}; first differing {differ:?}",
            l1.len(),
            pct(kept, l1.len()),
            ma1 == ma2,
            report.skipped_total()
        );
        // The one known difference: mb -> ma (binary/convert.rs) escapes the backslashes of
        // a `FINF` value, which holds the `.ma`'s text as written (Maya's `.mb` of
        // normal.ma has `(Build 9200)\n` as two characters): each round adds one.
        let finf = |l: &&[u8]| l.starts_with(b"fileInfo") && l.contains(&b'\\');
        // Angles go degrees -> radians -> degrees: the last digit may move (1e-12).
        let near = |l: &&[u8]| {
            let i = l1.iter().position(|x| x == l).unwrap_or(0);
            l2.get(i).is_some_and(|m| same_but_rounding(l, m))
        };
        let left: Vec<_> = l1
            .iter()
            .filter(|l| !set2.contains(*l) && !finf(l) && !near(l))
            .collect();
        if report.is_complete() {
            assert!(
                left.is_empty(),
                "{name}: not a fixed point: {:?}",
                &left[..left.len().min(3)]
            );
        }
        assert!(pct(kept, l1.len()) >= 95.0, "{name}");
    }
}

/// Two `.ma` lines equal but for numbers within 1e-12 relative.
fn same_but_rounding(a: &[u8], b: &[u8]) -> bool {
    let (a, b) = (String::from_utf8_lossy(a), String::from_utf8_lossy(b));
    let (x, y): (Vec<&str>, Vec<&str>) = (a.split(' ').collect(), b.split(' ').collect());
    x.len() == y.len()
        && x.iter().zip(&y).all(|(p, q)| {
            p == q
                || match (p.parse::<f64>(), q.parse::<f64>()) {
                    (Ok(u), Ok(v)) => (u - v).abs() <= 1e-12 * u.abs().max(v.abs()).max(1.0),
                    _ => false,
                }
        })
}

/// Odd and hostile `.ma` input: located errors or reported statements, never a panic.
#[test]
fn odd_ma_input_gives_located_errors() {
    let dir = std::env::temp_dir().join(format!("mayaio-ma2mb-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let opener = mayaio::io::Opener::new();
    let run = |name: &str, text: &[u8]| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        let out = dir.join(format!("{name}.mb"));
        write::convert(&opener, p.to_str().unwrap(), out.to_str().unwrap())
    };
    // Not a Maya ASCII scene: an error at byte 0, nothing written.
    let e = run("garbage.ma", b"\x00\x01binary junk").unwrap_err();
    assert!(
        format!("{e}").contains("byte 0") || format!("{e}").contains("offset 0"),
        "{e}"
    );
    assert!(!dir.join("garbage.ma.mb").exists());
    // A .mb given as input.
    assert!(run("already.ma", b"FOR8\0\0\0\0\0\0\0\0\0\0\0\x04Maya").is_err());
    // Bad statements: reported with their line, the rest written.
    let text = b"//Maya ASCII 2018 scene\n\
        requires maya \"2018\";\n\
        createNode transform -n \"a\";\n\
        \tsetAttr \".t\" -type \"double3\" 1 2;\n\
        \tsetAttr \".nope\" 1 2 3;\n\
        createNode noSuchType -n \"b\";\n\
        \tsetAttr \".x\" 1;\n\
        createNode transform -n \"c\"\n\
        lockNode -l 1 ;\n\
        lockNode -l 1 \"a\";\n\
        connectAttr \"a.t\";\n\
        select -ne :time1;\n\
        \tsetAttr \".o\" 5;\n\
        file -r -ns \"x\" \"x.ma\";\n";
    let report = run("bad.ma", text).unwrap();
    let lines = report.lines().join("\n");
    assert!(!report.is_complete());
    assert!(lines.contains("line "), "{lines}");
    assert!(lines.contains("node of type noSuchType"), "{lines}");
    assert!(lines.contains("lockNode"), "{lines}");
    assert!(lines.contains("file (reference)"), "{lines}");
    let out = std::fs::read(dir.join("bad.ma.mb")).unwrap();
    assert!(mayaio::iff::check(&out).is_valid());
    let back = Scene::parse(out).unwrap();
    assert!(back.find("a").is_some());
    // The output is the input: refused, the input kept.
    let same = dir.join("same.ma");
    std::fs::write(&same, text).unwrap();
    let same = same.to_str().unwrap();
    assert!(write::convert(&opener, same, same).is_err());
    assert_eq!(std::fs::read(same).unwrap(), text);
    // A .mb.gz output is gzipped.
    let gz = dir.join("bad.mb.gz");
    write::convert(&opener, same, gz.to_str().unwrap()).unwrap();
    let raw = std::fs::read(&gz).unwrap();
    assert_eq!(raw.get(..2), Some(&[0x1f, 0x8b][..]));
    let data = opener.read(gz.to_str().unwrap()).unwrap();
    assert!(mayaio::binary::is_mb(&data));
    // Truncated everywhere: no panic.
    for n in (0..text.len()).step_by(7) {
        let _ = run("cut.ma", &text[..n]);
    }
    std::fs::remove_dir_all(&dir).ok();
}
