//! Control as a lease (SPEC §8): one console session at a time holds it (two sessions of one
//! user are two consoles), takes it when nobody does,
//! hands it back, or takes it over deliberately (the holder is told); every other console
//! observes. The holder proves it is alive with every message (a heartbeat at least every
//! 50 ms); after [`LINK_TIMEOUT_SECS`] of silence the lease is lost, and the node takes a
//! latched protective stop (IEC 60204-1 category 2: the drives hold position). Times are the
//! node's clock, seconds, so that the rules are tested in simulated time.

use crate::wire::{ConsoleId, LeaseAsk, LeaseState};

/// How long the operator's console may be silent before its lease is lost, seconds.
pub const LINK_TIMEOUT_SECS: f64 = 0.200;

/// Why a lease request was refused, in words for the console.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LeaseError {
    /// Another console holds control.
    #[error("{0} holds control: observe, or take it over")]
    HeldBy(ConsoleId),
    /// This console does not hold control.
    #[error("this console does not hold control")]
    NotHolder,
}

/// What changed hands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LeaseChange {
    /// A console took control.
    Taken(ConsoleId),
    /// The holder handed it back.
    HandedBack(ConsoleId),
    /// A console took control from another, who is told.
    TakenOver {
        /// Who had it.
        from: ConsoleId,
        /// Who has it now.
        to: ConsoleId,
    },
    /// The holder fell silent: control is nobody's, and the arm is stopped.
    Lost(ConsoleId),
}

/// Who holds control, and when they were last heard.
#[derive(Debug, Clone, Default)]
pub struct Lease {
    holder: Option<(ConsoleId, f64)>,
    generation: u64,
}

impl Lease {
    /// Nobody holds control.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// The lease as the consoles see it.
    #[must_use]
    pub fn state(&self) -> LeaseState {
        LeaseState {
            holder: self.holder.as_ref().map(|(c, _)| c.clone()),
            generation: self.generation,
        }
    }

    /// Whether `console` holds control.
    #[must_use]
    pub fn holds(&self, console: &ConsoleId) -> bool {
        self.holder.as_ref().is_some_and(|(c, _)| c == console)
    }

    /// `console` was heard at `now`: the holder's silence starts again.
    pub fn heard(&mut self, console: &ConsoleId, now: f64) {
        if let Some((c, last)) = &mut self.holder
            && c == console
        {
            *last = last.max(now);
        }
    }

    /// `console` asks `ask` at `now`.
    ///
    /// # Errors
    /// [`LeaseError::HeldBy`] to take what another holds; [`LeaseError::NotHolder`] to hand
    /// back what this console does not hold.
    pub fn ask(
        &mut self,
        console: &ConsoleId,
        ask: LeaseAsk,
        now: f64,
    ) -> Result<Option<LeaseChange>, LeaseError> {
        let change = match (ask, self.holder.take()) {
            (LeaseAsk::Take | LeaseAsk::TakeOver, Some((c, last))) if &c == console => {
                // Already held: only heard.
                self.holder = Some((c, last.max(now)));
                return Ok(None);
            }
            (LeaseAsk::Take, Some((c, last))) => {
                self.holder = Some((c.clone(), last));
                return Err(LeaseError::HeldBy(c));
            }
            (LeaseAsk::Take | LeaseAsk::TakeOver, None) => LeaseChange::Taken(console.clone()),
            (LeaseAsk::TakeOver, Some((from, _))) => {
                LeaseChange::TakenOver { from, to: console.clone() }
            }
            (LeaseAsk::HandBack, Some((c, _))) if &c == console => {
                self.generation += 1;
                return Ok(Some(LeaseChange::HandedBack(c)));
            }
            (LeaseAsk::HandBack, held) => {
                self.holder = held;
                return Err(LeaseError::NotHolder);
            }
        };
        self.holder = Some((console.clone(), now));
        self.generation += 1;
        Ok(Some(change))
    }

    /// The holder loses control now, whenever it was last heard (the controller's own watch
    /// found it silent first).
    pub fn lose(&mut self) -> Option<LeaseChange> {
        let (c, _) = self.holder.take()?;
        self.generation += 1;
        Some(LeaseChange::Lost(c))
    }

