//! The work cell in the controller, every strategy tick and never decimated: the distances of
//! every pair at the joint reference (where the arm is going), out to as far as the arm could
//! travel before it stopped, and at the measured joints (where it is: a lagging or overshooting
//! arm is guarded too), the smaller of the two deciding; the velocity damper's limits, within the
//! braking envelope, handed to the coordination level for the period; and the protective stop,
//! the last resort, taken when
//! - a pair that is still closing comes within the stop distance;
//! - a pair is found within it that was not there at the last tick (an obstacle put onto the arm,
//!   a stop distance raised past a pair, a number reused for another obstacle), other than the
//!   pairs of a part the gripper has just taken or set down, which nothing moved;
//! - a pair closes faster than the braking envelope allows, by the arm's own motion (an obstacle
//!   put in its way too near for the braking): it can no longer stop before the stop distance
//!   (an edit of the cell is not a speed: on the tick after one, only the two rules above apply).
//!
//! A pair already within it may open again: motion that increases the distance leaves it; a
//! pair within it that creeps nearer, however slowly, takes the stop once it has crept
//! [`CREEP_M`] in all. While no motion is asked and the reference still comes to rest after a
//! stop, what it closes is that stop's braking: no second stop is taken for it.

use super::Controller;
use crate::cell::damper::{self, Limit};
use crate::cell::prepared::{CellChange, Changed, RetiredCell};
use crate::cell::{CellModel, Monitor, Other, PreparedCell, Proximity};
use crate::control::coordination::PLANNING_ACCEL_FRACTION;
use crate::control::coordination::envelope::{
    ENVELOPE_SHARE, FULL_OVER_PLANNED, braking_rate, stopping_speed,
};
use crate::control::execution::JointHardware;
use crate::control::runtime::Event;
use crate::robot::ArmModel;

/// A pair closes when its distance falls by more than this between two ticks, metres.
const CLOSING_M: f64 = 1e-5;

/// How much faster than the braking envelope allows a pair must close, metres a tick, before it
/// is judged unable to stop: the envelope, held at the reference, leaves the measured geometry's
/// noise (curvature of a slide, f32) well under this.
const BRAKING_SLACK_M: f64 = 5e-4;

/// What the measured arm's distances are allowed of noise, metres: the encoders' last count at
/// the tool (some 0.03 mm) and the servo's settling after a stop (some 0.25 mm).
const MEASURED_SLACK_M: f64 = 5e-4;

/// The pairs a tick may see, with room to spare: every body against every obstacle and every
/// other body.
const PAIRS_KEPT: usize = (crate::cell::HELD + 1) * (crate::cell::model::MAX_OBSTACLES + 8);

/// The controller's side of the work cell.
pub(in crate::control::runtime) struct CellGuard {
    cell: CellModel,
    monitor: Monitor,
    /// Each pair as the last tick saw it.
    previous: Vec<Seen>,
    /// This tick's pairs and what they were seen with: kept, so that a tick allocates nothing
    /// once they have grown.
    near: Vec<Proximity>,
    near_measured: Vec<Proximity>,
    /// Each piece of the arm against the bodies it is checked with, for the damper alone.
    pieces: Vec<Proximity>,
    limits: Vec<Limit>,
    seen: Vec<Seen>,
    scratch: crate::cell::Scratch,
    /// The stop distance at the last tick, metres.
    previous_stop: f64,
    /// The obstacle the gripper took or let go of with this cell, until the next tick: its
    /// pairs (and the held part's) are new without anything having moved, a part taken off the
    /// table it rests on, fingers round a part set down.
    handed_over: Option<usize>,
    /// What the cells since the last tick changed: for those pairs a change of distance is an
    /// edit, not a speed.
    changed: Changed,
    /// The smallest share of the rates the damper left this period.
    pub(super) scale: f64,
}

/// How much a pair within the stop distance may creep nearer in all, however slowly, metres.
const CREEP_M: f64 = 5e-4;

/// A pair as a tick saw it.
#[derive(Debug, Clone, Copy)]
struct Seen {
    body: usize,
    other: Other,
    distance: f64,
    /// While within the stop distance, the farthest it has been since it came within (so that
    /// a creep too slow for any one tick adds up); infinite outside.
    open: f64,
}

impl CellGuard {
    /// The stop distance in force, metres.
    pub(super) fn stop_distance(&self) -> f64 {
        self.monitor.stop_distance()
    }

    /// The floor alone, guarded from the controller's first tick.
    pub(super) fn floor_only(model: &ArmModel) -> Self {
        let cell = CellModel::floor_only();
        let monitor = Monitor::new(model, &cell);
        let previous_stop = monitor.stop_distance();
        let mut changed = Changed::none();
        changed.margins = true;
        Self {
            cell,
            monitor,
            previous: Vec::with_capacity(PAIRS_KEPT),
            near: Vec::with_capacity(PAIRS_KEPT),
            near_measured: Vec::with_capacity(PAIRS_KEPT),
            pieces: Vec::with_capacity(PAIRS_KEPT),
            limits: Vec::with_capacity(damper::LIMITS_KEPT),
            seen: Vec::with_capacity(PAIRS_KEPT),
            scratch: crate::cell::Scratch::default(),
            previous_stop,
            handed_over: None,
            changed,
            scale: 1.0,
        }
    }

