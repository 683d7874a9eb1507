//! Building a [`Curve`] from the attributes of an animCurve node, as a Maya ASCII scene
//! stores them — the thin layer the scene bridge calls.
//!
//! | attribute | meaning | here |
//! |---|---|---|
//! | `.ktv` | key (input, value) pairs: input in the scene's time unit (frames) or unitless, value in the scene's UI unit for the output kind | [`NodeArrays::ktv`] |
//! | `.kit` / `.kot` | in/out tangent type codes per key (sparse; missing keys use `.tan`) | [`NodeArrays::kit`], [`NodeArrays::kot`], [`NodeArrays::tan`] |
//! | `.kix .kiy .kox .koy` | stored tangent vectors: x in seconds (input units for unitless input), y in internal output units per x | the four vectors |
//! | `.wgt` | weighted | [`NodeArrays::weighted`] |
//! | `.pre` / `.pst` | infinity codes (0 constant, 1 linear, 3 cycle, 4 cycleRelative, 5 oscillate) | [`NodeArrays::pre`], [`NodeArrays::pst`] |
//! | `.ktl` / `.kwl` / `.kbd` | tangent locks, weight locks, breakdowns | the three flag vectors |
//!
//! Which tangent vectors are used:
//!
//! - **Fixed** tangents: the stored vector, always (it is the authored tangent).
//! - **Computed types** (auto, spline, clamped ...) with a stored vector: the stored vector,
//!   as long as the curve is not edited ([`Curve::with_stored_tangents`]). Maya writes these
//!   vectors from its own computation (unit length on non-weighted curves, where only the
//!   direction matters; on weighted curves the length is the weight and is also kept as the
//!   key's in/out weight). Using them reproduces what Maya shows even where the rule here
//!   is an approximation (clamped, plateau, slow, fast, autoCustom). On every corpus scene
//!   the recomputed vectors agree with the stored ones (see `tests/anim_tangents.rs`).
//! - **Computed types without a stored vector**: computed from the neighbouring keys
//!   ([`super::tangents`]), as Maya does when it loads such a key.
//! - **Codes no Maya version documents** (see [`describe_code`]): the stored vector is
//!   used as a fixed tangent, or a flat one when none is stored, with a warning
//!   ([`NodeArrays::warnings`]); never a silent substitute.
//! - After an edit of the keys every computed tangent is recomputed.
//!
//! The y of stored vectors is taken in internal units (cm, radians) because
//! `.kiy`/`.koy` are plain float attributes that Maya writes without unit conversion —
//! confirmed for linear curves in centimetres (where the two coincide) and by Maya 2023
//! files with angular curves in degrees (see [`super::scene`]).

use super::curve::{Curve, CurveSettings, StoredTangents};
use super::key::{Key, Tangent};
use super::tangents::TangentOptions;
use super::types::{Infinity, InputKind, OutputKind, TangentType};
use crate::units::Units;
use crate::{Error, Result};

/// The raw arrays of one animCurve node (dense per key; `None` where the file set
/// nothing). Shorter vectors count as all-`None` past their end.
#[derive(Debug, Clone, Default)]
pub struct NodeArrays {
    /// From the node type (`animCurveTA`: time input, angular output); see
    /// [`super::types::kinds_of_node_type`].
    pub input: InputKind,
    pub output: OutputKind,
    /// `.ktv`, in file units.
    pub ktv: Vec<(f64, f64)>,
    /// `.kit` / `.kot` codes.
    pub kit: Vec<Option<i32>>,
    pub kot: Vec<Option<i32>>,
    /// `.tan`, the default code for keys without `.kit`/`.kot` (Maya writes it; when
    /// absent, auto).
    pub tan: Option<i32>,
    pub kix: Vec<Option<f64>>,
    pub kiy: Vec<Option<f64>>,
    pub kox: Vec<Option<f64>>,
    pub koy: Vec<Option<f64>>,
    /// `.wgt`.
    pub weighted: bool,
    /// `.pre` / `.pst` codes (`None`: constant).
    pub pre: Option<i32>,
    pub pst: Option<i32>,
    /// `.ktl` (default locked), `.kwl` (default locked), `.kbd` (default no).
    pub ktl: Vec<Option<bool>>,
    pub kwl: Vec<Option<bool>>,
    pub kbd: Vec<Option<bool>>,
    /// The scene's `currentUnit` (what `.ktv` is written in).
    pub units: Units,
}

fn at<T: Copy>(v: &[Option<T>], i: usize) -> Option<T> {
    v.get(i).copied().flatten()
}

