//! The work cell as the node owns it (SPEC §8.1): loaded at start (the floor always in it) and
//! guarded from the controller's first tick; a console's cell is a request, merged into the
//! node's. The node's own obstacles stay as the node has them: a console cannot remove, move,
//! reshape or rename them. The gripper may take one of them (PRISE) only if the node's cell marks
//! it a part (`MOBILE`) that the gripper can hold, with the arm still and the part within reach of
//! link 6 (the core's rule, [`teleassist_core::cell::grasp`]), and set it down (LACHE) with the
//! arm still: the node then places it with its own reading of the arm, not the console's
//! numbers. A console
//! may add obstacles of its own (each new one checked clear of the arm, as DEFIOB does) and
//! remove those. The margins have a floor no console can go under. What the node did not take
//! is said in words; the cell in force has a number that every state carries, so that a console
//! whose cell differs takes the node's.

use nalgebra::{Isometry3, Translation3};
use teleassist_core::cell::grasp::check_grasp;
use teleassist_core::cell::{CellModel, CellObstacle, Monitor, Other};
use teleassist_core::memory::{MIN_BAND_MM, Margins};
use teleassist_core::robot::{ArmModel, ArmPose, Joints};

pub use teleassist_core::cell::grasp::STILL_M_S;
/// Differences of pose under these are the same place (a console's rounding), metres and
/// radians.
const SAME_M: f64 = 1e-4;
const SAME_RAD: f64 = 1e-4;

/// The smallest margins the node lets a console set, mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarginFloor {
    /// The least stop distance.
    pub stop_mm: f64,
    /// The least padding.
    pub padding_mm: f64,
}

impl Default for MarginFloor {
    /// 5 mm and 2 mm: fine work round a part (the demonstration pick's), never contact.
    fn default() -> Self {
        Self { stop_mm: 5.0, padding_mm: 2.0 }
    }
}

/// Why the node cannot start with a cell.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CellError {
    /// Not a valid cell (the floor missing, a number that is not finite, too many obstacles).
    #[error(
        "the cell is not valid: the floor must be OB00, every number finite, at most {} obstacles",
        teleassist_core::cell::model::MAX_OBSTACLES
    )]
    Invalid,
    /// Its margins are under the node's floor.
    #[error(
        "its margins are under the node's floor ({stop_mm} mm stop distance, {padding_mm} mm padding)"
    )]
    UnderFloor {
        /// The floor's stop distance, mm.
        stop_mm: f64,
        /// The floor's padding, mm.
        padding_mm: f64,
    },
}

/// The arm as the node reads it when a console's cell comes.
#[derive(Debug, Clone, Copy)]
pub struct ArmNow {
    /// The measured joints.
    pub joints: Joints,
    /// The joint reference.
    pub reference: Joints,
    /// Still enough to take or set down a part.
    pub still: bool,
}

/// The node's cell: its own obstacles, the margins' floor, the cell in force and its number.
pub struct NodeCell {
    model: ArmModel,
    /// The arm's shapes, to measure a grasp and an obstacle's clearance.
    monitor: Monitor,
    /// The numbers of the node's own obstacles (the floor's among them).
    own: Vec<usize>,
    /// Those of them marked as parts the gripper may take (`MOBILE`).
    movable: Vec<usize>,
    floor: MarginFloor,
    in_force: CellModel,
    version: u64,
}

/// What a console's cell came to.
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// What the node did not take of it, in words (empty: all of it).
    pub notes: Vec<String>,
    /// The cell to put in force, if it differs from the one in force: the node's once the
    /// controller has taken it ([`NodeCell::commit`]).
    pub cell: Option<CellModel>,
}

fn label(o: &CellObstacle) -> String {
    format!("OB{:02} {}", o.number, o.name)
}

fn same_place(a: &CellObstacle, b: &CellObstacle) -> bool {
    (a.centre - b.centre).norm() < SAME_M && a.rotation.angle_to(&b.rotation) < SAME_RAD
}

impl NodeCell {
    /// The arm the cell is guarded for.
    #[must_use]
    pub fn arm(&self) -> &ArmModel {
        &self.model
    }

