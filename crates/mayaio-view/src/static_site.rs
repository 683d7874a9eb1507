//! `mayaio view --static OUT/`: the same page written as files, with the API answers it
//! needs rendered ahead of time. Each answer is a small script
//! (`OUT/api/<path>.js` calling `mayaioStatic(path, value)`) so that the report opens
//! straight from disk (`file://`), where browsers refuse `fetch`; frame blobs are base64
//! inside their script. Curves are pre-evaluated over their key range with one range's
//! margin each side (infinity shown); scenes get every node up to [`MAX_NODES`].

use std::path::{Path, PathBuf};

use base64::Engine;
use serde_json::{json, Value};

use crate::app::{Answer, App, Query};
use crate::assets;
use crate::items::Kind;

/// Most scene nodes written per scene.
pub const MAX_NODES: usize = 20_000;
/// Samples of each pre-evaluated curve.
pub const CURVE_SAMPLES: usize = 2000;

/// What was written.
#[derive(Debug, Default, serde::Serialize)]
pub struct Report {
    pub files: usize,
    pub bytes: u64,
    pub errors: Vec<String>,
    /// Nodes not written because a scene had more than [`MAX_NODES`].
    pub nodes_left_out: usize,
}

struct Writer<'a> {
    out: &'a Path,
    report: Report,
}

impl Writer<'_> {
    fn write(&mut self, rel: &str, bytes: &[u8]) -> std::io::Result<()> {
        let path: PathBuf = self.out.join(rel);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let name = path.to_string_lossy().to_string();
        let opener = mayaio::io::Opener::new();
        let mut out = opener
            .create(&name)
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        std::io::Write::write_all(&mut out, bytes)?;
        out.commit()
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        self.report.files += 1;
        self.report.bytes += bytes.len() as u64;
        Ok(())
    }

    /// Renders one API answer as `api/<path>.js`; returns the JSON for callers that walk on.
    fn answer(&mut self, app: &App, path: &str, q: &Query) -> std::io::Result<Option<Value>> {
        let segments: Vec<&str> = path.split('/').collect();
        let a = app.answer(&segments, q);
        self.emit(path, a)
    }

    fn emit(&mut self, path: &str, answer: Answer) -> std::io::Result<Option<Value>> {
        let (payload, value) = match answer {
            Answer::Json(v) => (v.to_string(), Some(v)),
            Answer::Blob(b) => (
                format!(
                    "\"{}\"",
                    base64::engine::general_purpose::STANDARD.encode(b.as_slice())
                ),
                None,
            ),
            Answer::File(_) => return Ok(None),
            Answer::Error(code, m) => {
                self.report.errors.push(format!("{path}: {m}"));
                (json!({"error": m, "status": code}).to_string(), None)
            }
        };
        let text = format!(
            "mayaioStatic({}, {payload});\n",
            serde_json::to_string(path).unwrap_or_default()
        );
        self.write(&format!("api/{path}.js"), text.as_bytes())?;
        Ok(value)
    }
}

/// Writes the viewer for `app`'s items into `out`.
pub fn write(app: &App, out: &Path) -> std::io::Result<Report> {
    std::fs::create_dir_all(out)?;
    let mut w = Writer {
        out,
        report: Report::default(),
    };
    w.write("index.html", assets::page(true).as_bytes())?;
    for (name, _, bytes) in assets::ASSETS {
        w.write(&format!("assets/{name}"), bytes)?;
    }
    let none = Query::new();
    w.answer(app, "items", &none)?;
    for (id, item) in app.items().iter().enumerate() {
        let base = format!("item/{id}");
        let summary = w.answer(app, &base, &none)?;
        match item.kind {
            Kind::Image | Kind::Sequence => {
                for n in 0..item.frames.len() {
                    let q = vec![("ahead".to_string(), "0".to_string())];
                    w.answer(app, &format!("{base}/frame/{n}"), &q)?;
                    w.answer(app, &format!("{base}/frame/{n}/info"), &none)?;
                }
            }
            Kind::Scene => {
                let nodes = summary
                    .as_ref()
                    .and_then(|s| s["scene"]["nodes"].as_u64())
                    .unwrap_or(0) as usize;
                let types = summary
                    .as_ref()
                    .and_then(|s| s["scene"]["other_types"].as_array().map(Vec::len))
                    .unwrap_or(0);
                for k in 0..types {
                    w.answer(app, &format!("{base}/type/{k}"), &none)?;
                }
                write_nodes(app, &mut w, &base, nodes)?;
                write_curves(app, &mut w, &base)?;
            }
            Kind::Curves => write_curves(app, &mut w, &base)?,
        }
    }
    Ok(w.report)
}

fn write_nodes(app: &App, w: &mut Writer<'_>, base: &str, count: usize) -> std::io::Result<()> {
    let none = Query::new();
    let mut written = 0;
    // Node ids are dense from 0; stale ids simply answer 404 and are skipped.
    let mut id = 0u32;
    let mut misses = 0;
    while written < count.min(MAX_NODES) && misses < 1000 {
        let path = format!("{base}/node/{id}");
        let segments: Vec<&str> = path.split('/').collect();
        let a = app.answer(&segments, &none);
        if matches!(a, Answer::Json(_)) {
            w.emit(&path, a)?;
            written += 1;
            misses = 0;
        } else {
            misses += 1;
        }
        id += 1;
    }
    w.report.nodes_left_out += count.saturating_sub(written);
    Ok(())
}

fn write_curves(app: &App, w: &mut Writer<'_>, base: &str) -> std::io::Result<()> {
    let none = Query::new();
    let list = w.answer(app, &format!("{base}/curves"), &none)?;
    let count = list.as_ref().and_then(Value::as_array).map_or(0, Vec::len);
    for k in 0..count {
        w.answer(app, &format!("{base}/curve/{k}"), &none)?;
        let q = vec![("n".to_string(), CURVE_SAMPLES.to_string())];
        w.answer(app, &format!("{base}/curve/{k}/eval"), &q)?;
    }
    Ok(())
}
