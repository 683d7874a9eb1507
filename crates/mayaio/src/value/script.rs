//! What a script node's `scriptType` (`.st`) means: when Maya runs its code.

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
