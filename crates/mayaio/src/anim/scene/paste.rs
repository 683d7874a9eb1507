//! Paste: an `.anim` file onto a scene's attributes, as Maya's Paste Keys does (replace,
//! merge, insert; a time offset; by name or by clipboard order).

use std::collections::{HashMap, HashSet};

use super::read::{
    canonical_channel, connections_of, curve_nodes, long_names, node_curve, short_attr,
    Placeholders,
};
use super::write::create_curve;
use crate::anim::curve::Curve;
use crate::anim::file::{AnimFile, Entry};
use crate::anim::key::Key;
use crate::scene::{Direction, EditReport, Origin, Scene};
use crate::{Error, Result};

/// How pasted keys combine with a curve already on the attribute (Maya's Paste Keys).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PasteMode {
    /// The pasted curve replaces the existing one completely (`replaceCompletely`).
    #[default]
    Replace,
    /// Pasted keys replace existing keys at the same times; the others stay.
    Merge,
    /// Existing keys from the paste start on move later by the clipboard's length, then
    /// the pasted keys go in.
    Insert,
}

/// Options of [`import`].
#[derive(Debug, Clone, Default)]
pub struct ImportOptions {
    pub mode: PasteMode,
    /// Added to every pasted key's time (seconds; input units for unitless input).
    pub time_offset: f64,
    /// Target objects. By name: only entries for these nodes are pasted (all when empty).
    /// By order: clipboard row `i` goes onto `nodes[i]`.
    pub nodes: Vec<String>,
    pub by_order: bool,
    /// Skip entries whose node or attribute the scene lacks instead of failing.
    pub skip_missing: bool,
}

/// What [`import`] did, per pasted channel.
#[derive(Debug, Clone, Default, serde::Serialize)]
pub struct ImportReport {
    /// `(plug, curve node)` for every curve node created.
    pub created: Vec<(String, String)>,
    /// Curve nodes deleted because a pasted curve replaced them.
    pub replaced: Vec<String>,
    /// Entries not pasted, with the reason.
    pub skipped: Vec<(String, String)>,
    #[serde(skip)]
    pub edits: EditReport,
}

/// The channel (`node.leaf`) an entry is pasted onto.
fn target_of(
    scene: &Scene,
    entry: &Entry,
    options: &ImportOptions,
    rows: &[u32],
) -> Result<(String, String)> {
    let leaf = entry
        .leaf
        .clone()
        .or_else(|| {
            entry
                .attribute
                .as_ref()
                .map(|a| a.rsplit('.').next().unwrap_or(a).to_string())
        })
        .ok_or_else(|| Error::Invalid(format!("{}: names no attribute", entry.channel())))?;
    let node_name = if options.by_order {
        let row = rows
            .iter()
            .position(|r| *r == entry.row)
            .unwrap_or(usize::MAX);
        options.nodes.get(row).cloned().ok_or_else(|| {
            Error::Invalid(format!(
                "{}: clipboard row {} has no target node ({} given)",
                entry.channel(),
                entry.row,
                options.nodes.len()
            ))
        })?
    } else {
        entry
            .node
            .clone()
            .ok_or_else(|| Error::Invalid(format!("{}: names no node", entry.channel())))?
    };
    let channel = format!("{node_name}.{leaf}");
    let canonical = canonical_channel(scene, &channel).unwrap_or(channel);
    Ok((canonical, leaf))
}

/// Keys of `existing` and `pasted` combined as `mode` says (both internal units).
fn combine(
    existing: &Curve,
    pasted: &Curve,
    mode: PasteMode,
    clip: Option<(f64, f64)>,
) -> Result<Curve> {
    let Some((start, end)) = pasted.time_range() else {
        return Ok(existing.clone());
    };
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()));
    let mut keys: Vec<Key> = match mode {
        PasteMode::Replace => return Ok(pasted.clone()),
        PasteMode::Merge => existing
            .keys()
            .iter()
            .filter(|k| !pasted.keys().iter().any(|p| near(p.time, k.time)))
            .cloned()
            .collect(),
        PasteMode::Insert => {
            let length = clip.map_or(end - start, |(a, b)| b - a);
            existing
                .keys()
                .iter()
                .map(|k| {
                    let mut k = k.clone();
                    if k.time >= start - 1e-12 {
                        k.time += length;
                    }
                    k
                })
                .filter(|k| !pasted.keys().iter().any(|p| near(p.time, k.time)))
                .collect()
        }
    };
    keys.extend(pasted.keys().iter().cloned());
    let mut settings = *pasted.settings();
    settings.pre_infinity = existing.pre_infinity();
    settings.post_infinity = existing.post_infinity();
    settings.weighted = existing.is_weighted() || pasted.is_weighted();
    Curve::new(keys, settings)
}

/// A curve this file connects to a channel: what replacing it needs.
#[derive(Debug, Clone)]
struct Existing {
    name: String,
    uuid: Option<String>,
    /// The destination as the connectAttr writes it (a placeholder for referenced nodes).
    connected: String,
    origin: Origin,
    drives: usize,
}

