//! The workstation's side of a script run from the Scripts menu: starting and ending it, and
//! advancing it each frame by what the runner ([`super::script_run`]) allows — each line carried
//! out as the console would, a failing line ending the run and saying where.

use web_time::Instant;

use super::script_run::{ScriptRun, ScriptStep};
use super::workstation::Workstation;

impl Workstation {
    /// Starts running a script (replacing one under way).
    pub fn start_script(&mut self, run: ScriptRun) {
        self.console.say(format!("script {}: started", run.name()), false);
        self.script = Some(run);
    }

    /// Ends the script under way, saying why.
    pub(super) fn end_script(&mut self, why: &str) {
        if let Some(run) = self.script.take() {
            self.console.say(format!("script {}: {why}", run.name()), false);
        }
    }

    /// The script under way, if any.
    #[must_use]
    pub fn script(&self) -> Option<&ScriptRun> {
        self.script.as_ref()
    }

    /// Advances the script under way by what can be done this frame.
    pub(super) fn step_script(&mut self) {
        let now = Instant::now();
        for _ in 0..100 {
            let Some(run) = self.script.as_mut() else { return };
            match run.step(now, self.snapshot.motion_id, self.snapshot.motion_state) {
                ScriptStep::Waiting => return,
                ScriptStep::Finished => {
                    self.end_script("finished");
                    return;
                }
                ScriptStep::Failed(why) => {
                    self.console.say(format!("script stopped at {why}"), true);
                    self.end_script("stopped");
                    return;
                }
                ScriptStep::Line(_, line) => {
                    let before = self.session.last_motion_id();
                    self.execute(&line);
                    if self.console.last_was_error() {
                        let n = self.script.as_ref().map_or(0, |r| r.progress().0);
                        self.console.say(format!("script stopped at line {n}"), true);
                        self.end_script("stopped");
                        return;
                    }
                    let after = self.session.last_motion_id();
                    if after != before
                        && let Some(run) = self.script.as_mut()
                    {
                        run.started_motion(after, now);
                        return;
                    }
                }
            }
        }
    }
}
