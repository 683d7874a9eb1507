//! What an edit did to the layer: the records it changed, inserted and deleted.

use std::collections::HashSet;

use crate::scene::layer::RecordId;

/// What an edit did to the document.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct EditReport {
    /// Statements whose text changed (ids kept).
    pub changed: Vec<RecordId>,
    pub inserted: Vec<RecordId>,
    pub deleted: Vec<RecordId>,
}

impl EditReport {
    /// The report of this edit followed by `later` (on the same scene): a statement
    /// inserted and later deleted is not mentioned, one inserted and later changed is
    /// inserted, one changed and later deleted is deleted.
    pub fn merge(mut self, later: EditReport) -> EditReport {
        self.changed.extend(later.changed);
        self.inserted.extend(later.inserted);
        self.deleted.extend(later.deleted);
        self.finish()
    }

    /// Sorted, without duplicates, each record in one list only.
    pub(crate) fn finish(mut self) -> Self {
        for v in [&mut self.changed, &mut self.inserted, &mut self.deleted] {
            v.sort_unstable();
            v.dedup();
        }
        let deleted: HashSet<_> = self.deleted.iter().copied().collect();
        let inserted: HashSet<_> = self.inserted.iter().copied().collect();
        // Inserted then deleted: as if never there; inserted then changed: inserted.
        self.changed
            .retain(|c| !deleted.contains(c) && !inserted.contains(c));
        self.inserted.retain(|c| !deleted.contains(c));
        self.deleted.retain(|c| !inserted.contains(c));
        self
    }
}
