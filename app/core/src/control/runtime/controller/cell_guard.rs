//! The work cell in the controller, every strategy tick and never decimated: the distances of
//! every pair in range at the joint reference (where the arm is going: the measured arm lags
//! it), the velocity damper's limits handed to the coordination level for the period, and the
//! protective stop, taken when
//! - a pair that is still closing comes within the stop distance;
//! - a pair is found within it that was not there at the last tick (an obstacle put onto the arm,
//!   a stop distance raised past a pair, a number reused for another obstacle), other than the
//!   pairs of a part the gripper has just taken or set down, which nothing moved;
//! - a pair closes faster than the damper lets it, by the arm's own motion, so fast that its
//!   braking distance no longer fits: at its speed it would be within the stop distance before
//!   the next tick and the servo's lag after it have passed (an edit of the cell is not a
//!   speed: on the tick after one, only the two rules above apply).
//!
//! A pair already within it may open again: motion that increases the distance leaves it; a
//! pair within it that creeps nearer, however slowly, takes the stop once it has crept
//! [`CREEP_M`] in all.

use super::Controller;
use crate::cell::{CellModel, Monitor, Other, Proximity, damper};
use crate::control::execution::JointHardware;
use crate::control::runtime::Event;
use crate::memory::ObstacleShape;

/// A pair closes when its distance falls by more than this between two ticks, metres.
const CLOSING_M: f64 = 1e-5;

/// The periods a pair's braking takes at its closing speed: the next tick's and the servo's lag.
const BRAKING_PERIODS: f64 = 2.0;

/// How much faster than the damper allows a pair must close, metres a tick, before its braking
/// is judged: the damper's own limit, held at the reference, leaves the measured geometry's
/// noise (curvature of a slide, f32) well under this.
const BRAKING_SLACK_M: f64 = 5e-4;

/// The controller's side of the work cell.
pub(in crate::control::runtime) struct CellGuard {
    cell: CellModel,
    monitor: Monitor,
    /// Each pair as the last tick saw it.
    previous: Vec<Seen>,
    /// This tick's pairs and what they were seen with: kept, so that a tick allocates nothing
    /// once they have grown.
    near: Vec<Proximity>,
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

/// What new cells changed since the last tick.
#[derive(Debug, Clone, Default)]
struct Changed {
    /// The margins (every pair's distances and stop distance).
    margins: bool,
    /// The obstacles new, moved, turned or reshaped.
    obstacles: Vec<usize>,
}

impl Changed {
    /// What `new` changes from `old` (everything when there was none).
    fn between(old: Option<&CellModel>, new: &CellModel) -> Self {
        let Some(old) = old else { return Self { margins: true, obstacles: Vec::new() } };
        let obstacles = new
            .obstacles
            .iter()
            .filter(|o| !old.obstacles.iter().any(|p| p == *o))
            .map(|o| o.number)
            .collect();
        Self { margins: old.margins != new.margins, obstacles }
    }

    /// Both: cells that came before a tick add up.
    fn and(mut self, later: Self) -> Self {
        self.margins |= later.margins;
        self.obstacles.extend(later.obstacles);
        self
    }

