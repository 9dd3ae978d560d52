//! The layers keep their dependencies pointing one way: the core, the command line without its
//! renderer, the worker and the controller node link no GUI (nor the renderer), and the view's
//! content no GUI. Read from `cargo tree`, so that a dependency added anywhere below shows here.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::process::Command;

/// The crates a package links (normal dependencies, on this machine's target), by name.
fn linked(package: &str, extra: &[&str]) -> Vec<String> {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/..");
    let out = Command::new(env!("CARGO"))
        .current_dir(root)
        .args(["tree", "--locked", "-e", "normal", "--prefix", "none", "-p"])
        .arg(package)
        .args(extra)
        .output()
        .expect("cargo tree runs");
    assert!(out.status.success(), "cargo tree: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .collect()
}

fn assert_without(package: &str, extra: &[&str], banned: &[&str]) {
    let crates = linked(package, extra);
    assert!(crates.len() > 3, "{package}: cargo tree listed {crates:?}");
    let found: Vec<_> = crates.iter().filter(|c| banned.contains(&c.as_str())).collect();
    assert!(found.is_empty(), "{package} {extra:?} links {found:?}");
}

const GUI: [&str; 6] = ["eframe", "egui", "egui-wgpu", "winit", "gilrs", "rfd"];

#[test]
fn the_core_the_command_line_the_worker_and_the_node_link_no_gui_and_no_renderer() {
    let banned: Vec<&str> =
        GUI.iter().copied().chain(["wgpu", "wgpu-core", "wgpu-hal", "teleassist-render"]).collect();
    assert_without("teleassist-core", &[], &banned);
    assert_without("teleassist-worker", &[], &banned);
    assert_without("teleassist-node", &[], &banned);
    assert_without("teleassist-cli", &["--no-default-features"], &banned);
    // `teleassist serve` next to the arm: the executable built headless.
    assert_without("teleassist", &["--no-default-features"], &banned);
    assert!(linked("teleassist", &["--no-default-features"]).iter().any(|c| c == "zenoh"));
    // The browser's worker module as it is built.
    let wasm = ["--target", "wasm32-unknown-unknown"];
    assert_without("teleassist-worker", &wasm, &banned);
    assert_without("teleassist-core", &wasm, &banned);
}

#[test]
fn the_view_content_and_the_renderer_link_no_gui() {
    assert_without("teleassist-view", &[], &GUI);
    assert_without("teleassist-render", &[], &GUI);
    assert_without("teleassist-cli", &[], &GUI);
}
