//! A node under flood (`cargo bench -p teleassist-tests --bench flood`): STOP to taken and the
//! operator's silence to the protective stop, with and without two sessions flooding the node
//! with everything they may put. Every party is a bare Zenoh client speaking the wire's JSON, so
//! that the same bench runs against another build of the node: `FLOOD_NODE=path/to/teleassist`
//! (issue 12's node, whose keys have no session and whose STOP shares the request key, is told
//! apart by its `serve --help`). Not a test: it prints a table, for BENCHMARKS.md.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark: failures abort it

use std::path::PathBuf;
use std::process::Command;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use teleassist_tests::network_support::{free_port, raw_client, start, teleassist, test_dir};
use zenoh::Wait as _;

/// Which keys the node speaks.
#[derive(Clone, Copy, PartialEq)]
enum Keys {
    /// Issue 12's: `console/<user>/request`, the STOP on it.
    Old,
    /// Issue 22's: `console/<user>/<session>/request` and `…/stop`.
    New,
}

impl Keys {
    fn request(self, user: &str) -> String {
        match self {
            Self::Old => format!("teleassist/fl/console/{user}/request"),
            Self::New => format!("teleassist/fl/console/{user}/s1/request"),
        }
    }
    fn stop(self, user: &str) -> String {
        match self {
            Self::Old => self.request(user),
            Self::New => format!("teleassist/fl/console/{user}/s1/stop"),
        }
    }
    fn resume(self, state: &State) -> String {
        match self {
            Self::Old => format!(
                "{{\"Controller\":{{\"Request\":{{\"Resume\":{{\"after_stop\":{}}}}}}}}}",
                state.stop_seq
            ),
            Self::New => format!(
                "{{\"Controller\":{{\"Request\":{{\"Resume\":{{\"epoch\":{}}}}}}}}}",
                state.stop_epoch
            ),
        }
    }
}

/// What the bench reads of the node's state.
#[derive(Clone, Copy, Default)]
struct State {
    stop_seq: u64,
    stop_epoch: u64,
    stopped: bool,
    held: bool,
    moving: bool,
    states: u64,
}

const STOP: &str = "{\"Controller\":{\"Stop\":{\"seq\":1}}}";
const HEARTBEAT: &str = "\"Heartbeat\"";
const TAKE: &str = "{\"Lease\":\"Take\"}";

fn motion(id: u64, q0: f64) -> String {
    format!(
        "{{\"Controller\":{{\"Request\":{{\"Motion\":{{\"id\":{id},\"motion\":{{\"Joints\":{{\"q\":[{q0},0.0,0.0,0.0,1.5707963267948966,0.0],\"speed_fraction\":0.2}}}}}}}}}}}}"
    )
}

fn percentiles(mut v: Vec<f64>) -> (f64, f64, f64) {
    v.sort_by(f64::total_cmp);
    let at = |percent: usize| v[(v.len() - 1) * percent / 100];
    (at(50), at(99), at(100))
}

fn wait(state: &Mutex<State>, secs: f64, ready: impl Fn(&State) -> bool) -> Option<Instant> {
    let start = Instant::now();
    while start.elapsed().as_secs_f64() < secs {
        if ready(&state.lock().unwrap()) {
            return Some(Instant::now());
        }
        std::thread::sleep(Duration::from_micros(200));
    }
    None
}

/// A bare client reading the node's state into `state`.
fn watch_state(
    ep: &str,
    state: &Arc<Mutex<State>>,
) -> (zenoh::Session, zenoh::pubsub::Subscriber<()>) {
    let watcher = raw_client(ep);
    let seen = Arc::clone(state);
    let sub = watcher
        .declare_subscriber("teleassist/fl/node/state")
        .callback(move |sample| {
            let Ok(text) = sample.payload().try_to_string() else { return };
            let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else { return };
            let s = &v["State"]["snapshot"];
            let holder = &v["State"]["lease"]["holder"];
            let mut st = seen.lock().unwrap();
            st.stop_seq = s["stop_seq"].as_u64().unwrap_or(0);
            st.stop_epoch = s["stop_epoch"].as_u64().unwrap_or(0);
            st.stopped = s["stopped"].as_bool().unwrap_or(false);
            st.moving = s["tool_speed_m_s"].as_f64().unwrap_or(0.0) > 0.01;
            st.held = holder.is_object() || holder.is_string();
            st.states += 1;
        })
        .wait()
        .unwrap();
    (watcher, sub)
}

/// A session of its own flooding `key` with what a session may put, until `running` ends.
fn flood(ep: &str, key: String, running: &Arc<AtomicBool>, flooded: &Arc<AtomicU64>) {
    let session = raw_client(ep);
    let (running, flooded) = (Arc::clone(running), Arc::clone(flooded));
    std::thread::spawn(move || {
        // No question about the lease: a flooder that asks takes control whenever the
        // operator's lease is lost between rounds (the test asks; here it would end the bench).
        let messages: Vec<Vec<u8>> = vec![
            HEARTBEAT.as_bytes().to_vec(),
            b"{not json at all".repeat(20),
            vec![b'x'; 10 * 1024],
        ];
        let mut i = 0;
        while running.load(Ordering::Relaxed) {
            let _ = session.put(key.as_str(), messages[i % messages.len()].clone()).wait();
            flooded.fetch_add(1, Ordering::Relaxed);
            i += 1;
        }
    });
}

