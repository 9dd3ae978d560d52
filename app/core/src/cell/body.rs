//! The arm's body: simple, recognisable pieces (pedestal, turret, shoulder, upper arm, forearm,
//! wrist, flange, gripper and its fingers) laid out from the arm's own geometry at q = 0, each
//! piece spanning the joints it joins, for any arm with a spherical wrist (the pieces of any other
//! are laid along its chain: `skeleton`). The same pieces are what the 3D
//! view draws (crate `teleassist-view` makes its meshes from them) and what the controller keeps
//! away from the obstacles and from each other: what the operator sees is what is checked. An
//! arm whose URDF gives collision elements is checked with those ([`pieces`]), the gripper on
//! link 6 still ours.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Vector3};

mod skeleton;

use crate::robot::collision::Solid;
use crate::robot::{ArmModel, Joints};

/// One convex piece of a link, in the world at q = 0 or in its link's frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// A cylinder of `radius` from `a` to `b`, metres.
    Rod {
        /// One end.
        a: Point3<f64>,
        /// The other.
        b: Point3<f64>,
        /// Radius.
        radius: f64,
    },
    /// A box of half-sizes `half` centred at `centre`, turned so that its Z follows `z` and its X
    /// lies as near `x` as it can.
    Block {
        /// Centre.
        centre: Point3<f64>,
        /// Half-sizes along its X, Y, Z.
        half: Vector3<f64>,
        /// The direction of its Z.
        z: Vector3<f64>,
        /// The direction its X is nearest.
        x: Vector3<f64>,
    },
    /// The convex hull of these points (a collision mesh of the arm's URDF).
    Hull(Arc<[Point3<f64>]>),
    /// A ball.
    Ball {
        /// Centre.
        centre: Point3<f64>,
        /// Radius.
        radius: f64,
    },
}

impl Piece {
    /// The piece moved by `to`.
    #[must_use]
    pub fn moved(&self, to: &Isometry3<f64>) -> Self {
        match self {
            Self::Rod { a, b, radius } => Self::Rod { a: to * a, b: to * b, radius: *radius },
            Self::Block { centre, half, z, x } => {
                Self::Block { centre: to * centre, half: *half, z: to * z, x: to * x }
            }
            Self::Hull(points) => Self::Hull(points.iter().map(|p| to * p).collect()),
            Self::Ball { centre, radius } => Self::Ball { centre: to * centre, radius: *radius },
        }
    }

    /// A collision shape of the arm's URDF as a piece (in the same frame).
    #[must_use]
    pub fn of_solid(solid: &Solid) -> Self {
        match solid {
            Solid::Hull(points) => Self::Hull(points.as_slice().into()),
            Solid::Box { at, half } => Self::Block {
                centre: Point3::from(at.translation.vector),
                half: *half,
                z: at.rotation * Vector3::z(),
                x: at.rotation * Vector3::x(),
            },
            Solid::Cylinder { at, radius, length } => Self::Rod {
                a: at * Point3::new(0.0, 0.0, -length / 2.0),
                b: at * Point3::new(0.0, 0.0, length / 2.0),
                radius: *radius,
            },
            Solid::Sphere { centre, radius } => Self::Ball { centre: *centre, radius: *radius },
        }
    }
}

/// How many of link 6's generated pieces are the link itself (the neck to the flange): those
/// after it are the gripper, which no URDF of the arm gives.
const LINK6_OWN_PIECES: usize = 1;

/// How many bodies: the base (0) and links 1 to 6.
pub const BODIES: usize = 7;

/// How far behind the wrist point the wrist roll body's fork begins, metres (at most four fifths
/// of the way back to the forearm's tube): far enough that the flange folded back at J5's ends
/// clears its yoke.
const YOKE_BEHIND_P_M: f64 = 0.2;

/// How far beyond the wrist point the pitch housing's output ends and the flange's turning body
/// begins, metres (at most nine tenths of the way to the flange): clear of the fork's cheeks as
/// J5 turns.
const NECK_M: f64 = 0.12;

