//! Benchmarks of the kinematics and the control levels (`cargo bench -p teleassist`), side by side
//! with a peer library on the same chain and targets: the `k` crate's `JacobianIkSolver` (openrr)
//! for the inverse kinematics, and a plain 6×6 damped least-squares step through nalgebra's SVD
//! for the rate inversion. Results and the machine are in BENCHMARKS.md.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use k::InverseKinematicsSolver;
use nalgebra::{Isometry3, Matrix6, UnitQuaternion, Vector3, Vector6};
use teleassist::control::coordination::{
    Coordination, Inversion, Setpoint, Twist, decoupled_rates,
};
use teleassist::control::strategy::{CoincideGoal, Envelope, Ramp, coincidence_twist};
use teleassist::robot::{ArmModel, IkSolver};

mod peer;

use peer::{k_successes, random_configurations, to_k};

const TARGETS: usize = 200;

/// The same chain in `k`, from the shipped URDF (which a test keeps equal to the one generated
/// from the data file); its end is link 6.
fn k_arm() -> k::SerialChain<f64> {
    let chain = k::Chain::<f64>::from_urdf_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../assets/rv80.urdf"
    ))
    .unwrap();
    let end = chain.find("joint_6").unwrap();
    k::SerialChain::from_end(end)
}

fn damped_svd_step(j: &Matrix6<f64>, twist: &Vector6<f64>, lambda: f64) -> Vector6<f64> {
    let svd = j.svd(true, true);
    let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
    let s = svd.singular_values.map(|s| s / (s * s + lambda * lambda));
    v_t.transpose() * Matrix6::from_diagonal(&s) * u.transpose() * twist
}

fn kinematics(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    let configurations = random_configurations(&model, TARGETS, f64::INFINITY);
    let q = configurations[0];
    let pose = model.forward(&q);
    let a = pose.point_in_world(&model.gripper_centre_in_ra);
    let (v, w) = (Vector3::new(0.3, -0.2, 0.1), Vector3::new(0.1, 0.2, -0.3));
    let inversion = Inversion::default();

    c.bench_function("forward kinematics (all frames)", |b| {
        b.iter(|| model.forward(black_box(&q)));
    });
    c.bench_function("geometric jacobian", |b| {
        b.iter(|| black_box(&pose).jacobian_at(black_box(&a)));
    });
    c.bench_function("decoupled inversion (two 3x3, damped)", |b| {
        b.iter(|| decoupled_rates(black_box(&pose), &a, &v, &w, &inversion));
    });
    let j = pose.jacobian_at(&a);
    let twist6 = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
    c.bench_function("peer: 6x6 damped least squares via SVD", |b| {
        b.iter(|| damped_svd_step(black_box(&j), black_box(&twist6), 0.01));
    });
}

fn control(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    let q = random_configurations(&model, 1, f64::INFINITY)[0];
    let pose = model.forward(&q);
    let a = pose.point_in_world(&model.gripper_centre_in_ra);
    let inversion = Inversion::default();
    // One strategy tick: FK of the reference, the coincidence law, the ramp, one inversion.
    let goal = CoincideGoal {
        point_in_ra: model.gripper_centre_in_ra,
        target: a + Vector3::new(0.2, 0.3, -0.2),
        rotation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.4) * pose.rotation(),
        speed_fraction: 0.5,
    };
    let envelopes =
        [Envelope { max_speed: 0.75, accel: 3.0 }, Envelope { max_speed: 1.0, accel: 4.0 }];
    c.bench_function("strategy+coordination tick (law, ramp, one inversion)", |b| {
        let mut ramp = Ramp::default();
        b.iter(|| {
            let pose = model.forward(black_box(&q));
            let t = coincidence_twist(&goal, &pose, 5.0);
            let s =
                ramp.scale([t.linear.norm(), t.angular.norm()], [0.4, 0.4], envelopes, 5.0, 0.02);
            let a = pose.point_in_world(&goal.point_in_ra);
            decoupled_rates(&pose, &a, &(t.linear * s), &(t.angular * s), &inversion)
        });
    });
    // The same plus the reference integrated over the whole 20 ms strategy period at 1 ms.
    c.bench_function("strategy period (tick + 20 ms reference at 1 ms substeps)", |b| {
        let mut coordination = Coordination::new(&model, q, 0.001, 0.02, inversion);
        let mut ramp = Ramp::default();
        b.iter(|| {
            coordination.reset(q);
            let pose = model.forward(&coordination.reference());
            let t = coincidence_twist(&goal, &pose, 5.0);
            let s =
                ramp.scale([t.linear.norm(), t.angular.norm()], [0.4, 0.4], envelopes, 5.0, 0.02);
            let twist = Twist { linear: t.linear * s, angular: t.angular * s };
            coordination.set_setpoint(Setpoint::Twist { twist, point_in_ra: goal.point_in_ra });
            coordination.advance(&model, 0.02)
        });
    });
}

fn inverse_kinematics(c: &mut Criterion) {
    let model = ArmModel::rv80().unwrap();
    let configurations = random_configurations(&model, TARGETS, f64::INFINITY);
    // Inverse kinematics on the same targets: ours (every solution, closed form) against k's
    // Jacobian solver started from home (one solution, iterative).
    let targets_ra: Vec<Isometry3<f64>> =
        configurations.iter().map(|q| model.world_from_ra(q)).collect();
    let targets_link6: Vec<k::Isometry3<f64>> =
        configurations.iter().map(|q| to_k(&model.forward(q).world_from_link[5])).collect();
    let solver = IkSolver::new(&model);
    let mut i = 0;
    c.bench_function("closed-form IK (all solutions)", |b| {
        b.iter(|| {
            i = (i + 1) % TARGETS;
            solver.solve(black_box(&targets_ra[i]))
        });
    });
    let arm = k_arm();
    let k_solver = k::JacobianIkSolver::new(1e-4, 1e-3, 0.5, 100);
    let home: Vec<f64> = model.home.iter().copied().collect();
    let mut i = 0;
    c.bench_function("peer: k JacobianIkSolver (one solution from home)", |b| {
        b.iter(|| {
            i = (i + 1) % TARGETS;
            arm.set_joint_positions_clamped(&home);
            let _ = k_solver.solve(&arm, black_box(&targets_link6[i]));
        });
    });

    // Success rates, printed beside the timings.
    let ours = targets_ra
        .iter()
        .filter(|t| {
            solver.solve(t).is_ok_and(|s| {
                s.as_slice().iter().any(|s| {
                    let back = model.world_from_ra(&s.q);
                    (back.translation.vector - t.translation.vector).norm() < 1e-9
                })
            })
        })
        .count();
    let theirs = k_successes(&arm, &k_solver, &home, &targets_link6);
    let listed: usize =
        targets_ra.iter().filter_map(|t| solver.solve(t).ok()).map(|s| s.as_slice().len()).sum();
    println!("IK success on {TARGETS} random reachable targets: closed form {ours}, k {theirs}");
    #[allow(clippy::cast_precision_loss)] // a few hundred
    let average = listed as f64 / TARGETS as f64;
    println!(
        "closed form: {average:.2} solutions a target on average, whole-turn aliases included"
    );
}

criterion_group!(benches, kinematics, control, inverse_kinematics);
criterion_main!(benches);
