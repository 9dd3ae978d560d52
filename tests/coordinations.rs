//! The interpreter's coordinations on the simulated arm, judged from the trace of every strategy
//! tick (encoder joints, active OT point, attitude): COINCI's partial forms, TRADRO in each mode,
//! ROTAXE, TRAPLA, the 250 mm/s cap, a line and a plane on two sticks, ORIENT with ROTAXE, the
//! release of a stick, the centre of every stick rotation at full and partial stick, and ORIENT's
//! elevation after a quarter turn of azimuth.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{Point3, UnitQuaternion, Vector3};
use teleassist::control::runtime::{ControllerPort, Snapshot, TraceSample};

use teleassist_tests::{angle_between_deg, distance_to_line, run_lines, rv80, script_session};

type ScriptSession = teleassist::interpreter::Session<
    teleassist::control::runtime::SteppedController<teleassist::control::execution::SimulatedArm>,
>;

fn trace_since(session: &mut ScriptSession, from: usize) -> Vec<TraceSample> {
    session.port().trace()[from..].to_vec()
}

/// A script session at home runs `setup`, then `lines`: the state before and after `lines`, and
/// their trace.
fn traced(setup: &[&str], lines: &[&str]) -> (Snapshot, Vec<TraceSample>, Snapshot) {
    let mut s = script_session();
    run_lines(&mut s, setup);
    let from = s.port().trace().len();
    let start = s.port().latest();
    run_lines(&mut s, lines);
    (start, trace_since(&mut s, from), s.port().latest())
}

fn max_deviation(trace: &[TraceSample], f: impl Fn(&TraceSample) -> f64) -> f64 {
    trace.iter().map(f).fold(0.0, f64::max)
}

fn peak_speed_mm_s(trace: &[TraceSample]) -> f64 {
    trace
        .windows(2)
        .map(|w| (w[1].tool - w[0].tool).norm() / (w[1].time_secs - w[0].time_secs) * 1e3)
        .fold(0.0, f64::max)
}

#[test]
fn coinci_with_only_points_holds_the_attitude() {
    let mut s = script_session();
    run_lines(
        &mut s,
        &["DEFIPT AB CO 1300 -250 1100", "DEFITR AB CO 30 0 180", "COINCI TP 00 TA 02 V 60"],
    );
    let from = s.port().trace().len();
    let held = s.port().latest().rotation;
    run_lines(&mut s, &["COINCI MP 01 MA 01 V 60"]);
    let trace = trace_since(&mut s, from);
    let worst = max_deviation(&trace, |t| angle_between_deg(&t.rotation, &held));
    assert!(worst < 0.05, "attitude moved by {worst}°");
    let end = s.port().latest().tool;
    assert!((end - Point3::new(1.3, -0.25, 1.1)).norm() < 1e-4);
}

#[test]
fn coinci_with_only_trihedra_turns_about_the_held_point() {
    let mut s = script_session();
    run_lines(
        &mut s,
        &["DEFIPT AB CO 1250 150 1000", "COINCI MP 01 MA 01 V 60", "DEFITR AB CO -40 25 160"],
    );
    let from = s.port().trace().len();
    run_lines(&mut s, &["COINCI TP 00 TA 02 V 60"]);
    let trace = trace_since(&mut s, from);
    let held = Point3::new(1.25, 0.15, 1.0);
    let worst = max_deviation(&trace, |t| (t.tool - held).norm() * 1e3);
    assert!(worst < 0.5, "the held point moved by {worst} mm");
    let turned = max_deviation(&trace, |t| angle_between_deg(&t.rotation, &trace[0].rotation));
    assert!(turned > 30.0, "it did not turn: {turned}°");
}

/// Runs a TRADRO and measures the OT point's distance from its line and the attitude's drift.
fn tradro_case(setup: &[&str], lines: &[&str]) -> (f64, f64, f64) {
    let (start, trace, end) = traced(setup, lines);
    let dir = Vector3::z();
    let off_line = max_deviation(&trace, |t| distance_to_line(&t.tool, &start.tool, &dir) * 1e3);
    let attitude = max_deviation(&trace, |t| angle_between_deg(&t.rotation, &start.rotation));
    let travel = (end.tool - start.tool).norm() * 1e3;
    (off_line, attitude, travel)
}

