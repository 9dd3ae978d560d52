//! One frame's geometry, built on the CPU from a [`Scene`]: the instances of every mesh (links,
//! point spheres, trihedron arrows, tubes), the vertices of the lines and of the translucent
//! patches, and the labels placed on screen. Kept apart from the GPU so that it can be measured
//! and tested without a device.

use bytemuck::{Pod, Zeroable};
use glam::{Mat4, Quat, Vec3};

use crate::scene::{Colour, Emphasis, Scene};

mod trihedra;

pub use trihedra::{AXIS_COLOURS, COARSE_ARROW_PX, LINE_ARROW_PX, LINE_ARROWS_FROM};

/// How many labels a frame draws at most (the nearest to the eye).
pub const MAX_LABELS: usize = 600;

/// A mesh instance as the vertex shader reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct InstanceRaw {
    /// World from mesh, column-major.
    pub model: [[f32; 4]; 4],
    /// Linear RGBA.
    pub colour: Colour,
    /// x: rim strength.
    pub extra: [f32; 4],
}

/// A point marker as the impostor shader reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SphereRaw {
    /// Centre (xyz) and radius (w), metres.
    pub centre_radius: [f32; 4],
    /// Linear RGBA.
    pub colour: Colour,
    /// x: rim strength.
    pub extra: [f32; 4],
}

/// A vertex of the flat pipelines.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct FlatVertex {
    /// Position, metres.
    pub position: [f32; 3],
    /// Linear RGBA.
    pub colour: Colour,
}

/// A label placed on screen.
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedLabel {
    /// The text.
    pub text: String,
    /// Its top-left corner, pixels.
    pub x: f32,
    /// Its top-left corner, pixels.
    pub y: f32,
    /// Its colour (sRGB bytes).
    pub colour: [u8; 4],
    /// The marker's distance from the eye (nearer labels win when there are too many).
    pub depth: f32,
    /// The index of the marker: points first, then trihedra.
    pub marker: usize,
}

/// A frame's geometry.
#[derive(Debug, Clone, Default)]
pub struct Frame {
    /// Instances of each scene mesh, by mesh index.
    pub meshes: Vec<(usize, Vec<InstanceRaw>)>,
    /// Point markers (sphere impostors).
    pub spheres: Vec<SphereRaw>,
    /// Trihedron arrows (unit arrow instances).
    pub arrows: Vec<InstanceRaw>,
    /// Trihedron arrows too small on screen for the fine mesh (coarse arrow instances); those of
    /// a crowd smaller still are lines (see [`LINE_ARROW_PX`]).
    pub arrows_coarse: Vec<InstanceRaw>,
    /// Tubes (unit cylinder instances).
    pub tubes: Vec<InstanceRaw>,
    /// Line-list vertices.
    pub lines: Vec<FlatVertex>,
    /// Translucent triangles.
    pub translucent: Vec<FlatVertex>,
    /// Labels on screen.
    pub labels: Vec<PlacedLabel>,
}

/// The colour and rim of an element for its emphasis.
fn emphasised(colour: Colour, emphasis: Emphasis) -> (Colour, f32) {
    match emphasis {
        Emphasis::Normal => (colour, 0.0),
        Emphasis::Hovered => {
            let [r, g, b, a] = colour;
            ([r + (1.0 - r) * 0.3, g + (1.0 - g) * 0.3, b + (1.0 - b) * 0.3, a], 1.2)
        }
        Emphasis::Selected => ([1.0, 0.82, 0.15, colour[3]], 1.6),
    }
}

fn instance(model: Mat4, colour: Colour, emphasis: Emphasis) -> InstanceRaw {
    let (colour, rim) = emphasised(colour, emphasis);
    InstanceRaw { model: model.to_cols_array_2d(), colour, extra: [rim, 0.0, 0.0, 0.0] }
}

