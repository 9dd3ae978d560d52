//! teleassist's controller node (issue 12, SPEC §8), without its transport yet: what consoles
//! send the node and what it answers ([`wire`]), the lease that gives control to one console
//! at a time and declares it lost after 200 ms of silence ([`lease`]), and the node itself over
//! any [`ControllerPort`](teleassist_core::control::runtime::ControllerPort) ([`node`]): it
//! admits each console's messages against the lease, takes the protective stop when the
//! operator's link goes silent, and publishes the state with who holds control; and what it
//! puts on the wire for ROS 2 as rmw_zenoh does ([`ros2`]: CDR joint states, keys, tokens). The network
//! (Zenoh) carries these bytes; nothing here depends on it, so every rule is tested in
//! simulated time.

pub mod keys;
pub mod lease;
pub mod link;
pub mod node;
pub mod remote;
pub mod ros2;
pub mod ros2_link;
pub mod serve;
pub mod wire;

pub use lease::{LINK_TIMEOUT_SECS, Lease, LeaseChange, LeaseError};
pub use node::Node;
pub use wire::{ConsoleId, FromNode, LeaseAsk, ToNode};
