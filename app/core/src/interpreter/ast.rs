//! The commands of the language as the parser gives them to the evaluator: references and
//! numbers checked for form, with the spot of each word an error might point at.

use super::error::Spot;
use crate::memory::{ObstacleShape, TableKind};

/// A reference to an element, with where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Ref {
    /// Which table.
    pub table: TableKind,
    /// Its number.
    pub number: usize,
    /// Where it stands in the line.
    pub spot: Spot,
}

/// X, Y or Z of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// X.
    X,
    /// Y.
    Y,
    /// Z.
    Z,
}

impl Axis {
    /// 0, 1 or 2.
    #[must_use]
    pub fn index(self) -> usize {
        match self {
            Self::X => 0,
            Self::Y => 1,
            Self::Z => 2,
        }
    }

    /// "X", "Y" or "Z".
    #[must_use]
    pub fn name(self) -> &'static str {
        ["X", "Y", "Z"][self.index()]
    }
}

/// A direction: axis X, Y or Z of a trihedron of TA or TP (`X A 02`).
#[derive(Debug, Clone, PartialEq)]
pub struct Direction {
    /// Which axis.
    pub axis: Axis,
    /// The trihedron (TA or TP).
    pub trihedron: Ref,
}

/// How a coordination is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Stick deflection → speed.
    V,
    /// Stick travel → position over the reachable range.
    P,
    /// Automatic relative move.
    A,
}

/// How a new point is defined.
#[derive(Debug, Clone, PartialEq)]
pub enum PointDef {
    /// By coordinates, mm; `None` when left out (the console asks `COORDONNEE ?`).
    Coordinates(Option<[f64; 3]>),
    /// By teaching: the present position of an OT point (AB) or an absolute point in R_A (PI).
    Teach(Ref),
    /// An existing point shifted along X, Y or Z of its table's frame, mm.
    Shift(Ref, Axis, f64),
}

/// How a new trihedron is defined.
#[derive(Debug, Clone, PartialEq)]
pub enum TrihedronDef {
    /// By ψ θ φ (system 1), degrees.
    Angles1([f64; 3]),
    /// By α β γ (system 2), degrees.
    Angles2([f64; 3]),
    /// By teaching (the present attitude carrying a TP, or a TA seen from R_A).
    Teach(Ref),
    /// An existing trihedron turned about its own X, Y or Z, degrees.
    Turn(Ref, Axis, f64),
}

/// Where a new obstacle's centre is.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleAt {
    /// By coordinates in R0, mm.
    Coordinates([f64; 3]),
    /// At a point of MA.
    Point(Ref),
}

/// `MARGES di ds [pad]`: the distances (mm) with where each was written.
#[derive(Debug, Clone, PartialEq)]
pub struct MarginsArgs {
    /// di, the influence distance.
    pub influence: (f64, Spot),
    /// ds, the stop distance.
    pub stop: (f64, Spot),
    /// The padding, when given.
    pub padding: Option<(f64, Spot)>,
}

/// A motion command's common options.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Options {
    /// `V uu`: the speed, percent.
    pub speed: Option<(f64, Spot)>,
    /// `SUR s` (and a second stick for MANUEL), 1-based.
    pub sticks: Vec<(usize, Spot)>,
}

/// A one-axis coordination (TRADRO, ROTAXE): an optional point, a direction, a mode, a sign and,
/// in mode A, an amount.
#[derive(Debug, Clone, PartialEq)]
pub struct Axial {
    /// TRADRO's `MA ij` (the line passes through it), ROTAXE's `MP ij` (the centre).
    pub point: Option<Ref>,
    /// The direction of the line or axis.
    pub direction: Direction,
    /// V, P or A.
    pub mode: Mode,
    /// +1 or −1.
    pub sign: f64,
    /// The amount of mode A (mm or degrees, positive).
    pub amount: Option<f64>,
    /// `V uu`, `SUR s`.
    pub options: Options,
}

