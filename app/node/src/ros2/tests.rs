//! The ROS 2 bytes decoded by a CDR implementation that is not ours (`cdr-encoding`, RustDDS's
//! serde CDR), and the key expressions and tokens against the examples seen on a real system.

use super::*;

/// `sensor_msgs/msg/JointState` as serde sees it, for the independent decoder.
#[derive(Debug, serde::Deserialize)]
struct Decoded {
    sec: i32,
    nanosec: u32,
    frame_id: String,
    name: Vec<String>,
    position: Vec<f64>,
    velocity: Vec<f64>,
    effort: Vec<f64>,
}

#[test]
fn joint_states_decode_with_another_cdr_implementation() {
    let state = JointState {
        stamp_ns: 1_765_800_000_123_456_789,
        frame_id: String::new(),
        name: (1..=6).map(|i| format!("joint_{i}")).collect(),
        position: vec![0.0, -0.25, 1.5, 3.1, -2.0, 0.125],
        velocity: vec![0.5, 0.0, 0.0, 0.0, 0.0, -0.5],
        effort: Vec::new(),
    };
    let bytes = joint_state_cdr(&state);
    assert_eq!(&bytes[..4], &[0, 1, 0, 0], "little-endian plain CDR");
    let (d, used) =
        cdr_encoding::from_bytes::<Decoded, byteorder::LittleEndian>(&bytes[4..]).unwrap();
    assert_eq!(used, bytes.len() - 4, "nothing left over");
    assert_eq!((d.sec, d.nanosec), (1_765_800_000, 123_456_789));
    assert_eq!(d.frame_id, "");
    assert_eq!(d.name, state.name);
    assert_eq!(d.position, state.position);
    assert_eq!(d.velocity, state.velocity);
    assert!(d.effort.is_empty());
}

#[test]
fn a_string_decodes_too() {
    let urdf = "<robot name=\"rv80\"><link name=\"base_link\"/></robot>";
    let bytes = string_cdr(urdf);
    let (d, _) = cdr_encoding::from_bytes::<String, byteorder::LittleEndian>(&bytes[4..]).unwrap();
    assert_eq!(d, urdf);
}

#[test]
fn keys_and_tokens_are_shaped_as_rmw_zenoh_writes_them() {
    assert_eq!(
        topic_key(0, "/joint_states", JOINT_STATE_TYPE),
        "0/joint_states/sensor_msgs::msg::dds_::JointState_/RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e"
    );
    let node = RosNode {
        domain: 0,
        zid: "aabbccdd".into(),
        nid: 0,
        namespace: "/".into(),
        name: "teleassist".into(),
    };
    assert_eq!(node.node_token(), "@ros2_lv/0/aabbccdd/0/0/NN/%/%/teleassist");
    assert_eq!(
        node.publisher_token(11, "joint_states", JOINT_STATE_TYPE, DEFAULT_QOS),
        "@ros2_lv/0/aabbccdd/0/11/MP/%/%/teleassist/%joint_states/sensor_msgs::msg::dds_::JointState_/RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e/::,10:,:,:,,"
    );
    assert_eq!(mangle("/cell/a"), "%cell%a");
    let a = attachment(7, -1, &[9; 16]);
    assert_eq!(a.len(), 33);
    assert_eq!(&a[..8], &7i64.to_le_bytes());
    assert_eq!(a[16], 16);
}
