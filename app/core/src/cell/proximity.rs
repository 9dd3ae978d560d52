//! The distances of the cell, every strategy tick: for each body of the arm (the base, links 1–6,
//! the part it holds) the nearest point of each obstacle and of each other body in range, with
//! both points and the normal along which the distance grows. Computed with parry3d between the
//! body's convex pieces and the obstacles' shapes; the arm's shapes are padded by subtracting the
//! padding from the distances. The pairs of the arm with itself checked are those its sampled
//! reach can bring together (`self_pairs`, as MoveIt's setup assistant decides them) and that are
//! clear of each other at home, at the default margins at most ([`own_stop`]); those it never
//! brings near are a stop should they come within the stop distance all the same; the base and
//! the turret are not checked against the floor they stand on, nor the held part against the
//! gripper.

// parry3d computes in f32: at the cell's scale (metres) that keeps a fraction of a micrometre.
#![allow(clippy::cast_possible_truncation)]

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d::math::{Pose, Vector};
use parry3d::query;
use parry3d::shape::SharedShape;

use super::body::{self, BODIES};
use super::model::CellModel;
use crate::robot::ArmModel;

/// The body index of the part the gripper holds (it moves with link 6).
pub const HELD: usize = BODIES;

/// The stop distance of a pair of the arm with itself when the cell's is `stop`, metres: no more
/// than the default (and its padding no more than the default's). The arm's own shapes are its
/// maker's: margins raised to keep clear of the cell (`MARGES 200 80 30`) must not forbid the
/// wrist the folds it makes at home; margins lowered for a grasp lower it too.
#[must_use]
pub fn own_stop(stop: f64) -> f64 {
    stop.min(crate::memory::Margins::default().stop_mm / 1e3)
}

/// Whether the pair of `body` with `other` is between two of the arm's own bodies (the held
/// part is the cell's: its pairs keep the cell's margins).
#[must_use]
pub fn is_own(body: usize, other: Other) -> bool {
    body != HELD && matches!(other, Other::Body(_))
}

/// A pair of the arm with itself within this of its distance at home is resting, metres.
const RESTING_SLACK_M: f64 = 0.005;

/// What a body is near.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Other {
    /// Obstacle number (in OB).
    Obstacle(usize),
    /// Another body of the arm (0 the base, 1–6 the links).
    Body(usize),
}

/// The nearest pair between a body and something else, in R0, metres.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Proximity {
    /// The body (0 the base, 1–6 the links, [`HELD`] the held part).
    pub body: usize,
    /// What it is near.
    pub other: Other,
    /// The distance between them, the arm's padding taken off (negative: inside the padding).
    pub distance: f64,
    /// The nearest point of the body.
    pub point: Point3<f64>,
    /// The nearest point of the other.
    pub other_point: Point3<f64>,
    /// The unit direction, from the other toward the body, along which the distance grows.
    pub normal: Vector3<f64>,
    /// A pair of the arm with itself no nearer than at the home pose (the upper arm over the
    /// base): checked like any other, but not worth the operator's eye.
    #[serde(default)]
    pub resting: bool,
}

/// A nearest pair between two shapes, raw (unpadded): the distance, the point of the first, the
/// point of the second, and the normal from the second toward the first.
type Near = (f64, Point3<f64>, Point3<f64>, Vector3<f64>);

/// A shape placed in R0.
type Shape = (SharedShape, Pose);

/// Shapes placed in R0.
type Placed = Vec<Shape>;

/// An obstacle's convex pieces, each with its pose (in R0, or in R_A when held).
type Pieces = Vec<(SharedShape, Isometry3<f64>)>;

