//! The stop's rules on the controller itself, the distances of the last tick set by hand where
//! a rule is about speed: each test fails if its rule is taken out.

use nalgebra::{UnitQuaternion, Vector3};

use super::*;
use crate::cell::CellObstacle;
use crate::control::execution::SimulatedArm;
use crate::control::runtime::ControllerConfig;
use crate::memory::{Margins, ObstacleShape};
use crate::robot::ArmModel;

/// A table `gap` (padded) under the fingertips (z 1460 mm at home).
fn table(gap: f64) -> CellObstacle {
    CellObstacle {
        number: 1,
        name: "TABLE".into(),
        shape: ObstacleShape::Box { size: Vector3::new(800.0, 800.0, 200.0) },
        centre: Vector3::new(1.08, 0.0, 1.46 - gap - 0.01 - 0.1),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

fn cell(obstacles: Vec<CellObstacle>, stop_mm: f64) -> CellModel {
    CellModel {
        margins: Margins { stop_mm, ..Margins::default() },
        ..CellModel::with_floor(obstacles)
    }
}

fn ticks(c: &mut Controller<SimulatedArm>, n: u32) {
    for _ in 0..n {
        let _ = c.tick();
    }
}

/// The controller at home over a table `gap` under the fingertips, past the tick that follows
/// the cell's arrival.
fn over_a_table(gap: f64) -> Controller<SimulatedArm> {
    let model = ArmModel::rv80().unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let mut c = Controller::new(model, ControllerConfig::default(), arm).unwrap();
    assert!(c.set_cell(cell(vec![table(gap)], 20.0)));
    ticks(&mut c, 12);
    assert!(!c.snapshot().stopped);
    let d = c.snapshot().nearest.unwrap().distance;
    assert!((d - gap).abs() < 1e-3, "{d}");
    c
}

/// As if the pairs had been `m` farther at the last tick.
fn seen_farther(c: &mut Controller<SimulatedArm>, m: f64) {
    for entry in &mut c.cell.previous {
        entry.distance += m;
    }
}

/// Over a table `gap` under the fingertips, turning fast on joint 1 (the gripper slides over
/// the table top at some 0.9 m/s, its distance unchanged).
fn sliding_over_a_table(gap: f64) -> Controller<SimulatedArm> {
    let mut c = over_a_table(gap);
    let mut q = c.snapshot().joints;
    q[0] += 60f64.to_radians();
    let goal = crate::control::strategy::JointGoal { q, speed_fraction: 1.0 };
    let motion = crate::control::runtime::Motion::Joints(goal);
    c.handle(&crate::control::runtime::Request::Motion { id: 1, motion });
    ticks(&mut c, 48);
    let s = c.snapshot();
    assert!(!s.stopped && s.tool_speed_m_s > 0.5, "{s:?}");
    assert!((s.nearest.unwrap().distance - gap).abs() < 1e-3);
    c
}

#[test]
fn a_pair_closing_faster_than_the_full_braking_could_stop_it_from_stops_before_ds() {
    let mut c = sliding_over_a_table(0.025);
    // Closing 15 mm a tick, where braking at the joints' full acceleration from 40 mm would
    // stop it only for a closing of a few millimetres: it can no longer stop before 20 mm.
    seen_farther(&mut c, 0.015);
    ticks(&mut c, 4);
    let s = c.snapshot();
    assert!(s.stopped);
    assert!(s.cell_stop.unwrap().distance > 0.02);
}

#[test]
fn closing_within_the_dampers_allowance_and_its_slack_does_not_stop() {
    // Seen at 21 mm, now at 20.5 mm, the arm at rest: braking could still stop it before
    // 20 mm (at rest, anything short of ds is), and it is outside ds: not a stop.
    let mut c = over_a_table(0.0205);
    seen_farther(&mut c, 0.0005);
    ticks(&mut c, 4);
    assert!(!c.snapshot().stopped);
}

#[test]
fn a_shift_of_the_obstacle_is_an_edit_not_a_speed() {
    // 4 mm nearer in one edit, to 21 mm: as a speed it would be a stop; as an edit the pair is
    // clear of the stop distance, and the damper has it.
    let mut c = over_a_table(0.025);
    assert!(c.set_cell(cell(vec![table(0.021)], 20.0)));
    ticks(&mut c, 4);
    assert!(!c.snapshot().stopped);
    // Another obstacle's edit does not cover the table's pair: seen closing fast, it stops.
    let mut c = sliding_over_a_table(0.021);
    let far = CellObstacle { number: 2, centre: Vector3::new(-1.5, 0.0, 0.5), ..table(0.0) };
    assert!(c.set_cell(cell(vec![table(0.021), far], 20.0)));
    seen_farther(&mut c, 0.005);
    ticks(&mut c, 4);
    assert!(c.snapshot().stopped);
}

#[test]
fn a_stop_distance_raised_past_a_pair_stops_even_if_another_cell_comes_before_the_tick() {
    let mut c = over_a_table(0.025);
    assert!(c.set_cell(cell(vec![table(0.025)], 30.0)));
    // A second edit before any tick (the stepped port and the worker apply each at once).
    let far = CellObstacle { number: 2, centre: Vector3::new(-1.5, 0.0, 0.5), ..table(0.0) };
    assert!(c.set_cell(cell(vec![table(0.025), far], 30.0)));
    ticks(&mut c, 4);
    let s = c.snapshot();
    assert!(s.stopped, "the pair at 25 mm is within the new 30 mm");
    assert_eq!(s.cell_stop.unwrap().other, Other::Obstacle(1));
}

#[test]
fn a_pair_within_the_stop_distance_creeping_nearer_too_slowly_for_any_tick_stops() {
    // Resting 15 mm from a table after a stop and REPRISE: within ds, opening is free.
    let model = ArmModel::rv80().unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let mut c = Controller::new(model, ControllerConfig::default(), arm).unwrap();
    assert!(c.set_cell(cell(vec![table(0.015)], 20.0)));
    ticks(&mut c, 8);
    assert!(c.snapshot().stopped, "found within ds at once");
    let epoch = c.snapshot().stop_epoch;
    c.handle(&crate::control::runtime::Request::Resume { epoch });
    ticks(&mut c, 8);
    assert!(!c.snapshot().stopped);
    // As if the arm crept 8 µm nearer every tick (under the 10 µm a tick that counts as
    // closing): each tick the pair was seen 8 µm farther, and its farthest since it came within
    // ds grows by as much.
    let mut crept = 0.0;
    while crept < 0.001 && !c.snapshot().stopped {
        seen_farther(&mut c, 0.000_008);
        for s in &mut c.cell.previous {
            if s.open.is_finite() {
                s.open += 0.000_008;
            }
        }
        crept += 0.000_008;
        ticks(&mut c, 4);
    }
    assert!(c.snapshot().stopped, "crept {:.3} mm without a stop", crept * 1e3);
    assert!(crept <= 0.0006, "stopped after {:.3} mm", crept * 1e3);
}