/// Internal units per file unit of a curve's output.
pub fn output_factor(output: OutputKind, units: &Units) -> f64 {
    match output {
        OutputKind::Linear => units.linear.to_cm(),
        OutputKind::Angular => units.angular.to_rad(),
        OutputKind::Time => units.time.seconds(),
        OutputKind::Unitless => 1.0,
    }
}

/// Seconds per file unit of a curve's input (1 for unitless input).
pub fn input_factor(input: InputKind, units: &Units) -> f64 {
    match input {
        InputKind::Time => units.time.seconds(),
        InputKind::Unitless => 1.0,
    }
}

/// What a `.kit`/`.kot`/`.tan` code means, for messages: the type's name for Maya's codes;
/// for the others, the range of Maya's API enumeration it falls in.
pub fn describe_code(code: i32) -> String {
    if let Some(t) = TangentType::from_code(code) {
        return format!("{code} ({t})");
    }
    let what = match code {
        // MFnAnimCurve::kTangentShared1..8: slots plug-ins register tangent types in.
        19..=26 => "a plug-in's shared tangent type (kTangentShared)",
        // MFnAnimCurve::kTangentCustomStart..End.
        64..=32767 => "a plug-in's custom tangent type",
        _ => "not a tangent type code Maya documents",
    };
    format!("tangent type code {code} ({what})")
}

/// Reorders per-key entries given in file order into the curve's (stable) time order.
fn sort_like_curve<T>(ktv: &[(f64, f64)], tx: f64, items: Vec<T>) -> Vec<T> {
    let mut order: Vec<usize> = (0..ktv.len()).collect();
    order.sort_by(|&a, &b| (ktv[a].0 * tx).total_cmp(&(ktv[b].0 * tx)));
    let mut slots: Vec<Option<T>> = items.into_iter().map(Some).collect();
    order
        .into_iter()
        .filter_map(|i| slots.get_mut(i).and_then(Option::take))
        .collect()
}

impl NodeArrays {
    /// The curve these arrays describe (internal units), with default tangent options.
    pub fn to_curve(&self) -> Result<Curve> {
        self.to_curve_with(TangentOptions::default())
    }

    /// Like [`NodeArrays::to_curve`], with explicit options for the computed tangent
    /// types Maya parameterises by preference.
    pub fn to_curve_with(&self, tangents: TangentOptions) -> Result<Curve> {
        let infinity = |c: Option<i32>, which: &str| match c {
            None => Ok(Infinity::Constant),
            Some(c) => Infinity::from_code(c)
                .ok_or_else(|| Error::Invalid(format!(".{which}: {c} is not an infinity code"))),
        };
        // A code that names no tangent type Maya documents becomes a fixed tangent (its
        // stored vector, or flat); `warnings()` says so.
        let kind = |c: i32| TangentType::from_code(c).unwrap_or(TangentType::Fixed);
        let default_code = self.tan.unwrap_or(TangentType::Auto.code());
        let tx = input_factor(self.input, &self.units);
        let vy = output_factor(self.output, &self.units);
        let mut keys = Vec::with_capacity(self.ktv.len());
        let mut stored_computed: Vec<StoredTangents> = Vec::with_capacity(self.ktv.len());
        for (i, &(t, v)) in self.ktv.iter().enumerate() {
            let in_type = kind(at(&self.kit, i).unwrap_or(default_code));
            let out_type = kind(at(&self.kot, i).unwrap_or(default_code));
            let stored = |x: &[Option<f64>], y: &[Option<f64>]| match (at(x, i), at(y, i)) {
                (None, None) => None,
                (x, y) => Some(Tangent::new(x.unwrap_or(1.0), y.unwrap_or(0.0))),
            };
            let in_stored = stored(&self.kix, &self.kiy);
            let out_stored = stored(&self.kox, &self.koy);
            let weight = |kind: TangentType, s: Option<Tangent>| {
                s.filter(|_| self.weighted && kind != TangentType::Fixed)
                    .map(Tangent::length)
            };
            let computed = |kind: TangentType, s: Option<Tangent>| {
                s.filter(|t| kind != TangentType::Fixed && t.is_finite())
            };
            stored_computed.push((computed(in_type, in_stored), computed(out_type, out_stored)));
            keys.push(Key {
                time: t * tx,
                value: v * vy,
                in_type,
                out_type,
                in_tangent: in_stored.unwrap_or(Tangent::FLAT),
                out_tangent: out_stored.unwrap_or(Tangent::FLAT),
                tangents_locked: at(&self.ktl, i).unwrap_or(true),
                weights_locked: at(&self.kwl, i).unwrap_or(true),
                breakdown: at(&self.kbd, i).unwrap_or(false),
                in_weight: weight(in_type, in_stored),
                out_weight: weight(out_type, out_stored),
            });
        }
        let any_stored = stored_computed
            .iter()
            .any(|(a, b)| a.is_some() || b.is_some());
        let curve = Curve::new(
            keys,
            CurveSettings {
                weighted: self.weighted,
                pre_infinity: infinity(self.pre, "pre")?,
                post_infinity: infinity(self.pst, "pst")?,
                input: self.input,
                output: self.output,
                tangents,
            },
        )?;
        // Curve::new sorts by time; keep the stored vectors with their keys.
        if !any_stored {
            return Ok(curve);
        }
        let sorted = sort_like_curve(&self.ktv, tx, stored_computed);
        curve.with_stored_tangents(sorted)
    }

