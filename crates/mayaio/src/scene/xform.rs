//! Local and world matrices of transforms and joints, computed from their attributes as
//! Maya composes them (row vectors, points multiply on the left, translation in the last
//! row):
//!
//! - transform: `SP^-1 * S * SH * SP * ST * RP^-1 * RA * R * RP * RT * T`
//!   (scale pivot, scale, shear, scale pivot translation, rotate pivot, rotate axis,
//!   rotation in its rotate order, rotate pivot translation, translation);
//! - joint: `S * RO * R * JO * IS * T` (RO the rotate axis, JO the joint orient, IS the
//!   inverse of the parent's scale, taken from what drives `.is`, else its stored value).
//!
//! The world matrix of a path is the product of the local matrices from the node up to the
//! world, stopping below a node whose `inheritsTransform` is off. Shapes add no transform
//! of their own. Values are those stored in the file (no animation is evaluated); linear
//! values are converted to centimetres and angles to radians with the scene's units.

use super::model::NodeId;
use super::node::Node;
use super::Scene;
use crate::ascii::command::Command;

pub use crate::value::matrix::{
    mul, rotation, scaling, shearing, translation, Matrix, RotateOrder, IDENTITY,
};
use crate::value::matrix::{product, Transformation};

/// A transform's or joint's channels in internal units (cm, radians).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Channels {
    pub translate: [f64; 3],
    pub rotate: [f64; 3],
    pub scale: [f64; 3],
    pub shear: [f64; 3],
    pub rotate_order: RotateOrder,
    pub rotate_pivot: [f64; 3],
    pub rotate_pivot_translate: [f64; 3],
    pub scale_pivot: [f64; 3],
    pub scale_pivot_translate: [f64; 3],
    pub rotate_axis: [f64; 3],
    pub inherits_transform: bool,
    /// Joints only.
    pub joint_orient: [f64; 3],
    /// Joints only: the scale whose inverse `IS` is.
    pub inverse_scale: [f64; 3],
    pub is_joint: bool,
}

impl Channels {
    /// The local matrix by Maya's formula for the node's kind.
    pub fn matrix(&self) -> Matrix {
        if self.is_joint {
            let inv = self
                .inverse_scale
                .map(|s| if s == 0.0 { 1.0 } else { 1.0 / s });
            let parts = [
                scaling(self.scale),
                rotation(self.rotate_axis, RotateOrder::Xyz),
                rotation(self.rotate, self.rotate_order),
                rotation(self.joint_orient, RotateOrder::Xyz),
                scaling(inv),
                translation(self.translate),
            ];
            return product(&parts);
        }
        Transformation {
            scale_pivot: self.scale_pivot,
            scale: self.scale,
            shear: self.shear,
            scale_pivot_translate: self.scale_pivot_translate,
            rotate_pivot: self.rotate_pivot,
            orient: rotation(self.rotate_axis, RotateOrder::Xyz),
            rotate: rotation(self.rotate, self.rotate_order),
            after_rotate: None,
            rotate_pivot_translate: self.rotate_pivot_translate,
            translate: self.translate,
        }
        .matrix()
    }
}

/// Node types that carry a transform of their own (transform and the types derived from
/// it that real files hold).
pub fn is_transform_type(t: &str) -> bool {
    matches!(
        t,
        "transform"
            | "joint"
            | "ikHandle"
            | "ikEffector"
            | "hikIKEffector"
            | "place3dTexture"
            | "parentConstraint"
            | "pointConstraint"
            | "orientConstraint"
            | "scaleConstraint"
            | "aimConstraint"
            | "poleVectorConstraint"
            | "geometryConstraint"
            | "normalConstraint"
            | "tangentConstraint"
            | "pointOnPolyConstraint"
            | "dagContainer"
            | "assemblyReference"
            | "assemblyDefinition"
            | "pxrUsdReferenceAssembly"
    )
}

#[derive(Clone, Copy)]
enum Unit {
    None,
    Linear,
    Angular,
}

/// Reads a three-component channel: the compound (`t`), then children (`tx`), in file
/// order, later statements winning.
fn read3(
    n: &Node<'_>,
    compound: [&str; 2],
    kids: [[&str; 2]; 3],
    default: f64,
    unit: Unit,
    out: &mut [f64; 3],
) {
    *out = [default; 3];
    apply3(n, compound, kids, unit, out);
}

fn factor(scene: &Scene, unit: Unit) -> f64 {
    let u = scene.units();
    match unit {
        Unit::None => 1.0,
        Unit::Linear => u.linear.to_cm(),
        Unit::Angular => u.angular.to_rad(),
    }
}

