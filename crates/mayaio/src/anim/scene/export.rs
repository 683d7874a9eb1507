//! Export: a scene's curves as an `.anim` file, in clipboard order with placeholders for
//! the channels of a node that have no curve.

use std::collections::{HashMap, HashSet};

use super::read::curves;
use super::{DrivenPlug, SceneCurve};
use crate::anim::file::{AnimFile, Entry, FileCurve, Header};
use crate::scene::Scene;
use crate::Result;

/// What [`to_anim_file`] exports.
#[derive(Debug, Clone, Default)]
pub struct ExportOptions {
    /// The objects whose animation to export, in this order (default: every animated
    /// node, in load order).
    pub nodes: Vec<String>,
    /// Also the DAG descendants of `nodes` (depth first), with placeholders for those
    /// without curves, like Export Selection with hierarchy below.
    pub hierarchy: bool,
    /// Add curves that drive nothing, named by their node (for evaluation and listing:
    /// an `.anim` file could not apply them to anything).
    pub include_unconnected: bool,
}

/// The curves of a scene as an `.anim` clipboard: one row per object, one entry per
/// animated attribute (attr index in connection order), placeholders for listed or
/// hierarchy objects without curves; `child` is the object's number of DAG children
/// in hierarchy exports (as Maya writes it) and 0 otherwise.
pub fn to_anim_file(scene: &Scene, options: &ExportOptions) -> Result<AnimFile> {
    let all = curves(scene)?;
    let units = scene.units();
    // Curves by driven node (shortest unique name), in connection order.
    let mut by_node: HashMap<String, Vec<(&DrivenPlug, &SceneCurve)>> = HashMap::new();
    let mut order: Vec<String> = Vec::new();
    for sc in &all {
        for d in &sc.driven {
            if !by_node.contains_key(&d.node) {
                order.push(d.node.clone());
            }
            by_node.entry(d.node.clone()).or_default().push((d, sc));
        }
    }
    // The objects, in clipboard order, with their child counts.
    let mut objects: Vec<(String, u32, bool)> = Vec::new();
    if options.nodes.is_empty() {
        // Driven nodes in load order of the nodes themselves.
        let mut rank: HashMap<String, usize> = HashMap::new();
        for (i, n) in scene.nodes().enumerate() {
            rank.entry(n.short_name()).or_insert(i);
        }
        order.sort_by_key(|n| rank.get(n).copied().unwrap_or(usize::MAX));
        objects.extend(order.iter().map(|n| (n.clone(), 0, false)));
    } else {
        let mut seen = HashSet::new();
        for name in &options.nodes {
            let node = scene.get(name)?;
            let mut list = vec![node];
            if options.hierarchy {
                list.extend(node.descendants());
            }
            for n in list {
                if !seen.insert(n.id()) {
                    continue;
                }
                let children = if options.hierarchy {
                    n.children().len() as u32
                } else {
                    0
                };
                objects.push((n.short_name(), children, true));
            }
        }
    }
    let mut entries = Vec::new();
    for (row, (name, child, placeholder_ok)) in objects.iter().enumerate() {
        match by_node.get(name) {
            Some(list) => {
                for (a, (d, sc)) in list.iter().enumerate() {
                    let mut e = Entry::new(&d.node, &d.attribute, FileCurve::new(sc.curve.clone()));
                    e.leaf = Some(d.leaf.clone());
                    e.row = row as u32;
                    e.child = *child;
                    e.attr = a as u32;
                    entries.push(e);
                }
            }
            None if *placeholder_ok => {
                entries.push(Entry::placeholder(name, row as u32, *child));
            }
            None => {}
        }
    }
    if options.include_unconnected {
        for sc in all.iter().filter(|c| c.driven.is_empty()) {
            let mut e = Entry::new(&sc.name, "", FileCurve::new(sc.curve.clone()));
            e.attribute = None;
            e.leaf = None;
            e.node = Some(sc.name.clone());
            entries.push(e);
        }
    }
    Ok(AnimFile {
        header: Header {
            maya_version: scene.version().unwrap_or("2024").to_string(),
            time_unit: Some(units.time.clone()),
            linear_unit: Some(units.linear),
            angular_unit: Some(units.angular),
            ..Header::default()
        },
        entries,
    })
}
