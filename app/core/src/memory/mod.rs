//! The memory of space (paper, part 2, I–II): four numbered tables of points and trihedra, of R0
//! (MA, TA) and of the end effector (MP, TP), and a fifth of the work cell's obstacles (OB, SPEC
//! §7) with the margins kept from them, with their characteristic elements at start, the active
//! OT point and the speed; the two angle systems in which trihedra are shown and entered; the
//! file they are saved to.
//!
//! Points are kept in millimetres, as the operator enters and reads them (150 stays 150, and a
//! save and load gives back the same bits); the controller gets metres. Trihedra are unit
//! quaternions: exact whatever system displays them.

pub mod angles;
mod error;
pub mod file;
mod obstacle;
mod space;
mod table;

pub use error::MemoryError;
pub use obstacle::{
    FINE_SPEED_FRACTION, MAX_EXTENT_MM, MAX_NAME_CHARS, MAX_SOURCE_CHARS, MIN_BAND_MM, Margins,
    Obstacle, ObstacleShape, extent, is_valid_name,
};
pub use space::{SpaceMemory, TableKind};
pub use table::{Element, MAX_ELEMENTS, Table};
