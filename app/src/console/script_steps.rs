//! The workstation's side of a script run from the Scripts menu: starting and ending it, and
//! stepping the script engine ([`crate::interpreter::script`]) once a frame on the wall clock —
//! each line carried out as the console would, a failing line ending the run and saying where.
//! It is the engine `teleassist run` uses, on another clock.

use super::workstation::Workstation;
use crate::interpreter::script::{RealTime, ScriptRun, ScriptStep};

impl Workstation {
    /// Starts running a script (replacing one under way).
    pub fn start_script(&mut self, mut run: ScriptRun) {
        self.console.say(format!("script {}: started", run.name()), false);
        // The workstation sends the sticks, the script's MANCHE among them (see `send_sticks`).
        run.leave_sticks_to_host();
        self.script = Some((run, RealTime::default()));
    }

    /// Ends the script under way, saying why.
    pub(super) fn end_script(&mut self, why: &str) {
        if let Some((run, _)) = self.script.take() {
            // A stick the script held is let go as the operator would: a zero.
            if let Some((stick, _)) = run.held_stick() {
                let _ = self
                    .session
                    .port()
                    .stick(stick, crate::control::sticks::StickSample::default());
            }
            self.console.say(format!("script {}: {why}", run.name()), false);
            // Fine margins end with the script, however it ends.
            if let Some(said) = self.session.restore_usual_margins() {
                self.console.say(said, false);
            }
        }
    }

    /// The script under way, if any.
    #[must_use]
    pub fn script(&self) -> Option<&ScriptRun> {
        self.script.as_ref().map(|(run, _)| run)
    }

    /// Advances the script under way by what can be done this frame.
    pub(super) fn step_script(&mut self) {
        for _ in 0..100 {
            let Some((run, clock)) = self.script.as_mut() else { return };
            match run.step(&mut self.session, clock.now()) {
                ScriptStep::Waiting => return,
                ScriptStep::Finished => {
                    self.end_script("finished");
                    return;
                }
                ScriptStep::Failed(failure) => {
                    self.console.say(format!("script stopped at {failure}"), true);
                    self.end_script("stopped");
                    return;
                }
                ScriptStep::Timed { text, answer, .. } => {
                    self.console.echo(&text);
                    if let Some(answer) = answer {
                        self.console.say(answer, false);
                    }
                }
                ScriptStep::Line(n, line) => {
                    if !self.carry_out(&line) {
                        self.console.say(format!("script stopped at line {n}"), true);
                        self.end_script("stopped");
                        return;
                    }
                }
            }
        }
    }
}