    /// What a reader should be told about these arrays: tangent type codes that name no
    /// type Maya documents (each key and side), and what was used for them. Only the
    /// tangent codes: `anim::scene::tangent_warnings` skips a curve whose codes are all
    /// documented without decoding its arrays, so a warning of another kind added here
    /// must widen that test too.
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        let default_code = self.tan.unwrap_or(TangentType::Auto.code());
        if TangentType::from_code(default_code).is_none() {
            out.push(format!(
                ".tan: {}; keys without their own type use the stored tangent (flat when none)",
                describe_code(default_code)
            ));
        }
        for i in 0..self.ktv.len() {
            for (side, codes, x) in [("in", &self.kit, &self.kix), ("out", &self.kot, &self.kox)] {
                let Some(c) = at(codes, i) else { continue };
                if TangentType::from_code(c).is_some() {
                    continue;
                }
                let used = if at(x, i).is_some() {
                    "its stored vector is used as a fixed tangent"
                } else {
                    "no vector is stored: a flat tangent is used"
                };
                out.push(format!(
                    "key {i} {side}-tangent: {}; {used}",
                    describe_code(c)
                ));
            }
        }
        out
    }
    /// The arrays of a curve, as a writer of animCurve nodes needs them (in `units`):
    /// every key's types, and stored vectors for every key (Maya writes them for fixed
    /// tangents and caches them for the rest).
    pub fn from_curve(curve: &Curve, units: &Units) -> NodeArrays {
        let tx = input_factor(curve.input(), units);
        let vy = output_factor(curve.output(), units);
        let keys = curve.keys();
        let all = |f: &dyn Fn(&Key) -> f64| keys.iter().map(|k| Some(f(k))).collect::<Vec<_>>();
        NodeArrays {
            input: curve.input(),
            output: curve.output(),
            ktv: keys.iter().map(|k| (k.time / tx, k.value / vy)).collect(),
            kit: keys.iter().map(|k| Some(k.in_type.code())).collect(),
            kot: keys.iter().map(|k| Some(k.out_type.code())).collect(),
            tan: None,
            kix: all(&|k| k.in_tangent.x),
            kiy: all(&|k| k.in_tangent.y),
            kox: all(&|k| k.out_tangent.x),
            koy: all(&|k| k.out_tangent.y),
            weighted: curve.is_weighted(),
            pre: Some(curve.pre_infinity().code()),
            pst: Some(curve.post_infinity().code()),
            ktl: keys.iter().map(|k| Some(k.tangents_locked)).collect(),
            kwl: keys.iter().map(|k| Some(k.weights_locked)).collect(),
            kbd: keys.iter().map(|k| Some(k.breakdown)).collect(),
            units: units.clone(),
        }
    }
}

#[cfg(test)]
#[allow(clippy::excessive_precision)] // the digits Maya wrote
mod tests {
    use super::*;

    /// `rt_ft_scapular_002_cnt_translateY` of the corpus's rhino_rig/anim_001.ma (film).
    fn rhino() -> NodeArrays {
        let n = 6;
        let sparse = |from: usize, vals: &[f64]| {
            let mut v = vec![None; n];
            for (i, x) in vals.iter().enumerate() {
                v[from + i] = Some(*x);
            }
            v
        };
        NodeArrays {
            input: InputKind::Time,
            output: OutputKind::Linear,
            ktv: vec![
                (2.0, 0.0),
                (11.0, -12.482668032265932),
                (28.0, -20.758761145906021),
                (36.0, -20.758761145906021),
                (48.0, -5.5260579504243736),
                (72.0, 0.0),
            ],
            kit: sparse(3, &[1.0, 18.0, 18.0])
                .into_iter()
                .map(|x| x.map(|c| c as i32))
                .collect(),
            kot: sparse(3, &[1.0, 18.0, 18.0])
                .into_iter()
                .map(|x| x.map(|c| c as i32))
                .collect(),
            tan: Some(18),
            kix: sparse(3, &[1.0, 0.072070740344926665, 1.0]),
            kiy: sparse(3, &[0.0, 0.99739952295263012, 0.0]),
            kox: sparse(3, &[1.0, 0.072070740344926665, 1.0]),
            koy: sparse(3, &[0.0, 0.99739952295263012, 0.0]),
            pre: Some(4),
            pst: Some(4),
            ..NodeArrays::default()
        }
    }

