//! The automatic motions: COINCI with its holding rules, ARTIC, the modes A of TRADRO, ROTAXE,
//! TRAPLA and ORIENT (each a straight coincidence computed at the command's start, so the OT
//! directions are frozen in R0); the admission the session makes first; sending a motion, with
//! what it changes committed on acceptance.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::events::{Commit, Sent};
use super::report::{fixed, proximity_words};
use super::{Session, Waiting, element_error};
use crate::cell::{PathRefusal, check_path};
use crate::control::runtime::{ControllerPort, Event, Motion, Refusal, Request, admit};
use crate::control::strategy::{CoincideGoal, JointGoal};
use crate::interpreter::ast::{Direction, Options, Ref};
use crate::interpreter::error::{InterpretError, Spot};
use crate::memory::TableKind;
use crate::robot::{ArmPose, Joints};

type Answer = Result<Vec<String>, InterpretError>;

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
        // What the command remembers changes once the controller accepts it.
        let commit = Commit {
            points: points.map(|(mp, ma)| (mp.number, ma.number)),
            trihedra: trihedra.map(|(tp, ta)| (tp.number, ta.number)),
            speed: Some(speed),
            active_tool: Some(goal_points.mp),
            goal: Some((goal.target, goal.rotation)),
            ..Commit::default()
        };
        let what = format!("COINCI {}, {trihedron_text}, V {}", goal_points.text, fixed(speed, 0));
        self.run_motion(&Motion::Coincide(goal), ("COINCI", &spot), &what, commit)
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
        let commit = Commit { speed: Some(speed), ..Commit::default() };
        let spot = Spot { word: "ARTIC".into(), column: 1 };
        let what = format!("ARTIC V {}", fixed(speed, 0));
        self.run_motion(&Motion::Joints(goal), ("ARTIC", &spot), &what, commit)
    }

    /// The mode A of a coordination: one straight coincidence.
    pub(super) fn relative_move(
        &mut self,
        mv: &RelativeMove<'_>,
        options: &Options,
        centre: Option<usize>,
    ) -> Answer {
        let speed = self.speed(options);
        let goal = CoincideGoal {
            point_in_ra: mv.point_in_ra,
            target: mv.target,
            rotation: mv.rotation,
            speed_fraction: speed / 100.0,
        };
        let commit = Commit {
            speed: Some(speed),
            centre,
            goal: Some((goal.target, goal.rotation)),
            ..Commit::default()
        };
        let what = format!("{} {}, V {}", mv.command, mv.what, fixed(speed, 0));
        self.run_motion(&Motion::Coincide(goal), (mv.command, mv.spot), &what, commit)
    }

    /// The checks the controller will make, made first: a refusal points at the word at fault.
    pub(super) fn admit(
        &mut self,
        motion: &Motion,
        command: &str,
        spot: &Spot,
    ) -> Result<(), InterpretError> {
        let s = self.port.latest();
        let refusal = if s.fault.is_some() {
            Some(Refusal::Faulted)
        } else if s.stopped {
            Some(Refusal::Stopped)
        } else {
            admit(&self.model, &self.ik, motion, &s.joints_reference).err()
        };
        if let Some(r) = refusal {
            return Err(spot.error(command, r.to_string()));
        }
        // The work cell: a path that would come within the stop distance is refused.
        let Some(monitor) = self.monitor.as_ref() else {
            return Ok(());
        };
        match check_path(monitor, &self.model, &self.ik, &s.joints_reference, motion) {
            Ok(()) => Ok(()),
            Err(PathRefusal::Clash(c)) => {
                let words = proximity_words(&c.near, |n| self.obstacle_label(n));
                Err(spot.error(
                    command,
                    format!(
                        "its path would come {words}, {} % of the way (the stop distance is {} mm)",
                        fixed(c.along * 100.0, 0),
                        fixed(monitor.stop_for(c.near.body, c.near.other) * 1e3, 0)
                    ),
                ))
            }
            Err(PathRefusal::Unreachable { along }) => Err(spot.error(
                command,
                format!(
                    "its path leaves what the arm can reach {} % of the way (no solution within \
                     the joint limits there): nothing could check it against the cell",
                    fixed(along * 100.0, 0)
                ),
            )),
        }
    }

    /// Sends a motion (its commit applied once the controller accepts it). `what` is what the
    /// console says of it; a script waits for its end ([`crate::interpreter::script`]).
    pub(super) fn run_motion(
        &mut self,
        motion: &Motion,
        (command, spot): (&str, &Spot),
        what: &str,
        commit: Commit,
    ) -> Answer {
        self.admit(motion, command, spot)?;
        let id = self.new_id();
        self.port
            .send(Request::Motion { id, motion: *motion })
            .map_err(|e| spot.error(command, e.to_string()))?;
        let start = self.port.latest().time_secs;
        let sticks = matches!(motion, Motion::Sticks(_));
        let answer = if self.waiting == Waiting::Console || sticks {
            what.lines().map(str::to_owned).collect()
        } else {
            Vec::new()
        };
        self.remember(Sent {
            id,
            command: command.to_owned(),
            spot: spot.clone(),
            what: what.lines().next().unwrap_or(command).to_owned(),
            answer,
            sticks,
            asked_at: start,
            commit: Some(commit),
        });
        self.settle(id).map(|()| Vec::new())
    }

    /// Takes the events already there; a refusal of motion `id` among them is this command's
    /// error (over the stepped controller the answer is there at once).
    pub(super) fn settle(&mut self, id: u64) -> Result<(), InterpretError> {
        while let Some(event) = self.port.poll_event() {
            if let Event::Refused(i, refusal) = event
                && i == id
                && let Some(sent) = self.take_sent(id)
            {
                return Err(sent.spot.error(&sent.command, refusal.to_string()));
            }
            self.on_event(event);
        }
        Ok(())
    }
}
