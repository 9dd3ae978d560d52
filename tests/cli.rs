//! The command line as SPEC §6 gives it, driven in-process through `teleassist::cli::run`.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use serde_json::Value;

fn run(args: &[&str]) -> (u8, String, String) {
    let mut out = Vec::new();
    let mut err = Vec::new();
    let argv = std::iter::once("teleassist").chain(args.iter().copied()).map(Into::into);
    let code = teleassist::cli::run(argv, &mut out, &mut err);
    (code, String::from_utf8(out).unwrap(), String::from_utf8(err).unwrap())
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn fk_of_home_prints_the_pose_of_robot_md() {
    let (code, out, err) = run(&["kin", "fk", "0", "0", "0", "0", "90", "0"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(numbers(&v["joints_deg"]), [0.0, 0.0, 0.0, 0.0, 90.0, 0.0]);
    assert_eq!(numbers(&v["p_mm"]), [1080.0, 0.0, 1720.0]);
    assert_eq!(numbers(&v["tool_mm"]), [1080.0, 0.0, 1460.0]);
    let rows: Vec<Vec<f64>> = v["rotation"].as_array().unwrap().iter().map(numbers).collect();
    assert_eq!(rows, [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]);
    assert_eq!(numbers(&v["quaternion_wxyz"]), [0.0, 1.0, 0.0, 0.0]);
    assert_eq!(numbers(&v["angles1_deg"]), [0.0, 0.0, 180.0]);
    assert_eq!(v.as_object().unwrap().len(), 7, "no time_s outside `run`");
}

#[test]
fn ik_lists_solutions_whose_fk_is_the_target() {
    let (code, out, err) = run(&["kin", "ik", "1500", "300", "800", "30", "20", "170"]);
    assert_eq!(code, 0, "{err}");
    let list: Vec<Value> = serde_json::from_str(&out).unwrap();
    assert!(!list.is_empty());
    for solution in &list {
        let tool = numbers(&solution["tool_mm"]);
        for (a, b) in tool.iter().zip([1500.0, 300.0, 800.0]) {
            assert!((a - b).abs() < 1e-5);
        }
        let angles = numbers(&solution["angles1_deg"]);
        for (a, b) in angles.iter().zip([30.0, 20.0, 170.0]) {
            assert!((a - b).abs() < 1e-5);
        }
        // And its joints, through fk, give the same pose.
        let q: Vec<String> = numbers(&solution["joints_deg"]).iter().map(f64::to_string).collect();
        let args: Vec<&str> =
            ["kin", "fk"].into_iter().chain(q.iter().map(String::as_str)).collect();
        let (_, fk, _) = run(&args);
        let fk: Value = serde_json::from_str(&fk).unwrap();
        for (a, b) in numbers(&fk["tool_mm"]).iter().zip(&tool) {
            assert!((a - b).abs() < 1e-5);
        }
    }
}

#[test]
fn unreachable_ik_target_says_by_how_much() {
    let (code, out, err) = run(&["kin", "ik", "5000", "0", "0", "0", "0", "0"]);
    assert_eq!(code, 1);
    assert_eq!(out.trim(), "[]");
    assert!(err.contains("out of reach by"), "{err}");
}

#[test]
fn bad_arguments_exit_with_code_2_and_a_message() {
    for args in [
        &["kin", "fk", "1", "2", "3"][..],
        &["kin", "fk", "1", "2", "3", "4", "5", "x"],
        &["kin", "fk", "1", "2", "3", "4", "5", "nan"],
        &["kin", "ik", "1", "2", "3", "4", "5", "6", "7"],
        &["kin", "teleport"],
        &[],
    ] {
        let (code, out, err) = run(args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(!err.is_empty(), "{args:?}: no message");
    }
}

#[test]
fn another_urdf_can_be_loaded_and_a_broken_one_is_refused() {
    let dir = std::env::temp_dir().join(format!("teleassist-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (_, urdf, _) = run(&["robot", "urdf"]);
    // The same arm with a longer forearm: P moves forward by 100 mm at home.
    let longer = urdf.replacen("xyz=\"0 0 0.88\"", "xyz=\"0 0 0.98\"", 1);
    assert_ne!(longer, urdf, "the forearm's origin is where the test expects it");
    let path = dir.join("longer.urdf");
    std::fs::write(&path, &longer).unwrap();
    let (code, out, err) =
        run(&["--robot", path.to_str().unwrap(), "kin", "fk", "0", "0", "0", "0", "90", "0"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(numbers(&v["p_mm"]), [1180.0, 0.0, 1720.0]);
    let broken = dir.join("broken.urdf");
    std::fs::write(&broken, "<robot name=\"x\"><link name=\"a\"/></robot>").unwrap();
    let (code, _, err) =
        run(&["--robot", broken.to_str().unwrap(), "kin", "fk", "0", "0", "0", "0", "0", "0"]);
    assert_eq!(code, 2);
    assert!(err.contains("six revolute") || err.contains("6 revolute"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
