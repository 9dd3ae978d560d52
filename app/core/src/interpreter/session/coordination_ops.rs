//! TRADRO, ROTAXE, TRAPLA, ORIENT and MANUEL as the interpreter carries them out: it resolves
//! their references (points, trihedra, centres) in the memory at the present pose, asks the
//! strategy level for the coordination's geometry (one file each there), computes the reachable
//! range of mode P, and runs mode A as a relative move or joins the stick command to the
//! coordinations in force.

use nalgebra::{Point3, UnitQuaternion, Vector3};

use super::Session;
use super::coordinations::StickCommand;
use super::events::Commit;
use super::motion_ops::RelativeMove;
use super::reach::{line_range, turn_range};
use super::report::{fixed, mm3};
use crate::control::runtime::{ControllerPort, Motion};
use crate::control::strategy::{
    Dof, StickInput, axis_dof, line_dof, line_target, manual_dofs, plane_dofs, plane_target,
    pointing_axes, pointing_dofs, project_on_line, project_on_plane, repointed, spans_a_plane,
    turned,
};
use crate::interpreter::ast::{Axial, Command, Direction, Mode, Options, Ref};
use crate::interpreter::error::{InterpretError, Spot};
use crate::memory::TableKind;
use crate::robot::{ArmPose, Joints};

type Answer = Result<Vec<String>, InterpretError>;

const AXIS_NAMES: [&str; 3] = ["x", "y", "z"];
const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

fn direction_name(d: &Direction, sign: f64) -> String {
    let minus = if sign < 0.0 { "−" } else { "" };
    format!("{minus}{} {}{:02}", d.axis.name(), d.trihedron.table, d.trihedron.number)
}

/// The stick a command reads (0-based): its `SUR s` (the `which`-th), else `default`.
fn stick(options: &Options, which: usize, default: usize) -> usize {
    options.sticks.get(which).map_or(default, |(s, _)| s - 1)
}

/// ` (V) on stick 1 x` or ` (P over -300.0 … 410.0 mm) on stick 2 x, 2 y`.
fn mode_text(
    range: Option<(f64, f64)>,
    unit: &str,
    scale: f64,
    stick: usize,
    axes: &[usize],
) -> String {
    let sticks: Vec<String> =
        axes.iter().map(|a| format!("{} {}", stick + 1, AXIS_NAMES[*a])).collect();
    let drive = match range {
        Some((below, above)) => {
            format!("P over {} … {} {unit}", fixed(below * scale, 1), fixed(above * scale, 1))
        }
        None => "V".to_owned(),
    };
    format!(" ({drive}) on stick {}", sticks.join(", "))
}

/// Where the arm is when a coordination starts.
struct Here {
    pose: ArmPose,
    q: Joints,
    tool: Vector3<f64>,
    point: Point3<f64>,
    attitude: UnitQuaternion<f64>,
}

impl<P: ControllerPort> Session<P> {
    pub(super) fn coordination(&mut self, command: Command) -> Answer {
        let q = self.port.latest().joints;
        let pose = self.model.forward(&q);
        let tool = self.tool_m();
        let here =
            Here { q, tool, point: pose.point_in_world(&tool), attitude: pose.rotation(), pose };
        match command {
            Command::Tradro(axial) => self.tradro(&here, &axial),
            Command::Rotaxe(axial) => self.rotaxe(&here, &axial),
            Command::Trapla { through, first, second, mode, amounts, options } => {
                self.trapla(&here, through.as_ref(), [&first, &second], mode, amounts, &options)
            }
            Command::Orient { centre, mode, amounts, options } => {
                self.orient(&here, centre.as_ref(), mode, amounts, &options)
            }
            Command::Manuel { absolute, options } => self.manuel(&here, absolute, &options),
            _ => Ok(Vec::new()),
        }
    }

    /// Mode A of a translation: the active OT point to `target`, the attitude held.
    fn translate_to(
        &mut self,
        h: &Here,
        (command, spot): (&str, &Spot),
        target: Point3<f64>,
        what: String,
        options: &Options,
    ) -> Answer {
        let mv =
            RelativeMove { command, spot, point_in_ra: h.tool, target, rotation: h.attitude, what };
        self.relative_move(&mv, options, None)
    }