    #[test]
    fn maya_cached_auto_tangents_equal_ours() {
        let curve = rhino().to_curve().unwrap();
        let k = &curve.keys()[4];
        assert_eq!(k.in_type, TangentType::Auto);
        // Maya cached (0.0720707, 0.9973995) for this auto key; ours is computed afresh.
        assert!(
            (k.in_tangent.x - 0.072070740344926665).abs() < 1e-12,
            "{:?}",
            k.in_tangent
        );
        assert!((k.in_tangent.y - 0.99739952295263012).abs() < 1e-12);
        assert_eq!(curve.pre_infinity(), Infinity::CycleRelative);
        assert_eq!(curve.keys()[3].in_type, TangentType::Fixed);
        assert!((curve.keys()[1].time - 11.0 / 24.0).abs() < 1e-15);
        // The keys evaluate to .ktv.
        for (k, (_, v)) in curve.keys().iter().zip(&rhino().ktv) {
            assert_eq!(curve.evaluate(k.time), *v);
        }
    }

    #[test]
    fn round_trips_through_arrays_and_rejects_unknown_codes() {
        let units = Units::default();
        let curve = rhino().to_curve().unwrap();
        let again = NodeArrays::from_curve(&curve, &units).to_curve().unwrap();
        for (a, b) in curve.keys().iter().zip(again.keys()) {
            assert!((a.time - b.time).abs() < 1e-12 && a.value == b.value);
            assert_eq!((a.in_type, a.out_type), (b.in_type, b.out_type));
            assert!((a.out_tangent.slope() - b.out_tangent.slope()).abs() < 1e-12);
        }
        let mut bad = rhino();
        bad.pre = Some(2);
        assert!(bad.to_curve().is_err());
    }

    #[test]
    fn unknown_codes_use_the_stored_vector_and_say_so() {
        let mut odd = rhino();
        assert!(odd.warnings().is_empty());
        // Key 4 (auto, stored (0.072, 0.997)) gets a plug-in's shared tangent code; key 0
        // (no stored vector) a code Maya never used.
        odd.kit[4] = Some(19);
        odd.kot[0] = Some(4);
        let curve = odd.to_curve().unwrap();
        let k = curve.keys();
        assert_eq!(k[4].in_type, TangentType::Fixed);
        assert_eq!(
            k[4].in_tangent,
            Tangent::new(0.072070740344926665, 0.99739952295263012)
        );
        assert_eq!(k[0].out_type, TangentType::Fixed);
        assert_eq!(k[0].out_tangent, Tangent::FLAT);
        let w = odd.warnings();
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(w[0].contains("key 0 out") && w[0].contains("flat"), "{w:?}");
        assert!(
            w[1].contains("key 4 in") && w[1].contains("kTangentShared"),
            "{w:?}"
        );
        assert!(describe_code(29).contains("autocustom"));
        assert!(describe_code(70).contains("custom"));
    }

    #[test]
    fn stored_vectors_of_computed_types_are_used_until_an_edit() {
        // A hold after a descent, all auto, as Maya stores it: the middle key flat.
        let n = 3;
        let arrays = NodeArrays {
            ktv: vec![(0.0, 10.0), (10.0, 0.0), (20.0, 0.0)],
            tan: Some(18),
            kix: vec![Some(1.0); n],
            kiy: vec![Some(0.0); n],
            kox: vec![Some(1.0); n],
            koy: vec![Some(0.0); n],
            ..NodeArrays::default()
        };
        let curve = arrays.to_curve().unwrap();
        let s = curve.tangent_sources();
        assert_eq!((s.stored, s.computed, s.fixed), (6, 0, 0));
        // Stored and recomputed agree: flat in the middle, so no dip below the hold.
        for (a, b) in curve.keys().iter().zip(curve.computed_keys()) {
            assert!((a.out_tangent.slope() - b.out_tangent.slope()).abs() < 1e-12);
        }
        assert!(curve.evaluate(14.0 / 24.0).abs() < 1e-12);
        // A stored vector that disagrees wins until the keys change.
        let mut tilted = arrays.clone();
        tilted.koy[1] = Some(-0.5);
        let mut curve = tilted.to_curve().unwrap();
        assert_eq!(curve.keys()[1].out_tangent, Tangent::new(1.0, -0.5));
        let keys = curve.keys().to_vec();
        curve.set_keys(keys).unwrap();
        assert!(curve.stored_tangents().is_empty());
        assert_eq!(curve.keys()[1].out_tangent.slope(), 0.0);
    }
}
