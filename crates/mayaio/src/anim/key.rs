//! One key of an animation curve.

use super::types::TangentType;

/// A tangent vector: `x` in the curve's input units (seconds for time input), `y` in its
/// internal output units (cm, radians, seconds or plain numbers).
///
/// As in Maya and AnimX, the vector is three times the Bezier handle offset: the handles
/// of the span from key `i` to key `i + 1` sit at `key_i + out_tangent_i / 3` and
/// `key_{i+1} - in_tangent_{i+1} / 3`. In-tangents point forward in time, like
/// out-tangents. On non-weighted curves only the direction matters.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Tangent {
    pub x: f64,
    pub y: f64,
}

impl Tangent {
    pub const fn new(x: f64, y: f64) -> Self {
        Tangent { x, y }
    }

    /// The flat tangent of unit length.
    pub const FLAT: Tangent = Tangent { x: 1.0, y: 0.0 };

    /// The slope `y / x` (0 for a vertical or zero vector, as the evaluator treats it).
    pub fn slope(self) -> f64 {
        if self.x != 0.0 {
            self.y / self.x
        } else {
            0.0
        }
    }

    pub fn length(self) -> f64 {
        self.x.hypot(self.y)
    }

    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

/// A key: a time and a value, the type of each tangent, and the tangent vectors.
///
/// The vectors of [`TangentType::Fixed`] tangents are authored; for every other type the
/// curve computes them from the neighbouring keys whenever its keys change, so what a
/// caller puts there is ignored — except the *length* of the in-/out-weight on weighted
/// curves, which [`Key::in_weight`] / [`Key::out_weight`] can pin.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Key {
    /// Seconds for time-input curves, the input value for unitless-input curves.
    pub time: f64,
    /// In internal units (cm, radians, seconds, or unitless).
    pub value: f64,
    pub in_type: TangentType,
    pub out_type: TangentType,
    pub in_tangent: Tangent,
    pub out_tangent: Tangent,
    /// The in- and out-tangents move together when edited in Maya.
    #[serde(default)]
    pub tangents_locked: bool,
    /// The tangent weights move together when edited in Maya.
    #[serde(default)]
    pub weights_locked: bool,
    /// A breakdown key (keeps its relative timing when neighbours move).
    #[serde(default)]
    pub breakdown: bool,
    /// Weighted curves only: the length of the in-tangent vector to keep when a computed
    /// (non-fixed, non-auto) tangent is re-aimed. `None` uses the default length, the time
    /// to the neighbouring key. Ignored for fixed tangents, whose vector is authoritative.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub in_weight: Option<f64>,
    /// Like [`Key::in_weight`], for the out-tangent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub out_weight: Option<f64>,
}

impl Key {
    /// A key with the same computed tangent type on both sides, tangents locked like
    /// Maya's new keys.
    pub fn new(time: f64, value: f64, tangent_type: TangentType) -> Self {
        Key {
            time,
            value,
            in_type: tangent_type,
            out_type: tangent_type,
            in_tangent: Tangent::FLAT,
            out_tangent: Tangent::FLAT,
            tangents_locked: true,
            weights_locked: true,
            breakdown: false,
            in_weight: None,
            out_weight: None,
        }
    }

    /// A key with fixed (authored) tangents on both sides.
    pub fn fixed(time: f64, value: f64, in_tangent: Tangent, out_tangent: Tangent) -> Self {
        Key {
            in_tangent,
            out_tangent,
            tangents_locked: false,
            ..Key::new(time, value, TangentType::Fixed)
        }
    }

    /// Sets the two tangent types.
    pub fn with_types(mut self, in_type: TangentType, out_type: TangentType) -> Self {
        self.in_type = in_type;
        self.out_type = out_type;
        self
    }

    /// Sets the in-tangent vector (authoritative when the in type is fixed).
    pub fn with_in_tangent(mut self, tangent: Tangent) -> Self {
        self.in_tangent = tangent;
        self
    }

    /// Sets the out-tangent vector (authoritative when the out type is fixed).
    pub fn with_out_tangent(mut self, tangent: Tangent) -> Self {
        self.out_tangent = tangent;
        self
    }
}
