//! The work cell's commands (SPEC §7): list the obstacles, define one (a box, a cylinder, a
//! sphere, centred by coordinates or on a point of MA, turned by a trihedron of TA), shift one,
//! take one in the gripper and set it down, set the margins. Each computes the new element
//! completely before it touches the table, and tells the controller the cell changed.
//!
//! PRISE and LACHE convert the obstacle's pose between R0 and R_A with the arm's present pose
//! (the controller's latest snapshot, as DEFIPT PI AP does): held, it moves with the gripper.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};

use super::report::{margins_line, obstacle_line};
use super::{Session, element_error};
use crate::cell::Other;
use crate::control::runtime::ControllerPort;
use crate::interpreter::ast::{Axis, MarginsArgs, ObstacleAt, Ref};
use crate::interpreter::error::{InterpretError, Spot};
use crate::memory::{Element, Margins, Obstacle, ObstacleShape};

type Answer = Result<Vec<String>, InterpretError>;

/// A point of R0 (mm) in R_A at `world_from_ra` (metres).
fn in_ra(world_from_ra: &Isometry3<f64>, p_mm: &Vector3<f64>) -> Vector3<f64> {
    world_from_ra
        .rotation
        .inverse_transform_vector(&(p_mm - world_from_ra.translation.vector * 1e3))
}

/// A point of R_A (mm) in R0 at `world_from_ra` (metres).
fn in_world(world_from_ra: &Isometry3<f64>, p_mm: &Vector3<f64>) -> Vector3<f64> {
    world_from_ra.rotation * p_mm + world_from_ra.translation.vector * 1e3
}

fn whole_line(command: &str) -> Spot {
    Spot { word: command.to_owned(), column: 1 }
}

impl<P: ControllerPort> Session<P> {
    pub(super) fn editab_ob(&self) -> Vec<String> {
        let ob = &self.memory.ob;
        let count =
            if ob.len() == 1 { "1 element".to_owned() } else { format!("{} elements", ob.len()) };
        let mut out = vec![format!("OB — obstacles, mm and degrees ({count})")];
        out.extend(ob.iter().map(|(n, o)| obstacle_line(n, o)));
        out.push(margins_line(&self.memory.margins));
        out
    }

    /// An obstacle put within the stop distance of the arm, where nothing would be allowed to
    /// move toward it and no stop would come, is refused.
    fn clear_of_arm(
        &mut self,
        n: usize,
        o: &Obstacle,
        command: &str,
    ) -> Result<(), InterpretError> {
        let cell = crate::cell::CellModel {
            obstacles: vec![crate::cell::CellObstacle {
                number: n,
                name: o.name.clone(),
                shape: o.shape.clone(),
                centre: o.centre / 1e3,
                rotation: o.rotation,
                held: false,
            }],
            margins: self.memory.margins,
        };
        let q = self.port.latest().joints_reference;
        let monitor = match &self.monitor {
            Some(m) => m.with_cell(&cell),
            None => crate::cell::Monitor::new(&self.model, &cell),
        };
        let near = monitor.proximities(&self.model, &q);
        let Some(p) = near
            .iter()
            .find(|p| p.other == Other::Obstacle(n) && p.distance < monitor.stop_distance())
        else {
            return Ok(());
        };
        let words =
            super::report::proximity_words(p, |_| super::report::obstacle_label(n, &o.name));
        Err(whole_line(command).error(
            command,
            format!(
                "the arm would be {words}, within the stop distance ({} mm)",
                super::report::fixed(self.memory.margins.stop_mm, 0)
            ),
        ))
    }

    pub(super) fn defiob(
        &mut self,
        shape: ObstacleShape,
        at: Option<&ObstacleAt>,
        trihedron: Option<&Ref>,
        name: Option<String>,
        movable: bool,
    ) -> Answer {
        let centre = match at {
            None => Vector3::zeros(),
            Some(ObstacleAt::Coordinates([x, y, z])) => Vector3::new(*x, *y, *z),
            Some(ObstacleAt::Point(r)) => {
                *self.memory.ma.get(r.number).map_err(|e| element_error("DEFIOB", &r.spot, &e))?
            }
        };
        let rotation = match trihedron {
            Some(r) => {
                *self.memory.ta.get(r.number).map_err(|e| element_error("DEFIOB", &r.spot, &e))?
            }
            None => self.memory.ta.get(0).copied().unwrap_or_else(|_| UnitQuaternion::identity()),
        };
        let max = crate::cell::model::MAX_OBSTACLES;
        if self.memory.ob.len() >= max {
            return Err(whole_line("DEFIOB").error(
                "DEFIOB",
                format!("the work cell has {max} obstacles already, the floor among them: delete one first"),
            ));
        }
        let n = self.memory.ob.next_number();
        let name = name.unwrap_or_else(|| format!("OB{n:02}"));
        let obstacle = Obstacle { name, shape, centre, rotation, held: false, movable };
        if !obstacle.is_valid() {
            return Err(whole_line("DEFIOB").error(
                "DEFIOB",
                "the obstacle would lie more than 100 m out or be larger than 100 m",
            ));
        }
        self.clear_of_arm(n, &obstacle, "DEFIOB")?;
        let n = self
            .memory
            .ob
            .add(obstacle.clone())
            .map_err(|e| whole_line("DEFIOB").error("DEFIOB", e.to_string()))?;
        self.cell_changed();
        Ok(vec![obstacle_line(n, &obstacle)])
    }

