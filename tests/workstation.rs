//! The workstation driven as an operator would, through egui_kittest on the wgpu renderer
//! (headless, lavapipe): the real app, its 3D view drawn through its paint callback, the controller
//! running in its real-time worker thread.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod snapshot_support;
mod workstation_support;

use std::time::{Duration, Instant};

use egui::accesskit::{Role, Toggled};
use egui_kittest::kittest::{NodeT, Queryable};
use nalgebra::{Point3, Vector3};
use teleassist::console::scene::ViewElement;
use teleassist::control::runtime::MotionState;
use teleassist::memory::TableKind;
use workstation_support::{SIZE, fresh, harness, one_at_a_time, said, type_command, type_in, wait};

#[test]
fn the_workstation_at_start_matches_its_snapshot() {
    let _one = one_at_a_time();
    let mut h = harness();
    h.step();
    h.step();
    let _stop = h.get_by_label("STOP  (Esc)");
    // The controller's clock and timing change from run to run: mask them.
    let timing = h.get_by_label("Controller").rect();
    h.mask(egui::Rect::from_min_max(timing.min, egui::pos2(SIZE.x, timing.min.y + 70.0)));
    // So does the gamepad's line: no support, or none connected, as the machine has it.
    h.mask(h.get_by_label_contains("gamepad").rect());
    let image = h.render().expect("the wgpu renderer draws the window");
    let orange =
        image.pixels().filter(|p| p[0] > 180 && p[1] > 60 && p[1] < 170 && p[2] < 60).count();
    assert!(orange > 3000, "the arm is not drawn in the 3D view ({orange} orange pixels)");
    let image = teleassist_render::Image {
        width: image.width(),
        height: image.height(),
        rgba: image.into_raw(),
    };
    snapshot_support::check("workstation_start", &image, snapshot_support::VIEW);
}

#[test]
fn a_first_start_opens_on_the_demonstration_cell() {
    let _one = one_at_a_time();
    let h = harness();
    let memory = h.state().memory();
    assert_eq!(memory.ma.len(), 9, "O, the part's two points, the drop's two, four corners");
    assert_eq!(*memory.ma.get(1).unwrap(), Vector3::new(1500.0, -300.0, 700.0));
    assert!(said(&h, "memory of space: the demonstration work cell"));
}

#[test]
fn typing_a_coinci_moves_the_arm_there() {
    let _one = one_at_a_time();
    let mut h = fresh();
    wait(&mut h, 0.2);
    type_command(&mut h, "DEFIPT AB CO 1300 200 1100");
    type_command(&mut h, "COINCI MP 01 MA 01 V 50");
    wait(&mut h, 0.2);
    assert!(
        said(&h, "COINCI MP01 → MA01, attitude held, V 50: started"),
        "{:?}",
        h.state().console_lines()
    );
    wait(&mut h, 5.0);
    assert!(said(&h, "COINCI: done in"), "{:?}", h.state().console_lines());
    let tool = h.state().snapshot().tool;
    assert!((tool - Point3::new(1.3, 0.2, 1.1)).norm() < 5e-4, "the arm is at {tool}");
    assert_eq!(h.state().snapshot().motion_state, MotionState::Done);
}

#[test]
fn clicking_where_ma01_is_drawn_selects_it_and_its_row() {
    let _one = one_at_a_time();
    let mut h = harness();
    h.step();
    h.step();
    let at = h.state().screen_position((TableKind::Ma, 1)).expect("MA01 is in view");
    h.hover_at(at);
    h.step();
    h.drag_at(at);
    h.step();
    h.drop_at(at);
    h.step();
    h.step();
    assert_eq!(h.state().selected(), Some(ViewElement::Point(TableKind::Ma, 1)));
    let toggled = |label: &str| h.get_by_label(label).accesskit_node().toggled();
    assert_eq!(toggled("MA01"), Some(Toggled::True), "its row is highlighted");
    assert_eq!(toggled("MA02"), Some(Toggled::False));
}

#[test]
fn a_context_menu_coincidence_moves_the_arm() {
    let _one = one_at_a_time();
    let mut h = harness();
    h.step();
    h.step();
    let at = h.state().screen_position((TableKind::Ma, 2)).expect("MA02 is in view");
    h.hover_at(at);
    h.step();
    h.event(egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Secondary,
        pressed: true,
        modifiers: egui::Modifiers::NONE,
    });
    h.event(egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Secondary,
        pressed: false,
        modifiers: egui::Modifiers::NONE,
    });
    h.step();
    h.step();
    h.get_by_label("Coincide the active OT point with it").click();
    h.step();
    assert!(said(&h, "> COINCI MP 01 MA 02"), "{:?}", h.state().console_lines());
    wait(&mut h, 6.0);
    let tool = h.state().snapshot().tool;
    assert!((tool - Point3::new(1.5, -0.3, 0.9)).norm() < 5e-4, "the arm is at {tool}");
}

