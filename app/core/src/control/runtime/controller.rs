//! The controller: one `tick` per execution period reads the encoders, runs the strategy level
//! every strategy period, advances the coordination level's reference, runs the joint servos and
//! writes the drives. The tick allocates nothing and takes no lock. The latched protective stop,
//! REPRISE and the checks that no number inside is other than finite live in `latch`.

mod cell_guard;
mod latch;

use nalgebra::Point3;

use super::admission::admit;
use super::{
    BlockReason, ConfigError, ControllerConfig, Event, Fault, Motion, MotionKind, MotionState,
    Request, Snapshot, TimingStats, TraceSample,
};
use crate::control::coordination::{Coordination, CoordinationReport, Setpoint};
use crate::control::execution::{
    FOLLOWING_ERROR_LIMIT_RAD, JointCommand, JointHardware, JointReading, JointServo,
};
use crate::control::sticks::Sticks;
use crate::control::strategy::{
    ArmState, Guidance, Ramp, StallWatch, StickState, Tolerances, guide, guide_sticks,
};
use crate::robot::{ArmModel, IkSolver, Joints};

/// Events a tick can hold before the runtime drains them.
const EVENT_CAPACITY: usize = 64;

/// The active motion.
#[derive(Debug, Clone, Copy)]
struct Active {
    id: u64,
    motion: Motion,
    stall: StallWatch,
    /// The stick law's memory, for `Motion::Sticks`.
    sticks: Option<StickState>,
}

/// The three levels over one arm's hardware.
pub struct Controller<H: JointHardware> {
    model: ArmModel,
    config: ControllerConfig,
    ticks_per_strategy: u64,
    ik: Option<IkSolver>,
    hardware: H,
    coordination: Coordination,
    servo: JointServo,
    ramp: Ramp,
    active: Option<Active>,
    period_report: CoordinationReport,
    events: Vec<Event>,
    sticks: Sticks,
    snapshot: Snapshot,
    previous_tool: Point3<f64>,
    /// The work cell kept out of, once one is set.
    cell: Option<cell_guard::CellGuard>,
}

impl<H: JointHardware> Controller<H> {
    /// A controller for `model` over `hardware`, whose present position becomes the reference.
    ///
    /// # Errors
    /// [`ConfigError`] for a configuration it cannot run.
    pub fn new(
        model: ArmModel,
        config: ControllerConfig,
        mut hardware: H,
    ) -> Result<Self, ConfigError> {
        let ticks_per_strategy = config.ticks_per_strategy()?;
        let reading = hardware
            .read()
            .unwrap_or(JointReading { position: model.home, velocity: Joints::zeros() });
        let coordination = Coordination::new(
            &model,
            reading.position,
            config.substep_secs,
            config.strategy_period_secs,
            config.inversion,
        );
        let pose = model.forward(&reading.position);
        let tool_in_ra = model.gripper_centre_in_ra;
        let tool = pose.point_in_world(&tool_in_ra);
        let snapshot =
            Snapshot::at_rest(&pose, reading.position, tool_in_ra, config.execution_period_secs);
        Ok(Self {
            ik: IkSolver::new(&model).ok(),
            servo: JointServo::new(&model),
            model,
            config,
            ticks_per_strategy,
            hardware,
            coordination,
            ramp: Ramp::default(),
            active: None,
            period_report: CoordinationReport::default(),
            events: Vec::with_capacity(EVENT_CAPACITY),
            sticks: Sticks::default(),
            snapshot,
            previous_tool: tool,
            cell: None,
        })
    }

