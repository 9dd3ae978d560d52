//! Picking on the 3D view as drawn: a click where a labelled point is drawn returns that point,
//! on empty floor nothing, between two overlapping markers the nearer one, on the arm its link.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use glam::Vec3;
use teleassist::console::scene::ViewElement;
use teleassist::memory::TableKind;
use teleassist_render::{PickIndex, Scene, View};
use teleassist_tests::{run_lines, script_session, view_scene};

const W: u32 = 1280;
const H: u32 = 720;

fn scene_after(lines: &[&str]) -> Scene {
    let mut s = script_session();
    run_lines(&mut s, lines);
    view_scene(&mut s, View::Iso, (None, None), (W, H))
}

fn pick(scene: &Scene, at: (f32, f32)) -> Option<ViewElement> {
    PickIndex::build(scene, W, H).pick(at.0, at.1).and_then(|p| ViewElement::from_id(p.id))
}

#[test]
fn a_click_on_a_drawn_point_or_its_label_returns_it() {
    let scene = scene_after(&["DEFIPT AB CO 1400 -300 600", "DEFIPT AB CO 1300 350 800"]);
    let p = scene.points.iter().find(|p| p.label.as_deref() == Some("MA01")).unwrap();
    let at = scene.camera.project(p.position, W, H).unwrap();
    assert_eq!(pick(&scene, at), Some(ViewElement::Point(TableKind::Ma, 1)));
    // Its label, drawn just above and to the right of it.
    assert_eq!(
        pick(&scene, (at.0 + 14.0, at.1 - 12.0)),
        Some(ViewElement::Point(TableKind::Ma, 1))
    );
}

#[test]
fn a_click_on_empty_floor_returns_nothing() {
    let scene = scene_after(&[]);
    // A floor point far from the arm and every marker, and not behind the arm from the eye.
    let at = scene.camera.project(Vec3::new(-1.0, -1.5, 0.0), W, H).unwrap();
    assert_eq!(pick(&scene, at), None);
}

#[test]
fn between_two_overlapping_markers_the_nearer_wins() {
    let scene = scene_after(&[]);
    let eye = scene.camera.eye();
    // Two points on one line of sight from the eye, 0.3 m apart.
    let far = Vec3::new(1.2, 0.6, 0.4);
    let near = far + (eye - far).normalize() * 0.3;
    let (far_mm, near_mm) = (far * 1000.0, near * 1000.0);
    let scene = scene_after(&[
        &format!("DEFIPT AB CO {} {} {}", far_mm.x, far_mm.y, far_mm.z),
        &format!("DEFIPT AB CO {} {} {}", near_mm.x, near_mm.y, near_mm.z),
    ]);
    let at = scene.camera.project(far, W, H).unwrap();
    assert_eq!(
        pick(&scene, at),
        Some(ViewElement::Point(TableKind::Ma, 2)),
        "the nearer point is MA02"
    );
}

#[test]
fn a_click_on_the_arm_returns_its_link() {
    let scene = scene_after(&[]);
    // The upper arm's middle: halfway between the shoulder and the elbow at home.
    let at = scene.camera.project(Vec3::new(0.2, 0.0, 1.12), W, H).unwrap();
    assert_eq!(pick(&scene, at), Some(ViewElement::Link(2)));
    // The pedestal, away from MA00's label (labels are drawn, and picked, over everything).
    let at = scene.camera.project(Vec3::new(0.0, -0.3, 0.2), W, H).unwrap();
    assert_eq!(pick(&scene, at), Some(ViewElement::Link(0)));
}