#[test]
fn dragging_a_virtual_stick_moves_along_the_tradro_line_and_release_stops() {
    let _one = one_at_a_time();
    let mut h = fresh();
    wait(&mut h, 0.2);
    type_command(&mut h, "TRADRO Y A 00 V");
    // In force once the controller accepts it (its Started event, a tick or two later).
    wait(&mut h, 0.2);
    assert!(said(&h, "TRADRO along Y TA00"), "{:?}", h.state().console_lines());
    let start = h.state().snapshot().tool;
    let pad = h.get_by_label("stick 1").rect();
    assert!(
        h.get_by_label_contains("x: TRADRO").rect().is_positive(),
        "the stick shows what it drives"
    );
    // Hold the stick at 80 % right for a second.
    h.drag_at(pad.center());
    h.step();
    let held = pad.center() + egui::vec2(pad.width() * 0.4, 0.0);
    let end = Instant::now() + Duration::from_secs(1);
    while Instant::now() < end {
        h.hover_at(held);
        h.step();
        std::thread::sleep(Duration::from_millis(15));
    }
    let moving = *h.state().snapshot();
    assert!(moving.tool_speed_m_s > 0.02, "the arm does not move: {} m/s", moving.tool_speed_m_s);
    let travel = moving.tool - start;
    assert!(travel.y > 0.02, "it went {travel} instead of along +Y");
    assert!(travel.x.abs() < 5e-4 && travel.z.abs() < 5e-4, "off the line by {travel}");
    h.drop_at(held);
    h.step();
    wait(&mut h, 0.2);
    let s = *h.state().snapshot();
    assert!(
        s.tool_speed_m_s < 0.002,
        "still moving at {} m/s 200 ms after release",
        s.tool_speed_m_s
    );
}

#[test]
fn tab_completes_and_an_error_underlines_the_word_at_fault() {
    let _one = one_at_a_time();
    let mut h = fresh();
    h.step();
    type_in(&mut h, "coi");
    h.key_press(egui::Key::Tab);
    h.step();
    h.step();
    assert_eq!(h.state().command_line(), "COINCI ");
    type_in(&mut h, "MP ");
    assert_eq!(h.state().command_line(), "COINCI MP ");
    h.key_press(egui::Key::Tab);
    h.step();
    assert_eq!(h.state().command_line(), "COINCI MP 0");
    assert!(said(&h, "00  01"), "the candidates are listed: {:?}", h.state().console_lines());
    h.key_press(egui::Key::Enter);
    h.step();
    type_command(&mut h, "COINCI MP 01 MA 07");
    assert!(said(&h, "COINCI: MA07 does not exist"), "{:?}", h.state().console_lines());
    assert_eq!(h.state().underlined_words().last().map(String::as_str), Some("MA 07"));
}

#[test]
fn coordonnee_is_asked_and_answered_in_place() {
    let _one = one_at_a_time();
    let mut h = fresh();
    h.step();
    type_command(&mut h, "DEFIPT AB CO");
    // The console's answer, and the command line's prompt.
    assert_eq!(h.get_all_by_label("COORDONNEE ?").count(), 2);
    type_command(&mut h, "1400 -100 800");
    assert_eq!(*h.state().memory().ma.get(1).unwrap(), Vector3::new(1400.0, -100.0, 800.0));
    assert_eq!(h.get_all_by_label("COORDONNEE ?").count(), 1, "the prompt is gone");
    assert!(said(&h, "MA01 = (1400.00, -100.00, 800.00)"), "{:?}", h.state().console_lines());
}

#[test]
fn a_coordinate_edited_in_its_table_changes_the_memory_and_teach_stores_the_pose() {
    let _one = one_at_a_time();
    let mut h = harness();
    h.step();
    h.get_by_label("Teach MP01 here").click();
    h.step();
    let taught = *h.state().memory().ma.get(9).expect("MA09 taught");
    assert!((taught - Vector3::new(1080.0, 0.0, 1460.0)).norm() < 0.5, "{taught}");
    // MA01's x: its first cell. Drag it right by 20 points (1 mm a point).
    let cells: Vec<egui::Rect> =
        h.get_all_by_role(Role::SpinButton).map(|n| n.rect()).collect::<Vec<_>>();
    let x_of_ma01 = cells[3];
    h.drag_at(x_of_ma01.center());
    h.step();
    for dx in [5.0, 10.0, 15.0, 20.0] {
        h.hover_at(x_of_ma01.center() + egui::vec2(dx, 0.0));
        h.step();
    }
    h.drop_at(x_of_ma01.center() + egui::vec2(20.0, 0.0));
    h.step();
    let p = *h.state().memory().ma.get(1).unwrap();
    assert!(p.x > 1505.0, "MA01 = {p}");
    assert_eq!((p.y, p.z), (-300.0, 700.0), "only x was edited");
    assert!(said(&h, "edited: MA01"), "{:?}", h.state().console_lines());
}

