//! The stick coordinations (TRADRO, ROTAXE, TRAPLA, ORIENT, MANUEL in modes V and P), combined as
//! the paper's IV.1 describes: a position group and an orientation group of up to three degrees
//! of freedom each, from several commands on several sticks, in a basis that need not be
//! orthonormal. What no stick drives is held still.
//!
//! Each tick the group's coordinates are measured on the coordination level's reference (least
//! squares on the group's directions); a V-mode degree of freedom contributes its stick's speed,
//! a P-mode one a proportional pull toward the coordinate its stick's deflection maps to, and the
//! residual off the group's directions is pulled back to zero (the OT point stays on its line or
//! plane, the attitude about undriven axes stays put). A released V stick thus stops the arm at
//! once instead of letting it catch up on lag. A silent stick (no word for 200 ms) holds its degrees
//! of freedom where they are in both modes; only a zero the operator sends returns a P axis to its
//! start. A command that joins the set keeps the start of the P axes already in it.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix3, Point3, UnitQuaternion, Vector3};

use super::pointing_axes;
use crate::control::coordination::Twist;
use crate::control::sticks::STICKS;
use crate::robot::ArmPose;

/// Which stick axis drives a degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct StickInput {
    /// Stick, 0-based.
    pub stick: usize,
    /// Axis: 0 = x, 1 = y, 2 = z.
    pub axis: usize,
}

/// How a stick's deflection maps to motion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum DofMode {
    /// Deflection → speed along (or about) the direction.
    Velocity,
    /// Deflection → position: −1 is `below` (≤ 0) and +1 is `above` (≥ 0) from the start, in
    /// metres or radians — the reachable range, computed when the command is given.
    Position {
        /// Travel at full negative deflection.
        below: f64,
        /// Travel at full positive deflection.
        above: f64,
    },
}

/// One degree of freedom: a direction (of translation, or an axis of rotation) and its stick.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dof {
    /// Unit direction: in R0, or in R_A when `tool_frame`.
    pub direction: Vector3<f64>,
    /// The direction is in R_A and follows the end effector (MANUEL P); else it is fixed in R0.
    pub tool_frame: bool,
    /// The direction is the elevation axis of the present pointing direction (ORIENT's
    /// elevation: the horizontal axis across Z of R_A, see [`pointing_axes`]), found again at
    /// every tick; `direction` is then that axis when the command was given.
    #[serde(default)]
    pub follows_pointing: bool,
    /// The stick axis that drives it.
    pub input: StickInput,
    /// +1 or −1: the command's sign.
    pub sign: f64,
    /// V or P.
    pub mode: DofMode,
}

impl Dof {
    /// A degree of freedom along (or about) `direction`, fixed in R0, on a stick axis; `range`
    /// (below and above the start, metres or radians) for mode P, `None` for mode V.
    #[must_use]
    pub fn fixed(direction: &Vector3<f64>, input: StickInput, range: Option<(f64, f64)>) -> Self {
        let mode =
            range.map_or(DofMode::Velocity, |(below, above)| DofMode::Position { below, above });
        Self {
            direction: direction.normalize(),
            tool_frame: false,
            follows_pointing: false,
            input,
            sign: 1.0,
            mode,
        }
    }
}

/// The stick coordinations in force.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StickGuidance {
    /// The position group (up to three).
    pub translation: [Option<Dof>; 3],
    /// The orientation group (up to three).
    pub rotation: [Option<Dof>; 3],
    /// The OT point the position group moves, in R_A, metres.
    pub point_in_ra: Vector3<f64>,
    /// The OT point held still when no translation is driven (a rotation's centre), in R_A.
    pub centre_in_ra: Vector3<f64>,
    /// The position group's reference point in R0 (its first command's line or plane passes
    /// through it); `None`: the guided point where the motion starts.
    pub origin: Option<Point3<f64>>,
    /// Speed at full deflection, m/s.
    pub full_speed_m_s: f64,
    /// Turning speed at full deflection, rad/s.
    pub full_turn_rad_s: f64,
}

/// What the stick law remembers from tick to tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StickState {
    origin: Point3<f64>,
    start_coords: [f64; 3],
    hold: UnitQuaternion<f64>,
    previous: UnitQuaternion<f64>,
    angles: [f64; 3],
    centre: Point3<f64>,
}

