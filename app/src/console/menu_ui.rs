//! The menu bar: File (New, New demo memory, Open…, Save, Save as…; in the browser Download and
//! Upload instead), Scripts (the shipped scripts, a script file…), View (the standard views,
//! fit). On the desktop Open and Save go through the interpreter's CHARGE and SAUVE, so the
//! console says what was done and a damaged file changes nothing; the native file dialogs run on
//! their own thread (in the browser, the file picker is awaited in a task): the UI never waits.

#[cfg(not(target_arch = "wasm32"))]
use std::path::PathBuf;

use std::sync::mpsc;

use teleassist_render::View;

use super::scripts::{SCRIPTS, demo_memory};
use super::workstation::Workstation;
use crate::interpreter::script::ScriptRun;
use crate::memory::SpaceMemory;

/// What a file dialog was opened for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DialogPurpose {
    /// Load a memory.
    Open,
    /// Save the memory (the browser downloads instead).
    #[cfg(not(target_arch = "wasm32"))]
    SaveAs,
    /// Run a script file.
    Script,
    /// Put the workstation on another arm (a URDF or robot data).
    #[cfg(not(target_arch = "wasm32"))]
    OpenArm,
}

/// What a file dialog answered.
pub enum DialogAnswer {
    /// A path on this machine (the desktop).
    #[cfg(not(target_arch = "wasm32"))]
    Path(PathBuf),
    /// A file's name and text, uploaded (the browser).
    #[cfg(target_arch = "wasm32")]
    Text(String, String),
}

/// A file dialog under way on its thread.
pub struct PendingDialog {
    purpose: DialogPurpose,
    answer: mpsc::Receiver<Option<DialogAnswer>>,
}

/// Opens a native file dialog on its own thread.
#[cfg(not(target_arch = "wasm32"))]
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
            DialogPurpose::OpenArm => {
                dialog.add_filter("arm (URDF or robot data)", &["urdf", "xml", "toml"]).pick_file()
            }
        };
        let _ = tx.send(path.map(DialogAnswer::Path));
    });
    PendingDialog { purpose, answer: rx }
}

/// Opens the browser's file picker; the answer is the file's text.
#[cfg(target_arch = "wasm32")]
fn upload(purpose: DialogPurpose) -> PendingDialog {
    let (tx, rx) = mpsc::channel();
    wasm_bindgen_futures::spawn_local(async move {
        let (what, ext) = match purpose {
            DialogPurpose::Script => ("command script", "txt"),
            DialogPurpose::Open => ("memory of space", "json"),
        };
        let answer = match rfd::AsyncFileDialog::new().add_filter(what, &[ext]).pick_file().await {
            Some(file) => {
                let text = String::from_utf8_lossy(&file.read().await).into_owned();
                Some(DialogAnswer::Text(file.file_name(), text))
            }
            None => None,
        };
        let _ = tx.send(answer);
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
                self.file_items(ui);
                #[cfg(not(target_arch = "wasm32"))]
                {
                    ui.separator();
                    self.connect_items(ui);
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
                    #[cfg(not(target_arch = "wasm32"))]
                    {
                        self.dialog = Some(ask(DialogPurpose::Script, None));
                    }
                    #[cfg(target_arch = "wasm32")]
                    {
                        self.dialog = Some(upload(DialogPurpose::Script));
                    }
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
            if let Some(run) = self.script() {
                let (at, of) = run.progress();
                ui.separator();
                ui.label(format!("running {} — line {at} of {of}", run.name()));
                if ui.button("Stop script").clicked() {
                    self.end_script("stopped by the operator");
                }
            }
        });
    }

    /// Open and Save on the desktop.
    #[cfg(not(target_arch = "wasm32"))]
    fn file_items(&mut self, ui: &mut egui::Ui) {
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
        ui.separator();
        if ui
            .button("Open arm…")
            .on_hover_text("a URDF or robot data file: the workstation on that arm")
            .clicked()
        {
            self.dialog = Some(ask(DialogPurpose::OpenArm, None));
        }
    }

    /// Download and Upload in the browser: the same file format as the desktop's.
    #[cfg(target_arch = "wasm32")]
    fn file_items(&mut self, ui: &mut egui::Ui) {
        if ui.button("Download memory").on_hover_text("as teleassist-memory.json").clicked() {
            let text = crate::memory::file::to_json(self.session.memory());
            match super::web_files::download("teleassist-memory.json", &text) {
                Ok(()) => {
                    self.console.say("memory downloaded as teleassist-memory.json".into(), false);
                }
                Err(e) => self.console.say(format!("download: {e}"), true),
            }
        }
        if ui.button("Upload memory…").clicked() {
            self.dialog = Some(upload(DialogPurpose::Open));
        }
    }

    fn new_memory(&mut self, memory: SpaceMemory, what: &str) {
        let warning = memory.other_arm_warning(self.session.model());
        self.session.replace_memory(memory);
        self.file = None;
        self.view.selected = None;
        self.view.hovered = None;
        self.console.say(format!("{what}: the memory of space replaced"), false);
        if let Some(warning) = warning {
            self.console.say(warning, true);
        }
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
        match answer {
            None => {}
            #[cfg(not(target_arch = "wasm32"))]
            Some(DialogAnswer::Path(path)) => self.answer_path(purpose, path),
            #[cfg(target_arch = "wasm32")]
            Some(DialogAnswer::Text(name, text)) => match purpose {
                DialogPurpose::Script => self.start_script(ScriptRun::new(&name, &text)),
                DialogPurpose::Open => match crate::memory::file::from_json(&text, None) {
                    Ok(memory) => self.new_memory(memory, &format!("uploaded {name}")),
                    Err(e) => self.console.say(format!("{name}: {e}"), true),
                },
            },
        }
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn answer_path(&mut self, purpose: DialogPurpose, path: PathBuf) {
        match purpose {
            DialogPurpose::Open => {
                if self.carry_out(&format!("CHARGE {}", path.display())) {
                    self.file = Some(path);
                }
            }
            DialogPurpose::SaveAs => {
                if self.carry_out(&format!("SAUVE {}", path.display())) {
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
            // Taken in the next frame, which has the storage to keep this arm's memory in.
            DialogPurpose::OpenArm => self.arm_to_open = Some(path),
        }
    }
}