fn apply3(n: &Node<'_>, compound: [&str; 2], kids: [[&str; 2]; 3], unit: Unit, out: &mut [f64; 3]) {
    if let Some(src) = n.source() {
        apply3(&src, compound, kids, unit, out);
    }
    let f = factor(n.scene(), unit);
    for s in n
        .statements()
        .iter()
        .filter(|s| s.command() == Command::SetAttr)
    {
        let Some(plug) = super::node::plug_of(s) else {
            continue;
        };
        let name = plug.as_slice();
        let Ok(p) = s.parse() else { continue };
        let nums: Vec<f64> = p.args.iter().skip(1).filter_map(|a| a.to_f64()).collect();
        if compound.iter().any(|c| c.as_bytes() == name) {
            if nums.len() >= 3 {
                for k in 0..3 {
                    out[k] = nums[k] * f;
                }
            }
            continue;
        }
        for (k, kid) in kids.iter().enumerate() {
            if kid.iter().any(|c| c.as_bytes() == name) {
                if let Some(v) = nums.first() {
                    out[k] = v * f;
                }
            }
        }
    }
}

fn read1(n: &Node<'_>, names: [&str; 2]) -> Option<f64> {
    let mut v = n.source().and_then(|s| read1(&s, names));
    for s in n
        .statements()
        .iter()
        .filter(|s| s.command() == Command::SetAttr)
    {
        let Some(plug) = super::node::plug_of(s) else {
            continue;
        };
        if names.iter().any(|c| c.as_bytes() == plug.as_slice()) {
            if let Ok(p) = s.parse() {
                if let Some(a) = p.args.get(1) {
                    v = a.to_f64().or_else(|| a.to_bool().map(f64::from)).or(v);
                }
            }
        }
    }
    v
}

macro_rules! ch3 {
    ($n:expr, $c:literal, $cs:literal, [$x:literal, $xs:literal, $y:literal, $ys:literal, $z:literal, $zs:literal], $d:expr, $u:expr, $out:expr) => {
        read3(
            $n,
            [$c, $cs],
            [[$x, $xs], [$y, $ys], [$z, $zs]],
            $d,
            $u,
            $out,
        )
    };
}

impl<'s> Node<'s> {
    /// True when this node has a transform of its own (transform, joint and derived types).
    pub fn is_transform(&self) -> bool {
        self.type_name().is_some_and(is_transform_type)
    }

    /// The transform channels in internal units (None for nodes without a transform).
    pub fn channels(&self) -> Option<Channels> {
        if !self.is_transform() {
            return None;
        }
        let is_joint = self.type_name() == Some("joint");
        let mut c = Channels {
            translate: [0.0; 3],
            rotate: [0.0; 3],
            scale: [1.0; 3],
            shear: [0.0; 3],
            rotate_order: RotateOrder::Xyz,
            rotate_pivot: [0.0; 3],
            rotate_pivot_translate: [0.0; 3],
            scale_pivot: [0.0; 3],
            scale_pivot_translate: [0.0; 3],
            rotate_axis: [0.0; 3],
            inherits_transform: true,
            joint_orient: [0.0; 3],
            inverse_scale: [1.0; 3],
            is_joint,
        };
        let (l, a, u) = (Unit::Linear, Unit::Angular, Unit::None);
        ch3!(
            self,
            "translate",
            "t",
            ["translateX", "tx", "translateY", "ty", "translateZ", "tz"],
            0.0,
            l,
            &mut c.translate
        );
        ch3!(
            self,
            "rotate",
            "r",
            ["rotateX", "rx", "rotateY", "ry", "rotateZ", "rz"],
            0.0,
            a,
            &mut c.rotate
        );
        ch3!(
            self,
            "scale",
            "s",
            ["scaleX", "sx", "scaleY", "sy", "scaleZ", "sz"],
            1.0,
            u,
            &mut c.scale
        );
        ch3!(
            self,
            "shear",
            "sh",
            ["shearXY", "shxy", "shearXZ", "shxz", "shearYZ", "shyz"],
            0.0,
            u,
            &mut c.shear
        );
        ch3!(
            self,
            "rotatePivot",
            "rp",
            [
                "rotatePivotX",
                "rpx",
                "rotatePivotY",
                "rpy",
                "rotatePivotZ",
                "rpz"
            ],
            0.0,
            l,
            &mut c.rotate_pivot
        );
        ch3!(
            self,
            "rotatePivotTranslate",
            "rpt",
            [
                "rotatePivotTranslateX",
                "rptx",
                "rotatePivotTranslateY",
                "rpty",
                "rotatePivotTranslateZ",
                "rptz"
            ],
            0.0,
            l,
            &mut c.rotate_pivot_translate
        );
        ch3!(
            self,
            "scalePivot",
            "sp",
            [
                "scalePivotX",
                "spx",
                "scalePivotY",
                "spy",
                "scalePivotZ",
                "spz"
            ],
            0.0,
            l,
            &mut c.scale_pivot
        );
        ch3!(
            self,
            "scalePivotTranslate",
            "spt",
            [
                "scalePivotTranslateX",
                "sptx",
                "scalePivotTranslateY",
                "spty",
                "scalePivotTranslateZ",
                "sptz"
            ],
            0.0,
            l,
            &mut c.scale_pivot_translate
        );
        ch3!(
            self,
            "rotateAxis",
            "ra",
            [
                "rotateAxisX",
                "rax",
                "rotateAxisY",
                "ray",
                "rotateAxisZ",
                "raz"
            ],
            0.0,
            a,
            &mut c.rotate_axis
        );
        if let Some(ro) = read1(self, ["rotateOrder", "ro"]) {
            c.rotate_order = RotateOrder::from_code(ro as i64).unwrap_or(RotateOrder::Xyz);
        }
        if let Some(it) = read1(self, ["inheritsTransform", "it"]) {
            c.inherits_transform = it != 0.0;
        }
        if is_joint {
            ch3!(
                self,
                "jointOrient",
                "jo",
                [
                    "jointOrientX",
                    "jox",
                    "jointOrientY",
                    "joy",
                    "jointOrientZ",
                    "joz"
                ],
                0.0,
                a,
                &mut c.joint_orient
            );
            ch3!(
                self,
                "inverseScale",
                "is",
                [
                    "inverseScaleX",
                    "isx",
                    "inverseScaleY",
                    "isy",
                    "inverseScaleZ",
                    "isz"
                ],
                1.0,
                u,
                &mut c.inverse_scale
            );
            // Maya connects the parent's scale into `.is`; what drives it wins.
            if let Some(conn) = self.input("is") {
                let src = conn.source();
                if let Some(sc) = src.channels() {
                    c.inverse_scale = sc.scale;
                }
            }
        }
        Some(c)
    }