#[test]
fn an_obstacle_edited_in_the_ob_tab_changes_the_memory_and_the_floor_stays() {
    let _one = one_at_a_time();
    let mut h = harness();
    h.step();
    h.get_by_label("OB (4)").click();
    h.step();
    assert!(h.query_by_label("OB00 x").is_none(), "the floor has no cells");
    // The table's z: drag it up by 20 points (1 mm a point).
    let z_of_table = h.get_by_label("OB01 z").rect();
    h.drag_at(z_of_table.center());
    h.step();
    for dx in [5.0, 10.0, 15.0, 20.0] {
        h.hover_at(z_of_table.center() + egui::vec2(dx, 0.0));
        h.step();
    }
    h.drop_at(z_of_table.center() + egui::vec2(20.0, 0.0));
    h.step();
    let table = h.state().memory().ob.get(1).unwrap().centre;
    assert!(table.z > 330.0, "OB01 = {table}");
    assert_eq!((table.x, table.y), (1500.0, 0.0), "only z was edited");
    assert!(said(&h, "edited: OB01 TABLE"), "{:?}", h.state().console_lines());
    // The last row's × deletes the column; the floor has no ×.
    let deletes = h.get_all_by_label("×").count();
    assert_eq!(deletes, 3, "a delete button for each obstacle but the floor");
    h.get_all_by_label("×").nth(2).expect("the column's ×").click();
    h.step();
    assert_eq!(h.state().memory().ob.len(), 3);
    assert!(said(&h, "OB03 deleted"), "{:?}", h.state().console_lines());
}

#[test]
fn a_shipped_script_runs_from_the_menu_to_its_end() {
    let _one = one_at_a_time();
    let mut h = harness();
    h.step();
    h.get_by_label("Scripts").click();
    h.step();
    h.step();
    h.get_by_label("demo_pick.txt").click();
    h.step();
    let end = Instant::now() + Duration::from_secs(40);
    while h.state().script().is_some() && Instant::now() < end {
        h.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(said(&h, "script demo_pick.txt: finished"), "{:?}", h.state().console_lines());
    assert!(said(&h, "COINCI MP01 → MA03"), "the part was set down");
    let home = h.state().snapshot().joints[4];
    assert!((home.to_degrees() - 90.0).abs() < 0.1, "back home: q5 = {}°", home.to_degrees());
}

#[test]
fn a_menu_script_holds_its_stick_in_real_time_and_releases_it() {
    // The Scripts menu runs the engine `teleassist run` uses, on the wall clock: MANCHE moves
    // the arm as a held stick would, then lets it go.
    let _one = one_at_a_time();
    let mut h = fresh();
    h.step();
    let start = h.state().snapshot().tool;
    let text = "TRADRO Y A 00 V V 100\nMANCHE 1 1 T 0.6\nATTEND 0.3\n";
    h.state_mut().start_script(teleassist::interpreter::script::ScriptRun::new("hold", text));
    let end = Instant::now() + Duration::from_secs(10);
    while h.state().script().is_some() && Instant::now() < end {
        h.step();
        std::thread::sleep(Duration::from_millis(15));
    }
    assert!(said(&h, "script hold: finished"), "{:?}", h.state().console_lines());
    assert!(said(&h, "MANCHE 1 (1.00, 0.00, 0.00) for 0.60 s"), "{:?}", h.state().console_lines());
    let moved = (h.state().snapshot().tool - start).norm() * 1e3;
    assert!(moved > 30.0, "the script's stick moved the point {moved:.1} mm");
    let after = h.state().snapshot().tool;
    wait(&mut h, 0.5);
    let still = (h.state().snapshot().tool - after).norm() * 1e3;
    assert!(still < 0.5, "released, the point still moved {still:.2} mm");
}

#[test]
fn the_stick_resists_as_the_gripper_nears_a_table() {
    // A table under the gripper; a script's MANCHE drives it down. The stick's downward travel
    // is shaded as the damper cuts the speed, and its knob reddens as the distance shrinks.
    let _one = one_at_a_time();
    let mut h = fresh();
    h.step();
    type_command(&mut h, "DEFIOB BOITE CO 1080 0 1150 800 800 200 NOM TABLE");
    wait(&mut h, 0.2);
    let text = "TRADRO Z A 00 V V 100\nMANCHE 1 -1 T 3\n";
    h.state_mut().start_script(teleassist::interpreter::script::ScriptRun::new("down", text));
    let end = Instant::now() + Duration::from_secs(3);
    let mut felt = teleassist::console::stick_feel::StickFeel::default();
    while Instant::now() < end {
        h.step();
        let f = h.state().stick_feel(0);
        if f.resist[0] < felt.resist[0] {
            felt = f;
        }
        std::thread::sleep(Duration::from_millis(15));
    }
    assert!(felt.resist[0] < -0.2, "the downward (−x) travel is shaded: {felt:?}");
    assert!(felt.nearness > 0.5, "the knob turned toward red: {felt:?}");
    let near = h.state().snapshot().nearest.expect("the table is near");
    assert!(near.distance >= 0.019, "held short of the stop distance: {near:?}");
}
