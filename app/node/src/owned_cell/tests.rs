//! The node's cell against what consoles ask of it: its own obstacles stay, a console's come
//! and go, a part is taken only from the gripper's fingers with the arm still, the margins
//! keep their floor.

use nalgebra::{UnitQuaternion, Vector3};
use teleassist_core::cell::{CellModel, CellObstacle};
use teleassist_core::memory::{Margins, ObstacleShape};
use teleassist_core::robot::{ArmModel, IkSolver, Joints};

use super::{ArmNow, MarginFloor, NodeCell};

fn boxed(number: usize, name: &str, centre_mm: [f64; 3], size_mm: [f64; 3]) -> CellObstacle {
    CellObstacle {
        number,
        name: name.into(),
        shape: ObstacleShape::Box { size: Vector3::from(size_mm) },
        centre: Vector3::from(centre_mm) / 1e3,
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

/// The demonstration cell's table and part, as the node loads them.
fn demo() -> CellModel {
    CellModel::with_floor(vec![
        boxed(1, "TABLE", [1500.0, 0.0, 325.0], [600.0, 1300.0, 650.0]),
        boxed(2, "PART", [1500.0, -300.0, 685.0], [40.0, 40.0, 70.0]),
    ])
}

fn still(q: Joints) -> ArmNow {
    ArmNow { joints: q, reference: q, still: true }
}

fn node_cell(model: &ArmModel) -> NodeCell {
    NodeCell::new(model, demo(), MarginFloor::default(), vec![2]).unwrap()
}

/// What merging `asked` came to: its notes and whether the cell in force changed (committed at
/// once, as the controller would take it).
struct Came {
    notes: Vec<String>,
    changed: bool,
}

impl std::fmt::Debug for Came {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "changed {} {:?}", self.changed, self.notes)
    }
}

fn merge(cell: &mut NodeCell, asked: &CellModel, arm: &ArmNow) -> Came {
    let merged = cell.merge(asked, arm);
    let changed = merged.cell.is_some();
    if let Some(c) = merged.cell {
        cell.commit(c);
    }
    Came { notes: merged.notes, changed }
}

#[test]
fn a_console_cannot_remove_move_or_reshape_the_nodes_obstacles() {
    let model = ArmModel::rv80().unwrap();
    let mut cell = node_cell(&model);
    let home = still(model.home);
    // Removed: kept, and said.
    let mut asked = demo();
    asked.obstacles.retain(|o| o.number != 1);
    let merged = merge(&mut cell, &asked, &home);
    assert!(!merged.changed && merged.notes[0].contains("OB01 TABLE is the node's"), "{merged:?}");
    // Moved, shrunk: kept as the node has it.
    let mut asked = demo();
    asked.obstacles[1].centre.z -= 0.3;
    asked.obstacles[2].shape = ObstacleShape::Box { size: Vector3::new(1.0, 1.0, 1.0) };
    let merged = merge(&mut cell, &asked, &home);
    assert!(!merged.changed, "{merged:?}");
    assert!(merged.notes.iter().any(|n| n.contains("cannot move it")));
    assert!(merged.notes.iter().any(|n| n.contains("cannot reshape")));
    assert_eq!(cell.in_force(), &demo());
    assert_eq!(cell.version(), 1);
}

#[test]
fn a_console_adds_and_removes_its_own_obstacles_each_checked_clear_of_the_arm() {
    let model = ArmModel::rv80().unwrap();
    let mut cell = node_cell(&model);
    let home = still(model.home);
    let mut asked = demo();
    asked.obstacles.push(boxed(3, "CRATE", [0.0, 1200.0, 200.0], [400.0, 400.0, 400.0]));
    let merged = merge(&mut cell, &asked, &home);
    assert!(merged.changed && merged.notes.is_empty(), "{merged:?}");
    assert_eq!(cell.version(), 2);
    assert!(cell.in_force().obstacles.iter().any(|o| o.name == "CRATE"));
    // One put onto the gripper (at home the gripper centre is at 1080, 0, 1460 mm): refused.
    let mut onto = asked.clone();
    onto.obstacles.push(boxed(4, "ONTO", [1080.0, 0.0, 1460.0], [100.0, 100.0, 100.0]));
    let merged = merge(&mut cell, &onto, &home);
    assert!(!merged.changed && merged.notes[0].contains("within the stop distance"), "{merged:?}");
    // Its own: removed when the console removes it.
    let merged = merge(&mut cell, &demo(), &home);
    assert!(merged.changed && merged.notes.is_empty());
    assert_eq!(cell.in_force(), &demo());
}

#[test]
fn the_margins_keep_the_nodes_floor() {
    let model = ArmModel::rv80().unwrap();
    let mut cell = node_cell(&model);
    let mut asked = demo();
    asked.margins = Margins { influence_mm: 100.0, stop_mm: 1.0, padding_mm: 0.0 };
    let merged = merge(&mut cell, &asked, &still(model.home));
    assert!(merged.notes[0].contains("at least 5 mm"), "{merged:?}");
    let m = cell.in_force().margins;
    assert_eq!((m.stop_mm, m.padding_mm), (5.0, 2.0));
    let under = CellModel { margins: asked.margins, ..demo() };
    assert!(NodeCell::new(&model, under, MarginFloor::default(), vec![]).is_err());
}

