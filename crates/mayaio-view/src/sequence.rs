//! Image sequences as fcheck names them: `render.####.iff` (one `#` per digit, padded),
//! `render.@.iff` (unpadded), `render.1-100#.iff` (a frame range, padding from the
//! files), `render.%04d.iff` (printf style), or a directory whose numbered pictures are
//! grouped by the text around their frame number.
//!
//! A sequence is a sorted list of (frame number, file). Nothing here reads file contents.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Most directory entries looked at (a directory of millions of files is not a sequence
/// anyone flips through; the cap keeps a scan bounded).
pub const MAX_SCAN: usize = 200_000;

/// A numbered run of files.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Sequence {
    /// The pattern, `dir/render.####.iff` style (for display).
    pub pattern: String,
    pub frames: Vec<(i64, PathBuf)>,
}

/// The parts of a name pattern: text before and after the frame number, the padding
/// (0 = none), and an optional frame range.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Pattern {
    prefix: String,
    suffix: String,
    /// Digits the number is padded to; `None` accepts any padding.
    padding: Option<usize>,
    range: Option<(i64, i64)>,
}

/// True when `name` looks like a sequence pattern rather than a file name.
pub fn is_pattern(name: &str) -> bool {
    let file = Path::new(name)
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    parse_pattern(&file).is_some()
}

fn parse_pattern(file: &str) -> Option<Pattern> {
    // printf: %d, %04d
    if let Some(start) = file.find('%') {
        let rest = &file[start + 1..];
        let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
        if rest[digits.len()..].starts_with('d') {
            let padding = digits.trim_start_matches('0').parse::<usize>().ok();
            return Some(Pattern {
                prefix: file[..start].to_string(),
                suffix: rest[digits.len() + 1..].to_string(),
                padding: Some(padding.unwrap_or(0)),
                range: None,
            });
        }
    }
    if let Some(start) = file.find('@') {
        return Some(Pattern {
            prefix: file[..start].to_string(),
            suffix: file[start + 1..].to_string(),
            padding: Some(0),
            range: None,
        });
    }
    let start = file.find('#')?;
    let hashes = file[start..].chars().take_while(|c| *c == '#').count();
    let suffix = file[start + hashes..].to_string();
    // `name.1-100#.ext`: a range written just before one `#`.
    let head = &file[..start];
    let range = if hashes == 1 {
        parse_range_tail(head)
    } else {
        None
    };
    match range {
        Some((prefix, a, b)) => Some(Pattern {
            prefix: prefix.to_string(),
            suffix,
            padding: None,
            range: Some((a.min(b), a.max(b))),
        }),
        None => Some(Pattern {
            prefix: head.to_string(),
            suffix,
            padding: Some(hashes),
            range: None,
        }),
    }
}

/// `render.1-100` -> (`render.`, 1, 100): digits, a dash, digits at the end.
fn parse_range_tail(head: &str) -> Option<(&str, i64, i64)> {
    let (left, last) = head.rsplit_once('-')?;
    if last.is_empty() || !last.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let first_start = left.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if first_start == left.len() {
        return None;
    }
    Some((
        &left[..first_start],
        left[first_start..].parse().ok()?,
        last.parse().ok()?,
    ))
}

/// The frame number of `file` under `p`, if it matches.
fn match_frame(p: &Pattern, file: &str) -> Option<i64> {
    let middle = file.strip_prefix(&p.prefix)?.strip_suffix(&p.suffix)?;
    let digits = middle.strip_prefix('-').unwrap_or(middle);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    match p.padding {
        Some(0) => {}
        // Padded to n digits; longer only when the number needs it (no leading zero).
        Some(n) if digits.len() < n || (digits.len() > n && digits.starts_with('0')) => {
            return None
        }
        _ => {}
    }
    let frame: i64 = middle.parse().ok()?;
    if let Some((a, b)) = p.range {
        if frame < a || frame > b {
            return None;
        }
    }
    Some(frame)
}

fn list_dir(dir: &Path) -> std::io::Result<Vec<String>> {
    let mut names = Vec::new();
    for entry in std::fs::read_dir(dir)?.take(MAX_SCAN) {
        let entry = entry?;
        if entry.file_type().map(|t| t.is_file() || t.is_symlink())? {
            names.push(entry.file_name().to_string_lossy().to_string());
        }
    }
    Ok(names)
}

/// Expands a pattern (`dir/render.####.iff`) into the files that exist, sorted by frame.
pub fn expand(pattern: &str) -> std::io::Result<Sequence> {
    let path = Path::new(pattern);
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file = path
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    let p = parse_pattern(&file).ok_or_else(|| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("{pattern}: not a sequence pattern (####, @, 1-100#, %04d)"),
        )
    })?;
    let mut frames: Vec<(i64, PathBuf)> = list_dir(&dir)?
        .into_iter()
        .filter_map(|name| match_frame(&p, &name).map(|f| (f, dir.join(name))))
        .collect();
    frames.sort();
    frames.dedup_by_key(|(f, _)| *f);
    Ok(Sequence {
        pattern: pattern.to_string(),
        frames,
    })
}

