//! The operator console: the workstation ([`workstation`]) with its panels — the menus
//! (`menu_ui`), the 3D view (`view_ui`), the tables (`tables_ui`), the console (`console_ui`), the
//! sticks (`sticks_ui`), the status (`status_ui`) — what they work with (completion, scripts, the
//! stick sources, the gamepad, the pick index kept between frames). The view's content — the
//! link meshes ([`arm_meshes`]) and the scene filled from the arm, the memory and the
//! coordinations ([`scene`]), which the command line also renders to PNG ([`snapshot`]) — lives
//! in crate `teleassist-view`, without a GUI, and is re-exported here.

pub use teleassist_view::{arm_meshes, cell_scene, convert, scene, snapshot};
#[cfg(not(target_arch = "wasm32"))]
mod arm_switch;
pub mod completion;
mod console_ui;
pub mod fonts;
pub mod gamepad;
pub mod memory_store;
mod menu_ui;
mod pick_cache;

mod readout;
#[cfg(not(target_arch = "wasm32"))]
pub mod remote;
pub mod rumble;
mod script_steps;

pub mod scripts;
mod status_ui;
pub mod stick_feel;
pub mod stick_inputs;
mod sticks_ui;
mod tables_ui;
mod view_ui;
#[cfg(target_arch = "wasm32")]
mod web_files;

pub mod workstation;
mod workstation_start;