    /// `DEFIOB MAILLE`: the OBJ file read (relative to the working directory) and decomposed
    /// into convex pieces, then placed as any obstacle.
    pub(super) fn defiob_mesh(
        &mut self,
        file: &str,
        file_spot: &Spot,
        (at, trihedron): (Option<&ObstacleAt>, Option<&Ref>),
        name: Option<String>,
        movable: bool,
    ) -> Answer {
        let error = |e: crate::cell::mesh::MeshError| file_spot.error("DEFIOB", e.to_string());
        // The decomposition takes up to a few tenths of a second, in which the console (and its
        // STOP button) waits: only with the arm still.
        let s = self.port.latest();
        if s.motion != crate::control::runtime::MotionKind::Idle {
            return Err(whole_line("DEFIOB").error(
                "DEFIOB",
                "a mesh is read with the arm still: end the motion or the stick coordinations first (STOP, or let them end)",
            ));
        }
        if file.chars().count() > crate::memory::MAX_SOURCE_CHARS {
            return Err(file_spot.error(
                "DEFIOB",
                format!("a file name of at most {} characters", crate::memory::MAX_SOURCE_CHARS),
            ));
        }
        let mesh = crate::cell::mesh::read_obj(std::path::Path::new(file)).map_err(error)?;
        let pieces = crate::cell::mesh::decompose(&mesh, file).map_err(error)?;
        let shape = ObstacleShape::Mesh { source: file.to_owned(), pieces };
        let held: usize = self.memory.ob.iter().map(|(_, o)| o.shape.mesh_vertices()).sum();
        let budget = crate::cell::mesh::MAX_CELL_VERTICES;
        if held + shape.mesh_vertices() > budget {
            return Err(file_spot.error(
                "DEFIOB",
                format!(
                    "its {} vertices would take the cell's meshes past {budget} in all: simplify it, or delete another",
                    shape.mesh_vertices()
                ),
            ));
        }
        self.defiob(shape, at, trihedron, name, movable)
    }

    pub(super) fn modiob(&mut self, target: &Ref, axis: Axis, amount: f64) -> Answer {
        let error = |e| element_error("MODIOB", &target.spot, &e);
        let mut o = self.memory.ob.get(target.number).map_err(error)?.clone();
        if o.held {
            // It is where the gripper holds it: LACHE first.
            return Err(target.spot.error(
                "MODIOB",
                format!(
                    "OB{:02} {} is held: it moves with the gripper (LACHE sets it down)",
                    target.number, o.name
                ),
            ));
        }
        let mut shift = Vector3::zeros();
        shift[axis.index()] = amount;
        o.centre += shift;
        self.clear_of_arm(target.number, &o, "MODIOB")?;
        self.memory.ob.modify(target.number, o.clone()).map_err(error)?;
        self.cell_changed();
        Ok(vec![obstacle_line(target.number, &o)])
    }