/// The transform of a unit +Z mesh stretched from `from` to `to`, of `radius`.
fn along(from: Vec3, to: Vec3, radius: f32) -> Mat4 {
    let d = to - from;
    let length = d.length().max(1e-6);
    let rotation = Quat::from_rotation_arc(Vec3::Z, d / length);
    Mat4::from_scale_rotation_translation(Vec3::new(radius, radius, length), rotation, from)
}

/// R0's axes and the floor grid, 4 m square around the base.
fn floor(frame: &mut Frame) {
    // Linear values: the sRGB encoding brightens them (0.05 shows as about 25 %).
    let minor = [0.045, 0.05, 0.06, 1.0];
    let major = [0.11, 0.12, 0.14, 1.0];
    for i in -8..=8 {
        let c = if i % 4 == 0 { major } else { minor };
        let v = i as f32 * 0.25;
        for (a, b) in [
            (Vec3::new(v, -2.0, 0.0), Vec3::new(v, 2.0, 0.0)),
            (Vec3::new(-2.0, v, 0.0), Vec3::new(2.0, v, 0.0)),
        ] {
            frame.lines.push(FlatVertex { position: a.to_array(), colour: c });
            frame.lines.push(FlatVertex { position: b.to_array(), colour: c });
        }
    }
    for (axis, colour) in [
        (Vec3::X, [0.9, 0.15, 0.12, 1.0]),
        (Vec3::Y, [0.2, 0.8, 0.2, 1.0]),
        (Vec3::Z, [0.2, 0.4, 1.0, 1.0]),
    ] {
        // Long enough to stand out of a pedestal.
        frame.tubes.push(instance(along(Vec3::ZERO, axis * 0.9, 0.009), colour, Emphasis::Normal));
    }
}

impl Frame {
    /// Builds the frame of `scene` seen in a `width` × `height` view.
    #[must_use]
    pub fn build(scene: &Scene, width: u32, height: u32) -> Self {
        let mut frame = Self::default();
        if scene.floor {
            floor(&mut frame);
        }
        for inst in &scene.instances {
            let raw = instance(inst.transform, inst.colour, inst.emphasis);
            match frame.meshes.iter_mut().find(|(m, _)| *m == inst.mesh) {
                Some((_, list)) => list.push(raw),
                None => frame.meshes.push((inst.mesh, vec![raw])),
            }
        }
        frame.spheres.reserve(scene.points.len());
        for p in &scene.points {
            // A highlighted marker is drawn larger, so that it stands out of a crowd.
            let radius = if p.emphasis == Emphasis::Normal { p.radius } else { p.radius * 1.4 };
            let (colour, rim) = emphasised(p.colour, p.emphasis);
            frame.spheres.push(SphereRaw {
                centre_radius: p.position.extend(radius).to_array(),
                colour,
                extra: [rim, 0.0, 0.0, 0.0],
            });
        }
        trihedra::push_all(&mut frame, scene, height);
        for s in &scene.segments {
            if s.radius > 0.0 {
                frame.tubes.push(instance(
                    along(s.from, s.to, s.radius),
                    s.colour,
                    Emphasis::Normal,
                ));
            } else {
                frame.lines.push(FlatVertex { position: s.from.to_array(), colour: s.colour });
                frame.lines.push(FlatVertex { position: s.to.to_array(), colour: s.colour });
            }
        }
        for w in scene.trace.windows(2) {
            frame.lines.push(FlatVertex { position: w[0].to_array(), colour: scene.trace_colour });
            frame.lines.push(FlatVertex { position: w[1].to_array(), colour: scene.trace_colour });
        }
        for p in &scene.planes {
            let corners = [
                p.centre - p.u - p.v,
                p.centre + p.u - p.v,
                p.centre + p.u + p.v,
                p.centre - p.u + p.v,
            ];
            for i in [0, 1, 2, 0, 2, 3] {
                frame
                    .translucent
                    .push(FlatVertex { position: corners[i].to_array(), colour: p.colour });
            }
        }
        frame.place_labels(scene, width, height);
        frame
    }

