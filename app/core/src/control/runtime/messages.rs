//! What crosses the controller's message interface: requests in (through a queue); snapshots,
//! events and trace samples out. STOP and the sticks do not travel as requests: STOP goes out of
//! band and the sticks through a latest-value slot (see `port`), so that neither can wait behind
//! the other or be dropped. All are `Copy`: sending them allocates nothing.

use nalgebra::{Point3, UnitQuaternion, Vector3};
use thiserror::Error;

use super::TimingStats;
use crate::cell::Proximity;
use crate::control::execution::HardwareError;
pub use crate::control::strategy::Motion;
use crate::robot::{IkError, Joints, Singularity, SingularityReport};

/// The farthest the active OT point may be from the flange (R_A's origin), metres: a tool of a
/// few metres at most, so that the state stays finite and meaningful.
pub const MAX_TOOL_OFFSET_M: f64 = 3.0;

/// A request to the controller.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
// Copy, through a channel of preallocated slots: see `Motion`.
#[allow(clippy::large_enum_variant)]
pub enum Request {
    /// Start a motion, replacing the active one. `id` comes back in its events.
    Motion {
        /// The caller's number for this motion.
        id: u64,
        /// The motion.
        motion: Motion,
    },
    /// The active OT point, in R_A, metres: the point the snapshot and the trace report.
    SetTool {
        /// The point.
        point_in_ra: Vector3<f64>,
    },
    /// The operator's REPRISE: clear the latched protective stop and any fault whose cause is
    /// gone, taking the arm's measured position as the reference. `epoch` names the stop it
    /// resumes from ([`Snapshot::stop_epoch`] as the console last saw it): a REPRISE that names
    /// another epoch (a latch it never saw came since: a STOP, the cell's stop, the lease's, a
    /// fault) changes nothing and is answered [`Event::ResumeOutdated`], so that a stop is never
    /// undone by a resume given before it.
    Resume {
        /// The stop epoch this REPRISE resumes from.
        epoch: u64,
    },
    /// In simulated time: run this many seconds, as fast as possible.
    Advance {
        /// Simulated seconds to run.
        secs: f64,
    },
    /// End the worker.
    Shutdown,
}

/// Which kind of motion is active.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum MotionKind {
    /// None: the arm holds still.
    #[default]
    Idle,
    /// A coincidence.
    Coincide,
    /// A joint move.
    Joints,
    /// Stick coordinations.
    Sticks,
}

/// The state of the last motion asked for.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub enum MotionState {
    /// No motion was asked for yet.
    #[default]
    None,
    /// Under way.
    Running,
    /// Reached its goal.
    Done,
    /// Could not go on.
    Blocked(BlockReason),
    /// Refused at the start.
    Refused(Refusal),
    /// Ended by a stop or replaced by another motion.
    Stopped,
}

/// Why a motion was refused.
#[derive(Debug, Clone, Copy, PartialEq, Error, serde::Serialize, serde::Deserialize)]
pub enum Refusal {
    /// The goal pose has no solution within the joint limits.
    #[error("unreachable: {0}")]
    Unreachable(IkError),
    /// A joint target lies outside the joint's limits.
    #[error(
        "joint {joint} target {angle_deg:.1}° is outside its limits {min_deg:.0}…{max_deg:.0}°"
    )]
    JointTarget {
        /// Joint number, 1 to 6.
        joint: usize,
        /// The target, degrees.
        angle_deg: f64,
        /// Lower limit, degrees.
        min_deg: f64,
        /// Upper limit, degrees.
        max_deg: f64,
    },
    /// A number of the request is not finite, or a speed is outside (0, 100] %.
    #[error("invalid {0}")]
    Invalid(InvalidPart),
    /// The controller is in fault; REPRISE first.
    #[error("the controller is in fault (REPRISE clears it once its cause is gone)")]
    Faulted,
    /// A protective stop is latched; REPRISE first.
    #[error("the arm is held by a protective stop (REPRISE resumes)")]
    Stopped,
    /// Sent under a lease that has ended (control changed hands since): the node's controller
    /// moves only for the console that holds control now.
    #[error("sent by a console that no longer holds control")]
    NotHolder,
}

