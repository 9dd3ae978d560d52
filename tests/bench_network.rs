//! The network on loopback (`cargo bench -p teleassist-tests --bench network`): a node as its
//! own process and a console in this one, as in the tests. It measures the command-to-state
//! round trip (a request sent, until the state the console reads shows it: SetTool, and STOP),
//! Zenoh's own round trip (the link's ping), the state rate and the bytes a second the console
//! receives, and the node's CPU (user + system, from /proc) at idle and during a motion. Not
//! a test: it prints a table, for BENCHMARKS.md. Distributions, not means, so not criterion.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

use std::time::{Duration, Instant};

use teleassist::control::runtime::{ControllerPort, Motion, Request};
use teleassist::control::strategy::JointGoal;
use teleassist_node::LeaseAsk;
use teleassist_node::remote::RemoteLink;
use teleassist_tests::network_support::{
    KeepAlive, console, free_port, serve, test_dir, wait_until,
};

/// The node's CPU time so far, seconds (utime + stime of /proc/PID/stat, in clock ticks of
/// 1/100 s).
fn cpu_secs(pid: u32) -> f64 {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap();
    let after = &stat[stat.rfind(')').unwrap() + 2..];
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks: f64 = fields[11].parse::<f64>().unwrap() + fields[12].parse::<f64>().unwrap();
    ticks / 100.0
}

/// Over `secs`: the node's CPU share, states a second, bytes a second at the console.
fn window(pid: u32, link: &RemoteLink, secs: f64) -> (f64, f64, f64) {
    let (c0, s0, t0) = (cpu_secs(pid), link.status(), Instant::now());
    std::thread::sleep(Duration::from_secs_f64(secs));
    let (c1, s1, dt) = (cpu_secs(pid), link.status(), t0.elapsed().as_secs_f64());
    (
        (c1 - c0) / dt,
        (s1.states - s0.states) as f64 / dt,
        (s1.bytes_received - s0.bytes_received) as f64 / dt,
    )
}

/// Waits for `ready`, looking every 0.1 ms (the tests' helper looks every 5 ms).
fn until(mut ready: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(start.elapsed() < Duration::from_secs(2), "no answer within 2 s");
        std::thread::sleep(Duration::from_micros(100));
    }
}

fn percentiles(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    // The nearest rank below, in percent.
    let at = |percent: usize| v[(v.len() - 1) * percent / 100];
    (at(50), at(99), at(100))
}

fn main() {
    let dir = test_dir("bench");
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let node = serve(&dir, "node", &ep, "bench", &[]);
    let pid = node.child.id();
    let (mut port, link) = console(&ep, "bench", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    assert!(wait_until(5.0, || link.status().states > 0));
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()));
    std::thread::sleep(Duration::from_secs(1));
    let idle = window(pid, &link, 5.0);

    // SetTool: until the state shows the new tool point.
    let mut tool = Vec::new();
    for i in 0..300 {
        let point_in_ra = nalgebra::Vector3::new(0.0, 0.0, 0.25 + 1e-4 * f64::from(i % 50));
        let t = Instant::now();
        port.send(Request::SetTool { point_in_ra }).unwrap();
        until(|| (port.latest().tool_in_ra - point_in_ra).norm() < 1e-9);
        tool.push(t.elapsed().as_secs_f64() * 1e3);
        std::thread::sleep(Duration::from_millis(3));
    }
    // STOP: until the state says the stop is taken; REPRISE between.
    let mut stop = Vec::new();
    for _ in 0..100 {
        let t = Instant::now();
        let n = port.stop().unwrap();
        until(|| port.latest().stop_seq >= n);
        stop.push(t.elapsed().as_secs_f64() * 1e3);
        let epoch = port.latest().stop_epoch;
        port.send(Request::Resume { epoch }).unwrap();
        assert!(wait_until(2.0, || !port.latest().stopped));
    }
    let mut pings = Vec::new();
    for _ in 0..20 {
        std::thread::sleep(Duration::from_millis(510));
        if let Some(r) = link.status().round_trip_secs {
            pings.push(r * 1e3);
        }
    }
    // A long joint motion.
    let q = port.latest().joints;
    let goal = [q[0] + 2.0, q[1], q[2], q[3], q[4], q[5]];
    port.send(Request::Motion {
        id: 1,
        motion: Motion::Joints(JointGoal { q: goal.into(), speed_fraction: 0.1 }),
    })
    .unwrap();
    std::thread::sleep(Duration::from_millis(500));
    let moving = window(pid, &link, 5.0);
    assert!(port.latest().joint_rates.norm() > 1e-3, "the arm moved throughout");

    println!("| loopback, one console | p50 | p99 | max |");
    println!("|---|---|---|---|");
    for (name, v) in
        [("SetTool → state, ms", tool), ("STOP → state, ms", stop), ("Zenoh ping, ms", pings)]
    {
        let (p50, p99, max) = percentiles(v);
        println!("| {name} | {p50:.2} | {p99:.2} | {max:.2} |");
    }
    println!();
    println!("| window | node CPU | states/s at the console | bytes/s at the console |");
    println!("|---|---|---|---|");
    for (name, (cpu, rate, bytes)) in [("idle", idle), ("joint motion", moving)] {
        println!("| {name} | {:.1} % | {rate:.1} | {:.0} |", cpu * 100.0, bytes);
    }
}
