//! The controller's tick allocates nothing (issue 23, item 9): dhat's counting allocator (the
//! only test in this binary, so that nothing else allocates meanwhile), over two seconds of a full-speed joint motion down onto
//! the demonstration table among 50 more obstacles (the distances out to the braking distance,
//! the measured arm's as well, the damper's limits, the braking envelope), once the controller's
//! buffers have grown.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{UnitQuaternion, Vector3};
use teleassist::cell::{CellModel, CellObstacle};
use teleassist::control::execution::SimulatedArm;
use teleassist::control::runtime::{Controller, ControllerConfig, Motion, Request};
use teleassist::control::strategy::JointGoal;
use teleassist::memory::ObstacleShape;
use teleassist::robot::Joints;

// dhat's heap profiler as the allocator, in its testing mode: it counts every block allocated.
#[global_allocator]
static ALLOC: dhat::Alloc = dhat::Alloc;

fn demo_cell_and_fifty() -> CellModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/demo_cell.json");
    let mut cell = CellModel::from_memory(&teleassist::memory::file::load(&path).unwrap());
    for i in 0..50_u32 {
        let (a, r, z) =
            (f64::from(i) * 0.37, 1.9 + f64::from(i % 5) * 0.1, 0.3 + f64::from(i % 7) * 0.25);
        let shape = if i % 2 == 0 {
            ObstacleShape::Sphere { radius: 60.0 }
        } else {
            ObstacleShape::Box { size: Vector3::new(100.0, 150.0, 200.0) }
        };
        cell.obstacles.push(CellObstacle {
            number: 10 + i as usize,
            name: format!("B{i}"),
            shape,
            centre: Vector3::new(r * a.cos(), r * a.sin(), z),
            rotation: UnitQuaternion::identity(),
            held: false,
        });
    }
    cell
}

#[test]
fn a_tick_allocates_nothing_once_the_buffers_have_grown() {
    let _profiler = dhat::Profiler::builder().testing().build();
    let model = teleassist::robot::ArmModel::rv80().unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let mut c = Controller::new(model, ControllerConfig::default(), arm).unwrap();
    assert!(c.set_cell(demo_cell_and_fifty()));
    let q = Joints::from([-10.0f64, 80.0, 30.0, 0.0, 60.0, 0.0].map(f64::to_radians));
    c.handle(&Request::Motion {
        id: 1,
        motion: Motion::Joints(JointGoal { q, speed_fraction: 1.0 }),
    });
    // The buffers grow over the first ticks, the fastest part of the motion among them.
    for _ in 0..200 {
        let _ = c.tick();
        c.drain_events().for_each(drop);
    }
    let before = dhat::HeapStats::get().total_blocks;
    let mut near = 0_usize;
    for _ in 0..400 {
        let _ = c.tick();
        c.drain_events().for_each(drop);
        near += usize::from(c.snapshot().nearest.is_some());
    }
    let allocations = dhat::HeapStats::get().total_blocks - before;
    assert!(near > 50, "the arm came near the table: {near} ticks with a pair in range");
    assert_eq!(allocations, 0, "{allocations} allocations in 400 ticks");
}