    /// Whether `p`'s distance changed by an edit: its obstacle, or the held part if it moved.
    fn covers(&self, p: &Proximity, held: Option<usize>) -> bool {
        let moved = |n: usize| self.obstacles.contains(&n);
        self.margins
            || matches!(p.other, Other::Obstacle(n) if moved(n))
            || (p.body == crate::cell::HELD && held.is_some_and(moved))
    }
}

/// Obstacle `n` of `cell` as far as its pairs go: its name and the kind of its shape (a
/// number that names another obstacle starts its pairs afresh).
fn identity(
    cell: &CellModel,
    n: usize,
) -> Option<(&String, std::mem::Discriminant<ObstacleShape>)> {
    let o = cell.obstacles.iter().find(|o| o.number == n)?;
    Some((&o.name, std::mem::discriminant(&o.shape)))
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
        // not those of an obstacle whose number now names another (a new name or kind of
        // shape), nor the held part's when what is held changed.
        let change = Changed::between(self.cell.as_ref().map(|g| &g.cell), &cell);
        let (mut previous, previous_stop, handed_over, changed) = match self.cell.take() {
            Some(g) => {
                // Cells that come before a tick add up: the stop distance and the exemptions are
                // those since the last tick.
                let handed_over = (g.cell.held() != cell.held())
                    .then(|| g.cell.held().or(cell.held()))
                    .flatten()
                    .or(g.handed_over);
                let same = |n: usize| {
                    identity(&g.cell, n).is_some_and(|old| identity(&cell, n) == Some(old))
                };
                let kept = g
                    .previous
                    .into_iter()
                    .filter(|seen| {
                        (seen.body != crate::cell::HELD || g.cell.held() == cell.held())
                            && match &seen.other {
                                Other::Obstacle(n) => same(*n),
                                Other::Body(_) => true,
                            }
                    })
                    .collect();
                (kept, g.previous_stop, handed_over, g.changed.and(change))
            }
            None => (Vec::new(), monitor.stop_distance(), None, change),
        };
        previous.shrink_to_fit();
        self.cell = Some(CellGuard {
            cell,
            monitor,
            previous,
            previous_stop,
            handed_over,
            changed,
            near: Vec::new(),
            seen: Vec::new(),
            scratch: crate::cell::Scratch::default(),
            scale: 1.0,
        });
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
        let mut near = std::mem::take(&mut guard.near);
        guard.monitor.proximities_into(&self.model, &q, &mut guard.scratch, &mut near);
        let (stop, influence) = (guard.monitor.stop_distance(), guard.monitor.influence_distance());
        let pose = self.model.forward(&q);
        self.coordination.set_limits(&damper::limits(&pose, &near, stop, influence));
        // What the operator is shown: the nearest pair that is not at rest (sorted nearest first).
        self.snapshot.nearest = near.iter().find(|p| !p.resting).copied();
        self.snapshot.cell_scale = guard.scale;
        guard.scale = 1.0;
        let handed_over = guard.handed_over.take();
        let changed = std::mem::take(&mut guard.changed);
        let held = guard.cell.held();
        let period = self.config.strategy_period_secs;
        let stop_at: Option<Proximity> = near
            .iter()
            .find(|p| {
                // A part just taken or set down: its pairs are new, nothing moved.
                let taken_or_set_down = handed_over.is_some()
                    && (p.body == crate::cell::HELD
                        || Some(p.other) == handed_over.map(Other::Obstacle));
                let seen = guard.previous.iter().find(|s| s.body == p.body && s.other == p.other);
                // Within the stop distance and nearer in all than its farthest since: a creep.
                let creeping = seen.is_some_and(|s| p.distance < s.open - CREEP_M);
                match seen.map(|s| s.distance) {
                    // In range and within the stop distance at once: put there, not driven.
                    None => p.distance <= stop && !p.resting && !taken_or_set_down,
                    Some(d) => {
                        let closing = d - p.distance;
                        // Put within the stop distance by the cell's change (an obstacle moved
                        // onto the arm, the distance raised past the pair).
                        let edited = changed.covers(p, held);
                        let newly_within = edited
                            && d > guard.previous_stop + CLOSING_M
                            && !p.resting
                            && !taken_or_set_down;
                        // Closing faster than the damper lets it, by the arm's own motion: at
                        // that speed it covers this before it can be held.
                        let allowed = damper::APPROACH_SPEED_M_S * (d - stop).max(0.0)
                            / (influence - stop)
                            * period;
                        let outrunning = !edited && closing > allowed + BRAKING_SLACK_M;
                        let braking = closing * BRAKING_PERIODS;
                        (p.distance <= stop && (closing > CLOSING_M || newly_within || creeping))
                            || (outrunning && p.distance - braking < stop)
                    }
                }
            })
            .copied();
        let mut seen = std::mem::take(&mut guard.seen);
        seen.clear();
        seen.extend(near.iter().map(|p| {
            let before = guard.previous.iter().find(|s| s.body == p.body && s.other == p.other);
            let open = if p.distance > stop {
                f64::INFINITY
            } else {
                before.map_or(p.distance, |s| {
                    if s.open.is_finite() { s.open.max(p.distance) } else { p.distance }
                })
            };
            Seen { body: p.body, other: p.other, distance: p.distance, open }
        }));
        // The last tick's buffer becomes the next one's.
        guard.seen = std::mem::replace(&mut guard.previous, seen);
        guard.near = near;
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

#[cfg(test)]
mod tests;
