//! Script nodes: their code and when Maya would run it, listed and never executed.

use super::node::Node;
use super::Scene;

pub use crate::value::script::ScriptTiming;

/// A script node's contents.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ScriptNode {
    pub name: String,
    /// `.b`: code Maya runs when the file opens (per `timing`).
    pub before: Option<String>,
    /// `.a`: code Maya runs when the file closes or the node is deleted.
    pub after: Option<String>,
    /// `.st`; Maya's default is 0 (demand).
    pub timing: ScriptTiming,
    /// `.stp`: `mel` (0) or `python` (1).
    pub language: &'static str,
    /// True when opening the file in Maya would run `before`.
    pub runs_on_open: bool,
}

impl Scene {
    /// Every script node (type `script`), decoded; none of it is ever run.
    pub fn script_nodes(&self) -> Vec<ScriptNode> {
        self.nodes()
            .filter(|n| n.type_name() == Some("script"))
            .map(|n| script_of(&n))
            .collect()
    }
}

fn script_of(n: &Node<'_>) -> ScriptNode {
    let string = |a: &str| n.attr(a).and_then(|a| a.string());
    let number = |a: &str| {
        n.attr(a)
            .and_then(|a| a.numbers())
            .and_then(|v| v.first().copied())
    };
    let timing = ScriptTiming::from_code(number("st").map_or(0, |v| v as i64));
    let language = match number("stp").map_or(0, |v| v as i64) {
        1 => "python",
        _ => "mel",
    };
    let before = string("b");
    ScriptNode {
        name: n.name(),
        runs_on_open: timing.runs_on_open()
            && before.as_deref().is_some_and(|b| !b.trim().is_empty()),
        before,
        after: string("a"),
        timing,
        language,
    }
}
