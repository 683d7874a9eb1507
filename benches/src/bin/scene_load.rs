//! Loads one scene and prints what the memory and speed limits are about: load
//! time, node and connection counts, and the process's peak resident memory (VmHWM)
//! against the file size. `cargo run --release -p mayaio-benches --bin scene_load -- FILE
//! [THREADS] [--decode]` (`--decode` also decodes every node's values).

use std::time::Instant;

use mayaio::ascii::ReadOptions;
use mayaio::scene::{LoadOptions, Scene};

fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args
        .first()
        .ok_or("usage: scene_load FILE [THREADS] [--decode]")?;
    let threads = match args.get(1).filter(|a| !a.starts_with("--")) {
        Some(t) => t.parse()?,
        None => 1,
    };
    let decode = args.iter().any(|a| a == "--decode");
    let size = std::fs::metadata(name)?.len();
    let options = LoadOptions {
        read: ReadOptions {
            lenient: false,
            threads,
        },
        ..LoadOptions::default()
    };
    let start = Instant::now();
    let scene = Scene::read_with(&mayaio::io::Opener::new(), name, &options)?;
    let load = start.elapsed();
    let start = Instant::now();
    let values: usize = if decode {
        scene
            .decode_all(threads, |_, values| {
                values.iter().filter(|(_, r)| r.is_ok()).count()
            })
            .iter()
            .sum()
    } else {
        0
    };
    let decode_time = start.elapsed();
    let rss = peak_rss_bytes().unwrap_or(0);
    println!(
        "{{\"file\": {:?}, \"bytes\": {size}, \"threads\": {threads}, \"load_s\": {:.3}, \"nodes\": {}, \"connections\": {}, \"decoded_values\": {values}, \"decode_s\": {:.3}, \"peak_rss_bytes\": {rss}, \"rss_over_size\": {:.2}}}",
        name,
        load.as_secs_f64(),
        scene.node_count(),
        scene.own_connection_count(),
        decode_time.as_secs_f64(),
        rss as f64 / size.max(1) as f64
    );
    Ok(())
}
