//! 4x4 matrices in Maya's convention (row vectors, points multiply on the left,
//! translation in the last row) and the rotations, scalings and shears transforms are made
//! of. A leaf: [`crate::scene::xform`] composes a node's local and world matrices from them, and
//! [`super::Xform`] (a `-type "matrix" "xform"` value) its matrix.

/// A 4x4 matrix, rows first (Maya's `MMatrix` layout: translation in row 3).
pub type Matrix = [[f64; 4]; 4];

pub const IDENTITY: Matrix = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// `a * b`.
pub fn mul(a: &Matrix, b: &Matrix) -> Matrix {
    let mut out = [[0.0; 4]; 4];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    out
}

pub fn translation(v: [f64; 3]) -> Matrix {
    let mut m = IDENTITY;
    m[3][0] = v[0];
    m[3][1] = v[1];
    m[3][2] = v[2];
    m
}

pub fn scaling(v: [f64; 3]) -> Matrix {
    let mut m = IDENTITY;
    m[0][0] = v[0];
    m[1][1] = v[1];
    m[2][2] = v[2];
    m
}

/// Maya's shear matrix for (xy, xz, yz).
pub fn shearing(v: [f64; 3]) -> Matrix {
    let mut m = IDENTITY;
    m[1][0] = v[0];
    m[2][0] = v[1];
    m[2][1] = v[2];
    m
}

fn rot_x(a: f64) -> Matrix {
    let (s, c) = a.sin_cos();
    [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, c, s, 0.0],
        [0.0, -s, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn rot_y(a: f64) -> Matrix {
    let (s, c) = a.sin_cos();
    [
        [c, 0.0, -s, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [s, 0.0, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

fn rot_z(a: f64) -> Matrix {
    let (s, c) = a.sin_cos();
    [
        [c, s, 0.0, 0.0],
        [-s, c, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// Maya's rotate orders by `.ro` value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RotateOrder {
    Xyz,
    Yzx,
    Zxy,
    Xzy,
    Yxz,
    Zyx,
}

impl RotateOrder {
    pub fn from_code(code: i64) -> Option<RotateOrder> {
        Some(match code {
            0 => RotateOrder::Xyz,
            1 => RotateOrder::Yzx,
            2 => RotateOrder::Zxy,
            3 => RotateOrder::Xzy,
            4 => RotateOrder::Yxz,
            5 => RotateOrder::Zyx,
            _ => return None,
        })
    }
}

/// Rotation by Euler angles (radians) applied in `order` (for `xyz`: X first).
pub fn rotation(r: [f64; 3], order: RotateOrder) -> Matrix {
    let (x, y, z) = (rot_x(r[0]), rot_y(r[1]), rot_z(r[2]));
    let [a, b, c] = match order {
        RotateOrder::Xyz => [x, y, z],
        RotateOrder::Yzx => [y, z, x],
        RotateOrder::Zxy => [z, x, y],
        RotateOrder::Xzy => [x, z, y],
        RotateOrder::Yxz => [y, x, z],
        RotateOrder::Zyx => [z, y, x],
    };
    mul(&mul(&a, &b), &c)
}

/// `-v`.
pub(crate) fn neg(v: [f64; 3]) -> [f64; 3] {
    [-v[0], -v[1], -v[2]]
}

/// The rotation of a quaternion (x, y, z, w; any length but zero, which gives the
/// identity), in row-vector form.
pub fn quaternion(q: [f64; 4]) -> Matrix {
    let [x, y, z, w] = q;
    let n = x * x + y * y + z * z + w * w;
    if n == 0.0 {
        return IDENTITY;
    }
    let s = 2.0 / n;
    let (xx, yy, zz) = (x * x * s, y * y * s, z * z * s);
    let (xy, xz, yz) = (x * y * s, x * z * s, y * z * s);
    let (wx, wy, wz) = (w * x * s, w * y * s, w * z * s);
    // Row-vector form (the transpose of the usual column-vector matrix).
    [
        [1.0 - (yy + zz), xy + wz, xz - wy, 0.0],
        [xy - wz, 1.0 - (xx + zz), yz + wx, 0.0],
        [xz + wy, yz - wx, 1.0 - (xx + yy), 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// The product of `parts` in order (`[a, b, c]` is `a b c`).
pub fn product(parts: &[Matrix]) -> Matrix {
    parts.iter().fold(IDENTITY, |m, p| mul(&m, p))
}

/// What a transformation's matrix is made of, as Maya composes it:
/// `Sp^-1 S Sh Sp Spt Rp^-1 O R J Rp Rpt T` (scale pivot, scale, shear, scale pivot
/// translation, rotate pivot, orientation, rotation, the rotation after it, rotate pivot
/// translation, translation).
pub(crate) struct Transformation {
    pub scale_pivot: [f64; 3],
    pub scale: [f64; 3],
    pub shear: [f64; 3],
    pub scale_pivot_translate: [f64; 3],
    pub rotate_pivot: [f64; 3],
    /// Before the rotation: a transform's rotate axis, an xform value's orientation.
    pub orient: Matrix,
    pub rotate: Matrix,
    /// After the rotation: an xform value's joint orientation (none for a transform).
    pub after_rotate: Option<Matrix>,
    pub rotate_pivot_translate: [f64; 3],
    pub translate: [f64; 3],
}

impl Transformation {
    pub(crate) fn matrix(&self) -> Matrix {
        let head = product(&[
            translation(neg(self.scale_pivot)),
            scaling(self.scale),
            shearing(self.shear),
            translation(self.scale_pivot),
            translation(self.scale_pivot_translate),
            translation(neg(self.rotate_pivot)),
            self.orient,
            self.rotate,
        ]);
        let tail = [
            translation(self.rotate_pivot),
            translation(self.rotate_pivot_translate),
            translation(self.translate),
        ];
        // One left-to-right product, as if written out in a row.
        self.after_rotate
            .iter()
            .chain(&tail)
            .fold(head, |m, p| mul(&m, p))
    }
}
