//! The console panel: the interpreter's answers scrolling above a command line with history (up
//! and down arrows); errors in red.

use super::workstation::Workstation;

/// A line of the console.
#[derive(Debug, Clone)]
struct Line {
    text: String,
    error: bool,
}

/// The console's text and history.
#[derive(Debug, Default)]
pub struct ConsoleState {
    lines: Vec<Line>,
    input: String,
    history: Vec<String>,
    recalled: Option<usize>,
}

/// How many lines the console keeps.
const KEPT: usize = 2000;

impl ConsoleState {
    /// Adds an answer.
    pub fn say(&mut self, text: String, error: bool) {
        if self.lines.len() == KEPT {
            self.lines.remove(0);
        }
        self.lines.push(Line { text, error });
    }

    /// Echoes a command and remembers it.
    pub fn echo(&mut self, command: &str) {
        self.say(format!("> {command}"), false);
        if !command.trim().is_empty() && self.history.last().is_none_or(|l| l != command) {
            self.history.push(command.to_owned());
        }
        self.recalled = None;
    }

    /// The lines shown.
    pub fn lines(&self) -> impl Iterator<Item = &str> {
        self.lines.iter().map(|l| l.text.as_str())
    }

    fn recall(&mut self, older: bool) {
        if self.history.is_empty() {
            return;
        }
        let last = self.history.len() - 1;
        self.recalled = match (self.recalled, older) {
            (None, true) => Some(last),
            (Some(i), true) => Some(i.saturating_sub(1)),
            (Some(i), false) if i < last => Some(i + 1),
            _ => None,
        };
        self.input = self.recalled.map(|i| self.history[i].clone()).unwrap_or_default();
    }
}

impl Workstation {
    pub(super) fn console_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Console");
        let prompt = self.session.prompt();
        let height = ui.available_height() - 34.0;
        egui::ScrollArea::vertical().max_height(height.max(40.0)).stick_to_bottom(true).show(
            ui,
            |ui| {
                for line in &self.console.lines {
                    let colour = if line.error {
                        egui::Color32::from_rgb(255, 110, 100)
                    } else {
                        ui.visuals().text_color()
                    };
                    ui.label(egui::RichText::new(&line.text).monospace().color(colour));
                }
            },
        );
        ui.horizontal(|ui| {
            ui.label(egui::RichText::new(prompt.unwrap_or(">")).monospace().strong());
            let edit = egui::TextEdit::singleline(&mut self.console.input)
                .id_salt("command line")
                .font(egui::TextStyle::Monospace)
                .hint_text("a command, e.g. COINCI MP 01 MA 01 V 50 (HELP lists them)")
                .desired_width(f32::INFINITY);
            let response = ui.add(edit);
            if response.has_focus() {
                if ui.input(|i| i.key_pressed(egui::Key::ArrowUp)) {
                    self.console.recall(true);
                }
                if ui.input(|i| i.key_pressed(egui::Key::ArrowDown)) {
                    self.console.recall(false);
                }
            }
            if response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                let line = std::mem::take(&mut self.console.input);
                self.execute(&line);
                response.request_focus();
            }
        });
    }
}

impl ConsoleState {
    /// Puts a reference (e.g. `MA 03`) into the command line at its end.
    pub fn insert_reference(&mut self, reference: &str) {
        if !self.input.is_empty() && !self.input.ends_with(' ') {
            self.input.push(' ');
        }
        self.input.push_str(reference);
    }
}
