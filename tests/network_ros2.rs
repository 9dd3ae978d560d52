//! ROS 2 sees the arm (SPEC §8, NOTES-ROS2.md): a Zenoh session of the test's own, as an
//! rmw_zenoh node would be, finds the node's liveliness tokens for `joint_states` and
//! `robot_description`, receives `sensor_msgs/msg/JointState` samples on rmw_zenoh's key with
//! its attachment, decodes them with a CDR implementation that is not ours (RustDDS's
//! `cdr-encoding`) and finds the joints the node's own state gives; and gets the URDF when
//! it asks, as a late joiner of a transient-local topic does.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::time::Duration;

use teleassist::control::runtime::{ControllerPort, Motion, Request};
use teleassist::control::strategy::JointGoal;
use teleassist_node::LeaseAsk;
use teleassist_node::ros2::{JOINT_STATE_TYPE, STRING_TYPE, topic_key};
use teleassist_tests::network_support::{
    KeepAlive, console, free_port, serve, test_dir, wait_until,
};
use zenoh::Wait as _;

/// `sensor_msgs/msg/JointState` as serde sees it.
#[derive(Debug, serde::Deserialize)]
struct JointState {
    _sec: i32,
    _nanosec: u32,
    _frame_id: String,
    name: Vec<String>,
    position: Vec<f64>,
    _velocity: Vec<f64>,
    _effort: Vec<f64>,
}

/// A Zenoh session of the test's own, as an rmw_zenoh node's, on the node at `ep`.
fn ros_client(ep: &str) -> zenoh::Session {
    let mut config = zenoh::Config::default();
    config.insert_json5("mode", "\"client\"").unwrap();
    config.insert_json5("connect/endpoints", &format!("[\"{ep}\"]")).unwrap();
    config.insert_json5("scouting/multicast/enabled", "false").unwrap();
    zenoh::open(config).wait().unwrap()
}

/// The URDF on `robot_description` in ROS domain `domain`, asked for as a late joiner does.
fn description(ros: &zenoh::Session, domain: u32) -> String {
    let key = topic_key(domain, "robot_description", STRING_TYPE);
    let replies = ros.get(key.as_str()).timeout(Duration::from_secs(3)).wait().unwrap();
    let reply = replies.recv().expect("the URDF is answered");
    let bytes = reply.result().unwrap().payload().to_bytes().to_vec();
    cdr_encoding::from_bytes::<String, byteorder::LittleEndian>(&bytes[4..]).unwrap().0
}

