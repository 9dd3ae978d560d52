//! Benchmarks of the interpreter (`cargo bench -p teleassist --bench interpreter`): one memory
//! command parsed and carried out, a script of 10 000 DEFIPT lines, and one strategy tick of a
//! TRADRO in mode V. Results in BENCHMARKS.md.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

use std::hint::black_box;

use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use nalgebra::{Point3, Vector3};
use teleassist::control::coordination::{Inversion, decoupled_rates};
use teleassist::control::execution::SimulatedArm;
use teleassist::control::runtime::{Controller, ControllerConfig, SteppedController};
use teleassist::control::strategy::{
    Dof, DofMode, Ramp, StickGuidance, StickInput, Tolerances, guide_sticks,
};
use teleassist::interpreter::parse::parse_line;
use teleassist::interpreter::{Session, Waiting};
use teleassist::memory::SpaceMemory;
use teleassist::robot::ArmModel;

fn session(model: &ArmModel) -> Session<SteppedController<SimulatedArm>> {
    let arm = SimulatedArm::new(model, model.home);
    let ctl = SteppedController::new(
        Controller::new(model.clone(), ControllerConfig::default(), arm).unwrap(),
        false,
    );
    Session::new(
        model.clone(),
        SpaceMemory::new(model.gripper_centre_in_ra * 1e3),
        ctl,
        Waiting::Script,
    )
}

fn interpreter(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    c.bench_function("parse a DEFIPT line", |b| {
        b.iter(|| parse_line(black_box("DEFIPT AB A 01 Z +150.5")));
    });
    c.bench_function("parse + execute DEFIPT AB CO (memory command)", |b| {
        b.iter_batched(
            || session(&model),
            |mut s| s.execute(black_box("DEFIPT AB CO 1200 -300.5 845")),
            BatchSize::LargeInput,
        );
    });
    // A table holds 10 000 elements, 00 included: half the points absolute, half of the OT.
    let script: Vec<String> = (0..10_000)
        .map(|i| {
            format!(
                "DEFIPT {} CO {} {} {}",
                if i % 2 == 0 { "AB" } else { "PI" },
                i % 97,
                -(i % 13),
                i
            )
        })
        .collect();
    let mut group = c.benchmark_group("script");
    group.sample_size(20);
    group.bench_function("10 000 DEFIPT lines, parsed and carried out", |b| {
        b.iter_batched(
            || session(&model),
            |mut s| {
                for line in &script {
                    s.execute(line).unwrap();
                }
                s
            },
            BatchSize::LargeInput,
        );
    });
    group.finish();

    // One strategy tick of TRADRO V: the stick law, its saturation, and one inversion.
    let pose = model.forward(&model.home);
    let tool = model.gripper_centre_in_ra;
    let dof = Dof {
        direction: Vector3::z(),
        tool_frame: false,
        follows_pointing: false,
        input: StickInput { stick: 0, axis: 0 },
        sign: 1.0,
        mode: DofMode::Velocity,
    };
    let guidance = StickGuidance {
        translation: [Some(dof), None, None],
        rotation: [None; 3],
        point_in_ra: tool,
        centre_in_ra: tool,
        origin: Some(Point3::from(pose.point_in_world(&tool).coords)),
        full_speed_m_s: 0.25,
        full_turn_rad_s: 1.0,
    };
    let tol = Tolerances { gain_per_s: 5.0, position_m: 1e-4, angle_rad: 1e-3, joint_rad: 1e-4 };
    let sticks = [Some([0.7, 0.0, 0.0]), Some([0.0; 3]), None, None];
    let inversion = Inversion::default();
    c.bench_function("TRADRO V strategy tick (stick law, cap, one inversion)", |b| {
        let mut state = guidance.start(&pose);
        let mut ramp = Ramp::default();
        b.iter(|| {
            let pose = model.forward(black_box(&model.home));
            let g = guide_sticks(
                &guidance, &mut state, &model, &pose, &tool, &sticks, &mut ramp, &tol, 0.02,
            );
            match g.setpoint {
                teleassist::control::coordination::Setpoint::Twist { twist, point_in_ra } => {
                    let a = pose.point_in_world(&point_in_ra);
                    decoupled_rates(&pose, &a, &twist.linear, &twist.angular, &inversion).0
                }
                _ => teleassist::robot::Joints::zeros(),
            }
        });
    });
}

criterion_group!(benches, interpreter);
criterion_main!(benches);
