//! What the node puts on the wire for ROS 2, as rmw_zenoh does (`../shared/NOTES-ROS2.md`):
//! `sensor_msgs/msg/JointState` and `std_msgs/msg/String` (the URDF on `robot_description`) in
//! CDR, little endian, after the 4-byte encapsulation header, each field aligned to its size
//! counted from after the header; the topic's key expression with the DDS type name and the
//! type hash; the attachment every sample carries (sequence number, source time, the
//! publisher's GID); and the liveliness tokens that make the node and its publishers visible to
//! `ros2 node list` and `ros2 topic list`. Pure functions: the transport publishes their bytes.

/// The CDR encapsulation header: little-endian plain CDR.
const ENCAPSULATION: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// `sensor_msgs/msg/JointState`'s DDS type name and type hash (ROS 2 Jazzy).
pub const JOINT_STATE_TYPE: (&str, &str) = (
    "sensor_msgs::msg::dds_::JointState_",
    "RIHS01_a13ee3a330e346c9d87b5aa18d24e11690752bd33a0350f11c5882bc9179260e",
);

/// `std_msgs/msg/String`'s DDS type name and type hash (the type of `robot_description`).
pub const STRING_TYPE: (&str, &str) = (
    "std_msgs::msg::dds_::String_",
    "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18",
);

/// The QoS chunk of a liveliness token for the default profile (reliable, volatile, keep
/// last 10).
pub const DEFAULT_QOS: &str = "::,10:,:,:,,";

/// A CDR writer: little endian, aligned from after the encapsulation header.
struct Cdr(Vec<u8>);

impl Cdr {
    fn new() -> Self {
        Self(ENCAPSULATION.to_vec())
    }

    fn align(&mut self, size: usize) {
        while !(self.0.len() - ENCAPSULATION.len()).is_multiple_of(size) {
            self.0.push(0);
        }
    }

    fn u32(&mut self, v: u32) {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    fn i32(&mut self, v: i32) {
        self.align(4);
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    fn f64(&mut self, v: f64) {
        self.align(8);
        self.0.extend_from_slice(&v.to_le_bytes());
    }

    /// A length of a string or a sequence (saturating: nothing the node sends comes near 2³²).
    fn len(&mut self, n: usize) {
        self.u32(u32::try_from(n).unwrap_or(u32::MAX));
    }

    /// A string: its length counting the terminating NUL, its bytes, the NUL.
    fn string(&mut self, s: &str) {
        self.len(s.len() + 1);
        self.0.extend_from_slice(s.as_bytes());
        self.0.push(0);
    }

    fn strings(&mut self, v: &[String]) {
        self.len(v.len());
        for s in v {
            self.string(s);
        }
    }

    fn f64s(&mut self, v: &[f64]) {
        self.len(v.len());
        for x in v {
            self.f64(*x);
        }
    }
}

/// A joint state as ROS 2 publishes it: the time (ns since the epoch), the frame, each joint's
/// name, position (rad), velocity (rad/s), effort (N·m; empty when not measured).
#[derive(Debug, Clone, PartialEq)]
pub struct JointState {
    /// Nanoseconds since the Unix epoch.
    pub stamp_ns: i64,
    /// The header's frame (empty for joint states).
    pub frame_id: String,
    /// The joints' names.
    pub name: Vec<String>,
    /// Positions, rad.
    pub position: Vec<f64>,
    /// Velocities, rad/s.
    pub velocity: Vec<f64>,
    /// Efforts, N·m.
    pub effort: Vec<f64>,
}

/// `JointState` in CDR.
#[must_use]
pub fn joint_state_cdr(s: &JointState) -> Vec<u8> {
    let mut w = Cdr::new();
    let (sec, nanosec) =
        (s.stamp_ns.div_euclid(1_000_000_000), s.stamp_ns.rem_euclid(1_000_000_000));
    w.i32(i32::try_from(sec).unwrap_or(i32::MAX));
    w.u32(u32::try_from(nanosec).unwrap_or(0));
    w.string(&s.frame_id);
    w.strings(&s.name);
    w.f64s(&s.position);
    w.f64s(&s.velocity);
    w.f64s(&s.effort);
    w.0
}

/// `std_msgs/msg/String` in CDR.
#[must_use]
pub fn string_cdr(data: &str) -> Vec<u8> {
    let mut w = Cdr::new();
    w.string(data);
    w.0
}

/// A topic's key expression: `<domain>/<topic without its outer slashes>/<type>/<hash>`.
#[must_use]
pub fn topic_key(domain: u32, topic: &str, (type_name, hash): (&str, &str)) -> String {
    format!("{domain}/{}/{type_name}/{hash}", topic.trim_matches('/'))
}

/// The attachment of every sample: the sequence number and the source time (ns since the
/// epoch), both i64 little endian, then the publisher's GID as a length byte (16) and 16 bytes.
#[must_use]
pub fn attachment(sequence: i64, source_time_ns: i64, gid: &[u8; 16]) -> Vec<u8> {
    let mut a = Vec::with_capacity(33);
    a.extend_from_slice(&sequence.to_le_bytes());
    a.extend_from_slice(&source_time_ns.to_le_bytes());
    a.push(16);
    a.extend_from_slice(gid);
    a
}

/// A name as a liveliness token writes it: `/` becomes `%`; empty or root is `%` alone.
#[must_use]
pub fn mangle(name: &str) -> String {
    let trimmed = name.trim_end_matches('/');
    if trimmed.is_empty() { "%".to_owned() } else { trimmed.replace('/', "%") }
}

/// Who publishes: the Zenoh session's id, the node's number in it and its name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RosNode {
    /// The ROS domain.
    pub domain: u32,
    /// The Zenoh session's id, as text.
    pub zid: String,
    /// The node's number in the session.
    pub nid: u32,
    /// The node's namespace ("/" for none).
    pub namespace: String,
    /// The node's name.
    pub name: String,
}

impl RosNode {
    /// The node's liveliness token.
    #[must_use]
    pub fn node_token(&self) -> String {
        format!(
            "@ros2_lv/{}/{}/{}/{}/NN/%/{}/{}",
            self.domain,
            self.zid,
            self.nid,
            self.nid,
            mangle(&self.namespace),
            self.name
        )
    }

    /// A publisher's liveliness token: its entity number, topic, type and QoS.
    #[must_use]
    pub fn publisher_token(
        &self,
        id: u32,
        topic: &str,
        (type_name, hash): (&str, &str),
        qos: &str,
    ) -> String {
        format!(
            "@ros2_lv/{}/{}/{}/{id}/MP/%/{}/{}/{}/{type_name}/{hash}/{qos}",
            self.domain,
            self.zid,
            self.nid,
            mangle(&self.namespace),
            self.name,
            mangle(&format!("/{}", topic.trim_matches('/')))
        )
    }
}

#[cfg(test)]
mod tests;
