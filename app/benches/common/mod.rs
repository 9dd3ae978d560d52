//! What the 3D view's benches share (`view`, `view_profile`): the scene of the arm and a memory
//! seen from the iso view at 1280×720, the spiral of points, and the ring of trihedra, so that
//! both draw the same busy scene.
#![allow(dead_code)] // each bench uses the part it needs

use teleassist::console::arm_meshes::rv80_meshes;
use teleassist::console::scene::ViewInputs;
use teleassist::interpreter::CoordinationSet;
use teleassist::memory::SpaceMemory;
use teleassist::robot::{ArmModel, Joints};
use teleassist_render::{Scene, View};

pub const W: u32 = 1280;
pub const H: u32 = 720;

/// The view of the arm at `joints` and `memory`.
pub fn scene_at(model: &ArmModel, memory: &SpaceMemory, joints: Joints) -> Scene {
    let meshes = rv80_meshes().unwrap();
    let coordinations = CoordinationSet::default();
    ViewInputs::still(model, &meshes, joints, memory, &coordinations)
        .scene(View::Iso, W as f32 / H as f32)
}

/// A memory with `points` more points in MA, on a spiral around the arm.
pub fn many_points(model: &ArmModel, points: i32) -> SpaceMemory {
    let mut memory = SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
    for i in 0..points {
        let (a, r) = (f64::from(i) * 0.137, 600.0 + f64::from(i % 50) * 22.0);
        memory
            .ma
            .add(nalgebra::Vector3::new(r * a.cos(), r * a.sin(), 100.0 + f64::from(i % 37) * 45.0))
            .unwrap();
    }
    memory
}

/// `count` unlabelled trihedra (three arrows each) on a ring around the base.
pub fn add_trihedra(scene: &mut Scene, count: u16) {
    for i in 0..count {
        let a = f32::from(i) * 0.29;
        scene.trihedra.push(teleassist_render::TrihedronMarker {
            position: glam::Vec3::new(0.9 * a.cos(), 0.9 * a.sin(), 0.2 + f32::from(i % 20) * 0.08),
            rotation: glam::Quat::from_rotation_z(a),
            size: 0.08,
            label: None,
            id: None,
            emphasis: teleassist_render::Emphasis::Normal,
            attached: false,
        });
    }
}
