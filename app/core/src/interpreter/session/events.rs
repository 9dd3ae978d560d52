//! The session's side of the controller's events: what a motion or stick command changes in the
//! session is committed only when the controller says it started (a refusal changes nothing), and
//! every event — started, done, blocked, ended, fault, stop, resume — becomes a notice for the
//! console. The same code serves every port: over the stepped controller the answer is there at
//! once, over the thread or the Web Worker it comes a tick or a frame later.

use nalgebra::{Point3, UnitQuaternion};

use super::coordinations::CoordinationSet;
use super::report::fixed;
use super::{Session, Waiting};
use crate::control::runtime::{ControllerPort, Event, Fault, MotionKind};
use crate::interpreter::error::{InterpretError, Spot};

/// The most motions kept waiting for their end (older ones are forgotten: their events were lost).
const SENT_KEPT: usize = 64;

/// The most outcomes of automatic motions kept for a script to read.
const OUTCOMES_KEPT: usize = 16;

/// How an automatic motion went, as a script waiting for it sees it.
#[derive(Debug, Clone, PartialEq)]
pub enum MotionOutcome {
    /// Sent, not yet ended.
    UnderWay,
    /// It reached its goal.
    Done,
    /// Refused, blocked, stopped or ended by a fault: why, naming the command.
    Failed(InterpretError),
    /// Nothing to wait for: a stick motion (it never ends by itself), or a motion not known.
    NotAwaited,
}

/// Something the console shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Notice {
    /// An answer.
    Say(String),
    /// Something the operator must notice: a blocked motion, a fault, a stop not confirmed.
    Warn(String),
    /// A command refused by the controller, pointing at the word at fault.
    Refused(InterpretError),
}

impl Notice {
    /// The text, as a script prints it.
    #[must_use]
    pub fn text(&self) -> String {
        match self {
            Self::Say(s) | Self::Warn(s) => s.clone(),
            Self::Refused(e) => e.to_string(),
        }
    }
}

/// What a command changes in the session once the controller accepts it.
#[derive(Debug, Clone, Default)]
pub(super) struct Commit {
    /// COINCI's point pair.
    pub points: Option<(usize, usize)>,
    /// COINCI's trihedron pair.
    pub trihedra: Option<(usize, usize)>,
    /// The speed, percent.
    pub speed: Option<f64>,
    /// The new active OT point.
    pub active_tool: Option<usize>,
    /// The new rotation centre (ROTAXE).
    pub centre: Option<usize>,
    /// The stick coordinations in force after it (empty for an automatic motion).
    pub coordinations: CoordinationSet,
    /// The target of a coincidence (the guided point in R0, R_A's attitude).
    pub goal: Option<(Point3<f64>, UnitQuaternion<f64>)>,
}

/// A command sent to the controller, waiting for its events.
#[derive(Debug, Clone)]
pub(super) struct Sent {
    /// The motion's number.
    pub id: u64,
    /// The command word.
    pub command: String,
    /// Where a refusal points.
    pub spot: Spot,
    /// The command as the console names it (a script's "done" line).
    pub what: String,
    /// What the console says once it started (one line a coordination and a note).
    pub answer: Vec<String>,
    /// Whether it drives the sticks (it never ends by itself).
    pub sticks: bool,
    /// The controller's time when it was sent, seconds.
    pub asked_at: f64,
    /// Committed on acceptance (`None` once done).
    pub commit: Option<Commit>,
}

impl<P: ControllerPort> Session<P> {
    /// Takes the controller's events and the stop's confirmation; returns what the console shows.
    pub fn poll(&mut self) -> Vec<Notice> {
        while let Some(event) = self.port.poll_event() {
            self.on_event(event);
        }
        self.check_stop();
        self.reconcile();
        std::mem::take(&mut self.notices)
    }

    /// Events can be lost (a full channel drops them): the snapshot has the last word. Stick
    /// coordinations the controller no longer follows end here too.
    fn reconcile(&mut self) {
        let Some(id) = self.sticks_id else { return };
        let s = self.port.latest();
        // A snapshot older than the stick motion's start says nothing of it yet.
        let current =
            s.motion_id >= id && !matches!(s.fault, Some(Fault::WorkerSilent | Fault::NodeSilent));
        if current && s.motion != MotionKind::Sticks {
            self.end_coordinations();
            self.notices.push(Notice::Warn(
                "the stick coordinations ended: the controller no longer follows the sticks"
                    .to_owned(),
            ));
        }
    }