/// One command line. The fields are the command's arguments, as the variant's line shows them.
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs)]
pub enum Command {
    /// `EDITAB {PT|TR} {AB|PI}`.
    Editab { points: bool, absolute: bool },
    /// `EDITAB OB`.
    EditabOb,
    /// `SUPTAB {M|T} {A|P} ij`, `SUPTAB OB ij`.
    Suptab(Ref),
    /// `DEFIPT {AB|PI} …`.
    Defipt { absolute: bool, def: PointDef },
    /// `DEFITR {AB|PI} …`.
    Defitr { absolute: bool, def: TrihedronDef },
    /// `MODIPT {X|Y|Z} {A|P} ij ±uvw`.
    Modipt { target: Ref, axis: Axis, amount: f64 },
    /// `MODITR {X|Y|Z} {A|P} ij ±uvw`.
    Moditr { target: Ref, axis: Axis, amount: f64 },
    /// `COINCI [MP ij MA kl] [TP mm TA op] [V uu]`.
    Coinci { points: Option<(Ref, Ref)>, trihedra: Option<(Ref, Ref)>, options: Options },
    /// `TRADRO [MA ij] d {V|P|A} [±] [tuvw]`: the point is the line's.
    Tradro(Axial),
    /// `ROTAXE [MP ij] d {V|P|A} [±] [tuvw]`: the point is the centre.
    Rotaxe(Axial),
    /// `TRAPLA [MA ij] d1 d2 {V|P|A} [u v]`.
    Trapla {
        through: Option<Ref>,
        first: Direction,
        second: Direction,
        mode: Mode,
        amounts: Option<[f64; 2]>,
        options: Options,
    },
    /// `ORIENT [MP ij] {V|P|A} [ψ θ]`.
    Orient { centre: Option<Ref>, mode: Mode, amounts: Option<[f64; 2]>, options: Options },
    /// `MANUEL {A|P}`.
    Manuel { absolute: bool, options: Options },
    /// `ARTIC q1 … q6 [V uu]`, degrees, with where each angle was written.
    Artic { q: [f64; 6], spots: Vec<Spot>, options: Options },
    /// `STOP`.
    Stop,
    /// `REPRISE`: resume after a protective stop or a fault.
    Reprise,
    /// `ETAT`.
    Etat,
    /// `SAUVE file`.
    Sauve(String, Spot),
    /// `CHARGE file`.
    Charge(String, Spot),
    /// `MANCHE s x [y [z]] [T secs]`: stick 1-based, deflections in −1…1.
    Manche { stick: usize, axes: [f64; 3], secs: Option<f64> },
    /// `ATTEND secs`.
    Attend(f64),
    /// `DEFIOB {BOITE|CYLIND|SPHERE} {CO x y z | MA ij} sizes [TA kl] [NOM name] [MOBILE]`.
    Defiob {
        shape: ObstacleShape,
        at: ObstacleAt,
        trihedron: Option<Ref>,
        name: Option<String>,
        /// `MOBILE`: a part the gripper may take.
        movable: bool,
    },
    /// `DEFIOB MAILLE file.obj [{CO x y z | MA ij}] [TA kl] [NOM name] [MOBILE]`: the file as written,
    /// where it stands, and the placement of the mesh's own frame (R0 itself when none).
    DefiobMesh {
        file: String,
        file_spot: Spot,
        at: Option<ObstacleAt>,
        trihedron: Option<Ref>,
        name: Option<String>,
        /// `MOBILE`: a part the gripper may take.
        movable: bool,
    },
    /// `MODIOB {X|Y|Z} ij ±uvw`: a shift along X, Y or Z of R0, mm.
    Modiob { target: Ref, axis: Axis, amount: f64 },
    /// `PRISE OB ij`.
    Prise(Ref),
    /// `LACHE`, with where it was written.
    Lache(Spot),
    /// `MARGES [di ds [pad]]`: show or set the margins.
    Marges(Option<MarginsArgs>),
    /// `HELP [command]`.
    Help(Option<String>),
}
