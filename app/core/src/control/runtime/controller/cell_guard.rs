//! The work cell in the controller, every strategy tick and never decimated: the distances of
//! every pair in range at the joint reference (where the arm is going: the measured arm lags
//! it), the velocity damper's limits handed to the coordination level for the period, and the
//! protective stop when a pair that is still closing comes within the stop distance. A pair
//! already within it may open again: motion that increases the distance leaves it.

use super::Controller;
use crate::cell::{CellModel, Monitor, Other, Proximity, damper};
use crate::control::execution::JointHardware;
use crate::control::runtime::Event;

/// A pair closes when its distance falls by more than this between two ticks, metres.
const CLOSING_M: f64 = 1e-5;

/// The controller's side of the work cell.
pub(in crate::control::runtime) struct CellGuard {
    cell: CellModel,
    monitor: Monitor,
    /// Each pair's distance at the last tick.
    previous: Vec<(usize, Other, f64)>,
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
        // The distances seen stay: an obstacle moved toward the arm closes its pair.
        let previous = self.cell.take().map(|g| g.previous).unwrap_or_default();
        self.cell = Some(CellGuard { cell, monitor, previous, scale: 1.0 });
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
        let closing = near.iter().find(|p| {
            p.distance <= stop
                && guard
                    .previous
                    .iter()
                    .find(|(b, o, _)| *b == p.body && *o == p.other)
                    .is_some_and(|(_, _, d)| p.distance < d - CLOSING_M)
        });
        let stop_at: Option<Proximity> = closing.copied();
        guard.previous.clear();
        guard.previous.extend(near.iter().map(|p| (p.body, p.other, p.distance)));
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
