//! The inverse kinematics of an arm, by the method its geometry allows, chosen once when the arm
//! is loaded: the spherical wrist's closed form (the paper's arm, the ortho-parallel family: KUKA,
//! ABB, Fanuc, Stäubli, Yaskawa, …), the UR's closed form for its offset wrist, else a numerical
//! search from many starts, which says it may not have found every solution.

use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

use super::offset_wrist::OffsetWrist;
use super::search::Search;
use super::{IkError, IkSolution, IkSolutions, SphericalWrist};
use crate::robot::model::isometry_is_finite;
use crate::robot::{ArmModel, Joints};

/// A search's solution from a joint vector is taken as the nearest when no joint moved farther
/// than this, radians (the search may otherwise have crossed to another branch).
pub const NEAR_RAD: f64 = 0.5;

/// How an arm's inverse kinematics is solved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum IkMethod {
    /// The closed form of a spherical wrist on an ortho-parallel arm: every solution.
    SphericalWrist,
    /// The closed form of a UR's offset wrist (axes 2, 3 and 4 parallel): every solution.
    OffsetWrist,
    /// A numerical search from many starts: the solutions it found.
    Search,
}

impl IkMethod {
    /// What the operator reads.
    #[must_use]
    pub fn words(self) -> &'static str {
        match self {
            Self::SphericalWrist => "closed form of the spherical wrist (every solution)",
            Self::OffsetWrist => "closed form of the UR's offset wrist (every solution)",
            Self::Search => "numerical search from several starts (it may not find every solution)",
        }
    }
}

#[derive(Debug, Clone)]
enum Method {
    Spherical(Box<SphericalWrist>),
    Offset(Box<OffsetWrist>),
    Search(Box<Search>),
}

/// The inverse kinematics of one arm, prepared once.
#[derive(Debug, Clone)]
pub struct IkSolver {
    method: Method,
}

impl IkSolver {
    /// Prepares the inverse kinematics of an arm: a closed form where its geometry has one, else
    /// the numerical search.
    #[must_use]
    pub fn new(model: &ArmModel) -> Self {
        let method = if let Some(closed) = SphericalWrist::new(model) {
            Method::Spherical(Box::new(closed))
        } else if let Some(closed) = OffsetWrist::new(model) {
            Method::Offset(Box::new(closed))
        } else {
            Method::Search(Box::new(Search::new(model)))
        };
        Self { method }
    }

    /// The method it uses.
    #[must_use]
    pub fn method(&self) -> IkMethod {
        match self.method {
            Method::Spherical(_) => IkMethod::SphericalWrist,
            Method::Offset(_) => IkMethod::OffsetWrist,
            Method::Search(_) => IkMethod::Search,
        }
    }

    /// Every solution within the joint limits that puts R_A at `world_from_ra`, the whole-turn
    /// aliases of every joint included (those the search found, for an arm without a closed form:
    /// see [`IkSolutions::is_every_solution`]).
    ///
    /// # Errors
    /// [`IkError::OutOfReach`] when the wrist point cannot be reached, [`IkError::JointLimit`]
    /// when every solution leaves some joint's limits (the nearest miss named),
    /// [`IkError::NotFound`] when the search converged from no start.
    pub fn solve(&self, world_from_ra: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        if !isometry_is_finite(world_from_ra) {
            return Err(IkError::NotFinite);
        }
        match &self.method {
            Method::Spherical(closed) => closed.solve(world_from_ra),
            Method::Offset(closed) => closed.solve(world_from_ra),
            Method::Search(search) => search.solve(world_from_ra),
        }
    }

    /// The solution within the limits nearest to `q` (largest joint difference): the one a motion
    /// from `q` follows. For the search, the one found from `q` itself when it lies within
    /// [`NEAR_RAD`] of it in every joint, else the nearest of the full search's.
    #[must_use]
    pub fn nearest(&self, world_from_ra: &Isometry3<f64>, q: &Joints) -> Option<IkSolution> {
        if !isometry_is_finite(world_from_ra) {
            return None;
        }
        if let Method::Search(search) = &self.method
            && let Some(found) = search.from(world_from_ra, q)
            && (found.q - q).amax() <= NEAR_RAD
        {
            return Some(found);
        }
        self.solve(world_from_ra).ok()?.nearest_to(q)
    }

    /// Whether some solution within the limits reaches `world_from_ra`: for the closed forms,
    /// [`Self::solve`]; for the search, a bounded one (from `from`, then from a few of its starts),
    /// cheap enough for the controller to ask before each motion.
    ///
    /// # Errors
    /// As [`Self::solve`].
    pub fn reachable(&self, world_from_ra: &Isometry3<f64>, from: &Joints) -> Result<(), IkError> {
        if !isometry_is_finite(world_from_ra) {
            return Err(IkError::NotFinite);
        }
        match &self.method {
            Method::Search(search) => search.reach(world_from_ra, from),
            Method::Spherical(_) | Method::Offset(_) => self.solve(world_from_ra).map(|_| ()),
        }
    }
}

impl ArmModel {
    /// Every IK solution within limits for R_A at `world_from_ra`.
    ///
    /// # Errors
    /// As [`IkSolver::solve`].
    pub fn inverse(&self, world_from_ra: &Isometry3<f64>) -> Result<IkSolutions, IkError> {
        IkSolver::new(self).solve(world_from_ra)
    }

    /// The pose of R_A that puts a point of the end effector (`point_in_ra`) at `point` with
    /// R_A's rotation `rotation`.
    #[must_use]
    pub fn ra_for_point(
        point: &Point3<f64>,
        rotation: &UnitQuaternion<f64>,
        point_in_ra: &Vector3<f64>,
    ) -> Isometry3<f64> {
        let wrist = point - rotation * point_in_ra;
        Isometry3::from_parts(wrist.coords.into(), *rotation)
    }
}
