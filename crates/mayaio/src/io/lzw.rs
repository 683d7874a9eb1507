//! Unix `compress` (`.Z`) streams: adaptive LZW, 9 to 16 bit codes, LSB first.
//!
//! Written here because `compress` has a quirk that general LZW crates (weezl included)
//! do not reproduce: codes travel in groups of eight, and whenever the code width changes
//! or the table is cleared, the rest of the current group is padding. The encoder follows
//! `compress.c` (block mode, ratio-checked table resets) so that `gzip -d` and
//! `uncompress` read its output; the decoder mirrors `getcode` so that it reads theirs.

use std::io::{self, Read};

const MAGIC: [u8; 2] = [0x1f, 0x9d];
const BLOCK_MODE: u8 = 0x80;
const BITS_MASK: u8 = 0x1f;
const INIT_BITS: u32 = 9;
const CLEAR: u32 = 256;
const CHECK_GAP: u64 = 10_000;

fn max_code(n_bits: u32) -> u32 {
    (1 << n_bits) - 1
}

/// Compresses `data` exactly as `compress -b 16` would (modulo its exact reset timing).
pub fn compress_lzw(data: &[u8]) -> Vec<u8> {
    Encoder::new(16).run(data)
}

/// Decompresses a whole `.Z` stream, within the default [`super::Limits`].
pub fn decompress_lzw(data: &[u8]) -> crate::Result<Vec<u8>> {
    super::Compression::Lzw.decompress(data, ".Z stream")
}

/// A decoding fault with the compressed byte offset where it was found.
#[derive(Debug)]
pub(crate) struct LzwFault {
    pub offset: u64,
    pub what: String,
}

impl std::fmt::Display for LzwFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "byte {}: {}", self.offset, self.what)
    }
}

impl std::error::Error for LzwFault {}

/// The code-width state `compress.c` and its reader share: the widest code, the current
/// width, the next free code and whether the table was just cleared.
struct Codes {
    max_bits: u32,
    max_max_code: u32,
    n_bits: u32,
    max_code: u32,
    free_ent: u32,
    clear_flag: bool,
}

impl Codes {
    fn new(max_bits: u32, free_ent: u32) -> Self {
        Codes {
            max_bits,
            max_max_code: 1 << max_bits,
            n_bits: INIT_BITS,
            max_code: max_code(INIT_BITS),
            free_ent,
            clear_flag: false,
        }
    }

    /// The width changes before the next code: the table was cleared or outgrew it.
    fn due(&self) -> bool {
        self.clear_flag || self.free_ent > self.max_code
    }

    /// At a group boundary: back to 9 bits after a clear, else one bit wider once the
    /// table has outgrown the width (both sides step at the same codes).
    fn step(&mut self) {
        if self.clear_flag {
            self.n_bits = INIT_BITS;
            self.max_code = max_code(INIT_BITS);
            self.clear_flag = false;
        } else if self.free_ent > self.max_code {
            self.n_bits += 1;
            self.max_code = if self.n_bits == self.max_bits {
                self.max_max_code
            } else {
                max_code(self.n_bits)
            };
        }
    }
}

struct Encoder {
    codes: Codes,
    buf: [u8; 20],
    bit_offset: u32,
    out: Vec<u8>,
    in_count: u64,
    checkpoint: u64,
    ratio: u64,
}

impl Encoder {
    fn new(max_bits: u32) -> Self {
        Encoder {
            codes: Codes::new(max_bits, CLEAR + 1),
            buf: [0; 20],
            bit_offset: 0,
            out: Vec::new(),
            in_count: 0,
            checkpoint: CHECK_GAP,
            ratio: 0,
        }
    }

