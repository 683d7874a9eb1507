//! The scene's side of a Maya binary header edit: [`crate::scene::Scene::mb_header_mirrored`] runs a
//! [`HeaderEdit`] as the `.mb` half of the scene's own `.ma`-form edit.

use crate::binary::header_edit::{plan, HeaderEdit};
use crate::error::{Error, Result};

impl crate::scene::Scene {
    /// The `.mb` bytes of a Maya binary scene as its mirrored edits left them; None for a
    /// `.ma` scene.
    pub fn mb_bytes(&self) -> Option<&[u8]> {
        match self.layer() {
            crate::scene::Layer::Binary(m) => Some(m.bytes()),
            crate::scene::Layer::Ascii(_) => None,
        }
    }

    /// Runs the `.ma`-form edit `f` with `e` as its `.mb` half: for a Maya binary scene
    /// the `.mb` bytes are planned first ([`plan`]; a failure there is the error and
    /// nothing changes), then `f` runs and, when it succeeds, the scene's `.mb` bytes
    /// become the planned ones. For a `.ma` scene, `f` alone.
    pub fn mb_header_mirrored<T>(
        &mut self,
        e: &HeaderEdit,
        f: impl FnOnce(&mut Self) -> Result<T>,
    ) -> Result<T> {
        let planned = match self.layer() {
            crate::scene::Layer::Ascii(_) => return f(self),
            crate::scene::Layer::Binary(m) => {
                if m.diverged() {
                    return Err(Error::Invalid(
                        "the scene has edits the .mb does not hold".into(),
                    ));
                }
                plan(m.bytes(), e)?
            }
        };
        self.mb_mirrored(planned, f)
    }
}
