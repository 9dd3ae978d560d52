//! A new work cell made ready off the real-time loop: its monitor (the arm's and the obstacles'
//! shapes) and what it changes from the cell it replaces (which obstacles are new, moved or
//! reshaped, whether the margins moved, which pairs seen before no longer mean the same thing,
//! whether the gripper took or let go of a part). The controller's tick then only swaps it in,
//! with no allocation and no comparison of obstacle lists; the cell it replaces goes back whole
//! to be dropped where dropping costs nothing.

use super::{CellModel, Monitor};
use crate::memory::ObstacleShape;
use crate::robot::ArmModel;

/// The most obstacle numbers one tick's worth of cell changes keeps apart; past it, every
/// pair counts as edited for that tick (as when the margins change).
pub const CHANGES_KEPT: usize = 2 * super::model::MAX_OBSTACLES;

/// What cells changed since the controller's last strategy tick.
#[derive(Debug, Clone, Default)]
pub struct Changed {
    /// The margins (every pair's distances and stop distance), or more changes than kept.
    pub margins: bool,
    /// The obstacles new, moved, turned or reshaped.
    pub obstacles: Vec<usize>,
}

impl Changed {
    /// Nothing changed, with room for [`CHANGES_KEPT`] numbers (so that taking in later
    /// changes never allocates).
    #[must_use]
    pub fn none() -> Self {
        Self { margins: false, obstacles: Vec::with_capacity(CHANGES_KEPT) }
    }

    /// What `new` changes from `old` (everything when there was none).
    fn between(old: Option<&CellModel>, new: &CellModel) -> Self {
        let mut changed = Self::none();
        let Some(old) = old else {
            changed.margins = true;
            return changed;
        };
        changed.margins = old.margins != new.margins;
        for o in &new.obstacles {
            if !old.obstacles.iter().any(|p| p == o) {
                changed.push(o.number);
            }
        }
        changed
    }

    fn push(&mut self, number: usize) {
        if self.obstacles.len() < self.obstacles.capacity() {
            self.obstacles.push(number);
        } else {
            self.margins = true;
        }
    }

    /// Takes in `later`'s changes: cells that came before a tick add up. Never allocates:
    /// past the room kept, every pair counts as edited.
    pub fn absorb(&mut self, later: &Self) {
        self.margins |= later.margins;
        for n in &later.obstacles {
            self.push(*n);
        }
    }

    /// Clears the changes, keeping the room.
    pub fn clear(&mut self) {
        self.margins = false;
        self.obstacles.clear();
    }

    /// Whether obstacle `n` was edited, or the margins.
    #[must_use]
    pub fn covers_obstacle(&self, n: usize) -> bool {
        self.margins || self.obstacles.contains(&n)
    }
}

/// What a new cell changes from the one it replaces, beyond [`Changed`].
#[derive(Debug, Clone, Default)]
pub struct CellChange {
    /// The edits.
    pub changed: Changed,
    /// Obstacle numbers whose pairs seen before mean something else now (the number names
    /// another obstacle, or none): those pairs start afresh.
    pub renumbered: Vec<usize>,
    /// The gripper took or let go of a part: the held part's pairs start afresh.
    pub held_changed: bool,
    /// The obstacle taken or let go of, if any (its pairs are new without anything moving).
    pub handed_over: Option<usize>,
}

impl CellChange {
    /// What `new` changes from `old`.
    fn between(old: Option<&CellModel>, new: &CellModel) -> Self {
        let changed = Changed::between(old, new);
        let Some(old) = old else { return Self { changed, ..Self::default() } };
        let renumbered = old
            .obstacles
            .iter()
            .map(|o| o.number)
            .filter(|n| identity(old, *n) != identity(new, *n))
            .collect();
        let held_changed = old.held() != new.held();
        let handed_over = if held_changed { old.held().or(new.held()) } else { None };
        Self { changed, renumbered, held_changed, handed_over }
    }

    /// `self` followed by `later` (both prepared before the controller took either).
    fn then(mut self, later: Self) -> Self {
        self.changed.absorb(&later.changed);
        self.renumbered.extend(later.renumbered);
        self.held_changed |= later.held_changed;
        self.handed_over = self.handed_over.or(later.handed_over);
        self
    }

