//! The console panel: the interpreter's answers scrolling above a command line with history (up
//! and down arrows) and completion (Tab); errors in red, with the word at fault underlined in the
//! echoed command. A pending `COORDONNEE ?` shows as the line's prompt and is answered there.

use super::completion;
use super::workstation::Workstation;
use crate::interpreter::InterpretError;

/// A line of the console.
#[derive(Debug, Clone)]
struct Line {
    text: String,
    error: bool,
    /// Characters to underline: the start and the count.
    fault: Option<(usize, usize)>,
}

/// The console's text and history.
#[derive(Debug)]
pub struct ConsoleState {
    lines: Vec<Line>,
    /// Lines ever added (the relay to the observers counts from it).
    said: u64,
    input: String,
    history: Vec<String>,
    recalled: Option<usize>,
    /// Put the cursor at the end of the line in the next frame.
    cursor_to_end: bool,
    /// Where the command line was drawn.
    pub line_rect: egui::Rect,
    /// Whether it had the keyboard.
    pub line_focused: bool,
}

impl Default for ConsoleState {
    fn default() -> Self {
        Self {
            lines: Vec::new(),
            said: 0,
            input: String::new(),
            history: Vec::new(),
            recalled: None,
            cursor_to_end: false,
            line_rect: egui::Rect::NOTHING,
            line_focused: false,
        }
    }
}

/// How many lines the console keeps.
const KEPT: usize = 2000;
/// What the echo puts before a command.
const ECHO: &str = "> ";

impl ConsoleState {
    /// Adds an answer.
    pub fn say(&mut self, text: String, error: bool) {
        if self.lines.len() == KEPT {
            self.lines.remove(0);
        }
        self.lines.push(Line { text, error, fault: None });
        self.said += 1;
    }

    /// How many lines were ever added.
    #[cfg(not(target_arch = "wasm32"))]
    #[must_use]
    pub fn said(&self) -> u64 {
        self.said
    }

    /// The lines added since `said` was [`ConsoleState::said`] (as many as are still kept).
    #[cfg(not(target_arch = "wasm32"))]
    #[must_use]
    pub fn since(&self, said: u64) -> Vec<String> {
        let new = usize::try_from(self.said.saturating_sub(said)).unwrap_or(usize::MAX);
        let skip = self.lines.len().saturating_sub(new);
        self.lines[skip..].iter().map(|l| l.text.clone()).collect()
    }

    /// Shows what the session says of the controller's events.
    pub fn notice(&mut self, notice: crate::interpreter::Notice) {
        use crate::interpreter::Notice;
        match notice {
            Notice::Say(text) => self.say(text, false),
            Notice::Warn(text) => self.say(text, true),
            Notice::Refused(e) => self.fault(&e),
        }
    }

    /// Echoes a command and remembers it.
    pub fn echo(&mut self, command: &str) {
        self.say(format!("{ECHO}{command}"), false);
        if !command.trim().is_empty() && self.history.last().is_none_or(|l| l != command) {
            self.history.push(command.to_owned());
        }
        self.recalled = None;
    }

    /// Reports an error of the last echoed command, underlining its word there.
    pub fn fault(&mut self, e: &InterpretError) {
        if let Some(echo) = self.lines.iter_mut().rev().find(|l| l.text.starts_with(ECHO)) {
            let start = ECHO.chars().count() + e.column.saturating_sub(1);
            // The word as the error names it may be spaced out as written (MA07 for `MA 07`).
            let wanted = e.word.chars().filter(|c| !c.is_whitespace()).count();
            let (mut seen, mut count) = (0, 0);
            for c in echo.text.chars().skip(start) {
                if seen == wanted {
                    break;
                }
                count += 1;
                seen += usize::from(!c.is_whitespace());
            }
            echo.fault = Some((start, count.max(1)));
        }
        self.say(e.to_string(), true);
    }

    /// The lines shown.
    pub fn lines(&self) -> impl Iterator<Item = &str> {
        self.lines.iter().map(|l| l.text.as_str())
    }

    /// The underlined word of each line that has one.
    pub fn underlined(&self) -> impl Iterator<Item = String> {
        self.lines.iter().filter_map(|l| {
            l.fault.map(|(start, count)| l.text.chars().skip(start).take(count).collect())
        })
    }