fn directions(set: &[Option<Dof>; 3], pose: &ArmPose) -> ([Vector3<f64>; 3], usize) {
    let mut out = [Vector3::zeros(); 3];
    let mut n = 0;
    for dof in set.iter().flatten() {
        out[n] = if dof.follows_pointing {
            pointing_axes(&pose.rotation()).1
        } else if dof.tool_frame {
            pose.rotation() * dof.direction
        } else {
            dof.direction
        };
        n += 1;
    }
    (out, n)
}

/// The turn rate about the elevation axis held short of the poles: the pointing direction's
/// elevation ends at straight up and straight down, where it approaches them on the
/// proportional law instead of turning through (past a pole the axis would turn over, and the
/// stick's sign with it).
fn short_of_the_poles(rate: f64, pose: &ArmPose, gain_per_s: f64) -> f64 {
    let elevation = (pose.rotation() * Vector3::z()).z.clamp(-1.0, 1.0).asin();
    let up = gain_per_s * (FRAC_PI_2 - elevation);
    let down = gain_per_s * (FRAC_PI_2 + elevation);
    rate.clamp(-down, up)
}

/// Least-squares coordinates of `v` on the first `n` directions, and the residual off them.
fn decompose(dirs: &[Vector3<f64>; 3], n: usize, v: &Vector3<f64>) -> ([f64; 3], Vector3<f64>) {
    let mut coords = [0.0; 3];
    if n == 0 {
        return (coords, *v);
    }
    let mut gram = Matrix3::identity();
    let mut rhs = Vector3::zeros();
    for i in 0..n {
        for j in 0..n {
            gram[(i, j)] = dirs[i].dot(&dirs[j]);
        }
        rhs[i] = dirs[i].dot(v);
    }
    let solved = gram.try_inverse().map_or_else(Vector3::zeros, |inv| inv * rhs);
    let mut along = Vector3::zeros();
    for i in 0..n {
        coords[i] = solved[i];
        along += dirs[i] * solved[i];
    }
    (coords, v - along)
}

impl StickGuidance {
    /// Starts the coordinations from the reference pose.
    #[must_use]
    pub fn start(&self, pose: &ArmPose) -> StickState {
        let point = pose.point_in_world(&self.point_in_ra);
        let origin = self.origin.unwrap_or(point);
        let (dirs, n) = directions(&self.translation, pose);
        let (start_coords, _) = decompose(&dirs, n, &(point - origin));
        StickState {
            origin,
            start_coords,
            hold: pose.rotation(),
            previous: pose.rotation(),
            angles: [0.0; 3],
            centre: pose.point_in_world(&self.centre_in_ra),
        }
    }

    /// Starts the coordinations from the reference pose, replacing `old` (the set in force and
    /// its state): every P degree of freedom that was already in force keeps its start, so that
    /// the stick's deflection still maps to the same place.
    #[must_use]
    pub fn start_after(&self, pose: &ArmPose, old: &Self, old_state: &StickState) -> StickState {
        let mut state = self.start(pose);
        let same = |a: &Dof, b: &Dof| {
            a.input == b.input
                && a.tool_frame == b.tool_frame
                && a.follows_pointing == b.follows_pointing
                && a.mode == b.mode
                && (a.follows_pointing
                    || (a.direction * a.sign - b.direction * b.sign).norm() < 1e-9)
        };
        // Where the old P axes stand off their starts, measured now in the old basis.
        let point = pose.point_in_world(&old.point_in_ra);
        let (old_dirs, old_n) = directions(&old.translation, pose);
        let (old_coords, _) = decompose(&old_dirs, old_n, &(point - old_state.origin));
        let point = pose.point_in_world(&self.point_in_ra);
        let (dirs, n) = directions(&self.translation, pose);
        let (coords, _) = decompose(&dirs, n, &(point - state.origin));
        for (i, dof) in self.translation.iter().flatten().enumerate() {
            if !matches!(dof.mode, DofMode::Position { .. }) {
                continue;
            }
            if let Some(j) = old.translation.iter().flatten().position(|o| same(o, dof)) {
                state.start_coords[i] = coords[i] + old_state.start_coords[j] - old_coords[j];
            }
        }
        for (i, dof) in self.rotation.iter().flatten().enumerate() {
            if let Some(j) = old.rotation.iter().flatten().position(|o| same(o, dof)) {
                state.angles[i] = old_state.angles[j];
            }
        }
        state
    }

    /// The point whose velocity the twist gives, in R_A: the moved point, or the held centre.
    #[must_use]
    pub fn guided_point(&self) -> Vector3<f64> {
        if self.translation.iter().any(Option::is_some) {
            self.point_in_ra
        } else {
            self.centre_in_ra
        }
    }

