//! Link faults between the operator's console and the node, through a proxy the test controls
//! (`network_proxy`): delayed by 100 ms the link keeps control and shows the round trip;
//! stalled, the node takes the protective stop within 200 ms and every console sees it, the
//! operator's console shows the node silent, and nothing comes back to life when the stall
//! ends; dropped, the console reconnects by itself. The memory of space sent over the faulty
//! link is in the node afterwards, and the node keeps it across the faults.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::time::Duration;

use teleassist::control::runtime::{ControllerPort, Fault as PortFault};
use teleassist::memory::SpaceMemory;
use teleassist::memory::file;
use teleassist::robot::ArmModel;
use teleassist_node::LeaseAsk;
use teleassist_tests::network_proxy::{Fault, Proxy};
use teleassist_tests::network_support::{
    KeepAlive, console, free_port, serve, test_dir, wait_until,
};

/// A memory of space with `n` points, as the operator's console would send it.
fn memory_with(n: usize) -> String {
    let model = ArmModel::rv80().unwrap();
    let mut memory = SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    for i in 0..n {
        let p = nalgebra::Vector3::new(1000.0 + 10.0 * i as f64, 0.0, 800.0);
        memory.points_mut(true).add(p).unwrap();
    }
    file::to_json(&memory)
}

fn points(json: &str) -> usize {
    file::from_json(json, None).unwrap().points(true).len()
}

#[test]
fn delayed_stalled_and_dropped_links_leave_the_arm_held_and_the_memory_whole() {
    let dir = test_dir("faults");
    let port = free_port();
    let direct = format!("tcp/127.0.0.1:{port}");
    let _node = serve(&dir, "node", &direct, "t5", &[]);
    let proxy = Proxy::start(format!("127.0.0.1:{port}"));
    let proxied = format!("tcp/127.0.0.1:{}", proxy.port);
    let (mut alice_port, alice) = console(&proxied, "t5", "alice", None).unwrap();
    let (mut bob_port, bob) = console(&direct, "t5", "bob", None).unwrap();
    let _alive = KeepAlive::new(&alice);
    assert!(wait_until(5.0, || alice.status().states > 0 && bob.status().states > 0));
    alice.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || alice.status().holds()), "alice takes control");
    // A large memory (over 64 kB: the node reads it apart from its loop) and a small one.
    let large = memory_with(3000);
    assert!(large.len() > 64 << 10, "{} bytes", large.len());
    alice.send_memory(large);
    assert!(wait_until(5.0, || bob.memory().is_some_and(|(_, j)| points(&j) == 3001)));
    alice.send_memory(memory_with(2));
    assert!(wait_until(5.0, || bob.memory().is_some_and(|(_, j)| points(&j) == 3)));

    // Delayed by 100 ms each way: control holds, the round trip shows it.
    proxy.set(Fault::Delay(Duration::from_millis(100)));
    alice.send_memory(memory_with(3));
    std::thread::sleep(Duration::from_millis(1500));
    let s = alice.status();
    assert!(s.holds() && s.connected, "a slow link keeps control: {s:?}");
    assert!(s.round_trip_secs.unwrap() >= 0.2, "the round trip shows the delay: {s:?}");
    assert!(!bob_port.latest().stopped, "and the arm is not stopped");
    assert!(wait_until(3.0, || bob.memory().is_some_and(|(_, j)| points(&j) == 4)));

    // Stalled: the node stops the arm and gives control to nobody; the operator sees the
    // node silent; what she sent meanwhile arrives when the link comes back.
    proxy.set(Fault::Stall);
    alice.send_memory(memory_with(4));
    // 200 ms of silence, and a state period (20 ms) for bob to hear of it.
    assert!(wait_until(0.3, || bob_port.latest().stopped), "the node takes the protective stop");
    assert!(bob.status().lease.holder.is_none(), "and control is nobody's");
    assert!(wait_until(2.0, || !alice.status().connected), "alice's console shows the link down");
    assert_eq!(alice_port.latest().fault, Some(PortFault::NodeSilent));
    proxy.set(Fault::Pass);
    assert!(wait_until(5.0, || alice.status().connected), "the link comes back");
    std::thread::sleep(Duration::from_millis(300));
    assert!(!alice.status().holds(), "a late heartbeat does not give control back");
    assert!(bob_port.latest().stopped, "nothing moves again by itself");
    // What she sent in the stall came after she lost control: the node keeps the memory it
    // had and tells her (her console sends it again when it regains control).
    assert!(
        wait_until(3.0, || alice.refusals().iter().any(|r| r.contains("memory"))),
        "alice is told her memory was not kept"
    );
    let (_, json) = bob.memory().unwrap();
    assert_eq!(points(&json), 4, "the node's memory is the last one the operator gave it");

    // Dropped: the connections close; the console reconnects by itself and finds the node's
    // memory as it was.
    proxy.set(Fault::Drop);
    assert!(wait_until(2.0, || !alice.status().connected), "the drop is seen");
    proxy.set(Fault::Pass);
    assert!(wait_until(15.0, || alice.status().connected), "the console reconnects");
    let (_carol_port, carol) = console(&proxied, "t5", "carol", None).unwrap();
    assert!(wait_until(5.0, || carol.memory().is_some()), "a console that joins now");
    let (_, json) = carol.memory().unwrap();
    assert_eq!(points(&json), 4, "gets the memory the node kept across the faults");
    // The operator takes control again, her memory goes again, and she resumes.
    alice.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || alice.status().holds()));
    alice.send_memory(memory_with(4));
    assert!(wait_until(3.0, || bob.memory().is_some_and(|(_, j)| points(&j) == 5)), "nothing lost");
    // REPRISE as the session sends it: naming the stop epoch it has seen in the node's state.
    let epoch = alice_port.latest().stop_epoch;
    alice_port.send(teleassist::control::runtime::Request::Resume { epoch }).unwrap();
    assert!(wait_until(3.0, || !bob_port.latest().stopped), "REPRISE by the operator resumes");
}
