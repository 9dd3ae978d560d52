//! The work cell as the controller sees it (SPEC §7): the arm's body as convex pieces
//! ([`body`]), the obstacles of the memory's OB table, the distances between them every strategy
//! tick, and the velocity damper that slows the approach and stops the arm short of contact; a new
//! cell is made ready off the real-time loop ([`prepared`]).

pub mod body;
pub mod damper;
pub mod grasp;
pub mod mesh;
pub mod model;
pub mod path;
pub mod prepared;
pub mod proximity;

pub use model::{CellModel, CellObstacle};
pub use path::{PathClash, PathRefusal, check_path};
pub use prepared::PreparedCell;
pub use proximity::{HELD, Monitor, Other, Proximity, Scratch};
