//! One strategy tick of an automatic motion: the setpoint for the coordination level, whether the
//! goal is reached (on the reference and on the encoders), and the remaining error that the stall
//! watch follows.

use super::{
    CoincideGoal, Envelope, JointGoal, Ramp, StickGuidance, StickState, coincidence_errors,
    coincidence_twist, joint_rates,
};
use crate::control::coordination::{Setpoint, Twist};
use crate::control::sticks::STICKS;
use crate::robot::{ArmModel, ArmPose, Joints};

/// An automatic motion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
// Motions are Copy and cross a channel of preallocated slots: boxing the large variant would
// allocate on every request.
#[allow(clippy::large_enum_variant)]
pub enum Motion {
    /// Bring an OT point onto a point and R_A onto an attitude (COINCI).
    Coincide(CoincideGoal),
    /// Move the joints, all arriving together (ARTIC).
    Joints(JointGoal),
    /// Follow the sticks (the coordinations in modes V and P).
    Sticks(StickGuidance),
}

/// When an automatic motion is done, and the gain of its proportional law.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerances {
    /// Gain k of the proportional laws, 1/s.
    pub gain_per_s: f64,
    /// Distance, metres.
    pub position_m: f64,
    /// Angle, radians.
    pub angle_rad: f64,
    /// Every joint, radians.
    pub joint_rad: f64,
}

/// Where the arm is: the coordination level's reference and the encoders.
#[derive(Debug, Clone, Copy)]
pub struct ArmState<'a> {
    /// The reference's joints.
    pub q_reference: &'a Joints,
    /// The reference's pose.
    pub reference: &'a ArmPose,
    /// The encoders' joints.
    pub q_measured: &'a Joints,
    /// The encoders' pose.
    pub measured: &'a ArmPose,
}

/// What one strategy tick decides.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Guidance {
    /// The goal is reached, on the reference and on the encoders.
    pub done: bool,
    /// The remaining error (metres, radians counted at 0.1 m), for the stall watch.
    pub error: f64,
    /// The setpoint for the next period.
    pub setpoint: Setpoint,
}

/// The share of the stick speed cap the reference may use: the arm's servo transients overshoot
/// the reference by a few percent, and the cap (ISO 10218-1's 250 mm/s) must hold for the arm.
pub const STICK_CAP_MARGIN: f64 = 0.9;

/// One strategy tick of the stick coordinations: never done; the whole twist is scaled so that
/// the active OT point (`tool_in_ra`) stays within the stick speed cap.
#[allow(clippy::too_many_arguments)] // the strategy tick's inputs, each a different thing
#[must_use]
pub fn guide_sticks(
    guidance: &StickGuidance,
    state: &mut StickState,
    model: &ArmModel,
    reference: &ArmPose,
    tool_in_ra: &nalgebra::Vector3<f64>,
    sticks: &[Option<[f64; 3]>; STICKS],
    ramp: &mut Ramp,
    tol: &Tolerances,
    period_secs: f64,
) -> Guidance {
    let twist = guidance.twist(state, reference, sticks, tol.gain_per_s);
    let guided = guidance.guided_point();
    let lever = reference.point_in_world(tool_in_ra) - reference.point_in_world(&guided);
    let tool_speed = (twist.linear + twist.angular.cross(&lever)).norm();
    let m = &model.motion;
    let envelopes = [
        Envelope { max_speed: m.stick_speed_m_s * STICK_CAP_MARGIN, accel: m.accel_m_s2 },
        Envelope { max_speed: m.max_turn_rad_s, accel: m.turn_accel_rad_s2 },
    ];
    let scale = ramp.scale(
        [tool_speed, twist.angular.norm()],
        [f64::INFINITY, f64::INFINITY],
        envelopes,
        tol.gain_per_s,
        period_secs,
    );
    let twist = Twist { linear: twist.linear * scale, angular: twist.angular * scale };
    Guidance { done: false, error: 0.0, setpoint: Setpoint::Twist { twist, point_in_ra: guided } }
}

/// One strategy tick of an automatic motion (`Motion::Sticks` holds the arm: use
/// [`guide_sticks`]) over `period_secs`.
#[must_use]
pub fn guide(
    motion: &Motion,
    model: &ArmModel,
    arm: &ArmState<'_>,
    ramp: &mut Ramp,
    tol: &Tolerances,
    period_secs: f64,
) -> Guidance {
    match motion {
        Motion::Coincide(goal) => {
            let (ep, eo) = coincidence_errors(goal, arm.reference);
            let (mp, mo) = coincidence_errors(goal, arm.measured);
            let within = |p: f64, o: f64| p < tol.position_m && o < tol.angle_rad;
            // The reference must be well inside the tolerance: the arm settles onto it after.
            let done = within(mp.norm(), mo.norm()) && within(2.0 * ep.norm(), 2.0 * eo.norm());
            let twist = coincidence_twist(goal, arm.reference, tol.gain_per_s);
            let m = &model.motion;
            let envelopes = [
                Envelope { max_speed: m.max_speed_m_s * goal.speed_fraction, accel: m.accel_m_s2 },
                Envelope {
                    max_speed: m.max_turn_rad_s * goal.speed_fraction,
                    accel: m.turn_accel_rad_s2,
                },
            ];
            let scale = ramp.scale(
                [twist.linear.norm(), twist.angular.norm()],
                [ep.norm(), eo.norm()],
                envelopes,
                tol.gain_per_s,
                period_secs,
            );
            let twist = Twist { linear: twist.linear * scale, angular: twist.angular * scale };
            Guidance {
                done,
                error: mp.norm() + 0.1 * mo.norm(),
                setpoint: Setpoint::Twist { twist, point_in_ra: goal.point_in_ra },
            }
        }
        Motion::Joints(goal) => {
            let done = (goal.q - arm.q_measured).amax() < tol.joint_rad
                && (goal.q - arm.q_reference).amax() < tol.joint_rad;
            let rates = joint_rates(goal, arm.q_reference, tol.gain_per_s);
            // Normalised to each joint's speed limit, so that one scale keeps them in step.
            let limits = model.speed_limits();
            let normalised = rates.component_div(&limits).amax();
            let remaining = (goal.q - arm.q_reference).component_div(&limits).amax();
            let accel = model.servo.accel_rad_s2.component_div(&limits).min() * 0.8;
            let env = Envelope { max_speed: goal.speed_fraction, accel };
            let scale = ramp.scale(
                [normalised, 0.0],
                [remaining, 0.0],
                [env, env],
                tol.gain_per_s,
                period_secs,
            );
            Guidance {
                done,
                error: (goal.q - arm.q_measured).amax(),
                setpoint: Setpoint::JointRates(rates * scale),
            }
        }
        Motion::Sticks(_) => Guidance { done: false, error: 0.0, setpoint: Setpoint::Hold },
    }
}
