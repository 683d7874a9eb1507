//! The curve model: sorted keys with resolved tangents, infinity modes, input and output
//! kinds. Evaluation goes through a compiled [`Evaluator`] that the curve builds on first
//! use and rebuilds after every edit.

use std::sync::OnceLock;

use super::eval::Evaluator;
use super::key::{Key, Tangent};
use super::tangents::{self, TangentOptions};
use super::types::{Infinity, InputKind, OutputKind, TangentType};
use crate::{Error, Result};

/// Everything about a curve except its keys.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurveSettings {
    /// Weighted curves use Bezier spans whose handle lengths matter; non-weighted curves
    /// use Hermite spans (only tangent directions matter).
    pub weighted: bool,
    pub pre_infinity: Infinity,
    pub post_infinity: Infinity,
    pub input: InputKind,
    pub output: OutputKind,
    /// Parameters of the computed tangent types (not stored in files).
    pub tangents: TangentOptions,
}

impl Default for CurveSettings {
    fn default() -> Self {
        CurveSettings {
            weighted: false,
            pre_infinity: Infinity::Constant,
            post_infinity: Infinity::Constant,
            input: InputKind::Time,
            output: OutputKind::Linear,
            tangents: TangentOptions::default(),
        }
    }
}

/// An animation curve.
///
/// Keys are kept sorted by time (stable: keys at equal times keep their order). Times are
/// seconds for time-input curves; values are in internal units (cm, radians, seconds).
#[derive(Debug, Clone)]
pub struct Curve {
    keys: Vec<Key>,
    settings: CurveSettings,
    /// Tangent vectors a file stored beside computed tangent types (per key: in, out),
    /// used instead of the computed ones until the keys change; empty when none.
    stored: Vec<StoredTangents>,
    evaluator: OnceLock<Evaluator>,
}

/// The tangent vectors a file stored for one key (`None`: not stored on that side).
pub type StoredTangents = (Option<Tangent>, Option<Tangent>);

/// Where the vectors of a curve's computed tangent types come from.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
pub struct TangentSources {
    /// Computed tangents whose vector is the one the file stored.
    pub stored: usize,
    /// Computed tangents computed from the neighbouring keys.
    pub computed: usize,
    /// Fixed (authored) tangents.
    pub fixed: usize,
}

impl PartialEq for Curve {
    fn eq(&self, other: &Self) -> bool {
        self.keys == other.keys && self.settings == other.settings
    }
}

impl Curve {
    /// A curve from keys in any order. Times and values must be finite, and so must the
    /// vectors of fixed tangents; computed tangents are filled in.
    pub fn new(keys: Vec<Key>, settings: CurveSettings) -> Result<Curve> {
        validate(&keys)?;
        let mut curve = Curve {
            keys,
            settings,
            stored: Vec::new(),
            evaluator: OnceLock::new(),
        };
        curve.keys.sort_by(|a, b| a.time.total_cmp(&b.time));
        curve.refresh();
        Ok(curve)
    }

    /// A non-weighted curve with constant infinity, linear output and time input.
    pub fn from_keys(keys: Vec<Key>) -> Result<Curve> {
        Curve::new(keys, CurveSettings::default())
    }

    pub fn keys(&self) -> &[Key] {
        &self.keys
    }

    pub fn len(&self) -> usize {
        self.keys.len()
    }

    pub fn is_empty(&self) -> bool {
        self.keys.is_empty()
    }

    pub fn settings(&self) -> &CurveSettings {
        &self.settings
    }

    pub fn is_weighted(&self) -> bool {
        self.settings.weighted
    }

    pub fn pre_infinity(&self) -> Infinity {
        self.settings.pre_infinity
    }

    pub fn post_infinity(&self) -> Infinity {
        self.settings.post_infinity
    }

    pub fn input(&self) -> InputKind {
        self.settings.input
    }

    pub fn output(&self) -> OutputKind {
        self.settings.output
    }

