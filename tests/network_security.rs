//! Nobody else gets in (SPEC §8, README "Two machines"): a node configured as
//! `assets/zenoh/node.json5` says, with certificates made by `assets/zenoh/make-certs.sh` in
//! the test's own folder (no key is committed). The operator with her certificate and
//! password drives the arm; an observer with his sees it but his requests never reach the
//! node, not even on the operator's key; a wrong password, a certificate of another authority,
//! no credentials at all, and plain TCP are refused at the door.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::path::{Path, PathBuf};
use std::process::Command;

use teleassist::control::runtime::{ControllerPort, Request};
use teleassist_node::LeaseAsk;
use teleassist_tests::network_support::{
    KeepAlive, console, free_port, start, teleassist, test_dir, wait_until,
};

fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../assets/zenoh")
}

fn make_certs(dir: &Path, folder: &str, users: &[&str]) {
    let status = Command::new("sh")
        .arg(assets().join("make-certs.sh"))
        .args([folder, "127.0.0.1"])
        .args(users)
        .current_dir(dir)
        .status()
        .expect("sh and openssl");
    assert!(status.success(), "make-certs.sh");
}

/// A console configuration from the shipped template, for `user` with `password`, using the
/// certificates in `certs`.
fn console_config(dir: &Path, name: &str, user: &str, password: &str, certs: &str) -> PathBuf {
    console_config_from(dir, name, (user, password), (certs, certs, user))
}

/// The same, trusting the authority in `ca` and showing `cert_user`'s certificate from `certs`
/// (an empty `cert_user`: no certificate at all).
fn console_config_from(
    dir: &Path,
    name: &str,
    (user, password): (&str, &str),
    (ca, certs, cert_user): (&str, &str, &str),
) -> PathBuf {
    let template = std::fs::read_to_string(assets().join("console.json5")).unwrap();
    let d = dir.display();
    let mut text = template
        .replace("certs/ca.pem", &format!("{d}/{ca}/ca.pem"))
        .replace("certs/alice", &format!("{d}/{certs}/{cert_user}"))
        .replace("user: \"alice\"", &format!("user: \"{user}\""))
        .replace("CHANGE-ME", password);
    if cert_user.is_empty() {
        text = text
            .lines()
            .filter(|l| !l.contains("connect_certificate") && !l.contains("connect_private_key"))
            .collect::<Vec<_>>()
            .join("\n");
    }
    let path = dir.join(format!("{name}.json5"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn only_the_authenticated_operator_moves_the_arm_and_strangers_get_nothing() {
    let dir = test_dir("security");
    make_certs(&dir, "certs", &["alice", "bob"]);
    make_certs(&dir, "other", &["alice"]);
    std::fs::write(dir.join("passwords.txt"), "alice:pa55-alice\nbob:pa55-bob\n").unwrap();
    let port = free_port();
    let ep = format!("tls/127.0.0.1:{port}");
    let node_config = std::fs::read_to_string(assets().join("node.json5"))
        .unwrap()
        .replace("tls/0.0.0.0:7447", &ep);
    std::fs::write(dir.join("node.json5"), node_config).unwrap();
    let mut serve = teleassist();
    serve.args(["serve", "--zenoh", "node.json5", "--listen", &ep]).current_dir(&dir);
    let node = start(serve, &dir, "node");
    assert!(wait_until(30.0, || node.log_text().contains("serving cell")), "{}", node.log_text());

    // The operator: her certificate and password; she takes control and moves the arm.
    let alice = console_config(&dir, "alice", "alice", "pa55-alice", "certs");
    let (mut port_a, link_a) = console(&ep, "rv80", "alice", Some(&alice)).expect("alice gets in");
    let _alive = KeepAlive::new(&link_a);
    assert!(wait_until(5.0, || link_a.status().states > 0), "alice sees the node");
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

    // The observer sees the arm, but nothing he puts reaches the node: not a request of his
    // own, not one on alice's key.
    let bob = console_config(&dir, "bob", "bob", "pa55-bob", "certs");
    let (_port_b, link_b) = console(&ep, "rv80", "bob", Some(&bob)).expect("bob gets in");
    assert!(wait_until(5.0, || link_b.status().states > 0), "bob sees the node");
    link_b.ask(LeaseAsk::TakeOver).unwrap();
    let (mut forged, link_f) = console(&ep, "rv80", "alice", Some(&bob)).expect("bob again");
    assert!(wait_until(5.0, || link_f.status().states > 0));
    forged.stop().unwrap();
    link_f.ask(LeaseAsk::HandBack).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(600));
    let status = link_a.status();
    assert!(status.holds(), "alice still holds control: {:?}", status.lease);
    assert!(!port_a.latest().stopped, "bob's stop on alice's key never reached the node");
    assert!(!node.log_text().contains("bob holds"), "{}", node.log_text());

    // Strangers: a wrong password, another authority's certificate, nothing, plain TCP.
    let wrong = console_config(&dir, "wrong", "alice", "guess", "certs");
    // The node's side of the certificates: the console trusts the right authority, but shows
    // another's certificate, or none.
    let other =
        console_config_from(&dir, "other", ("alice", "pa55-alice"), ("certs", "other", "alice"));
    let none = console_config_from(&dir, "none", ("alice", "pa55-alice"), ("certs", "certs", ""));
    // A real certificate with another user's name and password: the subject is both.
    let mixed =
        console_config_from(&dir, "mixed", ("bob", "pa55-bob"), ("certs", "certs", "alice"));
    for (what, config, endpoint) in [
        ("a wrong password", Some(wrong), ep.clone()),
        ("another authority's client certificate", Some(other), ep.clone()),
        ("no client certificate", Some(none), ep.clone()),
        ("alice's certificate with bob's user and password", Some(mixed), ep.clone()),
        ("no credentials", None, ep.clone()),
        ("plain TCP", None, format!("tcp/127.0.0.1:{port}")),
    ] {
        let refused = match console(&endpoint, "rv80", "alice", config.as_deref()) {
            Err(_) => true,
            Ok((_, link)) => !wait_until(2.0, || link.status().states > 0),
        };
        assert!(refused, "{what} is refused");
    }
    assert!(link_a.status().holds(), "and alice drives on");
}
