//! Requests as the controller takes them: under which lease generation they count (a motion
//! asked under an ended lease is refused, one running is stopped when control changes hands),
//! the active OT point within a few metres of the flange, a motion started (admitted first:
//! the same pure function the session runs) or refused, and a motion ended. Under fine margins
//! (a grasp's) an automatic motion goes at V 10 at most, whoever asked it faster.

use super::super::admission::admit;
use super::super::{Event, MotionKind, MotionState, Refusal, Request};
use super::{Active, Controller};
use crate::control::coordination::Setpoint;
use crate::control::execution::JointHardware;
use crate::control::strategy::{Motion, StallWatch};

impl<H: JointHardware> Controller<H> {
    /// Handles a request under the lease generation in force (`Advance` and `Shutdown` belong
    /// to the runtime and are ignored here).
    pub fn handle(&mut self, request: &Request) {
        self.handle_as(self.authority, request);
    }

    /// Handles a request sent under lease generation `generation`: a motion asked under
    /// another than the one in force is refused ([`Refusal::NotHolder`]), and so are its
    /// tool and REPRISE (ignored): whoever lost control moves nothing any more.
    pub fn handle_as(&mut self, generation: u64, request: &Request) {
        let current = generation == self.authority;
        match *request {
            Request::Motion { id, .. } if !current => self.refuse(id, Refusal::NotHolder),
            Request::Motion { id, motion } => self.start(id, generation, &motion),
            Request::SetTool { point_in_ra } if current => self.set_tool(point_in_ra),
            Request::Resume { epoch } if current => self.resume(epoch),
            Request::SetTool { .. }
            | Request::Resume { .. }
            | Request::Advance { .. }
            | Request::Shutdown => {}
        }
    }

    /// Control changed hands: from now only requests of lease generation `generation` count,
    /// and a motion asked under another is stopped with a protective stop, latched (nobody
    /// holding control would watch it, or the new holder did not start it).
    pub fn set_authority(&mut self, generation: u64) {
        if generation == self.authority {
            return;
        }
        self.authority = generation;
        if self.active.is_some_and(|a| a.generation != generation) {
            self.latch();
        }
    }

    /// The lease generation whose requests count.
    #[must_use]
    pub fn authority(&self) -> u64 {
        self.authority
    }

    fn set_tool(&mut self, point_in_ra: nalgebra::Vector3<f64>) {
        if !point_in_ra.iter().all(|v| v.is_finite()) {
            return self.push(Event::ToolRefused(None));
        }
        let offset = point_in_ra.norm();
        if offset > super::super::MAX_TOOL_OFFSET_M {
            return self.push(Event::ToolRefused(Some(offset)));
        }
        self.snapshot.tool_in_ra = point_in_ra;
    }

    fn start(&mut self, id: u64, generation: u64, motion: &Motion) {
        if self.snapshot.fault.is_some() {
            return self.refuse(id, Refusal::Faulted);
        }
        if self.snapshot.stopped {
            return self.refuse(id, Refusal::Stopped);
        }
        let from = self.coordination.reference();
        if let Err(refusal) = admit(&self.model, &self.ik, motion, &from) {
            return self.refuse(id, refusal);
        }
        let motion = &at_most_fine(motion, &self.cell().margins);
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
        self.active = Some(Active { id, generation, motion: *motion, stall, sticks });
        self.snapshot.motion_state = MotionState::Running;
        self.snapshot.motion = match motion {
            Motion::Coincide(_) => MotionKind::Coincide,
            Motion::Joints(_) => MotionKind::Joints,
            Motion::Sticks(_) => MotionKind::Sticks,
        };
        self.push(Event::Started(id));
    }

    /// The margins of the cell changed: a motion under way goes no faster than they allow.
    pub(super) fn margins_changed(&mut self) {
        let margins = self.cell().margins;
        if let Some(active) = self.active.as_mut() {
            active.motion = at_most_fine(&active.motion, &margins);
        }
    }

    fn refuse(&mut self, id: u64, refusal: Refusal) {
        // The motion under way, if any, goes on: its number and state stay in the snapshot.
        if self.active.is_none() {
            self.snapshot.motion_id = id;
            self.snapshot.motion_state = MotionState::Refused(refusal);
        }
        self.push(Event::Refused(id, refusal));
    }

    pub(super) fn end_motion(&mut self) {
        self.active = None;
        self.coordination.set_point_cap(None);
        self.coordination.set_sliding(false);
        self.coordination.set_setpoint(Setpoint::Hold);
        self.ramp.reset();
        self.snapshot.motion = MotionKind::Idle;
    }
}

/// `motion` at [`FINE_SPEED_FRACTION`] of its speed at most when `margins` are fine (the sticks
/// are capped at their own 250 mm/s).
fn at_most_fine(motion: &Motion, margins: &crate::memory::Margins) -> Motion {
    use crate::memory::FINE_SPEED_FRACTION;
    if !margins.is_fine() {
        return *motion;
    }
    match *motion {
        Motion::Coincide(mut goal) => {
            goal.speed_fraction = goal.speed_fraction.min(FINE_SPEED_FRACTION);
            Motion::Coincide(goal)
        }
        Motion::Joints(mut goal) => {
            goal.speed_fraction = goal.speed_fraction.min(FINE_SPEED_FRACTION);
            Motion::Joints(goal)
        }
        Motion::Sticks(g) => Motion::Sticks(g),
    }
}