#[test]
fn an_index_that_follows_the_arm_picks_as_one_built_anew() {
    // The memory's points stay, the arm and the gripper's point MP01 and trihedron TP01 move:
    // the index kept from the home pose and made to follow the arm must answer every pixel as
    // an index built for the new pose does.
    let mut s = script_session();
    run_lines(&mut s, &["DEFIPT AB CO 1400 -300 600", "DEFIPT AB CO 1300 350 800"]);
    run_lines(&mut s, &["DEFIPT PI CO 0 0 450", "DEFITR PI CO 0 30 0"]);
    let model = s.model().clone();
    let meshes = teleassist::console::arm_meshes::rv80_meshes().unwrap();
    let scene_at = |joints| {
        teleassist::console::scene::ViewInputs::still(
            &model,
            &meshes,
            joints,
            s.memory(),
            s.coordinations(),
        )
        .scene(View::Iso, W as f32 / H as f32)
    };
    let home = scene_at(model.home);
    let mut moved_joints = model.home;
    moved_joints[0] += 0.5;
    moved_joints[1] -= 0.3;
    moved_joints[4] += 0.6;
    let mut moved = scene_at(moved_joints);
    moved.camera = home.camera;
    assert!(moved.points.iter().any(|p| p.attached), "MP01 moves with the arm");
    let mut kept = PickIndex::build(&home, W, H);
    kept.follow_arm(&moved);
    let fresh = PickIndex::build(&moved, W, H);
    let (mut hits, mut links) = (0, 0);
    for y in (0..H).step_by(6) {
        for x in (0..W).step_by(6) {
            let (a, b) = (kept.pick(x as f32, y as f32), fresh.pick(x as f32, y as f32));
            assert_eq!(a.is_some(), b.is_some(), "at ({x}, {y})");
            if let (Some(a), Some(b)) = (a, b) {
                // Where two links meet (inside a joint) they are equally near: either may answer.
                assert!(
                    a.id == b.id || (a.distance - b.distance).abs() < 1e-4,
                    "at ({x}, {y}): {a:?} against {b:?}"
                );
                assert!((a.distance - b.distance).abs() < 1e-4, "at ({x}, {y})");
            }
            if let Some(p) = a {
                hits += 1;
                links +=
                    usize::from(matches!(ViewElement::from_id(p.id), Some(ViewElement::Link(_))));
            }
        }
    }
    assert!(hits > 500 && links > 300, "{hits} hits, {links} on the links");
    // And the new gripper point MP02 is found by its label (drawn over everything) where the
    // arm took it.
    let mp = moved.points.iter().find(|p| p.label.as_deref() == Some("MP02")).unwrap();
    let at = moved.camera.project(mp.position, W, H).unwrap();
    assert_eq!(
        kept.pick(at.0 + 14.0, at.1 - 12.0).and_then(|p| ViewElement::from_id(p.id)),
        Some(ViewElement::Point(TableKind::Mp, 2))
    );
}

#[test]
fn every_drawn_label_is_picked_as_its_marker() {
    // The index places its labels as the frame does, the gripper's and the memory's together: a
    // click in the middle of any label drawn answers that label's marker.
    let mut lines: Vec<String> = (0..60)
        .map(|i| format!("DEFIPT AB CO {} {} {}", 900 + i * 7, -200 + i * 11, 700 + (i % 5) * 30))
        .collect();
    lines.push("DEFIPT PI CO 0 0 450".to_owned());
    let refs: Vec<&str> = lines.iter().map(String::as_str).collect();
    let scene = scene_after(&refs);
    let index = PickIndex::build(&scene, W, H);
    let drawn = teleassist_render::frame::Frame::build(&scene, W, H).labels;
    let ids: Vec<_> =
        scene.points.iter().map(|p| p.id).chain(scene.trihedra.iter().map(|t| t.id)).collect();
    let mut checked = 0;
    for label in &drawn {
        let Some(id) = ids[label.marker] else { continue };
        let r = teleassist_render::frame::label_rect(label);
        let at = (f32::midpoint(r[0], r[2]), f32::midpoint(r[1], r[3]));
        assert_eq!(index.pick(at.0, at.1).map(|p| p.id), Some(id), "label {}", label.text);
        checked += 1;
    }
    assert!(checked >= 8, "{checked} labels checked");
}
