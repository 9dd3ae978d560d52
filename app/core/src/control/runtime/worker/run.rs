//! The controller thread's loop. Before every tick and every request it reads what comes out of
//! band: a stop asked for, the lease generation in force, the operator's silence, a new cell,
//! the sticks' latest samples. In real time the loop is fixed-rate: it sleeps to the next
//! deadline, measures its lateness, and when it falls behind it skips the ticks whose time has
//! passed (counted in the timing) rather than running them late or replaying them in a burst: a
//! burst would command the drives several times within a period from readings taken at once. In simulated time it
//! runs as fast as possible for the time it was asked to advance. A panic in the controller
//! stops the drives and is published as a fault; the thread then only answers shutdown.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TryRecvError, TrySendError};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use super::super::holder_watch::HolderWatch;
use super::super::port::StickSlots;
use super::super::{
    Controller, Event, Fault, LoopTiming, Request, Snapshot, TimingStats, TraceSample,
};
use super::{Clock, Tagged};
use crate::cell::PreparedCell;
use crate::cell::prepared::RetiredCell;
use crate::control::execution::JointHardware;
use crate::control::periods::periods_in;
use crate::control::sticks::STICKS;

pub(super) struct Worker<H: JointHardware> {
    pub(super) controller: Controller<H>,
    pub(super) input: triple_buffer::Input<Snapshot>,
    pub(super) stops: Arc<AtomicU64>,
    pub(super) authority: Arc<AtomicU64>,
    pub(super) watch: HolderWatch,
    pub(super) cell: Arc<Mutex<Option<PreparedCell>>>,
    pub(super) retire: SyncSender<RetiredCell>,
    /// Cells replaced that the port has not taken back yet (room kept: pushing allocates
    /// nothing).
    pub(super) unretired: Vec<RetiredCell>,
    pub(super) sticks: triple_buffer::Output<StickSlots>,
    pub(super) sticks_seen: [u64; STICKS],
    pub(super) requests: Receiver<Tagged>,
    pub(super) events: SyncSender<Event>,
    pub(super) trace: SyncSender<TraceSample>,
}

/// The least the loop sleeps between two ticks: at a real-time priority a loop that never
/// sleeps would hold its core from every normal thread.
const BEHIND_PAUSE: Duration = Duration::from_micros(50);

/// When the next tick is due after one whose next deadline is `deadline`: at `deadline` if it
/// is still ahead of `now`; else at the first deadline of the grid ahead of `now`, the ones
/// passed over skipped (a tick whose time has passed is not run late, right behind the last:
/// two ticks are never closer than a period). Returns it and how many were skipped.
pub(super) fn next_deadline(deadline: Instant, now: Instant, period: Duration) -> (Instant, u64) {
    if deadline > now {
        return (deadline, 0);
    }
    let behind = now.duration_since(deadline).as_nanos();
    let period_ns = period.as_nanos().max(1);
    let missed = behind / period_ns + 1;
    let on_grid = u64::try_from(missed * period_ns).unwrap_or(u64::MAX);
    (deadline + Duration::from_nanos(on_grid), u64::try_from(missed).unwrap_or(u64::MAX))
}

/// At most this many requests are taken between two ticks (800 a second at 5 ms): four motion
/// checks of a searched arm, some 1.5 ms at their worst.
const REQUESTS_PER_PERIOD: usize = 4;

impl<H: JointHardware> Worker<H> {
    pub(super) fn run(mut self, clock: Clock) {
        let period = Duration::from_secs_f64(self.controller.config().execution_period_secs);
        let mut timing = LoopTiming::new(period.as_secs_f64());
        if clock == Clock::RealTime {
            timing.set_realtime_priority(super::super::priority::take_realtime_priority());
        }
        let mut credit: u64 = 0;
        let mut deadline = Instant::now();
        loop {
            // Requests: in simulated time with nothing to run, wait for one (a stop wakes the
            // worker within a period, since it does not travel through the queue).
            let wait =
                if clock == Clock::Simulated && credit == 0 { period } else { Duration::ZERO };
            let mut next =
                if wait.is_zero() { self.try_next() } else { self.requests.recv_timeout(wait) };
            let mut taken = 0;
            loop {
                if self.take_out_of_band(clock).is_err() {
                    return self.after_panic();
                }
                match next {
                    Ok((_, Request::Shutdown)) | Err(RecvTimeoutError::Disconnected) => {
                        // Whatever ends the worker, the drives are left at zero velocity.
                        let _ = self.guarded(|c| c.fault(Fault::WorkerGone));
                        self.publish(timing.final_stats());
                        return;
                    }
                    Ok((_, Request::Advance { secs })) => {
                        credit = credit.saturating_add(periods_in(secs, period.as_secs_f64()));
                    }
                    Ok((generation, request)) => {
                        if self.guarded(|c| c.handle_as(generation, &request)).is_err() {
                            return self.after_panic();
                        }
                        taken += 1;
                    }
                    Err(RecvTimeoutError::Timeout) => break,
                }
                // A burst waits for the next periods: the tick is not held back by it (a
                // motion's check can take a third of a millisecond on a searched arm), and no
                // period's events overflow the controller's buffer of them.
                if taken >= REQUESTS_PER_PERIOD {
                    break;
                }
                next = self.try_next();
            }
            if clock == Clock::Simulated && credit == 0 {
                self.publish(timing.stats());
                continue;
            }
            let woke = Instant::now();
            let lateness = woke.saturating_duration_since(deadline);
            let Ok(sample) = self.guarded(Controller::tick) else {
                return self.after_panic();
            };
            if clock == Clock::RealTime {
                timing.record(lateness, woke.elapsed());
            }
            if let Some(sample) = sample {
                let _ = self.trace.try_send(sample);
            }
            self.publish(timing.stats());
            match clock {
                Clock::Simulated => credit -= 1,
                Clock::RealTime => {
                    let now = Instant::now();
                    let (next, skipped) = next_deadline(deadline + period, now, period);
                    timing.skipped(skipped);
                    deadline = next;
                    std::thread::sleep(deadline.saturating_duration_since(now).max(BEHIND_PAUSE));
                }
            }
        }
    }

