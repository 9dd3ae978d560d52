//! How the console writes elements and the arm's state: millimetres with two decimals, degrees
//! with three, both angle systems where system 1 nears its singularity.

use nalgebra::{UnitQuaternion, Vector3};

use crate::memory::angles::{Angles1, Angles2};
use crate::memory::{Margins, Obstacle, ObstacleShape, TableKind};

/// `MA05 = (1200.00, -300.00, 500.00) mm`.
#[must_use]
pub fn point_line(table: TableKind, n: usize, p: &Vector3<f64>) -> String {
    format!("{table}{n:02} = ({}) mm", mm3(p))
}

/// Three coordinates in mm, two decimals.
#[must_use]
pub fn mm3(p: &Vector3<f64>) -> String {
    format!("{}, {}, {}", fixed(p.x, 2), fixed(p.y, 2), fixed(p.z, 2))
}

/// A number with `decimals`, never "-0.00".
#[must_use]
pub fn fixed(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

/// An angle in degrees, three decimals, in (−180, 180].
#[must_use]
pub fn deg(v: f64) -> String {
    let mut d = v.to_degrees();
    if d <= -180.0 + 5e-4 {
        d += 360.0;
    }
    fixed(d, 3)
}

/// The attitude in system 1, and system 2 as well when |θ| > 60° (or `both`).
#[must_use]
pub fn attitude(q: &UnitQuaternion<f64>, both: bool) -> String {
    let a = Angles1::from_rotation(q);
    let first = format!("ψθφ ({}, {}, {})°", deg(a.psi), deg(a.theta), deg(a.phi));
    if both || a.needs_second_system() {
        let b = Angles2::from_rotation(q);
        format!("{first}  αβγ ({}, {}, {})°", deg(b.alpha), deg(b.beta), deg(b.gamma))
    } else {
        first
    }
}

/// `TA02 = ψθφ (…)°` and, past 60°, system 2 on the same line.
#[must_use]
pub fn trihedron_line(table: TableKind, n: usize, q: &UnitQuaternion<f64>) -> String {
    format!("{table}{n:02} = {}", attitude(q, false))
}

/// `OB01 TABLE: box 600.0 × 1300.0 × 650.0 mm at (1500.00, 0.00, 325.00) mm, ψθφ (…)°`; a held
/// obstacle's centre and attitude are in R_A, and the line says so.
#[must_use]
pub fn obstacle_line(n: usize, o: &Obstacle) -> String {
    let head = format!("OB{n:02} {}: {}", o.name, o.shape.describe());
    let frame = if o.held { " in R_A" } else { "" };
    let mut line = match o.shape {
        ObstacleShape::Floor => return head,
        // A sphere's attitude changes nothing.
        ObstacleShape::Sphere { .. } => format!("{head} at ({}) mm{frame}", mm3(&o.centre)),
        _ => format!("{head} at ({}) mm{frame}, {}", mm3(&o.centre), attitude(&o.rotation, false)),
    };
    if o.movable {
        line.push_str(", movable");
    }
    if o.held {
        line.push_str(", held");
    }
    line
}

/// Obstacle `n` named `name` as the operator reads it: "TABLE (OB01)", or "OB04" when that is
/// its name too.
#[must_use]
pub fn obstacle_label(n: usize, name: &str) -> String {
    let number = format!("OB{n:02}");
    if name == number { number } else { format!("{name} ({number})") }
}

/// `margins: influence 150.00 mm, stop 20.00 mm, padding 10.00 mm`.
#[must_use]
pub fn margins_line(m: &Margins) -> String {
    format!(
        "margins: influence {} mm, stop {} mm, padding {} mm",
        fixed(m.influence_mm, 2),
        fixed(m.stop_mm, 2),
        fixed(m.padding_mm, 2)
    )
}

/// What the arm is doing, in words: "coincidence under way", "holding", "stopped", …
#[must_use]
pub fn motion_words(s: &crate::control::runtime::Snapshot) -> String {
    use crate::control::runtime::{Fault, MotionKind, MotionState};
    if let Some(fault) = s.fault {
        return match fault {
            Fault::Panicked | Fault::WorkerGone => "controller down".to_owned(),
            Fault::WorkerSilent => "controller not answering".to_owned(),
            Fault::NodeSilent => "controller node not heard (link down?)".to_owned(),
            _ => "held by a fault (REPRISE once it is cleared)".to_owned(),
        };
    }
    if s.stopped {
        return "stopped: protective stop (REPRISE resumes)".to_owned();
    }
    match (s.motion, s.motion_state) {
        (MotionKind::Coincide, MotionState::Running) => "coincidence under way".to_owned(),
        (MotionKind::Joints, MotionState::Running) => "joint move under way".to_owned(),
        (MotionKind::Sticks, _) => "following the sticks".to_owned(),
        (_, MotionState::Done) => "holding (the last motion reached its goal)".to_owned(),
        (_, MotionState::Blocked(r)) => format!("holding (the last motion was {r})"),
        (_, MotionState::Refused(r)) => format!("holding (the last motion was refused: {r})"),
        (_, MotionState::Stopped) => "holding (the last motion was ended)".to_owned(),
        _ => "holding".to_owned(),
    }
}

/// A body of the arm in words: "the base", "link 5", "the held part".
#[must_use]
pub fn body_words(body: usize) -> String {
    match body {
        0 => "the base".to_owned(),
        crate::cell::HELD => "the held part".to_owned(),
        k => format!("link {k}"),
    }
}

/// A pair of the cell in words, `obstacle` naming an obstacle by its number:
/// "19.6 mm from TABLE (OB01) by link 5".
#[must_use]
pub fn proximity_words(p: &crate::cell::Proximity, obstacle: impl Fn(usize) -> String) -> String {
    let other = match p.other {
        crate::cell::Other::Obstacle(n) => obstacle(n),
        crate::cell::Other::Body(b) => body_words(b),
    };
    format!("{} mm from {other} by {}", fixed(p.distance * 1e3, 1), body_words(p.body))
}
