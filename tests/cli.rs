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

fn assets(path: &str) -> String {
    format!("{}/../assets/{path}", env!("CARGO_MANIFEST_DIR"))
}

fn script_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("teleassist-run-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_pick_and_place_script_runs_green_and_ends_home() {
    let script = assets("scripts/pick_and_place.txt");
    let (code, out, err) = run(&["run", &script, "--json"]);
    assert_eq!(code, 0, "{err}");
    // The answers went to stderr, the state alone to stdout.
    assert!(err.contains("> COINCI MP 01 MA 02 TP 00 TA 02 V 60"), "{err}");
    assert!(
        err.contains("MP01 (OT)   (1500.00, 399.96, 700.06) mm"),
        "the part was set down off its drop point:\n{err}"
    );
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    let joints = numbers(&v["joints_deg"]);
    for (q, home) in joints.iter().zip([0.0, 0.0, 0.0, 0.0, 90.0, 0.0]) {
        assert!((q - home).abs() < 0.02, "{joints:?}");
    }
    let tool = numbers(&v["tool_mm"]);
    for (a, b) in tool.iter().zip([1080.0, 0.0, 1460.0]) {
        assert!((a - b).abs() < 0.1, "{tool:?}");
    }
    assert!(v["time_s"].as_f64().unwrap() > 10.0);
}

#[test]
fn a_failing_script_stops_at_its_line_with_exit_code_1() {
    let script =
        script_file("fails.txt", "DEFIPT AB CO 1 2 3\n# a comment\nCOINCI MP 01 MA 07\nETAT\n");
    let (code, out, err) = run(&["run", script.to_str().unwrap()]);
    assert_eq!(code, 1);
    assert!(
        err.contains("fails.txt:3: COINCI: MA07 does not exist ('MA07' at column 14)"),
        "{err}"
    );
    assert!(out.contains("MA01 = (1.00, 2.00, 3.00) mm") && !out.contains("> ETAT"), "{out}");
    let (code, _, err) = run(&["run", "/no/such/script.txt"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
}

#[test]
fn the_trace_has_the_spec_header_and_stick_modes_stay_under_250_mm_s() {
    let script = script_file(
        "sticks.txt",
        "TRADRO X A 00 V V 100\nMANCHE 1 1 T 1.5\nMANCHE 1 -1 T 1\nTRAPLA Y A 00 Z A 00 V SUR 2\nMANCHE 2 1 -1 T 1\nMANUEL A SUR 3 4\nMANCHE 3 -1 1 1 T 1\n",
    );
    let trace = script.with_extension("csv");
    let (code, _, err) =
        run(&["run", script.to_str().unwrap(), "--trace", trace.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(&trace).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,tool_x_mm,tool_y_mm,tool_z_mm,psi_deg,theta_deg,phi_deg,qw,qx,qy,qz"
    );
    let rows: Vec<Vec<f64>> =
        lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert!(rows.len() > 200 && rows.iter().all(|r| r.len() == 17));
    let peak = rows
        .windows(2)
        .map(|w| {
            let d = ((w[1][7] - w[0][7]).powi(2)
                + (w[1][8] - w[0][8]).powi(2)
                + (w[1][9] - w[0][9]).powi(2))
            .sqrt();
            d / (w[1][0] - w[0][0])
        })
        .fold(0.0, f64::max);
    println!("peak OT point speed from the trace: {peak:.1} mm/s");
    assert!(peak <= 250.0 && peak > 200.0, "{peak}");
}

#[test]
fn run_starts_from_a_memory_file_and_refuses_a_broken_one() {
    let memory = script_file("start.json", "");
    let mut m = teleassist::memory::SpaceMemory::new(nalgebra::Vector3::new(0.0, 0.0, 260.0));
    m.ma.add(nalgebra::Vector3::new(1300.0, 100.0, 1000.0)).unwrap();
    teleassist::memory::file::save(&m, &memory).unwrap();
    let script = script_file("use.txt", "COINCI MP 01 MA 01 V 80\n");
    let (code, out, err) =
        run(&["run", script.to_str().unwrap(), "--memory", memory.to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(out.trim()).unwrap();
    let tool = numbers(&v["tool_mm"]);
    assert!((tool[0] - 1300.0).abs() < 0.1 && (tool[2] - 1000.0).abs() < 0.1, "{tool:?}");
    std::fs::write(&memory, "{\"format\": \"teleassist-memory\", \"version\": 1, \"ma\": [")
        .unwrap();
    let (code, _, err) =
        run(&["run", script.to_str().unwrap(), "--memory", memory.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("--memory") && err.contains("line 1"), "{err}");
}

#[test]
fn run_writes_a_snapshot_of_the_view() {
    let script = script_file("snap.txt", "DEFIPT AB CO 1300 0 800\nCOINCI MP 01 MA 01 V 80\n");
    let png_path = script.with_extension("png");
    let (code, _, err) = run(&[
        "run",
        script.to_str().unwrap(),
        "--snapshot",
        png_path.to_str().unwrap(),
        "--view",
        "front",
        "--size",
        "640x360",
    ]);
    assert_eq!(code, 0, "{err}");
    let decoder =
        png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&png_path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (640, 360));
    // Not a blank image: the arm's orange is in it.
    let orange =
        buf.chunks_exact(4).filter(|p| p[0] > 180 && p[1] > 60 && p[1] < 170 && p[2] < 60).count();
    // Seen from the front the arm reaches toward the eye: narrow, but some 1 500 pixels.
    assert!(orange > 800, "only {orange} orange pixels");
    let (code, _, err) =
        run(&["run", script.to_str().unwrap(), "--snapshot", "x.png", "--view", "sideways"]);
    assert_eq!(code, 2);
    assert!(err.contains("not a view"), "{err}");
}