    pub(super) fn prise(&mut self, r: &Ref) -> Answer {
        if r.number == 0 {
            return Err(r.spot.error("PRISE", "OB00 is the floor: it cannot be taken"));
        }
        let o = self.memory.ob.get(r.number).map_err(|e| element_error("PRISE", &r.spot, &e))?;
        if let Some((n, held)) = self.memory.held_obstacle() {
            return Err(r.spot.error(
                "PRISE",
                format!("OB{n:02} {} is held already (LACHE sets it down)", held.name),
            ));
        }
        // Only a part the gripper holds, with the arm still (the node checks the same).
        let s = self.port.latest();
        let still = s.tool_speed_m_s < crate::cell::grasp::STILL_M_S
            && s.motion == crate::control::runtime::MotionKind::Idle;
        let as_cell = crate::cell::CellObstacle {
            number: r.number,
            name: o.name.clone(),
            shape: o.shape.clone(),
            centre: o.centre / 1e3,
            rotation: o.rotation,
            held: false,
        };
        // Any monitor of this arm serves (the rule places the obstacle alone in it).
        let made;
        let monitor = if let Some(m) = &self.monitor {
            m
        } else {
            made = crate::cell::Monitor::new(&self.model, &crate::cell::CellModel::floor_only());
            &made
        };
        let margins = self.memory.margins;
        crate::cell::grasp::check_grasp(
            &self.model,
            monitor,
            &as_cell,
            o.movable,
            margins,
            (&s.joints, still),
        )
        .map_err(|refusal| {
            r.spot.error("PRISE", format!("OB{:02} {}: {refusal}", r.number, o.name))
        })?;
        let mut taken = o.clone();
        let world_from_ra = self.pose().world_from_ra;
        taken.centre = in_ra(&world_from_ra, &taken.centre);
        taken.rotation = world_from_ra.rotation.inverse() * taken.rotation;
        taken.held = true;
        self.memory
            .ob
            .modify(r.number, taken.clone())
            .map_err(|e| element_error("PRISE", &r.spot, &e))?;
        self.cell_changed();
        Ok(vec![
            format!("OB{:02} {} taken: it moves with the gripper", r.number, taken.name),
            obstacle_line(r.number, &taken),
        ])
    }

    pub(super) fn lache(&mut self, spot: &Spot) -> Answer {
        let Some((n, held)) = self.memory.held_obstacle() else {
            return Err(spot.error("LACHE", "nothing is held (PRISE OB ij takes an obstacle)"));
        };
        // Set down where it is, with the arm still (the node checks the same): the part's place
        // is then an obstacle of the cell like any other.
        let s = self.port.latest();
        if s.tool_speed_m_s >= crate::cell::grasp::STILL_M_S
            || s.motion != crate::control::runtime::MotionKind::Idle
        {
            return Err(
                spot.error("LACHE", format!("OB{n:02} {}: only with the arm still", held.name))
            );
        }
        let mut set = held.clone();
        let world_from_ra = self.pose().world_from_ra;
        set.centre = in_world(&world_from_ra, &set.centre);
        set.rotation = world_from_ra.rotation * set.rotation;
        set.held = false;
        self.memory.ob.modify(n, set.clone()).map_err(|e| spot.error("LACHE", e.to_string()))?;
        self.cell_changed();
        Ok(vec![format!("OB{n:02} {} set down where it is", set.name), obstacle_line(n, &set)])
    }

    pub(super) fn marges(&mut self, args: Option<&MarginsArgs>) -> Answer {
        let Some(args) = args else { return Ok(vec![margins_line(&self.memory.margins)]) };
        let (influence, di_spot) = &args.influence;
        let (stop, ds_spot) = &args.stop;
        let padding = args.padding.as_ref().map_or(self.memory.margins.padding_mm, |p| p.0);
        if let Some((pad, spot)) = &args.padding
            && *pad < 0.0
        {
            return Err(spot.error("MARGES", "the padding is 0 mm or more"));
        }
        if *stop <= 0.0 {
            return Err(ds_spot.error("MARGES", "the stop distance is more than 0 mm"));
        }
        if *stop + crate::memory::MIN_BAND_MM > *influence {
            return Err(ds_spot.error(
                "MARGES",
                format!(
                    "the stop distance must be at least {} mm less than the influence distance \
                     ({} mm), so that the approach is slowed before the stop",
                    super::report::fixed(crate::memory::MIN_BAND_MM, 0),
                    super::report::fixed(*influence, 2)
                ),
            ));
        }
        if *influence > 2000.0 {
            return Err(di_spot.error("MARGES", "the influence distance is 2000 mm at most"));
        }
        let margins = Margins { influence_mm: *influence, stop_mm: *stop, padding_mm: padding };
        if !margins.is_valid() {
            return Err(di_spot.error("MARGES", "these margins make no sense"));
        }
        self.scope_margins(&margins);
        self.memory.margins = margins;
        self.cell_changed();
        let mut answer = vec![margins_line(&margins)];
        if margins.is_fine() {
            answer.push(
                "fine margins: automatic motions at V 10 at most, until the usual margins are \
                 back (at STOP, at the script's end, or when a line of it fails)"
                    .to_owned(),
            );
        }
        Ok(answer)
    }
}