    /// One tick: the twist (linear part of [`Self::guided_point`]) for the sticks' deflections.
    #[must_use]
    pub fn twist(
        &self,
        state: &mut StickState,
        pose: &ArmPose,
        sticks: &[Option<[f64; 3]>; STICKS],
        gain_per_s: f64,
    ) -> Twist {
        // `None`: the stick is silent, and its degree of freedom holds where it is.
        let deflection = |dof: &Dof| {
            sticks
                .get(dof.input.stick)
                .copied()
                .flatten()
                .map(|s| s[dof.input.axis.min(2)] * dof.sign)
        };
        let travel = |dof: &Dof, s: f64| match dof.mode {
            DofMode::Velocity => 0.0,
            DofMode::Position { below, above } => {
                if s >= 0.0 {
                    s * above
                } else {
                    -s * below
                }
            }
        };

        // Position group.
        let (dirs, n) = directions(&self.translation, pose);
        let linear = if n == 0 {
            (state.centre - pose.point_in_world(&self.centre_in_ra)) * gain_per_s
        } else {
            let point = pose.point_in_world(&self.point_in_ra);
            if self.translation.iter().flatten().any(|d| d.tool_frame) {
                // The directions move with the tool: nothing to hold across them.
                state.origin = point;
                state.start_coords = [0.0; 3];
            }
            let (coords, residual) = decompose(&dirs, n, &(point - state.origin));
            let mut v = -residual * gain_per_s;
            for (i, dof) in self.translation.iter().flatten().enumerate() {
                let rate = match (dof.mode, deflection(dof)) {
                    (_, None) => 0.0,
                    (DofMode::Velocity, Some(s)) => s * self.full_speed_m_s,
                    (DofMode::Position { .. }, Some(s)) => {
                        gain_per_s * (state.start_coords[i] + travel(dof, s) - coords[i])
                    }
                };
                v += dirs[i] * rate;
            }
            v
        };

        // Orientation group.
        let (axes, m) = directions(&self.rotation, pose);
        let turned = (pose.rotation() * state.previous.inverse()).scaled_axis();
        let (turned_coords, _) = decompose(&axes, m, &turned);
        for (angle, turned) in state.angles.iter_mut().zip(turned_coords).take(m) {
            *angle += turned;
        }
        state.previous = pose.rotation();
        let error = (state.hold * pose.rotation().inverse()).scaled_axis();
        let (_, residual) = decompose(&axes, m, &error);
        // Forget the error along the driven axes: hold only what no stick drives.
        state.hold = UnitQuaternion::from_scaled_axis(residual) * pose.rotation();
        let mut angular = residual * gain_per_s;
        for (i, dof) in self.rotation.iter().flatten().enumerate() {
            let rate = match (dof.mode, deflection(dof)) {
                (_, None) => 0.0,
                (DofMode::Velocity, Some(s)) => s * self.full_turn_rad_s,
                (DofMode::Position { .. }, Some(s)) => {
                    gain_per_s * (travel(dof, s) - state.angles[i])
                }
            };
            let rate = if dof.follows_pointing {
                short_of_the_poles(rate, pose, gain_per_s)
            } else {
                rate
            };
            angular += axes[i] * rate;
        }
        Twist { linear, angular }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_elevation_stops_short_of_the_poles() {
        let model = crate::robot::ArmModel::rv80().expect("the shipped robot data loads");
        // At home the tool points straight down: no lower, and up at the stick's rate.
        let home = model.forward(&model.home);
        assert!(short_of_the_poles(-1.0, &home, 5.0).abs() < 1e-6);
        assert!((short_of_the_poles(1.0, &home, 5.0) - 1.0).abs() < 1e-12);
        // Tilted 60° up from straight down (elevation −30°), the way down is short: 5·60°.
        let mut q = model.home;
        q[4] -= 60f64.to_radians();
        let tilted = model.forward(&q);
        let down = short_of_the_poles(-10.0, &tilted, 5.0);
        assert!((down + 5.0 * 60f64.to_radians()).abs() < 1e-9, "{down}");
    }

    #[test]
    fn decomposition_in_a_skew_basis() {
        let dirs = [Vector3::x(), Vector3::new(1.0, 1.0, 0.0).normalize(), Vector3::zeros()];
        let v = Vector3::new(2.0, 1.0, 0.5);
        let (c, r) = decompose(&dirs, 2, &v);
        let back = dirs[0] * c[0] + dirs[1] * c[1];
        assert!((back + r - v).norm() < 1e-12);
        assert!((r - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-12);
    }
}