    /// Keeps this tick's pairs as the next one's last seen, each with the farthest it has been
    /// since it came within its stop distance.
    fn remember(&mut self, near: &[Proximity], braking: bool) {
        let mut seen = std::mem::take(&mut self.seen);
        seen.clear();
        seen.extend(near.iter().map(|p| {
            let before = self.previous.iter().find(|s| s.body == p.body && s.other == p.other);
            // While the stop brakes, a creep counts from where the braking leaves the pair.
            let open = if p.distance > self.monitor.stop_for(p.body, p.other) {
                f64::INFINITY
            } else if braking {
                p.distance
            } else {
                before.map_or(p.distance, |s| {
                    if s.open.is_finite() { s.open.max(p.distance) } else { p.distance }
                })
            };
            Seen { body: p.body, other: p.other, distance: p.distance, open }
        }));
        // The last tick's buffer becomes the next one's.
        self.seen = std::mem::replace(&mut self.previous, seen);
    }

    /// Whether `p`'s distance changed by an edit: its obstacle, or the held part if it moved.
    fn edited(&self, p: &Proximity) -> bool {
        let held = self.cell.held();
        self.changed.margins
            || matches!(p.other, Other::Obstacle(n) if self.changed.covers_obstacle(n))
            || (p.body == crate::cell::HELD
                && held.is_some_and(|n| self.changed.covers_obstacle(n)))
    }
}

impl<H: JointHardware> Controller<H> {
    /// The work cell to keep the arm out of (the newest one replaces the last); `false` and no
    /// change if it is not valid ([`CellModel::is_valid`]: the floor missing, a number that is
    /// not finite, margins that do not make sense). Builds its monitor here, in the caller's
    /// thread: the real-time thread's port prepares it apart ([`PreparedCell`]).
    pub fn set_cell(&mut self, cell: CellModel) -> bool {
        if !cell.is_valid() {
            return false;
        }
        let prepared =
            PreparedCell::new(&self.model, Some(&self.cell.cell), Some(&self.cell.monitor), cell);
        drop(self.set_prepared_cell(prepared));
        true
    }

    /// Swaps in a cell prepared off the real-time loop (checked valid by whoever prepared it);
    /// returns the one it replaces, with its monitor and the change's lists, for the caller to
    /// drop where dropping costs nothing. Allocates and frees nothing.
    pub fn set_prepared_cell(&mut self, prepared: PreparedCell) -> RetiredCell {
        let PreparedCell { cell, monitor, change } = prepared;
        let CellChange { changed, held_changed, handed_over, .. } = &change;
        let guard = &mut self.cell;
        // The distances seen stay, so that an obstacle moved toward the arm closes its pair; but
        // not those of an obstacle whose number now names another (a new name or kind of
        // shape), nor the held part's when what is held changed.
        guard.previous.retain(|seen| {
            let obstacle = match seen.other {
                Other::Obstacle(n) => Some(n),
                Other::Body(_) => None,
            };
            change.keeps(seen.body, obstacle)
        });
        // Cells that come before a tick add up: the exemptions are those since the last tick.
        if *held_changed {
            guard.handed_over = handed_over.or(guard.handed_over);
        }
        guard.changed.absorb(changed);
        let old_cell = std::mem::replace(&mut guard.cell, cell);
        let old_monitor = std::mem::replace(&mut guard.monitor, monitor);
        self.margins_changed();
        RetiredCell { cell: old_cell, monitor: old_monitor, change }
    }

    /// The cell in force.
    #[must_use]
    pub fn cell(&self) -> &CellModel {
        &self.cell.cell
    }

    /// The cell in force and its monitor (for a port that prepares the next apart).
    #[must_use]
    pub fn cell_and_monitor(&self) -> (&CellModel, &Monitor) {
        (&self.cell.cell, &self.cell.monitor)
    }

