//! teleassist's 3D view: wgpu only. A plain [`Scene`] description in (meshes placed in the world,
//! point and trihedron markers with labels, segments, plane patches, a trace, a camera), pixels out
//! — into a render pass the caller owns, or to an offscreen [`Image`] read back as RGBA — and the
//! element under a pixel ([`PickIndex`]). It knows nothing of the robot, the controller or the UI.

pub mod camera;
pub mod frame;
pub mod gpu;
pub mod labels;
pub mod mesh;
pub mod offscreen;
pub mod picking;
mod pipelines;
pub mod renderer;
pub mod scene;

pub use camera::{Camera, View};
pub use gpu::{Gpu, OFFSCREEN_FORMAT, RenderError};
pub use offscreen::{Image, Offscreen, ViewTarget, render_image};
pub use picking::{Pick, PickIndex};
pub use renderer::{DEPTH_FORMAT, Renderer};
pub use scene::{
    Colour, Emphasis, Mesh, MeshInstance, PickId, PlanePatch, PointMarker, Scene, Segment,
    TrihedronMarker,
};
pub use wgpu;