/// The shapes of the arm and of the cell, ready for the distance queries.
pub struct Monitor {
    /// Each body's pieces, in its link's frame (the base's in R0).
    bodies: Vec<Vec<(SharedShape, Isometry3<f64>)>>,
    /// The obstacles: number, convex pieces with their poses (in R0, or in R_A when held), held.
    obstacles: Vec<(usize, Pieces, bool)>,
    /// The obstacles not held, placed in R0 once: they move only with a new cell.
    fixed: Vec<(usize, Placed)>,
    /// The pairs of bodies checked against each other, with their raw distance at home if it
    /// is in range there.
    self_pairs: Vec<(usize, usize, Option<f64>)>,
    /// The pairs of bodies the sampling never brought near: not slowed, but a stop should they
    /// come within the stop distance all the same (a pose the sampling missed).
    never_pairs: Vec<(usize, usize)>,
    /// Which bodies are the maker's shapes alone (its URDF's collision elements; not link 6,
    /// which carries our gripper): enveloping hulls already, a pair of two of them is not padded
    /// (MoveIt pads none), or the arm's design clearances (a KR 6's upper arm passes some 40 mm
    /// over its base's hull) would forbid the motions it is made for.
    makers: [bool; BODIES],
    /// Pairs whose shapes are nearer at home than the stop distance and both paddings, but not
    /// than the stop distance (a KR 6's link 6 just past its wrist's fork, whose hull closes
    /// over it): checked unpadded rather than left out, or our gripper folding back onto the
    /// wrist would go unchecked.
    unpadded: Vec<[usize; 2]>,
    /// Bodies whose maker's shapes are near the maker's link 6 at home (a KR 6's wrist fork,
    /// whose hull closes over the flange): against them only our gripper on link 6 is checked,
    /// the maker's flange beside its own fork being its maker's design.
    gripper_only: Vec<usize>,
    /// Where our gripper's pieces begin among link 6's (after the maker's).
    gripper_from: usize,
    /// The padding, the influence and the stop distances, metres.
    padding: f64,
    influence: f64,
    stop: f64,
}

/// The nearest pair between a convex shape and a half-space (parry's general contact query
/// mixes their frames up when the half-space comes second): the shape's point furthest along
/// the inward normal, and its foot on the plane.
fn below_plane(
    shape: &SharedShape,
    at: &Pose,
    local_normal: Vector,
    plane_at: &Pose,
) -> Option<Near> {
    let support = shape.as_support_map()?;
    let n = plane_at.rotation * local_normal;
    let p = support.support_point(at, -n);
    let d = (p - plane_at.translation).dot(n);
    let foot = p - n * d;
    Some((f64::from(d), vector(p).into(), vector(foot).into(), vector(n)))
}

