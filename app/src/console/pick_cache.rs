//! The view's pick index, kept between frames while what it was built from stays the same (the
//! camera, the view's size, the arm's joints, the memory of space, the highlighted elements):
//! building it for 10 000 points costs milliseconds, a pick on it a fraction of a microsecond.

use std::hash::{Hash, Hasher};

use teleassist_render::{Camera, PickIndex, Scene};

use super::scene::ViewElement;
use crate::memory::SpaceMemory;
use crate::robot::Joints;

/// What the index depends on.
pub struct PickInputs<'a> {
    /// The camera.
    pub camera: &'a Camera,
    /// The view's size, pixels.
    pub size: (u32, u32),
    /// The arm's joints.
    pub joints: &'a Joints,
    /// The memory of space.
    pub memory: &'a SpaceMemory,
    /// The highlighted elements (drawn larger).
    pub emphasis: (Option<ViewElement>, Option<ViewElement>),
}

impl PickInputs<'_> {
    fn key(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let c = self.camera;
        for v in [c.target.x, c.target.y, c.target.z, c.yaw, c.pitch, c.distance, c.fov_y] {
            v.to_bits().hash(&mut h);
        }
        self.size.hash(&mut h);
        self.joints.iter().for_each(|q| q.to_bits().hash(&mut h));
        let m = self.memory;
        for table in [&m.ma, &m.mp] {
            for (n, p) in table.iter() {
                n.hash(&mut h);
                p.iter().for_each(|v| v.to_bits().hash(&mut h));
            }
        }
        for table in [&m.ta, &m.tp] {
            for (n, q) in table.iter() {
                n.hash(&mut h);
                q.coords.iter().for_each(|v| v.to_bits().hash(&mut h));
            }
        }
        m.active_tool.hash(&mut h);
        self.emphasis.hash(&mut h);
        h.finish()
    }
}

/// The last pick index built and what it was built from.
#[derive(Default)]
pub struct PickCache {
    built: Option<(u64, PickIndex)>,
}

impl PickCache {
    /// The index for `scene`, built anew only when `inputs` changed.
    pub fn index(&mut self, inputs: &PickInputs<'_>, scene: &Scene) -> &PickIndex {
        let key = inputs.key();
        if self.built.as_ref().is_some_and(|(k, _)| *k != key) {
            self.built = None;
        }
        let (w, h) = inputs.size;
        &self.built.get_or_insert_with(|| (key, PickIndex::build(scene, w, h))).1
    }
}
