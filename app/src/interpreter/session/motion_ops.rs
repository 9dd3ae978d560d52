//! The automatic motions: COINCI with its holding rules, ARTIC, the modes A of TRADRO, ROTAXE,
//! TRAPLA and ORIENT (each a straight coincidence computed at the command's start, so the OT
//! directions are frozen in R0), STOP; and the waiting for a motion's end in a script.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::report::fixed;
use super::{SCRIPT_MOTION_LIMIT_SECS, Session, Waiting, element_error};
use crate::control::runtime::{ControllerPort, Event, Motion, Request};
use crate::control::strategy::{CoincideGoal, JointGoal};
use crate::interpreter::ast::{Direction, Options, Ref};
use crate::interpreter::error::{InterpretError, Spot};
use crate::memory::TableKind;
use crate::robot::{ArmPose, Joints};

type Answer = Result<Vec<String>, InterpretError>;

/// Simulated time run per step while a script waits for a motion, seconds.
const WAIT_STEP_SECS: f64 = 0.02;

/// A mode-A move: one straight coincidence of an OT point.
pub(super) struct RelativeMove<'a> {
    /// The command, for the answer and the errors.
    pub command: &'a str,
    /// Where an error points.
    pub spot: &'a Spot,
    /// The OT point moved, R_A, metres.
    pub point_in_ra: Vector3<f64>,
    /// Where it goes, R0, metres.
    pub target: Point3<f64>,
    /// The attitude R_A takes.
    pub rotation: UnitQuaternion<f64>,
    /// What the answer says of it.
    pub what: String,
}

/// The goal of COINCI's points: the OT point moved (number and metres in R_A), its target in R0.
struct PointGoal {
    mp: usize,
    point_in_ra: Vector3<f64>,
    target: Point3<f64>,
    text: String,
}

impl<P: ControllerPort> Session<P> {
    /// The speed of a motion command: its `V uu`, else the last one given.
    pub(super) fn speed(&self, options: &Options) -> f64 {
        options.speed.as_ref().map_or(self.memory.speed_percent, |(v, _)| *v)
    }

    /// A direction (an axis of a TA, or of a TP at the present attitude) in R0.
    pub(super) fn direction_in_world(
        &self,
        d: &Direction,
        pose: &ArmPose,
        command: &str,
    ) -> Result<Vector3<f64>, InterpretError> {
        let absolute = d.trihedron.table == TableKind::Ta;
        let q = *self
            .memory
            .trihedra(absolute)
            .get(d.trihedron.number)
            .map_err(|e| element_error(command, &d.trihedron.spot, &e))?;
        let mut axis = Vector3::zeros();
        axis[d.axis.index()] = 1.0;
        Ok(if absolute { q * axis } else { pose.rotation() * (q * axis) })
    }

    /// An OT point of MP, metres.
    pub(super) fn ot_point_m(
        &self,
        r: &Ref,
        command: &str,
    ) -> Result<Vector3<f64>, InterpretError> {
        self.memory
            .mp
            .get(r.number)
            .map(|p| p / 1e3)
            .map_err(|e| element_error(command, &r.spot, &e))
    }

    /// An absolute point of MA, metres.
    pub(super) fn absolute_point_m(
        &self,
        r: &Ref,
        command: &str,
    ) -> Result<Point3<f64>, InterpretError> {
        self.memory
            .ma
            .get(r.number)
            .map(|p| Point3::from(p / 1e3))
            .map_err(|e| element_error(command, &r.spot, &e))
    }

    /// COINCI's points: the pair given, else the last pair, else the active OT point held.
    fn point_goal(
        &self,
        points: Option<&(Ref, Ref)>,
        pose: &ArmPose,
    ) -> Result<PointGoal, InterpretError> {
        if let Some((mp, ma)) = points {
            return Ok(PointGoal {
                mp: mp.number,
                point_in_ra: self.ot_point_m(mp, "COINCI")?,
                target: self.absolute_point_m(ma, "COINCI")?,
                text: format!("MP{:02} → MA{:02}", mp.number, ma.number),
            });
        }
        let last = self.last_points.and_then(|(mp, ma)| {
            Some((mp, ma, *self.memory.mp.get(mp).ok()?, *self.memory.ma.get(ma).ok()?))
        });
        if let Some((mp, ma, p, t)) = last {
            return Ok(PointGoal {
                mp,
                point_in_ra: p / 1e3,
                target: Point3::from(t / 1e3),
                text: format!("MP{mp:02} held on MA{ma:02}"),
            });
        }
        let tool = self.tool_m();
        let mp = self.memory.active_tool;
        Ok(PointGoal {
            mp,
            point_in_ra: tool,
            target: pose.point_in_world(&tool),
            text: format!("MP{mp:02} held where it is"),
        })
    }

    /// COINCI's attitude: R_A · TP = TA, so R_A* = TA · TP⁻¹; else the last pair, else held.
    fn attitude_goal(
        &self,
        trihedra: Option<&(Ref, Ref)>,
        pose: &ArmPose,
    ) -> Result<(UnitQuaternion<f64>, String), InterpretError> {
        if let Some((tp, ta)) = trihedra {
            let tp_q = *self
                .memory
                .tp
                .get(tp.number)
                .map_err(|e| element_error("COINCI", &tp.spot, &e))?;
            let ta_q = *self
                .memory
                .ta
                .get(ta.number)
                .map_err(|e| element_error("COINCI", &ta.spot, &e))?;
            return Ok((ta_q * tp_q.inverse(), format!("TP{:02} → TA{:02}", tp.number, ta.number)));
        }
        let last = self.last_trihedra.and_then(|(tp, ta)| {
            Some((tp, ta, *self.memory.tp.get(tp).ok()?, *self.memory.ta.get(ta).ok()?))
        });
        Ok(match last {
            Some((tp, ta, tp_q, ta_q)) => {
                (ta_q * tp_q.inverse(), format!("TP{tp:02} held on TA{ta:02}"))
            }
            None => (pose.rotation(), "attitude held".to_owned()),
        })
    }