    /// The times of the first and last keys.
    pub fn time_range(&self) -> Option<(f64, f64)> {
        Some((self.keys.first()?.time, self.keys.last()?.time))
    }

    /// The smallest and largest key values.
    pub fn value_range(&self) -> Option<(f64, f64)> {
        let mut it = self.keys.iter().map(|k| k.value);
        let first = it.next()?;
        Some(it.fold((first, first), |(lo, hi), v| (lo.min(v), hi.max(v))))
    }

    /// True when a tangent this curve uses is computed by a documented approximation
    /// (slow, fast, clamped, plateau, autoCustom) rather than a reproduction of Maya (a
    /// vector the file stored for it is Maya's own, not an approximation).
    pub fn has_approximate_tangents(&self) -> bool {
        self.keys.iter().enumerate().any(|(i, k)| {
            let (sin, sout) = self.stored.get(i).copied().unwrap_or((None, None));
            (k.in_type.is_approximate() && sin.is_none())
                || (k.out_type.is_approximate() && sout.is_none())
        })
    }

    /// Uses tangent vectors a file stored beside computed tangent types (one entry per
    /// key, in key order: in, out) instead of computing them, until the keys or the
    /// weighting change. Maya writes such vectors into scenes (`.kix .kiy .kox .koy`):
    /// they are what Maya itself computed, so they also cover the types whose rule here
    /// is an approximation. Entries for fixed tangents are ignored (their vector is the
    /// key's own); a list of the wrong length or with non-finite vectors is refused.
    pub fn with_stored_tangents(mut self, stored: Vec<StoredTangents>) -> Result<Curve> {
        if stored.len() != self.keys.len() {
            return Err(Error::Invalid(format!(
                "{} stored tangent entries for {} keys",
                stored.len(),
                self.keys.len()
            )));
        }
        let finite = |t: &Option<Tangent>| t.is_none_or(|t| t.is_finite());
        if let Some(i) = stored.iter().position(|(a, b)| !finite(a) || !finite(b)) {
            return Err(Error::Invalid(format!(
                "key {i}: a stored tangent is not finite"
            )));
        }
        self.stored = stored;
        self.refresh();
        Ok(self)
    }

    /// The stored vectors in use (see [`Curve::with_stored_tangents`]); empty when the
    /// curve computes every non-fixed tangent.
    pub fn stored_tangents(&self) -> &[StoredTangents] {
        &self.stored
    }

    /// How many tangents are fixed, stored (computed types using the file's vector) and
    /// computed.
    pub fn tangent_sources(&self) -> TangentSources {
        let mut s = TangentSources::default();
        for (i, k) in self.keys.iter().enumerate() {
            let (sin, sout) = self.stored.get(i).copied().unwrap_or((None, None));
            for (kind, stored) in [(k.in_type, sin), (k.out_type, sout)] {
                if kind == TangentType::Fixed {
                    s.fixed += 1;
                } else if stored.is_some() {
                    s.stored += 1;
                } else {
                    s.computed += 1;
                }
            }
        }
        s
    }

    /// The keys with every computed tangent computed from the neighbours, ignoring stored
    /// vectors (what the curve would use once its keys are edited).
    pub fn computed_keys(&self) -> Vec<Key> {
        let mut keys = self.keys.clone();
        tangents::resolve(&mut keys, self.settings.weighted, &self.settings.tangents);
        keys
    }

    /// Changes the settings (recomputing the tangents, which depend on weighting; stored
    /// vectors are dropped when the weighting changes).
    pub fn set_settings(&mut self, settings: CurveSettings) {
        if settings.weighted != self.settings.weighted {
            self.stored.clear();
        }
        self.settings = settings;
        self.refresh();
    }

    pub fn set_weighted(&mut self, weighted: bool) {
        self.set_settings(CurveSettings {
            weighted,
            ..self.settings
        });
    }

