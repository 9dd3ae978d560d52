//! The controller: one `tick` per execution period reads the encoders, runs the strategy level
//! every strategy period, advances the coordination level's reference, runs the joint servos and
//! writes the drives. The tick allocates nothing and takes no lock. The latched protective stop,
//! REPRISE and the checks that no number inside is other than finite live in `latch`; the
//! requests (under which lease they count, a motion started or refused) in `requests`; the work
//! cell in `cell_guard`; the following error's limits in `following`.

mod cell_guard;
mod following;
mod latch;
mod requests;

use nalgebra::Point3;

use super::{
    BlockReason, ConfigError, ControllerConfig, Event, Fault, Motion, MotionState, Snapshot,
    TimingStats, TraceSample,
};
use crate::control::coordination::{Coordination, CoordinationReport};
use crate::control::execution::{JointCommand, JointHardware, JointReading, JointServo};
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
    /// The lease generation it was asked under (see [`Controller::set_authority`]).
    generation: u64,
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
    ik: IkSolver,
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
    /// The work cell kept out of: the floor alone until a cell is set.
    cell: cell_guard::CellGuard,
    /// The lease generation whose requests count (0 for a console's own controller).
    authority: u64,
    /// The time of the last reading, on the hardware's clock, and how many readings in a row
    /// came with a time that did not move on.
    last_reading_secs: f64,
    stale_readings: u32,
}

/// Readings in a row that may come with a time that does not move on before the drives count
/// as no longer answering (15 ms); meanwhile each such tick holds: the drives are told zero
/// velocity and the reference does not move on, so nothing is driven from an old reading.
const STALE_READINGS: u32 = 3;

impl<H: JointHardware> Controller<H> {
    /// A controller for `model` over `hardware`, whose measured position becomes the
    /// reference; it guards the floor from its first tick (SPEC §7), until a cell is set.
    ///
    /// # Errors
    /// [`ConfigError`] for a configuration it cannot run, or encoders that cannot be read: it
    /// never starts from a pose it assumes (the servo would drive the arm toward it).
    pub fn new(
        model: ArmModel,
        config: ControllerConfig,
        mut hardware: H,
    ) -> Result<Self, ConfigError> {
        let ticks_per_strategy = config.ticks_per_strategy()?;
        let reading = hardware.read().map_err(ConfigError::NoReading)?;
        if !latch::finite_reading(&reading) {
            return Err(ConfigError::NonFiniteReading);
        }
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
        let cell = cell_guard::CellGuard::floor_only(&model);
        Ok(Self {
            ik: IkSolver::new(&model),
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
            cell,
            authority: 0,
            // The first tick's reading may be the one read here: no time has passed yet.
            last_reading_secs: f64::NEG_INFINITY,
            stale_readings: 0,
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
            // A new latch: the epoch moves (a fault that persists does not move it again).
            self.snapshot.fault = Some(fault);
            self.snapshot.stop_epoch += 1;
            self.snapshot.stop_time_secs = self.snapshot.time_secs;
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
        if reading.time_secs > self.last_reading_secs {
            self.last_reading_secs = reading.time_secs;
            self.stale_readings = 0;
        } else {
            self.stale_readings += 1;
            if self.stale_readings > STALE_READINGS {
                self.fault(Fault::Hardware(crate::control::execution::HardwareError::Stale));
            } else {
                // An old reading: hold, drive nothing from it.
                let _ = self.hardware.write(&JointCommand { velocity: Joints::zeros() });
            }
            self.hardware.elapse(dt);
            self.advance_clock(dt);
            return None;
        }
        self.snapshot.joints = reading.position;
        let strategy = self.snapshot.tick.is_multiple_of(self.ticks_per_strategy);
        if self.snapshot.fault.is_none() {
            if strategy {
                self.strategy_tick(&reading);
            }
            self.execution_tick(&reading, dt);
        } else {
            let _ = self.hardware.write(&JointCommand { velocity: Joints::zeros() });
            if strategy {
                // Held by a fault, the arm is still measured: what it does then is in the trace.
                self.measure(&reading);
            }
        }
        // Every strategy tick's reading, fault or not: the trace is what the arm did.
        let trace = strategy.then_some(TraceSample {
            time_secs: self.snapshot.time_secs,
            joints: reading.position,
            tool: self.snapshot.tool,
            rotation: self.snapshot.rotation,
        });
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
        self.cell.scale = self.cell.scale.min(report.cell_scale);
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
        if let Some(fault) = self.following_error(&present, reading, out.worst_error) {
            return self.fault(fault);
        }
        if let Err(e) = self.hardware.write(&out.command) {
            return self.fault(Fault::Hardware(e));
        }
        self.snapshot.joints_reference = reference;
        self.snapshot.joint_rates = rate;
    }

    /// The measured pose into the snapshot, once a strategy period: P, the active OT point, the
    /// attitude, the OT point's speed, the singularities.
    fn measure(&mut self, reading: &JointReading) -> crate::robot::ArmPose {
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
        self.previous_tool = tool;
        measured
    }

    fn strategy_tick(&mut self, reading: &JointReading) {
        let period = self.config.strategy_period_secs;
        let measured = self.measure(reading);
        let s = &mut self.snapshot;
        s.damped = self.period_report.damped;
        s.limited_by = self.period_report.limited_by.map(|j| j + 1);
        let limited_by = s.limited_by;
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
        // A stick's motion slides along what it nears; an automatic one is slowed on its path.
        self.coordination.set_sliding(active.sticks.is_some());
        self.active = Some(active);
        self.coordination.set_setpoint(setpoint);
    }
}
