//! `PATH` and `INCL` blocks: include other structured files, found through a search path.
//!
//! An `INCL` chunk's data is one or more file names separated by NUL bytes or newlines. A
//! `PATH` chunk's data is a list of directories (separated by NUL, newline or the
//! platform's path separator) appended to the search path for the `INCL`s that follow it
//! in the same file. A relative name is looked up beside the including file first, then
//! along the search path (the caller's, flib `FLsetpath`/`FLaddpath`, plus `PATH`s).
//!
//! Resolution is explicit: nothing is opened while parsing. Maya's own `.mb` files carry
//! `INCL` chunks that are not file names, so includes are followed only when asked.
//! Loops and missing files are reported, never followed.
//!
//! Names from inside a file are plain paths, never logical names: an `INCL` of
//! `pipe:cmd` or `host:path` is looked up as a file of that name, whatever the opener
//! allows (see [`crate::io::Opener::read_content_path`]). Only regular files are opened
//! (`/dev/zero` or a FIFO is refused without blocking), within the opener's limits. The
//! included file is someone else's: a problem in it is reported without any of its bytes
//! (no "found ...", no sizes or offsets read from it), so that an include of a secret file
//! cannot leak it through error messages.

use std::path::{Path, PathBuf};

use super::document::{parse, Body};
use super::tag::Tag;
use crate::io::{Opener, SearchPath};

/// One include, resolved or not.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Include {
    /// The name as written in the `INCL` chunk.
    pub name: String,
    /// Offset of the `INCL` chunk in the including file.
    pub offset: u64,
    /// Where the name was found.
    pub path: Option<PathBuf>,
    /// Why it could not be followed (missing, loop, too deep, unreadable, malformed).
    pub problem: Option<String>,
    /// Includes of the included file.
    pub includes: Vec<Include>,
}

impl Include {
    /// Every problem in this include and below, with the chain of names leading to it.
    pub fn problems(&self) -> Vec<(Vec<String>, u64, String)> {
        let mut out = Vec::new();
        self.collect(&mut Vec::new(), &mut out);
        out
    }

    fn collect(&self, chain: &mut Vec<String>, out: &mut Vec<(Vec<String>, u64, String)>) {
        chain.push(self.name.clone());
        if let Some(p) = &self.problem {
            out.push((chain.clone(), self.offset, p.clone()));
        }
        for inc in &self.includes {
            inc.collect(chain, out);
        }
        chain.pop();
    }
}

/// Deepest include nesting followed.
pub const MAX_INCLUDE_DEPTH: usize = 32;

/// Resolves every include of the file `name`, recursively.
pub fn resolve_includes(opener: &Opener, name: &str) -> crate::Result<Vec<Include>> {
    let path = PathBuf::from(name);
    let data = opener.read(name)?;
    let mut stack = vec![canonical(&path)];
    includes_of(
        opener,
        &path,
        &data,
        opener.get_search_path().clone(),
        &mut stack,
    )
    .map_err(|e| e.with_source(name))
}

fn canonical(p: &Path) -> PathBuf {
    std::fs::canonicalize(p).unwrap_or_else(|_| p.to_path_buf())
}

fn split_names(data: &[u8]) -> Vec<String> {
    data.split(|&b| b == 0 || b == b'\n' || b == b'\r')
        .map(|s| String::from_utf8_lossy(s).trim().to_string())
        .filter(|s| !s.is_empty())
        .collect()
}

fn includes_of(
    opener: &Opener,
    path: &Path,
    data: &[u8],
    mut search: SearchPath,
    stack: &mut Vec<PathBuf>,
) -> crate::Result<Vec<Include>> {
    let doc = parse(data)?;
    let here = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut out = Vec::new();
    for node in doc.nodes() {
        let Body::Chunk { data: range, .. } = &node.body else {
            continue;
        };
        let bytes = &data[range.start as usize..range.end as usize];
        if node.tag == Tag::PATH {
            for dir in split_names(bytes) {
                for d in SearchPath::parse(&dir).dirs() {
                    search.add(if d.is_relative() {
                        here.join(d)
                    } else {
                        d.clone()
                    });
                }
            }
        } else if node.tag == Tag::INCL {
            for name in split_names(bytes) {
                out.push(follow(opener, &here, &search, stack, name, node.offset));
            }
        }
    }
    Ok(out)
}

fn follow(
    opener: &Opener,
    here: &Path,
    search: &SearchPath,
    stack: &mut Vec<PathBuf>,
    name: String,
    offset: u64,
) -> Include {
    let mut inc = Include {
        name,
        offset,
        path: None,
        problem: None,
        includes: Vec::new(),
    };
    let wanted = Path::new(&inc.name);
    let found = if wanted.is_absolute() {
        wanted.exists().then(|| wanted.to_path_buf())
    } else {
        let beside = here.join(wanted);
        if beside.exists() {
            Some(beside)
        } else {
            search.resolve(wanted).filter(|p| p != wanted || p.exists())
        }
    };
    let Some(found) = found else {
        inc.problem = Some(format!(
            "included file '{}' not found beside {} or on the search path",
            inc.name,
            here.display()
        ));
        return inc;
    };
    inc.path = Some(found.clone());
    let key = canonical(&found);
    if let Some(first) = stack.iter().position(|p| *p == key) {
        let chain: Vec<String> = stack[first..]
            .iter()
            .chain(std::iter::once(&key))
            .map(|p| p.display().to_string())
            .collect();
        inc.problem = Some(format!("include loop: {}", chain.join(" -> ")));
        return inc;
    }
    if stack.len() >= MAX_INCLUDE_DEPTH {
        inc.problem = Some(format!(
            "includes nested deeper than {MAX_INCLUDE_DEPTH} files"
        ));
        return inc;
    }
    let data = match opener.read_content_path(&found) {
        Ok(d) => d,
        Err(e) => {
            inc.problem = Some(content_free(&found, &e));
            return inc;
        }
    };
    stack.push(key);
    let parsed = includes_of(opener, &found, &data, search.clone(), stack);
    match parsed.and_then(|children| data.check().map(|()| children)) {
        Ok(children) => inc.includes = children,
        Err(e) => inc.problem = Some(content_free(&found, &e)),
    }
    stack.pop();
    inc
}

/// What went wrong with an included file, in words that carry none of its bytes: the
/// kind of failure only (an OS error, or "not a valid IFF file").
fn content_free(path: &Path, e: &crate::Error) -> String {
    let what = match e {
        crate::Error::Io { source, .. } => match source.kind() {
            std::io::ErrorKind::InvalidData => "cannot be read within the limits".to_string(),
            _ => source.to_string(),
        },
        crate::Error::Format(_) | crate::Error::Unsupported { .. } => {
            "is not a valid structured IFF file".to_string()
        }
        crate::Error::NotPermitted(_) | crate::Error::Invalid(_) => "cannot be read".to_string(),
    };
    format!("included file {}: {what}", path.display())
}