    fn run(mut self, data: &[u8]) -> Vec<u8> {
        self.out.extend_from_slice(&MAGIC);
        self.out.push(BLOCK_MODE | self.codes.max_bits as u8);
        let Some((&first, rest)) = data.split_first() else {
            return self.out;
        };
        let mut table: std::collections::HashMap<u32, u32> = std::collections::HashMap::new();
        let mut ent = u32::from(first);
        self.in_count = 1;
        for &c in rest {
            self.in_count += 1;
            let key = (ent << 8) | u32::from(c);
            if let Some(&code) = table.get(&key) {
                ent = code;
                continue;
            }
            self.output(ent);
            ent = u32::from(c);
            if self.codes.free_ent < self.codes.max_max_code {
                table.insert(key, self.codes.free_ent);
                self.codes.free_ent += 1;
            } else if self.in_count >= self.checkpoint {
                self.check_ratio(&mut table);
            }
        }
        self.output(ent);
        if self.bit_offset > 0 {
            let n = self.bit_offset.div_ceil(8) as usize;
            self.out.extend_from_slice(&self.buf[..n]);
        }
        self.out
    }

    /// `cl_block`: once the table is full, reset it when the compression ratio drops.
    fn check_ratio(&mut self, table: &mut std::collections::HashMap<u32, u32>) {
        self.checkpoint = self.in_count + CHECK_GAP;
        let bytes_out = self.out.len() as u64;
        let rat = if self.in_count > 0x007f_ffff {
            match bytes_out >> 8 {
                0 => 0x7fff_ffff,
                r => self.in_count / r,
            }
        } else {
            (self.in_count << 8) / bytes_out.max(1)
        };
        if rat > self.ratio {
            self.ratio = rat;
        } else {
            self.ratio = 0;
            table.clear();
            self.codes.free_ent = CLEAR + 1;
            self.codes.clear_flag = true;
            self.output(CLEAR);
        }
    }

    fn output(&mut self, code: u32) {
        let idx = (self.bit_offset / 8) as usize;
        let shift = self.bit_offset % 8;
        let wide = code << shift;
        self.buf[idx] |= wide as u8;
        self.buf[idx + 1] |= (wide >> 8) as u8;
        self.buf[idx + 2] |= (wide >> 16) as u8;
        self.bit_offset += self.codes.n_bits;
        let group_bytes = self.codes.n_bits as usize;
        if self.bit_offset == self.codes.n_bits * 8 {
            self.out.extend_from_slice(&self.buf[..group_bytes]);
            self.buf = [0; 20];
            self.bit_offset = 0;
        }
        if self.codes.due() {
            // The reader only notices the width change after a whole group: pad it.
            if self.bit_offset > 0 {
                self.out.extend_from_slice(&self.buf[..group_bytes]);
                self.buf = [0; 20];
            }
            self.bit_offset = 0;
            self.codes.step();
        }
    }
}

/// Streaming `.Z` decoder: wraps any reader of compressed bytes.
pub struct LzwReader<R> {
    inner: R,
    started: bool,
    finished: bool,
    block_mode: bool,
    codes: Codes,
    buf: [u8; 20],
    bit_offset: i64,
    bit_size: i64,
    consumed: u64,
    prefix: Vec<u16>,
    suffix: Vec<u8>,
    old_code: u32,
    fin_char: u8,
    /// Decoded bytes not yet handed out, stored reversed (as the table walk yields them).
    pending: Vec<u8>,
}

impl<R: Read> LzwReader<R> {
    pub fn new(inner: R) -> Self {
        LzwReader {
            inner,
            started: false,
            finished: false,
            block_mode: true,
            codes: Codes::new(16, CLEAR + 1),
            buf: [0; 20],
            bit_offset: 0,
            bit_size: 0,
            consumed: 0,
            prefix: Vec::new(),
            suffix: Vec::new(),
            old_code: 0,
            fin_char: 0,
            pending: Vec::new(),
        }
    }

    fn fault(&self, what: impl Into<String>) -> io::Error {
        io::Error::new(
            io::ErrorKind::InvalidData,
            LzwFault {
                offset: self.consumed,
                what: what.into(),
            },
        )
    }

