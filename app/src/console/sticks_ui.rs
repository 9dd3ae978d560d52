//! The sticks panel: four on-screen sticks, each drawn with the axes its coordinations read (a
//! slider for one axis, a pad for two, a pad and a bar for three) and the coordination each axis
//! drives. Drag to deflect; on release it springs back to the centre. The keyboard and the gamepad
//! deflect the same sticks, and the knob shows the sum. Each frame the sticks go to the
//! controller — but only while the window has the focus: when it loses it nothing is sent, and
//! the controller reads the silent sticks as released within 200 ms.

use super::gamepad::Gamepad;
use super::stick_inputs::{self, PadAxis, PadMapping, StickAxes};
use super::workstation::Workstation;
use crate::control::runtime::ControllerPort;
use crate::control::sticks::{STICKS, StickSample};
use crate::interpreter::script::ScriptRun;

/// What the sticks panel remembers.
pub struct SticksState {
    /// The on-screen sticks' deflections.
    pub dragged: StickAxes,
    /// The sum of every source last sent.
    pub combined: StickAxes,
    /// The gamepad mapping (saved with the layout).
    pub mapping: PadMapping,
    /// The gamepad.
    pub gamepad: Gamepad,
    /// The mapping editor is open.
    pub editing_mapping: bool,
}

impl SticksState {
    /// Sticks at rest with `mapping`.
    #[must_use]
    pub fn new(mapping: PadMapping) -> Self {
        Self {
            dragged: [[0.0; 3]; STICKS],
            combined: [[0.0; 3]; STICKS],
            mapping,
            gamepad: Gamepad::new(),
            editing_mapping: false,
        }
    }
}

const PAD: f32 = 92.0;
const BAR: f32 = 16.0;
const AXES: [&str; 3] = ["x", "y", "z"];

/// One on-screen stick control: a pad (x right, y up), a horizontal slider (x) or a vertical
/// bar (z).
struct Control<'a> {
    size: egui::Vec2,
    /// Its accessible name, e.g. `stick 1`.
    label: &'a str,
    /// The deflection drawn (every source summed).
    shown: [f64; 2],
    horizontal: bool,
    vertical: bool,
    /// Some coordination reads it.
    live: bool,
    /// How it feels the cell: the resistance of its two drawn axes, and the nearness.
    feel: ([f32; 2], f32),
}

/// Draws a control; returns its deflection while the pointer holds it down.
fn deflect(ui: &mut egui::Ui, c: &Control<'_>) -> Option<[f64; 2]> {
    let Control { size, label, shown, horizontal, vertical, live, feel } = *c;
    let (rect, response) = ui.allocate_exact_size(size, egui::Sense::drag());
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Slider, live, label));
    let visuals = ui.visuals();
    let painter = ui.painter_at(rect);
    let centre = rect.center();
    let fill = if live { visuals.extreme_bg_color } else { visuals.faint_bg_color };
    painter.rect_filled(rect, 6.0, fill);
    // The travel toward the cell, shaded as much as the damper cuts it.
    let shade =
        |r: f32| egui::Color32::from_rgb(230, 40, 30).gamma_multiply(r.abs().clamp(0.0, 1.0) * 0.6);
    let (rx, ry) = (feel.0[0], feel.0[1]);
    if horizontal && rx != 0.0 {
        let (l, r) = if rx > 0.0 { (centre.x, rect.right()) } else { (rect.left(), centre.x) };
        let half = egui::Rect::from_x_y_ranges(l..=r, rect.y_range());
        painter.rect_filled(half, 6.0, shade(rx));
    }
    if vertical && ry != 0.0 {
        let (t, b) = if ry > 0.0 { (rect.top(), centre.y) } else { (centre.y, rect.bottom()) };
        let half = egui::Rect::from_x_y_ranges(rect.x_range(), t..=b);
        painter.rect_filled(half, 6.0, shade(ry));
    }
    let line = egui::Stroke::new(1.0, visuals.weak_text_color());
    if horizontal {
        painter.line_segment([rect.left_center(), rect.right_center()], line);
    }
    if vertical {
        painter.line_segment([rect.center_top(), rect.center_bottom()], line);
    }
    let half = rect.size() / 2.0 - egui::vec2(7.0, 7.0);
    #[allow(clippy::cast_possible_truncation)] // −1…1
    let knob = centre
        + egui::vec2(
            if horizontal { shown[0] as f32 * half.x } else { 0.0 },
            if vertical { -(shown[1] as f32) * half.y } else { 0.0 },
        );
    // From its neutral orange to red as the cell nears.
    let colour = if live {
        egui::Color32::from_rgb(240, 150, 40)
            .lerp_to_gamma(egui::Color32::from_rgb(255, 30, 20), feel.1)
    } else {
        visuals.weak_text_color()
    };
    painter.circle_filled(knob, 7.0, colour);
    if !response.is_pointer_button_down_on() {
        return None;
    }
    let pos = response.interact_pointer_pos()?;
    let d = pos - centre;
    let mut x = if horizontal { f64::from(d.x / half.x.max(1.0)) } else { 0.0 };
    let mut y = if vertical { f64::from(-d.y / half.y.max(1.0)) } else { 0.0 };
    let norm = x.hypot(y);
    if horizontal && vertical && norm > 1.0 {
        x /= norm;
        y /= norm;
    }
    Some([x.clamp(-1.0, 1.0), y.clamp(-1.0, 1.0)])
}

