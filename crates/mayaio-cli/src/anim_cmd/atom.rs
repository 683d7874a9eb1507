//! ATOM files in `mayaio anim`: telling them apart, reading them with the command's
//! strictness, and saying what a conversion could not carry over.

use mayaio::anim::atom::{self, AtomFile, Conversion, NodeKind};
use mayaio::scene::Scene;

use super::{report, ReadOpts};
use crate::common::Failure;

/// Reads an ATOM file; its warnings go to stderr.
pub(crate) fn read(name: &str, data: &[u8], read: ReadOpts) -> Result<AtomFile, Failure> {
    let (file, diags) = atom::read_bytes(data, &read.options()).map_err(|e| e.with_source(name))?;
    report(name, &diags);
    Ok(file)
}

/// One stderr line per reason a conversion left something out (with the count and the
/// first few names), so that nothing is dropped silently.
pub(crate) fn report_conversion(name: &str, conv: &Conversion) {
    for (why, count) in conv.summary() {
        let names: Vec<&str> = conv
            .skipped
            .iter()
            .filter(|(_, w)| *w == why)
            .map(|(what, _)| what.as_str())
            .take(3)
            .collect();
        let more = if count > names.len() { ", ..." } else { "" };
        eprintln!(
            "mayaio: {name}: {count} not converted: {why} ({}{more})",
            names.join(", ")
        );
    }
}

/// The ATOM block a scene's node gets: `dagNode` for transforms and joints, `shape` for
/// shapes, `node` for everything else (and for names the scene does not have).
pub(crate) fn node_kind(scene: &Scene, name: &str) -> NodeKind {
    const SHAPES: [&str; 12] = [
        "mesh",
        "nurbsCurve",
        "nurbsSurface",
        "camera",
        "locator",
        "pointLight",
        "spotLight",
        "directionalLight",
        "ambientLight",
        "areaLight",
        "volumeLight",
        "subdiv",
    ];
    match scene.find(name) {
        Some(n) if n.is_dag() && n.type_name().is_some_and(|t| SHAPES.contains(&t)) => {
            NodeKind::Shape
        }
        Some(n) if n.is_dag() => NodeKind::Dag,
        _ => NodeKind::Depend,
    }
}
