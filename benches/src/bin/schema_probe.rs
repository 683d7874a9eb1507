//! The built-in tables in a fresh process: `schema_probe MODE [ROUNDS]`.
//!
//! - `none`: nothing (the process baseline, for callgrind and max RSS);
//! - `schema`: `Schema::builtin()` once; `typeids`: `TypeIds::builtin()` once; `both`;
//! - `lookup ROUNDS`: every (node type, long name), (node type, short name) and child path
//!   (`"t.tx"`) the schema has, plus misses and an unknown node type, looked up ROUNDS times
//!   after one warm round; prints the nanoseconds per lookup (best round) and a checksum of
//!   the answers, equal before and after a change of the tables;
//! - `ids ROUNDS`: every shipped type id (and a miss) looked up ROUNDS times, likewise.
//!
//! Prints one JSON line with the resident memory peak (VmHWM) and the heap growth.

use std::time::Instant;

use mayaio::binary::type_ids::parse_id;
use mayaio::binary::TypeIds;
use mayaio::iff::Tag;
use mayaio::scene::schema::Schema;
use mayaio_benches::status_kib;

/// The lookups of `lookup`: (node type, attribute name or path).
fn queries(s: &Schema) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let types: Vec<String> = s.node_types().map(|t| t.name.clone()).collect();
    for t in &types {
        for a in s.attributes(t) {
            out.push((t.clone(), a.long.clone()));
            out.push((t.clone(), a.short.clone()));
            if let Some(p) = &a.parent {
                if let Some(pd) = s.attribute(t, p) {
                    out.push((t.clone(), format!("{}[0].{}", pd.short, a.short)));
                }
            }
        }
        out.push((t.clone(), "noSuchAttribute".to_string()));
    }
    out.push(("studioThing".to_string(), "ihi".to_string()));
    out.push(("studioThing".to_string(), "tx".to_string()));
    out
}

/// ROUNDS timed rounds of `f` over `items` after one warm round: the best nanoseconds per
/// item, and a checksum of the answers.
fn timed<T>(rounds: usize, items: &[T], f: impl Fn(&T) -> Option<u64>) -> (f64, u64) {
    let mut best = f64::MAX;
    let mut sum = 0u64;
    for round in 0..=rounds {
        let t0 = Instant::now();
        let mut check = 0u64;
        for it in items {
            if let Some(v) = f(it) {
                check = check.wrapping_mul(31).wrapping_add(v);
            }
        }
        let ns = t0.elapsed().as_nanos() as f64 / items.len().max(1) as f64;
        if round > 0 {
            best = best.min(ns);
        }
        sum = check;
    }
    (best, sum)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mode = args.first().map(String::as_str).unwrap_or("none");
    let rounds: usize = args.get(1).and_then(|r| r.parse().ok()).unwrap_or(20);
    let base = status_kib("VmRSS:");
    let mut timing = None;
    match mode {
        "none" => {}
        "schema" => {
            std::hint::black_box(Schema::builtin());
        }
        "typeids" => {
            std::hint::black_box(TypeIds::builtin());
        }
        "both" => {
            std::hint::black_box(Schema::builtin());
            std::hint::black_box(TypeIds::builtin());
        }
        "lookup" => {
            let s = Schema::builtin();
            let q = queries(s);
            let (best, sum) = timed(rounds, &q, |(t, n)| {
                s.attribute(t, n).map(|d| d.long.len() as u64 + 1)
            });
            timing = Some((q.len(), best, sum));
        }
        "ids" => {
            let t = TypeIds::builtin();
            // The keys of the shipped table (`    "58000300": {"name": ...`), and a miss.
            let json = std::fs::read_to_string(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../crates/mayaio/data/binary/node-type-ids.json"
            ))?;
            let mut ids: Vec<[u8; 4]> = json
                .lines()
                .filter_map(|l| l.trim().strip_prefix('"')?.split('"').next())
                .filter_map(parse_id)
                .collect();
            ids.push(*b"nope");
            let (best, sum) = timed(rounds, &ids, |id| t.name(Tag(*id)).map(|n| n.len() as u64));
            timing = Some((ids.len(), best, sum));
        }
        other => return Err(format!("unknown mode {other:?}").into()),
    }
    let extra = match timing {
        Some((n, best, sum)) => {
            format!(r#","lookups":{n},"ns_per_lookup":{best:.2},"check":{sum}"#)
        }
        None => String::new(),
    };
    println!(
        r#"{{"mode":"{mode}","rss_before_kib":{base},"rss_after_kib":{},"hwm_kib":{}{extra}}}"#,
        status_kib("VmRSS:"),
        status_kib("VmHWM:")
    );
    Ok(())
}