    pub(super) fn coinci(
        &mut self,
        points: Option<&(Ref, Ref)>,
        trihedra: Option<&(Ref, Ref)>,
        options: &Options,
    ) -> Answer {
        let pose = self.pose();
        let speed = self.speed(options);
        // A refusal is about where the arm should go: point at the target.
        let spot = points
            .or(trihedra)
            .map_or(Spot { word: "COINCI".into(), column: 1 }, |(_, target)| target.spot.clone());
        let goal_points = self.point_goal(points, &pose)?;
        let (rotation, trihedron_text) = self.attitude_goal(trihedra, &pose)?;
        let goal = CoincideGoal {
            point_in_ra: goal_points.point_in_ra,
            target: goal_points.target,
            rotation,
            speed_fraction: speed / 100.0,
        };
        let outcome = self.run_motion(&Motion::Coincide(goal), "COINCI", &spot)?;
        // Accepted (and in a script, done): now what the command remembers changes.
        if let Some((mp, ma)) = points {
            self.last_points = Some((mp.number, ma.number));
        }
        if let Some((tp, ta)) = trihedra {
            self.last_trihedra = Some((tp.number, ta.number));
        }
        self.memory.speed_percent = speed;
        if goal_points.mp != self.memory.active_tool {
            self.memory.active_tool = goal_points.mp;
            self.send_tool();
        }
        Ok(vec![format!(
            "COINCI {}, {trihedron_text}, V {}: {outcome}",
            goal_points.text,
            fixed(speed, 0)
        )])
    }

    pub(super) fn artic(&mut self, q_deg: [f64; 6], spots: &[Spot], options: &Options) -> Answer {
        let speed = self.speed(options);
        let q = Joints::from_fn(|i, _| q_deg[i].to_radians());
        if let Some(i) = self.model.joint_outside_limits(&q) {
            let j = &self.model.joints[i];
            let message = format!(
                "joint {} target {}° is outside its limits {}…{}°",
                i + 1,
                fixed(q_deg[i], 1),
                fixed(j.min_rad.to_degrees(), 0),
                fixed(j.max_rad.to_degrees(), 0)
            );
            return Err(spots
                .get(i)
                .map_or_else(|| Spot { word: "ARTIC".into(), column: 1 }, Clone::clone)
                .error("ARTIC", message));
        }
        let goal = JointGoal { q, speed_fraction: speed / 100.0 };
        let outcome = self.run_motion(
            &Motion::Joints(goal),
            "ARTIC",
            &Spot { word: "ARTIC".into(), column: 1 },
        )?;
        self.memory.speed_percent = speed;
        Ok(vec![format!("ARTIC V {}: {outcome}", fixed(speed, 0))])
    }

    /// The mode A of a coordination: one straight coincidence.
    pub(super) fn relative_move(&mut self, mv: &RelativeMove<'_>, options: &Options) -> Answer {
        let speed = self.speed(options);
        let goal = CoincideGoal {
            point_in_ra: mv.point_in_ra,
            target: mv.target,
            rotation: mv.rotation,
            speed_fraction: speed / 100.0,
        };
        let outcome = self.run_motion(&Motion::Coincide(goal), mv.command, mv.spot)?;
        self.memory.speed_percent = speed;
        Ok(vec![format!("{} {}, V {}: {outcome}", mv.command, mv.what, fixed(speed, 0))])
    }

    pub(super) fn stop(&mut self) -> Vec<String> {
        let _ = self.port.send(Request::Stop);
        self.coordinations.clear();
        vec!["STOP: every coordination ended, the sticks released; the arm holds".to_owned()]
    }

    /// Sends a motion (ending the stick coordinations); in a script, runs it to its end.
    pub(super) fn run_motion(
        &mut self,
        motion: &Motion,
        command: &str,
        spot: &Spot,
    ) -> Result<String, InterpretError> {
        let id = self.new_id();
        self.port
            .send(Request::Motion { id, motion: *motion })
            .map_err(|e| spot.error(command, e.to_string()))?;
        if let Motion::Coincide(goal) = motion {
            self.goal = Some((goal.target, goal.rotation));
        }
        self.coordinations.clear();
        let start = self.port.latest().time_secs;
        loop {
            while let Some(event) = self.port.poll_event() {
                match event {
                    Event::Done(i) if i == id => {
                        let t = self.port.latest().time_secs - start;
                        return Ok(format!("done in {} s", fixed(t, 2)));
                    }
                    Event::Refused(i, refusal) if i == id => {
                        return Err(spot.error(command, refusal.to_string()));
                    }
                    Event::Blocked(i, reason) if i == id => {
                        return Err(spot.error(command, reason.to_string()));
                    }
                    Event::Stopped(i) if i == id => {
                        return Err(spot.error(command, "stopped before its end"));
                    }
                    Event::Faulted(fault) => {
                        return Err(spot.error(command, format!("fault: {fault}")));
                    }
                    _ => {}
                }
            }
            if self.waiting == Waiting::Console {
                return Ok("started".to_owned());
            }
            if self.port.latest().time_secs - start > SCRIPT_MOTION_LIMIT_SECS {
                let _ = self.port.send(Request::Stop);
                return Err(
                    spot.error(command, format!("did not end within {SCRIPT_MOTION_LIMIT_SECS} s"))
                );
            }
            self.port
                .send(Request::Advance { secs: WAIT_STEP_SECS })
                .map_err(|e| spot.error(command, e.to_string()))?;
        }
    }
}
