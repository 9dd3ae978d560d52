//! What teleassist shows in 3D, between the GUI-free core and the renderer, with no GUI of its
//! own: the arm's link meshes ([`arm_meshes`]), the scene filled from the arm, the memory of space
//! and the coordinations ([`scene`]), the work cell in it ([`cell_scene`], meshes of obstacles read from OBJ in [`mesh_obstacle`]), the conversions from the core's f64 to the renderer's f32
//! ([`convert`]) and the headless rendering to PNG ([`snapshot`]). The workstation draws the same
//! scene live; the command line renders it to a file.

#[cfg(feature = "urdf-files")]
pub mod arm_files;
pub mod arm_meshes;
pub mod cell_scene;
pub mod convert;
pub mod mesh_obstacle;
pub mod scene;
pub mod snapshot;

use teleassist_core::{cell, control, interpreter, memory, robot};