    /// Whether a pair seen before with body `body` and obstacle `obstacle` (if it is one)
    /// still means the same pair.
    #[must_use]
    pub fn keeps(&self, body: usize, obstacle: Option<usize>) -> bool {
        (body != super::HELD || !self.held_changed)
            && obstacle.is_none_or(|n| !self.renumbered.contains(&n))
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

/// A cell the controller's tick has swapped out, with what came with its successor: handed back
/// whole, to be dropped off the real-time loop.
pub struct RetiredCell {
    /// The cell that was in force.
    pub cell: CellModel,
    /// Its monitor.
    pub monitor: Monitor,
    /// What its successor changed (its lists were made off the loop too).
    pub change: CellChange,
}

/// A cell ready to be swapped in by the controller's tick.
pub struct PreparedCell {
    /// The cell.
    pub cell: CellModel,
    /// Its monitor.
    pub monitor: Monitor,
    /// What it changes from the cell it replaces.
    pub change: CellChange,
}

impl PreparedCell {
    /// `cell` made ready to replace `old` (the cell the controller will have when it takes this
    /// one; `None`: the first), reusing `old_monitor`'s arm shapes when given.
    #[must_use]
    pub fn new(
        model: &ArmModel,
        old: Option<&CellModel>,
        old_monitor: Option<&Monitor>,
        cell: CellModel,
    ) -> Self {
        let monitor = match old_monitor {
            Some(m) => m.with_cell(&cell),
            None => Monitor::new(model, &cell),
        };
        let change = CellChange::between(old, &cell);
        Self { cell, monitor, change }
    }

    /// This cell, made to follow `earlier`, which the controller has not taken yet (it never
    /// will: this replaces it): their changes add up.
    #[must_use]
    pub fn after(mut self, earlier: Self) -> Self {
        self.change = earlier.change.then(self.change);
        self
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{UnitQuaternion, Vector3};

    use super::*;
    use crate::cell::CellObstacle;

    fn sphere(number: usize, name: &str, x: f64) -> CellObstacle {
        CellObstacle {
            number,
            name: name.into(),
            shape: ObstacleShape::Sphere { radius: 50.0 },
            centre: Vector3::new(x, 0.0, 1.0),
            rotation: UnitQuaternion::identity(),
            held: false,
        }
    }

    #[test]
    fn changes_name_the_edits_and_the_pairs_that_start_afresh() {
        let a = CellModel::with_floor(vec![sphere(1, "A", 1.0), sphere(2, "B", 1.5)]);
        let mut b = a.clone();
        b.obstacles[1].centre.x = 1.2; // A moved
        b.obstacles[2].name = "C".into(); // B renamed: another obstacle under its number
        let change = CellChange::between(Some(&a), &b);
        assert!(!change.changed.margins);
        assert_eq!(change.changed.obstacles, vec![1, 2]);
        assert_eq!(change.renumbered, vec![2]);
        assert!(change.keeps(3, Some(1)) && !change.keeps(3, Some(2)) && change.keeps(3, None));
        let mut c = b.clone();
        c.obstacles[1].held = true;
        let held = CellChange::between(Some(&b), &c);
        assert_eq!(held.handed_over, Some(1));
        assert!(!held.keeps(super::super::HELD, None));
        // Two cells before a tick add up.
        let both = change.then(held);
        assert!(both.changed.covers_obstacle(2) && both.held_changed);
    }

    #[test]
    fn taking_in_changes_never_grows_the_room_kept() {
        let mut kept = Changed::none();
        let room = kept.obstacles.capacity();
        let mut many = Changed::none();
        for n in 0..CHANGES_KEPT {
            many.push(n);
        }
        kept.absorb(&many);
        assert!(!kept.margins);
        kept.absorb(&many);
        assert!(kept.margins, "past the room, every pair counts as edited");
        assert_eq!(kept.obstacles.capacity(), room);
        kept.clear();
        assert!(!kept.margins && kept.obstacles.is_empty());
        assert_eq!(kept.obstacles.capacity(), room);
    }
}