#[test]
fn tradro_holds_its_line_and_attitude_in_every_mode() {
    let setup = [
        "DEFIPT AB CO 1300 100 1300",
        "DEFITR AB CO 20 10 170",
        "COINCI MP 01 MA 01 TP 00 TA 02 V 60",
    ];
    // Mode A: 400 mm down along Z of R0.
    let (off, att, travel) = tradro_case(&setup, &["TRADRO Z A 00 A -400 V 80"]);
    assert!(
        off < 0.5 && att < 0.05 && (travel - 400.0).abs() < 0.1,
        "A: {off} mm, {att}°, {travel} mm"
    );
    // Mode V: full deflection for long enough to cover 400 mm.
    let (off, att, travel) =
        tradro_case(&setup, &["TRADRO Z A 00 V - V 100", "MANCHE 1 1 T 1.8", "ATTEND 0.5"]);
    assert!(off < 0.5 && att < 0.05 && travel > 400.0, "V: {off} mm, {att}°, {travel} mm");
    // Mode P: the stick's travel maps onto the reachable line.
    let (off, att, travel) = tradro_case(&setup, &["TRADRO Z A 00 P -", "MANCHE 1 0.8 T 3"]);
    assert!(off < 0.5 && att < 0.05 && travel > 400.0, "P: {off} mm, {att}°, {travel} mm");
}

#[test]
fn rotaxe_keeps_its_centre_over_a_quarter_turn() {
    let mut s = script_session();
    run_lines(
        &mut s,
        &["DEFIPT PI CO 0 100 350", "DEFIPT AB CO 1400 0 1000", "COINCI MP 01 MA 01 V 60"],
    );
    let from = s.port().trace().len();
    let joints = s.port().latest().joints;
    let pose = s.model().forward(&joints);
    let centre = pose.point_in_world(&Vector3::new(0.0, 0.1, 0.35));
    run_lines(&mut s, &["ROTAXE MP 02 Z A 00 A 90 V 50"]);
    let trace = trace_since(&mut s, from);
    let model = rv80();
    let worst = max_deviation(&trace, |t| {
        (model.forward(&t.joints).point_in_world(&Vector3::new(0.0, 0.1, 0.35)) - centre).norm()
            * 1e3
    });
    let turned = angle_between_deg(&trace[0].rotation, &trace[trace.len() - 1].rotation);
    assert!(worst < 0.5, "the centre moved by {worst} mm");
    assert!((turned - 90.0).abs() < 0.05, "turned {turned}°");
}

#[test]
fn trapla_stays_in_its_plane_in_a_skew_basis() {
    let mut s = script_session();
    run_lines(&mut s, &["DEFITR AB CO 50 0 0", "TRAPLA X A 00 X A 02 V V 100"]);
    let start = s.port().latest().tool;
    let from = s.port().trace().len();
    run_lines(&mut s, &["MANCHE 1 0.8 -0.6 T 1.5", "MANCHE 1 -0.7 0.9 T 1"]);
    let trace = trace_since(&mut s, from);
    let off_plane = max_deviation(&trace, |t| (t.tool.z - start.z).abs() * 1e3);
    let moved = (s.port().latest().tool - start).norm() * 1e3;
    assert!(off_plane < 0.5, "left the plane by {off_plane} mm");
    assert!(moved > 100.0, "moved only {moved} mm");
}

#[test]
fn stick_modes_never_exceed_250_mm_s() {
    let mut s = script_session();
    let from = s.port().trace().len();
    run_lines(
        &mut s,
        &[
            "TRADRO Y A 00 V V 100",
            "MANCHE 1 1 T 1",
            "MANCHE 1 -1 T 1",
            "TRAPLA X A 00 Z A 00 V SUR 2",
            "MANCHE 2 1 1 T 1",
            "MANUEL A SUR 3 4",
            "MANCHE 3 1 1 1 T 1",
            "MANCHE 4 1 1 1 T 1",
            "ROTAXE MP 00 Z A 00 V SUR 2",
            "MANCHE 2 1 T 1",
        ],
    );
    let peak = peak_speed_mm_s(&trace_since(&mut s, from));
    assert!(peak <= 250.0, "the OT point reached {peak} mm/s");
    assert!(peak > 200.0, "the sticks hardly moved it: {peak} mm/s");
}

