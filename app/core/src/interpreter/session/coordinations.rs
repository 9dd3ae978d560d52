//! The stick coordinations in force and the paper's rules for combining them (IV.1): a position
//! group and an orientation group of up to three degrees of freedom each. A new stick command
//! first takes over the stick axes it reads from whatever read them; it then joins its group when
//! its directions are independent of those already there, and replaces the group otherwise.

use nalgebra::{Matrix3, Point3, Vector3};

use crate::control::strategy::{Dof, StickGuidance};

/// Which group a coordination belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// TRADRO, TRAPLA, the translation of MANUEL.
    Position,
    /// ROTAXE, ORIENT, the rotation of MANUEL.
    Orientation,
}

/// One stick command in force.
#[derive(Debug, Clone, PartialEq)]
pub struct StickCommand {
    /// What the console shows, e.g. `TRADRO Z TA00 (V) on stick 1 x`.
    pub label: String,
    /// Its group.
    pub group: Group,
    /// Its degrees of freedom, with their sticks.
    pub dofs: Vec<Dof>,
    /// For the position group: the point its line or plane passes through, R0, metres.
    pub origin: Option<Point3<f64>>,
    /// For the orientation group: the OT point turned about, R_A, metres.
    pub centre_in_ra: Option<Vector3<f64>>,
}

impl StickCommand {
    /// A command of the position group, its line or plane through `origin` (R0, metres).
    #[must_use]
    pub fn position(label: String, dofs: Vec<Dof>, origin: Point3<f64>) -> Self {
        Self { label, group: Group::Position, dofs, origin: Some(origin), centre_in_ra: None }
    }

    /// A command of the orientation group, turning about `centre_in_ra` (R_A, metres).
    #[must_use]
    pub fn orientation(label: String, dofs: Vec<Dof>, centre_in_ra: Vector3<f64>) -> Self {
        Self {
            label,
            group: Group::Orientation,
            dofs,
            origin: None,
            centre_in_ra: Some(centre_in_ra),
        }
    }
}

/// The stick commands in force.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CoordinationSet {
    commands: Vec<StickCommand>,
}

/// Directions with a Gram determinant below this are dependent.
const INDEPENDENT: f64 = 1e-6;

fn independent(dirs: &[Vector3<f64>]) -> bool {
    match dirs.len() {
        0 | 1 => true,
        2 => dirs[0].cross(&dirs[1]).norm_squared() > INDEPENDENT,
        3 => Matrix3::from_columns(dirs).determinant().powi(2) > INDEPENDENT,
        _ => false,
    }
}

impl CoordinationSet {
    /// Ends every stick coordination.
    pub fn clear(&mut self) {
        self.commands.clear();
    }

    /// The commands in force, in the order they were given.
    #[must_use]
    pub fn commands(&self) -> &[StickCommand] {
        &self.commands
    }

    /// Whether none is in force.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.commands.is_empty()
    }

    /// Adds a command by the combination rules; says what it replaced.
    pub fn add(&mut self, command: StickCommand) -> Vec<String> {
        let mut notes = Vec::new();
        let reads = |c: &StickCommand, d: &Dof| c.dofs.iter().any(|e| e.input == d.input);
        let (kept, taken): (Vec<_>, Vec<_>) = std::mem::take(&mut self.commands)
            .into_iter()
            .partition(|c| !command.dofs.iter().any(|d| reads(c, d)));
        for c in taken {
            notes.push(format!("  ends {} (its stick is taken)", c.label));
        }
        self.commands = kept;
        let mut group_dirs: Vec<Vector3<f64>> = self
            .commands
            .iter()
            .filter(|c| c.group == command.group)
            .flat_map(|c| c.dofs.iter().map(|d| d.direction))
            .collect();
        group_dirs.extend(command.dofs.iter().map(|d| d.direction));
        if !independent(&group_dirs) {
            let (kept, replaced): (Vec<_>, Vec<_>) = std::mem::take(&mut self.commands)
                .into_iter()
                .partition(|c| c.group != command.group);
            for c in replaced {
                notes.push(format!("  replaces {}", c.label));
            }
            self.commands = kept;
        } else if self.commands.iter().any(|c| c.group == command.group) {
            notes.push("  joins the group in force".to_owned());
        }
        self.commands.push(command);
        notes
    }

    /// The controller's stick guidance for the set, or `None` when it is empty.
    #[must_use]
    pub fn guidance(
        &self,
        point_in_ra: Vector3<f64>,
        full_speed_m_s: f64,
        full_turn_rad_s: f64,
    ) -> Option<StickGuidance> {
        if self.commands.is_empty() {
            return None;
        }
        let mut translation = [None; 3];
        let mut rotation = [None; 3];
        let (mut t, mut r) = (0, 0);
        for c in &self.commands {
            for d in &c.dofs {
                match c.group {
                    Group::Position if t < 3 => {
                        translation[t] = Some(*d);
                        t += 1;
                    }
                    Group::Orientation if r < 3 => {
                        rotation[r] = Some(*d);
                        r += 1;
                    }
                    _ => {}
                }
            }
        }
        let origin =
            self.commands.iter().find(|c| c.group == Group::Position).and_then(|c| c.origin);
        let centre_in_ra = self
            .commands
            .iter()
            .find(|c| c.group == Group::Orientation)
            .and_then(|c| c.centre_in_ra)
            .unwrap_or(point_in_ra);
        Some(StickGuidance {
            translation,
            rotation,
            point_in_ra,
            centre_in_ra,
            origin,
            full_speed_m_s,
            full_turn_rad_s,
        })
    }
}
