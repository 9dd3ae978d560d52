//! Nobody else gets in (SPEC §8.1, README "Two machines"): a cell's security made by
//! `teleassist cell-keys` in the test's own folder (no key is committed), a node serving the
//! demonstration cell with it. The operator with her certificate and password drives the arm;
//! an observer with his sees it and may STOP it, but his other requests never reach the node,
//! not even on the operator's keys; a wrong password, a certificate of another authority, no
//! credentials at all, and plain TCP are refused at the door. And a node told to listen beyond
//! this machine without any of that refuses to start, unless told `--insecure`, which every
//! console then shows.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::path::{Path, PathBuf};

use teleassist::control::runtime::{ControllerPort, Request};
use teleassist_node::LeaseAsk;
use teleassist_tests::network_support::{
    KeepAlive, console, console_now, free_port, start, teleassist, test_dir, wait_until,
};

fn demo_cell() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/demo_cell.json")
}

/// `teleassist cell-keys` into `dir/folder` for users alice (operator) and bob (observer).
fn cell_keys(dir: &Path, folder: &str, port: u16) {
    let out = teleassist()
        .args(["cell-keys", folder, "--node", "127.0.0.1", "--users", "alice,bob"])
        .args(["--operators", "alice", "--cell", "rv80", "--port", &port.to_string()])
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(out.status.success(), "cell-keys: {}", String::from_utf8_lossy(&out.stderr));
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(said.contains("teleassist serve --zenoh"), "{said}");
}

/// A console configuration like `user`'s, its password, certificate or authority changed.
fn altered(dir: &Path, name: &str, from: &str, edit: impl Fn(String) -> String) -> PathBuf {
    let text = std::fs::read_to_string(dir.join(from)).unwrap();
    let folder = dir.join(from).parent().unwrap().to_path_buf();
    let path = folder.join(format!("{name}.json5"));
    std::fs::write(&path, edit(text)).unwrap();
    path
}

#[cfg(unix)]
fn mode(path: &Path) -> u32 {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(path).unwrap().permissions().mode() & 0o777
}

