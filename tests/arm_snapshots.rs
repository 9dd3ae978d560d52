//! Real arms drawn with their own meshes (issue 24): each URDF loaded as `--robot` loads it, its
//! visual meshes (COLLADA for the KUKAs, as ROS-Industrial publishes them, fetched by `.ci/arms`)
//! or, with none, the shapes made from its geometry; the arm moved by a joint motion, then the 3D
//! view drawn on lavapipe and compared with the references in `snapshots/` (approved by eye).
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod snapshot_support;

use teleassist::cli::NamedArm;
use teleassist_render::{Gpu, OFFSCREEN_FORMAT, Offscreen, Renderer, View, wgpu};
use teleassist_tests::{run_lines, script_session_for, view_scene_with};

const W: u32 = 1280;
const H: u32 = 720;

/// `file` (under `tests/`), moved by `motion`, drawn and compared with `arm_<name>.png`.
fn check(file: &str, motion: &str, name: &str) {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    assert!(
        path.is_file(),
        "{}: missing (the real arms are fetched by `bash .ci/arms`)",
        path.display()
    );
    let arm = NamedArm::load(Some(&path), &[]).and_then(NamedArm::guarded).unwrap();
    let (meshes, said) = arm.meshes().unwrap();
    println!("{name}: {} drawn with {said}", arm.model.name);
    let mut session = script_session_for(arm.model.clone());
    run_lines(&mut session, &[motion]);
    let scene = view_scene_with(&mut session, &meshes, View::Iso, (None, None), (W, H));
    let gpu = Gpu::headless_on(wgpu::Backends::VULKAN)
        .expect("a Vulkan adapter (CI installs Mesa's lavapipe)");
    let mut renderer =
        Renderer::new(&gpu.device, &gpu.queue, OFFSCREEN_FORMAT, if gpu.msaa { 4 } else { 1 });
    let target = Offscreen::new(&gpu, &renderer, W, H).unwrap();
    let image = target.render(&gpu, &mut renderer, &scene).unwrap();
    snapshot_support::check(&format!("arm_{name}"), &image, snapshot_support::VIEW);
}

const KUKA: &str = "../target/arms/rtbdata/xacro/kuka_description";

#[test]
fn the_kuka_kr6_r900_sixx_is_drawn_with_its_own_meshes() {
    check(&format!("{KUKA}/kuka_kr6/urdf/kr6r900sixx.urdf"), "ARTIC 30 -70 80 0 45 0", "kr6");
}

#[test]
fn the_kuka_kr16_2_is_drawn_with_its_own_meshes() {
    check(&format!("{KUKA}/kuka_kr16/urdf/kr16_2.urdf"), "ARTIC 30 -70 80 0 45 0", "kr16");
}

#[test]
fn the_kuka_kr210_l150_is_drawn_with_its_own_meshes() {
    check(&format!("{KUKA}/kuka_kr210/urdf/kr210l150.urdf"), "ARTIC 30 20 -20 0 60 0", "kr210");
}

#[test]
fn an_arm_without_meshes_is_drawn_with_the_shapes_of_its_geometry() {
    check("urdf/abb_irb140.urdf", "ARTIC 30 20 -20 0 60 0", "irb140");
}

#[test]
fn a_ur5e_is_drawn_with_pieces_along_its_chain() {
    // No meshes, an offset wrist: the generated pieces follow the chain (a housing on each axis,
    // tubes along it and across), sized by the arm.
    check("urdf/ur5e.urdf", "ARTIC 30 -70 100 -120 -90 0", "ur5e");
}