/// One node, `rounds` of each measurement, `flooders` sessions flooding meanwhile.
fn measure(node_bin: &PathBuf, keys: Keys, flooders: usize, rounds: usize) -> (Vec<f64>, Vec<f64>) {
    let dir = test_dir(&format!("bench-flood-{flooders}"));
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let mut serve = Command::new(node_bin);
    serve.args(["serve", "--listen", &ep, "--cell", "fl"]);
    let node = start(serve, &dir, "node");
    let started = Instant::now();
    while !node.log_text().contains("serving cell") {
        assert!(started.elapsed() < Duration::from_secs(30), "{}", node.log_text());
        std::thread::sleep(Duration::from_millis(20));
    }
    let state = Arc::new(Mutex::new(State::default()));
    let (_watcher, _sub) = watch_state(&ep, &state);
    assert!(wait(&state, 10.0, |s| s.states > 0).is_some(), "no state");
    let running = Arc::new(AtomicBool::new(true));
    let flooded = Arc::new(AtomicU64::new(0));
    for f in 0..flooders {
        flood(&ep, keys.request(&format!("eve{f}")), &running, &flooded);
    }
    let operator = raw_client(&ep);
    let observer = raw_client(&ep);
    let (op_key, bob_stop) = (keys.request("alice"), keys.stop("bob"));
    let beating = Arc::new(AtomicBool::new(false));
    let last_beat = Arc::new(Mutex::new(Instant::now()));
    {
        let (session, key) = (raw_client(&ep), op_key.clone());
        let (beating, last_beat, running) =
            (Arc::clone(&beating), Arc::clone(&last_beat), Arc::clone(&running));
        std::thread::spawn(move || {
            while running.load(Ordering::Relaxed) {
                if beating.load(Ordering::SeqCst) {
                    let _ = session.put(key.as_str(), HEARTBEAT).wait();
                    *last_beat.lock().unwrap() = Instant::now();
                }
                std::thread::sleep(Duration::from_millis(25));
            }
        });
    }
    let put = |session: &zenoh::Session, key: &str, text: &str| {
        session.put(key, text.to_owned()).wait().unwrap();
    };
    let (mut stops, mut silences) = (Vec::new(), Vec::new());
    for round in 0..rounds {
        // The operator takes control, resumes, and moves.
        beating.store(true, Ordering::SeqCst);
        put(&operator, &op_key, TAKE);
        assert!(wait(&state, 5.0, |s| s.held).is_some(), "control not taken");
        let now = *state.lock().unwrap();
        put(&operator, &op_key, &keys.resume(&now));
        assert!(wait(&state, 5.0, |s| !s.stopped).is_some(), "not resumed");
        let q0 = if round % 2 == 0 { 1.5 } else { -1.5 };
        put(&operator, &op_key, &motion(round as u64 + 1, q0));
        assert!(wait(&state, 5.0, |s| s.moving).is_some(), "not moving");
        // An observer's STOP: until the state says it is taken.
        let before = state.lock().unwrap().stop_seq;
        let t = Instant::now();
        put(&observer, &bob_stop, STOP);
        let taken = wait(&state, 5.0, |s| s.stop_seq > before).expect("the STOP was lost");
        stops.push(taken.duration_since(t).as_secs_f64() * 1e3);
        // Resume, move again, then the operator falls silent: until the stop.
        let now = *state.lock().unwrap();
        put(&operator, &op_key, &keys.resume(&now));
        assert!(wait(&state, 5.0, |s| !s.stopped).is_some(), "not resumed");
        put(&operator, &op_key, &motion(round as u64 + 100, -q0));
        assert!(wait(&state, 5.0, |s| s.moving).is_some(), "not moving");
        beating.store(false, Ordering::SeqCst);
        std::thread::sleep(Duration::from_millis(30));
        let last = *last_beat.lock().unwrap();
        let stopped = wait(&state, 5.0, |s| s.stopped && !s.held).expect("never stopped");
        silences.push(stopped.duration_since(last).as_secs_f64() * 1e3);
    }
    running.store(false, Ordering::Relaxed);
    println!("  ({} flooders: {} messages flooded)", flooders, flooded.load(Ordering::Relaxed));
    (stops, silences)
}

fn main() {
    let node_bin = std::env::var_os("FLOOD_NODE")
        .map_or_else(|| PathBuf::from(teleassist().get_program()), PathBuf::from);
    let help = Command::new(&node_bin).args(["serve", "--help"]).output().unwrap();
    let keys = if String::from_utf8_lossy(&help.stdout).contains("--insecure") {
        Keys::New
    } else {
        Keys::Old
    };
    let rounds: usize =
        std::env::var("FLOOD_ROUNDS").ok().and_then(|r| r.parse().ok()).unwrap_or(20);
    println!(
        "node {} ({} keys), {rounds} rounds",
        node_bin.display(),
        if keys == Keys::New { "issue 22's" } else { "issue 12's" }
    );
    println!(
        "| flood | STOP → taken p50 / p99 / max, ms | silence → stop state p50 / p99 / max, ms |"
    );
    println!("|---|---|---|");
    for flooders in [0, 2] {
        let (stops, silences) = measure(&node_bin, keys, flooders, rounds);
        let (a, b, c) = percentiles(stops);
        let (d, e, f) = percentiles(silences);
        println!("| {flooders} sessions | {a:.1} / {b:.1} / {c:.1} | {d:.1} / {e:.1} / {f:.1} |");
    }
}
