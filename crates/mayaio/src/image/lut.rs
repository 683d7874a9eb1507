//! Lookup-table correction applied while decoding, as the IL library's `ILsetlookups`
//! offers: one table for every colour channel (alpha left alone), or one per channel.

use crate::error::Error;

use super::header::{Bits, Channels};

/// Lookup tables: 256 entries for 8-bit images, 65536 for 16-bit ones.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Lut {
    U8(Vec<Vec<u8>>),
    U16(Vec<Vec<u16>>),
}

impl Lut {
    /// A gamma correction table (`out = max * (in / max)^(1/gamma)`), for every colour
    /// channel but alpha.
    pub fn gamma(gamma: f64, bits: Bits) -> crate::Result<Lut> {
        if !(gamma.is_finite() && gamma > 0.0) {
            return Err(Error::Invalid(format!(
                "gamma must be a positive number, not {gamma}"
            )));
        }
        let max = f64::from(bits.max_value());
        let map = |i: u32| (max * (f64::from(i) / max).powf(1.0 / gamma)).round();
        Ok(match bits {
            Bits::Eight => Lut::U8(vec![(0..256).map(|i| map(i) as u8).collect()]),
            Bits::Sixteen => Lut::U16(vec![(0..65536).map(|i| map(i) as u16).collect()]),
        })
    }

    fn tables(&self) -> usize {
        match self {
            Lut::U8(t) => t.len(),
            Lut::U16(t) => t.len(),
        }
    }

    /// Checks the tables against an image's sample size and channels.
    pub fn check(&self, bits: Bits, channels: Channels) -> crate::Result<()> {
        let (entries, ok_bits) = match self {
            Lut::U8(t) => (t.iter().all(|t| t.len() == 256), bits == Bits::Eight),
            Lut::U16(t) => (t.iter().all(|t| t.len() == 65536), bits == Bits::Sixteen),
        };
        if !ok_bits {
            return Err(Error::Invalid(format!(
                "a lookup table for {} samples cannot correct a {}-bit image",
                match self {
                    Lut::U8(_) => "8-bit",
                    Lut::U16(_) => "16-bit",
                },
                bits.bits()
            )));
        }
        if !entries {
            return Err(Error::Invalid(
                "lookup tables need 256 entries (8-bit) or 65536 entries (16-bit)".into(),
            ));
        }
        let n = self.tables();
        if n != 1 && n != channels.count() {
            return Err(Error::Invalid(format!(
                "{n} lookup tables for {} channels: give one (colour channels) or one per channel",
                channels.count()
            )));
        }
        Ok(())
    }

    /// Which table channel `c` of `nc` uses (`None`: leave it).
    fn table_index(&self, c: usize, nc: usize, alpha: bool) -> Option<usize> {
        if self.tables() == 1 {
            (!(alpha && c == nc - 1)).then_some(0)
        } else {
            Some(c)
        }
    }

    /// Corrects interleaved 8-bit samples of `nc` channels (`alpha`: the last is alpha).
    pub fn apply_u8(&self, samples: &mut [u8], nc: usize, alpha: bool) {
        let Lut::U8(tables) = self else { return };
        for c in 0..nc {
            let Some(t) = self.table_index(c, nc, alpha) else {
                continue;
            };
            let t = &tables[t];
            for s in samples.iter_mut().skip(c).step_by(nc) {
                *s = t[usize::from(*s)];
            }
        }
    }

    /// Corrects interleaved 16-bit samples.
    pub fn apply_u16(&self, samples: &mut [u16], nc: usize, alpha: bool) {
        let Lut::U16(tables) = self else { return };
        for c in 0..nc {
            let Some(t) = self.table_index(c, nc, alpha) else {
                continue;
            };
            let t = &tables[t];
            for s in samples.iter_mut().skip(c).step_by(nc) {
                *s = t[usize::from(*s)];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_table_skips_alpha() {
        let invert = Lut::U8(vec![(0..=255u8).rev().collect()]);
        invert.check(Bits::Eight, Channels::Rgba).unwrap();
        let mut px = [0u8, 10, 255, 7];
        invert.apply_u8(&mut px, 4, true);
        assert_eq!(px, [255, 245, 0, 7]);
        assert!(invert.check(Bits::Sixteen, Channels::Rgba).is_err());
        let g = Lut::gamma(2.2, Bits::Sixteen).unwrap();
        let mut px = [0u16, 65535, 32768];
        g.apply_u16(&mut px, 3, false);
        assert_eq!(px[..2], [0, 65535]);
        assert!(px[2] > 32768);
        assert!(Lut::U8(vec![vec![0; 256]; 2])
            .check(Bits::Eight, Channels::Rgb)
            .is_err());
    }
}
