//! The scene description: what the caller wants drawn, in plain data — meshes placed in the
//! world, point and trihedron markers, labels, lines, plane patches, a trace, the camera. The
//! renderer knows nothing of robots or tables; each pickable thing carries an opaque
//! [`PickId`] that the caller gives meaning to.

use std::sync::Arc;

use glam::{Mat4, Quat, Vec3};

use crate::camera::Camera;

/// An opaque identifier the caller attaches to a pickable element.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PickId(pub u64);

/// How an element stands out.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Emphasis {
    /// Drawn as it is.
    #[default]
    Normal,
    /// Under the mouse.
    Hovered,
    /// Selected.
    Selected,
}

/// An RGBA colour, each channel 0…1, linear.
pub type Colour = [f32; 4];

/// A triangle mesh: positions and normals (metres) with triangle indices.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Triangles, three indices each.
    pub indices: Vec<u32>,
}

/// A mesh placed in the world.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshInstance {
    /// Which mesh of [`Scene::meshes`].
    pub mesh: usize,
    /// Its pose (world from mesh).
    pub transform: Mat4,
    /// Its colour.
    pub colour: Colour,
    /// What a click on it answers.
    pub id: Option<PickId>,
    /// Highlight.
    pub emphasis: Emphasis,
}

/// A point marker: a small sphere, with its label.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMarker {
    /// Where, metres.
    pub position: Vec3,
    /// Sphere radius, metres.
    pub radius: f32,
    /// Its colour.
    pub colour: Colour,
    /// The label written beside it (e.g. `MA03`), if any.
    pub label: Option<String>,
    /// What a click on it answers.
    pub id: Option<PickId>,
    /// Highlight.
    pub emphasis: Emphasis,
    /// Whether it moves with the arm (the gripper's tables): picking keeps it with the arm's
    /// links, apart from the markers that stay where they are while the arm moves.
    pub attached: bool,
}

/// A trihedron marker: three arrows, red X, green Y, blue Z.
#[derive(Debug, Clone, PartialEq)]
pub struct TrihedronMarker {
    /// Where its arrows start, metres.
    pub position: Vec3,
    /// Its orientation.
    pub rotation: Quat,
    /// Arrow length, metres.
    pub size: f32,
    /// The label written at its origin, if any.
    pub label: Option<String>,
    /// What a click on it answers.
    pub id: Option<PickId>,
    /// Highlight.
    pub emphasis: Emphasis,
    /// Whether it moves with the arm (the gripper's tables): picking keeps it with the arm's
    /// links, apart from the markers that stay where they are while the arm moves.
    pub attached: bool,
}

/// A straight segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// One end, metres.
    pub from: Vec3,
    /// The other end, metres.
    pub to: Vec3,
    /// Its colour.
    pub colour: Colour,
    /// Drawn as a thin tube of this radius (metres); 0 for a one-pixel line.
    pub radius: f32,
}

/// A translucent parallelogram: `centre ± u ± v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanePatch {
    /// Its centre, metres.
    pub centre: Vec3,
    /// Half of one side.
    pub u: Vec3,
    /// Half of the other side.
    pub v: Vec3,
    /// Its colour (alpha < 1 for translucency).
    pub colour: Colour,
}

/// Everything to draw.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The meshes the instances refer to (shared: the renderer keeps each one on the GPU for as
    /// long as a scene refers to it).
    pub meshes: Vec<Arc<Mesh>>,
    /// Meshes placed in the world (the arm's links, the table…).
    pub instances: Vec<MeshInstance>,
    /// Point markers.
    pub points: Vec<PointMarker>,
    /// Trihedron markers.
    pub trihedra: Vec<TrihedronMarker>,
    /// Segments (axes, coordination lines, the target).
    pub segments: Vec<Segment>,
    /// A polyline (the OT point's trace).
    pub trace: Vec<Vec3>,
    /// The trace's colour.
    pub trace_colour: Colour,
    /// Plane patches (a TRAPLA's plane).
    pub planes: Vec<PlanePatch>,
    /// Draw the floor grid and R0's axes.
    pub floor: bool,
    /// The camera.
    pub camera: Camera,
    /// Background colour.
    pub background: Colour,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            meshes: Vec::new(),
            instances: Vec::new(),
            points: Vec::new(),
            trihedra: Vec::new(),
            segments: Vec::new(),
            trace: Vec::new(),
            trace_colour: [1.0, 0.55, 0.1, 1.0],
            planes: Vec::new(),
            floor: true,
            camera: Camera::default(),
            background: [0.018, 0.021, 0.027, 1.0],
        }
    }
}

impl Scene {
    /// The bounds of everything placed in the world (for fitting the camera), or `None` for an
    /// empty scene.
    #[must_use]
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        let mut grow = |p: Vec3| {
            lo = lo.min(p);
            hi = hi.max(p);
        };
        for inst in &self.instances {
            if let Some(mesh) = self.meshes.get(inst.mesh) {
                for p in &mesh.positions {
                    grow(inst.transform.transform_point3(*p));
                }
            }
        }
        self.points.iter().for_each(|p| grow(p.position));
        self.trihedra.iter().for_each(|t| grow(t.position));
        self.trace.iter().copied().for_each(&mut grow);
        (lo.x <= hi.x).then_some((lo, hi))
    }
}