impl Monitor {
    /// The monitor of `cell` for the arm `model`.
    #[must_use]
    pub fn new(model: &ArmModel, cell: &CellModel) -> Self {
        let pieces = body::pieces(model);
        let bodies: Vec<Vec<_>> =
            pieces.iter().map(|pieces| pieces.iter().filter_map(piece_shape).collect()).collect();
        // The maker's pieces of link 6 that make shapes (they come first).
        let makers_on_6 = body::makers_pieces_on_link6(model).min(pieces[6].len());
        let gripper_from =
            pieces[6][..makers_on_6].iter().filter(|p| piece_shape(p).is_some()).count();
        let obstacles = Self::obstacles_of(cell);
        let fixed = Self::fixed_of(&obstacles);
        let m = cell.margins;
        let mut monitor = Self {
            bodies,
            obstacles,
            fixed,
            self_pairs: Vec::new(),
            never_pairs: Vec::new(),
            makers: body::makers_bodies(model),
            unpadded: Vec::new(),
            gripper_only: Vec::new(),
            gripper_from,
            padding: m.padding_mm / 1e3,
            influence: m.influence_mm / 1e3,
            stop: m.stop_mm / 1e3,
        };
        // Which pairs are checked does not depend on the margins in force: the arm's sampled
        // reach decides (with the default margins); each checked pair's distance at home tells
        // a pair at rest (the upper arm over the base) from one that came nearer.
        let home = model.forward(&model.home);
        let mut placed = Vec::new();
        monitor.place_bodies(&home, &mut placed);
        let range = crate::memory::Margins::default().influence_mm / 1e3 + 2.0 * monitor.padding;
        let stop = crate::memory::Margins::default().stop_mm / 1e3;
        let default_pads = 2.0 * crate::memory::Margins::default().padding_mm / 1e3;
        if monitor.gripper_from > 0 {
            // The wrist roll body (4), whose fork holds link 5 and so the flange beside it: the
            // bodies before it that are near the flange at home are judged as any other pair.
            for i in [4].into_iter().filter(|&i| monitor.makers[i]) {
                let flange = &placed[6][..monitor.gripper_from.min(placed[6].len())];
                let near = Self::nearest(&placed[i], flange, range);
                if near.is_some_and(|(d, ..)| d <= stop + default_pads) {
                    monitor.gripper_only.push(i);
                }
            }
        }
        // Only beside the maker's shapes: the generated ones are ours, and a pair of them near at
        // home is left out as before.
        let makers_side = |k: usize| monitor.makers[k] || (k == 6 && monitor.gripper_from > 0);
        for i in 0..BODIES {
            for j in (i + 2..BODIES).filter(|&j| makers_side(i) || makers_side(j)) {
                let pads = 2.0 * monitor.default_own_padding(i, j);
                let (a, b) = monitor.sides(&placed, i, j);
                let near = Self::nearest(a, b, range).map(|(d, ..)| d);
                if near.is_some_and(|d| d > stop && d - pads <= stop) {
                    monitor.unpadded.push([i, j]);
                }
            }
        }
        let matrix = monitor.self_collision(model);
        monitor.never_pairs = matrix.never.iter().map(|&[i, j]| (i, j)).collect();
        // A pair within the stop distance at home is left out (MoveIt's "default"): an arm's
        // shapes that touch where it starts would forbid every motion (none of the RV80's do).
        for &[i, j] in &matrix.checked {
            let pads = 2.0 * monitor.default_own_padding(i, j);
            let (a, b) = monitor.sides(&placed, i, j);
            let near = Self::nearest(a, b, range);
            if near.is_none_or(|(d, ..)| d - pads > stop) {
                monitor.self_pairs.push((i, j, near.map(|(d, ..)| d)));
            }
        }
        monitor
    }