    /// The labels alone: of every marker (`None`: as the frame places them), or placed among
    /// those of the markers that are `attached` to the arm, or not (what picking needs).
    #[must_use]
    pub fn labels_of(
        scene: &Scene,
        width: u32,
        height: u32,
        only: Option<bool>,
    ) -> Vec<PlacedLabel> {
        let mut frame = Self::default();
        frame.place_labels_of(scene, width, height, only);
        frame.labels
    }

    fn place_labels(&mut self, scene: &Scene, width: u32, height: u32) {
        self.place_labels_of(scene, width, height, None);
    }

    fn place_labels_of(&mut self, scene: &Scene, width: u32, height: u32, only: Option<bool>) {
        let eye = scene.camera.eye();
        let projector = scene.camera.projector(width, height);
        let labelled = scene
            .points
            .iter()
            .map(|p| (p.label.as_ref(), p.position, p.emphasis, p.attached))
            .chain(
                scene
                    .trihedra
                    .iter()
                    .map(|t| (t.label.as_ref(), t.position, t.emphasis, t.attached)),
            );
        // Each candidate's text is borrowed: only the labels placed are copied.
        let mut candidates = Vec::new();
        for (marker, (label, position, emphasis, attached)) in labelled.enumerate() {
            if only.is_some_and(|a| a != attached) {
                continue;
            }
            let Some(text) = label else { continue };
            let Some((x, y)) = projector.project(position) else { continue };
            if !(-50.0..width as f32 + 50.0).contains(&x)
                || !(-50.0..height as f32 + 50.0).contains(&y)
            {
                continue;
            }
            let depth = (position - eye).length();
            candidates.push((emphasis != Emphasis::Normal, depth, marker, text, emphasis, x, y));
        }
        // Highlighted labels first, then the nearest (the marker's index breaks ties, as the
        // stable order of the markers did); a label that would overlap one already placed is
        // left out, so that every label drawn can be read.
        candidates
            .sort_unstable_by(|a, b| b.0.cmp(&a.0).then(a.1.total_cmp(&b.1)).then(a.2.cmp(&b.2)));
        let mut occupied = LabelGrid::default();
        for (_, depth, marker, text, emphasis, x, y) in candidates {
            if self.labels.len() >= MAX_LABELS {
                break;
            }
            let colour = match emphasis {
                Emphasis::Normal => [235, 238, 245, 255],
                Emphasis::Hovered => [255, 255, 255, 255],
                Emphasis::Selected => [255, 210, 40, 255],
            };
            // Whole pixels: glyphs sit on them, and a rounding difference of a fraction of a pixel must
            // not change which labels win a place.
            let (x, y) = ((x + 6.0).round(), (y - 20.0).round());
            let rect = label_rect_at(x, y, text.chars().count());
            if occupied.free(rect) {
                occupied.insert(rect);
                self.labels.push(PlacedLabel { text: text.clone(), x, y, colour, depth, marker });
            }
        }
    }
}

/// A label's screen rectangle [left, top, right, bottom], pixels.
#[must_use]
pub fn label_rect(label: &PlacedLabel) -> [f32; 4] {
    label_rect_at(label.x, label.y, label.text.chars().count())
}

/// The screen rectangle of a label of `chars` characters whose top-left corner is (x, y).
fn label_rect_at(x: f32, y: f32, chars: usize) -> [f32; 4] {
    let w = chars as f32 * crate::labels::LABEL_SIZE_PX * 0.62;
    // A little room around the glyphs, so that neighbouring labels never touch.
    [x - 2.0, y + 1.0, x + w + 4.0, y + crate::labels::LABEL_SIZE_PX * 1.2 + 1.0]
}

/// The rectangles of the labels placed so far, bucketed in 64-pixel cells.
#[derive(Default)]
struct LabelGrid {
    cells: std::collections::HashMap<(i32, i32), Vec<[f32; 4]>>,
}

