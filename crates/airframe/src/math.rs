//! Small fixed-size vector, quaternion and rotation helpers on `[f64; 3]` arrays, shared by the
//! plant and the controllers (one copy). Plain arrays rather than nalgebra's types: the plant's
//! RK4 step measured 4-7 % faster with them (`cargo bench -p fmu-plant`), and they are what the
//! variable tables hold. Conventions: quaternion `[w, x, y, z]`, body → world, ZYX Euler angles
//! `[roll, pitch, yaw]`, world z up, positive pitch nose down.

use crate::Vec3;

/// A 3×3 matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];
/// Quaternion `[w, x, y, z]`.
pub type Quat = [f64; 4];

pub fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
pub fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
pub fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}
pub fn mul(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] * b[0], a[1] * b[1], a[2] * b[2]]
}
pub fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
pub fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}
pub fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

/// Rotation matrix (body → world) of a unit quaternion, row-major.
pub fn rotation(q: Quat) -> Mat3 {
    let [w, x, y, z] = q;
    [
        [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
        [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
        [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
    ]
}

pub fn rotate(r: &Mat3, v: Vec3) -> Vec3 {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}

/// `Rᵀ v`: a world vector in body axes.
pub fn rotate_inv(r: &Mat3, v: Vec3) -> Vec3 {
    [
        r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
        r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
        r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
    ]
}

/// Quaternion of ZYX Euler angles `[roll, pitch, yaw]`.
pub fn quat_from_euler(e: Vec3) -> Quat {
    let (sr, cr) = (0.5 * e[0]).sin_cos();
    let (sp, cp) = (0.5 * e[1]).sin_cos();
    let (sy, cy) = (0.5 * e[2]).sin_cos();
    [cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy]
}

/// ZYX Euler angles `[roll, pitch, yaw]` of a unit quaternion; yaw and
/// roll in (−π, π], pitch in [−π/2, π/2].
pub fn euler_from_quat(q: Quat) -> Vec3 {
    euler_from_rotation(&rotation(q))
}

/// [`euler_from_quat`] of the quaternion whose [`rotation`] is `r` (the
/// same expressions: `r[2][1] = 2(wx + yz)`, `r[2][0] = −2(wy − zx)`, …),
/// for callers that need the matrix anyway. `#[inline]`: the plant's outputs call it once a
/// step, and a call across the crate boundary passes the matrix through memory.
#[inline]
pub fn euler_from_rotation(r: &Mat3) -> Vec3 {
    let roll = r[2][1].atan2(r[2][2]);
    let pitch = (-r[2][0]).clamp(-1.0, 1.0).asin();
    let yaw = r[1][0].atan2(r[0][0]);
    [roll, pitch, yaw]
}

/// Rotation matrix (body → world) of ZYX Euler angles: [`rotation`] of [`quat_from_euler`].
pub fn rotation_from_euler(e: Vec3) -> Mat3 {
    rotation(quat_from_euler(e))
}

pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

/// Rotation by the rotation vector `v` (Rodrigues; first order below 1e-12 rad).
pub fn rodrigues(v: Vec3) -> Mat3 {
    let angle = norm(v);
    if angle < 1e-12 {
        return [[1.0, -v[2], v[1]], [v[2], 1.0, -v[0]], [-v[1], v[0], 1.0]];
    }
    let k = [v[0] / angle, v[1] / angle, v[2] / angle];
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [c + t * k[0] * k[0], t * k[0] * k[1] - s * k[2], t * k[0] * k[2] + s * k[1]],
        [t * k[0] * k[1] + s * k[2], c + t * k[1] * k[1], t * k[1] * k[2] - s * k[0]],
        [t * k[0] * k[2] - s * k[1], t * k[1] * k[2] + s * k[0], c + t * k[2] * k[2]],
    ]
}

/// The inverse of `m`, or None when it is singular (|det| < 1e-12) or not finite.
pub fn invert3(m: Mat3) -> Option<Mat3> {
    let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    if det.abs() < 1e-12 || !det.is_finite() {
        return None;
    }
    let d = 1.0 / det;
    Some([
        [
            (m[1][1] * m[2][2] - m[1][2] * m[2][1]) * d,
            (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * d,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * d,
        ],
        [
            (m[1][2] * m[2][0] - m[1][0] * m[2][2]) * d,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * d,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * d,
        ],
        [
            (m[1][0] * m[2][1] - m[1][1] * m[2][0]) * d,
            (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * d,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * d,
        ],
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_rotation_and_rodrigues_agree() {
        // A roll about body x by 0.3 rad: the Euler rotation and the rotation vector give the
        // same matrix; the inverse times the matrix is the identity.
        let a = rotation_from_euler([0.3, 0.0, 0.0]);
        let b = rodrigues([0.3, 0.0, 0.0]);
        let r = rotation_from_euler([0.2, -0.4, 1.1]);
        let i = mat_mul(&invert3(r).unwrap(), &r);
        for j in 0..3 {
            for k in 0..3 {
                assert!((a[j][k] - b[j][k]).abs() < 1e-15);
                assert!((i[j][k] - if j == k { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
        // Positive pitch is nose down: body x tilts toward world -z.
        assert!(rotate(&rotation_from_euler([0.0, 0.2, 0.0]), [1.0, 0.0, 0.0])[2] < 0.0);
        assert_eq!(
            euler_from_quat(quat_from_euler([0.1, -0.2, 2.5])).map(|x| (x * 1e12).round()),
            [1e11, -2e11, 2.5e12]
        );
    }
}