    pub(super) fn remember(&mut self, sent: Sent) {
        if self.sent.len() == SENT_KEPT {
            self.sent.remove(0);
        }
        self.sent.push(sent);
    }

    pub(super) fn take_sent(&mut self, id: u64) -> Option<Sent> {
        let i = self.sent.iter().position(|s| s.id == id)?;
        Some(self.sent.remove(i))
    }

    /// One event: commits what it accepts, and says what happened.
    pub(super) fn on_event(&mut self, event: Event) {
        let notice = match event {
            Event::Started(id) => {
                let Some(sent) = self.sent.iter_mut().find(|s| s.id == id) else { return };
                let (commit, answer, sticks) =
                    (sent.commit.take(), std::mem::take(&mut sent.answer), sent.sticks);
                if let Some(commit) = commit {
                    self.commit(id, commit);
                }
                // A script's automatic motion has no answer here: it is answered when it ends.
                let mut lines = answer.into_iter();
                if self.waiting == Waiting::Console
                    && let Some(first) = lines.next()
                {
                    let started = if sticks { "in force" } else { "started" };
                    self.notices.push(Notice::Say(format!("{first}: {started}")));
                }
                self.notices.extend(lines.map(Notice::Say));
                return;
            }
            Event::Refused(id, refusal) => {
                let Some(sent) = self.take_sent(id) else { return };
                let error = sent.spot.error(&sent.command, refusal.to_string());
                if self.ended(&sent, MotionOutcome::Failed(error.clone())) {
                    return;
                }
                Notice::Refused(error)
            }
            Event::Done(id) => {
                let Some(sent) = self.take_sent(id) else { return };
                let secs = fixed(self.port.latest().time_secs - sent.asked_at, 2);
                self.ended(&sent, MotionOutcome::Done);
                let name = if self.waiting == Waiting::Script { &sent.what } else { &sent.command };
                Notice::Say(format!("{name}: done in {secs} s"))
            }
            Event::Blocked(id, reason) => {
                let Some(sent) = self.take_sent(id) else { return };
                let error = sent.spot.error(&sent.command, reason.to_string());
                if self.ended(&sent, MotionOutcome::Failed(error)) {
                    return;
                }
                Notice::Warn(format!("{}: {reason}; the arm holds", sent.command))
            }
            Event::Stopped(id) => {
                if self.sticks_id == Some(id) {
                    self.sticks_id = None;
                    self.coordinations.clear();
                }
                let Some(sent) = self.take_sent(id) else { return };
                let why = self.port.latest().fault.map_or_else(
                    || "stopped before its end".to_owned(),
                    |fault| format!("fault: {fault}"),
                );
                if self.ended(&sent, MotionOutcome::Failed(sent.spot.error(&sent.command, why))) {
                    return;
                }
                if sent.commit.is_some() {
                    // Ended before it started: nothing was committed.
                    Notice::Warn(format!("{}: ended before it started", sent.command))
                } else if sent.sticks {
                    return;
                } else {
                    Notice::Say(format!("{}: ended before its goal", sent.command))
                }
            }
            other => match self.latch_notice(other) {
                Some(notice) => notice,
                None => return,
            },
        };
        self.notices.push(notice);
    }

