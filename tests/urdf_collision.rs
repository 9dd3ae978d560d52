//! The cell knows the arm's own shape (issue 24): an arm loaded from its URDF is guarded with the
//! URDF's collision elements, not with the shapes generated for the RV80. Judged against the
//! collision meshes themselves, read here from their STL files by a reader of the test's own and
//! measured as triangle meshes (parry's distance to a triangle mesh: not our hulls, not our
//! pieces, not our monitor): on the KUKA KR 210 L150 as ROS-Industrial publishes it, a box set
//! 60 mm off the upper arm's side is seen at that distance (the generated shapes saw it
//! nowhere within their range), and a full-speed turn of J1 toward a box beside the forearm stops the real
//! forearm short of the stop distance, read from the encoder trace. The same through a node
//! served on the KR 210, the box put in by the operator 0.3 s into the motion while a second
//! session of the same user asks for a motion of its own, read from the node's trace.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure
#![allow(clippy::cast_possible_truncation)] // metres, to parry's f32

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use parry3d::math::{Pose, Vector};
use parry3d::shape::{Cuboid, TriMesh};
use teleassist::cell::proximity::{Monitor, Other};
use teleassist::cell::{CellModel, CellObstacle};
use teleassist::control::runtime::{ControllerPort, Motion, Request};
use teleassist::control::strategy::JointGoal;
use teleassist::memory::{Margins, ObstacleShape};
use teleassist::robot::{ArmModel, Joints};
use teleassist_tests::simulated;

const KR210: &str = "../target/arms/rtbdata/xacro/kuka_description/kuka_kr210";

fn kr210() -> ArmModel {
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(KR210).join("urdf/kr210l150.urdf");
    assert!(file.exists(), "{} (fetched by `bash .ci/arms`)", file.display());
    teleassist::cli::NamedArm::load(Some(&file), &[])
        .and_then(teleassist::cli::NamedArm::guarded)
        .unwrap()
        .model
}

/// A binary STL's triangles, read here: 80 bytes of header, a count, 50 bytes a triangle.
fn stl(link: &str) -> TriMesh {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(KR210)
        .join(format!("meshes/kr210l150/collision/{link}.stl"));
    let bytes = std::fs::read(&path).unwrap();
    let n = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    assert_eq!(bytes.len(), 84 + 50 * n, "{} is a binary STL", path.display());
    let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for t in 0..n {
        let at = 84 + 50 * t + 12;
        for v in 0..3 {
            let p = at + 12 * v;
            vertices.push(Vector::new(f(p), f(p + 4), f(p + 8)));
        }
        let i = (3 * t) as u32;
        triangles.push([i, i + 1, i + 2]);
    }
    TriMesh::new(vertices, triangles).unwrap()
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x as f32, t.y as f32, t.z as f32),
        parry3d::math::Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32)
            .normalize(),
    )
}

fn a_box(centre: [f64; 3], size_m: [f64; 3]) -> CellModel {
    CellModel::with_floor(vec![CellObstacle {
        number: 1,
        name: "BOX".into(),
        shape: ObstacleShape::Box { size: Vector3::from(size_m) * 1000.0 },
        centre: Vector3::from(centre),
        rotation: UnitQuaternion::identity(),
        held: false,
    }])
}

/// The distance from the arm's collision meshes (links 1 to 6; their files are in their links'
/// frames) at `q` to the axis-aligned box, metres, and the link nearest.
fn mesh_distance(
    model: &ArmModel,
    meshes: &[TriMesh],
    q: &Joints,
    centre: [f64; 3],
    size: [f64; 3],
) -> (f64, usize) {
    let arm = model.forward(q);
    let half = Vector::new(size[0] as f32, size[1] as f32, size[2] as f32) / 2.0;
    let cuboid = Cuboid::new(half);
    let at = pose(&Isometry3::translation(centre[0], centre[1], centre[2]));
    (1..=6)
        .map(|k| {
            let link = pose(&arm.world_from_link[k - 1]);
            let d = parry3d::query::distance(&link, &meshes[k], &at, &cuboid).unwrap();
            (f64::from(d.distance), k)
        })
        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a })
}