#[test]
fn a_released_stick_stops_the_arm_within_200_ms() {
    let mut s = script_session();
    run_lines(&mut s, &["TRADRO X A 00 V V 100", "MANCHE 1 1 T 1"]);
    let released_at = s.port().latest().time_secs;
    let from = s.port().trace().len();
    run_lines(&mut s, &["ATTEND 0.5"]);
    let trace = trace_since(&mut s, from);
    let still_after = trace
        .windows(2)
        .find(|w| (w[1].tool - w[0].tool).norm() / (w[1].time_secs - w[0].time_secs) < 1e-3)
        .map_or(f64::INFINITY, |w| w[0].time_secs - released_at);
    assert!(still_after <= 0.2, "still moving {still_after} s after the release");
}

#[test]
fn a_line_and_a_plane_on_two_sticks_reach_a_point_off_both() {
    let mut s = script_session();
    // A line along a tilted direction and a plane spanned by X and Y of R0: together a full,
    // non-orthonormal basis of the position.
    run_lines(
        &mut s,
        &["DEFITR AB CO 30 -40 0", "TRADRO X A 02 V V 100", "TRAPLA X A 00 Y A 00 V SUR 2"],
    );
    let start = s.port().latest().tool;
    run_lines(&mut s, &["MANCHE 1 0.6 T 1", "MANCHE 2 -0.5 0.7 T 1"]);
    let end = s.port().latest().tool;
    let line_dir =
        UnitQuaternion::from_euler_angles(0.0, (-40f64).to_radians(), 30f64.to_radians())
            * Vector3::x();
    let off_line = distance_to_line(&end, &start, &line_dir) * 1e3;
    let off_plane = (end.z - start.z).abs() * 1e3;
    assert!(
        off_line > 50.0 && off_plane > 50.0,
        "off the line {off_line} mm, off the plane {off_plane} mm"
    );
    assert_eq!(s.coordinations().commands().len(), 2, "both coordinations in force");
}

#[test]
fn orient_and_rotaxe_about_the_pointing_direction_set_a_full_attitude() {
    let mut s = script_session();
    // Pointing straight down, the azimuth axis is the pointing direction (ORIENT's own
    // singularity, where ROTAXE about the tool axis would not be independent): tilt first.
    run_lines(&mut s, &["ORIENT A 0 30 V 60", "ORIENT V V 100", "ROTAXE Z P 00 V SUR 2"]);
    assert_eq!(s.coordinations().commands().len(), 2, "ROTAXE about the tool axis joins ORIENT");
    let start = s.port().latest();
    run_lines(&mut s, &["MANCHE 1 0.5 0.4 T 1", "MANCHE 2 0.6 T 1"]);
    let end = s.port().latest();
    let turn = start.rotation.inverse() * end.rotation;
    // All three rotation directions were used: the turn is not about a single fixed axis of
    // either group alone, and the OT point stayed put.
    assert!(turn.angle().to_degrees() > 30.0);
    assert!((end.tool - start.tool).norm() * 1e3 < 0.5, "the OT point moved");
    let z_start = start.rotation * Vector3::z();
    let z_end = end.rotation * Vector3::z();
    assert!(z_start.angle(&z_end).to_degrees() > 10.0, "the pointing direction did not change");
    let roll = angle_between_deg(
        &end.rotation,
        &(UnitQuaternion::rotation_between(&z_start, &z_end).unwrap() * start.rotation),
    );
    assert!(roll > 10.0, "no turn about the pointing direction: {roll}°");
}

