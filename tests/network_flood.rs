//! A node no flood can blind (issue 22): two sessions with the right to put flood the node with
//! everything they may send (heartbeats, questions about the lease, unreadable text, payloads
//! over their size; one of them under a new session name every time, past the node's room for
//! sessions) while the operator, a separate process, holds a stick. The operator keeps
//! control through the flood; killed, the node takes the protective stop within 200 ms and a
//! little more of its last word; an observer's STOP is taken within a tenth of a second. Loose
//! bounds here (the machine is shared); `cargo bench -p teleassist-tests --bench network`
//! measures them.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use teleassist::control::runtime::ControllerPort;
use teleassist_tests::network_support::{
    console, free_port, lease_lost_times, raw_client, serve, start, teleassist, test_dir,
    wait_until,
};
use zenoh::Wait as _;

/// Floods from a session of its own until `running` turns false, on `user`'s request keys of
/// `sessions` session names in turn (a new name each put, past the node's room for sessions,
/// when there are many); counts what it put.
fn flood(
    endpoint: &str,
    user: &str,
    sessions: usize,
    running: Arc<AtomicBool>,
    sent: Arc<AtomicU64>,
) {
    let keys: Vec<String> =
        (0..sessions).map(|s| format!("teleassist/fl/console/{user}/s{s}/request")).collect();
    let session = raw_client(endpoint);
    let messages: Vec<Vec<u8>> = vec![
        b"\"Heartbeat\"".to_vec(),
        b"{\"Lease\":\"Take\"}".to_vec(),
        b"{not json at all".repeat(20),
        vec![b'x'; 10 * 1024],
    ];
    std::thread::spawn(move || {
        let mut i = 0;
        while running.load(Ordering::Relaxed) {
            let key = keys[i % keys.len()].as_str();
            let _ = session.put(key, messages[i % messages.len()].clone()).wait();
            sent.fetch_add(1, Ordering::Relaxed);
            i += 1;
        }
    });
}

#[test]
fn two_flooding_sessions_blind_neither_the_operators_watch_nor_a_stop() {
    let dir = test_dir("flood");
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let node = serve(&dir, "node", &ep, "fl", &[]);
    let script = dir.join("stick.txt");
    std::fs::write(&script, "TRADRO X A 00 V V 20\nMANCHE 1 0.3 T 60\n").unwrap();
    let mut run = teleassist();
    run.arg("run").arg(&script).args(["--connect", &ep, "--cell", "fl", "--user", "alice"]);
    let mut alice = start(run, &dir, "alice");
    let (mut watching, bob) = console(&ep, "fl", "bob", None).unwrap();
    assert!(
        wait_until(30.0, || watching.latest().tool_speed_m_s > 0.01),
        "the stick moves the arm: {}",
        alice.log_text()
    );
    let running = Arc::new(AtomicBool::new(true));
    let sent = Arc::new(AtomicU64::new(0));
    // One session flooding, and one flooding under 500 session names in turn.
    for (eve, sessions) in [("eve1", 1), ("eve2", 500)] {
        flood(&ep, eve, sessions, Arc::clone(&running), Arc::clone(&sent));
    }
    // Two seconds of flood: the operator keeps control.
    std::thread::sleep(Duration::from_secs(2));
    let flooded = sent.load(Ordering::Relaxed);
    println!("{flooded} messages flooded in 2 s");
    assert!(flooded > 1000, "the flood is a flood: {flooded}");
    assert!(!node.log_text().contains("lease lost"), "the flood cost the operator control");
    assert!(bob.status().lease.holder.is_some_and(|h| h.user == "alice"));
    // Killed: the protective stop within 200 ms of her last word, and a little (loose).
    alice.kill();
    assert!(
        wait_until(3.0, || lease_lost_times(&node.log_text()).is_some()),
        "{}",
        node.log_text()
    );
    let (heard, asked, line) = lease_lost_times(&node.log_text()).unwrap();
    println!("silence to stop under flood: {:.1} ms", (asked - heard) * 1e3);
    // Not before 200 ms (to the execution period the log's clock is read to), nor long after.
    assert!(asked - heard >= 0.2 - 0.005 && asked - heard < 0.3, "{line}");
    // An observer's STOP, taken within a tenth of a second under the flood.
    let before = watching.latest().stop_epoch;
    let t = Instant::now();
    let _ = watching.stop();
    assert!(wait_until(2.0, || watching.latest().stop_epoch > before), "the STOP was lost");
    let taken = t.elapsed();
    println!("STOP to taken under flood: {:.1} ms", taken.as_secs_f64() * 1e3);
    assert!(taken < Duration::from_millis(100), "{taken:?}");
    running.store(false, Ordering::Relaxed);
    assert!(node.log_text().contains("serving cell"));
}
