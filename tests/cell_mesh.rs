//! An obstacle read from an OBJ file (`DEFIOB MAILLE`), on the simulated arm through the
//! session, judged from the trace: the shipped bracket (an L) under the gripper holds a stick's
//! descent short of its upright; its notch, which a single convex hull would fill, stays free
//! for a coincidence into it; a coincidence through the upright is refused naming it; and the
//! memory file keeps the pieces, so the bracket comes back without its OBJ.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use teleassist::cell::{CellModel, Monitor, Other};
use teleassist::control::runtime::ControllerPort;
use teleassist_tests::{run_lines, rv80, script_line, script_session};

const STOP_M: f64 = 0.020;
const BRACKET: &str = "../assets/cell/bracket.obj";

/// The smallest distance between the arm and OB01 over the trace, metres.
fn nearest_over(trace: &[teleassist::control::runtime::TraceSample], cell: &CellModel) -> f64 {
    let model = rv80();
    let monitor = Monitor::new(&model, cell);
    trace
        .iter()
        .flat_map(|t| monitor.proximities(&model, &t.joints))
        .filter(|p| p.other == Other::Obstacle(1))
        .map(|p| p.distance)
        .fold(f64::INFINITY, f64::min)
}

/// Whether the coincidence of the gripper centre from home with `target` (m) is refused when the
/// bracket is taken as the convex hull of all its pieces.
fn hull_of_all_refuses(cell: &CellModel, target: nalgebra::Point3<f64>) -> bool {
    use teleassist::control::runtime::Motion;
    use teleassist::control::strategy::CoincideGoal;
    use teleassist::memory::ObstacleShape;
    let model = rv80();
    let mut one = cell.clone();
    for o in &mut one.obstacles {
        if let ObstacleShape::Mesh { pieces, .. } = &mut o.shape {
            *pieces = vec![pieces.concat()];
        }
    }
    let ik = teleassist::robot::IkSolver::new(&model);
    let goal = Motion::Coincide(CoincideGoal {
        point_in_ra: model.gripper_centre_in_ra,
        target,
        rotation: model.forward(&model.home).rotation(),
        speed_fraction: 0.5,
    });
    let monitor = Monitor::new(&model, &one);
    teleassist::cell::check_path(&monitor, &model, &ik, &model.home, &goal).is_err()
}

#[test]
fn a_stick_driving_down_onto_the_brackets_upright_is_held_short_of_it() {
    let mut s = script_session();
    // The upright (x 1030–1130, y ±100 mm) tops out at z 1300 mm, 160 mm under the gripper.
    run_lines(&mut s, &[&format!("DEFIOB MAILLE {BRACKET} CO 1030 0 900 NOM BRACKET")]);
    let cell = CellModel::from_memory(s.memory());
    s.port().take_trace();
    run_lines(&mut s, &["TRADRO Z A 00 V V 100", "MANCHE 1 -1 T 4"]);
    let nearest = nearest_over(&s.port().take_trace(), &cell);
    assert!(nearest >= STOP_M - 1e-3, "the gripper came {:.1} mm from it", nearest * 1e3);
    assert!(nearest < 0.04, "it did come down to it: {:.1} mm", nearest * 1e3);
    let end = s.port().latest();
    assert!(end.nearest.is_some_and(|p| p.other == Other::Obstacle(1)), "{:?}", end.nearest);
}

#[test]
fn the_notch_is_free_and_the_upright_is_not() {
    let mut s = script_session();
    // Turned half a turn about Z, its origin at x 1500 mm: the upright (x 1400–1500 mm) tops
    // out at z 1100, the foot (x 1100–1500) at z 800; the notch between them opens toward the
    // arm. The hull of the whole bracket would fill the notch under the line from (1100, 800)
    // to (1400, 1100).
    let answers = run_lines(
        &mut s,
        &[
            "DEFITR AB CO 180 0 0",
            &format!("DEFIOB MAILLE {BRACKET} CO 1500 0 700 TA02 NOM BRACKET"),
            "DEFIPT AB CO 1220 0 900",
            "DEFIPT AB CO 1650 0 900",
        ],
    );
    assert!(answers[0].starts_with("TA02 = ψθφ (180.000"), "{answers:?}");
    assert!(answers[2].starts_with("MA01 = ") && answers[3].starts_with("MA02 = "), "{answers:?}");
    let cell = CellModel::from_memory(s.memory());
    // Into the notch, 20 mm under that line: 100 mm over the foot, 180 mm from the upright. The
    // bracket as one hull would refuse it.
    assert!(hull_of_all_refuses(&cell, nalgebra::Point3::new(1.22, 0.0, 0.9)));
    s.port().take_trace();
    run_lines(&mut s, &["COINCI MP01 MA01 V 50"]);
    let nearest = nearest_over(&s.port().take_trace(), &cell);
    assert!(nearest >= STOP_M - 1e-3, "{:.1} mm", nearest * 1e3);
    let end = s.port().latest();
    assert!(!end.stopped);
    let model = rv80();
    let at = model.forward(&end.joints).point_in_world(&model.gripper_centre_in_ra) * 1e3;
    assert!((at - nalgebra::Point3::new(1220.0, 0.0, 900.0)).norm() < 1.0, "ended at {at}");
    // Through the upright to its far side: refused before it starts, naming the bracket.
    let refusal = script_line(&mut s, "COINCI MP01 MA02 V 50").unwrap_err().message;
    assert!(refusal.contains("BRACKET (OB01)"), "{refusal}");
    assert!(refusal.contains("its path would come"), "{refusal}");
}

#[test]
fn the_memory_file_keeps_the_pieces_without_the_obj() {
    let mut s = script_session();
    run_lines(&mut s, &[&format!("DEFIOB MAILLE {BRACKET} CO 1400 300 650 NOM BRACKET")]);
    let dir = std::env::temp_dir().join(format!("teleassist-cell-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("cell.json");
    teleassist::memory::file::save(s.memory(), &path).unwrap();
    let back = teleassist::memory::file::load(&path).unwrap();
    assert_eq!(back.ob, s.memory().ob);
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\"kind\": \"mesh\"") && text.contains("\"pieces_mm\""), "{text}");
}

#[test]
fn a_mesh_is_read_only_with_the_arm_still() {
    let mut s = script_session();
    run_lines(&mut s, &["TRADRO Z A 00 V V 100"]);
    let before = s.memory().clone();
    let refusal =
        script_line(&mut s, &format!("DEFIOB MAILLE {BRACKET} CO 1400 300 650")).unwrap_err();
    assert!(refusal.message.contains("a mesh is read with the arm still"), "{}", refusal.message);
    assert_eq!(s.memory(), &before);
    run_lines(&mut s, &["STOP", "REPRISE", &format!("DEFIOB MAILLE {BRACKET} CO 1400 300 650")]);
}