    fn fill(&mut self, want: usize) -> io::Result<usize> {
        let mut got = 0;
        while got < want {
            match self.inner.read(&mut self.buf[got..want]) {
                Ok(0) => break,
                Ok(n) => got += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
                Err(e) => return Err(e),
            }
        }
        self.consumed += got as u64;
        Ok(got)
    }

    fn start(&mut self) -> io::Result<()> {
        self.started = true;
        let got = self.fill(3)?;
        if got < 3 || self.buf[..2] != MAGIC {
            return Err(self.fault("the .Z magic 1f 9d and a flags byte"));
        }
        let flags = self.buf[2];
        let max_bits = u32::from(flags & BITS_MASK);
        self.block_mode = flags & BLOCK_MODE != 0;
        if !(INIT_BITS..=16).contains(&max_bits) {
            return Err(self.fault(format!("a code width of 9 to 16 bits, found {max_bits}")));
        }
        self.codes = Codes::new(max_bits, if self.block_mode { CLEAR + 1 } else { CLEAR });
        let table = self.codes.max_max_code as usize;
        self.prefix = vec![0; table];
        self.suffix = (0..table).map(|i| i as u8).collect();
        self.bit_offset = 0;
        self.bit_size = 0;
        Ok(())
    }

    fn next_code(&mut self) -> io::Result<Option<u32>> {
        if self.codes.due() || self.bit_offset >= self.bit_size {
            self.codes.step();
            self.buf = [0; 20];
            let got = self.fill(self.codes.n_bits as usize)?;
            self.bit_offset = 0;
            self.bit_size = (got as i64) * 8 - (i64::from(self.codes.n_bits) - 1);
            if self.bit_size <= 0 {
                return Ok(None);
            }
        }
        let idx = (self.bit_offset / 8) as usize;
        let shift = (self.bit_offset % 8) as u32;
        let raw = u32::from(self.buf[idx])
            | (u32::from(self.buf[idx + 1]) << 8)
            | (u32::from(self.buf[idx + 2]) << 16);
        self.bit_offset += i64::from(self.codes.n_bits);
        Ok(Some((raw >> shift) & ((1 << self.codes.n_bits) - 1)))
    }

    /// Decodes one code into `pending`; false at the end of the stream.
    fn decode_one(&mut self) -> io::Result<bool> {
        if !self.started {
            self.start()?;
            let Some(first) = self.next_code()? else {
                return Ok(false);
            };
            if first > 255 {
                return Err(self.fault(format!("a literal first code, found {first}")));
            }
            self.old_code = first;
            self.fin_char = first as u8;
            self.pending.push(first as u8);
            return Ok(true);
        }
        let Some(mut code) = self.next_code()? else {
            return Ok(false);
        };
        if code == CLEAR && self.block_mode {
            self.codes.clear_flag = true;
            self.codes.free_ent = CLEAR;
            match self.next_code()? {
                Some(c) => code = c,
                None => return Ok(false),
            }
        }
        let in_code = code;
        let start = self.pending.len();
        if code >= self.codes.free_ent {
            if code > self.codes.free_ent {
                return Err(self.fault(format!(
                    "a code at most {}, found {code}",
                    self.codes.free_ent
                )));
            }
            self.pending.push(self.fin_char);
            code = self.old_code;
        }
        let limit = self.codes.max_max_code as usize + 1;
        while code >= CLEAR {
            if self.pending.len() - start > limit {
                return Err(self.fault("an acyclic code table"));
            }
            self.pending.push(self.suffix[code as usize]);
            code = u32::from(self.prefix[code as usize]);
        }
        self.fin_char = self.suffix[code as usize];
        self.pending.push(self.fin_char);
        self.pending[start..].reverse();
        if self.codes.free_ent < self.codes.max_max_code {
            self.prefix[self.codes.free_ent as usize] = self.old_code as u16;
            self.suffix[self.codes.free_ent as usize] = self.fin_char;
            self.codes.free_ent += 1;
        }
        self.old_code = in_code;
        Ok(true)
    }
}

