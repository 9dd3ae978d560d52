//! The menu bar: File (New, New demo memory, Open…, Save, Save as…), Scripts (the shipped
//! scripts, a script file…), View (the standard views, fit). Open and Save go through the
//! interpreter's CHARGE and SAUVE, so the console says what was done and a damaged file changes
//! nothing. The native file dialogs run on their own thread: the UI never waits for them.

use std::path::PathBuf;
use std::sync::mpsc;

use teleassist_render::View;

use super::script_run::ScriptRun;
use super::scripts::{SCRIPTS, demo_memory};
use super::workstation::Workstation;
use crate::memory::SpaceMemory;

/// What a file dialog was opened for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DialogPurpose {
    /// Load a memory.
    Open,
    /// Save the memory.
    SaveAs,
    /// Run a script file.
    Script,
}

/// A file dialog under way on its thread.
pub struct PendingDialog {
    purpose: DialogPurpose,
    answer: mpsc::Receiver<Option<PathBuf>>,
}

/// Opens a native file dialog on its own thread.
fn ask(purpose: DialogPurpose, current: Option<&PathBuf>) -> PendingDialog {
    let (tx, rx) = mpsc::channel();
    let start = current.and_then(|p| p.parent().map(PathBuf::from));
    std::thread::spawn(move || {
        let mut dialog = rfd::FileDialog::new();
        if let Some(dir) = start {
            dialog = dialog.set_directory(dir);
        }
        let path = match purpose {
            DialogPurpose::Open => dialog.add_filter("memory of space", &["json"]).pick_file(),
            DialogPurpose::SaveAs => dialog
                .add_filter("memory of space", &["json"])
                .set_file_name("memory.json")
                .save_file(),
            DialogPurpose::Script => dialog.add_filter("command script", &["txt"]).pick_file(),
        };
        let _ = tx.send(path);
    });
    PendingDialog { purpose, answer: rx }
}

impl Workstation {
    pub(super) fn menu_ui(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").on_hover_text("the memory at start").clicked() {
                    self.new_memory(
                        SpaceMemory::new(self.model.gripper_centre_in_ra * 1e3),
                        "new memory",
                    );
                }
                if ui
                    .button("New demo memory")
                    .on_hover_text("the demonstration work cell")
                    .clicked()
                {
                    match demo_memory() {
                        Ok(m) => self.new_memory(m, "demonstration work cell"),
                        Err(e) => self.console.say(format!("demo memory: {e}"), true),
                    }
                }
                if ui.button("Open…").clicked() {
                    self.dialog = Some(ask(DialogPurpose::Open, self.file.as_ref()));
                }
                let save = match &self.file {
                    Some(p) => format!("Save ({})", p.display()),
                    None => "Save".to_owned(),
                };
                if ui.button(save).clicked() {
                    match self.file.clone() {
                        Some(path) => self.execute(&format!("SAUVE {}", path.display())),
                        None => self.dialog = Some(ask(DialogPurpose::SaveAs, None)),
                    }
                }
                if ui.button("Save as…").clicked() {
                    self.dialog = Some(ask(DialogPurpose::SaveAs, self.file.as_ref()));
                }
            });
            ui.menu_button("Scripts", |ui| {
                for script in &SCRIPTS {
                    if ui.button(script.name).on_hover_text(script.summary()).clicked() {
                        self.start_script(ScriptRun::new(script.name, script.text));
                    }
                }
                ui.separator();
                if ui.button("Script file…").clicked() {
                    self.dialog = Some(ask(DialogPurpose::Script, None));
                }
            });
            ui.menu_button("View", |ui| {
                for (name, view) in [
                    ("Iso (1)", View::Iso),
                    ("Front (2)", View::Front),
                    ("Side (3)", View::Side),
                    ("Top (4)", View::Top),
                ] {
                    if ui.button(name).clicked() {
                        self.view.camera.set_view(view);
                        self.view.fit_pending = true;
                    }
                }
                if ui.button("Fit (F)").clicked() {
                    self.view.fit_pending = true;
                }
            });
            if let Some(run) = &self.script {
                let (at, of) = run.progress();
                ui.separator();
                ui.label(format!("running {} — line {at} of {of}", run.name()));
                if ui.button("Stop script").clicked() {
                    self.end_script("stopped by the operator");
                }
            }
        });
    }

    fn new_memory(&mut self, memory: SpaceMemory, what: &str) {
        self.session.replace_memory(memory);
        self.file = None;
        self.view.selected = None;
        self.view.hovered = None;
        self.console.say(format!("{what}: the memory of space replaced"), false);
    }

    /// Takes the answer of a file dialog, once given.
    pub(super) fn poll_dialog(&mut self) {
        let Some(pending) = &self.dialog else { return };
        let answer = match pending.answer.try_recv() {
            Ok(answer) => answer,
            Err(mpsc::TryRecvError::Empty) => return,
            Err(mpsc::TryRecvError::Disconnected) => None,
        };
        let purpose = pending.purpose;
        self.dialog = None;
        let Some(path) = answer else { return };
        match purpose {
            DialogPurpose::Open => {
                self.execute(&format!("CHARGE {}", path.display()));
                if !self.console.last_was_error() {
                    self.file = Some(path);
                }
            }
            DialogPurpose::SaveAs => {
                self.execute(&format!("SAUVE {}", path.display()));
                if !self.console.last_was_error() {
                    self.file = Some(path);
                }
            }
            DialogPurpose::Script => match std::fs::read_to_string(&path) {
                Ok(text) => {
                    let name = path.file_name().map_or_else(
                        || path.display().to_string(),
                        |n| n.to_string_lossy().into_owned(),
                    );
                    self.start_script(ScriptRun::new(&name, &text));
                }
                Err(e) => self.console.say(format!("{}: {e}", path.display()), true),
            },
        }
    }
}
