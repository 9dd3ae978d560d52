//! The work cell as it crosses the controller's port: the obstacles of the OB table (metres, with
//! the one the gripper holds marked) and the margins. It is rebuilt from the memory whenever the
//! table, the held part or the margins change, and travels as a whole: the newest cell wins.

use nalgebra::{UnitQuaternion, Vector3};

use crate::memory::{Margins, ObstacleShape, SpaceMemory};

/// One obstacle as the controller gets it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CellObstacle {
    /// Its number in OB.
    pub number: usize,
    /// Its name.
    pub name: String,
    /// Its shape, mm.
    pub shape: ObstacleShape,
    /// Its centre, metres: in R0, or in R_A when held.
    pub centre: Vector3<f64>,
    /// Its attitude: of R0, or of R_A when held.
    pub rotation: UnitQuaternion<f64>,
    /// Held by the gripper: it moves with R_A.
    pub held: bool,
}

/// The most obstacles a cell may have, the floor included: every strategy tick measures each
/// of them against each body of the arm.
pub const MAX_OBSTACLES: usize = 128;

/// The work cell: the obstacles and the margins.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct CellModel {
    /// The obstacles, the floor among them.
    pub obstacles: Vec<CellObstacle>,
    /// The distances kept from them.
    pub margins: Margins,
}

impl CellModel {
    /// The cell of the memory's OB table and margins (millimetres to metres).
    #[must_use]
    pub fn from_memory(memory: &SpaceMemory) -> Self {
        let obstacles = memory
            .ob
            .iter()
            .map(|(number, o)| CellObstacle {
                number,
                name: o.name.clone(),
                shape: o.shape.clone(),
                centre: o.centre / 1e3,
                rotation: o.rotation,
                held: o.held,
            })
            .collect();
        Self { obstacles, margins: memory.margins }
    }

    /// The floor alone, with the default margins: what a controller guards before it is given
    /// a cell.
    #[must_use]
    pub fn floor_only() -> Self {
        Self::with_floor(Vec::new())
    }

    /// The floor (OB00) and `obstacles`, with the default margins.
    #[must_use]
    pub fn with_floor(obstacles: Vec<CellObstacle>) -> Self {
        let floor = crate::memory::Obstacle::floor();
        let floor = CellObstacle {
            number: 0,
            name: floor.name,
            shape: floor.shape,
            centre: floor.centre,
            rotation: floor.rotation,
            held: false,
        };
        Self {
            obstacles: std::iter::once(floor).chain(obstacles).collect(),
            margins: Margins::default(),
        }
    }

    /// Whether the floor is in it, as OB00 and only there, where it is (z = 0, not turned,
    /// not held).
    #[must_use]
    pub fn has_floor(&self) -> bool {
        let floors: Vec<_> =
            self.obstacles.iter().filter(|o| o.shape == ObstacleShape::Floor).collect();
        matches!(floors.as_slice(), [f] if f.number == 0
            && !f.held
            && f.centre == Vector3::zeros()
            && f.rotation == UnitQuaternion::identity())
    }

    /// The number of the obstacle the gripper holds, if any.
    #[must_use]
    pub fn held(&self) -> Option<usize> {
        self.obstacles.iter().find(|o| o.held).map(|o| o.number)
    }

    /// Whether every number is finite and every size and margin valid, the floor in it as
    /// OB00, at most [`MAX_OBSTACLES`] obstacles, each number once and one held at most: a cell
    /// that is not is refused at every port.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        // Within 1 km and sizes under 1 km: nothing that f32 distances cannot hold.
        let size_ok = |o: &CellObstacle| match &o.shape {
            // A mesh's vertices are within 100 m ([`ObstacleShape::is_valid`]).
            ObstacleShape::Floor | ObstacleShape::Mesh { .. } => true,
            ObstacleShape::Box { size } => size.iter().all(|v| *v < 1e6),
            ObstacleShape::Cylinder { radius, height } => *radius < 1e6 && *height < 1e6,
            ObstacleShape::Sphere { radius } => *radius < 1e6,
        };
        let mesh_ok = |o: &CellObstacle| match &o.shape {
            ObstacleShape::Mesh { pieces, .. } => {
                pieces.iter().all(|p| super::mesh::encloses_volume(p))
            }
            _ => true,
        };
        let vertices: usize = self.obstacles.iter().map(|o| o.shape.mesh_vertices()).sum();
        let numbers_once = self
            .obstacles
            .iter()
            .enumerate()
            .all(|(i, o)| self.obstacles[..i].iter().all(|p| p.number != o.number));
        self.obstacles.len() <= MAX_OBSTACLES
            && numbers_once
            && self.obstacles.iter().filter(|o| o.held).count() <= 1
            && self.has_floor()
            && self.margins.is_valid()
            && vertices <= super::mesh::MAX_CELL_VERTICES
            && self.obstacles.iter().all(|o| {
                o.shape.is_valid()
                    && size_ok(o)
                    && o.centre.iter().all(|v| v.is_finite() && v.abs() < 1e3)
                    && o.rotation.coords.iter().all(|v| v.is_finite())
                    && (o.rotation.coords.norm() - 1.0).abs() < 1e-6
                    && mesh_ok(o)
            })
    }
}
