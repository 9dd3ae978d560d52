//! The view's pick index, kept between frames while what it was built from stays the same (the
//! camera, the view's size, the memory of space, the highlighted elements): building it for
//! 10 000 points costs milliseconds, a pick on it a fraction of a microsecond. When only the arm's
//! joints changed (a motion), the index follows the arm (its links and the gripper's markers)
//! and keeps the memory's markers.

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
    fn joints_key(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        self.joints.iter().for_each(|q| q.to_bits().hash(&mut h));
        h.finish()
    }

    /// Everything but the joints.
    fn key(&self) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        let c = self.camera;
        for v in [c.target.x, c.target.y, c.target.z, c.yaw, c.pitch, c.distance, c.fov_y] {
            v.to_bits().hash(&mut h);
        }
        self.size.hash(&mut h);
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

/// The last pick index built and what it was built from (all but the joints, the joints).
#[derive(Default)]
pub struct PickCache {
    built: Option<(u64, u64, PickIndex)>,
}

impl PickCache {
    /// The index for `scene`: built anew when `inputs` other than the joints changed, made to
    /// follow the arm when only the joints did.
    pub fn index(&mut self, inputs: &PickInputs<'_>, scene: &Scene) -> &PickIndex {
        let (key, joints) = (inputs.key(), inputs.joints_key());
        if self.built.as_ref().is_some_and(|(k, _, _)| *k != key) {
            self.built = None;
        }
        let (w, h) = inputs.size;
        let (_, built_joints, index) =
            self.built.get_or_insert_with(|| (key, joints, PickIndex::build(scene, w, h)));
        if *built_joints != joints {
            index.follow_arm(scene);
            *built_joints = joints;
        }
        index
    }
}
