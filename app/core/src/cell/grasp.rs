//! What the gripper may take (PRISE), at every port: only an obstacle marked movable (`MOBILE`
//! at DEFIOB) that the gripper can hold (within [`GRASPABLE_MM`]), with the arm still and the
//! part within [`GRASP_M`] of link 6. A fixed obstacle taken would leave its real place
//! unprotected while the arm "carries" it; a part taken from afar would hang in the air.

use thiserror::Error;

use super::{CellModel, CellObstacle, Monitor, Other};
use crate::memory::Margins;
use crate::robot::{ArmModel, Joints};

/// The farthest an obstacle may be from link 6 for the gripper to take it, metres (the shapes'
/// own distance, whatever the padding in force: fingers round a part are well within it).
pub const GRASP_M: f64 = 0.040;
/// The largest obstacle the gripper may take: one that a sphere of this radius about its
/// centre holds, mm (a part; never a table, a column, a fence).
pub const GRASPABLE_MM: f64 = 150.0;
/// The arm counts as still below this speed of the active OT point, m/s.
pub const STILL_M_S: f64 = 0.002;

/// Why the gripper may not take an obstacle.
#[derive(Debug, Clone, Copy, PartialEq, Error)]
pub enum GraspRefusal {
    /// Not marked movable.
    #[error("it is fixed (only an obstacle defined MOBILE can be taken): it stays where it is")]
    Fixed,
    /// Too large to be a part.
    #[error(
        "it is no part the gripper can hold ({across_mm:.0} mm across, {most_mm:.0} mm at most): \
         it stays where it is"
    )]
    TooLarge {
        /// Its size, mm.
        across_mm: f64,
        /// The most the gripper holds, mm.
        most_mm: f64,
    },
    /// The arm moves.
    #[error("only with the arm still")]
    Moving,
    /// Not within reach of the fingers.
    #[error(
        "the gripper takes only what it holds (within {within_mm:.0} mm of link 6); it is {}",
        gap_words(*gap_mm)
    )]
    TooFar {
        /// The grasp distance, mm.
        within_mm: f64,
        /// How far it is from link 6, mm; `None`: beyond the influence distance.
        gap_mm: Option<f64>,
    },
}

fn gap_words(gap_mm: Option<f64>) -> String {
    gap_mm.map_or_else(
        || "farther than the influence distance from it".to_owned(),
        |g| format!("{g:.0} mm from it"),
    )
}

/// The distance from link 6 to `o` with the arm at `joints`, unpadded (a padding raised by
/// `MARGES` never brings a part within reach), if within the influence distance of `margins`;
/// `monitor` is any monitor of this arm (its shapes are kept).
#[must_use]
pub fn gap_to_gripper(
    model: &ArmModel,
    monitor: &Monitor,
    o: &CellObstacle,
    margins: Margins,
    joints: &Joints,
) -> Option<f64> {
    let margins = Margins { padding_mm: 0.0, ..margins };
    let alone = CellModel { obstacles: vec![CellObstacle { held: false, ..o.clone() }], margins };
    monitor
        .with_cell(&alone)
        .proximities(model, joints)
        .iter()
        .filter(|p| p.body == 6 && p.other == Other::Obstacle(o.number))
        .map(|p| p.distance)
        .reduce(f64::min)
}

/// Whether the gripper may take `o` (marked `movable` or not) with the arm at `joints`, `still`.
///
/// # Errors
/// [`GraspRefusal`] saying why not.
pub fn check_grasp(
    model: &ArmModel,
    monitor: &Monitor,
    o: &CellObstacle,
    movable: bool,
    margins: Margins,
    (joints, still): (&Joints, bool),
) -> Result<(), GraspRefusal> {
    if !movable {
        return Err(GraspRefusal::Fixed);
    }
    let size = o.shape.bounding_radius_mm();
    if size > GRASPABLE_MM {
        let across_mm = (2.0 * size).min(1e9);
        return Err(GraspRefusal::TooLarge { across_mm, most_mm: 2.0 * GRASPABLE_MM });
    }
    if !still {
        return Err(GraspRefusal::Moving);
    }
    let gap = gap_to_gripper(model, monitor, o, margins, joints);
    if gap.is_none_or(|g| g > GRASP_M) {
        return Err(GraspRefusal::TooFar {
            within_mm: GRASP_M * 1e3,
            gap_mm: gap.map(|g| g * 1e3),
        });
    }
    Ok(())
}
