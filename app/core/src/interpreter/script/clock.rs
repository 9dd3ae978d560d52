//! The clocks a script runs on, and the host that runs a script to its end on one of them:
//! [`SimulatedTime`] is the controller's own clock, which runs only when the host advances it
//! (`teleassist run`, the tests); [`RealTime`] is the wall clock, on which the controller runs by
//! itself (a script against a real-time controller). The console's Scripts menu steps the engine
//! once a frame on [`RealTime::now`] instead, so that the window never blocks.

use web_time::Instant;

use super::{ScriptFailure, ScriptRun, ScriptStep};
use crate::control::runtime::{ControllerConfig, ControllerPort, PortError, Request};
use crate::interpreter::Session;

/// The longest the clock runs between two steps while a motion is awaited, seconds: one strategy
/// period, so that a motion's end is seen at the tick it happens.
const WAIT_STEP_SECS: f64 = 0.02;

/// A clock for [`run_to_end`].
pub trait ScriptClock<P: ControllerPort> {
    /// The time now, seconds.
    fn now(&mut self, port: &mut P) -> f64;
    /// Lets about `secs` pass.
    ///
    /// # Errors
    /// [`PortError`] if the controller is gone.
    fn pass(&mut self, port: &mut P, secs: f64) -> Result<(), PortError>;
}

/// The controller's simulated time: it runs when the script waits, as fast as the machine allows.
#[derive(Debug, Clone, Copy, Default)]
pub struct SimulatedTime;

impl<P: ControllerPort> ScriptClock<P> for SimulatedTime {
    fn now(&mut self, port: &mut P) -> f64 {
        port.latest().time_secs
    }

    fn pass(&mut self, port: &mut P, secs: f64) -> Result<(), PortError> {
        // At least one execution period, so that time always moves on.
        let secs = secs.max(ControllerConfig::default().execution_period_secs);
        port.send(Request::Advance { secs })
    }
}

/// The wall clock, from the script's start.
#[derive(Debug, Clone, Copy)]
pub struct RealTime {
    start: Instant,
}

impl Default for RealTime {
    fn default() -> Self {
        Self { start: Instant::now() }
    }
}

impl RealTime {
    /// Seconds since the clock was made.
    #[must_use]
    pub fn now(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
}

#[cfg(not(target_arch = "wasm32"))]
impl<P: ControllerPort> ScriptClock<P> for RealTime {
    fn now(&mut self, _port: &mut P) -> f64 {
        Self::now(self)
    }

    fn pass(&mut self, _port: &mut P, secs: f64) -> Result<(), PortError> {
        std::thread::sleep(std::time::Duration::from_secs_f64(secs.clamp(0.001, 1.0)));
        Ok(())
    }
}

/// What a script run to its end prints.
#[derive(Debug, Clone, PartialEq)]
pub enum ScriptOutput {
    /// A line about to be carried out (numbered from 1), as written.
    Line(usize, String),
    /// An answer, or what the controller said meanwhile.
    Answer(String),
}

/// Runs the script `run` as a whole, as [`run_to_end`] does, and then, however it ended, puts
/// back the margins fine ones replaced (SPEC §7: fine margins end with the script).
///
/// # Errors
/// [`ScriptFailure`]: the first failing line and why.
pub fn run_script<P: ControllerPort, C: ScriptClock<P>>(
    run: &mut ScriptRun,
    session: &mut Session<P>,
    clock: &mut C,
    out: &mut dyn FnMut(ScriptOutput),
) -> Result<(), ScriptFailure> {
    let ended = run_to_end(run, session, clock, out);
    if let Some(said) = session.restore_usual_margins() {
        out(ScriptOutput::Answer(said));
    }
    ended
}

/// Runs `run` to its end on `clock`, carrying out each line through `session` and giving what
/// the console would show to `out`.
///
/// # Errors
/// [`ScriptFailure`]: the first failing line and why; the arm is left as that line left it.
pub fn run_to_end<P: ControllerPort, C: ScriptClock<P>>(
    run: &mut ScriptRun,
    session: &mut Session<P>,
    clock: &mut C,
    out: &mut dyn FnMut(ScriptOutput),
) -> Result<(), ScriptFailure> {
    loop {
        let now = clock.now(session.port());
        let step = run.step(session, now);
        let finished = step == ScriptStep::Finished;
        let failure = match step {
            ScriptStep::Waiting => {
                let secs = run.wake_in(now, WAIT_STEP_SECS);
                clock.pass(session.port(), secs).err().map(|e| ScriptFailure {
                    line: run.progress().0,
                    message: format!("the controller is gone: {e}"),
                })
            }
            ScriptStep::Line(n, line) => {
                out(ScriptOutput::Line(n, line.clone()));
                match session.execute(&line) {
                    Ok(answers) => answers.into_iter().for_each(|a| out(ScriptOutput::Answer(a))),
                    Err(e) => return Err(ScriptFailure::of(n, &e)),
                }
                None
            }
            ScriptStep::Timed { line, text, answer } => {
                out(ScriptOutput::Line(line, text));
                if let Some(a) = answer {
                    out(ScriptOutput::Answer(a));
                }
                None
            }
            ScriptStep::Finished => None,
            ScriptStep::Failed(f) => Some(f),
        };
        for notice in session.poll() {
            out(ScriptOutput::Answer(notice.text()));
        }
        if let Some(f) = failure {
            return Err(f);
        }
        if finished {
            return Ok(());
        }
    }
}
