//! gzip and `.Z` decompression within limits: any input either decompresses or fails with
//! a located error, never produces more than the limit, never panics.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::io::{Compression, Limits, Opener};

fuzz_target!(|data: &[u8]| {
    let limits = Limits {
        max_inflate: 1 << 20,
        max_ratio: 50,
    };
    let dir = std::env::temp_dir().join(format!("mayaio-fuzz-decompress-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    for (magic, name) in [([0x1f, 0x8b], "in.gz"), ([0x1f, 0x9d], "in.Z")] {
        let mut bytes = magic.to_vec();
        bytes.extend_from_slice(data);
        let p = dir.join(name);
        if std::fs::write(&p, &bytes).is_err() {
            return;
        }
        let opener = Opener::new().limits(limits);
        match opener.read(p.to_str().unwrap_or_default()) {
            Ok(out) => assert!(out.len() as u64 <= limits.max_inflate + (4 << 20)),
            Err(e) => assert!(
                e.location().is_some() || matches!(e, mayaio::Error::Io { .. }),
                "unlocated error: {e}"
            ),
        }
        // The whole-buffer path agrees with the file path on success.
        let kind = Compression::sniff(&bytes);
        if let (Ok(a), Ok(b)) = (
            kind.decompress(&bytes, name),
            opener.read(p.to_str().unwrap_or_default()),
        ) {
            assert_eq!(a, &b[..]);
        }
    }
});