    /// One strategy tick of the cell: distances, the damper's limits, the stop.
    pub(super) fn guard_cell(&mut self) {
        let period = self.config.strategy_period_secs;
        let guard = &mut self.cell;
        let q = self.coordination.reference();
        let measured = self.snapshot.joints;
        let (stop, influence) = (guard.monitor.stop_distance(), guard.monitor.influence_distance());
        // As far as any point of the arm could travel before it stopped, were its rates to grow
        // by a period's acceleration first.
        let accel = self.model.servo.accel_rad_s2 * PLANNING_ACCEL_FRACTION;
        let rate = self.coordination.rate();
        let reachable = rate.abs() + accel * period;
        let beta = braking_rate(&rate, &accel);
        let pose = self.model.forward(&q);
        let speed = guard.monitor.point_speed_bound(&self.model, &q, &pose, &reachable);
        // A pair just beyond it at this tick may be a period nearer at the next.
        let reach = stop
            + damper::ARRIVAL_M
            + speed
                * (2.0 * period + 1.0 / (2.0 * ENVELOPE_SHARE * braking_rate(&reachable, &accel)));
        let mut near = std::mem::take(&mut guard.near);
        let mut near_measured = std::mem::take(&mut guard.near_measured);
        guard.limits.clear();
        guard.monitor.proximities_within(&self.model, &q, reach, &mut guard.scratch, &mut near);
        // The arm's pieces against its other bodies (a pair's nearest points follow one piece).
        guard.monitor.self_pieces_within(reach, &guard.scratch, &mut guard.pieces);
        damper::limits_into(&pose, &near, &guard.monitor, &mut guard.limits);
        damper::limits_into(&pose, &guard.pieces, &guard.monitor, &mut guard.limits);
        guard.monitor.proximities_within(
            &self.model,
            &measured,
            influence,
            &mut guard.scratch,
            &mut near_measured,
        );
        guard.monitor.self_pieces_within(influence, &guard.scratch, &mut guard.pieces);
        // The measured arm less its tolerance: it limits and decides where it is nearer than
        // the reference by more than an encoder's count and the servo's settling.
        for m in near_measured.iter_mut().chain(guard.pieces.iter_mut()) {
            m.distance += MEASURED_SLACK_M;
        }
        let measured_pose = self.model.forward(&measured);
        damper::limits_into(&measured_pose, &near_measured, &guard.monitor, &mut guard.limits);
        damper::limits_into(&measured_pose, &guard.pieces, &guard.monitor, &mut guard.limits);
        self.coordination.set_limits(&guard.limits);
        // Each pair at the nearer of the reference and the measured arm.
        for m in &near_measured {
            match near.iter_mut().find(|p| p.body == m.body && p.other == m.other) {
                Some(p) if m.distance < p.distance => *p = *m,
                Some(_) => {}
                None => near.push(*m),
            }
        }
        near.sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance));
        guard.near_measured = near_measured;
        // What the operator is shown: the nearest pair within the influence distance that is not
        // at rest (sorted nearest first).
        self.snapshot.nearest =
            near.iter().find(|p| !p.resting && p.distance <= influence).copied();
        self.snapshot.cell_scale = guard.scale;
        guard.scale = 1.0;
        let handed_over = guard.handed_over.take();
        // No motion asked, the reference still coming to rest after a stop: what a pair closes
        // then is the stop's own braking, which another stop could not shorten (a REPRISE given
        // while it brakes would otherwise be met by a second stop at once).
        let braking = self.active.is_none() && self.coordination.rate().amax() > 0.0;
        let guard = &self.cell;
        let stop_at: Option<Proximity> = near
            .iter()
            .find(|p| {
                // Each pair at its own stop distance (the arm's own pairs at the default's).
                let stop = guard.monitor.stop_for(p.body, p.other);
                let previous_stop = if crate::cell::proximity::is_own(p.body, p.other) {
                    crate::cell::proximity::own_stop(guard.previous_stop)
                } else {
                    guard.previous_stop
                };
                // A part just taken or set down: its pairs are new, nothing moved.
                let taken_or_set_down = handed_over.is_some()
                    && (p.body == crate::cell::HELD
                        || Some(p.other) == handed_over.map(Other::Obstacle));
                let seen = guard.previous.iter().find(|s| s.body == p.body && s.other == p.other);
                // Within the stop distance and nearer in all than its farthest since: a creep.
                let creeping = !braking && seen.is_some_and(|s| p.distance < s.open - CREEP_M);
                match seen.map(|s| s.distance) {
                    // In range and within the stop distance at once: put there, not driven.
                    None => p.distance <= stop && !p.resting && !taken_or_set_down,
                    Some(d) => {
                        let closing = d - p.distance;
                        // Put within the stop distance by the cell's change (an obstacle moved
                        // onto the arm, the distance raised past the pair).
                        let edited = guard.edited(p);
                        let newly_within = edited
                            && d > previous_stop + CLOSING_M
                            && !p.resting
                            && !taken_or_set_down;
                        // Closing faster than the joints' full braking could stop it from, by
                        // the arm's own motion: it can no longer stop before the stop distance.
                        let allowed =
                            stopping_speed(d - stop, beta * FULL_OVER_PLANNED, period) * period;
                        let outrunning = !braking && !edited && closing > allowed + BRAKING_SLACK_M;
                        let driven_in = !braking && closing > CLOSING_M;
                        (p.distance <= stop && (driven_in || newly_within || creeping))
                            || outrunning
                    }
                }
            })
            .copied();
        let guard = &mut self.cell;
        guard.changed.clear();
        guard.remember(&near, braking);
        guard.near = near;
        guard.previous_stop = stop;
        if let Some(p) = stop_at
            && !self.snapshot.stopped
        {
            self.latch();
            self.snapshot.cell_stop = Some(p);
            self.push(Event::CellStop(p));
        }
    }
}

#[cfg(test)]
mod tests;
