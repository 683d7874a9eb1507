//! The JSON API (docs/view-api.md), independent of HTTP: the server answers requests with
//! it and `--static` renders its answers ahead of time.

use std::collections::VecDeque;
use std::path::Path;
use std::sync::{Arc, Condvar, Mutex, OnceLock, RwLock};

use serde_json::{json, Value};

use crate::cache::{Blob, FrameCache};
use crate::items::{self, Item, Kind, Loaded};
use crate::security::{PathRefused, Roots};
use crate::{curves, picture, scene};

/// An API answer.
pub enum Answer {
    Json(Value),
    /// A frame blob (`application/octet-stream`).
    Blob(Blob),
    /// The bytes of a file under the roots.
    File(Vec<u8>),
    Error(u16, String),
}

fn not_found(what: impl Into<String>) -> Answer {
    Answer::Error(404, what.into())
}

/// The viewer's state: the items, the roots that confine them, the frame cache.
pub struct App {
    pub roots: Roots,
    items: RwLock<Vec<Arc<Item>>>,
    pub cache: FrameCache,
    opener: mayaio::io::Opener,
    ahead: Mutex<VecDeque<(usize, usize)>>,
    ahead_ready: Condvar,
    stopping: std::sync::atomic::AtomicBool,
    /// Frames decoded ahead of a request (default).
    pub read_ahead: usize,
}

/// Query parameters.
pub type Query = Vec<(String, String)>;

fn param<'q>(q: &'q Query, key: &str) -> Option<&'q str> {
    q.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

fn number<T: std::str::FromStr>(q: &Query, key: &str) -> Option<T> {
    param(q, key).and_then(|v| v.parse().ok())
}

impl App {
    /// Builds the items from the command line's paths.
    pub fn new(paths: &[String], cache_bytes: usize) -> Result<App, String> {
        let mut roots = Roots::default();
        let mut items = Vec::new();
        for p in paths {
            let (found, new_roots) = items::expand(p)?;
            for r in new_roots {
                roots.add(&r).map_err(|e| format!("{}: {e}", r.display()))?;
            }
            for (kind, name, frames) in found {
                items.push(Arc::new(Item::new(kind, name, frames)));
            }
        }
        if items.is_empty() {
            return Err("nothing to view: give pictures, sequences, scenes or .anim files".into());
        }
        Ok(App {
            roots,
            items: RwLock::new(items),
            cache: FrameCache::new(cache_bytes),
            opener: mayaio::io::Opener::new(),
            ahead: Mutex::new(VecDeque::new()),
            ahead_ready: Condvar::new(),
            stopping: std::sync::atomic::AtomicBool::new(false),
            read_ahead: 8,
        })
    }

    pub fn items(&self) -> Vec<Arc<Item>> {
        self.items.read().map(|v| v.clone()).unwrap_or_default()
    }

    fn item(&self, id: usize) -> Option<Arc<Item>> {
        self.items.read().ok()?.get(id).cloned()
    }

    fn name_of(path: &Path) -> String {
        path.to_string_lossy().to_string()
    }

