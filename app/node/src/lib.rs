//! teleassist's controller node (SPEC §8): what consoles send the node and what it answers
//! ([`wire`]), the keys of a cell ([`keys`]: a session's requests and its STOP apart), the lease
//! that gives control to one console session at a time and declares it lost after 200 ms of
//! silence ([`lease`]), the node's own work cell ([`owned_cell`]: loaded at start, a console's
//! merged into it), and the node itself over any leased controller port ([`node`]): it admits
//! each console's messages against the lease, tells the controller who holds control, takes
//! the protective stop when the operator's link goes silent, and publishes the state with who
//! holds control; the node on the network ([`serve`], [`link`]: secure unless told otherwise),
//! a console's side of it ([`remote`]), and what it puts on the wire for ROS 2 as rmw_zenoh does
//! ([`ros2`], [`ros2_link`]). The rules are tested in simulated time, the network as processes.

pub mod keys;
pub mod lease;
pub mod link;
pub mod node;
pub mod owned_cell;
pub mod remote;
pub mod ros2;
pub mod ros2_link;
pub mod serve;
pub mod wire;

pub use lease::{LINK_TIMEOUT_SECS, Lease, LeaseChange, LeaseError};
pub use node::{Node, Operators};
pub use owned_cell::{MarginFloor, NodeCell};
pub use wire::{ConsoleId, FromNode, LeaseAsk, ToNode};
