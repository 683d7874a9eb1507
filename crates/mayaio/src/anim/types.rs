//! The small vocabularies of animation curves: tangent types, infinity modes, and what a
//! curve's input and output measure. Each knows its `.anim` word and its `.ma` integer code.

use std::fmt;

/// How a key's in- or out-tangent is determined.
///
/// Only [`TangentType::Fixed`] tangents are authored vectors; every other type is
/// computed from the neighbouring keys (see [`crate::anim::tangents`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TangentType {
    Fixed,
    Linear,
    Flat,
    Step,
    StepNext,
    Slow,
    Fast,
    /// Maya's "spline" (the API's `kTangentSmooth`).
    Spline,
    Clamped,
    Plateau,
    Auto,
    AutoMix,
    AutoEase,
    AutoCustom,
}

impl TangentType {
    /// Every type, in `.ma` code order.
    pub const ALL: [TangentType; 14] = [
        TangentType::Fixed,
        TangentType::Linear,
        TangentType::Flat,
        TangentType::Step,
        TangentType::Slow,
        TangentType::Fast,
        TangentType::Spline,
        TangentType::Clamped,
        TangentType::Plateau,
        TangentType::StepNext,
        TangentType::Auto,
        TangentType::AutoMix,
        TangentType::AutoEase,
        TangentType::AutoCustom,
    ];

    /// The word the `.anim` format (and MEL's `keyTangent`) uses.
    pub fn name(self) -> &'static str {
        match self {
            TangentType::Fixed => "fixed",
            TangentType::Linear => "linear",
            TangentType::Flat => "flat",
            TangentType::Step => "step",
            TangentType::StepNext => "stepnext",
            TangentType::Slow => "slow",
            TangentType::Fast => "fast",
            TangentType::Spline => "spline",
            TangentType::Clamped => "clamped",
            TangentType::Plateau => "plateau",
            TangentType::Auto => "auto",
            TangentType::AutoMix => "automix",
            TangentType::AutoEase => "autoease",
            TangentType::AutoCustom => "autocustom",
        }
    }

    /// Parses a `.anim` word. Maya's own words match exactly; the three newer auto
    /// types are also accepted in camel case (`autoMix`), as Maya's UI spells them.
    pub fn parse(word: &str) -> Option<Self> {
        let exact = TangentType::ALL.iter().copied().find(|t| t.name() == word);
        exact.or_else(|| match word.to_ascii_lowercase().as_str() {
            "automix" => Some(TangentType::AutoMix),
            "autoease" => Some(TangentType::AutoEase),
            "autocustom" => Some(TangentType::AutoCustom),
            _ => None,
        })
    }

    /// The integer an animCurve node stores in `.kit`, `.kot` and `.tan`.
    pub fn code(self) -> i32 {
        match self {
            TangentType::Fixed => 1,
            TangentType::Linear => 2,
            TangentType::Flat => 3,
            TangentType::Step => 5,
            TangentType::Slow => 6,
            TangentType::Fast => 7,
            TangentType::Spline => 9,
            TangentType::Clamped => 10,
            TangentType::Plateau => 16,
            TangentType::StepNext => 17,
            TangentType::Auto => 18,
            TangentType::AutoMix => 27,
            TangentType::AutoEase => 28,
            TangentType::AutoCustom => 29,
        }
    }

    /// The type for a `.ma` integer code, if it is one of Maya's.
    pub fn from_code(code: i32) -> Option<Self> {
        TangentType::ALL.iter().copied().find(|t| t.code() == code)
    }

    /// True for the step family, which holds a value instead of interpolating.
    pub fn is_step(self) -> bool {
        matches!(self, TangentType::Step | TangentType::StepNext)
    }

    /// True when this implementation's tangents for the type are a documented
    /// approximation rather than a reproduction of Maya (see [`crate::anim::tangents`]).
    pub fn is_approximate(self) -> bool {
        matches!(
            self,
            TangentType::Slow
                | TangentType::Fast
                | TangentType::Clamped
                | TangentType::Plateau
                | TangentType::AutoCustom
        )
    }
}

/// Serialised as the `.anim` word.
impl serde::Serialize for TangentType {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

impl<'de> serde::Deserialize<'de> for TangentType {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let word = String::deserialize(d)?;
        TangentType::parse(&word)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown tangent type {word:?}")))
    }
}

impl fmt::Display for TangentType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a curve does before its first key (pre-infinity) or after its last (post).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "camelCase")]
pub enum Infinity {
    /// Holds the end key's value.
    #[default]
    Constant,
    /// Continues along the end key's tangent.
    Linear,
    /// Repeats the curve.
    Cycle,
    /// Repeats the curve, offset by the value change of one cycle each time.
    CycleRelative,
    /// Repeats the curve, mirrored in time every other cycle.
    Oscillate,
}

impl Infinity {
    pub const ALL: [Infinity; 5] = [
        Infinity::Constant,
        Infinity::Linear,
        Infinity::Cycle,
        Infinity::CycleRelative,
        Infinity::Oscillate,
    ];

