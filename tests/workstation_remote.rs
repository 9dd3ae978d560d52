//! The workstation on a remote node, driven as an operator would through egui_kittest: it
//! connects observing and takes the node's memory of space, shows the link in the status panel,
//! takes control with its button, and what is typed then reaches the node's memory; another
//! console's take-over is seen, and the button offered becomes Take over.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

mod workstation_support;

use egui_kittest::kittest::Queryable;
use teleassist::console::remote::ConnectForm;
use teleassist_node::LeaseAsk;
use teleassist_tests::network_support::{console, free_port, serve, test_dir, wait_until};
use workstation_support::{fresh, one_at_a_time, said_in_status, type_command, wait};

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