    /// The pairs of the arm's own bodies it checks (body numbers: 0 the base, 1 to 6 the links).
    pub fn checked_self_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.self_pairs.iter().map(|&(i, j, _)| (i, j))
    }

    /// The monitor of another cell for the same arm: the arm's shapes and the pairs it checks
    /// against itself are kept (they depend on the arm alone), the obstacles and margins replaced.
    #[must_use]
    pub fn with_cell(&self, cell: &CellModel) -> Self {
        let m = cell.margins;
        let obstacles = Self::obstacles_of(cell);
        Self {
            bodies: self.bodies.clone(),
            fixed: Self::fixed_of(&obstacles),
            obstacles,
            self_pairs: self.self_pairs.clone(),
            never_pairs: self.never_pairs.clone(),
            makers: self.makers,
            unpadded: self.unpadded.clone(),
            gripper_only: self.gripper_only.clone(),
            gripper_from: self.gripper_from,
            padding: m.padding_mm / 1e3,
            influence: m.influence_mm / 1e3,
            stop: m.stop_mm / 1e3,
        }
    }

    fn obstacles_of(cell: &CellModel) -> Vec<(usize, Pieces, bool)> {
        cell.obstacles.iter().map(|o| (o.number, obstacle_shapes(o), o.held)).collect()
    }

    fn fixed_of(obstacles: &[(usize, Pieces, bool)]) -> Vec<(usize, Placed)> {
        obstacles
            .iter()
            .filter(|(_, _, held)| !held)
            .map(|(n, pieces, _)| {
                (*n, pieces.iter().map(|(s, at)| (s.clone(), pose(at))).collect())
            })
            .collect()
    }

    /// The stop distance, metres.
    #[must_use]
    pub fn stop_distance(&self) -> f64 {
        self.stop
    }

    /// The influence distance, metres.
    #[must_use]
    pub fn influence_distance(&self) -> f64 {
        self.influence
    }

    /// The stop distance the pair of `body` with `other` is judged against, metres: the cell's
    /// for an obstacle and for the held part; between two of the arm's own bodies
    /// ([`own_stop`]) no more than the default.
    #[must_use]
    pub fn stop_for(&self, body: usize, other: Other) -> f64 {
        if is_own(body, other) { own_stop(self.stop) } else { self.stop }
    }

    /// The influence distance of the pair of `body` with `other`, metres: the cell's, but between
    /// two of the arm's own bodies no more than the default (the cell's is at least 50 mm past
    /// its stop distance, and so past [`own_stop`]).
    #[must_use]
    pub fn influence_for(&self, body: usize, other: Other) -> f64 {
        if is_own(body, other) {
            self.influence.min(crate::memory::Margins::default().influence_mm / 1e3)
        } else {
            self.influence
        }
    }

    /// The padding of each of two of the arm's own bodies, `i` and `j`, metres: the cell's, no
    /// more than the default; none between two of the maker's shapes.
    pub(super) fn own_padding(&self, i: usize, j: usize) -> f64 {
        self.default_own_padding(i, j).min(self.padding)
    }

    /// The shapes of bodies `i` and `j` placed in `placed` that are checked against each other:
    /// all of both, but our gripper alone of link 6 against a body in [`Self::gripper_only`].
    pub(super) fn sides<'a>(
        &self,
        placed: &'a [Placed],
        i: usize,
        j: usize,
    ) -> (&'a [Shape], &'a [Shape]) {
        let side = |k: usize, other: usize| {
            let all = placed.get(k).map_or(&[][..], Vec::as_slice);
            if k == 6 && self.gripper_only.contains(&other) {
                &all[self.gripper_from.min(all.len())..]
            } else {
                all
            }
        };
        (side(i, j), side(j, i))
    }

    /// As [`Self::own_padding`] at the default margins (which pairs are checked is decided
    /// with them).
    pub(super) fn default_own_padding(&self, i: usize, j: usize) -> f64 {
        let both = self.makers.get(i).copied().unwrap_or(false)
            && self.makers.get(j).copied().unwrap_or(false);
        let near_at_home = self.unpadded.contains(&[i.min(j), i.max(j)]);
        if both || near_at_home { 0.0 } else { crate::memory::Margins::default().padding_mm / 1e3 }
    }

    /// The nearest pair between two sets of placed shapes within `range` (raw, unpadded):
    /// (distance, point of the first, point of the second, normal from the second to the first).
    fn nearest(a: &[(SharedShape, Pose)], b: &[(SharedShape, Pose)], range: f64) -> Option<Near> {
        let mut best: Option<Near> = None;
        for (sa, pa) in a {
            let ba = sa.compute_bounding_sphere(pa);
            for (sb, pb) in b {
                if let Some(plane) = sb.as_halfspace() {
                    let near = below_plane(sa, pa, plane.normal, pb);
                    if near.is_some_and(|(d, ..)| best.is_none_or(|(bd, ..)| d < bd)) {
                        best = near;
                    }
                    continue;
                }
                let bb = sb.compute_bounding_sphere(pb);
                let gap = f64::from((ba.center - bb.center).length() - ba.radius - bb.radius);
                if gap > range || best.is_some_and(|(d, ..)| gap > d) {
                    continue;
                }
                let Ok(Some(c)) = query::contact(pa, sa.as_ref(), pb, sb.as_ref(), range as f32)
                else {
                    continue;
                };
                let d = f64::from(c.dist);
                if best.is_none_or(|(bd, ..)| d < bd) {
                    let (p1, p2) = (vector(c.point1), vector(c.point2));
                    best = Some((d, p1.into(), p2.into(), -vector(c.normal1)));
                }
            }
        }
        best
    }
}

mod reach;
mod self_pairs;
mod shapes;
mod tick;

pub use self_pairs::{SAMPLES, SEED, SelfCollisionMatrix, fingerprint};
use shapes::{obstacle_shapes, piece_shape, pose, vector};
pub use tick::Scratch;

#[cfg(test)]
mod tests;