impl Workstation {
    pub(super) fn sticks_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.heading("Sticks");
            ui.label(egui::RichText::new("keys: W A S D Q E (1), I J K L U O (2)").small().weak());
        });
        ui.horizontal(|ui| {
            ui.label(egui::RichText::new(self.sticks.gamepad.status()).small());
            ui.label(egui::RichText::new("B / circle: STOP").small().weak());
            if ui.small_button("mapping…").clicked() {
                self.sticks.editing_mapping = !self.sticks.editing_mapping;
            }
        });
        ui.horizontal_top(|ui| {
            for stick in 0..STICKS {
                ui.vertical(|ui| {
                    ui.set_width(PAD + BAR + 14.0);
                    self.stick_ui(ui, stick);
                });
            }
        });
        if self.sticks.editing_mapping {
            self.mapping_window(ui.ctx());
        }
    }

    fn stick_ui(&mut self, ui: &mut egui::Ui, stick: usize) {
        let drives = stick_inputs::assignments(self.session.coordinations(), stick);
        let used = drives.each_ref().map(Option::is_some);
        ui.label(egui::RichText::new(format!("Stick {}", stick + 1)).strong());
        let shown = self.sticks.combined[stick];
        let mut drag = [0.0; 3];
        let live = used.iter().any(|u| *u);
        let name = format!("stick {}", stick + 1);
        let name_z = format!("stick {} z", stick + 1);
        let feel = self.stick_feel(stick);
        ui.horizontal(|ui| {
            // Two axes (or none yet): a pad; x alone: a slider.
            let two = used[1] || !live;
            if two || used[0] {
                let pad = Control {
                    size: egui::vec2(PAD, if two { PAD } else { 24.0 }),
                    label: &name,
                    shown: [shown[0], if two { shown[1] } else { 0.0 }],
                    horizontal: true,
                    vertical: two,
                    live,
                    feel: ([feel.resist[0], if two { feel.resist[1] } else { 0.0 }], feel.nearness),
                };
                if let Some([x, y]) = deflect(ui, &pad) {
                    drag[0] = x;
                    drag[1] = y;
                }
            }
            let bar = Control {
                size: egui::vec2(BAR, PAD),
                label: &name_z,
                shown: [0.0, shown[2]],
                horizontal: false,
                vertical: true,
                live,
                feel: ([0.0, feel.resist[2]], feel.nearness),
            };
            if used[2]
                && let Some([_, z]) = deflect(ui, &bar)
            {
                drag[2] = z;
            }
        });
        self.sticks.dragged[stick] = drag;
        if live {
            for (axis, name) in drives.iter().enumerate() {
                if let Some(name) = name {
                    ui.label(egui::RichText::new(format!("{}: {name}", AXES[axis])).small());
                }
            }
        } else {
            ui.label(egui::RichText::new("free").small().weak());
        }
    }

    fn mapping_window(&mut self, ctx: &egui::Context) {
        let mut open = true;
        egui::Window::new("Gamepad mapping").open(&mut open).resizable(false).show(ctx, |ui| {
            let mapping = &mut self.sticks.mapping;
            egui::Grid::new("mapping").striped(true).show(ui, |ui| {
                for pad in PadAxis::ALL {
                    let Some(b) = mapping.bindings.iter_mut().find(|b| b.pad == pad) else {
                        continue;
                    };
                    ui.label(pad.name());
                    let text = b.stick.map_or("unused".to_owned(), |s| {
                        format!("stick {} {}", s + 1, AXES.get(b.axis).unwrap_or(&"?"))
                    });
                    egui::ComboBox::from_id_salt(pad).selected_text(text).show_ui(ui, |ui| {
                        ui.selectable_value(&mut b.stick, None, "unused");
                        for s in 0..STICKS {
                            for (a, name) in AXES.iter().enumerate() {
                                let chosen = b.stick == Some(s) && b.axis == a;
                                if ui
                                    .selectable_label(chosen, format!("stick {} {name}", s + 1))
                                    .clicked()
                                {
                                    b.stick = Some(s);
                                    b.axis = a;
                                }
                            }
                        }
                    });
                    ui.checkbox(&mut b.invert, "reversed");
                    ui.end_row();
                }
            });
            ui.add(egui::Slider::new(&mut mapping.dead_zone, 0.0..=0.5).text("dead zone"));
            if ui.button("Defaults").clicked() {
                *mapping = PadMapping::default();
            }
        });
        self.sticks.editing_mapping = open;
    }

    /// Sends the sticks to the controller, while the window has the focus and a stick
    /// coordination is in force; keys are read only when no text field wants them.
    pub(super) fn send_sticks(&mut self, ctx: &egui::Context) {
        let focused = ctx.input(|i| i.focused);
        let typing = ctx.egui_wants_keyboard_input();
        let keys = if focused && !typing {
            ctx.input(|i| stick_inputs::from_keys(|k| i.key_down(k)))
        } else {
            [[0.0; 3]; STICKS]
        };
        let pad = self
            .sticks
            .gamepad
            .poll()
            .map_or([[0.0; 3]; STICKS], |values| self.sticks.mapping.apply(&values));
        // A script's MANCHE holds its stick as the operator would.
        let mut script = [[0.0; 3]; STICKS];
        if let Some((stick, axes)) = self.script().and_then(ScriptRun::held_stick) {
            script[stick] = axes;
        }
        self.sticks.combined = if focused {
            stick_inputs::combine(&[self.sticks.dragged, keys, pad, script])
        } else {
            self.sticks.dragged = [[0.0; 3]; STICKS];
            [[0.0; 3]; STICKS]
        };
        let script_holds = self.script().and_then(ScriptRun::held_stick).is_some();
        if !focused && script_holds {
            // The window away, a script's MANCHE still holds its stick (the others at rest).
            for (stick, axes) in script.iter().enumerate() {
                let _ = self.session.port().stick(stick, StickSample { axes: *axes });
            }
            return;
        }
        if !focused || self.session.coordinations().is_empty() {
            return;
        }
        for (stick, axes) in self.sticks.combined.iter().enumerate() {
            let sample = StickSample { axes: *axes };
            let _ = self.session.port().stick(stick, sample);
        }
    }
}

impl Workstation {
    /// Sensation feedback: the gamepad rumbles as the arm nears the cell, and pulses once when
    /// the cell takes a protective stop.
    pub(super) fn feel_the_cell(&mut self) {
        let margins = self.session.memory().margins;
        let strength = self.snapshot.nearest.map_or(0.0, |p| {
            let margins = margins.for_pair(crate::cell::proximity::is_own(p.body, p.other));
            super::rumble::strength(Some(p.distance), &margins)
        });
        let stopped = self.snapshot.cell_stop.is_some() && self.snapshot.stopped;
        let pulse = stopped && !self.stop_felt;
        self.stop_felt = stopped;
        self.sticks.gamepad.feel(strength, pulse);
    }
}
