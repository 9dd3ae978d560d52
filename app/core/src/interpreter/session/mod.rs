//! A session of the interpreter: the memory of space, the controller behind its port, and what
//! the commands remember between them (the last point and trihedron pairs of COINCI, the last
//! rotation centre, the stick coordinations in force, a pending `COORDONNEE ?`). Each line is
//! parsed, then carried out; a failing line changes nothing.
//!
//! The session never waits: a motion is sent and its events come later, over any port. A script
//! is carried out by [`crate::interpreter::script`], which waits for each motion's end on a clock
//! (simulated or real); [`Waiting::Script`] only changes how the session words its answers.

mod coordination_ops;
mod coordinations;
mod events;
mod fine_margins;
mod memory_ops;
mod motion_ops;
mod obstacle_ops;
mod reach;
pub mod report;
mod session_ops;
mod stop;
mod table_edits;

use nalgebra::Vector3;

pub use coordinations::{CoordinationSet, Group, StickCommand};
pub use events::{MotionOutcome, Notice};

use super::ast::Command;
use super::error::{InterpretError, Spot};
use super::parse::parse_line;
use crate::cell::{CellModel, Monitor};
use crate::control::runtime::{ControllerConfig, ControllerPort, Request};
use crate::memory::{MemoryError, SpaceMemory};
use crate::robot::{ArmModel, ArmPose, IkSolver};

/// Who reads the session's answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Waiting {
    /// A script engine that waits for each automatic motion: a motion is answered once, when it
    /// ends ("done in 2.12 s"), and its failure is the script's error, not a notice.
    Script,
    /// The console: motions run on while the operator types; "started", then "done".
    Console,
}

/// The longest an automatic motion may take in a script, simulated seconds.
pub const SCRIPT_MOTION_LIMIT_SECS: f64 = 60.0;

/// A question the session asked and waits for the answer to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pending {
    /// `DEFIPT {AB|PI} CO` without coordinates: the next line holds x y z.
    Coordinates { absolute: bool },
}

/// An interpreter session over a controller.
pub struct Session<P: ControllerPort> {
    model: ArmModel,
    memory: SpaceMemory,
    port: P,
    waiting: Waiting,
    last_points: Option<(usize, usize)>,
    last_trihedra: Option<(usize, usize)>,
    last_centre: Option<usize>,
    /// The guided point's target and R_A's attitude of the last automatic motion.
    goal: Option<(nalgebra::Point3<f64>, nalgebra::UnitQuaternion<f64>)>,
    coordinations: CoordinationSet,
    /// The stick motion in force, whose end ends the coordinations.
    sticks_id: Option<u64>,
    next_id: u64,
    pending: Option<Pending>,
    /// The admission's solver (the same check the controller makes).
    ik: IkSolver,
    /// Commands sent, waiting for their events.
    sent: Vec<events::Sent>,
    /// How the last automatic motions ended (a script reads them).
    outcomes: Vec<(u64, MotionOutcome)>,
    /// What the console has yet to show.
    notices: Vec<Notice>,
    /// The stop asked for and not yet confirmed by the controller's snapshot.
    stop_wait: Option<stop::StopWait>,
    /// How long the last stop took the controller, its own clock, seconds.
    stop_latency: Option<f64>,
    /// The work cell as the admission checks a motion's path against it.
    monitor: Option<Monitor>,
    /// The margins in force before fine ones were set, restored at STOP, at a script's end and
    /// when a line of it fails ([`Session::restore_usual_margins`]).
    usual_margins: Option<crate::memory::Margins>,
}

