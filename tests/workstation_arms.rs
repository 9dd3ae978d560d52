//! The workstation on the arms people have (issue 24), driven as an operator would through
//! egui_kittest: started on the KUKA KR 16-2 from its URDF (its meshes drawn, its kinematics
//! driven, the console of a node on that arm), and File > Open arm… putting it on another arm and
//! back, the memory of each kept under its own key.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod workstation_support;

use egui_kittest::kittest::Queryable;
use nalgebra::Vector3;
use teleassist::console::workstation::Workstation;
use workstation_support::{SIZE, fresh, one_at_a_time, said, type_command, wait};

#[test]
fn an_arm_loaded_from_its_urdf_is_the_one_shown_and_driven() {
    let _one = one_at_a_time();
    // The KUKA KR 16-2 as ROS-Industrial publishes it, with its COLLADA meshes (`.ci/arms`).
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/arms/rtbdata/xacro/kuka_description/kuka_kr16/urdf/kr16_2.urdf");
    let arm = teleassist::cli::NamedArm::load(Some(&file), &[])
        .and_then(teleassist::cli::NamedArm::guarded)
        .unwrap();
    let model = arm.model.clone();
    let (meshes, drawn_with) = arm.meshes().unwrap();
    assert_eq!(drawn_with, "the 7 visual elements of its URDF");
    let mut h = egui_kittest::Harness::builder()
        .with_size(SIZE)
        .wgpu()
        .build_eframe(move |cc| Workstation::from_creation_for(cc, arm.model, meshes).unwrap());
    wait(&mut h, 0.3);
    let lines = h.state().console_lines();
    assert!(said(&h, "teleassist: kuka_kr16_2, the controller"), "{lines:?}");
    // Not the RV80's demonstration cell: its memory is the arm's own, empty but for the floor.
    assert!(said(&h, "memory of space: an empty memory"), "{lines:?}");
    assert!(workstation_support::said_in_status(&h, "Joints · kuka_kr16_2"));
    // Its meshes drawn: the KUKA's orange fills the view.
    let image = h.render().unwrap();
    let orange =
        image.pixels().filter(|p| p[0] > 180 && p[1] > 60 && p[1] < 170 && p[2] < 60).count();
    assert!(orange > 3000, "the arm is not drawn ({orange} orange pixels)");
    type_command(&mut h, "ARTIC 20 -70 80 30 60 40 V 50");
    wait(&mut h, 4.0);
    assert!(said(&h, "ARTIC: done in"), "{:?}", h.state().console_lines());
    let q = nalgebra::Vector6::new(20.0_f64, -70.0, 80.0, 30.0, 60.0, 40.0).map(f64::to_radians);
    let s = h.state().snapshot();
    assert!((s.joints - q).amax() < 1e-3, "the joints are at {:?}", s.joints);
    // The OT point where this arm's own kinematics put it (the RV80's would be metres away).
    let expected = model.forward(&q).point_in_world(&model.gripper_centre_in_ra);
    assert!((s.tool - expected).norm() < 1e-3, "the OT point is at {}, not {expected}", s.tool);
    // The console of a node on this arm (the RV80's workstation is not: workstation_remote.rs).
    let dir = teleassist_tests::network_support::test_dir("workstation-kr16");
    let ep = format!("tcp/127.0.0.1:{}", teleassist_tests::network_support::free_port());
    let robot = file.to_str().unwrap();
    let _node =
        teleassist_tests::network_support::serve(&dir, "node", &ep, "kr16ws", &["--robot", robot]);
    let form = teleassist::console::remote::ConnectForm {
        endpoint: ep,
        cell: "kr16ws".to_owned(),
        user: "alice".to_owned(),
        zenoh: String::new(),
    };
    h.state_mut().connect(&form).unwrap();
    wait(&mut h, 1.5);
    let status = h.state().link_status().expect("on the node");
    assert!(status.connected && status.other_arm.is_none(), "{status:?}");
    // The node's arm, at its home: the joints shown are the node's.
    let s = h.state().snapshot();
    assert!((s.joints - model.home).amax() < 1e-3, "the joints are at {:?}", s.joints);
}

