//! Benchmarks of the arms people have (issue 24; `cargo bench -p teleassist --bench arms`, after
//! `bash .ci/arms`): the time to load each real arm as `--robot` loads it (its URDF and every mesh
//! it names, read, placed, simplified), and the IK with every solution on each (the closed forms;
//! the numerical search on rtb-data's IRB 140, whose wrist is offset), side by side with the `k`
//! crate's iterative solver on the same URDF and targets; and the cell's
//! distances one tick on each KUKA with its URDF's collision hulls, side by side with the shapes
//! generated for the RV80 that guarded it before. Results in BENCHMARKS.md.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{Criterion, criterion_group, criterion_main};
use k::InverseKinematicsSolver;
use nalgebra::Isometry3;
use teleassist::cli::NamedArm;
use teleassist::robot::{IkMethod, IkSolver};

mod peer;

use peer::{k_successes, random_configurations, to_k};

const TARGETS: usize = 200;

/// The arms: a short name, the URDF (under `target/arms/rtbdata/xacro/`, or `tests/urdf/`), and
/// the joint that ends the chain in `k`.
const ARMS: [(&str, &str, &str); 7] = [
    ("KR 6 R900 sixx", "kuka_description/kuka_kr6/urdf/kr6r900sixx.urdf", "joint_a6"),
    ("KR 16-2", "kuka_description/kuka_kr16/urdf/kr16_2.urdf", "joint_a6"),
    ("KR 120 R2500 pro", "kuka_description/kuka_kr120/urdf/kr120r2500pro.urdf", "joint_a6"),
    ("KR 210 L150", "kuka_description/kuka_kr210/urdf/kr210l150.urdf", "joint_a6"),
    ("IRB 140", "abb_irb140.urdf", "joint_6"),
    ("UR5e", "ur5e.urdf", "wrist_3_joint"),
    ("IRB 140 of rtb-data (wrist offset)", "abb_irb140_description/urdf/irb140.urdf", "joint_6"),
];

fn path(file: &str) -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    if file.contains('/') {
        root.join("target/arms/rtbdata/xacro").join(file)
    } else {
        root.join("tests/urdf").join(file)
    }
}

fn loading(c: &mut Criterion) {
    let mut group = c.benchmark_group("load");
    group.sample_size(10);
    for (name, file, _) in ARMS {
        let file = path(file);
        group.bench_function(format!("{name}: URDF and meshes"), |b| {
            b.iter(|| {
                let arm = NamedArm::load(Some(black_box(&file)), &[])
                    .and_then(NamedArm::guarded)
                    .unwrap();
                arm.meshes().unwrap()
            });
        });
    }
    group.finish();
}

fn inverse_kinematics(c: &mut Criterion) {
    for (name, file, end) in ARMS {
        let file = path(file);
        let model = NamedArm::load(Some(&file), &[]).unwrap().model;
        let configurations = random_configurations(&model, TARGETS, 3.0);
        let targets: Vec<Isometry3<f64>> =
            configurations.iter().map(|q| model.world_from_ra(q)).collect();
        let solver = IkSolver::new(&model);
        let how = match solver.method() {
            IkMethod::Search => "numerical search IK (32 starts)",
            IkMethod::SphericalWrist | IkMethod::OffsetWrist => "closed-form IK (all solutions)",
        };
        let mut i = 0;
        c.bench_function(&format!("{name}: {how}"), |b| {
            b.iter(|| {
                i = (i + 1) % TARGETS;
                solver.solve(black_box(&targets[i]))
            });
        });
        let chain = k::Chain::<f64>::from_urdf_file(&file).unwrap();
        let arm = k::SerialChain::from_end(chain.find(end).unwrap());
        let link6: Vec<k::Isometry3<f64>> =
            configurations.iter().map(|q| to_k(&model.forward(q).world_from_link[5])).collect();
        let k_solver = k::JacobianIkSolver::new(1e-4, 1e-3, 0.5, 100);
        let home: Vec<f64> = model.home.iter().copied().collect();
        let mut i = 0;
        c.bench_function(&format!("{name}: peer k JacobianIkSolver (one from home)"), |b| {
            b.iter(|| {
                i = (i + 1) % TARGETS;
                arm.set_joint_positions_clamped(&home);
                let _ = k_solver.solve(&arm, black_box(&link6[i]));
            });
        });
        if solver.method() == IkMethod::Search {
            // The controller's check before a motion, at its worst: a target out of reach, every
            // descent run to its end.
            let far = Isometry3::translation(10.0, 0.0, 1.0);
            c.bench_function(
                &format!("{name}: the controller's bounded check, out of reach"),
                |b| {
                    b.iter(|| solver.reachable(black_box(&far), &model.home));
                },
            );
        }
        let ours = targets.iter().filter(|t| solver.solve(t).is_ok()).count();
        let theirs = k_successes(&arm, &k_solver, &home, &link6);
        let listed: usize =
            targets.iter().filter_map(|t| solver.solve(t).ok()).map(|s| s.as_slice().len()).sum();
        #[allow(clippy::cast_precision_loss)] // a few thousand
        let average = listed as f64 / TARGETS as f64;
        println!(
            "{name}: IK success on {TARGETS} targets: ours {ours} ({average:.1} solutions \
             a target, aliases included), k {theirs}"
        );
    }
}

/// The cell's distances one strategy tick, at random joints: the arm's own hulls (up to 512
/// vertices each) against the generated rods and blocks, a box beside the arm in the cell.
fn guarded_shapes(c: &mut Criterion) {
    use nalgebra::{UnitQuaternion, Vector3};
    use teleassist::cell::proximity::Monitor;
    use teleassist::cell::{CellModel, CellObstacle, Scratch};
    use teleassist::memory::ObstacleShape;
    let cell = CellModel::with_floor(vec![CellObstacle {
        number: 1,
        name: "BOX".into(),
        shape: ObstacleShape::Box { size: Vector3::new(400.0, 400.0, 600.0) },
        centre: Vector3::new(0.8, -0.8, 0.8),
        rotation: UnitQuaternion::identity(),
        held: false,
    }]);
    for (name, file, _) in &ARMS[..4] {
        let hulls =
            NamedArm::load(Some(&path(file)), &[]).and_then(NamedArm::guarded).unwrap().model;
        let mut generated = hulls.clone();
        generated.collision = None;
        let q = random_configurations(&hulls, TARGETS, 1.0);
        for (shapes, model) in [("its URDF's collision hulls", &hulls), ("generated", &generated)] {
            let monitor = Monitor::new(model, &cell);
            let (mut scratch, mut out, mut i) = (Scratch::default(), Vec::new(), 0);
            c.bench_function(&format!("{name}: cell distances, one tick, {shapes}"), |b| {
                b.iter(|| {
                    i = (i + 1) % q.len();
                    monitor.proximities_into(model, &q[i], &mut scratch, &mut out);
                    black_box(out.len())
                });
            });
        }
    }
}

criterion_group!(benches, loading, inverse_kinematics, guarded_shapes);
criterion_main!(benches);
