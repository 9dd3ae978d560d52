//! The distances of one tick, into buffers the caller keeps: the controller's real-time loop
//! asks every strategy tick and allocates nothing once its buffers have grown (the obstacles
//! not held are placed once, with their cell).

use nalgebra::Isometry3;

use super::{HELD, Monitor, Near, Other, Placed, Proximity, RESTING_SLACK_M, own_stop, pose};
use crate::cell::body::BODIES;
use crate::robot::{ArmModel, ArmPose, Joints};

/// The shapes of one tick, kept between ticks: each body's pieces placed, and the held part's.
#[derive(Default)]
pub struct Scratch {
    placed: Vec<Placed>,
}

impl Monitor {
    /// Each body's pieces placed in R0 for `pose`, into `placed` (the held part's left empty).
    pub(super) fn place_bodies(&self, pose: &ArmPose, placed: &mut Vec<Placed>) {
        placed.resize_with(BODIES + 1, Vec::new);
        for (k, slot) in placed.iter_mut().enumerate() {
            slot.clear();
            let Some(pieces) = self.bodies.get(k) else { continue };
            let frame = if k == 0 { Isometry3::identity() } else { pose.world_from_link[k - 1] };
            slot.extend(pieces.iter().map(|(s, at)| (s.clone(), self::pose(&(frame * at)))));
        }
    }

    /// Every pair within the influence distance at joints `q`, nearest first.
    #[must_use]
    pub fn proximities(&self, model: &ArmModel, q: &Joints) -> Vec<Proximity> {
        let mut out = Vec::new();
        self.proximities_into(model, q, &mut Scratch::default(), &mut out);
        out
    }

    /// The same into `out` (cleared first), with the shapes placed in `scratch`.
    pub fn proximities_into(
        &self,
        model: &ArmModel,
        q: &Joints,
        scratch: &mut Scratch,
        out: &mut Vec<Proximity>,
    ) {
        self.proximities_within(model, q, self.influence, scratch, out);
    }

    /// Every pair within `reach` metres (at least the influence distance) at joints `q`,
    /// nearest first, into `out` (cleared first), the shapes placed in `scratch`.
    pub fn proximities_within(
        &self,
        model: &ArmModel,
        q: &Joints,
        reach: f64,
        scratch: &mut Scratch,
        out: &mut Vec<Proximity>,
    ) {
        let reach = reach.max(self.influence);
        let pose = model.forward(q);
        let placed = &mut scratch.placed;
        self.place_bodies(&pose, placed);
        let world_from_ra = model.world_from_ra(q);
        for (_, shapes, held) in &self.obstacles {
            if *held {
                let world = |at| self::pose(&(world_from_ra * at));
                placed[HELD].extend(shapes.iter().map(|(s, at)| (s.clone(), world(at))));
            }
        }
        let range = reach + self.padding;
        out.clear();
        let mut push = |body: usize, other: Other, near: Option<Near>, pads: f64, home: f64| {
            if let Some((d, point, other_point, normal)) = near {
                let distance = d - pads;
                let resting = d >= home - RESTING_SLACK_M;
                if distance <= reach {
                    out.push(Proximity {
                        body,
                        other,
                        distance,
                        point,
                        other_point,
                        normal,
                        resting,
                    });
                }
            }
        };
        for (body, shapes) in placed.iter().enumerate() {
            for (number, obstacle) in &self.fixed {
                // The base stands on the floor and the turret turns above it.
                let on_floor = *number == 0 && body <= 1;
                if on_floor || body == 0 {
                    continue;
                }
                push(
                    body,
                    Other::Obstacle(*number),
                    Self::nearest(shapes, obstacle, range),
                    self.padding,
                    f64::INFINITY,
                );
            }
        }
        for &(i, j, home) in &self.self_pairs {
            let own_pads = 2.0 * self.own_padding(i, j);
            let (b, a) = self.sides(placed, i, j);
            let near = Self::nearest(a, b, reach + own_pads);
            push(j, Other::Body(i), near, own_pads, home.unwrap_or(f64::INFINITY));
        }
        // The pairs the arm's reach never brings near: only should they come within the stop
        // distance all the same (the bounding spheres rule nearly all of them out at once).
        for &(i, j) in &self.never_pairs {
            let own_pads = 2.0 * self.own_padding(i, j);
            let within = own_stop(self.stop) + own_pads;
            let (b, a) = self.sides(placed, i, j);
            let near = Self::nearest(a, b, within).filter(|(d, ..)| *d <= within);
            push(j, Other::Body(i), near, own_pads, f64::INFINITY);
        }
        if !placed[HELD].is_empty() {
            for i in 0..6 {
                let near = Self::nearest(&placed[HELD], &placed[i], range + self.padding);
                push(HELD, Other::Body(i), near, 2.0 * self.padding, f64::INFINITY);
            }
        }
        out.sort_unstable_by(|a, b| a.distance.total_cmp(&b.distance));
    }

    /// For the damper: each piece of either body of a pair of the arm with itself against the
    /// other body, within `reach` metres, from the shapes the last [`Self::proximities_within`]
    /// placed in `scratch`, into `out` (cleared first). A pair's nearest points follow its
    /// nearest pieces only; another piece (the gripper's corner turned by J6 toward the wrist's
    /// fork, or the fork's other cheek) can close faster from farther, unseen until it is the
    /// nearest, too late to brake for.
    pub fn self_pieces_within(&self, reach: f64, scratch: &Scratch, out: &mut Vec<Proximity>) {
        out.clear();
        let reach = reach.max(self.influence);
        let placed = &scratch.placed;
        for &(i, j, _) in &self.self_pairs {
            let pads = 2.0 * self.own_padding(i, j);
            let (other, body) = self.sides(placed, i, j);
            // Body j's pieces against body i, then body i's against body j (turned round, so
            // that each reads as body j's pair with body i).
            for (k, turned) in
                (0..body.len()).map(|k| (k, false)).chain((0..other.len()).map(|k| (k, true)))
            {
                let near = if turned {
                    Self::nearest(std::slice::from_ref(&other[k]), body, reach + pads)
                        .map(|(d, p, q, n)| (d, q, p, -n))
                } else {
                    Self::nearest(std::slice::from_ref(&body[k]), other, reach + pads)
                };
                if let Some((d, point, other_point, normal)) = near
                    && d - pads <= reach
                {
                    out.push(Proximity {
                        body: j,
                        other: Other::Body(i),
                        distance: d - pads,
                        point,
                        other_point,
                        normal,
                        resting: false,
                    });
                }
            }
        }
    }
}
