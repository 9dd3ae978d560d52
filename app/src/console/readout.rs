//! What the tests, the page's status readout and the curious read of the workstation: the
//! controller's latest state, the memory, the console's lines, the command line, the view's
//! hovered and selected elements.

use super::scene::ViewElement;
use super::workstation::Workstation;
use crate::control::runtime::Snapshot;
use crate::memory::SpaceMemory;

impl Workstation {
    /// Obstacle `number` as the operator reads it: "TABLE (OB01)".
    #[must_use]
    pub fn obstacle_label(&self, number: usize) -> String {
        self.session.obstacle_label(number)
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

    /// The console's last `n` lines.
    #[must_use]
    pub fn console_tail(&self, n: usize) -> Vec<String> {
        let lines: Vec<&str> = self.console.lines().collect();
        lines[lines.len().saturating_sub(n)..].iter().map(|l| (*l).to_owned()).collect()
    }

    /// The words underlined as at fault in the console.
    #[must_use]
    pub fn underlined_words(&self) -> Vec<String> {
        self.console.underlined().collect()
    }

    /// Where the command line was drawn in the last frame, points.
    #[must_use]
    pub fn command_line_rect(&self) -> egui::Rect {
        self.console.line_rect
    }

    /// Where the restart button was drawn in the last frame (a controller that died), points.
    #[must_use]
    pub fn restart_button_rect(&self) -> Option<egui::Rect> {
        self.restart_rect
    }

    /// Where the 3D view was drawn in the last frame, points.
    #[must_use]
    pub fn view_rect(&self) -> egui::Rect {
        self.view.rect
    }

    /// Whether the command line has the keyboard.
    #[must_use]
    pub fn command_line_focused(&self) -> bool {
        self.console.line_focused
    }

    /// The question the command line asks (`COORDONNEE ?`), if any.
    #[must_use]
    pub fn command_line_prompt(&self) -> Option<&'static str> {
        self.session.prompt()
    }

    /// How long the controller took to take the last stop confirmed, its own clock, seconds.
    #[must_use]
    pub fn stop_latency_secs(&self) -> Option<f64> {
        self.session.stop_latency_secs()
    }

    /// The command line as typed so far.
    #[must_use]
    pub fn command_line(&self) -> &str {
        self.console.input()
    }

    /// The element under the mouse in the view.
    #[must_use]
    pub fn hovered(&self) -> Option<ViewElement> {
        self.view.hovered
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
}
