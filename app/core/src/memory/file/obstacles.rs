//! The work cell in the memory file (version 2): the `ob` table, each obstacle with its number,
//! name, shape and sizes (mm), centre (mm) and attitude (a unit quaternion, w x y z) and whether
//! the gripper holds it; and the `margins`. Each is checked as it is read: a size that is not
//! positive and finite, a name that is not a word, a second floor or a second held obstacle is
//! refused with its line.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::{FileError, LineOf, unit_quaternion};
use crate::memory::{Margins, Obstacle, ObstacleShape, Table, TableKind, is_valid_name};

/// An obstacle as the file writes it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObstacleForm {
    n: usize,
    name: String,
    shape: ShapeForm,
    centre_mm: [f64; 3],
    quaternion_wxyz: [f64; 4],
    held: bool,
    /// Written only when true: files without it (and older ones) load as fixed.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    movable: bool,
}

/// A shape and its sizes, mm.
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
enum ShapeForm {
    Floor,
    Box {
        size_mm: [f64; 3],
    },
    Cylinder {
        radius_mm: f64,
        height_mm: f64,
    },
    Sphere {
        radius_mm: f64,
    },
    /// The convex pieces of a mesh: each its vertices, mm, in the obstacle's frame.
    Mesh {
        source: String,
        pieces_mm: Vec<Vec<[f64; 3]>>,
    },
}

/// The margins as the file writes them.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(clippy::struct_field_names)] // the file's names say the unit
pub(super) struct MarginsForm {
    influence_mm: f64,
    stop_mm: f64,
    padding_mm: f64,
}

impl From<&Margins> for MarginsForm {
    fn from(m: &Margins) -> Self {
        Self { influence_mm: m.influence_mm, stop_mm: m.stop_mm, padding_mm: m.padding_mm }
    }
}

impl MarginsForm {
    /// The margins, if they make sense ([`Margins::is_valid`]).
    pub(super) fn to_margins(&self) -> Option<Margins> {
        let m = Margins {
            influence_mm: self.influence_mm,
            stop_mm: self.stop_mm,
            padding_mm: self.padding_mm,
        };
        m.is_valid().then_some(m)
    }
}

impl ObstacleForm {
    pub(super) fn from_obstacle(n: usize, o: &Obstacle) -> Self {
        let shape = match &o.shape {
            ObstacleShape::Floor => ShapeForm::Floor,
            ObstacleShape::Box { size } => ShapeForm::Box { size_mm: [size.x, size.y, size.z] },
            ObstacleShape::Cylinder { radius, height } => {
                ShapeForm::Cylinder { radius_mm: *radius, height_mm: *height }
            }
            ObstacleShape::Sphere { radius } => ShapeForm::Sphere { radius_mm: *radius },
            ObstacleShape::Mesh { source, pieces } => ShapeForm::Mesh {
                source: source.clone(),
                pieces_mm: pieces
                    .iter()
                    .map(|p| p.iter().map(|v| [v.x, v.y, v.z]).collect())
                    .collect(),
            },
        };
        let q = o.rotation;
        Self {
            n,
            name: o.name.clone(),
            shape,
            centre_mm: [o.centre.x, o.centre.y, o.centre.z],
            quaternion_wxyz: [q.w, q.i, q.j, q.k],
            held: o.held,
            movable: o.movable,
        }
    }

    /// The obstacle of the file, each of its numbers checked.
    pub(super) fn to_obstacle(&self) -> (usize, Result<Obstacle, &'static str>) {
        (self.n, self.checked())
    }

    fn checked(&self) -> Result<Obstacle, &'static str> {
        if !is_valid_name(&self.name) {
            return Err(
                "name must be one word (a letter, then letters, digits, _ or -), at most 24 characters",
            );
        }
        let shape = match &self.shape {
            ShapeForm::Floor if self.n == 0 => ObstacleShape::Floor,
            ShapeForm::Floor => return Err("only OB00 is the floor"),
            ShapeForm::Box { size_mm: [x, y, z] } => {
                ObstacleShape::Box { size: Vector3::new(*x, *y, *z) }
            }
            ShapeForm::Cylinder { radius_mm, height_mm } => {
                ObstacleShape::Cylinder { radius: *radius_mm, height: *height_mm }
            }
            ShapeForm::Sphere { radius_mm } => ObstacleShape::Sphere { radius: *radius_mm },
            ShapeForm::Mesh { source, pieces_mm } => ObstacleShape::Mesh {
                source: source.clone(),
                pieces: pieces_mm
                    .iter()
                    .map(|p| p.iter().map(|&[x, y, z]| Vector3::new(x, y, z)).collect())
                    .collect(),
            },
        };
        if let ObstacleShape::Mesh { pieces, .. } = &shape {
            if !shape.is_valid() {
                return Err(
                    "a mesh has 1 to 32 pieces of at least 4 vertices each, 4096 in all, within 100 m",
                );
            }
            if !pieces.iter().all(|p| crate::cell::mesh::encloses_volume(p)) {
                return Err("a mesh's piece encloses no volume (its vertices are flat)");
            }
        } else if !shape.is_valid() {
            return Err("sizes must be positive and finite");
        }
        if !self.centre_mm.iter().all(|v| v.is_finite()) {
            return Err("centre_mm must be finite");
        }
        let rotation: UnitQuaternion<f64> = unit_quaternion(self.quaternion_wxyz)?;
        let [x, y, z] = self.centre_mm;
        Ok(Obstacle {
            name: self.name.clone(),
            shape,
            centre: Vector3::new(x, y, z),
            rotation,
            held: self.held,
            movable: self.movable,
        })
    }
}

// The refusal of a mesh below says these numbers in words.
const _: () =
    assert!(crate::cell::mesh::MAX_PIECES == 32 && crate::cell::mesh::MAX_PIECE_VERTICES == 4096);

/// Refuses a second held obstacle: the gripper holds one at most.
pub(super) fn check_held(ob: &Table<Obstacle>, at: &LineOf<'_>) -> Result<(), FileError> {
    let mut held = ob.iter().filter(|(_, o)| o.held).map(|(n, _)| n);
    if let (Some(first), Some(second)) = (held.next(), held.next()) {
        return Err(FileError::Invalid {
            path: None,
            line: at(TableKind::Ob, second),
            reason: format!(
                "OB{second:02} is held as well as OB{first:02}: the gripper holds one at most"
            ),
        });
    }
    Ok(())
}

/// Refuses more obstacles than a cell may have (the floor included), at the first past it.
pub(super) fn check_count(ob: &Table<Obstacle>, at: &LineOf<'_>) -> Result<(), FileError> {
    let max = crate::cell::model::MAX_OBSTACLES;
    match ob.iter().nth(max) {
        Some((n, _)) => Err(FileError::Invalid {
            path: None,
            line: at(TableKind::Ob, n),
            reason: format!(
                "OB{n:02}: a work cell has {max} obstacles at most, the floor among them"
            ),
        }),
        None => Ok(()),
    }
}

/// Refuses meshes with more vertices in all than a cell may have, at the first that crosses it.
pub(super) fn check_mesh_budget(ob: &Table<Obstacle>, at: &LineOf<'_>) -> Result<(), FileError> {
    let mut total = 0;
    for (n, o) in ob.iter() {
        total += o.shape.mesh_vertices();
        if total > crate::cell::mesh::MAX_CELL_VERTICES {
            return Err(FileError::Invalid {
                path: None,
                line: at(TableKind::Ob, n),
                reason: format!(
                    "OB{n:02}: the meshes have more than {} vertices in all",
                    crate::cell::mesh::MAX_CELL_VERTICES
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests;
