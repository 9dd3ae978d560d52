//! The 3D view panel: the renderer draws into the view's own textures (colour, MSAA, depth)
//! during egui's prepare step, with egui's encoder, and egui shows the result as an image. Drag
//! to orbit, right-drag (or shift-drag) to pan, scroll to zoom, keys 1–4 for the iso, front, side
//! and top views, F to fit; hover shows an element's values, a click selects it, a double click
//! puts its reference into the command line, a right click offers the obvious commands.

use egui_wgpu::{CallbackResources, CallbackTrait, ScreenDescriptor};
use teleassist_render::{Renderer, Scene, View, ViewTarget, wgpu};

use super::pick_cache::PickInputs;
use super::scene::{ViewElement, ViewInputs};
use super::workstation::Workstation;
use crate::interpreter::report::{attitude, mm3};
use crate::memory::TableKind;

/// The colour format of the view's texture: egui reads texture values as sRGB-coded, so the
/// texture holds them coded (the renderer encodes in its shaders for a non-sRGB format).
const VIEW_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

/// The renderer and the view's textures, kept among egui-wgpu's callback resources.
struct ViewResources {
    renderer: Renderer,
    target: Option<ViewTarget>,
}

/// This frame's scene, drawn in egui's prepare step.
struct SceneCallback {
    scene: Scene,
    size: (u32, u32),
}

impl CallbackTrait for SceneCallback {
    fn prepare(
        &self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        _screen: &ScreenDescriptor,
        encoder: &mut wgpu::CommandEncoder,
        resources: &mut CallbackResources,
    ) -> Vec<wgpu::CommandBuffer> {
        if let Some(res) = resources.get_mut::<ViewResources>()
            && let Some(target) = res.target.as_ref().filter(|t| t.size() == self.size)
            && res.renderer.prepare(device, queue, &self.scene, self.size.0, self.size.1).is_ok()
        {
            // A failed frame leaves the last one on screen; the next frame tries again.
            let _ = target.record(encoder, &res.renderer);
        }
        Vec::new()
    }

    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        _pass: &mut wgpu::RenderPass<'static>,
        _resources: &CallbackResources,
    ) {
    }
}

fn describe(w: &Workstation, e: ViewElement) -> String {
    let memory = w.session.memory();
    match e {
        ViewElement::Point(t, n) => {
            let p = memory.points(t == TableKind::Ma).get(n).copied().unwrap_or_default();
            format!("{t}{n:02} = ({}) mm", mm3(&p))
        }
        ViewElement::Trihedron(t, n) => {
            let q = memory.trihedra(t == TableKind::Ta).get(n).copied().unwrap_or_default();
            format!("{t}{n:02} = {}", attitude(&q, false))
        }
        ViewElement::Link(0) => "the base".to_owned(),
        ViewElement::Link(k) => format!("link {k}"),
    }
}

impl Workstation {
    /// Where an absolute point is drawn in the window, points (for the tests and the tooltips).
    #[must_use]
    pub fn screen_position(&self, table_point: (TableKind, usize)) -> Option<egui::Pos2> {
        let (TableKind::Ma, n) = table_point else { return None };
        let p = self.session.memory().ma.get(n).ok()?;
        let rect = self.view.rect;
        let ppp = self.view.pixels_per_point;
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // a panel's pixels
        let (w, h) = ((rect.width() * ppp).round() as u32, (rect.height() * ppp).round() as u32);
        let (x, y) = self.view.camera.project(super::convert::mm(p), w, h)?;
        Some(rect.min + egui::vec2(x, y) / ppp)
    }

    fn scene_for_view(&mut self, aspect: f32) -> Scene {
        let trace: Vec<_> = self.trace.iter().copied().collect();
        let target = self.session.motion_target();
        let inputs = ViewInputs {
            model: &self.model,
            meshes: &self.meshes,
            joints: self.snapshot.joints,
            memory: self.session.memory(),
            coordinations: self.session.coordinations(),
            target,
            trace: &trace,
            hovered: self.view.hovered,
            selected: self.view.selected,
            nearest: self.snapshot.nearest,
            cell_stop: self.snapshot.cell_stop,
        };
        let mut scene = inputs.scene(View::Iso, aspect);
        if std::mem::take(&mut self.view.fit_pending) {
            super::scene::frame(&mut self.view.camera, &scene, aspect);
        }
        scene.camera = self.view.camera;
        scene
    }