fn meshes() -> Vec<TriMesh> {
    ["base_link", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"]
        .iter()
        .map(|l| stl(l))
        .collect()
}

#[test]
fn a_box_off_the_real_upper_arm_is_seen_where_it_is() {
    let model = kr210();
    let collision = model.collision.clone().expect("the URDF's collision elements are read");
    assert!(collision.source.contains("7 meshes"), "{}", collision.source);
    let meshes = meshes();
    // The upper arm's side, at home: its vertex farthest toward -y.
    let arm = model.forward(&model.home);
    let side = meshes[2]
        .vertices()
        .iter()
        .map(|v| {
            arm.world_from_link[1] * Point3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z))
        })
        .min_by(|a, b| a.y.total_cmp(&b.y))
        .unwrap();
    // A 100 mm cube 60 mm off it.
    let size = [0.1, 0.1, 0.1];
    let centre = [side.x, side.y - 0.06 - 0.05, side.z];
    let (real, link) = mesh_distance(&model, &meshes, &model.home, centre, size);
    assert_eq!(link, 2);
    assert!((real - 0.06).abs() < 0.002, "the meshes put it {:.1} mm away", real * 1e3);
    let seen = |model: &ArmModel| {
        let monitor = Monitor::new(model, &a_box(centre, size));
        monitor
            .proximities(model, &model.home)
            .into_iter()
            .filter(|p| p.other == Other::Obstacle(1))
            .map(|p| p.distance + Margins::default().padding_mm / 1e3)
            .fold(f64::INFINITY, f64::min)
    };
    let guarded = seen(&model);
    println!("60 mm off the upper arm: the cell sees {:.1} mm", guarded * 1e3);
    assert!((guarded - real).abs() < 0.002, "the cell sees {:.1} mm", guarded * 1e3);
    // What the RV80's generated shapes made of it.
    let mut generated = model.clone();
    generated.collision = None;
    let before = seen(&generated);
    println!("with the generated shapes: {:.1} mm", before * 1e3);
    assert!(before > real + 0.1, "the generated shapes saw {:.1} mm", before * 1e3);
}

#[test]
fn a_full_speed_turn_into_a_box_beside_the_forearm_stops_the_real_forearm_short() {
    let model = kr210();
    let meshes = meshes();
    // Beside the forearm, 45° round J1 at a metre from its axis, over the forearm's height.
    let (centre, size) = ([0.707, -0.707, 1.95], [0.2, 0.2, 0.6]);
    let cell = a_box(centre, size);
    let mut c = simulated(&model, model.home);
    c.set_cell(cell).unwrap();
    let mut goal = model.home;
    goal[0] = -90f64.to_radians();
    c.send(Request::Motion {
        id: 1,
        motion: Motion::Joints(JointGoal { q: goal, speed_fraction: 1.0 }),
    })
    .unwrap();
    for _ in 0..300 {
        c.send(Request::Advance { secs: 0.02 }).unwrap();
    }
    let s = c.latest();
    assert_eq!(s.fault, None);
    assert!(
        s.joints[0] > -80f64.to_radians(),
        "it did not stop: J1 at {:.1}°",
        s.joints[0].to_degrees()
    );
    let trace = c.take_trace();
    assert!(trace.len() > 100);
    let (nearest, link) = trace
        .iter()
        .map(|t| mesh_distance(&model, &meshes, &t.joints, centre, size))
        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
    let m = Margins::default();
    let floor = (m.stop_mm + m.padding_mm) / 1e3;
    println!(
        "J1 at full speed toward the box: the real link {link} came to {:.1} mm of it (stop \
         distance and padding {:.0} mm); J1 stopped at {:.1}°",
        nearest * 1e3,
        floor * 1e3,
        s.joints[0].to_degrees()
    );
    assert_eq!(link, 3, "the forearm meets it");
    assert!(nearest >= floor - 0.001, "the real forearm came {:.1} mm near", nearest * 1e3);
    assert!(nearest < floor + 0.03, "held near it: {:.1} mm", nearest * 1e3);
}

#[test]
fn the_makers_shapes_are_not_padded_against_each_other() {
    // The KR 6 R900 sixx raising its upper arm: its link 2 passes some 40 mm over its base's
    // hull, under the 20 mm stop distance plus two 10 mm paddings; the maker's hulls envelop
    // the links already, and its own pairs are kept 20 mm apart unpadded (MoveIt pads none).
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/arms/rtbdata/xacro/kuka_description/kuka_kr6/urdf/kr6r900sixx.urdf");
    let model = teleassist::cli::NamedArm::load(Some(&file), &[])
        .and_then(teleassist::cli::NamedArm::guarded)
        .unwrap()
        .model;
    assert!(model.collision.is_some());
    let mut session = teleassist_tests::script_session_for(model.clone());
    let said = teleassist_tests::run_lines(&mut session, &["ARTIC 30 -70 80 0 45 0"]);
    assert!(said.iter().any(|l| l.starts_with("ARTIC V 20: done")), "{said:?}");
    // On the way its own bodies stayed 20 mm apart, as the cell measures them unpadded.
    let monitor = Monitor::new(&model, &CellModel::with_floor(vec![]));
    let q = Joints::from([30.0f64, -70.0, 80.0, 0.0, 45.0, 0.0].map(f64::to_radians));
    let own = monitor
        .proximities(&model, &q)
        .into_iter()
        .filter(|p| matches!(p.other, Other::Body(_)))
        .map(|p| p.distance)
        .fold(f64::INFINITY, f64::min);
    assert!(own >= 0.02, "its own bodies {:.1} mm apart", own * 1e3);
}