/// Splits a file name into (prefix, frame digits, suffix) around its LAST run of digits.
fn split_number(name: &str) -> Option<(&str, &str, &str)> {
    let bytes = name.as_bytes();
    let mut end = bytes.len();
    // The digits must come before the extension: look for the last digit run.
    while end > 0 && !bytes[end - 1].is_ascii_digit() {
        end -= 1;
    }
    if end == 0 {
        return None;
    }
    let mut start = end;
    while start > 0 && bytes[start - 1].is_ascii_digit() {
        start -= 1;
    }
    Some((&name[..start], &name[start..end], &name[end..]))
}

/// Groups the numbered files of a directory whose names pass `keep` into sequences (two
/// or more frames), longest first; the other files are returned as singles.
pub fn scan_dir(
    dir: &Path,
    keep: impl Fn(&str) -> bool,
) -> std::io::Result<(Vec<Sequence>, Vec<PathBuf>)> {
    let mut names = list_dir(dir)?;
    names.retain(|n| keep(n));
    names.sort();
    let mut groups: BTreeMap<(String, String), Vec<(i64, String)>> = BTreeMap::new();
    let mut singles = Vec::new();
    for name in names {
        match split_number(&name) {
            Some((pre, digits, suf)) => match digits.parse::<i64>() {
                Ok(frame) => groups
                    .entry((pre.to_string(), suf.to_string()))
                    .or_default()
                    .push((frame, name.clone())),
                Err(_) => singles.push(dir.join(&name)),
            },
            None => singles.push(dir.join(&name)),
        }
    }
    let mut sequences = Vec::new();
    for ((pre, suf), mut files) in groups {
        if files.len() < 2 {
            singles.extend(files.into_iter().map(|(_, n)| dir.join(n)));
            continue;
        }
        files.sort();
        files.dedup_by_key(|(f, _)| *f);
        let width = files
            .iter()
            .map(|(_, n)| n.len() - pre.len() - suf.len())
            .min()
            .unwrap_or(1);
        let pattern = dir.join(format!("{pre}{}{suf}", "#".repeat(width)));
        sequences.push(Sequence {
            pattern: pattern.to_string_lossy().to_string(),
            frames: files.into_iter().map(|(f, n)| (f, dir.join(n))).collect(),
        });
    }
    sequences.sort_by_key(|s| std::cmp::Reverse(s.frames.len()));
    singles.sort();
    Ok((sequences, singles))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns() {
        let p = parse_pattern("render.####.iff").unwrap();
        assert_eq!((p.prefix.as_str(), p.suffix.as_str()), ("render.", ".iff"));
        assert_eq!(p.padding, Some(4));
        assert_eq!(match_frame(&p, "render.0012.iff"), Some(12));
        assert_eq!(match_frame(&p, "render.12.iff"), None);
        assert_eq!(match_frame(&p, "render.12345.iff"), Some(12345));
        assert_eq!(match_frame(&p, "render.0012.iff.bak"), None);

        let p = parse_pattern("render.1-100#.iff").unwrap();
        assert_eq!(p.prefix, "render.");
        assert_eq!(p.range, Some((1, 100)));
        assert_eq!(match_frame(&p, "render.0100.iff"), Some(100));
        assert_eq!(match_frame(&p, "render.101.iff"), None);

        let p = parse_pattern("r.%04d.exr").unwrap();
        assert_eq!((p.prefix.as_str(), p.padding), ("r.", Some(4)));
        let p = parse_pattern("r.@.png").unwrap();
        assert_eq!(match_frame(&p, "r.7.png"), Some(7));
        assert!(parse_pattern("render.0001.iff").is_none());
        assert!(!is_pattern("dir#/render.0001.iff"));
    }

    #[test]
    fn directory_groups() {
        let dir = tempfile::tempdir().unwrap();
        for f in 1..=3 {
            std::fs::write(dir.path().join(format!("beauty.{f:04}.iff")), b"x").unwrap();
        }
        std::fs::write(dir.path().join("depth.0001.iff"), b"x").unwrap();
        std::fs::write(dir.path().join("notes.txt"), b"x").unwrap();
        let (seqs, singles) = scan_dir(dir.path(), |n| n.ends_with(".iff")).unwrap();
        assert_eq!(seqs.len(), 1);
        assert_eq!(seqs[0].frames.len(), 3);
        assert!(seqs[0].pattern.ends_with("beauty.####.iff"));
        assert_eq!(singles.len(), 1);
        let s = expand(&seqs[0].pattern).unwrap();
        assert_eq!(s.frames.iter().map(|f| f.0).collect::<Vec<_>>(), [1, 2, 3]);
        let r = expand(&dir.path().join("beauty.2-3#.iff").to_string_lossy()).unwrap();
        assert_eq!(r.frames.len(), 2);
    }
}