/// The joints with the gripper centre at `point_mm`, the tool pointing down.
fn reaching(model: &ArmModel, point_mm: [f64; 3]) -> Joints {
    let ik = IkSolver::new(model);
    let down = UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0);
    let target = nalgebra::Point3::from(Vector3::from(point_mm) / 1e3);
    let ra = ArmModel::ra_for_point(&target, &down, &model.gripper_centre_in_ra);
    ik.solve(&ra).unwrap().nearest_to(&model.home).unwrap().q
}

#[test]
fn the_gripper_takes_only_what_it_holds_with_the_arm_still_and_sets_it_down_where_it_is() {
    let model = ArmModel::rv80().unwrap();
    let mut cell = node_cell(&model);
    let mut take = demo();
    take.obstacles[2].held = true;
    // From home, 1.5 m away: refused, in words.
    let merged = merge(&mut cell, &take, &still(model.home));
    assert!(!merged.changed, "{merged:?}");
    assert!(merged.notes[0].contains("takes only what it holds"), "{merged:?}");
    // The table, from right over it: fixed.
    let mut table = demo();
    table.obstacles[1].held = true;
    let over_table = reaching(&model, [1500.0, 300.0, 700.0]);
    let merged = merge(&mut cell, &table, &still(over_table));
    assert!(!merged.changed && merged.notes[0].contains("is fixed"), "{merged:?}");
    // Marked movable, it is still no part the gripper can hold.
    let mut marked = NodeCell::new(&model, demo(), MarginFloor::default(), vec![1, 2]).unwrap();
    let merged = merge(&mut marked, &table, &still(over_table));
    assert!(
        !merged.changed && merged.notes[0].contains("no part the gripper can hold"),
        "{merged:?}"
    );
    // At the part, moving: refused.
    let at_part = reaching(&model, [1500.0, -300.0, 700.0]);
    let moving = ArmNow { still: false, ..still(at_part) };
    assert!(merge(&mut cell, &take, &moving).notes[0].contains("arm still"));
    // At the part, still: taken, placed by the node's own reading of the arm.
    let merged = merge(&mut cell, &take, &still(at_part));
    assert!(merged.changed && merged.notes.is_empty(), "{merged:?}");
    let held = cell.in_force().obstacles.iter().find(|o| o.number == 2).unwrap().clone();
    assert!(held.held);
    let world = model.forward(&at_part).world_from_ra * nalgebra::Point3::from(held.centre);
    assert!((world.coords - Vector3::new(1.5, -0.3, 0.685)).norm() < 1e-9, "{world}");
    // Carried 200 mm up and set down there (the console says where; the node decides).
    let up = reaching(&model, [1500.0, -300.0, 900.0]);
    let set_down = demo();
    let merged = merge(&mut cell, &set_down, &still(up));
    assert!(merged.changed && merged.notes.is_empty(), "{merged:?}");
    let part = cell.in_force().obstacles.iter().find(|o| o.number == 2).unwrap();
    assert!(!part.held);
    assert!((part.centre - Vector3::new(1.5, -0.3, 0.885)).norm() < 1e-6, "{:?}", part.centre);
}

/// A mesh of 32 pieces of 128 vertices each (4 096, the most one obstacle may have), a ball of
/// 50 mm at `x` mm.
fn ball_mesh(number: usize, x: f64) -> CellObstacle {
    let piece: Vec<Vector3<f64>> = (0..128)
        .map(|i| {
            let k = f64::from(i) + 0.5;
            let (z, phi) = (1.0 - 2.0 * k / 128.0, std::f64::consts::PI * (3.0 - 5f64.sqrt()) * k);
            let r = (1.0 - z * z).sqrt();
            Vector3::new(r * phi.cos(), r * phi.sin(), z) * 50.0
        })
        .collect();
    CellObstacle {
        number,
        name: format!("BALL{number}"),
        shape: ObstacleShape::Mesh { source: "ball.obj".into(), pieces: vec![piece; 32] },
        centre: Vector3::new(x, -1.5, 0.5),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

#[test]
fn a_consoles_cell_that_would_overfill_the_nodes_is_not_put_in_force() {
    let model = ArmModel::rv80().unwrap();
    let node = CellModel::with_floor(vec![ball_mesh(1, 0.0)]);
    let mut cell = NodeCell::new(&model, node.clone(), MarginFloor::default(), vec![]).unwrap();
    // Valid alone (16 384 vertices: the most a cell may have), but not with the node's ball.
    let asked = CellModel::with_floor((2..6).map(|n| ball_mesh(n, n as f64 * 0.3)).collect());
    assert!(asked.is_valid());
    let merged = merge(&mut cell, &asked, &still(model.home));
    assert!(!merged.changed, "{merged:?}");
    assert!(merged.notes.iter().any(|n| n.contains("would not be a valid cell")), "{merged:?}");
    assert_eq!(cell.in_force(), &node);
    assert_eq!(cell.version(), 1);
}
