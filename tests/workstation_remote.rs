//! The workstation on a remote node, driven as an operator would through egui_kittest: it
//! connects observing and takes the node's memory of space, shows the link in the status panel,
//! takes control with its button, and what is typed then reaches the node's memory; another
//! console's take-over is seen, and the button offered becomes Take over. A workstation on the
//! RV80 is not the console of a node on another arm: it says so and is back on its own arm.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod workstation_support;

use egui_kittest::kittest::Queryable;
use teleassist::console::remote::ConnectForm;
use teleassist_node::LeaseAsk;
use teleassist_tests::network_support::{console, free_port, serve, test_dir, wait_until};
use workstation_support::{fresh, one_at_a_time, said, said_in_status, type_command, wait};

#[test]
fn the_workstation_observes_takes_control_and_leaves_its_memory_with_the_node() {
    let _one = one_at_a_time();
    let dir = test_dir("workstation");
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let demo = concat!(env!("CARGO_MANIFEST_DIR"), "/../assets/demo_cell.json");
    let _node = serve(&dir, "node", &ep, "ws", &["--memory", demo]);
    let mut h = fresh();
    h.step();
    let form = ConnectForm {
        endpoint: ep.clone(),
        cell: "ws".to_owned(),
        user: "alice".to_owned(),
        zenoh: String::new(),
    };
    h.state_mut().connect(&form).unwrap();
    wait(&mut h, 1.5);
    assert!(h.state().link_status().unwrap().connected);
    assert!(said_in_status(&h, ": connected"), "the status panel shows the link");
    assert!(said_in_status(&h, "control: nobody"));
    let _ = h.get_by_label("OB (4)"); // the node's demonstration cell, taken in
    h.get_by_label("Take control").click();
    wait(&mut h, 1.0);
    assert!(h.state().link_status().unwrap().holds(), "the button takes control");
    assert!(said_in_status(&h, "alice (this console)"));

    type_command(&mut h, "DEFIPT AB CO 1500 0 900");
    let (_watch, bob) = console(&ep, "ws", "bob", None).unwrap();
    let points =
        |json: &str| teleassist::memory::file::from_json(json, None).unwrap().points(true).len();
    let demo_points = {
        let text = std::fs::read_to_string(demo).unwrap();
        points(&text)
    };
    let mut got = 0;
    let reached = wait_until(5.0, || {
        h.step();
        got = bob.memory().map_or(0, |(_, j)| points(&j));
        got == demo_points + 1
    });
    assert!(
        reached,
        "the typed point reaches the node's memory ({got} points, {demo_points} before)"
    );

    let _alive = teleassist_tests::network_support::KeepAlive::new(&bob);
    bob.ask(LeaseAsk::TakeOver).unwrap();
    wait(&mut h, 1.0);
    assert!(!h.state().link_status().unwrap().holds(), "the take-over is seen");
    assert!(said_in_status(&h, "bob; this console observes"));
    let _ = h.get_by_label("Take over");
}

#[test]
fn a_workstation_on_another_arm_than_the_nodes_says_so_and_is_back_on_its_own() {
    let _one = one_at_a_time();
    // A node on the KUKA KR 16-2 as ROS-Industrial publishes it (fetched by `.ci/arms`).
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/arms/rtbdata/xacro/kuka_description/kuka_kr16/urdf/kr16_2.urdf");
    let dir = test_dir("workstation-other-arm");
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let _node = serve(&dir, "node", &ep, "kuka", &["--robot", file.to_str().unwrap()]);
    let mut h = fresh();
    h.step();
    let before = h.state().snapshot().joints;
    let form = ConnectForm {
        endpoint: ep.clone(),
        cell: "kuka".to_owned(),
        user: "alice".to_owned(),
        zenoh: String::new(),
    };
    h.state_mut().connect(&form).unwrap();
    wait(&mut h, 1.5);
    assert!(h.state().link_status().is_none(), "no longer on the node");
    let lines = h.state().console_lines();
    let told =
        format!("{ep}: the node drives kuka_kr16_2, and this console is on RV80 (proxy geometry)");
    assert!(lines.iter().any(|l| l.starts_with(&told)), "{lines:?}");
    assert!(said(&h, "disconnected: the local simulated arm again"), "{lines:?}");
    // Its own arm where it was, and driven again.
    assert!((h.state().snapshot().joints - before).amax() < 1e-6);
    type_command(&mut h, "ARTIC 10 0 0 0 0 0 V 50");
    wait(&mut h, 4.0);
    assert!(said(&h, "ARTIC: done in"), "{:?}", h.state().console_lines());
}