    /// The command line as typed so far.
    #[must_use]
    pub fn input(&self) -> &str {
        &self.input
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
        self.cursor_to_end = true;
    }

    /// Puts a reference (e.g. `MA 03`) into the command line at its end.
    pub fn insert_reference(&mut self, reference: &str) {
        if !self.input.is_empty() && !self.input.ends_with(' ') {
            self.input.push(' ');
        }
        self.input.push_str(reference);
        self.cursor_to_end = true;
    }
}

/// A line laid out with its fault underlined.
fn layout(line: &Line, ui: &egui::Ui) -> egui::text::LayoutJob {
    let colour =
        if line.error { egui::Color32::from_rgb(255, 110, 100) } else { ui.visuals().text_color() };
    let font = egui::TextStyle::Monospace.resolve(ui.style());
    let plain = egui::TextFormat::simple(font.clone(), colour);
    let mut job = egui::text::LayoutJob::default();
    let Some((start, count)) = line.fault else {
        job.append(&line.text, 0.0, plain);
        return job;
    };
    let byte = |chars: usize| line.text.char_indices().nth(chars).map_or(line.text.len(), |c| c.0);
    let (a, b) = (byte(start), byte(start + count));
    job.append(&line.text[..a], 0.0, plain.clone());
    let red = egui::Color32::from_rgb(255, 110, 100);
    let fault = egui::TextFormat {
        underline: egui::Stroke::new(2.0, red),
        color: red,
        ..egui::TextFormat::simple(font, red)
    };
    job.append(if a == b { " " } else { &line.text[a..b] }, 0.0, fault);
    job.append(&line.text[b..], 0.0, plain);
    job
}

impl Workstation {
    pub(super) fn console_ui(&mut self, ui: &mut egui::Ui) {
        ui.heading("Console");
        let prompt = self.session.prompt();
        let height = ui.available_height() - 34.0;
        egui::ScrollArea::vertical()
            .max_height(height.max(40.0))
            .auto_shrink([false, true])
            .stick_to_bottom(true)
            .show(ui, |ui| {
                for line in &self.console.lines {
                    ui.label(layout(line, ui));
                }
            });
        ui.horizontal(|ui| {
            ui.label(egui::RichText::new(prompt.unwrap_or(">")).monospace().strong());
            let hint = if prompt.is_some() {
                "x y z in mm"
            } else {
                "a command, e.g. COINCI MP 01 MA 01 V 50 (Tab completes, HELP lists them)"
            };
            let id = egui::Id::unique("command line");
            let edit = egui::TextEdit::singleline(&mut self.console.input)
                .id(id)
                .lock_focus(true)
                .font(egui::TextStyle::Monospace)
                .hint_text(hint)
                .desired_width(f32::INFINITY);
            let response = ui.add(edit);
            self.console.line_rect = response.rect;
            self.console.line_focused = response.has_focus();
            if response.has_focus() {
                if ui.input(|i| i.key_pressed(egui::Key::ArrowUp)) {
                    self.console.recall(true);
                }
                if ui.input(|i| i.key_pressed(egui::Key::ArrowDown)) {
                    self.console.recall(false);
                }
                if ui.input(|i| i.key_pressed(egui::Key::Tab)) {
                    self.complete();
                }
            }
            if response.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter)) {
                let line = std::mem::take(&mut self.console.input);
                self.execute(&line);
                response.request_focus();
            }
            if std::mem::take(&mut self.console.cursor_to_end)
                && let Some(mut state) = egui::TextEdit::load_state(ui.ctx(), id)
            {
                let end = egui::text::CCursor::new(self.console.input.chars().count());
                state.cursor.set_char_range(Some(egui::text::CCursorRange::one(end)));
                state.store(ui.ctx(), id);
            }
        });
    }

    fn complete(&mut self) {
        let c = completion::complete(&self.console.input, self.session.memory());
        if !c.candidates.is_empty() {
            self.console.say(c.candidates.join("  "), false);
        }
        self.console.input = c.line;
        self.console.cursor_to_end = true;
    }
}