    /// The `.anim` word.
    pub fn name(self) -> &'static str {
        match self {
            Infinity::Constant => "constant",
            Infinity::Linear => "linear",
            Infinity::Cycle => "cycle",
            Infinity::CycleRelative => "cycleRelative",
            Infinity::Oscillate => "oscillate",
        }
    }

    pub fn parse(word: &str) -> Option<Self> {
        Infinity::ALL.iter().copied().find(|i| i.name() == word)
    }

    /// The `.pre` / `.pst` integer of an animCurve node.
    pub fn code(self) -> i32 {
        match self {
            Infinity::Constant => 0,
            Infinity::Linear => 1,
            Infinity::Cycle => 3,
            Infinity::CycleRelative => 4,
            Infinity::Oscillate => 5,
        }
    }

    pub fn from_code(code: i32) -> Option<Self> {
        Infinity::ALL.iter().copied().find(|i| i.code() == code)
    }

    /// True for the three modes that repeat the curve.
    pub fn is_cyclic(self) -> bool {
        matches!(
            self,
            Infinity::Cycle | Infinity::CycleRelative | Infinity::Oscillate
        )
    }
}

impl fmt::Display for Infinity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// What a curve's input (its x axis) is.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "camelCase")]
pub enum InputKind {
    /// Time, stored in seconds (animCurveT*).
    #[default]
    Time,
    /// A plain number, such as a driver attribute of a set-driven key (animCurveU*).
    Unitless,
}

impl InputKind {
    pub fn name(self) -> &'static str {
        match self {
            InputKind::Time => "time",
            InputKind::Unitless => "unitless",
        }
    }

    pub fn parse(word: &str) -> Option<Self> {
        match word {
            "time" => Some(InputKind::Time),
            "unitless" => Some(InputKind::Unitless),
            _ => None,
        }
    }
}

/// What a curve's output (its values) measures; values are stored in internal units.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "camelCase")]
pub enum OutputKind {
    /// A distance, in centimetres.
    #[default]
    Linear,
    /// An angle, in radians.
    Angular,
    /// A time, in seconds.
    Time,
    /// A plain number.
    Unitless,
}

impl OutputKind {
    pub fn name(self) -> &'static str {
        match self {
            OutputKind::Linear => "linear",
            OutputKind::Angular => "angular",
            OutputKind::Time => "time",
            OutputKind::Unitless => "unitless",
        }
    }

    pub fn parse(word: &str) -> Option<Self> {
        match word {
            "linear" => Some(OutputKind::Linear),
            "angular" => Some(OutputKind::Angular),
            "time" => Some(OutputKind::Time),
            "unitless" => Some(OutputKind::Unitless),
            _ => None,
        }
    }

    /// The letter animCurve node types use: `animCurveT` + `L`, `A`, `T` or `U`.
    pub fn letter(self) -> char {
        match self {
            OutputKind::Linear => 'L',
            OutputKind::Angular => 'A',
            OutputKind::Time => 'T',
            OutputKind::Unitless => 'U',
        }
    }
}

/// The animCurve node type for an input and output kind (`animCurveTA` ...).
pub fn node_type(input: InputKind, output: OutputKind) -> String {
    let first = match input {
        InputKind::Time => 'T',
        InputKind::Unitless => 'U',
    };
    format!("animCurve{first}{}", output.letter())
}

/// The input and output kinds of an animCurve node type (`animCurveUL` ...).
pub fn kinds_of_node_type(node_type: &str) -> Option<(InputKind, OutputKind)> {
    let rest = node_type.strip_prefix("animCurve")?;
    let mut chars = rest.chars();
    let input = match chars.next()? {
        'T' => InputKind::Time,
        'U' => InputKind::Unitless,
        _ => return None,
    };
    let output = match chars.next()? {
        'L' => OutputKind::Linear,
        'A' => OutputKind::Angular,
        'T' => OutputKind::Time,
        'U' => OutputKind::Unitless,
        _ => return None,
    };
    chars.next().is_none().then_some((input, output))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_and_names_round_trip() {
        for t in TangentType::ALL {
            assert_eq!(TangentType::from_code(t.code()), Some(t));
            assert_eq!(TangentType::parse(t.name()), Some(t));
        }
        assert_eq!(TangentType::parse("autoEase"), Some(TangentType::AutoEase));
        assert_eq!(TangentType::parse("smooth"), None);
        assert_eq!(TangentType::from_code(4), None);
        for i in Infinity::ALL {
            assert_eq!(Infinity::from_code(i.code()), Some(i));
            assert_eq!(Infinity::parse(i.name()), Some(i));
        }
        assert_eq!(Infinity::from_code(2), None);
    }

    #[test]
    fn node_types() {
        assert_eq!(
            node_type(InputKind::Time, OutputKind::Angular),
            "animCurveTA"
        );
        assert_eq!(
            kinds_of_node_type("animCurveUL"),
            Some((InputKind::Unitless, OutputKind::Linear))
        );
        assert_eq!(kinds_of_node_type("animCurveTLX"), None);
        assert_eq!(kinds_of_node_type("animCurve"), None);
    }
}