    /// The node's cell `cell` for the arm `model`, every obstacle in it the node's own; those
    /// numbered in `movable` are parts the gripper may take.
    ///
    /// # Errors
    /// [`CellError`] for a cell that is not valid or whose margins are under `floor`.
    pub fn new(
        model: &ArmModel,
        cell: CellModel,
        floor: MarginFloor,
        movable: Vec<usize>,
    ) -> Result<Self, CellError> {
        if !cell.is_valid() {
            return Err(CellError::Invalid);
        }
        let m = cell.margins;
        if m.stop_mm < floor.stop_mm || m.padding_mm < floor.padding_mm {
            let MarginFloor { stop_mm, padding_mm } = floor;
            return Err(CellError::UnderFloor { stop_mm, padding_mm });
        }
        Ok(Self {
            monitor: Monitor::new(model, &cell),
            model: model.clone(),
            own: cell.obstacles.iter().map(|o| o.number).collect(),
            movable,
            floor,
            in_force: cell,
            version: 1,
        })
    }

    /// The cell in force.
    #[must_use]
    pub fn in_force(&self) -> &CellModel {
        &self.in_force
    }

    /// Its number (1: the cell the node started with).
    #[must_use]
    pub fn version(&self) -> u64 {
        self.version
    }

    /// Whether obstacle `n` is one of the node's own.
    #[must_use]
    pub fn is_own(&self, n: usize) -> bool {
        self.own.contains(&n)
    }

    /// Merges a console's cell `asked` (checked valid by the caller) into the node's, the arm
    /// as `arm` says: what was not taken, and the cell to put in force if it changed (the
    /// caller commits it once the controller has it).
    #[must_use]
    pub fn merge(&self, asked: &CellModel, arm: &ArmNow) -> Merged {
        let mut notes = Vec::new();
        let pose = self.model.forward(&arm.joints);
        let mut obstacles = Vec::with_capacity(asked.obstacles.len() + self.own.len());
        for n in &self.own {
            let Some(mine) = self.in_force.obstacles.iter().find(|o| o.number == *n) else {
                continue;
            };
            let kept = match asked.obstacles.iter().find(|o| o.number == *n) {
                None => {
                    notes
                        .push(format!("{} is the node's: a console cannot remove it", label(mine)));
                    mine.clone()
                }
                Some(theirs) if theirs.name != mine.name || theirs.shape != mine.shape => {
                    notes.push(format!(
                        "{} is the node's: a console cannot reshape or rename it",
                        label(mine)
                    ));
                    mine.clone()
                }
                Some(theirs) => self.own_obstacle(mine, theirs, &pose, arm, &mut notes),
            };
            obstacles.push(kept);
        }
        let held_by_node = obstacles.iter().any(|o| o.held);
        for theirs in asked.obstacles.iter().filter(|o| !self.is_own(o.number)) {
            if obstacles.len() >= teleassist_core::cell::model::MAX_OBSTACLES {
                notes.push(format!("{}: the cell is full", label(theirs)));
                break;
            }
            let before = self.in_force.obstacles.iter().find(|o| o.number == theirs.number);
            if theirs.held && held_by_node {
                notes.push(format!("{}: the gripper holds another already", label(theirs)));
                if let Some(before) = before {
                    obstacles.push(before.clone());
                }
                continue;
            }
            // New or changed and not held: clear of the arm, as DEFIOB checks it.
            let unchanged = before.is_some_and(|b| b == theirs);
            if !unchanged
                && !theirs.held
                && let Some(words) = self.within_stop(theirs, &asked.margins, arm)
            {
                notes.push(format!("{}: {words}", label(theirs)));
                if let Some(before) = before {
                    obstacles.push(before.clone());
                }
                continue;
            }
            obstacles.push(theirs.clone());
        }
        let margins = self.margins(asked.margins, &mut notes);
        let cell = CellModel { obstacles, margins };
        if cell == self.in_force {
            return Merged { notes, cell: None };
        }
        if !cell.is_valid() {
            // The node's obstacles and the console's together (their meshes, say) are more
            // than a cell may hold.
            notes.push(
                "together with the node's obstacles it would not be a valid cell (too many \
                 obstacles or mesh vertices): the node keeps the cell in force"
                    .to_owned(),
            );
            return Merged { notes, cell: None };
        }
        Merged { notes, cell: Some(cell) }
    }

