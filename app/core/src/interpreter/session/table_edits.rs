//! Edits the console makes in the tables directly (a coordinate or an angle typed into a cell,
//! a new memory): the same checks as the commands (element 00 stays as it is, the active OT point
//! and the work cell go to the controller), answered by the line the console prints; and the
//! work cell a controller node decides, taken into the OB table as it is.

use nalgebra::{UnitQuaternion, Vector3};

use super::Session;
use super::report::{obstacle_line, point_line, trihedron_line};
use crate::cell::CellModel;
use crate::control::runtime::ControllerPort;
use crate::memory::{MemoryError, Obstacle, SpaceMemory, Table, TableKind};
use crate::robot::ArmIdentity;

impl<P: ControllerPort> Session<P> {
    /// Sets point `n` of MA (`table` = Ma) or MP to `point_mm`.
    ///
    /// # Errors
    /// [`MemoryError`] for element 00, a missing element or a trihedron table; nothing changes.
    pub fn set_point(
        &mut self,
        table: TableKind,
        n: usize,
        point_mm: Vector3<f64>,
    ) -> Result<String, MemoryError> {
        let absolute = match table {
            TableKind::Ma => true,
            TableKind::Mp => false,
            TableKind::Ta | TableKind::Tp | TableKind::Ob => {
                return Err(MemoryError::WrongTable(table));
            }
        };
        if !point_mm.iter().all(|v| v.is_finite()) {
            return Err(MemoryError::NotFinite("a coordinate"));
        }
        self.memory.points_mut(absolute).modify(n, point_mm)?;
        if !absolute && n == self.memory.active_tool {
            self.send_tool();
        }
        Ok(point_line(table, n, &point_mm))
    }

    /// Sets trihedron `n` of TA (`table` = Ta) or TP to `q`.
    ///
    /// # Errors
    /// [`MemoryError`] for element 00, a missing element or a point table; nothing changes.
    pub fn set_trihedron(
        &mut self,
        table: TableKind,
        n: usize,
        q: UnitQuaternion<f64>,
    ) -> Result<String, MemoryError> {
        let absolute = match table {
            TableKind::Ta => true,
            TableKind::Tp => false,
            TableKind::Ma | TableKind::Mp | TableKind::Ob => {
                return Err(MemoryError::WrongTable(table));
            }
        };
        self.memory.trihedra_mut(absolute).modify(n, q)?;
        Ok(trihedron_line(table, n, &q))
    }

    /// Sets the centre of obstacle `n` of OB to `centre_mm` (in R0; in R_A while it is held).
    ///
    /// # Errors
    /// [`MemoryError`] for OB00, a missing obstacle or a coordinate that is not finite; nothing
    /// changes.
    pub fn set_obstacle_centre(
        &mut self,
        n: usize,
        centre_mm: Vector3<f64>,
    ) -> Result<String, MemoryError> {
        if !centre_mm.iter().all(|v| v.is_finite()) {
            return Err(MemoryError::NotFinite("a coordinate"));
        }
        let mut o = self.memory.ob.get(n)?.clone();
        o.centre = centre_mm;
        self.memory.ob.modify(n, o.clone())?;
        self.cell_changed();
        Ok(obstacle_line(n, &o))
    }

    /// Replaces the whole memory (New, Open, CHARGE): the remembered pairs of COINCI and the
    /// rotation centre are forgotten, the active OT point and the work cell go to the controller.
    /// One that names no arm it was made with is this session's arm's from now on (a file saved
    /// from it says so); one that names another keeps it, saved or not, and warns at each load
    /// ([`SpaceMemory::other_arm_warning`]): where its points were taught is not forgotten.
    pub fn replace_memory(&mut self, mut memory: SpaceMemory) {
        memory.made_on.get_or_insert_with(|| ArmIdentity::of(&self.model));
        self.memory = memory;
        // Its margins are its own: nothing to put back over them.
        self.usual_margins = None;
        self.last_points = None;
        self.last_trihedra = None;
        self.last_centre = None;
        self.send_tool();
        self.cell_changed();
    }

    /// Takes `cell` (the work cell a controller node guards: the node's to decide) as the OB
    /// table and the margins, if it differs from this memory's; nothing goes back to the
    /// controller. Whether it differed.
    pub fn adopt_cell(&mut self, cell: &CellModel) -> bool {
        if same_cell(&CellModel::from_memory(&self.memory), cell) {
            return false;
        }
        let mut ob = Table::new(TableKind::Ob);
        for o in &cell.obstacles {
            // The mark of a part the gripper may take is the memory's: kept for the same
            // obstacle.
            let movable = self
                .memory
                .ob
                .get(o.number)
                .is_ok_and(|mine| mine.movable && mine.name == o.name && mine.shape == o.shape);
            let obstacle = Obstacle {
                name: o.name.clone(),
                shape: o.shape.clone(),
                centre: o.centre * 1e3,
                rotation: o.rotation,
                held: o.held,
                movable,
            };
            if ob.insert_at(o.number, obstacle).is_err() {
                // A cell that crossed a port is valid: each number once, each obstacle valid.
                return false;
            }
        }
        self.memory.ob = ob;
        if self.memory.margins != cell.margins {
            // The node's margins now: a grasp's margins of this console's are not put back.
            self.usual_margins = None;
        }
        self.memory.margins = cell.margins;
        self.monitor = Some(match &self.monitor {
            Some(m) => m.with_cell(cell),
            None => crate::cell::Monitor::new(&self.model, cell),
        });
        true
    }
}

/// Whether two cells are the same to within a tenth of a millimetre and a ten-thousandth of a
/// radian (a memory's millimetres and the wire's metres round differently, and a part the node
/// placed by its own reading of the arm may sit a rounding away from where the console put it).
fn same_cell(a: &CellModel, b: &CellModel) -> bool {
    a.margins == b.margins
        && a.obstacles.len() == b.obstacles.len()
        && a.obstacles.iter().all(|o| {
            b.obstacles.iter().any(|p| {
                p.number == o.number
                    && p.name == o.name
                    && p.shape == o.shape
                    && p.held == o.held
                    && (p.centre - o.centre).norm() < 1e-4
                    && p.rotation.angle_to(&o.rotation) < 1e-4
            })
        })
}
