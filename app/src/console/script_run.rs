//! Running a command script in the workstation, one line at a time as the operator would type
//! them: each automatic motion is waited for before the next line (at most 60 s), `ATTEND`
//! waits in real time, and `MANCHE` holds a stick for its duration. The first failing line stops
//! the script and says where; STOP ends it too. The UI never blocks: the runner advances a
//! little each frame.

use std::time::Duration;

use web_time::Instant;

use crate::control::runtime::MotionState;
use crate::control::sticks::STICKS;
use crate::interpreter::SCRIPT_MOTION_LIMIT_SECS;
use crate::interpreter::ast::Command;
use crate::interpreter::parse::parse_line;

/// What the runner waits for before the next line.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Wait {
    Nothing,
    /// The automatic motion of this id to end.
    Motion {
        id: u64,
        since: Instant,
    },
    /// This instant (ATTEND).
    Until(Instant),
    /// A held stick (MANCHE) until this instant.
    Stick {
        stick: usize,
        axes: [f64; 3],
        until: Instant,
    },
}

/// A script under way.
#[derive(Debug, Clone)]
pub struct ScriptRun {
    name: String,
    lines: Vec<String>,
    next: usize,
    wait: Wait,
}

/// What the runner asks of the workstation this frame.
#[derive(Debug, Clone, PartialEq)]
pub enum ScriptStep {
    /// Nothing yet: a motion or a pause is under way.
    Waiting,
    /// Carry out this line (numbered from 1).
    Line(usize, String),
    /// The script ended (its last line done).
    Finished,
    /// It cannot go on.
    Failed(String),
}

impl ScriptRun {
    /// A run of `text`, called `name`.
    #[must_use]
    pub fn new(name: &str, text: &str) -> Self {
        Self {
            name: name.to_owned(),
            lines: text.lines().map(str::to_owned).collect(),
            next: 0,
            wait: Wait::Nothing,
        }
    }

    /// Its name.
    #[must_use]
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Which line is next and how many there are.
    #[must_use]
    pub fn progress(&self) -> (usize, usize) {
        (self.next, self.lines.len())
    }

    /// The stick a `MANCHE` holds now.
    #[must_use]
    pub fn held_stick(&self) -> Option<(usize, [f64; 3])> {
        match self.wait {
            Wait::Stick { stick, axes, .. } if stick < STICKS => Some((stick, axes)),
            _ => None,
        }
    }

    /// The next thing to do, given the controller's last motion and its state.
    pub fn step(&mut self, now: Instant, motion_id: u64, state: MotionState) -> ScriptStep {
        match self.wait {
            Wait::Motion { id, since } => {
                let ended = motion_id == id && state != MotionState::Running;
                if !ended {
                    if now.duration_since(since).as_secs_f64() > SCRIPT_MOTION_LIMIT_SECS {
                        return ScriptStep::Failed(format!(
                            "line {}: the motion did not end within {SCRIPT_MOTION_LIMIT_SECS} s",
                            self.next
                        ));
                    }
                    return ScriptStep::Waiting;
                }
                if let MotionState::Blocked(r) = state {
                    return ScriptStep::Failed(format!("line {}: the motion {r}", self.next));
                }
                if let MotionState::Refused(r) = state {
                    return ScriptStep::Failed(format!(
                        "line {}: the motion was refused: {r}",
                        self.next
                    ));
                }
                if state == MotionState::Stopped {
                    return ScriptStep::Failed(format!(
                        "line {}: the motion was stopped",
                        self.next
                    ));
                }
            }
            Wait::Until(t) | Wait::Stick { until: t, .. } if now < t => return ScriptStep::Waiting,
            _ => {}
        }
        self.wait = Wait::Nothing;
        while self.next < self.lines.len() {
            let n = self.next;
            self.next += 1;
            let line = self.lines[n].clone();
            match parse_line(&line) {
                Ok(None) => {}
                Ok(Some(Command::Attend(secs))) => {
                    self.wait = Wait::Until(now + Duration::from_secs_f64(secs.max(0.0)));
                    return ScriptStep::Waiting;
                }
                Ok(Some(Command::Manche { stick, axes, secs })) => {
                    let until = now + Duration::from_secs_f64(secs.unwrap_or(1.0).max(0.0));
                    self.wait = Wait::Stick { stick: stick.saturating_sub(1), axes, until };
                    return ScriptStep::Waiting;
                }
                Ok(Some(_)) => return ScriptStep::Line(n + 1, line),
                Err(e) => return ScriptStep::Failed(format!("line {}: {e}", n + 1)),
            }
        }
        ScriptStep::Finished
    }

    /// After a line was carried out: wait for its motion when it started one.
    pub fn started_motion(&mut self, id: u64, now: Instant) {
        self.wait = Wait::Motion { id, since: now };
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_come_one_by_one_and_motions_are_waited_for() {
        let mut run =
            ScriptRun::new("t", "# a comment\nDEFIPT AB CO 1 2 3\nCOINCI MP 01 MA 01\nETAT\n");
        let t = Instant::now();
        assert_eq!(
            run.step(t, 0, MotionState::None),
            ScriptStep::Line(2, "DEFIPT AB CO 1 2 3".into())
        );
        assert_eq!(
            run.step(t, 0, MotionState::None),
            ScriptStep::Line(3, "COINCI MP 01 MA 01".into())
        );
        run.started_motion(1, t);
        assert_eq!(run.step(t, 0, MotionState::Done), ScriptStep::Waiting, "not yet seen");
        assert_eq!(run.step(t, 1, MotionState::Running), ScriptStep::Waiting);
        assert_eq!(run.step(t, 1, MotionState::Done), ScriptStep::Line(4, "ETAT".into()));
        assert_eq!(run.step(t, 1, MotionState::Done), ScriptStep::Finished);
    }

    #[test]
    fn attend_and_manche_wait_and_a_blocked_motion_fails() {
        let mut run = ScriptRun::new("t", "MANCHE 2 0.5 0 0 T 0.2\nATTEND 1\nARTIC 0 0 0 0 90 0\n");
        let t = Instant::now();
        assert_eq!(run.step(t, 0, MotionState::None), ScriptStep::Waiting);
        assert_eq!(run.held_stick(), Some((1, [0.5, 0.0, 0.0])));
        let later = t + Duration::from_millis(300);
        assert_eq!(run.step(later, 0, MotionState::None), ScriptStep::Waiting, "ATTEND 1");
        assert_eq!(run.held_stick(), None);
        let much_later = later + Duration::from_millis(1100);
        assert!(matches!(run.step(much_later, 0, MotionState::None), ScriptStep::Line(3, _)));
        run.started_motion(4, much_later);
        let blocked = MotionState::Blocked(crate::control::runtime::BlockReason::JointLimit(6));
        assert!(
            matches!(run.step(much_later, 4, blocked), ScriptStep::Failed(m) if m.contains("limit of joint 6"))
        );
    }
}