    /// The arm model.
    #[must_use]
    pub fn model(&self) -> &ArmModel {
        &self.model
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The hardware (for a simulation's true state).
    #[must_use]
    pub fn hardware(&self) -> &H {
        &self.hardware
    }

    /// The latest state.
    #[must_use]
    pub fn snapshot(&self) -> Snapshot {
        self.snapshot
    }

    /// Sets the timing statistics the runtime measured.
    pub fn set_timing(&mut self, timing: TimingStats) {
        self.snapshot.timing = timing;
    }

    /// Takes the events since the last call.
    pub fn drain_events(&mut self) -> std::vec::Drain<'_, Event> {
        self.events.drain(..)
    }

    /// Handles a request (`Advance` and `Shutdown` belong to the runtime and are ignored here).
    pub fn handle(&mut self, request: &Request) {
        match *request {
            Request::Motion { id, motion } => self.start(id, &motion),
            Request::SetTool { point_in_ra } => {
                if point_in_ra.iter().all(|v| v.is_finite()) {
                    self.snapshot.tool_in_ra = point_in_ra;
                }
            }
            Request::Resume { after_stop } => self.resume(after_stop),
            Request::Advance { .. } | Request::Shutdown => {}
        }
    }

    /// Records a stick's sample, stamped with the controller's time (the runtime reads it from
    /// the port's latest-value slot).
    pub fn record_stick(&mut self, stick: usize, sample: crate::control::sticks::StickSample) {
        self.sticks.record(stick, sample, self.snapshot.time_secs);
    }

    fn push(&mut self, event: Event) {
        if self.events.len() < EVENT_CAPACITY {
            self.events.push(event);
        }
    }

    fn start(&mut self, id: u64, motion: &Motion) {
        if self.snapshot.fault.is_some() {
            return self.refuse(id, super::Refusal::Faulted);
        }
        if self.snapshot.stopped {
            return self.refuse(id, super::Refusal::Stopped);
        }
        if let Err(refusal) = admit(&self.model, self.ik.as_ref(), motion) {
            return self.refuse(id, refusal);
        }
        let old = self.active.take();
        if let Some(old) = old {
            self.push(Event::Stopped(old.id));
        }
        let sticks = match motion {
            Motion::Sticks(g) => {
                let pose = self.model.forward(&self.coordination.reference());
                Some(match old {
                    Some(Active { motion: Motion::Sticks(o), sticks: Some(state), .. }) => {
                        g.start_after(&pose, &o, &state)
                    }
                    _ => g.start(&pose),
                })
            }
            _ => None,
        };
        self.snapshot.motion_id = id;
        let stall = StallWatch::new(self.snapshot.time_secs);
        self.active = Some(Active { id, motion: *motion, stall, sticks });
        self.snapshot.motion_state = MotionState::Running;
        self.snapshot.motion = match motion {
            Motion::Coincide(_) => MotionKind::Coincide,
            Motion::Joints(_) => MotionKind::Joints,
            Motion::Sticks(_) => MotionKind::Sticks,
        };
        self.push(Event::Started(id));
    }

    fn refuse(&mut self, id: u64, refusal: super::Refusal) {
        // The motion under way, if any, goes on: its number and state stay in the snapshot.
        if self.active.is_none() {
            self.snapshot.motion_id = id;
            self.snapshot.motion_state = MotionState::Refused(refusal);
        }
        self.push(Event::Refused(id, refusal));
    }

    fn end_motion(&mut self) {
        self.active = None;
        self.coordination.set_point_cap(None);
        self.coordination.set_setpoint(Setpoint::Hold);
        self.ramp.reset();
        self.snapshot.motion = MotionKind::Idle;
    }

    /// Stops the drives and records a fault; the arm holds until [`Request::Resume`].
    pub fn fault(&mut self, fault: Fault) {
        // Best effort: a failed write leaves nothing better to do than to report.
        let _ = self.hardware.write(&JointCommand { velocity: Joints::zeros() });
        if let Some(old) = self.active.take() {
            self.push(Event::Stopped(old.id));
            self.snapshot.motion_state = MotionState::Stopped;
        }
        self.end_motion();
        if self.snapshot.fault.is_none() {
            self.snapshot.fault = Some(fault);
            self.push(Event::Faulted(fault));
        }
    }

    /// One execution period. Returns a trace sample on strategy ticks.
    pub fn tick(&mut self) -> Option<TraceSample> {
        let dt = self.config.execution_period_secs;
        let reading = match self.hardware.read() {
            Ok(reading) if latch::finite_reading(&reading) => reading,
            Ok(_) => {
                self.non_finite(super::Level::Reading);
                let _ = self.hardware.write(&JointCommand { velocity: Joints::zeros() });
                self.hardware.elapse(dt);
                self.advance_clock(dt);
                return None;
            }
            Err(error) => {
                self.fault(Fault::Hardware(error));
                self.hardware.elapse(dt);
                self.advance_clock(dt);
                return None;
            }
        };
        self.snapshot.joints = reading.position;
        let mut trace = None;
        if self.snapshot.fault.is_none() {
            if self.snapshot.tick.is_multiple_of(self.ticks_per_strategy) {
                self.strategy_tick(&reading);
                trace = Some(TraceSample {
                    time_secs: self.snapshot.time_secs,
                    joints: reading.position,
                    tool: self.snapshot.tool,
                    rotation: self.snapshot.rotation,
                });
            }
            self.execution_tick(&reading, dt);
        } else {
            let _ = self.hardware.write(&JointCommand { velocity: Joints::zeros() });
        }
        self.hardware.elapse(dt);
        self.advance_clock(dt);
        trace
    }

    fn advance_clock(&mut self, dt: f64) {
        self.snapshot.tick += 1;
        self.snapshot.time_secs = self.snapshot.tick as f64 * dt;
    }

    fn execution_tick(&mut self, reading: &JointReading, dt: f64) {
        // The drives hold the command over the coming period: feed forward the reference's mean
        // rate over that period, and correct the error of the present instant.
        let present = self.coordination.reference();
        let report = self.coordination.advance(&self.model, dt);
        self.period_report.damped |= report.damped;
        if let Some(guard) = self.cell.as_mut() {
            guard.scale = guard.scale.min(report.cell_scale);
        }
        if report.limited_by.is_some() {
            self.period_report.limited_by = report.limited_by;
        }
        let reference = self.coordination.reference();
        let rate = self.coordination.rate();
        if !latch::finite(&reference) || !latch::finite(&rate) {
            return self.non_finite(super::Level::Coordination);
        }
        let mean_rate = (reference - present) / dt;
        let out = self.servo.update(&present, &mean_rate, reading, dt);
        if !latch::finite(&out.command.velocity) {
            return self.non_finite(super::Level::Execution);
        }
        let (joint, error) = out.worst_error;
        if error > FOLLOWING_ERROR_LIMIT_RAD {
            let error_deg = error.to_degrees();
            return self.fault(Fault::FollowingError { joint: joint + 1, error_deg });
        }
        if let Err(e) = self.hardware.write(&out.command) {
            return self.fault(Fault::Hardware(e));
        }
        self.snapshot.joints_reference = reference;
        self.snapshot.joint_rates = rate;
    }

    fn strategy_tick(&mut self, reading: &JointReading) {
        let period = self.config.strategy_period_secs;
        let measured = self.model.forward(&reading.position);
        let tool = measured.point_in_world(&self.snapshot.tool_in_ra);
        let s = &mut self.snapshot;
        s.joints = reading.position;
        s.wrist = measured.wrist();
        s.rotation = measured.rotation();
        s.tool_speed_m_s = (tool - self.previous_tool).norm() / period;
        s.tool = tool;
        s.singularity = measured.singularities();
        s.damped = self.period_report.damped;
        s.limited_by = self.period_report.limited_by.map(|j| j + 1);
        let limited_by = s.limited_by;
        self.previous_tool = tool;
        self.period_report = CoordinationReport::default();
        self.guard_cell();

        let Some(mut active) = self.active else {
            return;
        };
        let q_reference = self.coordination.reference();
        let reference = self.model.forward(&q_reference);
        let now = self.snapshot.time_secs;
        let cfg = &self.config;
        let tolerances = Tolerances {
            gain_per_s: cfg.gain_per_s,
            position_m: cfg.position_tolerance_m,
            angle_rad: cfg.angle_tolerance_rad,
            joint_rad: cfg.joint_tolerance_rad,
        };
        let arm = ArmState {
            q_reference: &q_reference,
            reference: &reference,
            q_measured: &reading.position,
            measured: &measured,
        };
        let Guidance { done, error, setpoint } = match (&active.motion, active.sticks.as_mut()) {
            (Motion::Sticks(g), Some(state)) => guide_sticks(
                g,
                state,
                &self.model,
                &reference,
                &self.snapshot.tool_in_ra,
                &self.sticks.values(now),
                &mut self.ramp,
                &tolerances,
                period,
            ),
            (motion, _) => guide(motion, &self.model, &arm, &mut self.ramp, &tolerances, period),
        };
        if done {
            self.push(Event::Done(active.id));
            self.snapshot.motion_state = MotionState::Done;
            return self.end_motion();
        }
        if active.sticks.is_none() && active.stall.stalled(error, now) {
            let reason = match (limited_by, self.snapshot.singularity.near) {
                (Some(joint), _) => BlockReason::JointLimit(joint),
                (None, Some(singularity)) => BlockReason::Singularity(singularity),
                (None, None) => BlockReason::NoProgress,
            };
            self.push(Event::Blocked(active.id, reason));
            self.snapshot.motion_state = MotionState::Blocked(reason);
            return self.end_motion();
        }
        if !latch::finite_setpoint(&setpoint) {
            return self.non_finite(super::Level::Strategy);
        }
        // In the stick modes the cap holds for the active OT point as the joints move it, even
        // where the damped inversion turns the end effector otherwise than asked.
        let cap = active.sticks.is_some().then(|| {
            let cap =
                self.model.motion.stick_speed_m_s * crate::control::strategy::STICK_CAP_MARGIN;
            (self.snapshot.tool_in_ra, cap)
        });
        self.coordination.set_point_cap(cap);
        self.active = Some(active);
        self.coordination.set_setpoint(setpoint);
    }
}