impl<P: ControllerPort> Session<P> {
    /// A session over `port` with `memory`; tells the controller the active OT point.
    pub fn new(model: ArmModel, memory: SpaceMemory, port: P, waiting: Waiting) -> Self {
        let ik = IkSolver::new(&model);
        let mut session = Self {
            model,
            memory,
            port,
            waiting,
            last_points: None,
            last_trihedra: None,
            last_centre: None,
            goal: None,
            coordinations: CoordinationSet::default(),
            sticks_id: None,
            next_id: 1,
            pending: None,
            ik,
            sent: Vec::new(),
            outcomes: Vec::new(),
            notices: Vec::new(),
            stop_wait: None,
            stop_latency: None,
            monitor: None,
            usual_margins: None,
        };
        // A memory saved from this session says which arm it was made with (one that says
        // another keeps it).
        let arm = crate::robot::ArmIdentity::of(&session.model);
        session.memory.made_on.get_or_insert(arm);
        session.send_tool();
        session.cell_changed();
        session
    }

    /// The memory of space.
    #[must_use]
    pub fn memory(&self) -> &SpaceMemory {
        &self.memory
    }

    /// The arm model.
    #[must_use]
    pub fn model(&self) -> &ArmModel {
        &self.model
    }

    /// The controller's port.
    pub fn port(&mut self) -> &mut P {
        &mut self.port
    }

    /// Puts a new controller behind the session (a restart after the old one died): what was
    /// sent to the old one is forgotten, the coordinations end, the active OT point is told.
    pub fn replace_port(&mut self, port: P) -> P {
        let old = std::mem::replace(&mut self.port, port);
        // What was under way on the old controller did not reach its goal.
        for sent in std::mem::take(&mut self.sent) {
            let why = "the controller was restarted before it ended";
            self.record_outcome(&sent, MotionOutcome::Failed(sent.spot.error(&sent.command, why)));
        }
        self.stop_wait = None;
        self.end_coordinations();
        self.send_to_controller();
        old
    }

    /// Sends the controller what it keeps of this session: the active OT point and the work
    /// cell (a controller that did not have them: a new one, or a node this console has just
    /// taken control of).
    pub fn send_to_controller(&mut self) {
        self.send_tool();
        self.cell_changed();
    }

    /// The stick coordinations in force.
    #[must_use]
    pub fn coordinations(&self) -> &CoordinationSet {
        &self.coordinations
    }

    /// The target of the automatic motion under way (the guided point in R0, R_A's attitude),
    /// if one is running.
    pub fn motion_target(
        &mut self,
    ) -> Option<(nalgebra::Point3<f64>, nalgebra::UnitQuaternion<f64>)> {
        let running =
            self.port.latest().motion_state == crate::control::runtime::MotionState::Running;
        let coincidence =
            self.port.latest().motion == crate::control::runtime::MotionKind::Coincide;
        self.goal.filter(|_| running && coincidence)
    }

    /// The number of the last motion sent to the controller (0 before the first): its events
    /// and the snapshot's `motion_id` carry it.
    #[must_use]
    pub fn last_motion_id(&self) -> u64 {
        self.next_id - 1
    }