#[test]
fn the_gripper_against_the_wrist_stays_checked_on_the_kukas() {
    // The maker's hull of link 4 closes over its fork, a few centimetres from link 6: that pair
    // is checked unpadded rather than left out, and none is within the stop distance in every
    // pose (left out as "always").
    for arm in ["kuka_kr6/urdf/kr6r900sixx", "kuka_kr16/urdf/kr16_2", "kuka_kr210/urdf/kr210l150"] {
        let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("../target/arms/rtbdata/xacro/kuka_description/{arm}.urdf"));
        let model = teleassist::cli::NamedArm::load(Some(&file), &[])
            .and_then(teleassist::cli::NamedArm::guarded)
            .unwrap()
            .model;
        let monitor = Monitor::new(&model, &CellModel::with_floor(vec![]));
        let matrix = monitor.sample_self_collision(&model, 2000, 1981);
        assert!(matrix.always.is_empty(), "{arm}: {:?}", matrix.always);
        assert!(matrix.checked.contains(&[4, 6]), "{arm}: {:?}", matrix.checked);
        let wrist = monitor
            .proximities(&model, &model.home)
            .into_iter()
            .find(|p| p.body == 6 && p.other == Other::Body(4))
            .unwrap_or_else(|| panic!("{arm}: the gripper against the wrist is not checked"));
        assert!(wrist.distance > monitor.stop_for(6, Other::Body(4)), "{arm}: {wrist:?}");
        // Folded at full speed toward J5's end, it stops short of the stop distance.
        let mut c = simulated(&model, model.home);
        let mut goal = model.home;
        goal[4] = model.joints[4].max_rad - 0.05;
        let motion = Motion::Joints(JointGoal { q: goal, speed_fraction: 1.0 });
        c.send(Request::Motion { id: 1, motion }).unwrap();
        for _ in 0..150 {
            c.send(Request::Advance { secs: 0.02 }).unwrap();
        }
        let trace = c.take_trace();
        let nearest = trace
            .iter()
            .filter_map(|t| monitor.self_distance(&model, &t.joints, 4, 6))
            .fold(f64::INFINITY, f64::min);
        println!(
            "{arm}: J5 folded at full speed, link 6 and the gripper {:.1} mm from link 4",
            nearest * 1e3
        );
        assert!(nearest >= 0.019, "{arm}: {:.1} mm", nearest * 1e3);
    }
}

#[test]
fn a_box_put_beside_a_kuka_nodes_forearm_mid_motion_is_never_reached() {
    use std::time::Duration;
    use teleassist::control::runtime::ControllerPort as _;
    use teleassist_node::LeaseAsk;
    use teleassist_tests::network_support::{
        KeepAlive, console_on, free_port, serve, test_dir, trace_rows, wait_until,
    };
    // A node on the KR 210 as an operator would serve it; a console holds control and turns J1
    // at full speed; 0.3 s in, the operator puts a box beside the forearm in the way. Meanwhile
    // a second session of the same user, holding nothing, asks for a motion of its own.
    let model = kr210();
    let meshes = meshes();
    let file =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(KR210).join("urdf/kr210l150.urdf");
    let dir = test_dir("kr210-box");
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let trace = dir.join("node.csv");
    let robot = file.to_str().unwrap();
    let args = ["--robot", robot, "--trace", trace.to_str().unwrap()];
    let _node = serve(&dir, "node", &ep, "kr210", &args);
    let (mut port, link) = console_on(&model, &ep, "kr210", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    let (mut other, other_link) = console_on(&model, &ep, "kr210", "alice", None).unwrap();
    let _other_alive = KeepAlive::new(&other_link);
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()));
    let mut goal = model.home;
    goal[0] = -90f64.to_radians();
    let motion = Motion::Joints(JointGoal { q: goal, speed_fraction: 1.0 });
    port.send(Request::Motion { id: 1, motion }).unwrap();
    let mut away = model.home;
    away[0] = 60f64.to_radians();
    let theirs = Motion::Joints(JointGoal { q: away, speed_fraction: 1.0 });
    other.send(Request::Motion { id: 2, motion: theirs }).unwrap();
    std::thread::sleep(Duration::from_millis(300));
    let (centre, size) = ([0.707, -0.707, 1.95], [0.2, 0.2, 0.6]);
    port.set_cell(a_box(centre, size)).unwrap();
    assert!(wait_until(3.0, || link.status().cell_version >= 2), "the node took the box");
    std::thread::sleep(Duration::from_secs(4));
    let rows = trace_rows(&trace);
    assert!(rows.len() > 100, "the node's trace");
    let q_of = |q: &[f64; 6]| Joints::from_iterator(q.iter().map(|d| d.to_radians()));
    let (nearest, link_near) = rows
        .iter()
        .map(|(_, q)| mesh_distance(&model, &meshes, &q_of(q), centre, size))
        .fold((f64::INFINITY, 0), |a, b| if b.0 < a.0 { b } else { a });
    let last = rows.last().unwrap().1;
    let m = Margins::default();
    let floor = (m.stop_mm + m.padding_mm) / 1e3;
    println!(
        "KR 210 node, box put beside the forearm mid-motion: the real link {link_near} came to \
         {:.1} mm of it; J1 at {:.1}°",
        nearest * 1e3,
        last[0]
    );
    assert!(
        last[0] < -10.0,
        "the holder's motion ran (J1 at {:.1}°), not the other session's",
        last[0]
    );
    assert!(nearest >= floor - 0.002, "the real arm came {:.1} mm near", nearest * 1e3);
}
