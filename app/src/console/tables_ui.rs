//! The tables panel: the five tables of the memory of space as editable tables, one tab each.
//! A coordinate or an angle is edited in place (drag it, or click and type); trihedra show the
//! aeronautical angles ψ θ φ and, where |θ| > 60°, the second system α β γ as well, each editable,
//! while the stored value stays an exact quaternion. Teach buttons store the present pose
//! (DEFIPT / DEFITR AB AP); a row's × deletes it (SUPTAB). The obstacles (OB) show their name,
//! shape and centre, the centre editable while the gripper does not hold them; OB00, the floor,
//! is read-only. Rows are drawn only where visible, so 10 000 points cost nothing; the selected
//! element's row is highlighted and scrolled to.

use nalgebra::{UnitQuaternion, Vector3};

use super::scene::ViewElement;
use super::workstation::Workstation;
use crate::interpreter::report::margins_line;
use crate::memory::angles::{Angles1, Angles2};
use crate::memory::{ObstacleShape, TableKind};

/// What the tables panel remembers.
#[derive(Debug)]
pub struct TablesState {
    /// The table shown.
    pub tab: TableKind,
    /// Scroll to the selected element's row in the next frame.
    pub scroll_to_selected: bool,
}

impl Default for TablesState {
    fn default() -> Self {
        Self { tab: TableKind::Ma, scroll_to_selected: false }
    }
}

/// What a frame of the panel asks for, carried out once the rows are drawn.
enum TableEdit {
    Point(usize, Vector3<f64>, bool),
    Trihedron(usize, UnitQuaternion<f64>, bool),
    Obstacle(usize, Vector3<f64>, bool),
    Command(String),
    Select(ViewElement),
}

/// The height of a point row and of a trihedron row with one or two systems, points.
const ROW: f32 = 22.0;

/// A cell: drag it, or click it and type. `name` is what a screen reader (and a test) calls it.
fn coordinate(
    ui: &mut egui::Ui,
    value: &mut f64,
    speed: f64,
    suffix: &str,
    name: &str,
) -> egui::Response {
    let r = ui.add_sized(
        [68.0, 18.0],
        egui::DragValue::new(value).speed(speed).fixed_decimals(2).suffix(suffix),
    );
    let enabled = ui.is_enabled();
    r.widget_info(|| egui::WidgetInfo::labeled(egui::Role::SpinButton, enabled, name));
    r
}

