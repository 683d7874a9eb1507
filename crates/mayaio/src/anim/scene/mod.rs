//! The bridge between Maya ASCII scenes and the curve model: animCurve nodes
//! (`animCurveTL/TA/TT/TU/UL/UA/UT/UU`) read into [`Curve`]s with the plugs they drive,
//! curves written back as animCurve nodes through the scene's edit API, and the two
//! clipboard operations of Maya's animImportExport plug-in: export (a scene's curves as an
//! [`AnimFile`](crate::anim::file::AnimFile), in clipboard order with placeholders) and import (an [`AnimFile`](crate::anim::file::AnimFile) pasted
//! onto a scene's attributes with replace, merge or insert, a time offset, by name or by
//! order).
//!
//! Units, as the attributes store them (see [`super::node`]):
//! - `.ktv` times are in the scene's `currentUnit -t` (frames), or input units for
//!   unitless-input curves; values in the scene's linear or angular UI unit.
//! - `.kix/.kox` are seconds (input units for unitless input) and `.kiy/.koy` internal
//!   units: cm for linear curves *and radians for angular curves*, whatever
//!   `currentUnit -a` says. Checked on Maya 2023 files (public Studio Library exports,
//!   `currentUnit -a degree -t ntscf`): a fixed tangent spanning the chord from
//!   -9.5209812747832583° to -60.934280158612495° (three frames at 60 fps) is stored as
//!   `.kox 0.05 .koy -0.89733134483474786`, which is the chord in seconds and radians
//!   (51.4132989° = 0.8973313 rad); and cached auto tangents of degree curves point along
//!   the slope in radians per second (e.g. a unit vector with y/x = -0.0033450 where the
//!   chord slope is -0.19163 °/s = -0.0033446 rad/s). The corpus here has no angular curve
//!   with a non-zero stored y, so it cannot confirm this on its own.
//!
//! Writing follows Maya's layout: `.tan` (the most common tangent type), `.wgt`,
//! `.ktv[0:n-1]`, then `.kit/.kot` over the range of keys whose type differs from `.tan`,
//! stored tangent vectors for fixed tangents (for every key on weighted curves, whose
//! vector lengths are the weights), the lock and breakdown flags that differ from their
//! defaults, and `.pre/.pst` when not constant. (`-s` size hints are not written; Maya
//! sizes the multis from the indices.) Every value goes in through the scene's typed edit
//! path ([`Scene::set_value`]), so the schema types it as it types any other.
//!
//! Modules: `read` (animCurve nodes to curves, the plugs they drive), `export` (a scene's
//! curves as an `.anim` clipboard), `write` (curves to animCurve nodes), `paste` (an `.anim`
//! file pasted onto a scene).

mod export;
mod paste;
mod read;
mod write;

pub use export::{to_anim_file, ExportOptions};
pub use paste::{import, ImportOptions, ImportReport, PasteMode};
pub use read::{
    canonical_channel, curve_for, curve_nodes, curves, node_arrays, node_curve, scene_curve,
    scene_curve_with, tangent_warnings, Placeholders,
};
pub use write::{create_curve, curve_attributes, unique_name};

use super::curve::Curve;
use super::node::{input_factor, output_factor};
use super::types::kinds_of_node_type;
use crate::scene::{Origin, Scene};
use crate::units::Units;
use crate::Result;

/// The animCurve node types.
pub const CURVE_TYPES: [&str; 8] = [
    "animCurveTL",
    "animCurveTA",
    "animCurveTT",
    "animCurveTU",
    "animCurveUL",
    "animCurveUA",
    "animCurveUT",
    "animCurveUU",
];

/// True for the eight animCurve node types.
pub fn is_curve_type(type_name: &str) -> bool {
    kinds_of_node_type(type_name).is_some()
}

/// An attribute an animCurve's output drives.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct DrivenPlug {
    /// The driven node's shortest unique name.
    pub node: String,
    /// The driven node's type, when known.
    pub node_type: Option<String>,
    /// The attribute as the connectAttr wrote it (`tx`, `bw[2]`).
    pub attr: String,
    /// Its full long name (`translate.translateX`) when the schema or the file's
    /// `addAttr` knows it, else as written.
    pub attribute: String,
    /// The leaf long name (`translateX`).
    pub leaf: String,
    /// The destination plug the file's connectAttr names: this plug, or for a node of a
    /// reference the reference node's placeholder (`rigRN.placeHolderList[32]`).
    pub connected: String,
}

impl DrivenPlug {
    /// `node.attr` as written.
    pub fn plug(&self) -> String {
        format!("{}.{}", self.node, self.attr)
    }

    /// `node.leaf`, the channel name `.anim` files and the CLI use.
    pub fn channel(&self) -> String {
        format!("{}.{}", self.node, self.leaf)
    }
}

/// An animCurve node of a scene, as a curve.
#[derive(Debug, Clone)]
pub struct SceneCurve {
    /// The curve node's shortest unique name.
    pub name: String,
    /// `animCurveTA` ...
    pub node_type: String,
    /// Internal units (seconds, cm, radians).
    pub curve: Curve,
    /// What `.output` drives, in connection order (empty for an unconnected curve).
    pub driven: Vec<DrivenPlug>,
    /// The plug connected to `.input` (set-driven keys, time warps), if any.
    pub input: Option<String>,
    /// The units `.ktv` is written in (the scene's `currentUnit` at the node).
    pub units: Units,
    /// Where the node comes from (created by this file, referenced ...).
    pub origin: Origin,
}

