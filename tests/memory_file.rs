//! The memory of space on disk and its trihedra: a save and load gives back the same tables to
//! the bit; a truncated file is refused and changes nothing; a save interrupted between write and
//! rename leaves the old file readable; a trihedron entered at θ = 89.9° or 90° reads back to the
//! same rotation. A memory saved on one arm and loaded on another warns that its points were
//! taught on that arm.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use nalgebra::{UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::memory::angles::{Angles1, Angles2};
use teleassist::memory::file::{self, Staged};
use teleassist::memory::{Margins, Obstacle, ObstacleShape, SpaceMemory};
use teleassist_tests::{run_lines, script_session};

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("teleassist-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn busy_memory() -> SpaceMemory {
    let mut rng = StdRng::seed_from_u64(5);
    let mut m = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
    for _ in 0..500 {
        m.ma.add(Vector3::new(
            rng.random_range(-2000.0..2000.0),
            rng.random_range(-2000.0..2000.0),
            rng.random_range(0.0..2500.0),
        ))
        .unwrap();
        m.mp.add(Vector3::new(
            rng.random_range(-300.0..300.0),
            rng.random_range(-300.0..300.0),
            rng.random_range(0.0..500.0),
        ))
        .unwrap();
        let angles =
            (rng.random_range(-3.2..3.2), rng.random_range(-1.6..1.6), rng.random_range(-3.2..3.2));
        m.ta.add(UnitQuaternion::from_euler_angles(angles.0, angles.1, angles.2)).unwrap();
        m.tp.add(UnitQuaternion::from_euler_angles(angles.2, angles.0 / 2.0, angles.1)).unwrap();
    }
    for i in 0..40 {
        let centre = Vector3::new(
            rng.random_range(-2000.0..2000.0),
            rng.random_range(-2000.0..2000.0),
            rng.random_range(0.0..2500.0),
        );
        let shape = match i % 3 {
            0 => ObstacleShape::Box {
                size: Vector3::new(
                    rng.random_range(1.0..900.0),
                    rng.random_range(1.0..900.0),
                    rng.random_range(1.0..900.0),
                ),
            },
            1 => ObstacleShape::Cylinder {
                radius: rng.random_range(1.0..300.0),
                height: rng.random_range(1.0..3000.0),
            },
            _ => ObstacleShape::Sphere { radius: rng.random_range(1.0..300.0) },
        };
        let rotation = UnitQuaternion::from_euler_angles(
            rng.random_range(-3.2..3.2),
            rng.random_range(-1.6..1.6),
            rng.random_range(-3.2..3.2),
        );
        let name = format!("OBSTACLE_{i}");
        m.ob.add(Obstacle { name, shape, centre, rotation, held: i == 7, movable: i % 2 == 0 })
            .unwrap();
    }
    m.ob.remove(12).unwrap();
    m.margins = Margins { influence_mm: 212.25, stop_mm: 17.5, padding_mm: 4.0 };
    m.ma.remove(17).unwrap();
    m.tp.remove(3).unwrap();
    m.active_tool = 4;
    m.speed_percent = 37.5;
    m
}

#[test]
fn save_then_load_gives_back_identical_tables() {
    let dir = temp_dir("roundtrip");
    let path = dir.join("memory.json");
    let m = busy_memory();
    file::save(&m, &path).unwrap();
    let back = file::load(&path).unwrap();
    assert_eq!(back, m);
    // Saving again gives the same bytes: nothing drifts through a round trip.
    let first = std::fs::read(&path).unwrap();
    file::save(&back, &path).unwrap();
    assert_eq!(std::fs::read(&path).unwrap(), first);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_version_1_file_still_loads_with_the_floor_alone() {
    let v1 = r#"{
  "format": "teleassist-memory",
  "version": 1,
  "active_tool": 1,
  "speed_percent": 20.0,
  "ma": [{ "n": 0, "mm": [0.0, 0.0, 0.0] }, { "n": 1, "mm": [1500.0, -300.0, 700.0] }],
  "ta": [{ "n": 0, "quaternion_wxyz": [1.0, 0.0, 0.0, 0.0] }],
  "mp": [{ "n": 0, "mm": [0.0, 0.0, 0.0] }, { "n": 1, "mm": [0.0, 0.0, 260.0] }],
  "tp": [{ "n": 0, "quaternion_wxyz": [1.0, 0.0, 0.0, 0.0] }]
}"#;
    let m = file::from_json(v1, None).unwrap();
    assert_eq!(m.ma.len(), 2);
    assert_eq!(m.ob.len(), 1);
    assert_eq!(m.ob.get(0).unwrap(), &Obstacle::floor());
    assert_eq!(m.margins, Margins::default());
    // It is written back as version 3, which reads back the same.
    let text = file::to_json(&m);
    assert!(text.contains("\"version\": 3"));
    assert_eq!(file::from_json(&text, None).unwrap(), m);
}

