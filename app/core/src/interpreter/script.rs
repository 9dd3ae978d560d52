//! The script engine: one command a line, as the operator would type them, over a clock. Each
//! automatic motion is waited for before the next line (at most 60 s of the clock, then a
//! protective stop), and so is the controller's confirmation of a STOP (so that a REPRISE after
//! it names the stop it resumes from), `ATTEND` lets time pass, `MANCHE` holds a stick for its duration and then
//! releases it with a zero. The first failing line ends the script and says where.
//!
//! The engine never waits itself: [`ScriptRun::step`] says what to do now, given the time. The
//! same engine serves `teleassist run`, whose clock is the stepped controller's simulated time
//! ([`run_to_end`] with [`SimulatedTime`]), and the console's Scripts menu, which steps it once a
//! frame on the wall clock.

mod clock;

use crate::control::runtime::{ControllerPort, MotionState};
use crate::control::sticks::{STICKS, StickSample};
use crate::interpreter::ast::Command;
use crate::interpreter::parse::parse_line;
use crate::interpreter::report::fixed;
use crate::interpreter::{InterpretError, MotionOutcome, SCRIPT_MOTION_LIMIT_SECS, Session};

pub use clock::{RealTime, ScriptClock, ScriptOutput, SimulatedTime, run_script, run_to_end};

/// How long a script waits for the controller to confirm its STOP, seconds.
pub const STOP_CONFIRM_LIMIT_SECS: f64 = 2.0;

/// How often a held stick is sent again, seconds, so that it never reads as silent.
pub const STICK_REFRESH_SECS: f64 = 0.05;

/// What the engine waits for before the next line.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Wait {
    Nothing,
    /// The automatic motion `id` (sent by line `line`, at `since`) to end.
    Motion {
        id: u64,
        line: usize,
        since: f64,
    },
    /// This time (ATTEND).
    Until(f64),
    /// The controller to confirm the STOP that line `line` gave (at `since`): a REPRISE after
    /// it names the stop it resumes from.
    Stop {
        line: usize,
        since: f64,
    },
    /// A stick held (MANCHE) until this time.
    Stick {
        stick: usize,
        axes: [f64; 3],
        until: f64,
    },
}

/// Why a script could not go on: its line (from 1) and what went wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct ScriptFailure {
    /// The line, numbered from 1.
    pub line: usize,
    /// What went wrong, naming the command and the word at fault.
    pub message: String,
}

impl ScriptFailure {
    fn of(line: usize, error: &InterpretError) -> Self {
        Self { line, message: error.to_string() }
    }
}

/// What the engine asks of its host now.
#[derive(Debug, Clone, PartialEq)]
pub enum ScriptStep {
    /// Nothing yet: a motion, a pause or a held stick is under way; step again later.
    Waiting,
    /// Carry out this line (numbered from 1) as the console would, then step again.
    Line(usize, String),
    /// A line the engine carries out itself on the clock (ATTEND, MANCHE): show it and its
    /// answer, then step again.
    Timed {
        /// The line, numbered from 1.
        line: usize,
        /// As written.
        text: String,
        /// What the console says of it.
        answer: Option<String>,
    },
    /// The script ended, its last line done.
    Finished,
    /// It cannot go on.
    Failed(ScriptFailure),
}

/// A script under way.
#[derive(Debug, Clone)]
pub struct ScriptRun {
    name: String,
    lines: Vec<String>,
    next: usize,
    wait: Wait,
    /// The line handed out last and the session's last motion number before it.
    handed: Option<(usize, u64)>,
    /// The sticks a MANCHE has moved: released, they read zero while the script runs, as a real
    /// stick left alone does (silence would hold a mode-P axis where it is).
    touched: [bool; STICKS],
    /// The engine sends the sticks itself (false: its host does, from [`ScriptRun::held_stick`]).
    sends_sticks: bool,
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
            handed: None,
            touched: [false; STICKS],
            sends_sticks: true,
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

    /// Leaves the sticks to the host, which sends [`ScriptRun::held_stick`] with its own inputs
    /// (the console: two writers of one stick would fight).
    pub fn leave_sticks_to_host(&mut self) {
        self.sends_sticks = false;
    }

    /// The stick a `MANCHE` holds now (numbered from 0) and its deflection.
    #[must_use]
    pub fn held_stick(&self) -> Option<(usize, [f64; 3])> {
        match self.wait {
            Wait::Stick { stick, axes, .. } => Some((stick, axes)),
            _ => None,
        }
    }

    /// How long the clock may run, from `now`, before the engine must be stepped again even if
    /// nothing happens: the end of a pause, the next refresh of a held stick; `max` otherwise.
    #[must_use]
    pub fn wake_in(&self, now: f64, max: f64) -> f64 {
        match self.wait {
            Wait::Until(t) => (t - now).clamp(0.0, max),
            Wait::Stick { until, .. } => (until - now).clamp(0.0, max.min(STICK_REFRESH_SECS)),
            Wait::Nothing | Wait::Motion { .. } | Wait::Stop { .. } => max,
        }
    }

