//! The arm as ROS 2 sees it over Zenoh, as rmw_zenoh publishes (`../shared/NOTES-ROS2.md`):
//! a node `teleassist_<cell>` with its liveliness token, `sensor_msgs/msg/JointState` on
//! `joint_states` at the node's state rate, and the URDF as `std_msgs/msg/String` on
//! `robot_description` (transient local: put once, and answered to whoever asks later, as a
//! publication cache would). Every sample carries rmw_zenoh's attachment. The bytes are
//! [`crate::ros2`]'s.

use teleassist_core::control::runtime::Snapshot;
use zenoh::Wait as _;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Publisher;
use zenoh::qos::CongestionControl;
use zenoh::query::Queryable;

use crate::ros2::{
    DEFAULT_QOS, JOINT_STATE_TYPE, JointState, RosNode, STRING_TYPE, attachment, joint_state_cdr,
    string_cdr, topic_key,
};

/// The QoS chunk of `robot_description`: reliable, transient local, keep last 1.
pub const LATCHED_QOS: &str = ":1:,1:,:,:,,";

/// What the node declared for ROS 2.
pub struct Ros2Publisher {
    joint_states: Publisher<'static>,
    /// The arm's joint names, in its order.
    joint_names: [String; 6],
    gid: [u8; 16],
    sequence: i64,
    _tokens: Vec<LivelinessToken>,
    _description: Queryable<()>,
}

fn now_ns() -> i64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| i64::try_from(d.as_nanos()).unwrap_or(i64::MAX))
}

impl Ros2Publisher {
    /// Declares the node `node_name`, its publishers and tokens on `session`, in ROS domain
    /// `domain`; puts the URDF once; the joints are published under `joint_names` (the URDF's).
    ///
    /// # Errors
    /// Zenoh's error when a declaration fails.
    pub fn declare(
        session: &zenoh::Session,
        domain: u32,
        node_name: &str,
        urdf: &str,
        joint_names: [String; 6],
    ) -> zenoh::Result<Self> {
        let zid = session.zid().to_string();
        let mut gid = [0u8; 16];
        let id_bytes = session.zid().to_le_bytes();
        let n = id_bytes.len().min(16);
        gid[..n].copy_from_slice(&id_bytes[..n]);
        let ros =
            RosNode { domain, zid, nid: 0, namespace: "/".to_owned(), name: node_name.to_owned() };
        let joint_key = topic_key(domain, "joint_states", JOINT_STATE_TYPE);
        let description_key = topic_key(domain, "robot_description", STRING_TYPE);
        let joint_states = session
            .declare_publisher(joint_key)
            .congestion_control(CongestionControl::Drop)
            .wait()?;
        let liveliness = session.liveliness();
        let tokens = vec![
            liveliness.declare_token(ros.node_token()).wait()?,
            liveliness
                .declare_token(ros.publisher_token(
                    1,
                    "joint_states",
                    JOINT_STATE_TYPE,
                    DEFAULT_QOS,
                ))
                .wait()?,
            liveliness
                .declare_token(ros.publisher_token(
                    2,
                    "robot_description",
                    STRING_TYPE,
                    LATCHED_QOS,
                ))
                .wait()?,
        ];
        let mut description_gid = gid;
        description_gid[15] ^= 2;
        let description = string_cdr(urdf);
        session
            .put(description_key.as_str(), description.clone())
            .attachment(attachment(1, now_ns(), &description_gid))
            .wait()?;
        let answer_key = description_key.clone();
        let description = session
            .declare_queryable(description_key)
            .callback(move |query| {
                let _ = query
                    .reply(answer_key.as_str(), description.clone())
                    .attachment(attachment(1, now_ns(), &description_gid))
                    .wait();
            })
            .wait()?;
        Ok(Self {
            joint_states,
            joint_names,
            gid,
            sequence: 0,
            _tokens: tokens,
            _description: description,
        })
    }

    /// Puts the joints of `snapshot`.
    ///
    /// # Errors
    /// Zenoh's error when the put fails.
    pub fn publish(&mut self, snapshot: &Snapshot) -> zenoh::Result<()> {
        self.sequence += 1;
        let stamp_ns = now_ns();
        let state = JointState {
            stamp_ns,
            frame_id: String::new(),
            name: self.joint_names.to_vec(),
            position: snapshot.joints.iter().copied().collect(),
            velocity: snapshot.joint_rates.iter().copied().collect(),
            effort: Vec::new(),
        };
        self.joint_states
            .put(joint_state_cdr(&state))
            .attachment(attachment(self.sequence, stamp_ns, &self.gid))
            .wait()
    }
}