/// The largest distance (mm) of the active OT point from where it was when `lines` began, and
/// the largest turn (degrees) of the attitude from its start.
fn centre_drift_and_turn(setup: &[&str], lines: &[&str]) -> (f64, f64) {
    let (start, trace, _) = traced(setup, lines);
    let drift = max_deviation(&trace, |t| (t.tool - start.tool).norm() * 1e3);
    let turn = max_deviation(&trace, |t| angle_between_deg(&t.rotation, &start.rotation));
    (drift, turn)
}

#[test]
fn stick_rotations_keep_their_centre_at_every_speed() {
    // Each turns about MP01 (the active OT point): the stick at full travel for a second, then
    // released (a stop from full speed), or reversed, or partly deflected.
    let cases: [(&str, &[&str], &[&str]); 7] = [
        ("ROTAXE", &[], &["ROTAXE MP 01 X A 00 V V 100", "MANCHE 1 1.0 T 1.0", "ATTEND 0.5"]),
        (
            "ROTAXE reversed",
            &[],
            &["ROTAXE MP 01 Y A 00 V V 100", "MANCHE 1 0.5 T 0.6", "MANCHE 1 -1 T 1", "ATTEND 0.5"],
        ),
        ("ROTAXE V 30", &[], &["ROTAXE MP 01 X A 00 V V 30", "MANCHE 1 1 T 2", "ATTEND 0.5"]),
        ("ORIENT elevation", &[], &["ORIENT MP 01 V V 100", "MANCHE 1 0 1 T 1", "ATTEND 0.5"]),
        (
            "ORIENT both",
            &["ORIENT A 0 30 V 60"],
            &["ORIENT MP 01 V V 100", "MANCHE 1 -1 1 T 1", "ATTEND 0.5"],
        ),
        ("MANUEL A", &[], &["MANUEL A V 100", "MANCHE 2 1.0 0 0 T 1.0", "ATTEND 0.5"]),
        (
            "MANUEL P",
            &[],
            &["MANUEL P V 100", "MANCHE 2 1 1 1 T 1", "MANCHE 2 -1 0 1 T 1", "ATTEND 0.5"],
        ),
    ];
    for (name, setup, lines) in cases {
        let (drift, turn) = centre_drift_and_turn(setup, lines);
        assert!(drift < 0.5, "{name}: the centre moved by {drift} mm");
        assert!(turn > 20.0, "{name}: it turned only {turn}°");
    }
}

/// The pointing direction (Z of R_A) of an attitude: its azimuth and elevation, degrees.
fn azimuth_elevation(rotation: &UnitQuaternion<f64>) -> (f64, f64) {
    let z = rotation * Vector3::z();
    (z.y.atan2(z.x).to_degrees(), z.z.clamp(-1.0, 1.0).asin().to_degrees())
}

#[test]
fn orient_raises_its_pointing_after_a_quarter_turn_of_azimuth() {
    let mut s = script_session();
    // Tilted 30° off straight down, then turned in azimuth at full stick.
    run_lines(&mut s, &["ORIENT A 0 30 V 60", "ORIENT MP 01 V V 100"]);
    let (azimuth_0, _) = azimuth_elevation(&s.port().latest().rotation);
    run_lines(&mut s, &["MANCHE 1 -1 0 T 0.9", "ATTEND 0.3"]);
    let turned = s.port().latest();
    let (azimuth, elevation) = azimuth_elevation(&turned.rotation);
    assert!((azimuth - azimuth_0).abs() > 80.0, "azimuth turned {azimuth_0}° → {azimuth}°");
    // Only the elevation stick now.
    let from = s.port().trace().len();
    run_lines(&mut s, &["MANCHE 1 0 1 T 0.4", "ATTEND 0.3"]);
    let trace = trace_since(&mut s, from);
    let swing = max_deviation(&trace, |t| (azimuth_elevation(&t.rotation).0 - azimuth).abs());
    let (_, raised) = azimuth_elevation(&s.port().latest().rotation);
    assert!(swing < 1.0, "the azimuth swung by {swing}°");
    assert!(raised - elevation > 20.0, "elevation {elevation}° → {raised}°");
    let drift = max_deviation(&trace, |t| (t.tool - turned.tool).norm() * 1e3);
    assert!(drift < 0.5, "MP01 moved by {drift} mm");
}