/// A joint housing: a short, fat cylinder along `axis` centred at `at`.
fn housing(at: Point3<f64>, axis: Vector3<f64>, radius: f64, width: f64) -> Piece {
    Piece::Rod { a: at - axis * (width / 2.0), b: at + axis * (width / 2.0), radius }
}

fn rod(a: Point3<f64>, b: Point3<f64>, radius: f64) -> Piece {
    Piece::Rod { a, b, radius }
}

/// The pieces of each body (base, links 1–6) in the world, the arm at q = 0.
#[must_use]
pub fn pieces_at_zero(model: &ArmModel) -> [Vec<Piece>; BODIES] {
    if !model.spherical_wrist {
        return skeleton::pieces_at_zero(model);
    }
    let pose = model.forward(&Joints::zeros());
    let o: Vec<Point3<f64>> = (0..6).map(|i| pose.joint_origin(i)).collect();
    let e: Vec<Vector3<f64>> =
        (0..6).map(|i| pose.joint_axis(i).try_normalize(0.0).unwrap_or_default()).collect();
    let p = pose.wrist();
    let tool_z = (pose.rotation() * Vector3::z()).try_normalize(0.0).unwrap_or_default();
    let flange = Point3::from(pose.world_from_flange.translation.vector);
    let centre = pose.point_in_world(&model.gripper_centre_in_ra);
    let mut world: [Vec<Piece>; BODIES] = Default::default();
    // Base: a pedestal up to just under the turret.
    let turret_foot = o[0] + e[0] * ((o[1] - o[0]).dot(&e[0]) * 0.55);
    world[0].push(rod(o[0], turret_foot - e[0] * 0.02, 0.34));
    world[0].push(rod(o[0], o[0] + e[0] * 0.05, 0.45));
    // Link 1: the turret, and the shoulder housing offset on it.
    let shoulder_height = o[0] + e[0] * (o[1] - o[0]).dot(&e[0]);
    world[1].push(rod(turret_foot, shoulder_height, 0.29));
    world[1].push(Piece::Block {
        centre: shoulder_height + (o[1] - shoulder_height) / 2.0,
        half: Vector3::new(((o[1] - shoulder_height).norm() / 2.0).max(0.12), 0.2, 0.18),
        z: e[0],
        x: o[1] - shoulder_height,
    });
    world[1].push(housing(o[1] - e[1] * 0.18, e[1], 0.2, 0.12));
    // Link 2: the upper arm, shoulder to elbow.
    world[2].push(housing(o[1], e[1], 0.17, 0.26));
    world[2].push(rod(o[1], o[2], 0.12));
    world[2].push(housing(o[2], e[2], 0.15, 0.26));
    // Link 3: the forearm: the elbow block out to where axis 4 passes nearest the elbow, then a
    // tube toward the wrist.
    let foot = p + e[3] * (o[2] - p).dot(&e[3]);
    let split = foot + (p - foot) * 0.55;
    let offset = foot - o[2];
    let (z, half_len) =
        if offset.norm() > 1e-3 { (offset, offset.norm() / 2.0 + 0.1) } else { (e[3], 0.12) };
    world[3].push(Piece::Block {
        centre: o[2] + (foot - o[2]) / 2.0,
        half: Vector3::new(0.13, 0.13, half_len),
        z,
        x: e[2],
    });
    world[3].push(rod(foot, split, 0.11));
    // Link 4: the wrist roll body, ending in a fork whose two cheeks hold the pitch housing at
    // its ends: the tool swings between them, and folds back toward the fork's yoke at J5's ends.
    let behind = YOKE_BEHIND_P_M.min((p - split).norm() * 0.8);
    let yoke = p - e[3] * behind;
    world[4].push(rod(split, yoke, 0.09));
    world[4].push(Piece::Block {
        centre: yoke + e[3] * 0.015,
        half: Vector3::new(0.125, 0.05, 0.015),
        z: e[3],
        x: e[4],
    });
    for s in [-1.0, 1.0] {
        // Half the cheek's length, from the yoke to 30 mm beyond P.
        let reach = (behind + 0.03) * 0.5;
        world[4].push(Piece::Block {
            centre: yoke + e[3] * reach + e[4] * (0.11 * s),
            half: Vector3::new(0.015, 0.06, reach),
            z: e[3],
            x: e[4],
        });
    }
    // Link 5: the wrist pitch housing at P.
    world[5].push(housing(p, e[4], 0.085, 0.17));
    let neck = p + tool_z * NECK_M.min((flange - p).norm() * 0.9);
    world[5].push(rod(p, neck, 0.065));
    // Link 6: the flange, the gripper body and two fingers reaching the gripper centre.
    world[6].push(rod(neck, flange, 0.055));
    gripper(&mut world[6], flange, tool_z, e[4], centre);
    world
}

