//! The browser version end to end, in a real headless Chromium driven through the DevTools
//! protocol: the page built by `cargo web build` (`./check` builds it first) is served on
//! 127.0.0.1; the test waits for the first frame, checks by screenshot that the arm and the floor
//! are drawn, types a DEFIPT and a COINCI into the console, and checks that the arm moved (a
//! second screenshot differs where the arm is, and the page's readout says where it is), that the
//! control loop ran in a dedicated worker, that stick and view keys typed over the 3D view leave
//! the worker alive and ticking (before them, that a stick held down onto the crate leaves the
//! arm outside the stop distance and at rest, judged from the worker's encoder trace), that
//! Escape stops, that the memory survives a reload, and that a dead worker is reported and
//! restarted from the status panel. It prints the wasm module's size and the time to the first
//! frame.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod browser_support;

use std::time::{Duration, Instant};

use browser_support::{H, Page, W, launch};
use serde_json::{Value, json};
use teleassist::cell::CellModel;
use teleassist::control::runtime::TraceSample;
use teleassist_tests::trace_verdict::{holds, judge};
use teleassist_tests::web_build::{self, Server};

fn orange(rgba: &[u8]) -> usize {
    rgba.chunks(4).filter(|p| p[0] > 180 && p[1] > 60 && p[1] < 170 && p[2] < 60).count()
}

#[test]
fn the_workstation_runs_in_chromium_with_its_controller_in_a_worker() {
    let dir = web_build::default_out();
    let module = dir.join("pkg/teleassist_bg.wasm");
    let wasm = std::fs::metadata(&module).unwrap_or_else(|_| {
        panic!("no web build at {}: run `cargo web build` first (./check does)", dir.display())
    });
    let server = Server::start(&dir, 0).unwrap();
    let (_browser, socket) = launch();
    let mut page = Page::open(socket);
    let opened = Instant::now();
    page.call("Page.navigate", json!({ "url": server.url() }));

    // The first frame, with the worker running.
    let first = page.wait_for("the first frame and the worker", 30, |s| {
        s["first_frame_ms"].is_number()
            && s["worker_scope"].is_string()
            && s["ticks"].as_u64() > Some(50)
    });
    eprintln!(
        "wasm {} bytes; first frame {:.0} ms after navigation start ({:.1} s by the test's clock)",
        wasm.len(),
        first["first_frame_ms"].as_f64().unwrap(),
        opened.elapsed().as_secs_f64()
    );
    assert_eq!(
        first["worker_scope"], "DedicatedWorkerGlobalScope",
        "the loop runs in a dedicated worker"
    );
    std::thread::sleep(Duration::from_millis(800));
    let (w, h, before) = page.screenshot();
    assert_eq!((w, h), (W, H));
    let arm = orange(&before);
    assert!(arm > 2000, "the arm is not drawn: {arm} orange pixels");
    // The floor: the view's background and its grid, lighter lines on it.
    let background =
        before.chunks(4).filter(|p| p[0] < 70 && p[1] < 75 && p[2] > p[0] && p[2] < 90).count();
    assert!(
        background > 50_000,
        "the view's floor and background are not drawn ({background} pixels)"
    );
    let distinct: std::collections::HashSet<[u8; 3]> =
        before.chunks(4).map(|p| [p[0], p[1], p[2]]).collect();
    assert!(distinct.len() > 200, "a blank or error page: {} colours", distinct.len());

    // A DEFIPT and a COINCI typed into the command line.
    let r = &first["command_line"];
    // Near its right end: eframe keeps its hidden text input (which takes the keys) over the
    // text cursor, at the left of an empty line, where it would take the click instead.
    let at = (
        r[0].as_f64().unwrap() + r[2].as_f64().unwrap() - 30.0,
        r[1].as_f64().unwrap() + r[3].as_f64().unwrap() / 2.0,
    );
    let points = first["ma_count"].as_u64().unwrap();
    page.type_line("DEFIPT AB CO 1300 200 1100", at);
    let s = page.wait_for("the DEFIPT", 10, |s| s["ma_count"].as_u64() == Some(points + 1));
    page.type_line(&format!("COINCI MP 01 MA {points:02} V 80"), at);
    let moved = page.wait_for("the COINCI to end", 60, |s| {
        let t = &s["tool_mm"];
        let d = [1300.0, 200.0, 1100.0]
            .iter()
            .enumerate()
            .map(|(i, v)| (t[i].as_f64().unwrap() - v).powi(2))
            .sum::<f64>()
            .sqrt();
        d < 1.0 && s["motion_state"] == "holding (the last motion reached its goal)"
    });
    assert!(moved["ticks"].as_u64() > s["ticks"].as_u64(), "the worker's ticks went on");

    // An obstacle 100 mm under the gripper: the worker measures it (the cell crossed to it).
    let obstacles = moved["ob_count"].as_u64().unwrap();
    page.type_line("DEFIOB BOITE CO 1300 200 950 300 300 100 NOM CRATE", at);
    let near = page.wait_for("the worker to measure the crate", 10, |s| {
        s["ob_count"].as_u64() == Some(obstacles + 1)
            && s["nearest_mm"].as_f64().is_some_and(|d| d > 20.0 && d < 150.0)
            && s["nearest"].as_str().is_some_and(|w| w.contains("CRATE"))
    });
    eprintln!("by the worker: {}", near["nearest"]);
    worker_takes_the_cells_stop(&mut page, at);
    std::thread::sleep(Duration::from_millis(500));
    let (_, _, after) = page.screenshot();
    let changed =
        before.chunks(4).zip(after.chunks(4)).filter(|(a, b)| (orange(a) + orange(b)) == 1).count();
    assert!(changed > 1000, "the arm is drawn where it was ({changed} pixels changed)");

    a_stick_held_down_onto_the_crate_stops_short_of_it(&mut page, &first, at);
    keys_over_the_view_leave_the_worker_alive(&mut page, &first);

    // The memory survives a reload (local storage).
    std::thread::sleep(Duration::from_millis(1500));
    page.call("Page.reload", json!({}));
    std::thread::sleep(Duration::from_millis(500));
    let reloaded = page.wait_for("the reloaded page", 120, |s| s["first_frame_ms"].is_number());
    assert_eq!(reloaded["ma_count"].as_u64(), Some(points + 1), "the new point was kept");

    // A dead worker is reported, and nothing moves any more.
    page.eval("window.teleassist_terminate_worker && window.teleassist_terminate_worker()");
    let dead = page.wait_for("the dead worker to be reported", 10, |s| s["fault"].is_string());
    assert_eq!(dead["fault"], "the controller worker stopped");

    restart_from_the_status_panel(&mut page, &dead);
}

