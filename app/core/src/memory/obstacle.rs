//! The fifth table's elements, OB: the obstacles of the work cell (SPEC §7). Each has a name, a
//! shape and a pose: a centre (mm) and a rotation, in R0, or in R_A while the gripper holds it
//! (`PRISE`). OB00 is the floor (the half-space under z = 0 of R0), always there. The distances
//! the controller keeps from them are the [`Margins`].

use nalgebra::{UnitQuaternion, Vector3};

use super::Element;

/// The shape of an obstacle, in its own frame (centred on its centre), millimetres.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum ObstacleShape {
    /// The half-space under the plane z = 0 of its frame (the floor).
    Floor,
    /// A box of these sides along its X, Y and Z.
    Box {
        /// The sides, mm.
        size: Vector3<f64>,
    },
    /// A cylinder along its Z.
    Cylinder {
        /// Radius, mm.
        radius: f64,
        /// Height, mm.
        height: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, mm.
        radius: f64,
    },
    /// A mesh read from an OBJ file (`DEFIOB MAILLE`), as the convex pieces it decomposes into.
    Mesh {
        /// The file it was read from, as given (for the operator; the pieces are what counts).
        source: String,
        /// Each piece's vertices, mm, in the obstacle's frame: the piece is their convex hull.
        pieces: Vec<Vec<Vector3<f64>>>,
    },
}

/// The longest file name a mesh obstacle keeps, characters.
pub const MAX_SOURCE_CHARS: usize = 200;

impl ObstacleShape {
    /// What the shape is, in words, with its sizes.
    #[must_use]
    pub fn describe(&self) -> String {
        let f = |v: f64| format!("{v:.1}");
        match self {
            Self::Floor => "the floor (z = 0)".to_owned(),
            Self::Box { size } => format!("box {} × {} × {} mm", f(size.x), f(size.y), f(size.z)),
            Self::Cylinder { radius, height } => {
                format!("cylinder r {} mm, h {} mm", f(*radius), f(*height))
            }
            Self::Sphere { radius } => format!("sphere r {} mm", f(*radius)),
            Self::Mesh { source, pieces } => {
                let (lo, hi) = extent(pieces);
                let size = hi - lo;
                let count = if pieces.len() == 1 {
                    "1 convex piece".to_owned()
                } else {
                    format!("{} convex pieces", pieces.len())
                };
                format!("mesh {source}, {count}, {} × {} × {} mm", f(size.x), f(size.y), f(size.z))
            }
        }
    }

    /// The radius of the smallest sphere about its centre that holds it, mm (infinite for the
    /// floor): what a gripper would have to close round.
    #[must_use]
    pub fn bounding_radius_mm(&self) -> f64 {
        match self {
            Self::Floor => f64::INFINITY,
            Self::Box { size } => size.norm() / 2.0,
            Self::Cylinder { radius, height } => radius.hypot(height / 2.0),
            Self::Sphere { radius } => *radius,
            Self::Mesh { pieces, .. } => {
                pieces.iter().flatten().map(nalgebra::Vector3::norm).fold(0.0, f64::max)
            }
        }
    }

    /// How many vertices its convex pieces have (none but a mesh's).
    #[must_use]
    pub fn mesh_vertices(&self) -> usize {
        match self {
            Self::Mesh { pieces, .. } => pieces.iter().map(Vec::len).sum(),
            _ => 0,
        }
    }

    /// Whether its sizes are finite and positive.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        let ok = |v: f64| v.is_finite() && v > 0.0 && v <= MAX_EXTENT_MM;
        match self {
            Self::Floor => true,
            Self::Box { size } => size.iter().all(|v| ok(*v)),
            Self::Cylinder { radius, height } => ok(*radius) && ok(*height),
            Self::Sphere { radius } => ok(*radius),
            Self::Mesh { source, pieces } => {
                let total: usize = pieces.iter().map(Vec::len).sum();
                source.chars().count() <= MAX_SOURCE_CHARS
                    && !source.chars().any(char::is_control)
                    && !pieces.is_empty()
                    && pieces.len() <= crate::cell::mesh::MAX_PIECES
                    && total <= crate::cell::mesh::MAX_PIECE_VERTICES
                    && pieces.iter().all(|p| p.len() >= 4)
                    && pieces
                        .iter()
                        .flatten()
                        .all(|v| v.iter().all(|c| c.is_finite() && c.abs() <= MAX_EXTENT_MM))
            }
        }
    }
}

