//! Benchmarks of the work cell (`cargo bench -p teleassist --bench cell`): the distances of every
//! pair in range for one strategy tick, for the demonstration-sized cell (the floor, a table, a
//! part, a column), for it plus 50 more obstacles and for it plus the bracket read from its OBJ
//! file, at random poses; the decomposition of that file; one strategy period of the controller
//! (four execution ticks, one strategy tick) following a stick, with the cell's checks on and
//! off, side by side; and one of a full-speed joint motion among the cell + 50 obstacles (the
//! distances out to the braking distance, at the reference and the measured joints). Results
//! and the machine are in BENCHMARKS.md.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::cell::{CellModel, CellObstacle, Monitor};
use teleassist::control::execution::SimulatedArm;
use teleassist::control::runtime::{
    Controller, ControllerConfig, ControllerPort, Request, SteppedController,
};
use teleassist::control::sticks::StickSample;
use teleassist::interpreter::{Session, Waiting};
use teleassist::memory::{Margins, ObstacleShape, SpaceMemory};
use teleassist::robot::{ArmModel, Joints};

fn obstacle(number: usize, shape: ObstacleShape, centre: [f64; 3]) -> CellObstacle {
    CellObstacle {
        number,
        name: format!("OB{number:02}"),
        shape,
        centre: Vector3::from(centre),
        rotation: UnitQuaternion::identity(),
        held: false,
    }
}

/// The floor, a table, a part on it and a column.
fn demo_cell() -> Vec<CellObstacle> {
    vec![
        obstacle(0, ObstacleShape::Floor, [0.0, 0.0, 0.0]),
        obstacle(
            1,
            ObstacleShape::Box { size: Vector3::new(800.0, 1400.0, 650.0) },
            [1.5, 0.0, 0.325],
        ),
        obstacle(2, ObstacleShape::Box { size: Vector3::new(30.0, 30.0, 80.0) }, [1.5, -0.3, 0.69]),
        obstacle(3, ObstacleShape::Cylinder { radius: 100.0, height: 2000.0 }, [0.2, -1.2, 1.0]),
    ]
}

/// The demonstration cell and `extra` spheres and boxes scattered around the arm.
fn cell(extra: usize) -> CellModel {
    let mut rng = StdRng::seed_from_u64(0xce11);
    let mut obstacles = demo_cell();
    for i in 0..extra {
        let (r, a, z) = (
            rng.random_range(0.9..2.2),
            rng.random_range(-3.1..3.1f64),
            rng.random_range(0.1..2.0),
        );
        let centre = [r * a.cos(), r * a.sin(), z];
        let shape = if i % 2 == 0 {
            ObstacleShape::Sphere { radius: rng.random_range(40.0..150.0) }
        } else {
            ObstacleShape::Box { size: Vector3::new(100.0, 150.0, 200.0) }
        };
        obstacles.push(obstacle(10 + i, shape, centre));
    }
    CellModel { obstacles, margins: Margins::default() }
}

fn poses(model: &ArmModel) -> Vec<Joints> {
    let mut rng = StdRng::seed_from_u64(1987);
    (0..64)
        .map(|_| {
            Joints::from_fn(|i, _| {
                let j = &model.joints[i];
                rng.random_range(j.min_rad * 0.6..j.max_rad * 0.6)
            })
        })
        .collect()
}

/// The demonstration cell and the shipped bracket (an OBJ mesh, decomposed) on its table.
fn cell_with_bracket() -> CellModel {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cell/bracket.obj");
    let mesh = teleassist::cell::mesh::read_obj(&path).unwrap();
    let pieces = teleassist::cell::mesh::decompose(&mesh, "bracket.obj").unwrap();
    let mut c = cell(0);
    let source = "bracket.obj".to_owned();
    c.obstacles.push(obstacle(4, ObstacleShape::Mesh { source, pieces }, [1.3, 0.3, 0.65]));
    c
}

fn distances(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    let q = poses(&model);
    for (name, cell) in [
        ("the demonstration cell", cell(0)),
        ("the demonstration cell + 50 obstacles", cell(50)),
        ("the demonstration cell + the bracket mesh", cell_with_bracket()),
    ] {
        let monitor = Monitor::new(&model, &cell);
        let mut i = 0;
        c.bench_function(&format!("cell distances, one tick: {name}"), |b| {
            b.iter(|| {
                i = (i + 1) % q.len();
                black_box(monitor.proximities(&model, &q[i]))
            });
        });
        // As the controller asks: into buffers it keeps.
        let (mut scratch, mut out) = (teleassist::cell::Scratch::default(), Vec::new());
        c.bench_function(&format!("cell distances, one tick, kept buffers: {name}"), |b| {
            b.iter(|| {
                i = (i + 1) % q.len();
                monitor.proximities_into(&model, &q[i], &mut scratch, &mut out);
                black_box(out.len())
            });
        });
    }
}

