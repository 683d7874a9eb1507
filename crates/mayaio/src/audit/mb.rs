//! The `.mb` surface scan: the scene layer reads the binary scene into its statement form
//! (the same grammar as a `.ma`), which the `.ma` scan reads; every surface is then located
//! in the binary file by its node group and attribute chunk offsets.

use super::rules::RulePack;
use super::surfaces::Collected;
use crate::binary::file::MbFile;

/// Scans `.mb` bytes.
pub fn scan(data: &[u8], pack: &RulePack) -> crate::Result<Collected> {
    scan_scene(data, &crate::scene::Scene::parse(data.to_vec())?, pack)
}

/// [`scan`] of `.mb` bytes already read into `scene` (a clean's re-audit of the scene it
/// re-parsed).
pub fn scan_scene(
    data: &[u8],
    scene: &crate::scene::Scene,
    pack: &RulePack,
) -> crate::Result<Collected> {
    // The statement form (a binary scene writes its .mb bytes; the scan reads its .ma form).
    let text = scene.document().to_bytes();
    let mut c = super::ma::scan_slice(&text, pack)?;
    let file = MbFile::parse(data)?;
    let locate = |node: &str, attr: Option<&str>| -> Option<u64> {
        let n = file.node(node)?;
        if let Some(a) = attr {
            if let Some(ch) = file.chunks(n).find(|ch| ch.plug_text() == a) {
                return Some(ch.offset);
            }
        }
        Some(n.offset)
    };
    for s in &mut c.surfaces {
        s.line = None;
        s.column = None;
        s.offset = match &s.node {
            Some(n) => locate(n, s.attribute.as_deref()).unwrap_or(0),
            None => 0,
        };
    }
    for n in &mut c.nodes {
        n.line = None;
        n.column = None;
        n.offset = locate(&n.name, None).unwrap_or(0);
    }
    Ok(c)
}