/// The corners of the box that holds every piece's vertices, mm (zero for none).
#[must_use]
pub fn extent(pieces: &[Vec<Vector3<f64>>]) -> (Vector3<f64>, Vector3<f64>) {
    let mut points = pieces.iter().flatten();
    let Some(first) = points.next() else { return (Vector3::zeros(), Vector3::zeros()) };
    points.fold((*first, *first), |(lo, hi), v| (lo.inf(v), hi.sup(v)))
}

/// The longest name an obstacle may have, characters.
pub const MAX_NAME_CHARS: usize = 24;

/// Whether `name` may name an obstacle: 1 to [`MAX_NAME_CHARS`] characters, a letter first, then
/// letters, digits, `_` or `-` (one word of the command line, without `#`).
#[must_use]
pub fn is_valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(char::is_alphabetic)
        && chars.all(|c| c.is_alphanumeric() || c == '_' || c == '-')
        && name.chars().count() <= MAX_NAME_CHARS
}

/// An obstacle of the work cell.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its name, as the operator reads it ("TABLE").
    pub name: String,
    /// Its shape.
    pub shape: ObstacleShape,
    /// Its centre, mm: in R0, or in R_A when `held`.
    pub centre: Vector3<f64>,
    /// Its attitude: of R0, or of R_A when `held`.
    pub rotation: UnitQuaternion<f64>,
    /// Held by the gripper (`PRISE`): it moves with R_A.
    pub held: bool,
    /// A part the gripper may take (`DEFIOB … MOBILE`); a controller node lets a console take
    /// only its own obstacles so marked.
    pub movable: bool,
}

impl Obstacle {
    /// The floor, OB00.
    #[must_use]
    pub fn floor() -> Self {
        Self {
            name: "FLOOR".to_owned(),
            shape: ObstacleShape::Floor,
            centre: Vector3::zeros(),
            rotation: UnitQuaternion::identity(),
            held: false,
            movable: false,
        }
    }
}

impl Element for Obstacle {
    const WHAT: &'static str = "an obstacle's size or place";
    fn is_valid(&self) -> bool {
        self.shape.is_valid()
            && self.centre.is_valid()
            && self.centre.iter().all(|v| v.abs() <= MAX_EXTENT_MM)
            && self.rotation.is_valid()
    }
}

/// The largest size and the farthest centre of an obstacle, mm (100 m: a work cell).
pub const MAX_EXTENT_MM: f64 = 100_000.0;

/// The least distance between di and ds, mm.
pub const MIN_BAND_MM: f64 = 50.0;

/// The distances the controller keeps from the obstacles (`MARGES di ds pad`), mm.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Margins {
    /// Inside this distance the approach is slowed (the velocity damper's d_i).
    pub influence_mm: f64,
    /// At this distance the controller takes a protective stop (d_s, beyond the padding).
    pub stop_mm: f64,
    /// The padding around the arm's shapes.
    pub padding_mm: f64,
}

impl Default for Margins {
    fn default() -> Self {
        Self { influence_mm: 150.0, stop_mm: 20.0, padding_mm: 10.0 }
    }
}

/// The fastest motion, as a share of its speed, while the margins are fine ([`Margins::is_fine`]):
/// V 10.
pub const FINE_SPEED_FRACTION: f64 = 0.10;

impl Margins {
    /// The margins a pair is judged at: these, or, for a pair of the arm with itself (`own`),
    /// each no more than the default's (the arm's own shapes are its maker's; see
    /// `cell::proximity::own_stop`).
    #[must_use]
    pub fn for_pair(&self, own: bool) -> Self {
        if !own {
            return *self;
        }
        let d = Self::default();
        Self {
            influence_mm: self.influence_mm.min(d.influence_mm),
            stop_mm: self.stop_mm.min(d.stop_mm),
            padding_mm: self.padding_mm.min(d.padding_mm),
        }
    }

    /// Whether they are finer than the usual ones (a stop distance or a padding under the
    /// defaults): margins for a grasp, under which automatic motions go at
    /// [`FINE_SPEED_FRACTION`] at most, at every port.
    #[must_use]
    pub fn is_fine(&self) -> bool {
        let usual = Self::default();
        self.stop_mm < usual.stop_mm || self.padding_mm < usual.padding_mm
    }

    /// Whether they make sense: finite, 0 ≤ pad, 0 < ds, and di at least [`MIN_BAND_MM`]
    /// beyond ds (at most 2 m), so that a pair always crosses the band where the approach is
    /// slowed before it reaches ds: the arm moves at most 30 mm in a strategy period.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        let finite =
            [self.influence_mm, self.stop_mm, self.padding_mm].iter().all(|v| v.is_finite());
        finite
            && self.padding_mm >= 0.0
            && self.stop_mm > 0.0
            && self.influence_mm - self.stop_mm >= MIN_BAND_MM
            && self.influence_mm <= 2000.0
    }
}
