//! Integer zoom: reduction by box averaging and enlargement by pixel replication (the IL
//! library zooms while reading; here it is applied to what was decoded).

use super::pixels::{Image, Samples};

/// How to resize a decoded picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Zoom {
    #[default]
    None,
    /// Each output pixel is the average of an n x n block (partial blocks at the right
    /// and bottom average what they hold). Depth takes the nearest surface in the block
    /// (the value of largest magnitude, since Maya stores 1/z), 0 when nothing was hit.
    Reduce(u32),
    /// Each pixel becomes an n x n block.
    Enlarge(u32),
}

impl Zoom {
    /// Parses `1/2` or `-2` (reduce by 2), `2` or `x2` (enlarge by 2), `1` (none).
    pub fn parse(text: &str) -> Option<Zoom> {
        let t = text.trim();
        let n = |s: &str| s.trim().parse::<u32>().ok().filter(|&n| n > 0);
        let zoom = if let Some(d) = t.strip_prefix("1/").or_else(|| t.strip_prefix('-')) {
            Zoom::Reduce(n(d)?)
        } else {
            Zoom::Enlarge(n(t.strip_prefix('x').unwrap_or(t))?)
        };
        Some(zoom.normalised())
    }

    fn normalised(self) -> Zoom {
        match self {
            Zoom::Reduce(1) | Zoom::Enlarge(1) | Zoom::Reduce(0) | Zoom::Enlarge(0) => Zoom::None,
            z => z,
        }
    }

    /// The size of a `w` x `h` picture after zooming.
    pub fn size(self, w: u32, h: u32) -> (u32, u32) {
        match self.normalised() {
            Zoom::None => (w, h),
            Zoom::Reduce(n) => (w.div_ceil(n), h.div_ceil(n)),
            Zoom::Enlarge(n) => (w.saturating_mul(n), h.saturating_mul(n)),
        }
    }

    pub fn apply(self, image: Image) -> Image {
        match self.normalised() {
            Zoom::None => image,
            Zoom::Reduce(n) => reduce(image, n as usize),
            Zoom::Enlarge(n) => enlarge(image, n as usize),
        }
    }
}

fn reduce(image: Image, n: usize) -> Image {
    let (w, h) = (image.width as usize, image.height as usize);
    let (ow, oh) = (w.div_ceil(n), h.div_ceil(n));
    let nc = image.channels.count();
    let average = |get: &dyn Fn(usize) -> u64, out: &mut dyn FnMut(usize, u64)| {
        for oy in 0..oh {
            for ox in 0..ow {
                let (y0, y1) = (oy * n, ((oy + 1) * n).min(h));
                let (x0, x1) = (ox * n, ((ox + 1) * n).min(w));
                let count = ((y1 - y0) * (x1 - x0)) as u64;
                for c in 0..nc {
                    let mut sum = 0u64;
                    for y in y0..y1 {
                        for x in x0..x1 {
                            sum += get((y * w + x) * nc + c);
                        }
                    }
                    out((oy * ow + ox) * nc + c, (sum + count / 2) / count);
                }
            }
        }
    };
    let pixels = image.pixels.as_ref().map(|p| match p {
        Samples::U8(v) => {
            let mut o = vec![0u8; ow * oh * nc];
            average(&|i| u64::from(v[i]), &mut |i, s| o[i] = s as u8);
            Samples::U8(o)
        }
        Samples::U16(v) => {
            let mut o = vec![0u16; ow * oh * nc];
            average(&|i| u64::from(v[i]), &mut |i, s| o[i] = s as u16);
            Samples::U16(o)
        }
    });
    let depth = image.depth.as_ref().map(|d| {
        let mut o = vec![0f32; ow * oh];
        for oy in 0..oh {
            for ox in 0..ow {
                let mut best = 0f32;
                for y in oy * n..((oy + 1) * n).min(h) {
                    for x in ox * n..((ox + 1) * n).min(w) {
                        let z = d[y * w + x];
                        if z.is_finite() && z.abs() > best.abs() {
                            best = z;
                        }
                    }
                }
                o[oy * ow + ox] = best;
            }
        }
        o
    });
    Image {
        width: ow as u32,
        height: oh as u32,
        channels: image.channels,
        pixels,
        depth,
    }
}

fn enlarge(image: Image, n: usize) -> Image {
    let (w, h) = (image.width as usize, image.height as usize);
    let nc = image.channels.count();
    fn grow<T: Copy>(v: &[T], w: usize, h: usize, nc: usize, n: usize) -> Vec<T> {
        let mut out = Vec::with_capacity(v.len() * n * n);
        for y in 0..h {
            let row = &v[y * w * nc..(y + 1) * w * nc];
            let start = out.len();
            for px in row.chunks_exact(nc) {
                for _ in 0..n {
                    out.extend_from_slice(px);
                }
            }
            let len = out.len() - start;
            for _ in 1..n {
                out.extend_from_within(start..start + len);
            }
        }
        out
    }
    Image {
        width: (w * n) as u32,
        height: (h * n) as u32,
        channels: image.channels,
        pixels: image.pixels.as_ref().map(|p| match p {
            Samples::U8(v) => Samples::U8(grow(v, w, h, nc, n)),
            Samples::U16(v) => Samples::U16(grow(v, w, h, nc, n)),
        }),
        depth: image.depth.as_ref().map(|d| grow(d, w, h, 1, n)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::header::Channels;

    #[test]
    fn reduce_and_enlarge() {
        let img = Image {
            width: 3,
            height: 2,
            channels: Channels::Gray,
            pixels: Some(Samples::U8(vec![0, 10, 100, 20, 31, 200])),
            depth: Some(vec![0.0, -0.5, 0.0, -0.25, 0.0, 0.0]),
        };
        let r = Zoom::Reduce(2).apply(img.clone());
        assert_eq!((r.width, r.height), (2, 1));
        assert_eq!(r.pixels, Some(Samples::U8(vec![15, 150])));
        assert_eq!(r.depth, Some(vec![-0.5, 0.0]));
        let e = Zoom::parse("x2").unwrap().apply(img);
        assert_eq!((e.width, e.height), (6, 4));
        assert_eq!(e.pixel(1, 1), Some(vec![0]));
        assert_eq!(e.pixel(5, 3), Some(vec![200]));
        assert_eq!(Zoom::parse("1/4"), Some(Zoom::Reduce(4)));
        assert_eq!(Zoom::parse("1"), Some(Zoom::None));
        assert_eq!(Zoom::parse("zero"), None);
        assert_eq!(Zoom::Reduce(3).size(640, 480), (214, 160));
    }
}