impl Workstation {
    pub(super) fn tables_ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            for tab in [TableKind::Ma, TableKind::Ta, TableKind::Mp, TableKind::Tp, TableKind::Ob] {
                let count = match tab {
                    TableKind::Ma => self.memory().ma.len(),
                    TableKind::Ta => self.memory().ta.len(),
                    TableKind::Mp => self.memory().mp.len(),
                    TableKind::Tp => self.memory().tp.len(),
                    TableKind::Ob => self.memory().ob.len(),
                };
                ui.selectable_value(&mut self.tables.tab, tab, format!("{tab} ({count})"));
            }
        });
        let tool = self.memory().active_tool;
        ui.horizontal_wrapped(|ui| match self.tables.tab {
            TableKind::Ma => {
                if ui
                    .button(format!("Teach MP{tool:02} here"))
                    .on_hover_text(format!(
                        "DEFIPT AB AP MP {tool:02}: a new point where MP{tool:02} is"
                    ))
                    .clicked()
                {
                    self.execute(&format!("DEFIPT AB AP MP {tool:02}"));
                }
                if ui
                    .button("New point…")
                    .on_hover_text("DEFIPT AB CO: asks COORDONNEE ?")
                    .clicked()
                {
                    self.execute("DEFIPT AB CO");
                }
            }
            TableKind::Ta => {
                if ui
                    .button("Teach the attitude")
                    .on_hover_text("DEFITR AB AP TP 00: a new trihedron at the gripper's attitude")
                    .clicked()
                {
                    self.execute("DEFITR AB AP TP 00");
                }
            }
            TableKind::Mp => {
                if ui
                    .button("New OT point…")
                    .on_hover_text("DEFIPT PI CO: asks COORDONNEE ?")
                    .clicked()
                {
                    self.execute("DEFIPT PI CO");
                }
            }
            TableKind::Tp => {
                ui.label("OT trihedra: DEFITR PI …");
            }
            TableKind::Ob => {
                ui.label("obstacles: DEFIOB BOITE, CYLIND or SPHERE …");
                ui.label(margins_line(&self.memory().margins))
                    .on_hover_text("MARGES di ds [pad] sets them");
            }
        });
        ui.separator();
        let edits = match self.tables.tab {
            t @ (TableKind::Ma | TableKind::Mp) => self.point_rows(ui, t),
            t @ (TableKind::Ta | TableKind::Tp) => self.trihedron_rows(ui, t),
            TableKind::Ob => self.obstacle_rows(ui),
        };
        for edit in edits {
            self.apply(edit);
        }
    }

    fn apply(&mut self, edit: TableEdit) {
        let table = self.tables.tab;
        let result = match edit {
            TableEdit::Point(n, p, log) => self.session.set_point(table, n, p).map(|l| (l, log)),
            TableEdit::Trihedron(n, q, log) => {
                self.session.set_trihedron(table, n, q).map(|l| (l, log))
            }
            TableEdit::Obstacle(n, centre, log) => {
                self.session.set_obstacle_centre(n, centre).map(|l| (l, log))
            }
            TableEdit::Command(line) => {
                self.execute(&line);
                return;
            }
            TableEdit::Select(e) => {
                self.view.selected = Some(e);
                return;
            }
        };
        match result {
            Ok((line, true)) => self.console.say(format!("edited: {line}"), false),
            Ok((_, false)) => {}
            Err(e) => self.console.say(e.to_string(), true),
        }
    }

    /// The row index of the selected element in `numbers`, when it is of `table`.
    fn selected_row(&self, table: TableKind, numbers: &[usize]) -> Option<(usize, usize)> {
        match self.view.selected {
            Some(ViewElement::Point(t, n) | ViewElement::Trihedron(t, n)) if t == table => {
                numbers.iter().position(|&m| m == n).map(|row| (row, n))
            }
            _ => None,
        }
    }

    fn scroll_area(&mut self, row_height: f32, row: Option<usize>) -> egui::ScrollArea {
        let area = egui::ScrollArea::vertical().auto_shrink([false, false]);
        match row {
            Some(r) if std::mem::take(&mut self.tables.scroll_to_selected) => {
                area.vertical_scroll_offset((r as f32 - 3.0).max(0.0) * row_height)
            }
            _ => area,
        }
    }

    fn point_rows(&mut self, ui: &mut egui::Ui, table: TableKind) -> Vec<TableEdit> {
        let absolute = table == TableKind::Ma;
        let numbers: Vec<usize> = self.memory().points(absolute).iter().map(|(n, _)| n).collect();
        let selected = self.selected_row(table, &numbers);
        let height = ROW + ui.spacing().item_spacing.y;
        let area = self.scroll_area(height, selected.map(|s| s.0));
        let memory = self.session.memory();
        let mut edits = Vec::new();
        area.show_rows(ui, ROW, numbers.len(), |ui, rows| {
            for &n in &numbers[rows] {
                let Ok(p) = memory.points(absolute).get(n) else { continue };
                let mut v = *p;
                ui.horizontal(|ui| {
                    let is_selected = selected.is_some_and(|s| s.1 == n);
                    if ui.selectable_label(is_selected, format!("{table}{n:02}")).clicked() {
                        edits.push(TableEdit::Select(ViewElement::Point(table, n)));
                    }
                    let mut changed = false;
                    let mut done = false;
                    for (axis, letter) in ["x", "y", "z"].into_iter().enumerate() {
                        let name = format!("{table}{n:02} {letter}");
                        let r = ui.add_enabled_ui(n > 0, |ui| {
                            coordinate(ui, &mut v[axis], 1.0, "", &name)
                        });
                        changed |= r.inner.changed();
                        done |= r.inner.drag_stopped() || r.inner.lost_focus();
                    }
                    if changed || done {
                        edits.push(TableEdit::Point(n, v, done));
                    }
                    if n > 0 && ui.small_button("×").on_hover_text("delete (SUPTAB)").clicked() {
                        let letter = if absolute { 'A' } else { 'P' };
                        edits.push(TableEdit::Command(format!("SUPTAB M {letter} {n:02}")));
                    }
                });
            }
        });
        edits
    }

    fn trihedron_rows(&mut self, ui: &mut egui::Ui, table: TableKind) -> Vec<TableEdit> {
        let absolute = table == TableKind::Ta;
        let numbers: Vec<usize> = self.memory().trihedra(absolute).iter().map(|(n, _)| n).collect();
        let selected = self.selected_row(table, &numbers);
        // Rows of two lines: system 1, and system 2 where it is shown (or room for it).
        let row = ROW * 2.0;
        let height = row + ui.spacing().item_spacing.y;
        let area = self.scroll_area(height, selected.map(|s| s.0));
        let memory = self.session.memory();
        let mut edits = Vec::new();
        area.show_rows(ui, row, numbers.len(), |ui, rows| {
            for &n in &numbers[rows] {
                let Ok(q) = memory.trihedra(absolute).get(n) else { continue };
                let one = Angles1::from_rotation(q);
                let two = Angles2::from_rotation(q);
                ui.vertical(|ui| {
                    ui.set_min_height(row);
                    ui.horizontal(|ui| {
                        let is_selected = selected.is_some_and(|s| s.1 == n);
                        if ui.selectable_label(is_selected, format!("{table}{n:02}")).clicked() {
                            edits.push(TableEdit::Select(ViewElement::Trihedron(table, n)));
                        }
                        let mut a = [one.psi, one.theta, one.phi].map(f64::to_degrees);
                        let (changed, done) =
                            angle_cells(ui, &mut a, n > 0, &format!("{table}{n:02}"), "ψθφ");
                        if changed || done {
                            let r = a.map(f64::to_radians);
                            let q = Angles1 { psi: r[0], theta: r[1], phi: r[2] }.to_rotation();
                            edits.push(TableEdit::Trihedron(n, q, done));
                        }
                        if n > 0 && ui.small_button("×").on_hover_text("delete (SUPTAB)").clicked()
                        {
                            let letter = if absolute { 'A' } else { 'P' };
                            edits.push(TableEdit::Command(format!("SUPTAB T {letter} {n:02}")));
                        }
                    });
                    if one.needs_second_system() {
                        ui.horizontal(|ui| {
                            ui.add_space(38.0);
                            let mut a = [two.alpha, two.beta, two.gamma].map(f64::to_degrees);
                            let (changed, done) =
                                angle_cells(ui, &mut a, n > 0, &format!("{table}{n:02}"), "αβγ");
                            if changed || done {
                                let r = a.map(f64::to_radians);
                                let q =
                                    Angles2 { alpha: r[0], beta: r[1], gamma: r[2] }.to_rotation();
                                edits.push(TableEdit::Trihedron(n, q, done));
                            }
                        });
                    }
                });
            }
        });
        edits
    }

    /// The obstacles: number and name, shape, centre x y z (R0; R_A while held, then read-only),
    /// a delete button; the floor, OB00, read-only.
    fn obstacle_rows(&mut self, ui: &mut egui::Ui) -> Vec<TableEdit> {
        let numbers: Vec<usize> = self.memory().ob.iter().map(|(n, _)| n).collect();
        // Rows of two lines: the number, name and shape; the centre's cells.
        let row = ROW * 2.0;
        let area = self.scroll_area(row + ui.spacing().item_spacing.y, None);
        let memory = self.session.memory();
        let mut edits = Vec::new();
        area.show_rows(ui, row, numbers.len(), |ui, rows| {
            for &n in &numbers[rows] {
                let Ok(o) = memory.ob.get(n) else { continue };
                let mut c = o.centre;
                ui.vertical(|ui| {
                    ui.set_min_height(row);
                    let held = if o.held { ", held (centre in R_A)" } else { "" };
                    let words = format!("OB{n:02} {}: {}{held}", o.name, o.shape.describe());
                    ui.add(egui::Label::new(&words).truncate()).on_hover_text(&words);
                    if matches!(o.shape, ObstacleShape::Floor) || n == 0 {
                        return;
                    }
                    ui.horizontal(|ui| {
                        ui.add_space(38.0);
                        let (mut changed, mut done) = (false, false);
                        ui.add_enabled_ui(!o.held, |ui| {
                            for (axis, letter) in ["x", "y", "z"].into_iter().enumerate() {
                                let name = format!("OB{n:02} {letter}");
                                let r = coordinate(ui, &mut c[axis], 1.0, "", &name)
                                    .on_disabled_hover_text("held: LACHE sets it down first");
                                changed |= r.changed();
                                done |= r.drag_stopped() || r.lost_focus();
                            }
                        });
                        if changed || done {
                            edits.push(TableEdit::Obstacle(n, c, done));
                        }
                        if ui.small_button("×").on_hover_text("delete (SUPTAB OB)").clicked() {
                            edits.push(TableEdit::Command(format!("SUPTAB OB {n:02}")));
                        }
                    });
                });
            }
        });
        edits
    }
}

/// Three angle cells, degrees; whether one changed and whether an edit ended.
fn angle_cells(
    ui: &mut egui::Ui,
    a: &mut [f64; 3],
    enabled: bool,
    element: &str,
    system: &str,
) -> (bool, bool) {
    let (mut changed, mut done) = (false, false);
    ui.add_enabled_ui(enabled, |ui| {
        for (value, name) in a.iter_mut().zip(system.chars()) {
            let r = coordinate(ui, value, 0.5, "°", &format!("{element} {name}"))
                .on_hover_text(format!("{name}, degrees"));
            changed |= r.changed();
            done |= r.drag_stopped() || r.lost_focus();
        }
    });
    (changed, done)
}
