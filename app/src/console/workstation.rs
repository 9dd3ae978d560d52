//! The workstation: the eframe application that holds the interpreter's session over the
//! controller in its real-time worker thread, and lays out the panels — the 3D view, the console,
//! the status with its STOP button. The memory of space is kept by eframe's persistence between
//! runs (and saved on quit); a first start opens on the memory at start.

use std::collections::VecDeque;
use std::sync::Arc;

use nalgebra::Point3;
use teleassist_render::{Camera, Mesh, View};

use super::arm_meshes::rv80_meshes;
use super::console_ui::ConsoleState;
use super::scene::ViewElement;
use crate::control::execution::SimulatedArm;
use crate::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerPort, ControllerThread, Event, Request, Snapshot,
};
use crate::interpreter::{Session, Waiting};
use crate::memory::{SpaceMemory, file};
use crate::robot::ArmModel;

/// The storage key of the memory of space.
const MEMORY_KEY: &str = "teleassist-memory";
/// How many positions of the OT point the trace keeps.
const TRACE_LENGTH: usize = 3000;

/// What the 3D view remembers between frames.
pub struct ViewState {
    /// The camera.
    pub camera: Camera,
    /// The element under the mouse.
    pub hovered: Option<ViewElement>,
    /// The element selected.
    pub selected: Option<ViewElement>,
    /// The egui texture the view is shown through, once made.
    pub texture: Option<egui::TextureId>,
}

/// The workstation.
pub struct Workstation {
    pub(super) session: Session<ControllerThread>,
    pub(super) model: ArmModel,
    pub(super) meshes: [Arc<Mesh>; 7],
    pub(super) view: ViewState,
    pub(super) console: ConsoleState,
    pub(super) trace: VecDeque<Point3<f64>>,
    pub(super) snapshot: Snapshot,
}

/// Why the workstation could not start.
#[derive(Debug, thiserror::Error)]
pub enum StartError {
    /// The robot data or meshes are broken.
    #[error("robot: {0}")]
    Robot(String),
    /// The controller could not start.
    #[error("controller: {0}")]
    Controller(String),
}

impl Workstation {
    /// A workstation with `memory`, its controller running in real time.
    ///
    /// # Errors
    /// [`StartError`] when the robot data or the controller cannot be had.
    pub fn new(memory: SpaceMemory) -> Result<Self, StartError> {
        let model = ArmModel::rv80().map_err(|e| StartError::Robot(e.to_string()))?;
        let meshes = rv80_meshes().map_err(|e| StartError::Robot(e.to_string()))?;
        let arm = SimulatedArm::new(&model, model.home);
        let controller = Controller::new(model.clone(), ControllerConfig::default(), arm)
            .map_err(|e| StartError::Controller(e.to_string()))?;
        let thread = ControllerThread::spawn(controller, Clock::RealTime, 0)
            .map_err(|e| StartError::Controller(e.to_string()))?;
        let mut session = Session::new(model.clone(), memory, thread, Waiting::Console);
        let snapshot = session.port().latest();
        let mut camera = Camera::default();
        camera.set_view(View::Iso);
        Ok(Self {
            session,
            model,
            meshes,
            view: ViewState { camera, hovered: None, selected: None, texture: None },
            console: ConsoleState::default(),
            trace: VecDeque::with_capacity(TRACE_LENGTH),
            snapshot,
        })
    }

    /// The workstation as eframe starts it: the memory from the last run, else the one at start.
    ///
    /// # Errors
    /// As [`Workstation::new`].
    pub fn from_creation(cc: &eframe::CreationContext<'_>) -> Result<Self, StartError> {
        let model = ArmModel::rv80().map_err(|e| StartError::Robot(e.to_string()))?;
        let fresh = || SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
        let memory = cc
            .storage
            .and_then(|s| s.get_string(MEMORY_KEY))
            .and_then(|text| file::from_json(&text, None).ok())
            .unwrap_or_else(fresh);
        let mut w = Self::new(memory)?;
        w.console.say("teleassist: RV80 (proxy geometry), controller running in real time. HELP lists the commands.".to_owned(), false);
        Ok(w)
    }

    /// Carries out one command line as the console does.
    pub fn execute(&mut self, line: &str) {
        self.console.echo(line);
        match self.session.execute(line) {
            Ok(lines) => lines.into_iter().for_each(|l| self.console.say(l, false)),
            Err(e) => self.console.say(e.to_string(), true),
        }
    }

    /// Stops every coordination at once.
    pub fn stop(&mut self) {
        self.execute("STOP");
    }

    /// The latest state of the controller.
    #[must_use]
    pub fn snapshot(&self) -> &Snapshot {
        &self.snapshot
    }

    /// The memory of space.
    #[must_use]
    pub fn memory(&self) -> &SpaceMemory {
        self.session.memory()
    }

    /// The element selected in the view.
    #[must_use]
    pub fn selected(&self) -> Option<ViewElement> {
        self.view.selected
    }

    /// The console's lines.
    #[must_use]
    pub fn console_lines(&self) -> Vec<String> {
        self.console.lines().map(str::to_owned).collect()
    }

    /// Takes the controller's news: the latest state, the events, the trace.
    fn poll(&mut self) {
        self.snapshot = self.session.port().latest();
        while let Some(event) = self.session.port().poll_event() {
            match event {
                Event::Done(id) => self.console.say(format!("motion {id} done"), false),
                Event::Refused(id, r) => {
                    self.console.say(format!("motion {id} refused: {r}"), true);
                }
                Event::Blocked(id, r) => self.console.say(format!("motion {id} {r}"), true),
                Event::Faulted(f) => self.console.say(format!("FAULT: {f}"), true),
                Event::Started(_) | Event::Stopped(_) => {}
            }
        }
        let tool = self.snapshot.tool;
        if self.trace.back().is_none_or(|p| (p - tool).norm() > 1e-3) {
            if self.trace.len() == TRACE_LENGTH {
                self.trace.pop_front();
            }
            self.trace.push_back(tool);
        }
    }
}

impl eframe::App for Workstation {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.poll();
        if ui.input(|i| i.key_pressed(egui::Key::Escape)) {
            self.stop();
        }
        egui::Panel::right("status").min_size(300.0).show(ui, |ui| self.status_ui(ui));
        egui::Panel::bottom("console")
            .min_size(200.0)
            .resizable(true)
            .show(ui, |ui| self.console_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| self.view_ui(ui, frame));
        // The arm moves on its own: keep the frames coming.
        ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        storage.set_string(MEMORY_KEY, file::to_json(self.session.memory()));
    }
}

impl Drop for Workstation {
    fn drop(&mut self) {
        let _ = self.session.port().send(Request::Stop);
    }
}