    /// Reads a scene or curve file once.
    fn loaded<'i>(&self, item: &'i Item) -> Result<&'i Loaded, String> {
        item.loaded
            .get_or_init(|| {
                let name = Self::name_of(item.path());
                match item.kind {
                    Kind::Scene => scene::open(&self.opener, &name)
                        .map(|s| Loaded::Scene {
                            scene: Box::new(s),
                            curves: OnceLock::new(),
                        })
                        .map_err(|e| e.to_string()),
                    Kind::Curves => self
                        .opener
                        .read(&name)
                        .and_then(|d| curves::from_anim(&d, &name))
                        .map(|(entries, warnings)| Loaded::Curves { entries, warnings })
                        .map_err(|e| e.to_string()),
                    _ => Err("not a scene or curve file".into()),
                }
            })
            .as_ref()
            .map_err(Clone::clone)
    }

    fn curve_entries<'i>(&self, item: &'i Item) -> Result<&'i [curves::Entry], String> {
        match self.loaded(item)? {
            Loaded::Curves { entries, .. } => Ok(entries),
            Loaded::Scene { scene, curves } => curves
                .get_or_init(|| curves::from_scene(scene).map_err(|e| e.to_string()))
                .as_deref()
                .map_err(Clone::clone),
        }
    }

    fn item_json(&self, id: usize, item: &Item) -> Value {
        json!({
            "id": id,
            "kind": item.kind,
            "name": item.name,
            "frames": item.frames.len(),
            "first_frame": item.frames.first().map(|f| f.0),
            "last_frame": item.frames.last().map(|f| f.0),
        })
    }

    /// Answers `GET /api/{path}` (path without the prefix, split at `/`).
    pub fn answer(&self, path: &[&str], q: &Query) -> Answer {
        match path {
            ["items"] => {
                let items: Vec<Value> = self
                    .items()
                    .iter()
                    .enumerate()
                    .map(|(i, it)| self.item_json(i, it))
                    .collect();
                Answer::Json(json!({
                    "items": items,
                    "version": env!("CARGO_PKG_VERSION"),
                    "audit": false,
                }))
            }
            ["cache"] => Answer::Json(json!(self.cache.stats())),
            ["open"] => match param(q, "path") {
                Some(p) => self.open(p),
                None => Answer::Error(400, "open wants ?path=".into()),
            },
            ["item", id, rest @ ..] => {
                let Some(id) = id.parse::<usize>().ok() else {
                    return not_found(format!("no item {id}"));
                };
                let Some(item) = self.item(id) else {
                    return not_found(format!("no item {id}"));
                };
                self.item_answer(id, &item, rest, q)
            }
            _ => not_found(format!("no API endpoint /api/{}", path.join("/"))),
        }
    }

    fn item_answer(&self, id: usize, item: &Item, rest: &[&str], q: &Query) -> Answer {
        let r = || -> Result<Answer, String> {
            Ok(match rest {
                [] => {
                    let mut v = self.item_json(id, item);
                    match item.kind {
                        Kind::Image | Kind::Sequence => {
                            v["frame_numbers"] =
                                json!(item.frames.iter().map(|f| f.0).collect::<Vec<_>>());
                        }
                        Kind::Scene => {
                            let Loaded::Scene { scene: s, .. } = self.loaded(item)? else {
                                return Err("not a scene".into());
                            };
                            let roots = &self.roots;
                            v["scene"] = scene::summary(s, &|p: &Path| {
                                std::fs::canonicalize(p)
                                    .ok()
                                    .filter(|c| roots.contains(c))
                                    .map(|c| roots.display(&c))
                            });
                        }
                        Kind::Curves => {
                            if let Loaded::Curves { warnings, .. } = self.loaded(item)? {
                                v["warnings"] = json!(warnings);
                            }
                        }
                    }
                    Answer::Json(v)
                }
                ["curves"] => Answer::Json(curves::list(self.curve_entries(item)?)),
                ["curve", k, tail @ ..] => {
                    let entries = self.curve_entries(item)?;
                    let Some(e) = k.parse::<usize>().ok().and_then(|k| entries.get(k)) else {
                        return Ok(not_found(format!("no curve {k}")));
                    };
                    match tail {
                        [] => Answer::Json(curves::detail(e)),
                        ["eval"] => {
                            let (a, b) = curves::static_span(e);
                            let from = number(q, "from").unwrap_or(a);
                            let to = number(q, "to").unwrap_or(b);
                            let n = number(q, "n").unwrap_or(1000);
                            match curves::evaluate(e, from, to, n) {
                                Ok(v) => Answer::Json(v),
                                Err(m) => Answer::Error(400, m),
                            }
                        }
                        _ => not_found("no such curve endpoint"),
                    }
                }
                ["node", nid] => {
                    let Loaded::Scene { scene: s, .. } = self.loaded(item)? else {
                        return Ok(not_found("not a scene"));
                    };
                    match nid.parse::<u32>().ok().and_then(|n| scene::node(s, n)) {
                        Some(v) => Answer::Json(v),
                        None => not_found(format!("no node {nid}")),
                    }
                }
                ["type", k] => {
                    let Loaded::Scene { scene: s, .. } = self.loaded(item)? else {
                        return Ok(not_found("not a scene"));
                    };
                    match k
                        .parse::<usize>()
                        .ok()
                        .and_then(|k| scene::nodes_of_type(s, k))
                    {
                        Some(v) => Answer::Json(v),
                        None => not_found(format!("no type {k}")),
                    }
                }
                ["frame", n, tail @ ..] => {
                    let Some(index) = n.parse::<usize>().ok().filter(|i| *i < item.frames.len())
                    else {
                        return Ok(not_found(format!("no frame {n}")));
                    };
                    if !matches!(item.kind, Kind::Image | Kind::Sequence) {
                        return Ok(not_found("not a picture"));
                    }
                    let file = Self::name_of(&item.frames[index].1);
                    match tail {
                        [] => {
                            let blob = self.frame(id, item, index)?;
                            let ahead = number(q, "ahead").unwrap_or(self.read_ahead);
                            let step = number::<i64>(q, "step").unwrap_or(1);
                            self.schedule_ahead(id, item, index, ahead, step);
                            Answer::Blob(blob)
                        }
                        ["info"] => Answer::Json(
                            picture::info(&self.opener, &file).map_err(|e| e.to_string())?,
                        ),
                        ["pixel", x, y] => {
                            let (Ok(x), Ok(y)) = (x.parse(), y.parse()) else {
                                return Ok(Answer::Error(400, "pixel/X/Y wants numbers".into()));
                            };
                            match picture::pixel(&self.opener, &file, x, y) {
                                Ok(p) => Answer::Json(json!(p)),
                                Err(e) => Answer::Error(400, e.to_string()),
                            }
                        }
                        _ => not_found("no such frame endpoint"),
                    }
                }
                _ => not_found("no such item endpoint"),
            })
        };
        r().unwrap_or_else(|e| Answer::Error(422, e))
    }

    /// A frame's blob, from the cache or decoded now.
    pub fn frame(&self, id: usize, item: &Item, index: usize) -> Result<Blob, String> {
        let file = Self::name_of(&item.frames[index].1);
        self.cache.get_or_decode((id, index), || {
            picture::decode(&self.opener, &file)
                .map(|img| picture::blob(&img))
                .map_err(|e| e.to_string())
        })
    }

    fn schedule_ahead(&self, id: usize, item: &Item, index: usize, ahead: usize, step: i64) {
        let count = item.frames.len();
        if count < 2 || ahead == 0 {
            return;
        }
        let frame_bytes = self.cache.stats().bytes / self.cache.stats().frames.max(1);
        let ahead = ahead
            .min(count - 1)
            .min(self.cache.capacity(frame_bytes).saturating_sub(1))
            .min(256);
        let Ok(mut queue) = self.ahead.lock() else {
            return;
        };
        queue.clear();
        let direction = if step < 0 { -1 } else { 1 };
        for k in 1..=ahead as i64 {
            let i = (index as i64 + k * direction).rem_euclid(count as i64);
            queue.push_back((id, i as usize));
        }
        drop(queue);
        self.ahead_ready.notify_all();
    }

    /// Runs a read-ahead worker until [`App::stop`].
    pub fn ahead_worker(self: &Arc<App>) {
        use std::sync::atomic::Ordering;
        loop {
            let key = {
                let Ok(mut q) = self.ahead.lock() else { return };
                loop {
                    if self.stopping.load(Ordering::SeqCst) {
                        return;
                    }
                    if let Some(k) = q.pop_front() {
                        break k;
                    }
                    q = match self.ahead_ready.wait(q) {
                        Ok(q) => q,
                        Err(_) => return,
                    };
                }
            };
            if !self.cache.wanted(key) {
                continue;
            }
            if let Some(item) = self.item(key.0) {
                let _ = self.frame(key.0, &item, key.1);
            }
        }
    }

    /// Ends the read-ahead workers.
    pub fn stop(&self) {
        self.stopping
            .store(true, std::sync::atomic::Ordering::SeqCst);
        self.ahead_ready.notify_all();
    }

    /// Adds a file under the roots as a new item (`/api/open?path=`).
    fn open(&self, requested: &str) -> Answer {
        let canon = match self.roots.resolve(requested) {
            Ok(c) => c,
            Err(e @ PathRefused::Missing(..)) => return not_found(e.to_string()),
            Err(e) => return Answer::Error(403, e.to_string()),
        };
        if let Some(i) = self
            .items()
            .iter()
            .position(|it| it.frames.len() == 1 && it.path() == canon)
        {
            return Answer::Json(json!({"id": i}));
        }
        let kind = match items::classify(&canon) {
            Ok(Some(k)) => k,
            Ok(None) => {
                return Answer::Error(415, format!("{requested}: not something the viewer shows"))
            }
            Err(e) => return Answer::Error(422, format!("{requested}: {e}")),
        };
        let name = self.roots.display(&canon);
        let Ok(mut items) = self.items.write() else {
            return Answer::Error(500, "item list unavailable".into());
        };
        items.push(Arc::new(Item::new(kind, name, vec![(0, canon)])));
        Answer::Json(json!({"id": items.len() - 1}))
    }

    /// `GET /files/{path}`: a file under the roots, as it is on disk.
    pub fn file(&self, requested: &str) -> Answer {
        match self.roots.resolve(requested) {
            Ok(canon) if canon.is_file() => match std::fs::read(&canon) {
                Ok(bytes) => Answer::File(bytes),
                Err(e) => Answer::Error(404, format!("{requested}: {e}")),
            },
            Ok(_) => Answer::Error(404, format!("{requested}: not a file")),
            Err(e @ PathRefused::Missing(..)) => not_found(e.to_string()),
            Err(e) => Answer::Error(403, e.to_string()),
        }
    }
}