impl SceneCurve {
    /// The key values as the file writes them (`.ktv` pairs in file units).
    pub fn file_keys(&self) -> Vec<(f64, f64)> {
        let tx = input_factor(self.curve.input(), &self.units);
        let vy = output_factor(self.curve.output(), &self.units);
        self.curve
            .keys()
            .iter()
            .map(|k| (k.time / tx, k.value / vy))
            .collect()
    }
}

/// Reads a scene's animCurves from Maya ASCII bytes (a convenience for callers that hold
/// bytes; see [`curves`]).
pub fn curves_of_bytes(bytes: &[u8]) -> Result<Vec<SceneCurve>> {
    let scene = Scene::parse(bytes.to_vec())?;
    curves(&scene)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::key::Key;
    use crate::anim::key::Tangent;
    use crate::anim::types::OutputKind;
    use crate::anim::types::{Infinity, InputKind, TangentType};
    use crate::anim::CurveSettings;

    const SCENE: &str = "//Maya ASCII 2024 scene\n//Codeset: UTF-8\nrequires maya \"2024\";\n\
        currentUnit -l meter -a degree -t ntsc;\ncreateNode transform -n \"ball\";\n\
        createNode animCurveTA -n \"ball_rotateY\";\n\tsetAttr \".tan\" 1;\n\
        \tsetAttr -s 2 \".ktv[0:1]\"  0 0 30 90;\n\tsetAttr -s 2 \".kox[0]\"  0.5;\n\
        \tsetAttr -s 2 \".koy[0]\"  1.5707963267948966;\n\tsetAttr -s 2 \".kix[1]\"  1;\n\
        \tsetAttr -s 2 \".kiy[1]\"  0;\nconnectAttr \"ball_rotateY.o\" \"ball.ry\";\n";

    #[test]
    fn units_of_ktv_and_stored_tangents() {
        let scene = Scene::parse(SCENE.as_bytes().to_vec()).unwrap();
        let sc = curve_for(&scene, "ball.rotateY").unwrap();
        let k = &sc.curve.keys()[1];
        // ntsc frames and degrees in .ktv; seconds and radians in .kox/.koy.
        assert!(
            (k.time - 1.0).abs() < 1e-15 && (k.value - std::f64::consts::FRAC_PI_2).abs() < 1e-15
        );
        let out = sc.curve.keys()[0].out_tangent;
        assert_eq!((out.x, out.y), (0.5, std::f64::consts::FRAC_PI_2));
        assert_eq!(sc.driven[0].attribute, "rotate.rotateY");
        assert_eq!(
            canonical_channel(&scene, "ball.ry").as_deref(),
            Some("ball.rotateY")
        );
        assert!(curve_for(&scene, "ball.tx").is_err());
    }

    #[test]
    fn weighted_breakdown_and_unitless_curves_survive_a_scene() {
        let mut scene = Scene::parse(SCENE.as_bytes().to_vec()).unwrap();
        let keys = vec![
            Key::new(0.0, 0.0, TangentType::Spline),
            Key {
                breakdown: true,
                tangents_locked: false,
                ..Key::fixed(0.5, 2.0, Tangent::new(0.2, 0.7), Tangent::new(0.1, -0.3))
            },
            Key::new(2.0, 1.0, TangentType::Clamped),
        ];
        let settings = CurveSettings {
            weighted: true,
            pre_infinity: Infinity::Oscillate,
            input: InputKind::Unitless,
            output: OutputKind::Linear,
            ..CurveSettings::default()
        };
        let curve = Curve::new(keys, settings).unwrap();
        let (name, _) =
            create_curve(&mut scene, "ball_tx", &curve, &["ball.tx".into()], None).unwrap();
        let text = String::from_utf8(scene.to_bytes()).unwrap();
        assert!(
            text.contains("createNode animCurveUL -n \"ball_tx\";"),
            "{text}"
        );
        assert!(text.contains("setAttr \".kbd[1]\"  yes;"), "{text}");
        let again = Scene::parse(scene.to_bytes()).unwrap();
        let back = scene_curve(&again.get(&name).unwrap()).unwrap();
        assert_eq!(back.driven[0].channel(), "ball.translateX");
        let b = back.curve.keys();
        assert!(back.curve.is_weighted() && b[1].breakdown && !b[1].tangents_locked);
        assert_eq!(back.curve.pre_infinity(), Infinity::Oscillate);
        for (x, y) in curve.keys().iter().zip(b) {
            assert!((x.time - y.time).abs() < 1e-15 && (x.value - y.value).abs() < 1e-12);
            assert_eq!((x.in_type, x.out_type), (y.in_type, y.out_type));
            assert!((x.out_tangent.x - y.out_tangent.x).abs() < 1e-12);
            assert!((x.out_tangent.y - y.out_tangent.y).abs() < 1e-12);
        }
        // A name already taken gets a number.
        assert_eq!(unique_name(&again, "ball_tx"), "ball_tx1");
    }
}