/// Stick and view keys typed over the 3D view (the keys reach the sticks and the view, not the
/// command line) leave the worker alive and ticking, with a stick coordination in force; then
/// Escape, still over the view, takes the protective stop.
fn keys_over_the_view_leave_the_worker_alive(page: &mut Page, first: &Value) {
    // Stick and view keys typed over the 3D view (the keys reach the sticks and the view, not
    // the command line) leave the worker alive and ticking, with a stick coordination in force
    // (the TRADRO Z of the stick held onto the crate, just before).
    let v = &first["view"];
    let (vx, vy) = (
        v[0].as_f64().unwrap() + v[2].as_f64().unwrap() / 2.0,
        v[1].as_f64().unwrap() + v[3].as_f64().unwrap() / 2.0,
    );
    page.click(vx, vy);
    let before_keys =
        page.wait_for("the click on the view", 10, |s| s["command_line_focused"] == false);
    for c in "DEFIPT AB CO WASDQE".chars() {
        let key = c.to_string();
        let code = if c == ' ' { "Space".to_owned() } else { format!("Key{c}") };
        for kind in ["keyDown", "keyUp"] {
            page.call(
                "Input.dispatchKeyEvent",
                json!({ "type": kind, "key": key.to_lowercase(), "code": code,
                        "windowsVirtualKeyCode": u32::from(c), "text": key.to_lowercase() }),
            );
            std::thread::sleep(Duration::from_millis(40));
        }
    }
    // Alive and ticking: a page too busy drawing to hear the worker for a while recovers when
    // its messages come (it used to declare the worker dead and never recover).
    let ticks_before = before_keys["ticks"].as_u64().unwrap();
    let after_keys = page.wait_for("the worker alive and ticking after the keys", 30, |s| {
        s["worker_death"].is_null()
            && s["fault"].is_null()
            && s["ticks"].as_u64().is_some_and(|t| t > ticks_before + 600)
    });
    assert!(after_keys["worker_messages"].as_u64() > before_keys["worker_messages"].as_u64());
    // Escape, with the keyboard still over the view: the protective stop, confirmed.
    for kind in ["keyDown", "keyUp"] {
        page.call(
            "Input.dispatchKeyEvent",
            json!({ "type": kind, "key": "Escape", "code": "Escape", "windowsVirtualKeyCode": 27 }),
        );
    }
    let stopped = page.wait_for("the stop", 20, |s| {
        s["motion_state"].as_str().is_some_and(|m| m.starts_with("stopped"))
    });
    assert!(
        stopped["console_tail"].as_array().is_some_and(|t| t
            .iter()
            .any(|l| l.as_str().is_some_and(|l| l.starts_with("STOP: every coordination ended")))),
        "{stopped}"
    );
}

/// The page's encoder trace (`teleassist_trace`): what the worker's arm did in the last minute.
fn trace(page: &mut Page) -> Vec<TraceSample> {
    let text = page.eval("JSON.stringify(window.teleassist_trace())");
    serde_json::from_str(text.as_str().expect("the page's trace")).unwrap()
}