    pub fn set_infinity(&mut self, pre: Infinity, post: Infinity) {
        self.set_settings(CurveSettings {
            pre_infinity: pre,
            post_infinity: post,
            ..self.settings
        });
    }

    /// Replaces all keys.
    pub fn set_keys(&mut self, keys: Vec<Key>) -> Result<()> {
        validate(&keys)?;
        self.keys = keys;
        self.keys.sort_by(|a, b| a.time.total_cmp(&b.time));
        self.stored.clear();
        self.refresh();
        Ok(())
    }

    /// Inserts a key after any key at the same time; returns its index.
    pub fn insert_key(&mut self, key: Key) -> Result<usize> {
        validate(std::slice::from_ref(&key))?;
        let index = self.keys.partition_point(|k| k.time <= key.time);
        self.keys.insert(index, key);
        self.stored.clear();
        self.refresh();
        Ok(index)
    }

    /// Removes and returns key `index`.
    pub fn remove_key(&mut self, index: usize) -> Result<Key> {
        if index >= self.keys.len() {
            return Err(Error::Invalid(format!(
                "key index {index} out of range (the curve has {} keys)",
                self.keys.len()
            )));
        }
        let key = self.keys.remove(index);
        self.stored.clear();
        self.refresh();
        Ok(key)
    }

    /// Replaces key `index` (it moves if its time changed).
    pub fn set_key(&mut self, index: usize, key: Key) -> Result<()> {
        self.remove_key(index)?;
        self.insert_key(key).map(|_| ())
    }

    /// Shifts every key by `dt` in time and `dv` in value (curve units).
    pub fn offset(&mut self, dt: f64, dv: f64) -> Result<()> {
        if !dt.is_finite() || !dv.is_finite() {
            return Err(Error::Invalid("offsets must be finite".into()));
        }
        for k in &mut self.keys {
            k.time += dt;
            k.value += dv;
        }
        validate(&self.keys)?;
        self.refresh();
        Ok(())
    }

    /// The compiled evaluator (built once per edit).
    pub fn evaluator(&self) -> &Evaluator {
        self.evaluator
            .get_or_init(|| Evaluator::new(&self.keys, &self.settings))
    }

    /// The curve's value at `time` (seconds, or the input value for unitless input).
    pub fn evaluate(&self, time: f64) -> f64 {
        self.evaluator().evaluate(time)
    }

    /// Values at many times, fastest when `times` is sorted.
    pub fn evaluate_many(&self, times: &[f64]) -> Vec<f64> {
        let mut out = vec![0.0; times.len()];
        self.evaluator().evaluate_into(times, &mut out);
        out
    }

    fn refresh(&mut self) {
        tangents::resolve(
            &mut self.keys,
            self.settings.weighted,
            &self.settings.tangents,
        );
        for (k, (sin, sout)) in self.keys.iter_mut().zip(&self.stored) {
            if let (Some(t), false) = (sin, k.in_type == TangentType::Fixed) {
                k.in_tangent = *t;
            }
            if let (Some(t), false) = (sout, k.out_type == TangentType::Fixed) {
                k.out_tangent = *t;
            }
        }
        self.evaluator = OnceLock::new();
    }
}

fn validate(keys: &[Key]) -> Result<()> {
    for (i, k) in keys.iter().enumerate() {
        if !k.time.is_finite() {
            return Err(Error::Invalid(format!(
                "key {i}: time {} is not finite",
                k.time
            )));
        }
        if !k.value.is_finite() {
            return Err(Error::Invalid(format!(
                "key {i}: value {} is not finite",
                k.value
            )));
        }
        let fixed_ok =
            |kind: TangentType, t: super::key::Tangent| kind != TangentType::Fixed || t.is_finite();
        if !fixed_ok(k.in_type, k.in_tangent) || !fixed_ok(k.out_type, k.out_tangent) {
            return Err(Error::Invalid(format!(
                "key {i}: a fixed tangent is not finite"
            )));
        }
    }
    Ok(())
}