    /// At `now`: the holder silent for longer than [`LINK_TIMEOUT_SECS`] loses control (and so
    /// does one last heard later than `now`: the clock went back).
    pub fn expire(&mut self, now: f64) -> Option<LeaseChange> {
        // A clock that went back cannot prove the holder alive: lost as well.
        let silent = self
            .holder
            .as_ref()
            .is_some_and(|(_, last)| now - last > LINK_TIMEOUT_SECS || now < *last);
        if !silent {
            return None;
        }
        let (c, _) = self.holder.take()?;
        self.generation += 1;
        Some(LeaseChange::Lost(c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn id(name: &str) -> ConsoleId {
        ConsoleId { user: name.to_owned(), session: "s1".to_owned() }
    }

    #[test]
    fn one_holder_at_a_time_and_a_take_over_the_holder_sees() {
        let mut lease = Lease::new();
        let (a, b) = (id("alice"), id("bob"));
        assert_eq!(lease.ask(&a, LeaseAsk::Take, 0.0), Ok(Some(LeaseChange::Taken(a.clone()))));
        assert_eq!(lease.ask(&b, LeaseAsk::Take, 0.01), Err(LeaseError::HeldBy(a.clone())));
        assert!(lease.holds(&a) && !lease.holds(&b));
        assert_eq!(lease.ask(&b, LeaseAsk::HandBack, 0.02), Err(LeaseError::NotHolder));
        assert!(lease.holds(&a), "a refused hand-back leaves the holder");
        let generation = lease.state().generation;
        assert_eq!(
            lease.ask(&b, LeaseAsk::TakeOver, 0.03),
            Ok(Some(LeaseChange::TakenOver { from: a.clone(), to: b.clone() }))
        );
        assert_eq!(lease.state().holder, Some(b.clone()));
        assert!(lease.state().generation > generation, "the holder sees the number move");
        assert_eq!(lease.ask(&b, LeaseAsk::HandBack, 0.04), Ok(Some(LeaseChange::HandedBack(b))));
        assert_eq!(lease.state().holder, None);
    }

    #[test]
    fn a_second_session_of_the_holders_user_keeps_nothing_alive() {
        let mut lease = Lease::new();
        let alice = id("alice");
        let other_window = ConsoleId { user: "alice".to_owned(), session: "s2".to_owned() };
        lease.ask(&alice, LeaseAsk::Take, 0.0).unwrap();
        for k in 1..=10 {
            lease.heard(&other_window, f64::from(k) * 0.05);
        }
        assert!(!lease.holds(&other_window));
        assert_eq!(lease.expire(0.21), Some(LeaseChange::Lost(alice)));
        assert_eq!(lease.ask(&other_window, LeaseAsk::HandBack, 0.3), Err(LeaseError::NotHolder));
    }

    #[test]
    fn the_holder_silent_for_200_ms_loses_control_and_anyone_else_is_never_heard_for_it() {
        let mut lease = Lease::new();
        let (a, b) = (id("alice"), id("bob"));
        lease.ask(&a, LeaseAsk::Take, 0.0).unwrap();
        // Heard every 50 ms: kept.
        for k in 1..=20 {
            let now = f64::from(k) * 0.05;
            lease.heard(&a, now);
            // Another console's messages do not keep the holder's lease alive.
            lease.heard(&b, now + 0.19);
            assert_eq!(lease.expire(now + 0.01), None);
        }
        // Silent from t = 1.0 s: kept at 1.2 s, lost just after.
        assert_eq!(lease.expire(1.2), None);
        assert_eq!(lease.expire(1.2001), Some(LeaseChange::Lost(a.clone())));
        assert_eq!(lease.state().holder, None);
        assert_eq!(lease.expire(5.0), None, "lost once");
        // A message from the lost console does not give it back: it takes it again.
        lease.heard(&a, 5.0);
        assert!(!lease.holds(&a));
        assert_eq!(lease.ask(&a, LeaseAsk::Take, 5.0), Ok(Some(LeaseChange::Taken(a.clone()))));
        // A clock that goes back loses it too.
        assert_eq!(lease.expire(4.9), Some(LeaseChange::Lost(a)));
    }
}
