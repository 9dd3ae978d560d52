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
        })
    }
}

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

#[cfg(test)]
mod tests {
    use nalgebra::{UnitQuaternion, Vector3};

    use super::super::{from_json, to_json};
    use crate::memory::{Margins, Obstacle, ObstacleShape, SpaceMemory};

    fn cell() -> SpaceMemory {
        let mut m = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
        m.ma.add(Vector3::new(1500.0, -300.0, 700.0)).unwrap();
        let obstacle = |name: &str, shape, centre, rotation, held| Obstacle {
            name: name.to_owned(),
            shape,
            centre,
            rotation,
            held,
        };
        m.ob.add(obstacle(
            "TABLE",
            ObstacleShape::Box { size: Vector3::new(600.0, 1300.0, 650.0) },
            Vector3::new(1500.0, 0.0, 325.0),
            UnitQuaternion::identity(),
            false,
        ))
        .unwrap();
        m.ob.add(obstacle(
            "COLUMN",
            ObstacleShape::Cylinder { radius: 150.0, height: 2500.0 },
            Vector3::new(500.0, -1500.0, 1250.0),
            UnitQuaternion::from_euler_angles(0.1, -0.2, 1.3),
            false,
        ))
        .unwrap();
        m.ob.add(obstacle(
            "BALL",
            ObstacleShape::Sphere { radius: 40.5 },
            Vector3::new(0.1, -2.25, 260.0),
            UnitQuaternion::identity(),
            true,
        ))
        .unwrap();
        // A mesh: two blocks, one at the origin, one beside it.
        let block = |x0: f64| -> Vec<Vector3<f64>> {
            (0..8)
                .map(|i| {
                    let bit = |k: u32| f64::from((i >> k) & 1);
                    Vector3::new(x0 + 100.0 * bit(0), 50.0 * bit(1), 40.0 * bit(2))
                })
                .collect()
        };
        m.ob.add(obstacle(
            "FIXTURE",
            ObstacleShape::Mesh {
                source: "cell/fixture.obj".into(),
                pieces: vec![block(0.0), block(100.0)],
            },
            Vector3::new(1400.0, 300.0, 650.0),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.5),
            false,
        ))
        .unwrap();
        m.margins = Margins { influence_mm: 120.5, stop_mm: 15.0, padding_mm: 0.0 };
        m
    }

    fn refused(text: &str) -> String {
        from_json(text, None).unwrap_err().to_string()
    }

    #[test]
    fn a_version_2_file_round_trips_to_the_bit() {
        let m = cell();
        let text = to_json(&m);
        assert!(text.contains("\"version\": 2") && text.contains("\"kind\": \"cylinder\""));
        assert!(
            text.contains("\"kind\": \"mesh\"")
                && text.contains("\"source\": \"cell/fixture.obj\"")
        );
        let back = from_json(&text, None).unwrap();
        assert_eq!(back, m);
        assert_eq!(to_json(&back), text);
    }

    #[test]
    fn a_version_1_file_loads_with_the_floor_alone_and_the_default_margins() {
        let m = cell();
        let mut value: serde_json::Value = serde_json::from_str(&to_json(&m)).unwrap();
        let object = value.as_object_mut().unwrap();
        object.remove("ob");
        object.remove("margins");
        object.insert("version".to_owned(), 1.into());
        let v1 = serde_json::to_string_pretty(&value).unwrap();
        let back = from_json(&v1, None).unwrap();
        assert_eq!(back.ob.len(), 1);
        assert_eq!(back.ob.get(0), Ok(&Obstacle::floor()));
        assert_eq!(back.margins, Margins::default());
        assert_eq!((back.ma, back.ta, back.mp, back.tp), (m.ma, m.ta, m.mp, m.tp));
        // A version 1 file with the version 2 fields is not one.
        let mixed = to_json(&cell()).replace("\"version\": 2", "\"version\": 1");
        assert!(refused(&mixed).contains("a version 1 file has no ob or margins"));
        let future = to_json(&cell()).replace("\"version\": 2", "\"version\": 3");
        assert!(refused(&future).contains("line 3: version 3 is not one this build reads"));
    }

    #[test]
    fn a_version_2_file_without_its_work_cell_is_refused() {
        let mut value: serde_json::Value = serde_json::from_str(&to_json(&cell())).unwrap();
        value.as_object_mut().unwrap().remove("margins");
        let text = serde_json::to_string_pretty(&value).unwrap();
        assert!(refused(&text).contains("a version 2 file has margins, and this one has none"));
        value.as_object_mut().unwrap().remove("ob");
        let text = serde_json::to_string_pretty(&value).unwrap();
        assert!(refused(&text).contains("has an ob table"));
    }

    /// The line of `needle` in `text`, 1-based.
    fn line(text: &str, needle: &str) -> usize {
        text[..text.find(needle).unwrap()].matches('\n').count() + 1
    }

    #[test]
    fn bad_sizes_names_floors_and_holds_are_refused_with_their_line() {
        let text = to_json(&cell());
        let ob = text.find("\"ob\": [").unwrap();
        let at =
            |n: usize| line(&text[ob..], &format!("\"n\": {n},")) + line(&text, "\"ob\": [") - 1;
        let cases = [
            ("\"radius_mm\": 150.0", "\"radius_mm\": 0.0", 2, "OB02: sizes must be positive"),
            ("\"radius_mm\": 40.5", "\"radius_mm\": -40.5", 3, "OB03: sizes must be positive"),
            ("650.0\n", "-650.0\n", 1, "OB01: sizes must be positive"),
            ("\"TABLE\"", "\"THE TABLE\"", 1, "OB01: name must be one word"),
            ("\"TABLE\"", "\"\"", 1, "OB01: name must be one word"),
            ("\"kind\": \"sphere\"", "\"kind\": \"floor\"", 3, "OB03: only OB00 is the floor"),
            ("\"FLOOR\"", "\"GROUND\"", 0, "OB00 must be the floor"),
        ];
        for (from, to, n, why) in cases {
            let bad = text.replacen(from, to, 1);
            assert_ne!(bad, text, "{from}");
            let err = refused(&bad);
            assert!(err.contains(why), "{from} → {to}: {err}");
            assert!(err.starts_with(&format!("line {}: ", at(n))), "{from} → {to}: {err}");
        }
        // A second held obstacle (the table, besides the ball), named at the later one.
        let table = text.find("\"TABLE\"").unwrap();
        let pattern = "\"held\": false";
        let held = table + text[table..].find(pattern).unwrap();
        let two = format!("{}\"held\": true{}", &text[..held], &text[held + pattern.len()..]);
        let err = refused(&two);
        assert!(err.starts_with(&format!("line {}: OB03 is held as well as OB01", at(3))), "{err}");
        // Numbers out of range and shapes this build does not know fail in the parser, with a line.
        for (from, to) in
            [("\"radius_mm\": 150.0", "\"radius_mm\": 1e999"), ("\"sphere\"", "\"mesh\"")]
        {
            let err = refused(&text.replacen(from, to, 1));
            assert!(err.starts_with("line "), "{err}");
        }
    }

    #[test]
    fn meshes_with_flat_or_too_few_vertices_are_refused_with_their_line() {
        let m = cell();
        let text = to_json(&m);
        let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let pieces = |v: &mut serde_json::Value| -> serde_json::Value {
            v["ob"][4]["shape"]["pieces_mm"].take()
        };
        let good = pieces(&mut value);
        let cases = [
            // A piece flattened onto z = 0.
            (
                serde_json::json!([[[0, 0, 0], [100, 0, 0], [0, 50, 0], [100, 50, 0]]]),
                "a mesh's piece encloses no volume",
            ),
            // A piece of three vertices.
            (
                serde_json::json!([[[0, 0, 0], [100, 0, 0], [0, 50, 10]]]),
                "a mesh has 1 to 32 pieces",
            ),
            // No piece at all.
            (serde_json::json!([]), "a mesh has 1 to 32 pieces"),
        ];
        for (bad, why) in cases {
            value["ob"][4]["shape"]["pieces_mm"] = bad;
            let err = refused(&serde_json::to_string_pretty(&value).unwrap());
            assert!(err.contains(&format!("OB04: {why}")), "{err}");
        }
        value["ob"][4]["shape"]["pieces_mm"] = good;
        assert_eq!(from_json(&serde_json::to_string_pretty(&value).unwrap(), None).unwrap(), m);
    }

    #[test]
    fn margins_that_make_no_sense_are_refused() {
        let text = to_json(&cell());
        let margins_line = line(&text, "\"margins\"");
        for (from, to) in [
            ("\"stop_mm\": 15.0", "\"stop_mm\": 150.0"),
            ("\"stop_mm\": 15.0", "\"stop_mm\": 0.0"),
            ("\"padding_mm\": 0.0", "\"padding_mm\": -1.0"),
        ] {
            let err = refused(&text.replacen(from, to, 1));
            assert!(err.starts_with(&format!("line {margins_line}: margins must be")), "{err}");
        }
        assert!(
            refused(&text.replacen("\"stop_mm\": 15.0", "\"stop_mm\": null", 1))
                .starts_with("line ")
        );
    }
}