/// The curves of the scene by the channel they drive.
fn existing_curves(scene: &Scene) -> Result<HashMap<String, Existing>> {
    let mut out = HashMap::new();
    let mut placeholders = Placeholders::default();
    for node in curve_nodes(scene) {
        let (driven, _) = connections_of(&node, &mut placeholders);
        for d in &driven {
            out.insert(
                d.channel(),
                Existing {
                    name: node.short_name(),
                    uuid: node.uuid(),
                    connected: d.connected.clone(),
                    origin: node.origin(),
                    drives: driven.len(),
                },
            );
        }
    }
    Ok(out)
}

/// Pastes the curves of an `.anim` file onto a scene's attributes. Each entry's channel
/// (`node.leaf`, or `--nodes` by order) gets a new animCurve node (named `node_leaf` like
/// Maya's) connected to it; a curve this file already connects there (directly, or to a
/// referenced node through the reference's placeholder) is replaced, keeping its name,
/// UUID and connection, its keys combined with the pasted ones for merge and insert.
/// Nothing is written; the scene's document is edited.
pub fn import(scene: &mut Scene, file: &AnimFile, options: &ImportOptions) -> Result<ImportReport> {
    let mut report = ImportReport::default();
    let file_units = file.header.units(&scene.units());
    let mut rows: Vec<u32> = Vec::new();
    for e in file.entries.iter() {
        if !rows.contains(&e.row) {
            rows.push(e.row);
        }
    }
    let wanted: Option<HashSet<String>> = if !options.by_order && !options.nodes.is_empty() {
        Some(
            options
                .nodes
                .iter()
                .map(|n| match scene.find(n) {
                    Some(node) => node.short_name(),
                    None => n.rsplit('|').next().unwrap_or(n).to_string(),
                })
                .collect(),
        )
    } else {
        None
    };
    let clip = match (file.header.start_time, file.header.end_time) {
        (Some(a), Some(b)) => Some((a * file_units.time.seconds(), b * file_units.time.seconds())),
        _ => None,
    };
    let mut existing = existing_curves(scene)?;
    for entry in file.entries.iter() {
        let Some(fc) = &entry.curve else { continue };
        if entry.attribute.is_none() && entry.leaf.is_none() {
            continue; // an unconnected curve: nothing to paste it onto
        }
        let (channel, leaf) = target_of(scene, entry, options, &rows)?;
        let (node_part, _) = channel.rsplit_once('.').unwrap_or((&channel, ""));
        let node_part = node_part.to_string();
        if wanted.as_ref().is_some_and(|w| !w.contains(&node_part)) {
            continue;
        }
        let mut pasted = fc.curve.clone();
        if options.time_offset != 0.0 {
            pasted.offset(options.time_offset, 0.0)?;
        }
        let (curve, name, uuid, destination) = match existing.get(&channel).cloned() {
            Some(old) => {
                if old.origin != Origin::Created {
                    return Err(Error::Invalid(format!(
                        "{channel} is driven by {}, which a reference creates: it cannot be replaced here",
                        old.name
                    )));
                }
                if old.drives > 1 {
                    return Err(Error::Invalid(format!(
                        "{channel} is driven by {}, which drives {} attributes: not replaced",
                        old.name, old.drives
                    )));
                }
                let previous = node_curve(&scene.get(&old.name)?)?;
                let combined = combine(&previous, &pasted, options.mode, clip)?;
                let r = scene.delete_node(&old.name)?;
                report.edits = std::mem::take(&mut report.edits).merge(r);
                report.replaced.push(old.name.clone());
                (combined, old.name, old.uuid, old.connected)
            }
            None => {
                let node = match scene.find(&node_part) {
                    Some(n) => n,
                    None if options.skip_missing => {
                        report.skipped.push((
                            entry.channel(),
                            format!("no node named '{node_part}' in the scene"),
                        ));
                        continue;
                    }
                    None => {
                        scene.get(&node_part)?;
                        return Err(Error::Invalid(format!("no node '{node_part}'")));
                    }
                };
                let attr = short_attr(node.type_name(), &leaf);
                // Something other than an animCurve may drive it.
                let (_, want) = long_names(&node, &attr);
                if let Some(c) = node
                    .connections(Direction::Upstream, None)
                    .into_iter()
                    .find(|c| long_names(&node, &c.destination_attr()).1 == want)
                {
                    let why = format!(
                        "{channel} is driven by {} ({}): disconnect it first",
                        c.source_plug(),
                        c.source().type_name().unwrap_or("?")
                    );
                    if options.skip_missing {
                        report.skipped.push((entry.channel(), why));
                        continue;
                    }
                    return Err(Error::Invalid(why));
                }
                let short = node.name().replace(':', "_");
                let base = format!("{short}_{leaf}");
                let dest = format!("{}.{attr}", node.short_name());
                (pasted, base, None, dest)
            }
        };
        let (created, r) = create_curve(
            scene,
            &name,
            &curve,
            std::slice::from_ref(&destination),
            uuid.as_deref(),
        )?;
        report.edits = std::mem::take(&mut report.edits).merge(r);
        existing.insert(
            channel.clone(),
            Existing {
                name: created.clone(),
                uuid,
                connected: destination,
                origin: Origin::Created,
                drives: 1,
            },
        );
        report.created.push((channel, created));
    }
    Ok(report)
}
