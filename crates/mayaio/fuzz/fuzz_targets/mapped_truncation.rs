//! The guarded memory map (`io::mmap`, the crate's one `unsafe` exception): a file is
//! mapped, then truncated to a fuzzed length while another thread scans it as Maya ASCII
//! and walks it as IFF. Nothing may crash; a read that saw the truncation must say so.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() < 4 {
        return;
    }
    let cut = u32::from_le_bytes([data[0], data[1], data[2], data[3]]) as usize;
    let body = &data[4..];
    // At least a few pages, so that truncation leaves whole pages behind the new end.
    let mut bytes = body.to_vec();
    while bytes.len() < 5 * 4096 {
        bytes.extend_from_slice(if body.is_empty() { b"setAttr \".a\" 1;\n" } else { body });
    }
    let cut = cut % (bytes.len() + 1);
    let dir = std::env::temp_dir().join(format!("mayaio-fuzz-map-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let p = dir.join("shrinks.bin");
    if std::fs::write(&p, &bytes).is_err() {
        return;
    }
    let name = format!("mmap:{}", p.display());
    let Ok(mapped) = mayaio::io::Opener::new().read(&name) else {
        return;
    };
    let truncate = {
        let p = p.clone();
        std::thread::spawn(move || {
            if let Ok(f) = std::fs::OpenOptions::new().write(true).open(&p) {
                let _ = f.set_len(cut as u64);
            }
        })
    };
    let _ = mayaio::iff::check(&mapped);
    let _ = mayaio::ascii::parse(mapped.to_vec());
    let sum: u64 = mapped.iter().map(|&b| u64::from(b)).sum();
    std::hint::black_box(sum);
    let _ = truncate.join();
    // Touch everything once more after the truncation: zeros now, and marked.
    let tail: u64 = mapped.iter().skip(cut).map(|&b| u64::from(b)).sum();
    if cut.div_ceil(4096) * 4096 < bytes.len() {
        assert_eq!(tail_after_page(&mapped, cut), 0);
        assert!(mapped.check().is_err(), "truncation not reported");
    }
    std::hint::black_box(tail);
});

fn tail_after_page(data: &[u8], cut: usize) -> u64 {
    let from = cut.div_ceil(4096) * 4096;
    data.iter().skip(from).map(|&b| u64::from(b)).sum()
}
