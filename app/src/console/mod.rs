//! The operator console: what the operator sees of the arm and the memory of space. For now the
//! 3D view's content — the link meshes ([`arm_meshes`]) and the scene filled from the arm, the
//! memory and the coordinations ([`scene`]) — which the command line renders to PNG.

pub mod arm_meshes;
pub mod convert;
pub mod scene;
pub mod snapshot;
