//! The workstation: the eframe application that holds the interpreter's session over the
//! controller in its real-time worker thread, and lays out the panels — the menu bar, the 3D view,
//! the tables, the console, the sticks, the status with its STOP button. The memory of space and
//! the gamepad mapping are kept by eframe's persistence between runs (and saved on quit); a first
//! start opens on the demonstration memory shipped in `assets/` (how it starts:
//! `workstation_start`).

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::Arc;

use nalgebra::Point3;
use teleassist_render::{Camera, Mesh};

use super::console_ui::ConsoleState;
use super::memory_store;
use super::menu_ui::PendingDialog;
use super::pick_cache::PickCache;
use super::scene::ViewElement;
use super::sticks_ui::SticksState;
use super::tables_ui::TablesState;
use crate::control::runtime::{ControllerPort, Snapshot};
use crate::interpreter::Session;
use crate::interpreter::script::{RealTime, ScriptRun};
use crate::robot::{ArmModel, Joints};

/// The storage key of the gamepad mapping.
pub(super) const MAPPING_KEY: &str = "teleassist-gamepad-mapping";
/// How many positions of the OT point the trace keeps.
pub(super) const TRACE_LENGTH: usize = 3000;

/// What the 3D view remembers between frames.
pub struct ViewState {
    /// The camera.
    pub camera: Camera,
    /// The element under the mouse.
    pub hovered: Option<ViewElement>,
    /// The element selected.
    pub selected: Option<ViewElement>,
    /// The element a context menu was opened on.
    pub context: Option<ViewElement>,
    /// The egui texture the view is shown through, once made.
    pub texture: Option<egui::TextureId>,
    /// Where the view was drawn in the last frame, points.
    pub rect: egui::Rect,
    /// The window's pixels per point in the last frame.
    pub pixels_per_point: f32,
    /// Frame the arm and the memory in the next frame (at start, F, a standard view).
    pub fit_pending: bool,
}

/// The workstation.
pub struct Workstation {
    pub(super) session: Session<Box<dyn ControllerPort>>,
    pub(super) model: ArmModel,
    /// The storage key the memory is kept under (one an arm).
    pub(super) memory_key: String,
    pub(super) meshes: [Arc<Mesh>; 7],
    pub(super) view: ViewState,
    pub(super) console: ConsoleState,
    pub(super) trace: VecDeque<Point3<f64>>,
    pub(super) snapshot: Snapshot,
    pub(super) tables: TablesState,
    pub(super) sticks: SticksState,
    pub(super) script: Option<(ScriptRun, RealTime)>,
    /// The cell's protective stop the gamepad has pulsed for (pulsed once).
    pub(super) stop_felt: bool,
    /// The file the memory was last opened from or saved to.
    pub(super) file: Option<PathBuf>,
    pub(super) dialog: Option<PendingDialog>,
    pub(super) pick_cache: PickCache,
    /// A stored memory that could not be read at start, to keep aside before the first save.
    pub(super) unreadable: Option<String>,
    /// The autosave's last complaint, said once.
    pub(super) autosave_error: Option<String>,
    /// Starts a new controller when the one running died (the arm's last joints given).
    pub(super) restart: Option<Restart>,
    /// Where the restart button was drawn in the last frame, when it was.
    pub(super) restart_rect: Option<egui::Rect>,
    /// The link, while on a remote node.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) remote: Option<super::remote::RemoteState>,
    /// File > Connect…'s form, while open.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) connect_form: Option<super::remote::ConnectForm>,
    /// The arm File > Open arm… chose, taken in the next frame.
    #[cfg(not(target_arch = "wasm32"))]
    pub(super) arm_to_open: Option<PathBuf>,
}

