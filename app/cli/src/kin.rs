//! `teleassist kin fk q1 … q6` and `teleassist kin ik x y z ψ θ φ`.

use std::io::Write;

use clap::Subcommand;
use nalgebra::{Point3, Vector3};

use super::{PoseJson, finite};
use crate::memory::angles::Angles1;
use crate::robot::{ArmModel, Joints};

#[derive(Debug, Subcommand)]
pub(super) enum Kin {
    /// Forward kinematics: P, the gripper centre, R_A's rotation and quaternion for six joint
    /// angles in degrees.
    Fk {
        /// q1 … q6, degrees.
        #[arg(num_args = 6, required = true, allow_negative_numbers = true, value_parser = finite,
              value_names = ["Q1", "Q2", "Q3", "Q4", "Q5", "Q6"])]
        q: Vec<f64>,
    },
    /// Inverse kinematics: every solution within the joint limits that puts the gripper centre at
    /// x y z (mm) with R_A at the angles ψ θ φ (degrees, system 1).
    Ik {
        /// x y z (mm) ψ θ φ (degrees).
        #[arg(num_args = 6, required = true, allow_negative_numbers = true, value_parser = finite,
              value_names = ["X", "Y", "Z", "PSI", "THETA", "PHI"])]
        target: Vec<f64>,
    },
}

pub(super) fn run(kin: &Kin, model: &ArmModel, out: &mut dyn Write) -> anyhow::Result<u8> {
    match kin {
        Kin::Fk { q } => {
            let q = Joints::from_fn(|i, _| q[i].to_radians());
            let json = PoseJson::new(model, &q, &model.gripper_centre_in_ra, None);
            writeln!(out, "{}", serde_json::to_string(&json)?)?;
            Ok(0)
        }
        Kin::Ik { target } => {
            let point = Point3::new(target[0], target[1], target[2]) / 1000.0;
            let angles = Angles1 {
                psi: target[3].to_radians(),
                theta: target[4].to_radians(),
                phi: target[5].to_radians(),
            };
            let tool: Vector3<f64> = model.gripper_centre_in_ra;
            let ra = ArmModel::ra_for_point(&point, &angles.to_rotation(), &tool);
            let solver = crate::robot::IkSolver::new(model);
            match solver.solve(&ra) {
                Ok(solutions) => {
                    if !solutions.is_every_solution() {
                        eprintln!(
                            "note: {} has no closed form: these are the solutions found by a {}",
                            model.name,
                            solver.method().words()
                        );
                    }
                    // One solution a line: a JSON list that reads and diffs well.
                    let mut lines = Vec::new();
                    for s in solutions.as_slice() {
                        lines
                            .push(serde_json::to_string(&PoseJson::new(model, &s.q, &tool, None))?);
                    }
                    writeln!(out, "[\n  {}\n]", lines.join(",\n  "))?;
                    Ok(0)
                }
                Err(e) => {
                    // The empty list is the answer on stdout; the reason goes to stderr.
                    writeln!(out, "[]")?;
                    Err(anyhow::anyhow!("no solution within the joint limits: {e}"))
                }
            }
        }
    }
}