    /// `cell` ([`Merged::cell`]) is in force: the controller has taken it.
    pub fn commit(&mut self, cell: CellModel) {
        self.in_force = cell;
        self.version += 1;
    }

    /// One of the node's obstacles as a console's cell asks for it: taken, set down, or as the
    /// node has it.
    fn own_obstacle(
        &self,
        mine: &CellObstacle,
        theirs: &CellObstacle,
        pose: &ArmPose,
        arm: &ArmNow,
        notes: &mut Vec<String>,
    ) -> CellObstacle {
        let world_from_ra = pose.world_from_ra;
        match (mine.held, theirs.held) {
            (false, true) => {
                let movable = self.movable.contains(&mine.number);
                let margins = self.in_force.margins;
                let arm_now = (&arm.joints, arm.still);
                if let Err(refusal) =
                    check_grasp(&self.model, &self.monitor, mine, movable, margins, arm_now)
                {
                    notes.push(format!("PRISE {}: the node's obstacle: {refusal}", label(mine)));
                    return mine.clone();
                }
                let world = Isometry3::from_parts(Translation3::from(mine.centre), mine.rotation);
                let in_ra = world_from_ra.inverse() * world;
                CellObstacle {
                    centre: in_ra.translation.vector,
                    rotation: in_ra.rotation,
                    held: true,
                    ..mine.clone()
                }
            }
            (true, false) => {
                if !arm.still {
                    notes.push(format!("LACHE {}: only with the arm still", label(mine)));
                    return mine.clone();
                }
                let in_ra = Isometry3::from_parts(Translation3::from(mine.centre), mine.rotation);
                let world = world_from_ra * in_ra;
                CellObstacle {
                    centre: world.translation.vector,
                    rotation: world.rotation,
                    held: false,
                    ..mine.clone()
                }
            }
            _ => {
                if !same_place(mine, theirs) {
                    notes.push(format!("{} is the node's: a console cannot move it", label(mine)));
                }
                mine.clone()
            }
        }
    }

    /// Why `o` may not be put where it is: the arm within the stop distance of it at the
    /// measured joints or the reference (the nearer decides), in words.
    fn within_stop(&self, o: &CellObstacle, margins: &Margins, arm: &ArmNow) -> Option<String> {
        let margins = self.floored(*margins);
        let alone = CellModel { obstacles: vec![o.clone()], margins };
        let monitor = self.monitor.with_cell(&alone);
        let stop = monitor.stop_distance();
        let nearest = [arm.joints, arm.reference]
            .iter()
            .flat_map(|q| monitor.proximities(&self.model, q))
            .filter(|p| p.other == Other::Obstacle(o.number))
            .map(|p| p.distance)
            .reduce(f64::min)?;
        (nearest < stop).then(|| {
            format!(
                "the arm would be {:.0} mm from it, within the stop distance ({:.0} mm): not put",
                nearest * 1e3,
                stop * 1e3
            )
        })
    }

    /// `m` raised to the node's floor.
    fn floored(&self, mut m: Margins) -> Margins {
        m.stop_mm = m.stop_mm.max(self.floor.stop_mm);
        m.padding_mm = m.padding_mm.max(self.floor.padding_mm);
        m.influence_mm = m.influence_mm.max(m.stop_mm + MIN_BAND_MM);
        m
    }

    /// The margins a console asks for, raised to the node's floor (and said so).
    fn margins(&self, asked: Margins, notes: &mut Vec<String>) -> Margins {
        let m = self.floored(asked);
        if m != asked {
            notes.push(format!(
                "MARGES: the node keeps at least {:.0} mm stop distance and {:.0} mm padding: {:.0} {:.0} {:.0} in force",
                self.floor.stop_mm, self.floor.padding_mm, m.influence_mm, m.stop_mm, m.padding_mm
            ));
        }
        m
    }
}

#[cfg(test)]
mod tests;
