//! The work cell's cost inside the Web Worker (`cargo web build`, then
//! `cargo bench -p teleassist-tests --bench worker_cell`): the page in headless Chromium, the
//! controller in its worker, which times each of its ticks with `performance.now()` and reports
//! the mean. Three windows of the same session, each over 1 000 ticks or more: the floor alone
//! (the demonstration cell's obstacles deleted), the demonstration cell, and it plus 50 spheres and
//! boxes around the arm. A strategy tick comes every fourth execution tick, so the cell's cost per
//! strategy tick is four times the difference of the means. Chromium coarsens the worker's clock
//! (100 µs steps without cross-origin isolation): single ticks are not resolved, the means over
//! thousands are. Not a test: it prints a table, for BENCHMARKS.md.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

#[allow(dead_code)] // the benchmark drives the page with part of the browser test's driver
#[path = "browser_support.rs"]
mod browser_support;

use std::time::Duration;

use browser_support::{Page, launch};
use serde_json::{Value, json};
use teleassist_tests::web_build::{self, Server};

/// The ticks and the mean tick, µs, the page last heard of.
fn timing(s: &Value) -> (f64, f64) {
    let t = &s["timing"];
    (t["ticks"].as_f64().unwrap(), t["mean_step_us"].as_f64().unwrap())
}

/// The mean tick over a window of at least `ticks` ticks from now, µs.
fn window(page: &mut Page, ticks: f64) -> f64 {
    let start = timing(&page.status().unwrap());
    std::thread::sleep(Duration::from_secs_f64(ticks * 0.005 * 1.2));
    let end = page.wait_for("the window's ticks", 60, |s| timing(s).0 >= start.0 + ticks);
    let end = timing(&end);
    (end.1 * end.0 - start.1 * start.0) / (end.0 - start.0)
}

fn main() {
    let dir = web_build::default_out();
    assert!(dir.join("pkg/teleassist_bg.wasm").exists(), "run `cargo web build` first");
    let server = Server::start(&dir, 0).unwrap();
    let (_browser, socket) = launch();
    let mut page = Page::open(socket);
    page.call("Page.navigate", json!({ "url": server.url() }));
    let first = page.wait_for("the first frame", 60, |s| {
        s["first_frame_ms"].is_number() && s["ticks"].as_u64() > Some(200)
    });
    let r = &first["command_line"];
    let at = (
        r[0].as_f64().unwrap() + r[2].as_f64().unwrap() - 30.0,
        r[1].as_f64().unwrap() + r[3].as_f64().unwrap() / 2.0,
    );
    let demo = first["ob_count"].as_u64().unwrap();
    let ticks = 4000.0;
    let with_demo = window(&mut page, ticks);
    for n in 1..demo {
        page.type_line(&format!("SUPTAB OB {n:02}"), at);
    }
    page.wait_for("the floor alone", 10, |s| s["ob_count"].as_u64() == Some(1));
    let floor = window(&mut page, ticks);
    // The demonstration cell again, from its lines, and 50 more.
    page.type_line("DEFIOB BOITE CO 1500 0 325 600 1300 650 NOM TABLE", at);
    page.type_line("DEFIOB BOITE CO 1500 -300 685 40 40 70 NOM PART", at);
    page.type_line("DEFIOB CYLIND CO 500 -1500 1250 150 2500 NOM COLUMN", at);
    for i in 0..50u32 {
        let a = f64::from(i) * 0.7;
        let r = 1500.0 + f64::from(i % 5) * 150.0;
        let (x, y, z) = (r * a.cos(), r * a.sin(), 300.0 + f64::from(i % 7) * 250.0);
        if i % 2 == 0 {
            page.type_line(&format!("DEFIOB SPHERE CO {x:.0} {y:.0} {z:.0} 90"), at);
        } else {
            page.type_line(&format!("DEFIOB BOITE CO {x:.0} {y:.0} {z:.0} 100 150 200"), at);
        }
    }
    let count = page.wait_for("53 obstacles", 30, |s| s["ob_count"].as_u64() >= Some(50));
    let busy = window(&mut page, ticks);
    println!(
        "worker tick, mean over {ticks} ticks (µs), {} obstacles at the end:",
        count["ob_count"]
    );
    println!("| cell | mean tick | the cell per strategy tick (4 × the difference) |");
    println!("| the floor alone | {floor:.1} | — |");
    println!("| the demonstration cell | {with_demo:.1} | {:.1} |", 4.0 * (with_demo - floor));
    println!("| + 50 obstacles | {busy:.1} | {:.1} |", 4.0 * (busy - floor));
}