impl<R: Read> Read for LzwReader<R> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        while self.pending.is_empty() && !self.finished {
            if !self.decode_one()? {
                self.finished = true;
            }
        }
        let n = out.len().min(self.pending.len());
        out[..n].copy_from_slice(&self.pending[..n]);
        self.pending.drain(..n);
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(len: usize) -> Vec<u8> {
        let mut x: u32 = 12345;
        (0..len)
            .map(|i| {
                x = x.wrapping_mul(1_103_515_245).wrapping_add(12345);
                if i % 7 < 4 {
                    b"setAttr \".t\" 0 1 2;\n"[i % 20]
                } else {
                    (x >> 16) as u8
                }
            })
            .collect()
    }

    #[test]
    fn round_trips_many_sizes() {
        for len in [0, 1, 2, 3, 255, 256, 1000, 70_000, 400_000] {
            let data = sample(len);
            let z = compress_lzw(&data);
            assert_eq!(decompress_lzw(&z).unwrap(), data, "len {len}");
        }
    }

    /// What an external tool writes on stdout; the test fails (with its stderr) when the
    /// tool does.
    fn stdout_of(cmd: &mut std::process::Command) -> Vec<u8> {
        let out = cmd.output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        out.stdout
    }

    #[test]
    fn gzip_reads_our_output() {
        let Ok(status) = std::process::Command::new("gzip").arg("--version").output() else {
            eprintln!("skipping: gzip is not installed");
            return;
        };
        assert!(status.status.success());
        let dir = tempfile::tempdir().unwrap();
        let data = sample(300_000);
        let path = dir.path().join("s.Z");
        std::fs::write(&path, compress_lzw(&data)).unwrap();
        let out = stdout_of(std::process::Command::new("gzip").arg("-dc").arg(&path));
        assert_eq!(out, data);
    }

    /// ncompress's own output (CI installs it) decodes, and ours decodes with its
    /// `uncompress`, for inputs large enough to fill and reset the code table.
    #[test]
    fn ncompress_interoperates() {
        let Ok(probe) = std::process::Command::new("compress").arg("-V").output() else {
            eprintln!("skipping: ncompress (compress/uncompress) is not installed");
            return;
        };
        let _ = probe;
        let dir = tempfile::tempdir().unwrap();
        for (i, len) in [1usize, 5000, 200_000, 3_000_000].into_iter().enumerate() {
            let data = sample(len);
            let plain = dir.path().join(format!("d{i}"));
            std::fs::write(&plain, &data).unwrap();
            let theirs = std::process::Command::new("compress")
                .arg("-c")
                .arg(&plain)
                .output()
                .unwrap();
            assert!(!theirs.stdout.is_empty());
            assert_eq!(decompress_lzw(&theirs.stdout).unwrap(), data, "len {len}");
            let ours = dir.path().join(format!("o{i}.Z"));
            std::fs::write(&ours, compress_lzw(&data)).unwrap();
            let back = stdout_of(
                std::process::Command::new("uncompress")
                    .arg("-c")
                    .arg(&ours),
            );
            assert_eq!(back, data, "len {len}");
        }
    }

    #[test]
    fn corrupt_streams_fail_with_offsets() {
        assert!(decompress_lzw(b"\x1f\x9c\x90").is_err());
        assert!(decompress_lzw(b"\x1f\x9d\x85").is_err());
        let mut z = compress_lzw(&sample(5000));
        for b in z.iter_mut().skip(40).step_by(3) {
            *b = 0xff;
        }
        // Garbage may decode or fail, but must never panic or loop.
        let _ = decompress_lzw(&z);
        let err = decompress_lzw(b"\x1f\x9d\x90\xff\xff\xff").unwrap_err();
        assert!(err.to_string().contains("byte"), "{err}");
    }
}
