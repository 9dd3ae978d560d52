//! The pieces of the closed form's arithmetic: an arm solution (q₁, q₂, q₃) and what it carries
//! so that each angle's sine and cosine is computed once, the rotation about an axis from them
//! (bit for bit nalgebra's), the angle helpers, and the gathering of a branch's aliases that the
//! offset wrist's closed form and the search share.

use nalgebra::{Matrix3, Rotation3, Unit, Vector2, Vector3};

use crate::robot::Joints;
use crate::robot::inverse::IkSolution;
use crate::robot::turns::{Aliases, Miss};

use super::SAME_SOLUTION;

/// One arm solution (q₁, q₂, q₃), with the sine and cosine of q₃ and the rotations by q₂ and q₃
/// about their axes: q₁ and the rotations are there once `ready`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Arm {
    pub(super) q1: f64,
    pub(super) q2: f64,
    pub(super) q3: f64,
    pub(super) s3: f64,
    pub(super) c3: f64,
    pub(super) r2: Rotation3<f64>,
    pub(super) r3: Rotation3<f64>,
    pub(super) ready: bool,
}

impl Default for Arm {
    fn default() -> Self {
        let r = Rotation3::identity();
        Self { q1: 0.0, q2: 0.0, q3: 0.0, s3: 0.0, c3: 1.0, r2: r, r3: r, ready: false }
    }
}

/// Up to four arm solutions, and the target of the wrist point from axis 1's point.
#[derive(Debug, Default)]
pub(super) struct Arms {
    pub(super) items: [Arm; 4],
    pub(super) len: usize,
    pub(super) rel: Vector3<f64>,
}

impl Arms {
    pub(super) fn push(&mut self, arm: Arm) {
        if self.len < 4 {
            self.items[self.len] = arm;
            self.len += 1;
        }
    }

    pub(super) fn as_slice(&self) -> &[Arm] {
        &self.items[..self.len]
    }
}

/// `Rotation3::from_axis_angle(axis, angle)` with `angle.sin_cos()` given as (`s`, `c`): the same
/// matrix, bit for bit (nalgebra's formula, and the identity for a zero angle).
#[allow(clippy::float_cmp)] // nalgebra's own test: an exact zero gives the identity
pub(super) fn axis_rotation(
    axis: &Unit<Vector3<f64>>,
    angle: f64,
    s: f64,
    c: f64,
) -> Rotation3<f64> {
    if angle == 0.0 {
        return Rotation3::identity();
    }
    let (ux, uy, uz) = (axis[0], axis[1], axis[2]);
    let (sqx, sqy, sqz) = (ux * ux, uy * uy, uz * uz);
    let one_m_cos = 1.0 - c;
    Rotation3::from_matrix_unchecked(Matrix3::new(
        sqx + (1.0 - sqx) * c,
        ux * uy * one_m_cos - uz * s,
        ux * uz * one_m_cos + uy * s,
        ux * uy * one_m_cos + uz * s,
        sqy + (1.0 - sqy) * c,
        uy * uz * one_m_cos - ux * s,
        ux * uz * one_m_cos - uy * s,
        uy * uz * one_m_cos + ux * s,
        sqz + (1.0 - sqz) * c,
    ))
}

pub(super) fn angle_2d(v: &Vector2<f64>) -> f64 {
    v.y.atan2(v.x)
}

/// Whether two joint vectors are the same modulo whole turns of each joint.
pub(super) fn same_branch(a: &Joints, b: &Joints) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| wrap(x - y).abs() < SAME_SOLUTION)
}

/// Adds the aliases of a new branch `raw` within `limits` to `out`, or, when none fits, keeps its
/// miss in `nearest_miss` if it misses by less than the one kept; a branch already in `branches`
/// (modulo whole turns) is skipped, a new one added there.
pub(super) fn gather(
    raw: &Joints,
    limits: &[(f64, f64); 6],
    branches: &mut Vec<Joints>,
    out: &mut Vec<IkSolution>,
    nearest_miss: &mut Option<Miss>,
) {
    if branches.iter().any(|known| same_branch(known, raw)) {
        return;
    }
    branches.push(*raw);
    match Aliases::within(raw, limits) {
        Ok(aliases) => aliases.push_into(out),
        Err((excess, err)) => {
            if nearest_miss.is_none_or(|(best, _)| excess < best) {
                *nearest_miss = Some((excess, err));
            }
        }
    }
}

/// Wraps an angle into (−π, π].
pub(super) fn wrap(angle: f64) -> f64 {
    use std::f64::consts::TAU;
    // `rem_euclid` (an `fmod` call) for |angle| < 2π, exactly: below 2π the remainder is the angle
    // itself or the angle less one turn, and that subtraction is exact (Sterbenz).
    let r = if angle.abs() < TAU {
        angle
    } else if angle.abs() < 2.0 * TAU {
        angle - TAU.copysign(angle)
    } else {
        angle % TAU
    };
    let a = if r < 0.0 { r + TAU } else { r };
    if a > std::f64::consts::PI { a - std::f64::consts::TAU } else { a }
}

/// Some unit vector perpendicular to `w`.
pub(super) fn perpendicular(w: &Unit<Vector3<f64>>) -> Vector3<f64> {
    let helper = if w.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    w.cross(&helper).normalize()
}
