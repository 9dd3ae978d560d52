//! The command scripts shipped in `assets/scripts/`, embedded so that the Scripts menu has them
//! wherever the workstation runs (the browser included), and the demonstration memory of space a
//! first start opens on (`assets/demo_cell.json`, made by `assets/scripts/demo_cell.txt`).

use crate::memory::{SpaceMemory, file};

/// A shipped script: its file name and its text.
pub struct ShippedScript {
    /// The file name in `assets/scripts/`.
    pub name: &'static str,
    /// Its text.
    pub text: &'static str,
}

impl ShippedScript {
    /// What it does: its first comment line.
    #[must_use]
    pub fn summary(&self) -> &'static str {
        self.text.lines().find_map(|l| l.trim().strip_prefix('#')).map_or("", str::trim)
    }
}

/// The shipped scripts, in the menu's order.
pub const SCRIPTS: [ShippedScript; 3] = [
    ShippedScript {
        name: "demo_pick.txt",
        text: include_str!("../../../assets/scripts/demo_pick.txt"),
    },
    ShippedScript {
        name: "pick_and_place.txt",
        text: include_str!("../../../assets/scripts/pick_and_place.txt"),
    },
    ShippedScript {
        name: "demo_cell.txt",
        text: include_str!("../../../assets/scripts/demo_cell.txt"),
    },
];

/// The demonstration memory's file, as shipped.
pub const DEMO_MEMORY_JSON: &str = include_str!("../../../assets/demo_cell.json");

/// The demonstration memory: a small work cell.
///
/// # Errors
/// [`file::FileError`] if the shipped file is damaged (a test checks it is not).
pub fn demo_memory() -> Result<SpaceMemory, file::FileError> {
    file::from_json(DEMO_MEMORY_JSON, None)
}