/// The part of a request that was not valid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error, serde::Serialize, serde::Deserialize)]
pub enum InvalidPart {
    /// The goal of a coincidence.
    #[error("target")]
    Target,
    /// A stick coordination's directions or ranges.
    #[error("stick coordination")]
    StickCoordination,
    /// A joint move's target.
    #[error("joint target")]
    JointTarget,
    /// The speed.
    #[error("speed (must be 1–100 %)")]
    Speed,
}

/// Why a motion stopped short of its goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error, serde::Serialize, serde::Deserialize)]
pub enum BlockReason {
    /// A joint reached its limit.
    #[error("blocked at the limit of joint {0}")]
    JointLimit(usize),
    /// The arm is at a singularity and cannot make progress.
    #[error("blocked at the {} singularity", .0.name())]
    Singularity(Singularity),
    /// No progress for a while, for no reason the controller can name.
    #[error("no progress")]
    NoProgress,
}

/// A condition that stops the arm until it is reset.
#[derive(Debug, Clone, Copy, PartialEq, Error, serde::Serialize, serde::Deserialize)]
pub enum Fault {
    /// The arm is not where the reference is: by more than the stop distance at the tool (the
    /// arm could be inside it while its reference is clear), or by more than 5° on a joint.
    #[error(
        "following error: the tool {error_mm:.1} mm from where it should be ({limit_mm:.0} mm \
         allowed), joint {joint} {error_deg:.2}° behind"
    )]
    FollowingError {
        /// Joint number, 1 to 6: the one whose error moves the tool most.
        joint: usize,
        /// That joint's error, degrees.
        error_deg: f64,
        /// The error at the active OT point, mm.
        #[serde(default)]
        error_mm: f64,
        /// The error allowed at the active OT point, mm.
        #[serde(default)]
        limit_mm: f64,
    },
    /// The hardware reported a failure.
    #[error("hardware: {0}")]
    Hardware(HardwareError),
    /// The controller's code panicked; the arm was stopped.
    #[error("the controller panicked; the arm was stopped")]
    Panicked,
    /// The worker is gone.
    #[error("the controller worker stopped")]
    WorkerGone,
    /// The worker has not been heard from for seconds (the page may be too busy to hear it);
    /// cleared by its next message.
    #[error("the controller worker has not answered for 4 s")]
    WorkerSilent,
    /// The controller node (over the network) has not been heard from for half a second: the
    /// link may be down; cleared by its next state. The node itself stops the arm when it no
    /// longer hears the operator.
    #[error("the controller node has not been heard for 0.5 s (is the link down?)")]
    NodeSilent,
    /// A number inside the controller was not finite; the arm was held.
    #[error("a non-finite number in the {0}; the arm was held")]
    NonFinite(Level),
}

/// Where inside the controller a non-finite number was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error, serde::Serialize, serde::Deserialize)]
pub enum Level {
    /// The encoders' reading.
    #[error("encoder reading")]
    Reading,
    /// The strategy level's setpoint (a twist or joint rates).
    #[error("strategy level's setpoint")]
    Strategy,
    /// The coordination level's joint reference.
    #[error("coordination level's joint reference")]
    Coordination,
    /// The execution level's drive command.
    #[error("execution level's drive command")]
    Execution,
}

/// Something that happened in the controller, in order.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Event {
    /// A motion started.
    Started(u64),
    /// A motion reached its goal.
    Done(u64),
    /// A motion was refused.
    Refused(u64, Refusal),
    /// A motion could not go on.
    Blocked(u64, BlockReason),
    /// A motion was stopped or replaced.
    Stopped(u64),
    /// A fault stopped the arm.
    Faulted(Fault),
    /// The protective stop of this number (see `ControllerPort::stop`) is latched.
    ProtectiveStop(u64),
    /// REPRISE cleared the protective stop and the fault.
    Resumed,
    /// REPRISE could not clear the fault: its cause is still there.
    ResumeRefused(Fault),
    /// REPRISE named stop epoch `named`, but the controller is at `current`: a stop came since
    /// that the console had not seen, and it stands.
    ResumeOutdated {
        /// The epoch the REPRISE named.
        named: u64,
        /// The controller's epoch.
        current: u64,
    },
    /// The active OT point asked for was refused (the one in force stays): this far from the
    /// flange, metres, over [`MAX_TOOL_OFFSET_M`] (`None`: not a number).
    ToolRefused(Option<f64>),
    /// The operator's console holding control fell silent, and the controller's own watch
    /// took a protective stop.
    HolderSilent,
    /// The work cell took a protective stop: this pair came within the stop distance.
    CellStop(Proximity),
}