/// A storage as eframe's, in memory.
#[derive(Default)]
struct Kept(std::collections::HashMap<String, String>);

impl eframe::Storage for Kept {
    fn get_string(&self, key: &str) -> Option<String> {
        self.0.get(key).cloned()
    }
    fn set_string(&mut self, key: &str, value: String) {
        self.0.insert(key.to_owned(), value);
    }
    fn remove_string(&mut self, key: &str) {
        self.0.remove(key);
    }
    fn flush(&mut self) {}
}

#[test]
fn file_open_arm_puts_the_workstation_on_another_arm_and_back_losing_nothing() {
    let _one = one_at_a_time();
    let kr16 = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/arms/rtbdata/xacro/kuka_description/kuka_kr16/urdf/kr16_2.urdf");
    let rv80 = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/rv80.toml");
    let mut storage = Kept::default();
    let mut h = fresh();
    h.step();
    // The menu offers it.
    h.get_by_label("File").click();
    h.step();
    h.step();
    let _ = h.get_by_label("Open arm…");
    h.key_press(egui::Key::Escape);
    type_command(&mut h, "DEFIPT AB CO 1500 0 900");
    // The KR 16's memory of an earlier release, kept under the key of then: found.
    let arm = teleassist::cli::NamedArm::load(Some(&kr16), &[])
        .and_then(teleassist::cli::NamedArm::guarded)
        .unwrap();
    let earlier = teleassist::console::memory_store::earlier_memory_key(&arm.model).unwrap();
    assert_ne!(earlier, teleassist::console::memory_store::memory_key(&arm.model));
    let mut kept = teleassist::memory::SpaceMemory::new(arm.model.gripper_centre_in_ra * 1e3);
    kept.points_mut(true).add(Vector3::new(900.0, 100.0, 800.0)).unwrap();
    eframe::Storage::set_string(&mut storage, &earlier, teleassist::memory::file::to_json(&kept));
    let name = h.state_mut().open_arm_file(&kr16, Some(&mut storage)).unwrap();
    assert_eq!(name, "kuka_kr16_2");
    wait(&mut h, 0.3);
    let lines = h.state().console_lines();
    assert!(said(&h, "the arm is now kuka_kr16_2"), "{lines:?}");
    assert!(said(&h, "the cell guards it with the 7 collision elements of its URDF"), "{lines:?}");
    assert!(lines.iter().any(|l| l.starts_with("> DEFIPT AB CO 1500 0 900")), "the lines stay");
    assert!(workstation_support::said_in_status(&h, "Joints · kuka_kr16_2"));
    assert_eq!(h.state().memory().points(true).len(), 2, "the KR 16's own memory: O and its point");
    type_command(&mut h, "ARTIC 20 -70 80 30 60 40 V 50");
    wait(&mut h, 4.0);
    assert!(said(&h, "ARTIC: done in"), "{:?}", h.state().console_lines());
    // Back on the RV80: its memory as it was left, the typed point in it.
    h.state_mut().open_arm_file(&rv80, Some(&mut storage)).unwrap();
    wait(&mut h, 0.3);
    let back = h
        .state()
        .memory()
        .points(true)
        .iter()
        .any(|(_, p)| (p - Vector3::new(1500.0, 0.0, 900.0)).norm() < 1e-9);
    assert!(back, "the RV80's memory came back");
    // Not from a file that is not an arm: nothing changes.
    let err = h.state_mut().open_arm_file(std::path::Path::new("/nonexistent.urdf"), None);
    assert!(err.unwrap_err().contains("cannot read"), "says why");
    assert!(workstation_support::said_in_status(&h, "Joints · RV80"));
}
