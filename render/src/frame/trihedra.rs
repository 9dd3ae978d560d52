//! A trihedron's three arrows in a frame, at the level of detail its size on screen calls for: the
//! fine arrow mesh when its heads are large enough to show their roundness, the coarse one (a few
//! triangles) when they are a few pixels across, and, in a crowd of trihedra, three coloured lines
//! when a head would be a blob under 4 px across. A software rasteriser pays by the triangle and
//! by the 4×4 block it touches: a ring of 1 000 far trihedra drawn with the coarse mesh cost
//! lavapipe 10 ms more a frame (1280×720, 4× MSAA) than drawn as lines. A few trihedra cost
//! nothing either way, and there the heads that tell an axis's sense are kept.

use glam::{Mat4, Quat, Vec3};

use super::{FlatVertex, Frame, instance};
use crate::scene::{Colour, Emphasis, Scene, TrihedronMarker};

/// Below this radius of its head on screen, pixels, an arrow is drawn with the coarse mesh.
pub const COARSE_ARROW_PX: f32 = 4.0;

/// Below this radius of its head on screen, pixels (the head's widest, 0.09 of the arrow's
/// length), an arrow of a crowd is drawn as a line, unless its trihedron is highlighted: a
/// highlight needs the arrow's shape.
pub const LINE_ARROW_PX: f32 = 2.0;

/// From this many trihedra in a scene, far ones are drawn as lines.
pub const LINE_ARROWS_FROM: usize = 100;

/// The colours of a trihedron's X, Y and Z arrows.
pub const AXIS_COLOURS: [Colour; 3] =
    [[0.92, 0.16, 0.12, 1.0], [0.16, 0.78, 0.2, 1.0], [0.2, 0.42, 1.0, 1.0]];

/// Lines are not lit: this much of an arrow's colour, about what the lit arrow shows on average.
const LINE_SHADE: f32 = 0.75;

/// Adds the arrows of every trihedron of `scene` to `frame`, for a view `height` pixels high.
pub(super) fn push_all(frame: &mut Frame, scene: &Scene, height: u32) {
    // Pixels a metre measures at a unit distance in front of the eye.
    let focal = height as f32 / (2.0 * (scene.camera.fov_y / 2.0).tan());
    let (eye, forward) =
        (scene.camera.eye(), (scene.camera.target - scene.camera.eye()).normalize_or_zero());
    let crowd = scene.trihedra.len() >= LINE_ARROWS_FROM;
    for t in &scene.trihedra {
        // The arrow head's radius on screen, pixels (0.09 of the arrow's length).
        let depth = (t.position - eye).dot(forward).max(1e-3);
        let head_px = t.size * 0.09 * focal / depth;
        if crowd && head_px < LINE_ARROW_PX && t.emphasis == Emphasis::Normal {
            push_lines(frame, t);
        } else {
            let coarse = head_px < COARSE_ARROW_PX;
            let list = if coarse { &mut frame.arrows_coarse } else { &mut frame.arrows };
            let to_axis = [
                Quat::from_rotation_y(std::f32::consts::FRAC_PI_2),
                Quat::from_rotation_x(-std::f32::consts::FRAC_PI_2),
                Quat::IDENTITY,
            ];
            for (k, q) in to_axis.iter().enumerate() {
                let model = Mat4::from_scale_rotation_translation(
                    Vec3::splat(t.size),
                    t.rotation * *q,
                    t.position,
                );
                list.push(instance(model, AXIS_COLOURS[k], t.emphasis));
            }
        }
    }
}

/// A trihedron (not highlighted) as three lines from its origin to its arrows' tips.
fn push_lines(frame: &mut Frame, t: &TrihedronMarker) {
    for (axis, [r, g, b, a]) in [Vec3::X, Vec3::Y, Vec3::Z].into_iter().zip(AXIS_COLOURS) {
        let colour = [r * LINE_SHADE, g * LINE_SHADE, b * LINE_SHADE, a];
        let tip = t.position + t.rotation * (axis * t.size);
        frame.lines.push(FlatVertex { position: t.position.to_array(), colour });
        frame.lines.push(FlatVertex { position: tip.to_array(), colour });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `count` trihedra of `size` at the camera's target (so `distance`, 4.8 m, deep), the first
    /// with `emphasis`.
    fn scene_with(size: f32, emphasis: Emphasis, count: usize) -> Scene {
        let mut scene = Scene { floor: false, ..Scene::default() };
        for i in 0..count {
            scene.trihedra.push(TrihedronMarker {
                position: scene.camera.target,
                rotation: Quat::from_rotation_z(0.3),
                size,
                label: None,
                id: None,
                emphasis: if i == 0 { emphasis } else { Emphasis::Normal },
                attached: false,
            });
        }
        scene
    }

    /// The frame's fine arrows, coarse arrows and line vertices.
    fn drawn(size: f32, emphasis: Emphasis, count: usize) -> (usize, usize, usize) {
        let frame = Frame::build(&scene_with(size, emphasis, count), 1280, 720);
        (frame.arrows.len(), frame.arrows_coarse.len(), frame.lines.len())
    }

    #[test]
    fn each_size_on_screen_gets_its_level_of_detail() {
        // 4.8 m deep at 1280×720 (989 px per metre at a metre): the heads' radii are 9.3 px for
        // a 0.5 m trihedron, 3.7 px for 0.2 m, 1.5 px for 0.08 m.
        assert_eq!(drawn(0.5, Emphasis::Normal, 1), (3, 0, 0));
        assert_eq!(drawn(0.2, Emphasis::Normal, 1), (0, 3, 0));
        // Alone, or among a few, a far trihedron keeps its heads; in a crowd it is three lines.
        assert_eq!(
            drawn(0.08, Emphasis::Normal, LINE_ARROWS_FROM - 1),
            (0, 3 * (LINE_ARROWS_FROM - 1), 0)
        );
        assert_eq!(drawn(0.08, Emphasis::Normal, LINE_ARROWS_FROM), (0, 0, 6 * LINE_ARROWS_FROM));
        // Near, one of a crowd keeps its arrows.
        assert_eq!(drawn(0.2, Emphasis::Normal, LINE_ARROWS_FROM), (0, 3 * LINE_ARROWS_FROM, 0));
        // Highlighted, one of the crowd keeps the shape its highlight is drawn on.
        for emphasis in [Emphasis::Hovered, Emphasis::Selected] {
            assert_eq!(
                drawn(0.08, emphasis, LINE_ARROWS_FROM),
                (0, 3, 6 * (LINE_ARROWS_FROM - 1)),
                "{emphasis:?}"
            );
        }
    }

    #[test]
    fn a_far_trihedron_of_a_crowd_is_three_lines_along_its_axes_in_their_colours() {
        let scene = scene_with(0.08, Emphasis::Normal, LINE_ARROWS_FROM);
        let frame = Frame::build(&scene, 1280, 720);
        let origin = scene.camera.target;
        for (k, pair) in frame.lines.chunks_exact(2).take(3).enumerate() {
            let axis = [Vec3::X, Vec3::Y, Vec3::Z][k];
            let tip = origin + Quat::from_rotation_z(0.3) * axis * 0.08;
            assert!((Vec3::from_array(pair[0].position) - origin).length() < 1e-6);
            assert!((Vec3::from_array(pair[1].position) - tip).length() < 1e-6);
            let shaded = AXIS_COLOURS[k].map(|c| c * LINE_SHADE);
            for end in pair {
                assert!(end.colour[..3].iter().zip(&shaded).all(|(a, b)| (a - b).abs() < 1e-6));
            }
        }
    }
}
