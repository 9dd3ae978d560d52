//! The workstation's safety, driven as an operator would through egui_kittest on the wgpu
//! renderer with the controller in its real-time thread: Escape stops a motion whatever the
//! console is doing and nothing moves until REPRISE; losing the focus releases the sticks; a
//! controller that panics is shown as down, refuses motions, and is restarted from the status
//! panel.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod workstation_support;

use std::time::{Duration, Instant};

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use nalgebra::Point3;
use teleassist::console::workstation::Workstation;
use teleassist::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerThread, Fault, MotionState,
};
use teleassist::memory::SpaceMemory;
use teleassist_tests::{BuggyDriver, rv80};
use workstation_support::{SIZE, fresh, one_at_a_time, said, said_in_status, type_command, wait};

#[test]
fn escape_halts_a_coinci_midway() {
    let _one = one_at_a_time();
    let mut h = fresh();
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

#[test]
fn losing_the_focus_releases_the_sticks() {
    let _one = one_at_a_time();
    let mut h = fresh();
    wait(&mut h, 0.2);
    type_command(&mut h, "TRADRO Y A 00 V");
    // In force once the controller accepts it.
    wait(&mut h, 0.2);
    let pad = h.get_by_label("stick 1").rect();
    h.drag_at(pad.center());
    h.step();
    let held = pad.center() + egui::vec2(pad.width() * 0.4, 0.0);
    for _ in 0..30 {
        h.hover_at(held);
        h.step();
        std::thread::sleep(Duration::from_millis(15));
    }
    assert!(h.state().snapshot().tool_speed_m_s > 0.02);
    // The window loses the focus with the mouse button still held down.
    h.input_mut().focused = false;
    h.step();
    wait(&mut h, 0.45);
    let s = *h.state().snapshot();
    assert!(s.tool_speed_m_s < 0.002, "still moving at {} m/s without the focus", s.tool_speed_m_s);
}

#[test]
fn a_controller_fault_shows_in_the_status_panel_and_the_ui_stays_alive() {
    let _one = one_at_a_time();
    let mut h = Harness::builder().with_size(SIZE).wgpu().build_eframe(|_| {
        let model = rv80();
        let controller = Controller::new(
            model.clone(),
            ControllerConfig::default(),
            BuggyDriver::new(&model, 60),
        )
        .unwrap();
        let thread = ControllerThread::spawn(controller, Clock::RealTime, 0).unwrap();
        let mut w = Workstation::with_controller(
            SpaceMemory::new(model.gripper_centre_in_ra * 1e3),
            Box::new(thread),
        )
        .unwrap();
        // A restart brings up a sound controller (the simulated arm where the old one left it).
        w.set_restart(Box::new(move |q| {
            let arm = teleassist::control::execution::SimulatedArm::new(&model, *q);
            let controller = Controller::new(model.clone(), ControllerConfig::default(), arm)
                .map_err(|e| e.to_string())?;
            let thread = ControllerThread::spawn(controller, Clock::RealTime, 0)
                .map_err(|e| e.to_string())?;
            Ok(Box::new(thread) as Box<dyn teleassist::control::runtime::ControllerPort>)
        }));
        w
    });
    let end = Instant::now() + Duration::from_secs(5);
    while h.state().snapshot().fault.is_none() && Instant::now() < end {
        wait(&mut h, 0.05);
    }
    wait(&mut h, 0.1);
    assert_eq!(
        h.state().snapshot().fault,
        Some(Fault::Panicked),
        "{:?}",
        h.state().console_lines()
    );
    let status_x = h.get_by_label("STOP  (Esc)").rect().left();
    assert!(
        h.get_all_by_label_contains("FAULT: the controller panicked")
            .any(|n| n.rect().left() >= status_x),
        "the status panel shows the fault"
    );
    // The console still answers, and a motion is refused rather than hanging.
    type_command(&mut h, "DEFIPT AB CO 1300 0 1000");
    type_command(&mut h, "COINCI MP 01 MA 01");
    wait(&mut h, 0.3);
    assert!(said(&h, "MA01 = (1300.00, 0.00, 1000.00)"), "{:?}", h.state().console_lines());
    assert!(said(&h, "COINCI: the controller is in fault"), "{:?}", h.state().console_lines());
    assert!(
        !said(&h, "COINCI MP01"),
        "a dead controller answered: {:?}",
        h.state().console_lines()
    );
    // Shown as down, with a restart: the new controller takes the motion.
    assert!(said_in_status(&h, "controller down"));
    h.get_by_label("Restart the controller").click();
    h.step();
    wait(&mut h, 0.2);
    assert_eq!(h.state().snapshot().fault, None);
    type_command(&mut h, "COINCI MP 01 MA 01 V 50");
    wait(&mut h, 5.0);
    let tool = h.state().snapshot().tool;
    assert!((tool - Point3::new(1.3, 0.0, 1.0)).norm() < 5e-4, "the arm is at {tool}");
}

#[test]
fn escape_stops_a_coinci_while_the_console_asks_for_coordinates() {
    let _one = one_at_a_time();
    let mut h = fresh();
    wait(&mut h, 0.2);
    type_command(&mut h, "DEFIPT AB CO 1200 -500 700");
    type_command(&mut h, "COINCI MP 01 MA 01 V 30");
    wait(&mut h, 0.6);
    type_command(&mut h, "DEFIPT AB CO");
    assert_eq!(h.state().command_line_prompt(), Some("COORDONNEE ?"));
    assert!(h.state().snapshot().tool_speed_m_s > 0.02, "not moving before the stop");
    h.key_press(egui::Key::Escape);
    h.step();
    wait(&mut h, 0.1);
    let latency = h.state().stop_latency_secs().expect("the controller confirmed the stop");
    assert!(latency <= 0.04, "the stop took {latency} s, more than two strategy periods");
    assert!(said(&h, "STOP: every coordination ended"), "{:?}", h.state().console_lines());
    assert!(!said(&h, "DEFIPT: COORDONNEE"), "the STOP was taken as the answer");
    assert_eq!(h.state().command_line_prompt(), None, "the question is dropped");
    wait(&mut h, 0.5);
    let s = *h.state().snapshot();
    assert!(s.stopped, "the stop is not latched");
    assert!((s.tool - Point3::new(1.2, -0.5, 0.7)).norm() > 0.1, "it reached the target anyway");
    assert!(s.tool_speed_m_s < 0.002, "still moving at {} m/s", s.tool_speed_m_s);
    // Nothing moves until REPRISE; then the same COINCI goes.
    type_command(&mut h, "COINCI MP 01 MA 01 V 30");
    assert!(
        said(&h, "COINCI: the arm is held by a protective stop"),
        "{:?}",
        h.state().console_lines()
    );
    h.get_by_label("REPRISE").click();
    h.step();
    wait(&mut h, 0.1);
    assert!(!h.state().snapshot().stopped);
    type_command(&mut h, "COINCI MP 01 MA 01 V 30");
    wait(&mut h, 0.3);
    assert!(h.state().snapshot().tool_speed_m_s > 0.02, "REPRISE then COINCI: not moving");
}
