//! Which pairs of the arm's bodies are checked against each other, from the arm's real reach, as
//! MoveIt's setup assistant computes its collision matrix: the joints sampled over their whole
//! ranges, a pair that never came within the stop distance (both bodies padded, the default
//! margins) in any sample is left out of the damper ("never"), so is one within it in every
//! sample ("always": proxies that overlap by construction) and neighbours in the chain
//! ("adjacent"); every other pair is checked every tick, but for one within the stop distance at
//! the home pose (MoveIt's "default"). A never pair is still a stop should it come within the
//! stop distance (a bounding-sphere test first, so it costs next to nothing): the sampling may
//! have missed a pose.
//!
//! The shipped RV80's matrix is data, `assets/rv80_self_collision.json`, made by `teleassist robot
//! self-collision` with the sampling it names (a test makes it again and compares); any other arm's
//! is sampled when its first monitor is made, once a process.

use std::fmt::Write as _;
use std::sync::{Mutex, OnceLock};

use super::{BODIES, Monitor};
use crate::cell::body::Piece;
use crate::memory::Margins;
use crate::robot::{ArmModel, Joints};

/// The samples of the joint ranges a matrix is made from (MoveIt's default density).
pub const SAMPLES: u32 = 10_000;
/// The sampling's seed.
pub const SEED: u64 = 1981;

/// The shipped RV80's matrix.
const RV80: &str = include_str!("../../../../../assets/rv80_self_collision.json");

/// Which pairs of bodies (0 the base, 1–6 the links) are checked, and why the others are not.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SelfCollisionMatrix {
    /// The arm's name.
    pub arm: String,
    /// The geometry it was made for: the joints' origins and axes at zero, and their ranges.
    pub fingerprint: String,
    /// Samples of the joint ranges.
    pub samples: u32,
    /// The sampling's seed.
    pub seed: u64,
    /// Nearer than this (unpadded), metres, counts as in collision in a sample: the largest of
    /// the pairs' (a pair of the maker's shapes has no padding in it).
    pub within_m: f64,
    /// Pairs checked every tick.
    pub checked: Vec<[usize; 2]>,
    /// Pairs that never came within it: only their penetration is checked.
    pub never: Vec<[usize; 2]>,
    /// Pairs within it in every sample: they overlap by construction.
    pub always: Vec<[usize; 2]>,
}

/// The geometry a matrix depends on, as text rounded to 0.1 mm and 0.01°: the joints' origins,
/// axes and ranges, the gripper centre, and a weighted sum of the bodies' shapes.
#[must_use]
pub fn fingerprint(model: &ArmModel) -> String {
    let pose = model.forward(&Joints::zeros());
    let mut out = String::new();
    for (j, joint) in model.joints.iter().enumerate() {
        let o = pose.joint_origin(j);
        let a = pose.joint_axis(j);
        let _ = write!(
            out,
            "{:.4} {:.4} {:.4} {:.3} {:.3} {:.3} {:.2} {:.2};",
            o.x,
            o.y,
            o.z,
            a.x,
            a.y,
            a.z,
            joint.min_rad.to_degrees(),
            joint.max_rad.to_degrees()
        );
    }
    let g = model.gripper_centre_in_ra;
    let _ = write!(out, "{:.4} {:.4} {:.4}", g.x, g.y, g.z);
    // The bodies' shapes too: a matrix made for other proxies is stale.
    let mut shapes = 0.0_f64;
    for (k, body) in crate::cell::body::pieces(model).iter().enumerate() {
        for (n, piece) in body.iter().enumerate() {
            let weight = (k * 31 + n + 1) as f64;
            let numbers: Vec<f64> = match *piece {
                Piece::Hull(ref points) => {
                    points.iter().flat_map(|p| p.coords.iter().copied()).collect()
                }
                Piece::Ball { centre, radius } => {
                    centre.coords.iter().copied().chain([radius]).collect()
                }
                Piece::Rod { a, b, radius } => {
                    a.coords.iter().chain(b.coords.iter()).copied().chain([radius]).collect()
                }
                Piece::Block { centre, half, z, x } => centre
                    .coords
                    .iter()
                    .chain(half.iter())
                    .chain(z.iter())
                    .chain(x.iter())
                    .copied()
                    .collect(),
            };
            shapes +=
                weight * numbers.iter().enumerate().map(|(i, v)| (i as f64 + 1.0) * v).sum::<f64>();
        }
    }
    let _ = write!(out, ";shapes {shapes:.3}");
    out
}

