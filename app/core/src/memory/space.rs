//! The five tables together, with their characteristic elements at start: MA00 = O, TA00 = the
//! axes of R0, TA01 = the tool pointing down, MP00 = P, MP01 = the gripper centre, TP00 = the axes
//! of R_A, OB00 = the floor; the margins kept from the obstacles, the active OT point and the
//! speed.

use std::fmt;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::{Margins, MemoryError, Obstacle, Table};

/// Which of the five tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum TableKind {
    /// Points of R0.
    Ma,
    /// Trihedra of R0.
    Ta,
    /// Points of the end effector (in R_A).
    Mp,
    /// Trihedra of the end effector.
    Tp,
    /// Obstacles of the work cell.
    Ob,
}

impl fmt::Display for TableKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Ma => "MA",
            Self::Ta => "TA",
            Self::Mp => "MP",
            Self::Tp => "TP",
            Self::Ob => "OB",
        })
    }
}

/// The memory of space.
#[derive(Debug, Clone, PartialEq)]
pub struct SpaceMemory {
    /// Points of R0, mm.
    pub ma: Table<Vector3<f64>>,
    /// Trihedra of R0.
    pub ta: Table<UnitQuaternion<f64>>,
    /// Points of the end effector, in R_A, mm.
    pub mp: Table<Vector3<f64>>,
    /// Trihedra of the end effector, in R_A.
    pub tp: Table<UnitQuaternion<f64>>,
    /// Obstacles of the work cell; OB00 is the floor.
    pub ob: Table<Obstacle>,
    /// The distances the controller keeps from the obstacles.
    pub margins: Margins,
    /// The number of the active OT point (in MP).
    pub active_tool: usize,
    /// The speed of the motion commands, percent of the allowed maximum.
    pub speed_percent: f64,
    /// The arm it was made with, where known (its points were taught on that arm): a session
    /// on another says so when it takes it in.
    pub made_on: Option<crate::robot::ArmIdentity>,
}

/// The speed at start, percent.
pub const DEFAULT_SPEED_PERCENT: f64 = 20.0;

/// The attitude with the tool pointing down: its Z along −Z of R0, its X along X of R0.
#[must_use]
pub fn tool_down() -> UnitQuaternion<f64> {
    let m = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
}

impl SpaceMemory {
    /// The memory at start, for an arm whose gripper centre is `gripper_centre_mm` in R_A.
    #[must_use]
    pub fn new(gripper_centre_mm: Vector3<f64>) -> Self {
        let mut memory = Self::empty();
        // The tables are empty: these seven cannot fail.
        let _ = memory.ma.add(Vector3::zeros());
        let _ = memory.ta.add(UnitQuaternion::identity());
        let _ = memory.ta.add(tool_down());
        let _ = memory.mp.add(Vector3::zeros());
        let _ = memory.mp.add(gripper_centre_mm);
        let _ = memory.tp.add(UnitQuaternion::identity());
        let _ = memory.ob.add(Obstacle::floor());
        memory
    }

    /// A warning, in words, when this memory was made with another arm than `model`: its points
    /// and trihedra were taught on that arm, whose reach and joints are not these.
    #[must_use]
    pub fn other_arm_warning(&self, model: &crate::robot::ArmModel) -> Option<String> {
        let made_on = self.made_on.as_ref()?;
        let ours = crate::robot::ArmIdentity::of(model);
        (!made_on.same_arm(&ours)).then(|| {
            let which = if made_on.name == ours.name {
                format!("another geometry of {}", ours.name)
            } else {
                format!("{}, not {}", made_on.name, ours.name)
            };
            format!(
                "warning: this memory of space was made with {which}: its points and trihedra \
                 were taught on that arm; check each before moving to it"
            )
        })
    }

    /// Five empty tables and the default margins (a file being loaded).
    #[must_use]
    pub fn empty() -> Self {
        Self {
            ma: Table::new(TableKind::Ma),
            ta: Table::new(TableKind::Ta),
            mp: Table::new(TableKind::Mp),
            tp: Table::new(TableKind::Tp),
            ob: Table::new(TableKind::Ob),
            margins: Margins::default(),
            active_tool: 1,
            speed_percent: DEFAULT_SPEED_PERCENT,
            made_on: None,
        }
    }

    /// The table of points of R0 (`absolute`) or of the end effector.
    #[must_use]
    pub fn points(&self, absolute: bool) -> &Table<Vector3<f64>> {
        if absolute { &self.ma } else { &self.mp }
    }

    /// The same, to change.
    pub fn points_mut(&mut self, absolute: bool) -> &mut Table<Vector3<f64>> {
        if absolute { &mut self.ma } else { &mut self.mp }
    }

    /// The table of trihedra of R0 (`absolute`) or of the end effector.
    #[must_use]
    pub fn trihedra(&self, absolute: bool) -> &Table<UnitQuaternion<f64>> {
        if absolute { &self.ta } else { &self.tp }
    }

    /// The same, to change.
    pub fn trihedra_mut(&mut self, absolute: bool) -> &mut Table<UnitQuaternion<f64>> {
        if absolute { &mut self.ta } else { &mut self.tp }
    }

    /// The obstacle the gripper holds (`PRISE`), if any.
    #[must_use]
    pub fn held_obstacle(&self) -> Option<(usize, &Obstacle)> {
        self.ob.iter().find(|(_, o)| o.held)
    }

    /// The active OT point, in R_A, mm.
    ///
    /// # Errors
    /// [`MemoryError::Missing`] when it was deleted.
    pub fn active_tool_mm(&self) -> Result<Vector3<f64>, MemoryError> {
        self.mp.get(self.active_tool).copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn starts_with_the_characteristic_elements() {
        let m = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
        assert_eq!(m.ma.len(), 1);
        assert_eq!(m.ta.len(), 2);
        assert_eq!(m.mp.len(), 2);
        assert_eq!(m.tp.len(), 1);
        assert_eq!(m.ob.len(), 1);
        assert_eq!(m.ob.get(0), Ok(&Obstacle::floor()));
        assert_eq!(m.margins, Margins::default());
        assert_eq!(m.active_tool_mm(), Ok(Vector3::new(0.0, 0.0, 260.0)));
        let down = m.ta.get(1).unwrap().to_rotation_matrix();
        assert!((down * Vector3::z() + Vector3::z()).norm() < 1e-15);
        assert!((down * Vector3::x() - Vector3::x()).norm() < 1e-15);
        assert!((m.speed_percent - 20.0).abs() < f64::EPSILON);
    }
}
