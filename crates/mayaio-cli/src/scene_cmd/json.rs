//! `mayaio to-json FILE [-o OUT]`: the whole scene as one JSON document: header, units,
//! requires, references, every node with its attributes' decoded values, connections and
//! relationships. Written node by node as it is decoded, so the output never exists as
//! one big value in memory; values are decoded one node at a time.

use std::io::Write;

use clap::Args;
use mayaio::scene::value::SetAttr;
use mayaio::scene::{Node, Origin, Scene};
use serde::Serialize;

use super::paths::{DagPathArgs, Paths};
use super::LoadArgs;
use crate::common::{CmdResult, Ctx, Failure};

#[derive(Args, Debug)]
pub struct ToJsonArgs {
    pub file: String,
    /// Where to write (atomic for paths; `-` is stdout).
    #[arg(short, long, default_value = "-", value_name = "OUT")]
    pub output: String,
    /// Indented output (bigger; compact by default).
    #[arg(long)]
    pub pretty: bool,
    /// Values in internal units (cm, radians, seconds) instead of the file's.
    #[arg(long)]
    pub internal: bool,
    /// Leave attribute values out (nodes, DAG and connections only).
    #[arg(long)]
    pub no_values: bool,
    #[command(flatten)]
    pub paths: DagPathArgs,
    #[command(flatten)]
    pub load: LoadArgs,
}

#[derive(Serialize)]
struct Header<'a> {
    file: &'a str,
    version: Option<&'a str>,
    codeset: Option<&'a str>,
    units: Units,
    /// `file` (currentUnit) or `internal` (cm, rad, s).
    value_units: &'static str,
    requires: &'a [mayaio::scene::Requirement],
    file_info: Vec<(&'a str, &'a str)>,
    references: &'a [mayaio::scene::Reference],
    /// Deepest DAG path written whole (deeper ones are their last this-many components,
    /// without the leading `|`); null with `--full-paths`.
    path_levels: Option<usize>,
}

#[derive(Serialize)]
struct Units {
    linear: String,
    angular: String,
    time: String,
}

#[derive(Serialize)]
struct NodeJson {
    name: String,
    path: String,
    #[serde(rename = "type")]
    type_name: Option<String>,
    origin: Origin,
    uuid: Option<String>,
    /// Full paths of every DAG parent (several when instanced).
    parents: Vec<String>,
    shared: bool,
    locked: bool,
    line: Option<u32>,
    attributes: Vec<AttrJson>,
}

/// One setAttr (chunks merged), compact: flags only where the file sets them.
#[derive(Serialize, Default)]
struct AttrJson {
    line: Option<u32>,
    /// The plug as written, without the node (`t`, `vt[0:7]`, `uvst[0].uvsp[0:3]`).
    #[serde(skip_serializing_if = "String::is_empty")]
    plug: String,
    /// Long name of the attribute, when the schema or the file defines it.
    #[serde(skip_serializing_if = "Option::is_none")]
    attribute: Option<String>,
    #[serde(rename = "type", skip_serializing_if = "Option::is_none")]
    type_name: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    type_source: Option<mayaio::scene::value::TypeSource>,
    #[serde(skip_serializing_if = "Option::is_none")]
    value: Option<mayaio::scene::value::Value>,
    #[serde(skip_serializing_if = "Option::is_none")]
    size: Option<u64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    keyable: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lock: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    channel_box: Option<bool>,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    altered: bool,
    /// Neither the schema nor the file defines the attribute: numbers as written.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    unknown_attribute: bool,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    dynamic: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    error: Option<String>,
}

impl AttrJson {
    fn of(line: Option<u32>, s: SetAttr) -> AttrJson {
        AttrJson {
            line,
            plug: s.plug.attribute_path(),
            attribute: s.attribute,
            type_name: s.type_name,
            type_source: Some(s.type_source),
            value: s.value,
            size: s.size,
            keyable: s.keyable,
            lock: s.lock,
            channel_box: s.channel_box,
            altered: s.altered,
            unknown_attribute: s.unknown_attribute,
            dynamic: s.dynamic,
            error: None,
        }
    }
}

#[derive(Serialize)]
struct ConnectionJson {
    source: String,
    destination: String,
    next_available: bool,
    locked: bool,
    force: bool,
    /// Set when a loaded reference makes the connection.
    reference: Option<usize>,
}

#[derive(Serialize)]
struct RelationshipJson {
    kind: String,
    owner: Option<String>,
    members: Vec<String>,
    line: Option<u32>,
}

/// Writes JSON values with separators, compact or indented.
struct Writer<W: Write> {
    out: W,
    pretty: bool,
}

impl<W: Write> Writer<W> {
    fn raw(&mut self, s: &str) -> std::io::Result<()> {
        self.out.write_all(s.as_bytes())
    }

    fn value(&mut self, v: &impl Serialize) -> std::io::Result<()> {
        let r = if self.pretty {
            serde_json::to_writer_pretty(&mut self.out, v)
        } else {
            serde_json::to_writer(&mut self.out, v)
        };
        r.map_err(std::io::Error::other)
    }

