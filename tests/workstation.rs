//! The workstation driven as an operator would, through egui_kittest on the wgpu renderer
//! (headless, lavapipe): the real app, its 3D view drawn through its paint callback, the controller
//! running in its real-time worker thread.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use nalgebra::Point3;
use teleassist::console::workstation::Workstation;
use teleassist::control::runtime::MotionState;

fn harness() -> Harness<'static, Workstation> {
    Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .wgpu()
        .build_eframe(|cc| Workstation::from_creation(cc).expect("the workstation starts"))
}

/// Steps frames for about `secs` of wall time: the controller runs in real time.
fn wait(h: &mut Harness<'_, Workstation>, secs: f64) {
    let end = Instant::now() + Duration::from_secs_f64(secs);
    while Instant::now() < end {
        h.step();
        std::thread::sleep(Duration::from_millis(15));
    }
}

/// Types a command into the command line and presses Enter.
fn type_command(h: &mut Harness<'_, Workstation>, line: &str) {
    let input = h.get_by_role(Role::TextInput);
    input.focus();
    input.type_text(line);
    h.step();
    h.key_press(egui::Key::Enter);
    h.step();
    h.step();
}

#[test]
fn the_workstation_starts_and_draws_the_arm_in_its_view() {
    let mut h = harness();
    wait(&mut h, 0.3);
    let _stop = h.get_by_label("STOP  (Esc)");
    let image = h.render().expect("the wgpu renderer draws the window");
    let orange =
        image.pixels().filter(|p| p[0] > 180 && p[1] > 60 && p[1] < 170 && p[2] < 60).count();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target");
    let _ = image.save(dir.join("workstation_start.png"));
    assert!(orange > 3000, "the arm is not drawn in the 3D view ({orange} orange pixels)");
}

#[test]
fn typing_a_coinci_moves_the_arm_there() {
    let mut h = harness();
    wait(&mut h, 0.2);
    type_command(&mut h, "DEFIPT AB CO 1300 200 1100");
    type_command(&mut h, "COINCI MP 01 MA 01 V 80");
    assert!(
        h.state().console_lines().iter().any(|l| l.starts_with("COINCI MP01 → MA01")),
        "{:?}",
        h.state().console_lines()
    );
    wait(&mut h, 4.0);
    let tool = h.state().snapshot().tool;
    assert!((tool - Point3::new(1.3, 0.2, 1.1)).norm() < 5e-4, "the arm is at {tool}");
    assert_eq!(h.state().snapshot().motion_state, MotionState::Done);
}

#[test]
fn escape_halts_a_coinci_midway() {
    let mut h = harness();
    wait(&mut h, 0.2);
    type_command(&mut h, "DEFIPT AB CO 1200 -500 700");
    type_command(&mut h, "COINCI MP 01 MA 01 V 30");
    wait(&mut h, 0.8);
    h.key_press(egui::Key::Escape);
    h.step();
    wait(&mut h, 0.6);
    let s = *h.state().snapshot();
    assert_eq!(s.motion_state, MotionState::Stopped);
    assert!((s.tool - Point3::new(1.2, -0.5, 0.7)).norm() > 0.1, "it reached the target anyway");
    assert!(s.tool_speed_m_s < 0.005, "still moving at {} m/s", s.tool_speed_m_s);
}
