//! The JSON of a pose (SPEC §6), shared by `kin fk`, `kin ik` and `run --json`: millimetres and
//! degrees, the rotation's columns being R_A's axes in R0.

use nalgebra::Vector3;
use serde::Serialize;

use crate::memory::angles::{Angles1, Angles2};
use crate::robot::{ArmModel, Joints};

/// One pose of the arm, as printed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PoseJson {
    /// q1 … q6, degrees.
    pub joints_deg: [f64; 6],
    /// The wrist point P in R0, mm.
    pub p_mm: [f64; 3],
    /// The active OT point in R0, mm.
    pub tool_mm: [f64; 3],
    /// R_A's rotation in R0, rows; its columns are R_A's axes.
    pub rotation: [[f64; 3]; 3],
    /// The same rotation as a unit quaternion, w x y z.
    pub quaternion_wxyz: [f64; 4],
    /// ψ θ φ, degrees.
    pub angles1_deg: [f64; 3],
    /// α β γ, degrees.
    pub angles2_deg: [f64; 3],
    /// Simulated time since start, seconds (`run` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_s: Option<f64>,
}

/// Rounds to `decimals` and turns −0 into 0, so the JSON reads cleanly.
fn clean(v: f64, decimals: i32) -> f64 {
    let f = 10f64.powi(decimals);
    let r = (v * f).round() / f;
    if r == 0.0 { 0.0 } else { r }
}

impl PoseJson {
    /// The pose at joint angles `q` (radians), the active OT point being `tool_in_ra` (metres).
    #[must_use]
    pub fn new(
        model: &ArmModel,
        q: &Joints,
        tool_in_ra: &Vector3<f64>,
        time_s: Option<f64>,
    ) -> Self {
        let pose = model.forward(q);
        let p = pose.wrist();
        let tool = pose.point_in_world(tool_in_ra);
        let rotation = pose.rotation();
        let m = rotation.to_rotation_matrix().into_inner();
        // q and −q are the same rotation: print the one whose first non-zero component (as
        // printed) is positive.
        let c = rotation.coords;
        let rounded = [c.w, c.x, c.y, c.z].map(|v| clean(v, 12));
        let sign = match rounded.iter().find(|v| **v != 0.0) {
            Some(v) if *v < 0.0 => -1.0,
            _ => 1.0,
        };
        let a1 = Angles1::from_rotation(&rotation);
        let a2 = Angles2::from_rotation(&rotation);
        let mm = |v: f64| clean(v * 1000.0, 6);
        let deg = |v: f64| clean(v.to_degrees(), 6);
        // Angles of the two systems in (−180°, 180°]: a half turn reads 180, never −180.
        let angle = |v: f64| {
            let d = deg(v);
            if d <= -180.0 { d + 360.0 } else { d }
        };
        let unit = |v: f64| clean(v, 12);
        Self {
            joints_deg: std::array::from_fn(|i| deg(q[i])),
            p_mm: [mm(p.x), mm(p.y), mm(p.z)],
            tool_mm: [mm(tool.x), mm(tool.y), mm(tool.z)],
            rotation: std::array::from_fn(|r| std::array::from_fn(|c| unit(m[(r, c)]))),
            quaternion_wxyz: rounded.map(|v| clean(sign * v, 12)),
            angles1_deg: [angle(a1.psi), angle(a1.theta), angle(a1.phi)],
            angles2_deg: [angle(a2.alpha), angle(a2.beta), angle(a2.gamma)],
            time_s: time_s.map(|t| clean(t, 6)),
        }
    }
}