    /// What a latch, a REPRISE or the tool's refusal says (the events about no one motion).
    fn latch_notice(&mut self, event: Event) -> Option<Notice> {
        Some(match event {
            Event::Faulted(fault) => {
                // A worker not heard from may well be running them still: its next word says.
                if matches!(fault, Fault::WorkerSilent | Fault::NodeSilent) {
                    Notice::Warn(format!(
                        "FAULT: {fault}; what is shown of the arm is old until it answers"
                    ))
                } else {
                    self.end_coordinations();
                    Notice::Warn(format!(
                        "FAULT: {fault}; the arm is held (REPRISE once it is cleared)"
                    ))
                }
            }
            Event::ProtectiveStop(_) => {
                self.end_coordinations();
                return None;
            }
            Event::Resumed => Notice::Say(
                "REPRISE: the protective stop is cleared; the arm stays put until a command moves it"
                    .to_owned(),
            ),
            Event::CellStop(p) => {
                self.end_coordinations();
                let words = super::report::proximity_words(&p, |n| self.obstacle_label(n));
                Notice::Warn(format!(
                    "STOP: stopped {words}; the arm is held by a protective stop (REPRISE, then \
                     move away: a motion that opens the distance is allowed)"
                ))
            }
            Event::ResumeRefused(fault) => {
                Notice::Warn(format!("REPRISE: the fault is still there: {fault}"))
            }
            Event::ResumeOutdated { named, current } => Notice::Warn(format!(
                "REPRISE: it named stop {named}, but stop {current} came since (the arm is still                  held): look at why, then REPRISE again"
            )),
            Event::HolderSilent => {
                self.end_coordinations();
                Notice::Warn(
                    "STOP: the operator's console fell silent while it held control; the arm is                      held by a protective stop"
                        .to_owned(),
                )
            }
            Event::ToolRefused(offset) => Notice::Warn(match offset {
                Some(m) => format!(
                    "the active OT point is {} mm from the flange: the controller keeps the last                      one (at most {} mm)",
                    super::report::fixed(m * 1e3, 0),
                    super::report::fixed(crate::control::runtime::MAX_TOOL_OFFSET_M * 1e3, 0)
                ),
                None => "the active OT point is not a number: the controller keeps the last one"
                    .to_owned(),
            }),
            Event::Started(_)
            | Event::Refused(..)
            | Event::Done(_)
            | Event::Blocked(..)
            | Event::Stopped(_) => return None,
        })
    }

    /// How automatic motion `id` went, as far as the session heard.
    #[must_use]
    pub fn motion_outcome(&self, id: u64) -> MotionOutcome {
        if let Some(sent) = self.sent.iter().find(|s| s.id == id) {
            return if sent.sticks { MotionOutcome::NotAwaited } else { MotionOutcome::UnderWay };
        }
        self.outcomes
            .iter()
            .find(|(i, _)| *i == id)
            .map_or(MotionOutcome::NotAwaited, |(_, o)| o.clone())
    }

    /// Records how an automatic motion ended; true if a script waits for it, which then says
    /// what went wrong instead of the console.
    fn ended(&mut self, sent: &Sent, outcome: MotionOutcome) -> bool {
        if sent.sticks {
            return false;
        }
        let failed = matches!(outcome, MotionOutcome::Failed(_));
        self.record_outcome(sent, outcome);
        failed && self.waiting == Waiting::Script
    }

    /// Keeps how automatic motion `sent` ended, for a script waiting for it.
    pub(super) fn record_outcome(&mut self, sent: &Sent, outcome: MotionOutcome) {
        if sent.sticks {
            return;
        }
        if self.outcomes.len() == OUTCOMES_KEPT {
            self.outcomes.remove(0);
        }
        self.outcomes.push((sent.id, outcome));
    }

    /// The stick coordinations of the newest stick command sent and not yet answered.
    pub(super) fn pending_coordinations(&self) -> Option<CoordinationSet> {
        self.sent
            .iter()
            .rev()
            .find(|s| s.sticks && s.commit.is_some())
            .and_then(|s| s.commit.as_ref())
            .map(|c| c.coordinations.clone())
    }

    pub(super) fn end_coordinations(&mut self) {
        self.coordinations.clear();
        self.sticks_id = None;
        self.goal = None;
    }

    fn commit(&mut self, id: u64, c: Commit) {
        if let Some(p) = c.points {
            self.last_points = Some(p);
        }
        if let Some(t) = c.trihedra {
            self.last_trihedra = Some(t);
        }
        if let Some(v) = c.speed {
            self.memory.speed_percent = v;
        }
        if let Some(centre) = c.centre {
            self.last_centre = Some(centre);
        }
        if let Some(tool) = c.active_tool.filter(|t| *t != self.memory.active_tool) {
            self.memory.active_tool = tool;
            self.send_tool();
        }
        self.sticks_id = (!c.coordinations.is_empty()).then_some(id);
        self.coordinations = c.coordinations;
        self.goal = c.goal;
    }
}