    /// The question waiting for an answer (`COORDONNEE ?`), if any.
    #[must_use]
    pub fn prompt(&self) -> Option<&'static str> {
        self.pending.map(|_| "COORDONNEE ?")
    }

    /// Carries out one line; returns its answers (what the controller says comes through
    /// [`Session::poll`]). STOP is carried out whatever the console is doing: a pending
    /// `COORDONNEE ?` is dropped, not answered.
    ///
    /// # Errors
    /// [`InterpretError`] naming the command, the word and its column; nothing has changed.
    pub fn execute(&mut self, line: &str) -> Result<Vec<String>, InterpretError> {
        if stop::is_stop(line) {
            self.pending = None;
            return Ok(self.stop());
        }
        if let Some(pending) = self.pending.take() {
            return self.answer(pending, line);
        }
        match parse_line(line)? {
            None => Ok(Vec::new()),
            Some(command) => self.run(command),
        }
    }

    /// Twice the strategy period: how long a stop may take to be confirmed, seconds.
    fn stop_confirm_secs() -> f64 {
        2.0 * ControllerConfig::default().strategy_period_secs
    }

    fn run(&mut self, command: Command) -> Result<Vec<String>, InterpretError> {
        match command {
            Command::Editab { points, absolute } => Ok(self.editab(points, absolute)),
            Command::EditabOb => Ok(self.editab_ob()),
            Command::Suptab(r) => self.suptab(&r),
            Command::Defipt { absolute, def } => self.defipt(absolute, def),
            Command::Defitr { absolute, def } => self.defitr(absolute, &def),
            Command::Modipt { target, axis, amount } => self.modipt(&target, axis, amount),
            Command::Moditr { target, axis, amount } => self.moditr(&target, axis, amount),
            Command::Coinci { points, trihedra, options } => {
                self.coinci(points.as_ref(), trihedra.as_ref(), &options)
            }
            Command::Artic { q, spots, options } => self.artic(q, &spots, &options),
            Command::Tradro(_)
            | Command::Rotaxe(_)
            | Command::Trapla { .. }
            | Command::Orient { .. }
            | Command::Manuel { .. } => self.coordination(command),
            Command::Stop => Ok(self.stop()),
            Command::Reprise => self.reprise(),
            Command::Etat => Ok(self.etat()),
            Command::Sauve(path, spot) => self.sauve(&path, &spot),
            Command::Charge(path, spot) => self.charge(&path, &spot),
            Command::Manche { .. } => Err(session_ops::script_only("MANCHE")),
            Command::Attend(_) => Err(session_ops::script_only("ATTEND")),
            Command::Defiob { shape, at, trihedron, name, movable } => {
                self.defiob(shape, Some(&at), trihedron.as_ref(), name, movable)
            }
            Command::DefiobMesh { file, file_spot, at, trihedron, name, movable } => {
                let placed = (at.as_ref(), trihedron.as_ref());
                self.defiob_mesh(&file, &file_spot, placed, name, movable)
            }
            Command::Modiob { target, axis, amount } => self.modiob(&target, axis, amount),
            Command::Prise(r) => self.prise(&r),
            Command::Lache(spot) => self.lache(&spot),
            Command::Marges(args) => self.marges(args.as_ref()),
            Command::Help(name) => Ok(session_ops::help(name.as_deref())),
        }
    }

    /// The arm's present pose, from the encoders.
    fn pose(&mut self) -> ArmPose {
        let joints = self.port.latest().joints;
        self.model.forward(&joints)
    }

    /// The active OT point in R_A, metres.
    fn tool_m(&self) -> Vector3<f64> {
        self.memory.active_tool_mm().unwrap_or(self.model.gripper_centre_in_ra * 1e3) / 1e3
    }

    fn send_tool(&mut self) {
        let point_in_ra = self.tool_m();
        let _ = self.port.send(Request::SetTool { point_in_ra });
    }

    /// Obstacle `number` as the operator reads it: "TABLE (OB01)", or "OB04" when that is its
    /// name too.
    #[must_use]
    pub fn obstacle_label(&self, number: usize) -> String {
        match self.memory.ob.get(number) {
            Ok(o) => report::obstacle_label(number, &o.name),
            Err(_) => format!("OB{number:02}"),
        }
    }

    /// Tells the controller the work cell changed (the obstacles, the held one, the margins),
    /// and keeps the same cell for the session's own admission of automatic motions.
    pub(super) fn cell_changed(&mut self) {
        let cell = CellModel::from_memory(&self.memory);
        self.monitor = Some(match &self.monitor {
            Some(m) => m.with_cell(&cell),
            None => Monitor::new(&self.model, &cell),
        });
        // A controller gone says so through its snapshot; an invalid cell cannot come from a
        // memory whose every element was checked.
        let _ = self.port.set_cell(cell);
    }

    fn new_id(&mut self) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        id
    }
}

/// An error about an element, at the spot where it was written.
fn element_error(command: &str, spot: &Spot, e: &MemoryError) -> InterpretError {
    spot.error(command, e.to_string())
}