    fn tradro(&mut self, h: &Here, axial: &Axial) -> Answer {
        let Axial { point: through, direction, mode, sign, amount, options } = axial;
        let d = self.direction_in_world(direction, &h.pose, "TRADRO")? * *sign;
        let origin =
            through.as_ref().map_or(Ok(h.point), |ma| self.absolute_point_m(ma, "TRADRO"))?;
        let start = project_on_line(&h.point, &origin, &d);
        let what = format!("along {}", direction_name(direction, *sign));
        if *mode == Mode::A {
            let t = amount.unwrap_or(0.0) / 1e3;
            let what = format!("{what} by {} mm", fixed(t * 1e3, 2));
            return self.translate_to(
                h,
                ("TRADRO", &direction.trihedron.spot),
                line_target(&start, &d, t),
                what,
                options,
            );
        }
        let range = (*mode == Mode::P)
            .then(|| line_range(&self.model, &h.q, &h.tool, &start, &d, &h.attitude));
        let s = stick(options, 0, 0);
        let label = format!(
            "TRADRO {what} through ({}) mm{}",
            mm3(&(origin.coords * 1e3)),
            mode_text(range, "mm", 1e3, s, &[0])
        );
        let dofs = vec![line_dof(&d, StickInput { stick: s, axis: 0 }, range)];
        self.stick_command(vec![StickCommand::position(label, dofs, origin)], options, None)
    }

    fn rotaxe(&mut self, h: &Here, axial: &Axial) -> Answer {
        let Axial { point: centre, direction, mode, sign, amount, options } = axial;
        let centre_mp = centre
            .as_ref()
            .map(|r| r.number)
            .or(self.last_centre)
            .unwrap_or(self.memory.active_tool);
        let spot =
            centre.as_ref().map_or_else(|| direction.trihedron.spot.clone(), |r| r.spot.clone());
        let c_ra =
            self.ot_point_m(&Ref { table: TableKind::Mp, number: centre_mp, spot }, "ROTAXE")?;
        let c_world = h.pose.point_in_world(&c_ra);
        let axis = self.direction_in_world(direction, &h.pose, "ROTAXE")? * *sign;
        let what = format!("about {} through MP{centre_mp:02}", direction_name(direction, *sign));
        if *mode == Mode::A {
            let angle = amount.unwrap_or(0.0);
            if angle > 180.0 {
                return Err(direction
                    .trihedron
                    .spot
                    .error("ROTAXE", "a turn in mode A is at most 180°; chain two"));
            }
            let what = format!("{what} by {}°", fixed(angle, 2));
            let rotation = turned(&h.attitude, &axis, angle.to_radians());
            let mv = RelativeMove {
                command: "ROTAXE",
                spot: &direction.trihedron.spot,
                point_in_ra: c_ra,
                target: c_world,
                rotation,
                what,
            };
            self.relative_move(&mv, options, Some(centre_mp))
        } else {
            let range = (*mode == Mode::P)
                .then(|| turn_range(&self.model, &h.q, &c_ra, &c_world, &axis, &h.attitude));
            let s = stick(options, 0, 0);
            let label = format!("ROTAXE {what}{}", mode_text(range, "°", DEG_PER_RAD, s, &[0]));
            let dofs = vec![axis_dof(&axis, StickInput { stick: s, axis: 0 }, range)];
            self.stick_command(
                vec![StickCommand::orientation(label, dofs, c_ra)],
                options,
                Some(centre_mp),
            )
        }
    }

    fn trapla(
        &mut self,
        h: &Here,
        through: Option<&Ref>,
        directions: [&Direction; 2],
        mode: Mode,
        amounts: Option<[f64; 2]>,
        options: &Options,
    ) -> Answer {
        let [first, second] = directions;
        let d1 = self.direction_in_world(first, &h.pose, "TRAPLA")?;
        let d2 = self.direction_in_world(second, &h.pose, "TRAPLA")?;
        if !spans_a_plane(&d1, &d2) {
            return Err(second
                .trihedron
                .spot
                .error("TRAPLA", "the two directions are parallel: they span no plane"));
        }
        let origin = through.map_or(Ok(h.point), |ma| self.absolute_point_m(ma, "TRAPLA"))?;
        let start = project_on_plane(&h.point, &origin, &d1, &d2);
        let what =
            format!("in the plane {}, {}", direction_name(first, 1.0), direction_name(second, 1.0));
        if mode == Mode::A {
            let [u, v] = amounts.unwrap_or([0.0, 0.0]);
            let what = format!("{what} by ({}, {}) mm", fixed(u, 2), fixed(v, 2));
            let target = plane_target(&start, &d1, &d2, (u / 1e3, v / 1e3));
            return self.translate_to(h, ("TRAPLA", &first.trihedron.spot), target, what, options);
        }
        let s = stick(options, 0, 0);
        let ranges = [d1, d2].map(|d| {
            (mode == Mode::P)
                .then(|| line_range(&self.model, &h.q, &h.tool, &start, &d, &h.attitude))
        });
        let label = format!(
            "TRAPLA {what} through ({}) mm{}",
            mm3(&(origin.coords * 1e3)),
            mode_text(ranges[0], "mm", 1e3, s, &[0, 1])
        );
        let dofs = plane_dofs(&d1, &d2, s, ranges).to_vec();
        self.stick_command(vec![StickCommand::position(label, dofs, origin)], options, None)
    }

