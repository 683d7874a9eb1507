//! LIST / PROP inheritance: the chunk a FORM effectively has, counting the properties its
//! enclosing LISTs share with it.
//!
//! A PROP of type T at the start of a LIST supplies default chunks to every FORM of type T
//! in that LIST (and in LISTs nested inside it); a FORM's own chunk of the same tag wins,
//! and an inner LIST's PROP wins over an outer one.

use super::document::NodeRef;
use super::tag::{GroupKind, Tag};

/// Where an effective chunk came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The FORM's own chunk.
    Local,
    /// A PROP of an enclosing LIST; `levels` counts LISTs up from the FORM (1 = parent).
    Inherited { levels: u32 },
}

impl<'d, 'a> NodeRef<'d, 'a> {
    /// The chunk `tag` as this FORM sees it: its own, else the nearest enclosing LIST's
    /// PROP of the FORM's type that defines it.
    pub fn effective_chunk(&self, tag: Tag) -> Option<(NodeRef<'d, 'a>, Source)> {
        if let Some(own) = self.children().find(|c| !c.is_group() && c.tag() == tag) {
            return Some((own, Source::Local));
        }
        let form_type = self.type_tag()?;
        let mut levels = 0;
        let mut cur = self.parent();
        while let Some(group) = cur {
            if group.group_kind() == Some(GroupKind::List) {
                levels += 1;
                let found = group
                    .children()
                    .filter(|p| {
                        p.group_kind() == Some(GroupKind::Prop) && p.type_tag() == Some(form_type)
                    })
                    .find_map(|p| p.children().find(|c| !c.is_group() && c.tag() == tag));
                if let Some(chunk) = found {
                    return Some((chunk, Source::Inherited { levels }));
                }
            }
            cur = group.parent();
        }
        None
    }

    /// Every chunk tag this FORM effectively has, each with its effective chunk, in order
    /// of first appearance (inherited first, then local).
    pub fn effective_chunks(&self) -> Vec<(Tag, NodeRef<'d, 'a>, Source)> {
        let mut tags: Vec<Tag> = Vec::new();
        let mut lists = Vec::new();
        let mut cur = self.parent();
        while let Some(g) = cur {
            if g.group_kind() == Some(GroupKind::List) {
                lists.push(g);
            }
            cur = g.parent();
        }
        for list in lists.iter().rev() {
            for prop in list.children().filter(|p| {
                p.group_kind() == Some(GroupKind::Prop) && p.type_tag() == self.type_tag()
            }) {
                for c in prop.children().filter(|c| !c.is_group()) {
                    if !tags.contains(&c.tag()) {
                        tags.push(c.tag());
                    }
                }
            }
        }
        for c in self.children().filter(|c| !c.is_group()) {
            if !tags.contains(&c.tag()) {
                tags.push(c.tag());
            }
        }
        tags.into_iter()
            .filter_map(|t| self.effective_chunk(t).map(|(n, s)| (t, n, s)))
            .collect()
    }
}