fn strategy_period(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    for (name, with_cell) in [("without the cell", false), ("with the cell + 50 obstacles", true)] {
        let arm = SimulatedArm::new(&model, model.home);
        let ctl = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
        let memory = SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
        let port = SteppedController::new(ctl, false);
        let mut session = Session::new(model.clone(), memory, port, Waiting::Console);
        if with_cell {
            session.port().set_cell(cell(50)).unwrap();
        }
        session.execute("TRADRO Y A 00 V V 100").unwrap();
        let mut t = 0u64;
        c.bench_function(
            &format!("controller: one strategy period following a stick, {name}"),
            |b| {
                b.iter(|| {
                    // Back and forth along Y, a second each way.
                    t += 1;
                    let x = if (t / 50).is_multiple_of(2) { 0.6 } else { -0.6 };
                    session.port().stick(0, StickSample { axes: [x, 0.0, 0.0] }).unwrap();
                    session.port().send(Request::Advance { secs: 0.02 }).unwrap();
                    black_box(session.port().latest().tick)
                });
            },
        );
    }
}

/// A sphere of 300 mm of `rings` × `segments` quads, fanned: 2 × rings × segments triangles.
fn sphere_mesh(rings: u32, segments: u32) -> teleassist::cell::mesh::TriangleMesh {
    let mut m = teleassist::cell::mesh::TriangleMesh::default();
    for i in 0..=rings {
        let t = std::f64::consts::PI * f64::from(i) / f64::from(rings);
        for j in 0..segments {
            let p = std::f64::consts::TAU * f64::from(j) / f64::from(segments);
            m.vertices.push(Vector3::new(t.sin() * p.cos(), t.sin() * p.sin(), t.cos()) * 300.0);
        }
    }
    for i in 0..rings {
        for j in 0..segments {
            let (a, b) = (i * segments + j, i * segments + (j + 1) % segments);
            let (c, d) = (a + segments, b + segments);
            m.triangles.push([a, c, b]);
            m.triangles.push([b, c, d]);
        }
    }
    m
}

fn decomposition(c: &mut Criterion) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/cell/bracket.obj");
    let mesh = teleassist::cell::mesh::read_obj(&path).unwrap();
    c.bench_function("DEFIOB MAILLE: the bracket's OBJ decomposed into convex pieces", |b| {
        b.iter(|| black_box(teleassist::cell::mesh::decompose(&mesh, "bracket.obj").unwrap()));
    });
    // At the most triangles a file may bring.
    let sphere = sphere_mesh(100, 100);
    assert_eq!(sphere.triangles.len(), 20_000);
    if let Err(e) = teleassist::cell::mesh::decompose(&sphere, "sphere.obj") {
        eprintln!("the sphere: {e}");
    }
    let mut group = c.benchmark_group("DEFIOB MAILLE at the limit");
    group.sample_size(10);
    group.bench_function("a 20 000-triangle sphere decomposed into convex pieces", |b| {
        // Refused or not (its pieces may have too many vertices), the time is the wait.
        b.iter(|| black_box(teleassist::cell::mesh::decompose(&sphere, "sphere.obj").err()));
    });
    group.finish();
}

/// One strategy period of a joint motion at full speed back and forth down toward the
/// demonstration table among 50 more obstacles: the distances taken out to where the arm could
/// still brake, at the reference and at the measured joints, the braking envelope.
fn strategy_period_at_full_speed(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    let arm = SimulatedArm::new(&model, model.home);
    let ctl = Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap();
    let mut port = SteppedController::new(ctl, false);
    port.set_cell(cell(50)).unwrap();
    let deg = |q: [f64; 6]| Joints::from_fn(|i, _| q[i].to_radians());
    let (down, up) =
        (deg([-10.0, 60.0, 20.0, 0.0, 60.0, 0.0]), deg([10.0, 0.0, 0.0, 0.0, 90.0, 0.0]));
    let mut t = 0u64;
    c.bench_function(
        "controller: one strategy period of a full-speed joint motion, with the cell + 50 obstacles",
        |b| {
            b.iter(|| {
                // A new goal every 1.5 s, down toward the table and back up.
                if t.is_multiple_of(75) {
                    let q = if (t / 75).is_multiple_of(2) { down } else { up };
                    let goal = teleassist::control::strategy::JointGoal { q, speed_fraction: 1.0 };
                    let motion = teleassist::control::runtime::Motion::Joints(goal);
                    port.send(Request::Motion { id: t + 1, motion }).unwrap();
                }
                t += 1;
                port.send(Request::Advance { secs: 0.02 }).unwrap();
                black_box(port.latest().tick)
            });
        },
    );
}

criterion_group!(benches, distances, decomposition, strategy_period, strategy_period_at_full_speed);
criterion_main!(benches);
