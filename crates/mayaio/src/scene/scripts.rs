//! Script nodes: their code and when Maya would run it, listed and never executed.

use super::node::Node;
use super::Scene;

/// When a script node's code runs in Maya (`.st`, scriptType).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScriptTiming {
    /// 0: only when asked (demand).
    Demand,
    /// 1: on open/close, batch mode included.
    OpenClose,
    /// 2: on open/close in the GUI only.
    GuiOpenClose,
    /// 3: UI configuration (internal).
    UiConfiguration,
    /// 4: ELF UI configuration (internal).
    ElfUiConfiguration,
    /// 5: on open/close, software render.
    SoftwareRender,
    /// 6: scene configuration (internal).
    SceneConfiguration,
    /// 7: time changed.
    TimeChanged,
    /// Any other number.
    Other(i64),
}

impl ScriptTiming {
    pub fn from_code(code: i64) -> ScriptTiming {
        match code {
            0 => ScriptTiming::Demand,
            1 => ScriptTiming::OpenClose,
            2 => ScriptTiming::GuiOpenClose,
            3 => ScriptTiming::UiConfiguration,
            4 => ScriptTiming::ElfUiConfiguration,
            5 => ScriptTiming::SoftwareRender,
            6 => ScriptTiming::SceneConfiguration,
            7 => ScriptTiming::TimeChanged,
            n => ScriptTiming::Other(n),
        }
    }

    /// True when Maya runs the "before" code just by opening the file.
    pub fn runs_on_open(self) -> bool {
        matches!(
            self,
            ScriptTiming::OpenClose
                | ScriptTiming::GuiOpenClose
                | ScriptTiming::UiConfiguration
                | ScriptTiming::ElfUiConfiguration
                | ScriptTiming::SoftwareRender
                | ScriptTiming::SceneConfiguration
        )
    }
}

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