/// A small deterministic generator (SplitMix64): the same samples on every machine.
struct SplitMix(u64);

impl SplitMix {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

impl Monitor {
    /// The matrix of this monitor's arm made by sampling `samples` poses from `seed`.
    #[must_use]
    pub fn sample_self_collision(
        &self,
        model: &ArmModel,
        samples: u32,
        seed: u64,
    ) -> SelfCollisionMatrix {
        let m = Margins::default();
        let pairs: Vec<[usize; 2]> =
            (0..BODIES).flat_map(|i| (i + 2..BODIES).map(move |j| [i, j])).collect();
        let within_of: Vec<f64> = pairs
            .iter()
            .map(|&[i, j]| m.stop_mm / 1e3 + 2.0 * self.default_own_padding(i, j))
            .collect();
        let within = within_of.iter().copied().fold(0.0, f64::max);
        let mut hits = vec![0_u32; pairs.len()];
        let mut rng = SplitMix(seed);
        let mut placed = Vec::new();
        for _ in 0..samples {
            let q = Joints::from_fn(|i, _| {
                let j = &model.joints[i];
                j.min_rad + (j.max_rad - j.min_rad) * rng.unit()
            });
            self.place_bodies(&model.forward(&q), &mut placed);
            for (k, [i, j]) in pairs.iter().enumerate() {
                let within = within_of[k];
                let (a, b) = self.sides(&placed, *i, *j);
                if Self::nearest(a, b, within).is_some_and(|(d, ..)| d < within) {
                    hits[k] += 1;
                }
            }
        }
        let mut matrix = SelfCollisionMatrix {
            arm: model.name.clone(),
            fingerprint: fingerprint(model),
            samples,
            seed,
            within_m: within,
            checked: Vec::new(),
            never: Vec::new(),
            always: Vec::new(),
        };
        for (pair, n) in pairs.into_iter().zip(hits) {
            match n {
                0 => matrix.never.push(pair),
                n if n == samples => matrix.always.push(pair),
                _ => matrix.checked.push(pair),
            }
        }
        matrix
    }

    /// The distance between bodies `i` and `j` (unpadded, metres; negative: they overlap) with
    /// the arm at `q`, if within a metre.
    #[must_use]
    pub fn self_distance(&self, model: &ArmModel, q: &Joints, i: usize, j: usize) -> Option<f64> {
        let mut placed = Vec::new();
        self.place_bodies(&model.forward(q), &mut placed);
        let (a, b) = self.sides(&placed, i, j);
        Self::nearest(a, b, 1.0).map(|(d, ..)| d)
    }

    /// The matrix for this monitor's arm: the shipped one if it was made for this geometry,
    /// else one sampled now, kept for the rest of the process.
    pub(super) fn self_collision(&self, model: &ArmModel) -> SelfCollisionMatrix {
        static SHIPPED: OnceLock<Option<SelfCollisionMatrix>> = OnceLock::new();
        static SAMPLED: OnceLock<Mutex<Vec<SelfCollisionMatrix>>> = OnceLock::new();
        // What the home pose decided of the sides and paddings is part of the key (nothing for
        // an arm of generated shapes: the shipped matrix's key is unchanged).
        let mut print = fingerprint(model);
        if !self.unpadded.is_empty() || !self.gripper_only.is_empty() {
            let _ =
                write!(print, ";unpadded {:?};gripper only {:?}", self.unpadded, self.gripper_only);
        }
        let shipped = SHIPPED.get_or_init(|| serde_json::from_str(RV80).ok());
        if let Some(shipped) = shipped.as_ref().filter(|m| m.fingerprint == print) {
            return shipped.clone();
        }
        let sampled = SAMPLED.get_or_init(|| Mutex::new(Vec::new()));
        let known = sampled
            .lock()
            .ok()
            .and_then(|list| list.iter().find(|m| m.fingerprint == print).cloned());
        if let Some(matrix) = known {
            return matrix;
        }
        let matrix = self.sample_self_collision(model, SAMPLES, SEED);
        if let Ok(mut list) = sampled.lock() {
            list.push(matrix.clone());
        }
        matrix
    }
}
