//! What the workstation's kittest tests share: the window's size, running one at a time, the
//! harnesses (a first start, the memory at start), waiting in real time, typing, reading the
//! console and the status panel.
#![allow(dead_code)] // each test binary uses its own share of these

use std::time::{Duration, Instant};

use egui::accesskit::Role;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use teleassist::console::workstation::Workstation;
use teleassist::memory::SpaceMemory;
use teleassist_tests::rv80;

pub const SIZE: egui::Vec2 = egui::vec2(1280.0, 800.0);

/// The tests run one at a time: each has a controller in real time and a software rasteriser,
/// and on two cores they would otherwise starve one another's clocks.
pub fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    static ONE: std::sync::Mutex<()> = std::sync::Mutex::new(());
    ONE.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The workstation as a first start opens it (the demonstration memory).
pub fn harness() -> Harness<'static, Workstation> {
    Harness::builder()
        .with_size(SIZE)
        .wgpu()
        .build_eframe(|cc| Workstation::from_creation(cc).expect("the workstation starts"))
}

/// The workstation on the memory at start.
pub fn fresh() -> Harness<'static, Workstation> {
    Harness::builder().with_size(SIZE).wgpu().build_eframe(|_| {
        let memory = SpaceMemory::new(rv80().gripper_centre_in_ra * 1e3);
        Workstation::new(memory).expect("the workstation starts")
    })
}

/// Steps frames for about `secs` of wall time: the controller runs in real time.
pub fn wait(h: &mut Harness<'_, Workstation>, secs: f64) {
    let end = Instant::now() + Duration::from_secs_f64(secs);
    while Instant::now() < end {
        h.step();
        std::thread::sleep(Duration::from_millis(15));
    }
}

/// Types into the command line.
pub fn type_in(h: &mut Harness<'_, Workstation>, text: &str) {
    let input = h.get_by_role(Role::TextInput);
    input.focus();
    input.type_text(text);
    h.step();
}

/// Types a command into the command line and presses Enter.
pub fn type_command(h: &mut Harness<'_, Workstation>, line: &str) {
    type_in(h, line);
    h.key_press(egui::Key::Enter);
    h.step();
    h.step();
}

pub fn said(h: &Harness<'_, Workstation>, start: &str) -> bool {
    h.state().console_lines().iter().any(|l| l.starts_with(start))
}

pub fn said_in_status(h: &Harness<'_, Workstation>, text: &str) -> bool {
    let status_x = h.get_by_label("STOP  (Esc)").rect().left();
    h.get_all_by_label_contains(text).any(|n| n.rect().left() >= status_x)
}
