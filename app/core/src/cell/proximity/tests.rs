//! The distances against analytic cases: a rod and a block against a sphere, a box and the floor,
//! within 0.1 mm; the real arm at home above a sphere; penetration reads negative.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::*;
use crate::cell::body::Piece;
use crate::cell::model::CellObstacle;
use crate::memory::{Margins, ObstacleShape};

const MM: f64 = 1e-4; // 0.1 mm, in metres

fn obstacle(number: usize, shape: ObstacleShape, centre: [f64; 3]) -> CellObstacle {
    CellObstacle {
        number,
        name: format!("O{number}"),
        shape,
        centre: Vector3::from(centre),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

fn placed_piece(piece: &Piece) -> Vec<(SharedShape, Pose)> {
    let (shape, at) = piece_shape(piece).unwrap();
    vec![(shape, pose(&at))]
}

fn placed_obstacle(o: &CellObstacle) -> Vec<(SharedShape, Pose)> {
    obstacle_shapes(o).into_iter().map(|(shape, at)| (shape, pose(&at))).collect()
}

fn distance(piece: &Piece, o: &CellObstacle) -> (f64, Vector3<f64>) {
    let (d, _, _, n) = Monitor::nearest(&placed_piece(piece), &placed_obstacle(o), 10.0).unwrap();
    (d, n)
}

fn rod(a: [f64; 3], b: [f64; 3], radius: f64) -> Piece {
    Piece::Rod { a: Point3::from(a), b: Point3::from(b), radius }
}

#[test]
fn a_rod_and_a_sphere() {
    let sphere = obstacle(1, ObstacleShape::Sphere { radius: 100.0 }, [0.5, 0.0, 0.5]);
    let (d, n) = distance(&rod([0.0, 0.0, 0.0], [0.0, 0.0, 1.0], 0.05), &sphere);
    assert!((d - 0.35).abs() < MM, "{d}");
    assert!((n - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-3, "the normal {n} points to the rod");
}

#[test]
fn a_block_and_a_box_turned_about_z() {
    let block = Piece::Block {
        centre: Point3::origin(),
        half: Vector3::new(0.1, 0.2, 0.3),
        z: Vector3::z(),
        x: Vector3::x(),
    };
    let mut cube = obstacle(
        2,
        ObstacleShape::Box { size: Vector3::new(200.0, 200.0, 200.0) },
        [1.0, 0.0, 0.0],
    );
    let (d, _) = distance(&block, &cube);
    assert!((d - 0.8).abs() < MM, "{d}");
    // Turned 45° about Z, its edge comes nearer by (√2 − 1)·100 mm.
    cube.rotation =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_4);
    let (d, _) = distance(&block, &cube);
    let expected = 1.0 - 0.1 * std::f64::consts::SQRT_2 - 0.1;
    assert!((d - expected).abs() < MM, "{d} against {expected}");
}

#[test]
fn a_tilted_rod_above_the_floor() {
    let floor = obstacle(0, ObstacleShape::Floor, [0.0, 0.0, 0.0]);
    let (d, n) = distance(&rod([0.0, 0.0, 0.3], [0.5, 0.0, 0.8], 0.05), &floor);
    // The lowest point is on the rim of the lower end: r·sin 45° below its centre.
    let expected = 0.3 - 0.05 * std::f64::consts::FRAC_1_SQRT_2;
    assert!((d - expected).abs() < MM, "{d} against {expected}");
    assert!((n - Vector3::z()).norm() < 1e-3, "{n}");
}

#[test]
fn a_cylinder_obstacle_stands_along_z() {
    // A column of radius 100 mm, 2 m high, centred at 1 m: a rod beside it and one above it.
    let column =
        obstacle(3, ObstacleShape::Cylinder { radius: 100.0, height: 2000.0 }, [1.0, 0.0, 1.0]);
    let (d, _) = distance(&rod([0.5, 0.0, 0.5], [0.5, 0.0, 1.5], 0.05), &column);
    assert!((d - 0.35).abs() < MM, "beside: {d}");
    let (d, _) = distance(&rod([1.0, 0.0, 2.5], [1.0, 0.0, 3.0], 0.05), &column);
    assert!((d - 0.5).abs() < MM, "above: {d}");
}

#[test]
fn a_rod_inside_a_box_is_at_a_negative_distance() {
    let cube = obstacle(
        4,
        ObstacleShape::Box { size: Vector3::new(400.0, 400.0, 400.0) },
        [0.0, 0.0, 0.0],
    );
    let (d, _) = distance(&rod([0.0, 0.0, -0.05], [0.0, 0.0, 0.05], 0.02), &cube);
    assert!(d < -0.1, "{d}");
}

#[test]
fn the_arm_at_home_above_a_sphere_is_as_near_as_its_fingers() {
    // A 50 mm sphere 200 mm under the gripper centre (1080, 0, 1460) mm: the fingers' inner
    // faces end 48 mm off the axis at the centre's height.
    let model = ArmModel::rv80().unwrap();
    let sphere = obstacle(1, ObstacleShape::Sphere { radius: 50.0 }, [1.08, 0.0, 1.26]);
    let cell = CellModel { obstacles: vec![sphere], margins: Margins::default() };
    let near = Monitor::new(&model, &cell).proximities(&model, &model.home);
    let first = near
        .iter()
        .find(|p| p.other == Other::Obstacle(1))
        .expect("the sphere is within the influence distance");
    assert_eq!(first.body, 6, "the gripper is nearest: {first:?}");
    let expected = (0.048f64.powi(2) + 0.2f64.powi(2)).sqrt() - 0.05 - 0.01;
    assert!((first.distance - expected).abs() < MM, "{} against {expected}", first.distance);
    assert!(first.normal.z > 0.9, "the normal points up, to the fingers: {}", first.normal);
}

#[test]
fn the_arm_at_home_is_clear_of_itself_and_of_the_floor() {
    let model = ArmModel::rv80().unwrap();
    let floor = obstacle(0, ObstacleShape::Floor, [0.0, 0.0, 0.0]);
    let cell = CellModel { obstacles: vec![floor], margins: Margins::default() };
    let m = Monitor::new(&model, &cell);
    // The pairs the arm's sampled reach can bring together are checked whatever the margins:
    // the wrist and the gripper against the base, the gripper against the turret and against
    // the wrist's fork (clear of it at home); the pairs the reach never brings near are a stop
    // only should they come within ds.
    let checked = |i: usize, j: usize| m.self_pairs.iter().any(|p| (p.0, p.1) == (i, j));
    for (i, j) in [(0, 4), (0, 5), (0, 6), (1, 6), (4, 6)] {
        assert!(checked(i, j), "({i}, {j}) is not checked: {:?}", m.self_pairs);
    }
    assert!(m.never_pairs.contains(&(0, 3)), "{:?}", m.never_pairs);
    let fine = Monitor::new(
        &model,
        &CellModel {
            obstacles: Vec::new(),
            margins: Margins { influence_mm: 150.0, stop_mm: 5.0, padding_mm: 2.0 },
        },
    );
    assert_eq!(fine.self_pairs.len(), m.self_pairs.len(), "MARGES changes no pair");
    let near = m.proximities(&model, &model.home);
    assert!(near.iter().all(|p| p.distance > m.stop_distance()), "{near:?}");
    assert!(near.iter().all(|p| p.resting), "at home every pair is at rest: {near:?}");
}

#[test]
fn a_rod_in_the_notch_of_a_mesh_bracket() {
    // The L-shaped bracket (a foot 100 mm high, an upright at x 0–100 mm), turned a quarter
    // about Z and set at (1, 0, 0) m: the rod stands over the foot, 170 mm from the upright.
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cell/bracket.obj");
    let mesh = crate::cell::mesh::read_obj(&path).unwrap();
    let pieces = crate::cell::mesh::decompose(&mesh, "bracket.obj").unwrap();
    let mut bracket =
        obstacle(1, ObstacleShape::Mesh { source: "bracket.obj".into(), pieces }, [1.0, 0.0, 0.0]);
    bracket.rotation =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), std::f64::consts::FRAC_PI_2);
    // The bracket's x is the world's y: the notch is over y 0.1–0.4 m.
    let (d, n) = distance(&rod([1.0, 0.32, 0.25], [1.0, 0.32, 0.35], 0.05), &bracket);
    assert!((d - 0.15).abs() < 1e-4, "{d}");
    assert!((n - Vector3::z()).norm() < 1e-3, "{n}");
    // Beside the upright, near its top: 60 mm from its face at y = 0.1 m. Where two pieces
    // meet the decomposition may take a voxel of one into the other (the bracket's 400 mm in 48
    // voxels): never farther than the surface, never more than a voxel nearer.
    let (d, n) = distance(&rod([1.0, 0.21, 0.3], [1.0, 0.21, 0.38], 0.05), &bracket);
    assert!(d <= 0.06 + 1e-4 && d > 0.06 - 0.4 / 48.0, "{d}");
    assert!(n.y > 0.99, "{n}");
}