    fn key(&mut self, first: bool, key: &str) -> std::io::Result<()> {
        let sep = if first { "" } else { "," };
        if self.pretty {
            self.raw(&format!("{sep}\n\"{key}\": "))
        } else {
            self.raw(&format!("{sep}\"{key}\":"))
        }
    }

    /// A list written item by item.
    fn list<T: Serialize>(&mut self, items: impl Iterator<Item = T>) -> std::io::Result<()> {
        self.raw("[")?;
        for (i, item) in items.enumerate() {
            if i > 0 {
                self.raw(",")?;
            }
            if self.pretty {
                self.raw("\n")?;
            }
            self.value(&item)?;
        }
        self.raw("]")
    }
}

fn node_json(n: &Node<'_>, args: &ToJsonArgs, paths: &Paths, errors: &mut usize) -> NodeJson {
    let scene = n.scene();
    let attributes = if args.no_values {
        Vec::new()
    } else {
        n.decoded()
            .into_iter()
            .map(|(stmt, r)| {
                let line = stmt.line();
                match r {
                    Ok(mut set) => {
                        if args.internal {
                            let units = scene.units_at(stmt.id());
                            set.value = set.value.take().map(|v| v.to_internal(&units));
                        }
                        AttrJson::of(line, set)
                    }
                    Err(e) => {
                        *errors += 1;
                        // The first few go to stderr too, located.
                        if *errors <= 10 {
                            eprintln!("mayaio: {e}");
                        }
                        AttrJson {
                            line,
                            error: Some(e.to_string()),
                            ..AttrJson::default()
                        }
                    }
                }
            })
            .collect()
    };
    NodeJson {
        name: n.name(),
        path: paths.path(n),
        type_name: n.type_name().map(str::to_string),
        origin: n.origin(),
        uuid: n.uuid(),
        parents: n.parents().iter().map(|p| paths.path(p)).collect(),
        shared: n.is_shared(),
        locked: n.is_locked(),
        line: n.create_statement().and_then(|s| s.line()),
        attributes,
    }
}

fn write_scene<W: Write>(
    w: &mut Writer<W>,
    scene: &Scene,
    args: &ToJsonArgs,
) -> std::io::Result<usize> {
    let units = scene.units();
    let header = Header {
        file: &args.file,
        version: scene.version(),
        codeset: scene.document().header().codeset.as_deref(),
        units: Units {
            linear: units.linear.name().to_string(),
            angular: units.angular.name().to_string(),
            time: units.time.name().to_string(),
        },
        value_units: if args.internal { "internal" } else { "file" },
        requires: scene.requires(),
        file_info: scene
            .file_info()
            .iter()
            .map(|f| (f.key.as_str(), f.value.as_str()))
            .collect(),
        references: scene.references(),
        path_levels: (!args.paths.full_paths).then_some(mayaio::scene::OUTPUT_PATH_LEVELS),
    };
    // The header's fields, then the big lists streamed.
    let head = serde_json::to_value(&header).map_err(std::io::Error::other)?;
    w.raw("{")?;
    let mut first = true;
    if let serde_json::Value::Object(map) = head {
        for (k, v) in map {
            w.key(first, &k)?;
            w.value(&v)?;
            first = false;
        }
    }
    let mut errors = 0usize;
    let paths = Paths::new(args.paths);
    w.key(first, "nodes")?;
    w.list(
        scene
            .nodes()
            .map(|n| node_json(&n, args, &paths, &mut errors)),
    )?;
    paths.report(&args.file);
    w.key(false, "connections")?;
    w.list(scene.connections().map(|c| ConnectionJson {
        source: c.source_plug(),
        destination: c.destination_plug(),
        next_available: c.next_available(),
        locked: c.locked(),
        force: c.force(),
        reference: c.reference_index(),
    }))?;
    w.key(false, "relationships")?;
    w.list(scene.relationships().into_iter().map(|r| RelationshipJson {
        kind: r.kind,
        owner: r.owner.map(|o| o.short_name()),
        members: r.members.iter().map(|m| m.short_name()).collect(),
        line: r.statement.line(),
    }))?;
    w.key(false, "script_nodes")?;
    w.value(&scene.script_nodes())?;
    w.raw(if w.pretty { "\n}\n" } else { "}\n" })?;
    Ok(errors)
}

pub fn to_json(ctx: &Ctx, args: ToJsonArgs) -> CmdResult {
    mayaio::io::ensure_not_input(&args.file, &args.output)?;
    let scene = super::load(ctx, &args.file, &args.load)?;
    let out = super::Sink::create(ctx, &args.output)?;
    let mut w = Writer {
        out: std::io::BufWriter::with_capacity(1 << 16, out),
        pretty: args.pretty,
    };
    let errors =
        write_scene(&mut w, &scene, &args).map_err(|e| mayaio::Error::io(&args.output, e))?;
    let out = w
        .out
        .into_inner()
        .map_err(|e| mayaio::Error::io(&args.output, e.into_error()))?;
    out.commit()?;
    if errors > 0 {
        eprintln!(
            "mayaio: {}: {errors} setAttr value(s) did not decode (their errors are in the output)",
            args.file
        );
        return Err(Failure::Reported);
    }
    Ok(())
}