/// The controller's state, as published after every execution tick.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Snapshot {
    /// Execution ticks since start.
    pub tick: u64,
    /// Controller time since start, seconds.
    pub time_secs: f64,
    /// Joint angles from the encoders, radians.
    pub joints: Joints,
    /// The coordination level's joint reference, radians.
    pub joints_reference: Joints,
    /// The reference's joint rates, rad/s.
    pub joint_rates: Joints,
    /// The wrist point P, R0, metres.
    pub wrist: Point3<f64>,
    /// The active OT point (the last motion's guided point), R0, metres.
    pub tool: Point3<f64>,
    /// The active OT point in R_A, metres.
    pub tool_in_ra: Vector3<f64>,
    /// The attitude of R_A in R0.
    pub rotation: UnitQuaternion<f64>,
    /// Speed of the active OT point, m/s (from the encoders, over one strategy period).
    pub tool_speed_m_s: f64,
    /// The active motion's kind and number.
    pub motion: MotionKind,
    /// The caller's number of the last motion.
    pub motion_id: u64,
    /// What became of the last motion.
    pub motion_state: MotionState,
    /// Distances to the singularities (measured pose).
    pub singularity: SingularityReport,
    /// The inversion was damped during the last strategy period.
    pub damped: bool,
    /// A joint at its limit held the last strategy period's motion back (1 to 6).
    pub limited_by: Option<usize>,
    /// The fault that stopped the arm, if any.
    pub fault: Option<Fault>,
    /// A protective stop is latched: the drives hold until REPRISE.
    pub stopped: bool,
    /// The number of the last out-of-band stop request the controller has taken (0: none): a
    /// port's own count, for its STOP's confirmation.
    pub stop_seq: u64,
    /// The stop epoch: every latch (a STOP, the cell's stop, the lease's, a fault) advances it
    /// by one, and a REPRISE must name the epoch it resumes from.
    #[serde(default)]
    pub stop_epoch: u64,
    /// Controller time when it took that stop, seconds.
    pub stop_time_secs: f64,
    /// Loop timing.
    pub timing: TimingStats,
    /// The nearest pair of the work cell within the influence distance (at the reference).
    pub nearest: Option<Proximity>,
    /// The pair whose distance took the protective stop in force, if the cell took it.
    pub cell_stop: Option<Proximity>,
    /// The share of the asked joint speed the velocity damper left, this strategy period (1:
    /// none cut).
    pub cell_scale: f64,
}

impl Snapshot {
    /// The state of an arm at rest at `joints` (pose `pose`), before the first tick, the active
    /// OT point at `tool_in_ra`.
    #[must_use]
    pub fn at_rest(
        pose: &crate::robot::ArmPose,
        joints: Joints,
        tool_in_ra: Vector3<f64>,
        period_secs: f64,
    ) -> Self {
        Self {
            tick: 0,
            time_secs: 0.0,
            joints,
            joints_reference: joints,
            joint_rates: Joints::zeros(),
            wrist: pose.wrist(),
            tool: pose.point_in_world(&tool_in_ra),
            tool_in_ra,
            rotation: pose.rotation(),
            tool_speed_m_s: 0.0,
            motion: MotionKind::Idle,
            motion_id: 0,
            motion_state: MotionState::None,
            singularity: pose.singularities(),
            damped: false,
            limited_by: None,
            fault: None,
            stopped: false,
            stop_seq: 0,
            stop_epoch: 0,
            stop_time_secs: 0.0,
            timing: TimingStats::new(period_secs),
            nearest: None,
            cell_stop: None,
            cell_scale: 1.0,
        }
    }
}

/// One row of the trajectory trace, at every strategy tick.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TraceSample {
    /// Controller time, seconds.
    pub time_secs: f64,
    /// Joint angles from the encoders, radians.
    pub joints: Joints,
    /// The active OT point, R0, metres.
    pub tool: Point3<f64>,
    /// The attitude of R_A.
    pub rotation: UnitQuaternion<f64>,
}