    /// The next thing to do at time `now` (seconds on the host's clock). A [`ScriptStep::Line`]
    /// must be carried out through `session` before the next step; a failing line ends the run.
    pub fn step<P: ControllerPort>(&mut self, session: &mut Session<P>, now: f64) -> ScriptStep {
        if let Some((line, before)) = self.handed.take() {
            let id = session.last_motion_id();
            if id != before && session.motion_outcome(id) != MotionOutcome::NotAwaited {
                self.wait = Wait::Motion { id, line, since: now };
            } else if session.stop_pending() {
                self.wait = Wait::Stop { line, since: now };
            }
        }
        let held = self.held_stick().map(|(stick, _)| stick);
        let sends = self.sends_sticks;
        for stick in (0..STICKS).filter(|s| sends && self.touched[*s] && Some(*s) != held) {
            let _ = session.port().stick(stick, StickSample::default());
        }
        match self.wait {
            Wait::Motion { id, line, since } => match motion_end(session, id) {
                None if now - since > SCRIPT_MOTION_LIMIT_SECS => {
                    let _ = session.execute("STOP");
                    return ScriptStep::Failed(ScriptFailure {
                        line,
                        message: format!(
                            "the motion did not end within {SCRIPT_MOTION_LIMIT_SECS} s; the arm \
                             is held by a protective stop (REPRISE resumes)"
                        ),
                    });
                }
                None => return ScriptStep::Waiting,
                Some(Err(message)) => return ScriptStep::Failed(ScriptFailure { line, message }),
                Some(Ok(())) => {}
            },
            Wait::Until(t) if now < t => return ScriptStep::Waiting,
            Wait::Stop { line, since } if session.stop_pending() => {
                if now - since > STOP_CONFIRM_LIMIT_SECS {
                    return ScriptStep::Failed(ScriptFailure {
                        line,
                        message: format!(
                            "the controller did not confirm the STOP within {STOP_CONFIRM_LIMIT_SECS} s"
                        ),
                    });
                }
                return ScriptStep::Waiting;
            }
            Wait::Stick { stick, axes, until } => {
                let still = now < until;
                let sample = if still { StickSample { axes } } else { StickSample::default() };
                // Refused only for a stick that does not exist, which the parser rules out.
                if self.sends_sticks {
                    let _ = session.port().stick(stick, sample);
                }
                if still {
                    return ScriptStep::Waiting;
                }
            }
            Wait::Nothing | Wait::Until(_) | Wait::Stop { .. } => {}
        }
        self.wait = Wait::Nothing;
        self.next_line(session, now)
    }

    /// Hands out the next line that is not a comment, or carries out ATTEND and MANCHE itself.
    fn next_line<P: ControllerPort>(&mut self, session: &mut Session<P>, now: f64) -> ScriptStep {
        while self.next < self.lines.len() {
            let n = self.next + 1;
            self.next += 1;
            let line = self.lines[n - 1].clone();
            // The answer to `COORDONNEE ?` is three numbers, not a command (a comment or a blank
            // line before it is not the answer).
            let code = line.split('#').next().unwrap_or_default().trim();
            if session.prompt().is_some() && !code.is_empty() {
                self.handed = Some((n, session.last_motion_id()));
                return ScriptStep::Line(n, line);
            }
            match parse_line(&line) {
                Ok(None) => {}
                Ok(Some(Command::Attend(secs))) => {
                    self.wait = Wait::Until(now + secs.max(0.0));
                    return ScriptStep::Timed { line: n, text: line, answer: None };
                }
                Ok(Some(Command::Manche { stick, axes, secs }))
                    if (1..=STICKS).contains(&stick) =>
                {
                    let secs = secs.unwrap_or(1.0).max(0.0);
                    self.wait = Wait::Stick { stick: stick - 1, axes, until: now + secs };
                    self.touched[stick - 1] = true;
                    if self.sends_sticks {
                        let _ = session.port().stick(stick - 1, StickSample { axes });
                    }
                    let answer = format!(
                        "MANCHE {stick} ({}, {}, {}) for {} s",
                        fixed(axes[0], 2),
                        fixed(axes[1], 2),
                        fixed(axes[2], 2),
                        fixed(secs, 2)
                    );
                    return ScriptStep::Timed { line: n, text: line, answer: Some(answer) };
                }
                Ok(Some(_)) => {
                    self.handed = Some((n, session.last_motion_id()));
                    return ScriptStep::Line(n, line);
                }
                Err(e) => return ScriptStep::Failed(ScriptFailure::of(n, &e)),
            }
        }
        ScriptStep::Finished
    }
}

/// Whether automatic motion `id` ended, and how: the session's events first, then the
/// controller's snapshot (events can be lost, the snapshot has the last word).
fn motion_end<P: ControllerPort>(session: &mut Session<P>, id: u64) -> Option<Result<(), String>> {
    match session.motion_outcome(id) {
        MotionOutcome::Done | MotionOutcome::NotAwaited => Some(Ok(())),
        MotionOutcome::Failed(e) => Some(Err(e.to_string())),
        MotionOutcome::UnderWay => {
            let s = session.port().latest();
            let failed = |why: String| Some(Err(format!("the motion {why}")));
            match s.motion_state {
                _ if s.motion_id != id => None,
                MotionState::Done => Some(Ok(())),
                MotionState::Blocked(reason) => failed(reason.to_string()),
                MotionState::Refused(refusal) => failed(refusal.to_string()),
                MotionState::Stopped => failed("stopped before its end".to_owned()),
                MotionState::None | MotionState::Running => None,
            }
        }
    }
}

#[cfg(test)]
mod tests;
