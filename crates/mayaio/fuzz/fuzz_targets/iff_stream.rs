//! The stream reader over arbitrary bytes: never panics, allocates only what is read.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mayaio::iff::{Event, StreamReader};

fuzz_target!(|data: &[u8]| {
    let mut stream = StreamReader::new(data);
    let mut read = 0usize;
    for _ in 0..100_000 {
        match stream.next_event() {
            Ok(Some(Event::Chunk { .. })) => {
                if let Ok(d) = stream.read_data() {
                    read += d.len();
                    assert!(read <= data.len());
                }
            }
            Ok(Some(_)) => {}
            Ok(None) | Err(_) => break,
        }
    }
});