#[test]
fn only_the_authenticated_operator_moves_the_arm_the_observer_stops_it_and_strangers_get_nothing() {
    let dir = test_dir("security");
    let port = free_port();
    cell_keys(&dir, "keys", port);
    cell_keys(&dir, "other", port);
    #[cfg(unix)]
    for private in [
        "keys/authority/ca-key.pem",
        "keys/passwords.txt",
        "keys/alice/alice-key.pem",
        "keys/alice/console.json5",
    ] {
        assert_eq!(mode(&dir.join(private)), 0o600, "{private} is its owner's alone");
    }
    let ep = format!("tls/127.0.0.1:{port}");
    let mut serve = teleassist();
    serve.args(["serve", "--zenoh", "keys/node.json5", "--listen", &ep, "--operators", "alice"]);
    serve.arg("--memory").arg(demo_cell()).current_dir(&dir);
    let node = start(serve, &dir, "node");
    assert!(wait_until(30.0, || node.log_text().contains("serving cell")), "{}", node.log_text());

    // The operator: her certificate and password; she takes control and moves the arm.
    let alice = dir.join("keys/alice/console.json5");
    let (mut port_a, link_a) = console(&ep, "rv80", "alice", Some(&alice)).expect("alice gets in");
    let _alive = KeepAlive::new(&link_a);
    assert!(wait_until(5.0, || link_a.status().states > 0), "alice sees the node");
    assert!(!link_a.status().insecure);
    link_a.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link_a.status().holds()), "alice takes control");
    let goal = port_a.latest().joints.map(|v| v + 0.1);
    let motion =
        teleassist::control::runtime::Motion::Joints(teleassist::control::strategy::JointGoal {
            q: goal,
            speed_fraction: 0.5,
        });
    port_a.send(Request::Motion { id: 1, motion }).unwrap();
    assert!(
        wait_until(10.0, || (port_a.latest().joints[0] - goal[0]).abs() < 1e-3),
        "alice's motion runs"
    );

    // The observer sees the arm, but nothing he puts on the request keys reaches the node, not
    // even as alice: neither a take-over nor a STOP on her keys.
    let bob = dir.join("keys/bob/console.json5");
    let (mut port_b, link_b) = console(&ep, "rv80", "bob", Some(&bob)).expect("bob gets in");
    assert!(wait_until(5.0, || link_b.status().states > 0), "bob sees the node");
    link_b.ask(LeaseAsk::TakeOver).unwrap();
    let (mut forged, link_f) = console(&ep, "rv80", "alice", Some(&bob)).expect("bob again");
    assert!(wait_until(5.0, || link_f.status().states > 0));
    let _ = forged.stop();
    link_f.ask(LeaseAsk::HandBack).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(600));
    let status = link_a.status();
    assert!(status.holds(), "alice still holds control: {:?}", status.lease);
    assert!(!port_a.latest().stopped, "bob's stop on alice's key never reached the node");
    assert!(!node.log_text().contains("bob (session"), "{}", node.log_text());
    // His own STOP, on his own STOP key: every known user may stop the arm.
    let epoch = port_a.latest().stop_epoch;
    let _ = port_b.stop();
    assert!(wait_until(2.0, || port_a.latest().stopped), "bob's STOP stops the arm");
    assert!(port_a.latest().stop_epoch > epoch);
    assert!(link_a.status().holds(), "and alice keeps control");

    // Strangers: a wrong password, another authority's certificate, nothing, plain TCP.
    let wrong = altered(&dir, "wrong", "keys/alice/console.json5", |t| {
        let at = t.find("password: \"").unwrap() + "password: \"".len();
        format!("{}guess{}", &t[..at], &t[at + 24..])
    });
    let other_ca = dir.join("other/alice/ca.pem").display().to_string();
    let other_cert = dir.join("other/alice/alice.pem").display().to_string();
    let other_key = dir.join("other/alice/alice-key.pem").display().to_string();
    // The node's side of the certificates: the console trusts the right authority, but shows
    // another's certificate, or none.
    let other = altered(&dir, "other", "keys/alice/console.json5", |t| {
        t.replace("\"alice.pem\"", &format!("\"{other_cert}\""))
            .replace("\"alice-key.pem\"", &format!("\"{other_key}\""))
    });
    let none = altered(&dir, "none", "keys/alice/console.json5", |t| {
        t.lines()
            .filter(|l| !l.contains("connect_certificate") && !l.contains("connect_private_key"))
            .collect::<Vec<_>>()
            .join("\n")
    });
    // Another authority altogether: the console does not trust the node.
    let stranger = altered(&dir, "stranger", "keys/alice/console.json5", |t| {
        t.replace("\"ca.pem\"", &format!("\"{other_ca}\""))
    });
    // A real certificate with another user's name and password: the subject is both.
    let bob_text = std::fs::read_to_string(&bob).unwrap();
    let bob_auth = bob_text.lines().find(|l| l.contains("usrpwd")).unwrap().to_owned();
    let mixed = altered(&dir, "mixed", "keys/alice/console.json5", |t| {
        t.lines()
            .map(|l| if l.contains("usrpwd") { bob_auth.clone() } else { l.to_owned() })
            .collect::<Vec<_>>()
            .join("\n")
    });
    for (what, config, endpoint) in [
        ("a wrong password", Some(wrong), ep.clone()),
        ("another authority's client certificate", Some(other), ep.clone()),
        ("no client certificate", Some(none), ep.clone()),
        ("another authority altogether", Some(stranger), ep.clone()),
        ("alice's certificate with bob's user and password", Some(mixed), ep.clone()),
        ("no credentials", None, ep.clone()),
        ("plain TCP", None, format!("tcp/127.0.0.1:{port}")),
    ] {
        let rv80 = teleassist::robot::ArmModel::rv80().unwrap();
        let refused = match console_now(&rv80, &endpoint, "rv80", "alice", config.as_deref()) {
            Err(_) => true,
            Ok((_, link)) => !wait_until(2.0, || link.status().states > 0),
        };
        assert!(refused, "{what} is refused");
    }
    assert!(link_a.status().holds(), "and alice holds on");
}

#[test]
fn a_node_open_beyond_this_machine_without_security_refuses_to_start_unless_told_insecure() {
    let dir = test_dir("exposed");
    let port = free_port();
    let ep = format!("tcp/0.0.0.0:{port}");
    let out = teleassist().args(["serve", "--listen", &ep, "--for", "5"]).output().unwrap();
    assert!(!out.status.success(), "it started");
    let said = String::from_utf8_lossy(&out.stderr);
    assert!(said.contains("without authentication and access control"), "{said}");
    assert!(said.contains("cell-keys"), "it says how to secure it: {said}");
    // With --insecure it serves, says so on its log, and every console sees it in the state.
    let mut serve = teleassist();
    serve.args(["serve", "--listen", &ep, "--insecure", "--cell", "open"]);
    let node = start(serve, &dir, "node");
    assert!(wait_until(30.0, || node.log_text().contains("serving cell")), "{}", node.log_text());
    assert!(node.log_text().contains("INSECURE"), "{}", node.log_text());
    let local = format!("tcp/127.0.0.1:{port}");
    let (_port, link) = console(&local, "open", "anyone", None).unwrap();
    assert!(wait_until(5.0, || link.status().states > 0));
    assert!(link.status().insecure, "the console is told");
}
