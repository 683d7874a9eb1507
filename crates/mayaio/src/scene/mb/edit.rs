//! The scene's side of a Maya binary layer's mirrored edits: the `.mb` half of
//! [`crate::scene::Scene::delete_node`], `rename_node`, `set_value` and [`crate::scene::Scene::replace_mb_string`],
//! planned with the byte-level functions of [`crate::binary::layer`].

use crate::binary::layer::{plan_delete, plan_rename, plan_replace_string, plan_set, MbLayer};
use crate::error::{Error, Result};
use crate::io::Data;

/// A planned `.mb` delete: the new bytes and the scene nodes the `.ma` half must remove.
pub(crate) struct PlannedDelete {
    bytes: Vec<u8>,
    victims: Vec<crate::scene::NodeId>,
}

impl crate::scene::Scene {
    fn mb_layer(&self) -> Option<&MbLayer> {
        match self.layer() {
            crate::scene::Layer::Binary(m) => Some(m),
            crate::scene::Layer::Ascii(_) => None,
        }
    }

    fn mb_layer_mut(&mut self) -> Option<&mut MbLayer> {
        match self.layer_mut() {
            crate::scene::Layer::Binary(m) => Some(m),
            crate::scene::Layer::Ascii(_) => None,
        }
    }

    /// Runs the `.ma` half of a mirrored edit; on success the `.mb` bytes become `bytes`.
    pub(crate) fn mb_mirrored<T>(
        &mut self,
        bytes: Vec<u8>,
        f: impl FnOnce(&mut Self) -> Result<T>,
    ) -> Result<T> {
        if let Some(m) = self.mb_layer_mut() {
            m.begin_mirror();
        }
        let r = f(self);
        if let Some(m) = self.mb_layer_mut() {
            m.end_mirror(r.is_ok().then_some(bytes));
        }
        r
    }

    /// For a `.mb` scene: the `.mb` half of deleting `id` (the node and its descendants;
    /// instanced descendants, which the `.ma` delete keeps under their other parent, are
    /// refused). None for a `.ma` scene.
    pub(crate) fn mb_plan_delete(&self, id: crate::scene::NodeId) -> Result<Option<PlannedDelete>> {
        let Some(m) = self.mb_layer() else {
            return Ok(None);
        };
        let Some(node) = self.node(id) else {
            return Err(Error::Invalid(format!(
                "there is no node {id} in the scene"
            )));
        };
        let mut victims = vec![id];
        let mut paths = vec![node.path()];
        for d in node.descendants() {
            if self.model.parents(d.id()).len() > 1 {
                return Err(Error::Invalid(format!(
                    "{} has an instanced descendant ({}): deleting it in a .mb is not supported",
                    node.path(),
                    d.path()
                )));
            }
            victims.push(d.id());
            paths.push(d.path());
        }
        let bytes = plan_delete(m.bytes(), &paths)?;
        Ok(Some(PlannedDelete { bytes, victims }))
    }

    /// The `.ma` half of a planned delete, then the check that it removed the same nodes.
    pub(crate) fn mb_delete_mirrored(
        &mut self,
        planned: PlannedDelete,
        f: impl FnOnce(&mut Self) -> Result<crate::scene::EditReport>,
    ) -> Result<crate::scene::EditReport> {
        let victims = planned.victims.clone();
        let r = self.mb_mirrored(planned.bytes, f)?;
        if victims.iter().any(|&v| self.model.live(v)) {
            if let Some(m) = self.mb_layer() {
                m.mark_diverged();
            }
            return Err(Error::Invalid(
                "the delete kept nodes the .mb delete removed: the .mb cannot be written".into(),
            ));
        }
        Ok(r)
    }

    /// For a `.mb` scene: the `.mb` bytes after renaming node `id` to `new`.
    pub(crate) fn mb_plan_rename(
        &self,
        id: crate::scene::NodeId,
        new: &str,
    ) -> Result<Option<Vec<u8>>> {
        let Some(m) = self.mb_layer() else {
            return Ok(None);
        };
        let Some(node) = self.node(id) else {
            return Err(Error::Invalid(format!(
                "there is no node {id} in the scene"
            )));
        };
        let new = new.strip_prefix(':').unwrap_or(new);
        plan_rename(m.bytes(), &node.path(), new).map(Some)
    }

    /// For a `.mb` scene, after the `.ma` half of a value edit on `id`'s `attr`: the same
    /// value in the `.mb` chunk. A `.mb` half that fails leaves the scene's `.mb` behind
    /// (writing it is then refused) and is returned as the error.
    pub(crate) fn mb_after_set(&mut self, id: crate::scene::NodeId, attr: &str) -> Result<()> {
        let Some(m) = self.mb_layer() else {
            return Ok(());
        };
        let planned = (|| {
            let node = self
                .node(id)
                .ok_or_else(|| Error::Invalid(format!("there is no node {id} in the scene")))?;
            let path = node.path();
            let written = node
                .attr(attr)
                .ok_or_else(|| Error::Invalid(format!("{path}.{attr}: no value after the edit")))?
                .decode()?;
            plan_set(m.bytes(), &path, &written).map(|(b, _)| b)
        })();
        match planned {
            Ok(bytes) => {
                if let Some(m) = self.mb_layer_mut() {
                    m.end_mirror(Some(bytes));
                }
                Ok(())
            }
            Err(e) => {
                if let Some(m) = self.mb_layer_mut() {
                    m.end_mirror(None);
                    m.mark_diverged();
                }
                Err(e)
            }
        }
    }

    /// Starts the `.ma` half of a mirrored edit whose `.mb` half is planned after it.
    pub(crate) fn mb_begin(&mut self) {
        if let Some(m) = self.mb_layer_mut() {
            m.begin_mirror();
        }
    }

    /// Called by every edit when done (see [`MbLayer::note_edit`]).
    pub(crate) fn mb_note_edit(&self) {
        if let Some(m) = self.mb_layer() {
            m.note_edit();
        }
    }

    /// Replaces the whole string `from` by `to` in every string value of a `.mb` scene,
    /// byte-exact (paths of textures, caches, references); the scene is read again from
    /// the new bytes. Returns how many chunks changed. For a `.ma` scene: an error (use
    /// the scene's path edits).
    pub fn replace_mb_string(&mut self, from: &str, to: &str) -> Result<usize> {
        let Some(m) = self.mb_layer() else {
            return Err(Error::Invalid(
                "replace_mb_string works on Maya binary scenes".into(),
            ));
        };
        if m.diverged() {
            return Err(Error::Invalid(
                "the scene has edits the .mb does not hold".into(),
            ));
        }
        let (bytes, n) = plan_replace_string(m.bytes(), from, to)?;
        if n == 0 {
            return Ok(0);
        }
        let options = self.options.clone();
        let name = self.layer().name().map(str::to_string);
        let src =
            super::source::source_of(Data::Owned(bytes.clone()), name.as_deref(), &options.read)?;
        let opener = crate::io::Opener::new();
        let path = self.path().map(Into::into);
        let mut fresh = crate::scene::Scene::from_parsed(src, &options, path, Vec::new(), &opener)?;
        if let Some(l) = fresh.mb_layer_mut() {
            l.edited = Some(bytes);
        }
        *self = fresh;
        Ok(n)
    }
}

impl crate::scene::Scene {
    /// Ends a mirrored value edit whose `.ma` half failed (nothing changed).
    pub(crate) fn mb_after_set_failed(&mut self) {
        if let Some(m) = self.mb_layer_mut() {
            m.end_mirror(None);
        }
    }
}