/// How the workstation starts a new controller after the one running died.
pub type Restart = Box<dyn FnMut(&Joints) -> Result<Box<dyn ControllerPort>, String>>;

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
    /// Carries out one command line as the console does.
    pub fn execute(&mut self, line: &str) {
        // The operator's STOP ends the script under way too (a script's own STOP does not).
        let code = line.split('#').next().unwrap_or_default().trim();
        if code.eq_ignore_ascii_case("STOP") && self.script.is_some() {
            self.end_script("stopped by STOP");
        }
        self.carry_out(line);
    }

    /// Carries out a line as typed, whoever typed it; true if it was carried out.
    pub(super) fn carry_out(&mut self, line: &str) -> bool {
        self.console.echo(line);
        let done = match self.session.execute(line) {
            Ok(lines) => {
                for l in lines {
                    self.console.say(l, false);
                }
                true
            }
            Err(e) => {
                self.console.fault(&e);
                false
            }
        };
        for notice in self.session.poll() {
            self.console.notice(notice);
        }
        done
    }

    /// Says something in the console, as the workstation's own line.
    pub fn say(&mut self, text: &str) {
        self.console.say(text.to_owned(), false);
    }

    /// Stops every coordination at once, and the script under way.
    pub fn stop(&mut self) {
        if self.script.is_some() {
            self.end_script("stopped by STOP");
        }
        self.execute("STOP");
    }

    /// Selects an element in the view and in its table.
    pub fn select(&mut self, element: Option<ViewElement>) {
        if let Some(ViewElement::Point(t, _) | ViewElement::Trihedron(t, _)) = element {
            self.tables.tab = t;
            self.tables.scroll_to_selected = true;
        }
        self.view.selected = element;
    }

    /// Takes the controller's news: the latest state, the events, the trace.
    fn poll(&mut self) {
        self.snapshot = self.session.port().latest();
        for notice in self.session.poll() {
            self.console.notice(notice);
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
        #[cfg(not(target_arch = "wasm32"))]
        self.remote_poll();
        self.poll_dialog();
        #[cfg(not(target_arch = "wasm32"))]
        if let Some(path) = self.arm_to_open.take() {
            match self.open_arm_file(&path, frame.storage_mut().map(|s| s as _)) {
                Ok(name) => ui.ctx().send_viewport_cmd(egui::ViewportCommand::Title(format!(
                    "teleassist — {name}"
                ))),
                // The error names the file.
                Err(e) => self.console.say(format!("File > Open arm…: {e}"), true),
            }
        }
        self.feel_the_cell();
        // Escape and the gamepad's STOP button, whatever has the focus (the gamepad's thread
        // gave its STOP to the port already: this ends the coordinations and the script).
        let pad_stop = self.sticks.gamepad.take_stop();
        if ui.input(|i| i.key_pressed(egui::Key::Escape)) || pad_stop {
            self.stop();
        }
        self.step_script();
        egui::Panel::top("menu").show(ui, |ui| self.menu_ui(ui));
        egui::Panel::right("status").min_size(290.0).show(ui, |ui| self.status_ui(ui));
        egui::Panel::bottom("console").min_size(236.0).resizable(true).show(ui, |ui| {
            egui::Panel::right("sticks")
                .min_size(540.0)
                .resizable(false)
                .show(ui, |ui| self.sticks_ui(ui));
            egui::CentralPanel::default().show(ui, |ui| self.console_ui(ui));
        });
        egui::Panel::left("tables")
            .min_size(330.0)
            .resizable(true)
            .show(ui, |ui| self.tables_ui(ui));
        egui::CentralPanel::default().show(ui, |ui| self.view_ui(ui, frame));
        #[cfg(not(target_arch = "wasm32"))]
        self.connect_window(ui.ctx());
        self.send_sticks(ui.ctx());
        #[cfg(target_arch = "wasm32")]
        crate::web::publish(self, self.view.texture.is_some());
        // The arm moves on its own: keep the frames coming.
        ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
    }

    /// The browser keeps the memory in its local storage: save it often there, since a closing
    /// tab gives no time to.
    fn auto_save_interval(&self) -> std::time::Duration {
        if cfg!(target_arch = "wasm32") {
            std::time::Duration::from_secs(1)
        } else {
            std::time::Duration::from_secs(30)
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if let Some(text) = self.unreadable.take() {
            let at = memory_store::keep_aside(storage, &self.memory_key, &text);
            self.console.say(format!("the unreadable stored memory is kept in {at}"), true);
        }
        match memory_store::checked_text(self.session.memory()) {
            Ok(text) => {
                storage.set_string(&self.memory_key, text);
                self.autosave_error = None;
            }
            Err(why) => {
                if self.autosave_error.as_deref() != Some(why.as_str()) {
                    self.console.say(
                        format!("autosave: the memory would not read back ({why}); the stored copy is kept as it was"),
                        true,
                    );
                }
                self.autosave_error = Some(why);
            }
        }
        if let Ok(text) = serde_json::to_string(&self.sticks.mapping) {
            storage.set_string(MAPPING_KEY, text);
        }
    }
}

impl Drop for Workstation {
    fn drop(&mut self) {
        let _ = self.session.port().stop();
    }
}