#[test]
fn a_file_with_a_bad_obstacle_is_refused_and_the_memory_in_use_stays() {
    let dir = temp_dir("bad-obstacle");
    let path = dir.join("cell.json");
    let text = file::to_json(&busy_memory());
    let bad = text.replacen("\"radius_mm\": ", "\"radius_mm\": -", 1);
    assert_ne!(bad, text);
    std::fs::write(&path, bad).unwrap();
    let mut s = script_session();
    run_lines(&mut s, &["DEFIOB BOITE CO 1500 0 325 600 1300 650 NOM TABLE"]);
    let before = s.memory().clone();
    let err = s.execute(&format!("CHARGE {}", path.display())).unwrap_err().to_string();
    assert!(err.contains("sizes must be positive and finite"), "{err}");
    assert_eq!(s.memory(), &before);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_truncated_file_is_refused_and_the_memory_in_use_stays() {
    let dir = temp_dir("truncated");
    let path = dir.join("cut.json");
    let text = file::to_json(&busy_memory());
    std::fs::write(&path, &text[..text.len() * 2 / 3]).unwrap();
    let mut s = script_session();
    run_lines(&mut s, &["DEFIPT AB CO 10 20 30"]);
    let before = s.memory().clone();
    let err = s.execute(&format!("CHARGE {}", path.display())).unwrap_err().to_string();
    assert!(err.contains("line") && err.contains("truncated"), "{err}");
    assert_eq!(s.memory(), &before);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_save_interrupted_before_the_rename_leaves_the_old_file_readable() {
    let dir = temp_dir("interrupted");
    let path = dir.join("memory.json");
    let old = SpaceMemory::new(Vector3::new(0.0, 0.0, 260.0));
    file::save(&old, &path).unwrap();
    // The new file is written and synced beside the old one, then the process "dies".
    let staged = Staged::write(&path, &file::to_json(&busy_memory())).unwrap();
    std::mem::forget(staged);
    assert_eq!(file::load(&path).unwrap(), old);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_trihedron_at_89_9_and_at_90_degrees_reads_back_exactly() {
    for theta in [89.9f64, 90.0, -90.0] {
        let entered =
            Angles1 { psi: 10f64.to_radians(), theta: theta.to_radians(), phi: 20f64.to_radians() }
                .to_rotation();
        // Read back in each system and entered again.
        let first = Angles1::from_rotation(&entered).to_rotation();
        let second = Angles2::from_rotation(&entered).to_rotation();
        assert!(first.angle_to(&entered) < 1e-9, "system 1 at θ = {theta}");
        assert!(second.angle_to(&entered) < 1e-9, "system 2 at θ = {theta}");
        assert!(Angles1::from_rotation(&entered).needs_second_system());
    }
    // Through the interpreter: the two are stored as distinct, exact rotations.
    let mut s = script_session();
    run_lines(&mut s, &["DEFITR AB CO 10 89.9 20", "DEFITR AB CO 10 90 20"]);
    let a = *s.memory().ta.get(2).unwrap();
    let b = *s.memory().ta.get(3).unwrap();
    let expect = |t: f64| {
        Angles1 { psi: 10f64.to_radians(), theta: t.to_radians(), phi: 20f64.to_radians() }
            .to_rotation()
    };
    assert!(a.angle_to(&expect(89.9)) < 1e-12 && b.angle_to(&expect(90.0)) < 1e-12);
}

#[test]
fn the_shipped_demonstration_memory_is_what_its_script_makes() {
    use teleassist::console::scripts::{SCRIPTS, demo_memory};
    let script = SCRIPTS.iter().find(|s| s.name == "demo_cell.txt").unwrap();
    // Every line but the SAUVE that writes the shipped file.
    let lines: Vec<&str> =
        script.text.lines().filter(|l| !l.trim_start().starts_with("SAUVE")).collect();
    let mut s = script_session();
    run_lines(&mut s, &lines);
    let shipped = demo_memory().expect("assets/demo_cell.json loads");
    assert_eq!(
        s.memory(),
        &shipped,
        "assets/demo_cell.json is stale: run `teleassist run assets/scripts/demo_cell.txt`"
    );
    assert_eq!(shipped.ma.len(), 9);
    assert_eq!(shipped.ta.len(), 4);
    assert_eq!(shipped.ob.len(), 4, "the floor, the table, the part, the column");
}

#[test]
fn every_shipped_script_runs_on_the_memory_it_says_it_needs() {
    use teleassist::console::scripts::{SCRIPTS, demo_memory};
    for script in &SCRIPTS {
        let mut s = script_session();
        if script.name == "demo_pick.txt" {
            s.replace_memory(demo_memory().unwrap());
        }
        let lines: Vec<&str> =
            script.text.lines().filter(|l| !l.trim_start().starts_with("SAUVE")).collect();
        run_lines(&mut s, &lines);
        assert!(!script.summary().is_empty(), "{} says what it does", script.name);
    }
}

#[test]
fn a_memory_saved_on_one_arm_warns_when_loaded_on_another() {
    let dir = temp_dir("other-arm");
    let file = dir.join("kr16.json");
    let kr16_urdf = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/arms/rtbdata/xacro/kuka_description/kuka_kr16/urdf/kr16_2.urdf");
    let kr16 = teleassist::cli::NamedArm::load(Some(&kr16_urdf), &[]).unwrap().model;
    let mut on_kr16 = teleassist_tests::script_session_for(kr16.clone());
    let path = file.display().to_string();
    run_lines(&mut on_kr16, &["DEFIPT AB CO 1200 0 900", &format!("SAUVE {path}")]);
    let saved = file::load(&file).unwrap();
    assert_eq!(saved.made_on, Some(teleassist::robot::ArmIdentity::of(&kr16)));
    // On the KR 16 again: no warning.
    let mut again = teleassist_tests::script_session_for(kr16);
    let said = run_lines(&mut again, &[&format!("CHARGE {path}")]);
    assert!(!said.iter().any(|l| l.starts_with("warning")), "{said:?}");
    // On the RV80: loaded, with the warning.
    let mut on_rv80 = script_session();
    let said = run_lines(&mut on_rv80, &[&format!("CHARGE {path}")]);
    let warning = "warning: this memory of space was made with kuka_kr16_2, not RV80 (proxy \
                   geometry): its points and trihedra were taught on that arm";
    assert!(said.iter().any(|l| l.starts_with(warning)), "{said:?}");
    // Saved again from the RV80's session, it still says where its points were taught, and
    // warns again.
    let resaved = dir.join("again.json");
    run_lines(&mut on_rv80, &[&format!("SAUVE {}", resaved.display())]);
    assert_eq!(file::load(&resaved).unwrap().made_on, saved.made_on);
    let said = run_lines(&mut on_rv80, &[&format!("CHARGE {}", resaved.display())]);
    assert!(said.iter().any(|l| l.starts_with(warning)), "{said:?}");
    // A memory that names no arm (version 2) is the session's from then on.
    let mut v2 = saved.clone();
    v2.made_on = None;
    let mut fresh = script_session();
    fresh.replace_memory(v2);
    assert_eq!(
        fresh.memory().made_on,
        Some(teleassist::robot::ArmIdentity::of(&teleassist_tests::rv80()))
    );
}
