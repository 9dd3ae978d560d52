//! The work cell in the memory file: round trips, version 1 files, and each refusal with its line.
use nalgebra::{UnitQuaternion, Vector3};

use super::super::{from_json, to_json};
use crate::memory::{Margins, Obstacle, ObstacleShape, SpaceMemory};

fn cell() -> SpaceMemory {
    let mut m = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
    m.ma.add(Vector3::new(1500.0, -300.0, 700.0)).unwrap();
    // The ball is marked movable: the mark goes round the file too.
    let obstacle = |name: &str, shape, centre, rotation, held| Obstacle {
        name: name.to_owned(),
        shape,
        centre,
        rotation,
        held,
        movable: name == "BALL",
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
fn a_file_with_a_work_cell_round_trips_to_the_bit() {
    let m = cell();
    let text = to_json(&m);
    assert!(text.contains("\"version\": 3") && text.contains("\"kind\": \"cylinder\""));
    assert!(
        text.contains("\"kind\": \"mesh\"") && text.contains("\"source\": \"cell/fixture.obj\"")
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
    let mixed = to_json(&cell()).replace("\"version\": 3", "\"version\": 1");
    assert!(refused(&mixed).contains("a version 1 file has no ob or margins"));
    let future = to_json(&cell()).replace("\"version\": 3", "\"version\": 4");
    assert!(refused(&future).contains("line 3: version 4 is not one this build reads"));
}

#[test]
fn a_file_of_version_2_or_later_without_its_work_cell_is_refused() {
    let mut value: serde_json::Value = serde_json::from_str(&to_json(&cell())).unwrap();
    value.as_object_mut().unwrap().remove("margins");
    let text = serde_json::to_string_pretty(&value).unwrap();
    assert!(refused(&text).contains("a version 3 file has margins, and this one has none"));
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
    let at = |n: usize| line(&text[ob..], &format!("\"n\": {n},")) + line(&text, "\"ob\": [") - 1;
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
    for (from, to) in [("\"radius_mm\": 150.0", "\"radius_mm\": 1e999"), ("\"sphere\"", "\"mesh\"")]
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
        (serde_json::json!([[[0, 0, 0], [100, 0, 0], [0, 50, 10]]]), "a mesh has 1 to 32 pieces"),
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
fn meshes_past_the_cells_vertex_budget_are_refused_at_the_one_that_crosses_it() {
    let mut m = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
    // Points on a sphere of 100 mm: 4 096 to a mesh, the most one may have.
    let ball: Vec<Vector3<f64>> = (0..4096)
        .map(|i| {
            let (a, z) = (f64::from(i) * 2.399_963, 1.0 - 2.0 * (f64::from(i) + 0.5) / 4096.0);
            let r = (1.0 - z * z).sqrt();
            Vector3::new(r * a.cos(), r * a.sin(), z) * 100.0
        })
        .collect();
    for k in 0..5 {
        m.ob.add(Obstacle {
            name: format!("BALL{k}"),
            shape: ObstacleShape::Mesh { source: "ball.obj".into(), pieces: vec![ball.clone()] },
            centre: Vector3::new(1000.0 + 300.0 * f64::from(k), 0.0, 500.0),
            rotation: UnitQuaternion::identity(),
            held: false,
            movable: false,
        })
        .unwrap();
    }
    let err = refused(&to_json(&m));
    assert!(err.contains("OB05: the meshes have more than 16384 vertices in all"), "{err}");
    m.ob.remove(5).unwrap();
    assert_eq!(from_json(&to_json(&m), None).unwrap(), m);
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
        refused(&text.replacen("\"stop_mm\": 15.0", "\"stop_mm\": null", 1)).starts_with("line ")
    );
}
