//! `.mov` channel files: a matrix of numbers, one row per frame and one column per
//! channel, separated by spaces, one row per line, no header. Which channel each column
//! is lives outside the file (the channel list of Maya's `movIn` / `movOut`); see
//! [`convert`] for turning rows into keyed curves and curves into rows.

pub mod convert;

use crate::error::Location;
use crate::{Error, Result};

/// The numbers of a `.mov` file, row-major.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MovData {
    channels: usize,
    values: Vec<f64>,
}

impl MovData {
    /// `values` row-major, `channels` per row.
    pub fn new(channels: usize, values: Vec<f64>) -> Result<Self> {
        if channels == 0 && !values.is_empty() {
            return Err(Error::Invalid("values without channels".into()));
        }
        if channels != 0 && !values.len().is_multiple_of(channels) {
            return Err(Error::Invalid(format!(
                "{} values do not fill rows of {channels} channels",
                values.len()
            )));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::Invalid(format!("value {i} is not finite")));
        }
        Ok(MovData { channels, values })
    }

    /// From rows that must all have the same length.
    pub fn from_rows(rows: &[Vec<f64>]) -> Result<Self> {
        let channels = rows.first().map_or(0, Vec::len);
        if let Some(i) = rows.iter().position(|r| r.len() != channels) {
            return Err(Error::Invalid(format!(
                "row {i} has {} values, row 0 has {channels}",
                rows[i].len()
            )));
        }
        MovData::new(channels, rows.concat())
    }

    pub fn channels(&self) -> usize {
        self.channels
    }

    pub fn rows(&self) -> usize {
        self.values.len().checked_div(self.channels).unwrap_or(0)
    }

    /// All values, row-major.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    pub fn row(&self, i: usize) -> Option<&[f64]> {
        let start = i.checked_mul(self.channels)?;
        self.values.get(start..start + self.channels)
    }

    /// One channel's values, a value per row.
    pub fn column(&self, j: usize) -> Option<Vec<f64>> {
        (j < self.channels).then(|| {
            self.values
                .iter()
                .skip(j)
                .step_by(self.channels)
                .copied()
                .collect()
        })
    }
}

/// Reads a `.mov` file (any [`crate::io`] logical name).
pub fn read(name: &str) -> Result<MovData> {
    let data = crate::io::read(name)?;
    let mov = read_bytes(&data).map_err(|e| e.with_source(name))?;
    data.check()?;
    Ok(mov)
}

/// Parses `.mov` text: blank lines are skipped; every other line must hold the same
/// number of numbers (spaces or tabs between them, CRLF allowed).
pub fn read_bytes(bytes: &[u8]) -> Result<MovData> {
    let mut values = Vec::new();
    let mut channels: Option<(usize, u32)> = None;
    let mut line_no = 0u32;
    let mut start = 0usize;
    while start < bytes.len() {
        let end = memchr::memchr(b'\n', &bytes[start..]).map_or(bytes.len(), |i| start + i);
        line_no += 1;
        let line = &bytes[start..end];
        let mut count = 0usize;
        let mut i = 0usize;
        while i < line.len() {
            if matches!(line[i], b' ' | b'\t' | b'\r' | 0x0b | 0x0c) {
                i += 1;
                continue;
            }
            let from = i;
            while i < line.len() && !matches!(line[i], b' ' | b'\t' | b'\r' | 0x0b | 0x0c) {
                i += 1;
            }
            let word = &line[from..i];
            let location = Location::text((start + from) as u64, line_no, from as u32 + 1);
            let number = std::str::from_utf8(word)
                .ok()
                .and_then(|w| w.parse::<f64>().ok())
                .filter(|x| x.is_finite());
            match number {
                Some(x) => values.push(x),
                None => {
                    return Err(Error::format_at(
                        location,
                        "a finite number",
                        crate::error::describe_bytes(word),
                    ))
                }
            }
            count += 1;
        }
        if count > 0 {
            match channels {
                None => channels = Some((count, line_no)),
                Some((n, first)) if n != count => {
                    return Err(Error::format_at(
                        Location::text(start as u64, line_no, 1),
                        format!("{n} numbers, as on line {first}"),
                        format!("{count}"),
                    ))
                }
                Some(_) => {}
            }
        }
        start = end + 1;
    }
    Ok(MovData {
        channels: channels.map_or(0, |(n, _)| n),
        values,
    })
}

/// How numbers are written.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct MovWriteOptions {
    /// Significant digits (like `movOut -precision`); `None` writes the shortest text
    /// that reads back to the same double (at most 17 digits).
    pub precision: Option<usize>,
}

/// `x` with `digits` significant digits, in its shortest form.
fn with_precision(x: f64, digits: usize) -> f64 {
    let digits = digits.clamp(1, 17);
    format!("{:.*e}", digits - 1, x).parse().unwrap_or(x)
}

/// The file's text.
pub fn to_bytes(data: &MovData, options: &MovWriteOptions) -> Vec<u8> {
    use std::fmt::Write as _;
    let mut out = String::with_capacity(data.values.len() * 12);
    if data.channels == 0 {
        return Vec::new();
    }
    for row in data.values.chunks(data.channels) {
        for (j, &v) in row.iter().enumerate() {
            if j > 0 {
                out.push(' ');
            }
            let v = match options.precision {
                Some(p) => with_precision(v, p),
                None => v,
            };
            let _ = write!(out, "{}", crate::anim::file::write::number(v));
        }
        out.push('\n');
    }
    out.into_bytes()
}

/// Writes `data` to `name` (atomically for paths).
pub fn write(name: &str, data: &MovData, options: &MovWriteOptions) -> Result<()> {
    crate::io::write(name, &to_bytes(data, options))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_rows_and_reports_ragged_ones() {
        let data = read_bytes(b"1.000 0.000 0.900\n\n4.0\t0 2e-3\r\n").unwrap();
        assert_eq!((data.rows(), data.channels()), (2, 3));
        assert_eq!(data.row(1), Some(&[4.0, 0.0, 0.002][..]));
        assert_eq!(data.column(2), Some(vec![0.9, 0.002]));
        assert_eq!(data.column(3), None);
        let e = read_bytes(b"1 2 3\n4 5\n").unwrap_err();
        let loc = e.location().unwrap();
        assert_eq!((loc.line, loc.column), (Some(2), Some(1)));
        let e = read_bytes(b"1 2 3\n4 x 5\n").unwrap_err();
        let loc = e.location().unwrap();
        assert_eq!((loc.line, loc.column, loc.offset), (Some(2), Some(3), 8));
        assert!(read_bytes(b"1 nan\n").is_err());
        assert_eq!(read_bytes(b"").unwrap().rows(), 0);
    }

    #[test]
    fn writes_exactly_or_with_precision() {
        let data =
            MovData::from_rows(&[vec![0.1, -2.0, 1.0 / 3.0], vec![1e-30, 5.5, 0.0]]).unwrap();
        let text = to_bytes(&data, &MovWriteOptions::default());
        assert_eq!(read_bytes(&text).unwrap(), data);
        let short =
            String::from_utf8(to_bytes(&data, &MovWriteOptions { precision: Some(4) })).unwrap();
        assert_eq!(short.lines().next(), Some("0.1 -2 0.3333"));
        assert!(MovData::from_rows(&[vec![1.0], vec![1.0, 2.0]]).is_err());
        assert!(MovData::new(2, vec![1.0, f64::NAN]).is_err());
    }
}
