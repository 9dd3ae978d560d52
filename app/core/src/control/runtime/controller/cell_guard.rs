//! The work cell in the controller, every strategy tick and never decimated: the distances of
//! every pair in range at the joint reference (where the arm is going: the measured arm lags
//! it), the velocity damper's limits handed to the coordination level for the period, and the
//! protective stop, taken when
//! - a pair that is still closing comes within the stop distance;
//! - a pair is found within it that was not there at the last tick (an obstacle put onto the arm,
//!   a stop distance raised past a pair, a number reused for another obstacle), other than the
//!   pairs of a part the gripper has just taken or set down, which nothing moved;
//! - a pair closes so fast that its braking distance no longer fits: at its speed it would be
//!   within the stop distance before the next tick and the servo's lag after it have passed.
//!
//! A pair already within it may open again: motion that increases the distance leaves it.

use super::Controller;
use crate::cell::{CellModel, Monitor, Other, Proximity, damper};
use crate::control::execution::JointHardware;
use crate::control::runtime::Event;
use crate::memory::ObstacleShape;

/// A pair closes when its distance falls by more than this between two ticks, metres.
const CLOSING_M: f64 = 1e-5;

/// The periods a pair's braking takes at its closing speed: the next tick's and the servo's lag.
const BRAKING_PERIODS: f64 = 2.0;

/// The controller's side of the work cell.
pub(in crate::control::runtime) struct CellGuard {
    cell: CellModel,
    monitor: Monitor,
    /// Each pair's distance at the last tick.
    previous: Vec<(usize, Other, f64)>,
    /// The stop distance at the last tick, metres.
    previous_stop: f64,
    /// The obstacle the gripper took or let go of with this cell, until the next tick: its
    /// pairs (and the held part's) are new without anything having moved, a part taken off the
    /// table it rests on, fingers round a part set down.
    handed_over: Option<usize>,
    /// The smallest share of the rates the damper left this period.
    pub(super) scale: f64,
}

impl<H: JointHardware> Controller<H> {
    /// The work cell to keep the arm out of (the newest one replaces the last); `false` and no
    /// change if it has a number that is not finite or margins that do not make sense.
    pub fn set_cell(&mut self, cell: CellModel) -> bool {
        if !cell.is_valid() {
            return false;
        }
        let monitor = match &self.cell {
            Some(g) => g.monitor.with_cell(&cell),
            None => Monitor::new(&self.model, &cell),
        };
        self.set_monitored_cell(cell, monitor);
        true
    }

    /// The same, with its monitor built already (off the real-time loop, by the thread's port).
    pub fn set_monitored_cell(&mut self, cell: CellModel, monitor: Monitor) {
        // The distances seen stay, so that an obstacle moved toward the arm closes its pair; but
        // not those of an obstacle whose number now names another (a new name or shape).
        let held = |c: &CellModel| c.obstacles.iter().find(|o| o.held).map(|o| o.number);
        let (mut previous, previous_stop, handed_over) = match self.cell.take() {
            Some(g) => {
                let handed_over =
                    (held(&g.cell) != held(&cell)).then(|| held(&g.cell).or(held(&cell)));
                fn of(c: &CellModel, n: usize) -> Option<(&String, &ObstacleShape)> {
                    c.obstacles.iter().find(|o| o.number == n).map(|o| (&o.name, &o.shape))
                }
                let same = |n: usize| of(&g.cell, n).is_some_and(|old| of(&cell, n) == Some(old));
                let kept = g
                    .previous
                    .into_iter()
                    .filter(|(_, other, _)| match other {
                        Other::Obstacle(n) => same(*n),
                        Other::Body(_) => true,
                    })
                    .collect();
                (kept, g.monitor.stop_distance(), handed_over.flatten())
            }
            None => (Vec::new(), monitor.stop_distance(), None),
        };
        previous.shrink_to_fit();
        self.cell =
            Some(CellGuard { cell, monitor, previous, previous_stop, handed_over, scale: 1.0 });
    }

    /// The cell in force.
    #[must_use]
    pub fn cell(&self) -> Option<&CellModel> {
        self.cell.as_ref().map(|g| &g.cell)
    }

    /// One strategy tick of the cell: distances, the damper's limits, the stop.
    pub(super) fn guard_cell(&mut self) {
        let Some(guard) = self.cell.as_mut() else { return };
        let q = self.coordination.reference();
        let near = guard.monitor.proximities(&self.model, &q);
        let (stop, influence) = (guard.monitor.stop_distance(), guard.monitor.influence_distance());
        let pose = self.model.forward(&q);
        self.coordination.set_limits(&damper::limits(&pose, &near, stop, influence));
        // What the operator is shown: the nearest pair that is not at rest (sorted nearest first).
        self.snapshot.nearest = near.iter().find(|p| !p.resting).copied();
        self.snapshot.cell_scale = guard.scale;
        guard.scale = 1.0;
        let handed_over = guard.handed_over.take();
        let stop_at: Option<Proximity> = near
            .iter()
            .find(|p| {
                // A part just taken or set down: its pairs are new, nothing moved.
                let taken_or_set_down = handed_over.is_some()
                    && (p.body == crate::cell::HELD
                        || Some(p.other) == handed_over.map(Other::Obstacle));
                let before = guard
                    .previous
                    .iter()
                    .find(|(b, o, _)| *b == p.body && *o == p.other)
                    .map(|(_, _, d)| *d);
                match before {
                    // In range and within the stop distance at once: put there, not driven.
                    None => p.distance <= stop && !p.resting && !taken_or_set_down,
                    Some(d) => {
                        let closing = d - p.distance;
                        let newly_within =
                            d > guard.previous_stop && !p.resting && !taken_or_set_down;
                        // Closing at closing / period, it covers this before it can be held.
                        let braking = closing * BRAKING_PERIODS;
                        (p.distance <= stop && (closing > CLOSING_M || newly_within))
                            || (closing > CLOSING_M && p.distance - braking < stop)
                    }
                }
            })
            .copied();
        guard.previous.clear();
        guard.previous.extend(near.iter().map(|p| (p.body, p.other, p.distance)));
        guard.previous_stop = stop;
        if let Some(p) = stop_at
            && !self.snapshot.stopped
        {
            let seq = self.snapshot.stop_seq;
            self.protective_stop(seq);
            self.snapshot.cell_stop = Some(p);
            self.push(Event::CellStop(p));
        }
    }
}