    fn orient(
        &mut self,
        h: &Here,
        centre: Option<&Ref>,
        mode: Mode,
        amounts: Option<[f64; 2]>,
        options: &Options,
    ) -> Answer {
        let centre_mp = centre.map_or(self.memory.active_tool, |r| r.number);
        let spot = centre.map_or(Spot { word: "ORIENT".into(), column: 1 }, |r| r.spot.clone());
        let c_ra = self.ot_point_m(
            &Ref { table: TableKind::Mp, number: centre_mp, spot: spot.clone() },
            "ORIENT",
        )?;
        let c_world = h.pose.point_in_world(&c_ra);
        let what = format!("pointing about MP{centre_mp:02}");
        if mode == Mode::A {
            let [psi, theta] = amounts.unwrap_or([0.0, 0.0]);
            let what = format!("{what} by ψ {}°, θ {}°", fixed(psi, 2), fixed(theta, 2));
            let rotation = repointed(&h.attitude, psi.to_radians(), theta.to_radians());
            let mv = RelativeMove {
                command: "ORIENT",
                spot: &spot,
                point_in_ra: c_ra,
                target: c_world,
                rotation,
                what,
            };
            return self.relative_move(&mv, options, None);
        }
        let s = stick(options, 0, 0);
        let (azimuth, elevation) = pointing_axes(&h.attitude);
        let ranges = [azimuth, elevation].map(|a| {
            (mode == Mode::P)
                .then(|| turn_range(&self.model, &h.q, &c_ra, &c_world, &a, &h.attitude))
        });
        let label = format!("ORIENT {what}{}", mode_text(ranges[0], "°", DEG_PER_RAD, s, &[0, 1]));
        let dofs = pointing_dofs(&h.attitude, s, ranges).to_vec();
        self.stick_command(vec![StickCommand::orientation(label, dofs, c_ra)], options, None)
    }

    fn manuel(&mut self, h: &Here, absolute: bool, options: &Options) -> Answer {
        let (ts, rs) = (stick(options, 0, 0), stick(options, 1, 1));
        if ts == rs {
            let spot = options
                .sticks
                .first()
                .map_or(Spot { word: "SUR".into(), column: 1 }, |(_, s)| s.clone());
            return Err(spot.error("MANUEL", "translation and rotation need two different sticks"));
        }
        let frame = if absolute { "R0" } else { "R_A" };
        let label = format!("MANUEL translation in {frame} on stick {}", ts + 1);
        let translation: Vec<Dof> = manual_dofs(ts, !absolute).to_vec();
        let translation = StickCommand::position(label, translation, h.point);
        let label = format!("MANUEL rotation in {frame} on stick {}", rs + 1);
        let rotation: Vec<Dof> = manual_dofs(rs, !absolute).to_vec();
        let rotation = StickCommand::orientation(label, rotation, h.tool);
        self.stick_command(vec![translation, rotation], options, None)
    }

    /// Joins stick commands to the set in force and sends the controller the new guidance; the
    /// set changes once the controller accepts it (a refusal leaves it as it was).
    fn stick_command(
        &mut self,
        commands: Vec<StickCommand>,
        options: &Options,
        centre: Option<usize>,
    ) -> Answer {
        let speed = self.speed(options);
        let word =
            commands.first().and_then(|c| c.label.split(' ').next()).unwrap_or_default().to_owned();
        // On the newest set sent, even if the controller has not answered yet.
        let mut set = self.pending_coordinations().unwrap_or_else(|| self.coordinations.clone());
        let mut lines = Vec::new();
        for command in commands {
            lines.push(command.label.clone());
            lines.extend(set.add(command));
        }
        let m = &self.model.motion;
        let (full_speed, full_turn) =
            (m.stick_speed_m_s * speed / 100.0, m.max_turn_rad_s * speed / 100.0);
        let Some(guidance) = set.guidance(self.tool_m(), full_speed, full_turn) else {
            return Ok(lines);
        };
        let commit = Commit { speed: Some(speed), centre, coordinations: set, ..Commit::default() };
        let spot = Spot { word: word.clone(), column: 1 };
        self.run_motion(&Motion::Sticks(guidance), (&word, &spot), &lines.join("\n"), commit)
    }
}