    fn camera_input(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let drag = response.drag_delta();
        let pan = response.dragged_by(egui::PointerButton::Secondary)
            || (response.dragged() && ui.input(|i| i.modifiers.shift));
        if pan {
            let h = response.rect.height().max(1.0);
            self.view.camera.pan(-drag.x / h, drag.y / h);
        } else if response.dragged_by(egui::PointerButton::Primary) {
            self.view.camera.orbit(-drag.x * 0.008, drag.y * 0.008);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.view.camera.zoom((-scroll * 0.002).exp());
            }
        }
        let keys = [
            (egui::Key::Num1, View::Iso),
            (egui::Key::Num2, View::Front),
            (egui::Key::Num3, View::Side),
            (egui::Key::Num4, View::Top),
        ];
        if !ui.ctx().egui_wants_keyboard_input() {
            for (key, view) in keys {
                if ui.input(|i| i.key_pressed(key)) {
                    self.view.camera.set_view(view);
                    self.view.fit_pending = true;
                }
            }
            if ui.input(|i| i.key_pressed(egui::Key::F)) {
                self.view.fit_pending = true;
            }
        }
    }

    fn context_menu(&mut self, ui: &mut egui::Ui, e: ViewElement) {
        let tool = self.session.memory().active_tool;
        let run = |w: &mut Self, ui: &mut egui::Ui, label: &str, line: String| {
            if ui.button(label).clicked() {
                w.execute(&line);
                ui.close();
            }
        };
        match e {
            ViewElement::Point(TableKind::Ma, n) => {
                run(
                    self,
                    ui,
                    "Coincide the active OT point with it",
                    format!("COINCI MP {tool:02} MA {n:02}"),
                );
                for axis in ["X", "Y", "Z"] {
                    run(
                        self,
                        ui,
                        &format!("Translate along {axis} of R0 through it (stick 1)"),
                        format!("TRADRO MA {n:02} {axis} A 00 V"),
                    );
                }
                if n > 0 {
                    run(self, ui, "Delete it", format!("SUPTAB M A {n:02}"));
                }
            }
            ViewElement::Point(TableKind::Mp, n) => {
                run(
                    self,
                    ui,
                    "Rotate about it (Z of R0, stick 1)",
                    format!("ROTAXE MP {n:02} Z A 00 V"),
                );
                run(self, ui, "Teach it as an absolute point", format!("DEFIPT AB AP MP {n:02}"));
            }
            ViewElement::Trihedron(TableKind::Ta, n) => {
                run(
                    self,
                    ui,
                    "Take its attitude (COINCI TP00 onto it)",
                    format!("COINCI TP 00 TA {n:02}"),
                );
                for axis in ["X", "Y", "Z"] {
                    run(
                        self,
                        ui,
                        &format!("Translate along its {axis} (stick 1)"),
                        format!("TRADRO {axis} A {n:02} V"),
                    );
                }
                if n > 0 {
                    run(self, ui, "Delete it", format!("SUPTAB T A {n:02}"));
                }
            }
            ViewElement::Trihedron(TableKind::Tp, n) => {
                run(self, ui, "Rotate about its Z (stick 1)", format!("ROTAXE Z P {n:02} V"));
            }
            _ => {
                ui.label(describe(self, e));
            }
        }
    }

    /// Hover, click, double click and context menu on the view's elements, picked in pixels of
    /// the view on an index kept while the scene stays the same.
    fn pick_input(
        &mut self,
        response: &egui::Response,
        (rect, ppp, size): (egui::Rect, f32, (u32, u32)),
        scene: &Scene,
    ) {
        let hover = response.hover_pos();
        let click = response.clicked().then(|| response.interact_pointer_pos()).flatten();
        let (hovered, clicked) = if hover.is_some() || click.is_some() {
            let inputs = PickInputs {
                camera: &self.view.camera,
                size,
                joints: &self.snapshot.joints,
                memory: self.session.memory(),
                emphasis: (self.view.hovered, self.view.selected),
            };
            let index = self.pick_cache.index(&inputs, scene);
            let at = |pos: egui::Pos2| {
                let local = (pos - rect.min) * ppp;
                index.pick(local.x, local.y).and_then(|p| ViewElement::from_id(p.id))
            };
            (hover.and_then(at), click.and_then(at))
        } else {
            (None, None)
        };
        self.view.hovered = hovered;
        if response.clicked() {
            self.select(clicked);
        }
        if response.double_clicked()
            && let Some(ViewElement::Point(t, n) | ViewElement::Trihedron(t, n)) =
                self.view.selected
        {
            self.console.insert_reference(&format!("{t} {n:02}"));
        }
        if let Some(e) = self.view.hovered {
            response.clone().on_hover_text(describe(self, e));
        }
        // The menu keeps the element it was opened on while the pointer is over the menu.
        if response.secondary_clicked() {
            self.view.context = self.view.hovered.or(self.view.selected);
        }
        if let Some(e) = self.view.context {
            let menu = response.context_menu(|ui| self.context_menu(ui, e));
            if menu.is_none() {
                self.view.context = None;
            }
        }
    }

    pub(super) fn view_ui(&mut self, ui: &mut egui::Ui, frame: &eframe::Frame) {
        let rect = ui.available_rect_before_wrap();
        self.view.rect = rect;
        self.view.pixels_per_point = ui.ctx().pixels_per_point();
        let response = ui.allocate_rect(rect, egui::Sense::click_and_drag());
        self.camera_input(ui, &response);
        let ppp = ui.ctx().pixels_per_point();
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        // a panel's size in pixels
        let size = (
            (rect.width() * ppp).round().max(16.0) as u32,
            (rect.height() * ppp).round().max(16.0) as u32,
        );
        let scene = self.scene_for_view(size.0 as f32 / size.1 as f32);
        self.pick_input(&response, (rect, ppp, size), &scene);
        let Some(render_state) = frame.wgpu_render_state() else {
            // Painted, not a widget: the view stays the one under the pointer.
            ui.painter().text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                "The 3D view needs the wgpu renderer.",
                egui::TextStyle::Body.resolve(ui.style()),
                ui.visuals().text_color(),
            );
            return;
        };
        let device = &render_state.device;
        let mut egui_renderer = render_state.renderer.write();
        if egui_renderer.callback_resources.get::<ViewResources>().is_none() {
            let renderer = Renderer::new(device, &render_state.queue, VIEW_FORMAT, 4);
            egui_renderer.callback_resources.insert(ViewResources { renderer, target: None });
        }
        let resized = egui_renderer
            .callback_resources
            .get::<ViewResources>()
            .is_none_or(|r| r.target.as_ref().is_none_or(|t| t.size() != size));
        if resized {
            let Some(res) = egui_renderer.callback_resources.get_mut::<ViewResources>() else {
                return;
            };
            let Ok(target) = ViewTarget::new(device, &res.renderer, VIEW_FORMAT, size.0, size.1)
            else {
                return;
            };
            res.target = Some(target);
            let view = egui_renderer
                .callback_resources
                .get::<ViewResources>()
                .and_then(|r| r.target.as_ref())
                .map(|t| t.view().clone());
            if let Some(view) = view {
                match self.view.texture {
                    None => {
                        self.view.texture = Some(egui_renderer.register_native_texture(
                            device,
                            &view,
                            wgpu::FilterMode::Linear,
                        ));
                    }
                    Some(id) => egui_renderer.update_egui_texture_from_wgpu_texture(
                        device,
                        &view,
                        wgpu::FilterMode::Linear,
                        id,
                    ),
                }
            }
        }
        drop(egui_renderer);
        ui.painter()
            .add(egui_wgpu::Callback::new_paint_callback(rect, SceneCallback { scene, size }));
        if let Some(texture) = self.view.texture {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter().image(texture, rect, uv, egui::Color32::WHITE);
        }
    }
}
