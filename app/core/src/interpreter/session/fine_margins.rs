//! Fine margins are scoped (SPEC §7): MARGES under the usual stop distance or padding (a
//! grasp's, the fingers round a part) keeps the margins it replaced, and they come back at STOP,
//! at the end of a script and when a line of it fails, so that no failure between two MARGES
//! leaves the cell guarded by a grasp's margins. Under fine margins the controller runs
//! automatic motions at V 10 at most, at every port.

use super::Session;
use super::report::margins_line;
use crate::control::runtime::ControllerPort;
use crate::memory::Margins;

impl<P: ControllerPort> Session<P> {
    /// Keeps the margins in force before `new` when `new` are fine and those were not; forgets
    /// them when `new` are not fine (set by hand, they are the usual ones now).
    pub(super) fn scope_margins(&mut self, new: &Margins) {
        if !new.is_fine() {
            self.usual_margins = None;
        } else if self.usual_margins.is_none() && !self.memory.margins.is_fine() {
            self.usual_margins = Some(self.memory.margins);
        }
    }

    /// Puts back the margins fine ones replaced, if fine ones are in force: what the console
    /// says of it, if anything changed. Called at STOP, at a script's end and when a line of it
    /// fails.
    pub fn restore_usual_margins(&mut self) -> Option<String> {
        let usual = self.usual_margins.take()?;
        if !self.memory.margins.is_fine() {
            return None;
        }
        self.memory.margins = usual;
        self.cell_changed();
        Some(format!("the usual margins again: {}", margins_line(&usual)))
    }
}

#[cfg(test)]
mod tests {
    use crate::interpreter::{Session, Waiting};

    fn session()
    -> Session<crate::control::runtime::SteppedController<crate::control::execution::SimulatedArm>>
    {
        let model = crate::robot::ArmModel::rv80().unwrap_or_else(|e| panic!("{e}"));
        let arm = crate::control::execution::SimulatedArm::new(&model, model.home);
        let config = crate::control::runtime::ControllerConfig::default();
        let controller = crate::control::runtime::Controller::new(model.clone(), config, arm)
            .unwrap_or_else(|e| panic!("{e}"));
        let port = crate::control::runtime::SteppedController::new(controller, false);
        let memory = crate::memory::SpaceMemory::new(model.gripper_centre_in_ra * 1e3);
        Session::new(model, memory, port, Waiting::Script)
    }

    #[test]
    fn fine_margins_come_back_to_the_usual_ones_once() {
        let mut s = session();
        s.execute("MARGES 150 5 2").unwrap_or_else(|e| panic!("{e}"));
        s.execute("MARGES 150 4 2").unwrap_or_else(|e| panic!("{e}"));
        let said = s.restore_usual_margins().unwrap_or_default();
        assert!(said.contains("stop 20.00 mm"), "{said}");
        assert_eq!(s.memory().margins, crate::memory::Margins::default());
        assert_eq!(s.restore_usual_margins(), None);
        // A memory loaded brings its own margins: nothing is put back over them.
        s.execute("MARGES 150 5 2").unwrap_or_else(|e| panic!("{e}"));
        let memory = s.memory().clone();
        s.replace_memory(memory);
        assert_eq!(s.restore_usual_margins(), None);
        // Usual margins set by hand are the usual ones from then on.
        s.execute("MARGES 200 30 10").unwrap_or_else(|e| panic!("{e}"));
        s.execute("MARGES 150 5 2").unwrap_or_else(|e| panic!("{e}"));
        let _ = s.restore_usual_margins();
        assert!((s.memory().margins.stop_mm - 30.0).abs() < 1e-12);
    }
}
