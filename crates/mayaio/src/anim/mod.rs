//! Animation curves: the curve model, tangents, Maya-exact evaluation, `.anim` files and
//! `.mov` channel files.
//!
//! - [`Curve`]: sorted [`Key`]s with [`TangentType`]s and resolved tangent vectors,
//!   weighted or not, [`Infinity`] modes, input and output kinds ([`InputKind`],
//!   [`OutputKind`]). Times are seconds, values internal units (cm, radians, seconds).
//! - [`tangents`]: the vectors of every computed tangent type (and how sure we are).
//! - [`eval`]: evaluation as AnimX/Maya does it, batch evaluation, tick rounding.
//! - [`node`]: building curves from the raw attribute arrays of an animCurve node.
//! - [`atom`]: ATOM files (atomImportExport), and their conversion to and from `.anim`.
//! - [`scene`]: animCurve nodes of Maya ASCII scenes to curves and back, `.anim`
//!   export and import (paste) against a scene.

pub mod atom;
pub mod curve;
pub mod eval;
pub mod file;
pub mod json;
pub mod key;
pub mod mov;
pub mod node;
pub mod scene;
pub mod tangents;
pub mod types;

pub use curve::{Curve, CurveSettings, StoredTangents, TangentSources};
pub use eval::Evaluator;
pub use key::{Key, Tangent};
pub use tangents::TangentOptions;
pub use types::{Infinity, InputKind, OutputKind, TangentType};
