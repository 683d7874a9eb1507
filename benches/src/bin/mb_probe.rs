//! One measurement of a Maya binary (or ASCII) scene in a fresh process, for
//! `benches/python/mb_bench.py`: `mb_probe MODE FILE [RUNS]` with MODE `parse` (the .mb
//! structure: `MbFile::parse`), `convert` (mb -> ma text: parse + `to_ma`, the text held
//! whole), `convert-into` (parse + `to_ma_into` a writer that drops the bytes: the text
//! streamed as `mayaio convert` streams it to its file) or `scene`
//! (`Scene::parse`, a .mb or a .ma), `scene-via-ma` (a .mb scene through its .ma form, the
//! load before the direct chunk loader) or `scene-then-ma` (the direct load, then the .ma
//! form made, as the first value query makes it), `values-form` (the direct load, then every
//! node's values through the statements of the .ma form) or `values` (the direct load, then
//! every node's values from the chunks, `Node::values`). Prints one JSON line: the best and median seconds of
//! RUNS runs, the resident memory before the first run (the process baseline, file bytes
//! already read) and the peak (VmHWM) after, so the growth the operation causes is
//! `peak - baseline`; `tables_rss` is how much of it the built-in schema and node type
//! tables take (loaded once per process, whatever the file's size).

use std::time::Instant;

use mayaio::binary::{to_ma, to_ma_into, MbFile, TypeIds};
use mayaio::scene::schema::Schema;
use mayaio::scene::Scene;
use mayaio_benches::status_kib;

fn once(mode: &str, bytes: &[u8]) -> Result<usize, Box<dyn std::error::Error>> {
    Ok(match mode {
        "parse" => MbFile::parse(bytes)?.nodes.len(),
        "convert" => {
            let f = MbFile::parse(bytes)?;
            to_ma(&f, "x.ma", Schema::builtin(), TypeIds::builtin())?
                .0
                .len()
        }
        "convert-into" => {
            let f = MbFile::parse(bytes)?;
            let mut sink = std::io::sink();
            to_ma_into(&f, "x.ma", Schema::builtin(), TypeIds::builtin(), &mut sink)?.values
        }
        "scene" => Scene::parse(bytes.to_vec())?.node_count(),
        // The .mb scene through its .ma form (the load before the direct chunk loader).
        "scene-via-ma" => mayaio::scene::Scene::parse_through_ma(
            bytes.to_vec(),
            &mayaio::scene::LoadOptions::default(),
        )?
        .node_count(),
        // The direct load, then the .ma form made (what a value query costs on top).
        "scene-then-ma" => {
            let s = Scene::parse(bytes.to_vec())?;
            s.document().len() + s.node_count()
        }
        // Every node's values through the statements of the .ma form (made once): the only
        // way before values were read from the chunks; `Node::decoded` is unchanged.
        "values-form" => {
            let s = Scene::parse(bytes.to_vec())?;
            s.nodes().map(|n| n.decoded().len()).sum()
        }
        // Every node's values from the chunks (no .ma form made).
        "values" => {
            let s = Scene::parse(bytes.to_vec())?;
            s.nodes().map(|n| n.values().len()).sum()
        }
        other => return Err(format!("unknown mode {other:?}").into()),
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (Some(mode), Some(name)) = (args.first(), args.get(1)) else {
        return Err(
            "usage: mb_probe parse|convert|convert-into|scene|scene-via-ma|scene-then-ma|values-form|values FILE [RUNS]"
                .into(),
        );
    };
    let runs: usize = args.get(2).map_or(Ok(5), |r| r.parse())?;
    let bytes = std::fs::read(name)?;
    let baseline = status_kib("VmRSS:") * 1024;
    // A .mb conversion or scene load needs the tables; a .ma scene load does not.
    if mode != "parse" && mayaio::binary::is_mb(&bytes) {
        let _ = (Schema::builtin(), TypeIds::builtin());
    }
    let tables = (status_kib("VmRSS:") * 1024).saturating_sub(baseline);
    let mut times = Vec::with_capacity(runs);
    let mut result = 0;
    for _ in 0..runs.max(1) {
        let t = Instant::now();
        result = once(mode, &bytes)?;
        times.push(t.elapsed().as_secs_f64());
    }
    let peak = status_kib("VmHWM:") * 1024;
    times.sort_by(f64::total_cmp);
    let best = times[0];
    let median = times[times.len() / 2];
    println!(
        "{{\"mode\": {mode:?}, \"file\": {name:?}, \"bytes\": {}, \"runs\": {}, \"best_s\": {best:.6}, \"median_s\": {median:.6}, \"result\": {result}, \"baseline_rss\": {baseline}, \"tables_rss\": {tables}, \"peak_rss\": {peak}}}",
        bytes.len(),
        times.len()
    );
    Ok(())
}