/// Our gripper on the flange: its body and two fingers reaching the gripper centre, opening
/// along `side`.
fn gripper(
    body: &mut Vec<Piece>,
    flange: Point3<f64>,
    tool_z: Vector3<f64>,
    side: Vector3<f64>,
    centre: Point3<f64>,
) {
    body.push(rod(flange, flange + tool_z * 0.03, 0.09));
    body.push(Piece::Block {
        centre: flange + tool_z * 0.06,
        half: Vector3::new(0.11, 0.035, 0.03),
        z: tool_z,
        x: side,
    });
    for s in [-1.0, 1.0] {
        let base = flange + tool_z * 0.09 + side * (0.07 * s);
        let tip = centre + side * (0.05 * s);
        body.push(Piece::Block {
            centre: base + (tip - base) / 2.0,
            half: Vector3::new(0.012, 0.03, ((centre - base).dot(&tool_z) / 2.0).max(0.01)),
            z: tool_z,
            x: side,
        });
    }
}

/// Which bodies are the maker's shapes alone: given by the arm's URDF's collision elements, and
/// not link 6 (which carries our gripper).
#[must_use]
pub fn makers_bodies(model: &ArmModel) -> [bool; BODIES] {
    let mut out = [false; BODIES];
    if let Some(collision) = &model.collision {
        for (k, solids) in collision.bodies.iter().enumerate().take(6) {
            out[k] = !solids.is_empty();
        }
    }
    out
}

/// What the cell guards the arm with, in words: its URDF's collision elements (and our gripper),
/// or the shapes generated from its geometry.
#[must_use]
pub fn guarded_with(model: &ArmModel) -> String {
    match &model.collision {
        Some(c) => format!("{}, and the gripper's generated shape", c.source),
        None => "the shapes generated from its geometry".to_owned(),
    }
}

/// How many of link 6's pieces are the maker's (its URDF's collision elements): [`pieces`] puts
/// them first, our gripper after.
#[must_use]
pub fn makers_pieces_on_link6(model: &ArmModel) -> usize {
    model.collision.as_ref().map_or(0, |c| c.bodies[6].len())
}

/// The pieces of each body in its own frame (the base's is R0): they move with it. Those of the
/// arm's URDF's collision elements where it gives them (with the gripper on link 6), else the
/// generated ones.
#[must_use]
pub fn pieces(model: &ArmModel) -> [Vec<Piece>; BODIES] {
    let pose = model.forward(&Joints::zeros());
    let mut world = pieces_at_zero(model);
    for (k, body) in world.iter_mut().enumerate().skip(1) {
        let link_from_world = pose.world_from_link[k - 1].inverse();
        for piece in body.iter_mut() {
            *piece = piece.moved(&link_from_world);
        }
    }
    if let Some(collision) = &model.collision {
        for (k, (body, solids)) in world.iter_mut().zip(&collision.bodies).enumerate() {
            if solids.is_empty() {
                continue;
            }
            let kept =
                if k == 6 { body.split_off(LINK6_OWN_PIECES.min(body.len())) } else { vec![] };
            *body = solids.iter().map(Piece::of_solid).chain(kept).collect();
        }
    }
    world
}