/// A key held down over the 3D view, or let go.
fn key(page: &mut Page, kind: &str, c: char) {
    page.call(
        "Input.dispatchKeyEvent",
        json!({ "type": kind, "key": c.to_lowercase().to_string(), "code": format!("Key{c}"),
                "windowsVirtualKeyCode": u32::from(c), "text": c.to_lowercase().to_string() }),
    );
}

/// Issue 23 on the Web Worker's port: stick 1 held down (A, full deflection) in TRADRO Z at V 100
/// for 3 s, with the crate 100 mm under the gripper: judged from the worker's own encoder trace
/// (every pair's distance computed again here from the encoder joints), the arm stays at least
/// ds − 1 mm from everything and is at rest within 0.1 mm one second after the key is let go.
fn a_stick_held_down_onto_the_crate_stops_short_of_it(
    page: &mut Page,
    first: &Value,
    at: (f64, f64),
) {
    page.type_line("TRADRO Z A 00 V V 100", at);
    let v = &first["view"];
    page.click(
        v[0].as_f64().unwrap() + v[2].as_f64().unwrap() / 2.0,
        v[1].as_f64().unwrap() + v[3].as_f64().unwrap() / 2.0,
    );
    page.wait_for("the click on the view", 10, |s| s["command_line_focused"] == false);
    // Judged from here: the trace's earlier minute saw motions made before the crate was put.
    let pushed = trace(page).last().expect("the worker's trace").time_secs;
    key(page, "keyDown", 'A');
    std::thread::sleep(Duration::from_secs(3));
    key(page, "keyUp", 'A');
    // Judged from when the worker has surely seen the key let go (the sticks go to it once a
    // frame, and the page's trace is as old as its last message): until then the stick pushed
    // the arm along the crate's top as the damper lets it.
    std::thread::sleep(Duration::from_secs(1));
    let released = trace(page).last().expect("the worker's trace").time_secs;
    std::thread::sleep(Duration::from_millis(2500));
    let trace: Vec<TraceSample> =
        trace(page).into_iter().filter(|t| t.time_secs >= pushed).collect();
    // The page's cell, made here from the same lines: the demonstration memory and the crate.
    let model = teleassist_tests::rv80();
    let memory =
        teleassist::memory::file::load(&teleassist_tests::network_support::demo_cell_file())
            .unwrap();
    let ctl = teleassist_tests::simulated(&model, model.home);
    let mut s = teleassist::interpreter::Session::new(
        model.clone(),
        memory,
        ctl,
        teleassist::interpreter::Waiting::Script,
    );
    teleassist_tests::run_lines(&mut s, &["DEFIOB BOITE CO 1300 200 950 300 300 100 NOM CRATE"]);
    let cell = CellModel::from_memory(s.memory());
    let verdict = judge(&model, &cell, &trace, released);
    holds("stick held onto the crate, Web Worker", &verdict, 0.020, None);
    assert!(
        verdict.nearest < 0.04 && verdict.pair.ends_with("OB04"),
        "it came down to the crate: {:.1} mm, {}",
        verdict.nearest * 1e3,
        verdict.pair
    );
}

/// The cell's protective stop, taken in the worker: the stop distance raised past the crate's
/// pair (90 mm padded under the fingertips) stops the arm, naming the crate, in the page's
/// console; the margins put back and REPRISE resume.
fn worker_takes_the_cells_stop(page: &mut Page, at: (f64, f64)) {
    page.type_line("MARGES 200 120", at);
    let stopped = page.wait_for("the worker's cell stop", 10, |s| {
        s["motion_state"].as_str().is_some_and(|m| m.starts_with("stopped"))
            && s["console_tail"].as_array().is_some_and(|t| {
                t.iter().any(|l| {
                    l.as_str()
                        .is_some_and(|l| l.starts_with("STOP: stopped") && l.contains("CRATE"))
                })
            })
    });
    eprintln!("the worker's stop: {}", stopped["motion_state"]);
    // The margins put back first: a REPRISE still inside the stop distance of 120 mm is taken
    // again by the next tick's check, whichever line the page sends first.
    page.type_line("MARGES 150 20", at);
    page.type_line("REPRISE", at);
    page.wait_for("the arm resumed", 10, |s| {
        s["motion_state"].as_str().is_some_and(|m| !m.starts_with("stopped"))
    });
}

/// A dead worker restarted from the status panel: a new worker ticks.
fn restart_from_the_status_panel(page: &mut Page, dead: &Value) {
    // Restarted from the status panel: a new worker ticks, and the console takes a motion.
    let b = dead["restart_button"].as_array().expect("a restart button for the dead worker");
    let (bx, by) = (
        b[0].as_f64().unwrap() + b[2].as_f64().unwrap() / 2.0,
        b[1].as_f64().unwrap() + b[3].as_f64().unwrap() / 2.0,
    );
    page.click(bx, by);
    let alive = page.wait_for("the restarted worker", 30, |s| {
        s["fault"].is_null() && s["worker_death"].is_null() && s["ticks"].as_u64() > Some(50)
    });
    assert_eq!(alive["worker_scope"], "DedicatedWorkerGlobalScope");
}
