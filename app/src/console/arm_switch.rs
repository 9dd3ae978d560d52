//! File > Open arm… on the desktop: the workstation put on another arm, read from its URDF or
//! robot data as `--robot` reads it (its meshes, its collision shapes). Nothing of the arm left
//! is lost: its memory is kept under that arm's storage key first; the new arm takes its own
//! (the last session's on it, else an empty one), its simulated arm starts at its home, and the
//! console's lines, the camera and the gamepad mapping stay. Refused while on a node (a console
//! is on the node's arm) and while a script runs; the workstation is unchanged then.

use std::path::Path;

use super::workstation::Workstation;
use super::workstation_start::{local_controller, start_memory};
use crate::cli::NamedArm;

impl Workstation {
    /// Puts the workstation on the arm in `path` (a URDF, or robot data), keeping the memory of
    /// the arm it leaves in `storage` first; the new arm's name.
    ///
    /// # Errors
    /// In words, when on a node, while a script runs, or when the file is not an arm this drives
    /// (its meshes included); the workstation is unchanged then.
    pub fn open_arm_file(
        &mut self,
        path: &Path,
        storage: Option<&mut dyn eframe::Storage>,
    ) -> Result<String, String> {
        if self.remote.is_some() {
            return Err(
                "on a node the arm is the node's: disconnect first (File > Disconnect)".to_owned()
            );
        }
        if self.script.is_some() {
            return Err("a script is running: stop it first".to_owned());
        }
        let arm = NamedArm::load(Some(path), &[])
            .and_then(NamedArm::guarded)
            .map_err(|e| e.to_string())?;
        let (meshes, looks) = arm.meshes().map_err(|e| e.to_string())?;
        let model = arm.model;
        let mut storage = storage;
        if let Some(storage) = storage.as_deref_mut() {
            eframe::App::save(self, storage);
        }
        let (memory, origin, unreadable) = start_memory(storage.as_deref().map(|s| s as _), &model);
        let (port, restart) = local_controller(&model).map_err(|e| e.to_string())?;
        let mut next = Self::with_arm(model, memory, port).map_err(|e| e.to_string())?;
        next.meshes = meshes;
        next.restart = Some(restart);
        next.unreadable = unreadable;
        next.sticks.mapping = self.sticks.mapping.clone();
        next.console = std::mem::take(&mut self.console);
        std::mem::swap(&mut next.view, &mut self.view);
        next.view.selected = None;
        next.view.hovered = None;
        next.view.context = None;
        next.view.fit_pending = true;
        let name = next.model.name.clone();
        // The arm left stops as its controller goes.
        *self = next;
        self.console.say(
            format!("the arm is now {name} (from {}), drawn with {looks}", path.display()),
            false,
        );
        let guards = crate::cell::body::guarded_with(&self.model);
        self.console.say(format!("the cell guards it with {guards}"), false);
        let solved = crate::robot::IkSolver::new(&self.model).method().words();
        self.console.say(format!("its inverse kinematics: {solved}"), false);
        self.console.say(format!("memory of space: {origin}"), false);
        Ok(name)
    }
}