#[test]
fn joint_states_and_the_urdf_reach_a_ros2_subscriber_as_rmw_zenoh_publishes_them() {
    let dir = test_dir("ros2");
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let _node = serve(&dir, "node", &ep, "ros", &["--ros-domain", "7"]);
    let ros = ros_client(&ep);

    // Discovery: the node's and its publishers' tokens, as `ros2 topic list` reads them.
    let tokens: Vec<String> = ros
        .liveliness()
        .get("@ros2_lv/7/**")
        .timeout(Duration::from_secs(3))
        .wait()
        .unwrap()
        .iter()
        .filter_map(|r| r.result().ok().map(|s| s.key_expr().as_str().to_owned()))
        .collect();
    assert!(tokens.iter().any(|t| t.contains("/NN/%/%/teleassist_ros")), "{tokens:?}");
    assert!(
        tokens.iter().any(|t| t.contains("/MP/")
            && t.contains("%joint_states/sensor_msgs::msg::dds_::JointState_/RIHS01_")),
        "{tokens:?}"
    );
    assert!(tokens.iter().any(|t| t.contains("%robot_description/std_msgs::msg::dds_::String_/")));

    let joint_key = topic_key(7, "joint_states", JOINT_STATE_TYPE);
    let subscriber = ros.declare_subscriber(joint_key.as_str()).wait().unwrap();

    // Move the arm so that the joints are not the home pose's.
    let (mut port, link) = console(&ep, "ros", "alice", None).unwrap();
    let _alive = KeepAlive::new(&link);
    assert!(wait_until(5.0, || link.status().states > 0));
    link.ask(LeaseAsk::Take).unwrap();
    assert!(wait_until(5.0, || link.status().holds()));
    let goal = port.latest().joints.map(|v| v + 0.1);
    port.send(Request::Motion {
        id: 1,
        motion: Motion::Joints(JointGoal { q: goal, speed_fraction: 0.5 }),
    })
    .unwrap();
    assert!(
        wait_until(10.0, || (port.latest().joints[0] - goal[0]).abs() < 1e-3),
        "the motion ends"
    );
    std::thread::sleep(Duration::from_millis(200));

    let mut last = None;
    let mut sequences = Vec::new();
    while let Ok(Some(sample)) = subscriber.try_recv() {
        let attachment = sample.attachment().expect("rmw_zenoh's attachment").to_bytes().to_vec();
        assert_eq!(attachment.len(), 33, "sequence, time, GID length and GID");
        assert_eq!(attachment[16], 16);
        sequences.push(i64::from_le_bytes(attachment[..8].try_into().unwrap()));
        last = Some(sample.payload().to_bytes().to_vec());
    }
    assert!(sequences.len() > 5, "samples at the state rate: {}", sequences.len());
    assert!(sequences.windows(2).all(|w| w[1] == w[0] + 1), "numbered in order: {sequences:?}");
    let bytes = last.unwrap();
    assert_eq!(&bytes[..4], &[0, 1, 0, 0], "little-endian CDR");
    let (state, _) =
        cdr_encoding::from_bytes::<JointState, byteorder::LittleEndian>(&bytes[4..]).unwrap();
    assert_eq!(state.name, (1..=6).map(|i| format!("joint_{i}")).collect::<Vec<_>>());
    let node_joints = port.latest().joints;
    for (got, want) in state.position.iter().zip(node_joints.iter()) {
        assert!(
            (got - want).abs() < 1e-3,
            "{:?} against the node's {node_joints:?}",
            state.position
        );
    }

    // The URDF, asked for late.
    let urdf = description(&ros, 7);
    assert!(
        urdf.contains("<robot") && urdf.contains("joint_6"),
        "{}",
        &urdf[..urdf.len().min(200)]
    );
}

#[test]
fn a_node_on_an_arm_of_its_own_publishes_its_urdf_as_given_and_its_joints_names() {
    // The KUKA KR 16-2 as ROS-Industrial publishes it (fetched by `.ci/arms`).
    let file = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/arms/rtbdata/xacro/kuka_description/kuka_kr16/urdf/kr16_2.urdf");
    let given = std::fs::read_to_string(&file)
        .unwrap_or_else(|e| panic!("{}: {e} (fetched by `bash .ci/arms`)", file.display()));
    let dir = test_dir("ros2-kr16");
    let ep = format!("tcp/127.0.0.1:{}", free_port());
    let robot = file.to_str().unwrap();
    let _node = serve(&dir, "node", &ep, "kr16", &["--ros-domain", "8", "--robot", robot]);
    let ros = ros_client(&ep);

    let urdf = description(&ros, 8);
    assert_eq!(urdf, given, "the URDF as given, not one generated from it");

    let joint_key = topic_key(8, "joint_states", JOINT_STATE_TYPE);
    let subscriber = ros.declare_subscriber(joint_key.as_str()).wait().unwrap();
    let sample = subscriber.recv_timeout(Duration::from_secs(3)).unwrap().expect("a joint state");
    let bytes = sample.payload().to_bytes().to_vec();
    let (state, _) =
        cdr_encoding::from_bytes::<JointState, byteorder::LittleEndian>(&bytes[4..]).unwrap();
    assert_eq!(state.name, (1..=6).map(|i| format!("joint_a{i}")).collect::<Vec<_>>());
}