impl LabelGrid {
    fn cells_of(rect: [f32; 4]) -> impl Iterator<Item = (i32, i32)> {
        // Screen coordinates are within a few thousand pixels: the cell index fits an i32.
        #[allow(clippy::cast_possible_truncation)]
        let cell = |v: f32| (v / 64.0).floor().clamp(-1e6, 1e6) as i32;
        let (x0, x1, y0, y1) = (cell(rect[0]), cell(rect[2]), cell(rect[1]), cell(rect[3]));
        (x0..=x1).flat_map(move |x| (y0..=y1).map(move |y| (x, y)))
    }

    fn free(&self, r: [f32; 4]) -> bool {
        Self::cells_of(r).all(|c| {
            self.cells.get(&c).is_none_or(|list| {
                list.iter().all(|o| r[2] < o[0] || o[2] < r[0] || r[3] < o[1] || o[3] < r[1])
            })
        })
    }

    fn insert(&mut self, r: [f32; 4]) {
        for c in Self::cells_of(r) {
            self.cells.entry(c).or_default().push(r);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{PointMarker, TrihedronMarker};

    #[test]
    fn markers_become_instances_and_labels() {
        let mut scene = Scene::default();
        scene.points.push(PointMarker {
            position: Vec3::new(1.0, 0.0, 0.5),
            radius: 0.02,
            colour: [1.0; 4],
            label: Some("MA01".into()),
            id: None,
            emphasis: Emphasis::Selected,
            attached: false,
        });
        scene.trihedra.push(TrihedronMarker {
            position: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            size: 0.2,
            label: None,
            id: None,
            emphasis: Emphasis::Normal,
            attached: false,
        });
        let frame = Frame::build(&scene, 1280, 720);
        assert_eq!(frame.spheres.len(), 1);
        // 5.6 m deep (the camera looks at (0.6, 0, 0.9) from 4.8 m), the trihedron's arrow heads
        // are 3.2 px in radius: the coarse mesh.
        assert_eq!((frame.arrows.len(), frame.arrows_coarse.len()), (0, 3));
        assert_eq!(frame.labels.len(), 1);
        assert_eq!(frame.labels[0].colour, [255, 210, 40, 255]);
        // The X arrow points along X.
        let x_tip =
            Mat4::from_cols_array_2d(&frame.arrows_coarse[0].model).transform_point3(Vec3::Z);
        assert!((x_tip - Vec3::X * 0.2).length() < 1e-5);
        // Nearer, the fine mesh.
        scene.camera.distance = 2.0;
        let frame = Frame::build(&scene, 1280, 720);
        assert_eq!((frame.arrows.len(), frame.arrows_coarse.len()), (3, 0));
    }

    #[test]
    fn labels_that_overlap_go_to_the_highlighted_then_the_nearest_then_the_first() {
        let point = |position: Vec3, label: &str, emphasis, attached| PointMarker {
            position,
            radius: 0.02,
            colour: [1.0; 4],
            label: Some(label.into()),
            id: None,
            emphasis,
            attached,
        };
        let mut scene = Scene::default();
        let (near, eye) = (scene.camera.target, scene.camera.eye());
        // On one ray from the eye: all at the same place on screen.
        let far = near + (near - eye).normalize() * 0.5;
        scene.points.push(point(far, "FAR", Emphasis::Normal, false));
        scene.points.push(point(near, "NEAR", Emphasis::Normal, false));
        scene.points.push(point(near, "TWIN", Emphasis::Normal, true));
        let placed = |scene: &Scene, only| {
            Frame::labels_of(scene, 1280, 720, only)
                .iter()
                .map(|l| l.text.clone())
                .collect::<Vec<_>>()
        };
        // The nearest wins; of two as near, the first marker.
        assert_eq!(placed(&scene, None), ["NEAR"]);
        // Among the gripper's markers alone, or the others alone.
        assert_eq!(placed(&scene, Some(true)), ["TWIN"]);
        assert_eq!(placed(&scene, Some(false)), ["NEAR"]);
        // Highlighted, the far one wins over both.
        scene.points[0].emphasis = Emphasis::Hovered;
        assert_eq!(placed(&scene, None), ["FAR"]);
        assert_eq!(Frame::labels_of(&scene, 1280, 720, None)[0].marker, 0);
    }
}