    fn try_next(&self) -> Result<Tagged, RecvTimeoutError> {
        self.requests.try_recv().map_err(|e| match e {
            TryRecvError::Empty => RecvTimeoutError::Timeout,
            TryRecvError::Disconnected => RecvTimeoutError::Disconnected,
        })
    }

    /// Takes what came out of band since the last look: a stop, the lease generation in force,
    /// the operator's silence (in real time), a new cell, the sticks' latest samples.
    fn take_out_of_band(&mut self, clock: Clock) -> Result<(), ()> {
        let seq = self.stops.load(Ordering::SeqCst);
        if seq > self.controller.snapshot().stop_seq {
            self.guarded(|c| c.protective_stop(seq))?;
        }
        if clock == Clock::RealTime && self.watch.take_silence() {
            // The silent holder's lease counts no more, here, whatever the host's loop still
            // thinks: its requests are refused until the host names a new lease.
            let held = self.controller.authority();
            let _ = self.authority.compare_exchange(
                held,
                super::REVOKED,
                Ordering::SeqCst,
                Ordering::SeqCst,
            );
            self.guarded(Controller::holder_silent)?;
        }
        let authority = self.authority.load(Ordering::SeqCst);
        if authority != self.controller.authority() {
            self.guarded(|c| c.set_authority(authority))?;
        }
        // Never waits: a console writing the slot now is read at the next tick.
        let new_cell = self.cell.try_lock().ok().and_then(|mut slot| slot.take());
        if let Some(prepared) = new_cell {
            let replaced = self.guarded(|c| c.set_prepared_cell(prepared))?;
            if self.unretired.len() < self.unretired.capacity() {
                self.unretired.push(replaced);
            } else {
                // The port has not taken four back: dropped here, the one thing left to do.
                drop(replaced);
            }
        }
        // Handed back to be dropped by the port's thread, as it has room for them.
        while let Some(retired) = self.unretired.pop() {
            if let Err(TrySendError::Full(retired) | TrySendError::Disconnected(retired)) =
                self.retire.try_send(retired)
            {
                self.unretired.push(retired);
                break;
            }
        }
        if self.sticks.update() {
            let slots = *self.sticks.output_buffer();
            let mut seen = self.sticks_seen;
            let recorded = self.guarded(|c| {
                for (stick, sample) in slots.fresh(&mut seen) {
                    c.record_stick(stick, sample);
                }
            });
            self.sticks_seen = seen;
            recorded?;
        }
        Ok(())
    }

    fn guarded<T>(&mut self, f: impl FnOnce(&mut Controller<H>) -> T) -> Result<T, ()> {
        catch_unwind(AssertUnwindSafe(|| f(&mut self.controller))).map_err(|_| ())
    }

    fn publish(&mut self, timing: TimingStats) {
        self.controller.set_timing(timing);
        for event in self.controller.drain_events() {
            let _ = self.events.try_send(event);
        }
        self.input.write(self.controller.snapshot());
    }

    /// After a panic the controller's state is suspect: stop the drives, publish the fault, and
    /// answer nothing but shutdown.
    fn after_panic(mut self) {
        let stopped = catch_unwind(AssertUnwindSafe(|| self.controller.fault(Fault::Panicked)));
        let mut snapshot = self.controller.snapshot();
        snapshot.fault = Some(Fault::Panicked);
        if stopped.is_err() {
            snapshot.motion = super::super::MotionKind::Idle;
        }
        self.input.write(snapshot);
        let _ = self.events.try_send(Event::Faulted(Fault::Panicked));
        while let Ok((_, request)) = self.requests.recv() {
            if request == Request::Shutdown {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_late_loop_skips_the_ticks_whose_time_has_passed() {
        let t0 = Instant::now();
        let period = Duration::from_millis(5);
        // On time: nothing skipped.
        assert_eq!(next_deadline(t0 + period, t0, period), (t0 + period, 0));
        // Late by a little: that tick is skipped, the next one is on the grid.
        let now = t0 + Duration::from_millis(3);
        assert_eq!(next_deadline(t0, now, period), (t0 + period, 1));
        // 12 ms past a deadline: the ticks of 0, 5 and 10 ms are skipped, the next at 15.
        let now = t0 + Duration::from_millis(12);
        assert_eq!(next_deadline(t0, now, period), (t0 + 3 * period, 3));
        // Exactly on one: it counts as passed.
        assert_eq!(next_deadline(t0, t0 + period, period), (t0 + 2 * period, 2));
    }
}
