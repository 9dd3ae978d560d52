//! STOP and REPRISE as the session carries them out. STOP goes to the controller out of band
//! (`ControllerPort::stop`), ends the coordinations and drops a pending question; the console
//! says the arm is stopped only once the controller's snapshot shows the stop taken, and says so
//! plainly, with the fault if there is one, when that does not come within two strategy periods.
//! REPRISE asks the controller to clear the latched stop (and a fault whose cause is gone),
//! naming the stop epoch it resumes from.

use web_time::Instant;

use super::events::Notice;
use super::{Session, Waiting};
use crate::control::runtime::{ControllerPort, Request};
use crate::interpreter::error::{InterpretError, Spot};

/// How long a STOP waits for its confirmation before the session stops waiting, seconds.
const STOP_FORGET_SECS: f64 = 3.0;

/// A stop asked for, waiting for the controller's confirmation.
#[derive(Debug, Clone, Copy)]
pub(super) struct StopWait {
    /// The stop's number.
    seq: u64,
    /// When it was asked for, on the console's clock.
    since: Instant,
    /// When it was asked for, on the controller's clock (its latest snapshot then), seconds.
    asked_secs: f64,
    /// Whether the operator was already told it is late.
    warned: bool,
}

/// Whether a line is STOP (whatever else the console is waiting for).
pub(super) fn is_stop(line: &str) -> bool {
    let code = line.split('#').next().unwrap_or_default();
    let mut words = code.split_whitespace();
    matches!((words.next(), words.next()), (Some(w), None) if w.eq_ignore_ascii_case("STOP"))
}

impl<P: ControllerPort> Session<P> {
    /// STOP: a protective stop, out of band; every coordination ends, a pending question is
    /// dropped. Returns what the console says now; the confirmation follows (see `poll`).
    pub fn stop(&mut self) -> Vec<String> {
        self.pending = None;
        self.coordinations.clear();
        self.sticks_id = None;
        self.goal = None;
        let asked_secs = self.port.latest().time_secs;
        let mut said = match self.port.stop() {
            Ok(seq) => {
                let since = Instant::now();
                self.stop_wait = Some(StopWait { seq, since, asked_secs, warned: false });
                while let Some(event) = self.port.poll_event() {
                    self.on_event(event);
                }
                self.check_stop();
                if self.stop_wait.is_some() && self.waiting == Waiting::Console {
                    vec!["STOP sent to the controller".to_owned()]
                } else {
                    Vec::new()
                }
            }
            Err(_) => vec![format!("STOP: {}", self.port.stop_failure())],
        };
        // Only once the stop is asked: putting the margins back rebuilds the cell.
        said.extend(self.restore_usual_margins());
        said
    }

    /// How long the controller took to take the last stop confirmed, on its own clock, seconds.
    #[must_use]
    pub fn stop_latency_secs(&self) -> Option<f64> {
        self.stop_latency
    }

    /// Looks for the confirmation of the stop asked for.
    pub(super) fn check_stop(&mut self) {
        let Some(mut wait) = self.stop_wait else { return };
        let s = self.port.latest();
        let elapsed = wait.since.elapsed().as_secs_f64();
        if s.stop_seq >= wait.seq {
            self.stop_wait = None;
            let latency = (s.stop_time_secs - wait.asked_secs).max(0.0);
            self.stop_latency = Some(latency);
            let after = if self.waiting == Waiting::Console {
                format!(" (taken {} ms after it was asked)", super::report::fixed(latency * 1e3, 0))
            } else {
                String::new()
            };
            self.notices.push(Notice::Say(format!(
                "STOP: every coordination ended, the sticks released; the arm is held by a \
                 protective stop{after}. REPRISE resumes"
            )));
        } else if elapsed > STOP_FORGET_SECS {
            // Never confirmed (a controller that restarted counts its stops afresh): the state
            // the console shows is all it knows; REPRISE names that.
            self.stop_wait = None;
            self.notices.push(Notice::Warn(format!(
                "STOP: no confirmation in {} s; the controller's state shows the arm {}",
                super::report::fixed(STOP_FORGET_SECS, 0),
                if s.stopped { "held by a protective stop" } else { "not stopped" }
            )));
        } else if !wait.warned && elapsed > Self::stop_confirm_secs() {
            wait.warned = true;
            self.stop_wait = Some(wait);
            let fault = s.fault.map_or_else(String::new, |f| format!("; FAULT: {f}"));
            self.notices.push(Notice::Warn(format!(
                "STOP: the controller has not confirmed the stop within {} ms{fault}",
                super::report::fixed(Self::stop_confirm_secs() * 1e3, 0)
            )));
        }
    }

    /// Whether a STOP this session gave is not confirmed yet by the controller's state.
    pub fn stop_pending(&mut self) -> bool {
        self.check_stop();
        self.stop_wait.is_some()
    }

    /// REPRISE: asks the controller to clear the protective stop and the fault, naming the
    /// stop epoch of the latest state, which this console has seen. Refused while its own STOP
    /// is not confirmed: its epoch is not known yet, and a latch the console has not seen is
    /// never undone by it.
    pub(super) fn reprise(&mut self) -> Result<Vec<String>, InterpretError> {
        if self.stop_pending() {
            return Err(Spot { word: "REPRISE".into(), column: 1 }.error(
                "REPRISE",
                "the controller has not confirmed the STOP yet: REPRISE once it says the arm is held",
            ));
        }
        let epoch = self.port.latest().stop_epoch;
        self.port.send(Request::Resume { epoch }).map_err(|e| {
            Spot { word: "REPRISE".into(), column: 1 }.error("REPRISE", e.to_string())
        })?;
        Ok(Vec::new())
    }
}

#[cfg(test)]
mod tests {
    use super::is_stop;

    #[test]
    fn stop_is_known_in_any_case_with_a_comment() {
        assert!(is_stop("STOP"));
        assert!(is_stop("  stop  # now"));
        assert!(!is_stop("STOP 3"));
        assert!(!is_stop("STOPPE"));
        assert!(!is_stop("# STOP"));
    }
}