    /// The local matrix (identity for shapes and other DAG nodes without a transform;
    /// None for DG nodes).
    pub fn local_matrix(&self) -> Option<Matrix> {
        if !self.is_dag() {
            return None;
        }
        Some(self.channels().map_or(IDENTITY, |c| c.matrix()))
    }

    /// The world matrix along the node's first path, at any depth (None for DG nodes,
    /// and for a parent cycle, which the loader never makes).
    pub fn world_matrix(&self) -> Option<Matrix> {
        if !self.is_dag() {
            return None;
        }
        let chain = self.first_chain();
        if chain.len() > self.scene.model.nodes.len() {
            return None;
        }
        Some(self.matrix_along(&chain))
    }

    /// The product of local matrices from `chain[0]` (this node) up, stopping after a
    /// node that does not inherit its parent's transform.
    fn matrix_along(&self, chain: &[NodeId]) -> Matrix {
        let mut m = IDENTITY;
        for &id in chain {
            let node = Node {
                scene: self.scene,
                id,
            };
            if let Some(c) = node.channels() {
                m = mul(&m, &c.matrix());
                if !c.inherits_transform {
                    break;
                }
            }
        }
        m
    }

    /// The world matrix of every path of an instanced node, with the path (the paths of
    /// [`Node::paths`], at most [`super::MAX_PATHS`]).
    pub fn world_matrices(&self) -> Vec<(String, Matrix)> {
        if !self.is_dag() {
            return Vec::new();
        }
        self.instance_chains(super::MAX_PATHS)
            .into_iter()
            .map(|mut chain| {
                let path = self.join(&chain, true);
                chain.reverse();
                (path, self.matrix_along(&chain))
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: &Matrix, b: &Matrix) -> bool {
        a.iter()
            .flatten()
            .zip(b.iter().flatten())
            .all(|(x, y)| (x - y).abs() < 1e-9)
    }

    #[test]
    fn rotate_orders_compose_x_first_for_xyz() {
        let r = [
            std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            0.0,
        ];
        // xyz: x first. The point (0, 1, 0) goes to (0, 0, 1) by X, then to (1, 0, 0) by Y.
        let m = rotation(r, RotateOrder::Xyz);
        let p = [0.0, 1.0, 0.0, 1.0];
        let q: Vec<f64> = (0..4)
            .map(|j| (0..4).map(|k| p[k] * m[k][j]).sum())
            .collect();
        assert!(
            (q[0] - 1.0).abs() < 1e-12 && q[1].abs() < 1e-12 && q[2].abs() < 1e-12,
            "{q:?}"
        );
        assert!(close(&mul(&IDENTITY, &m), &m));
    }
}
