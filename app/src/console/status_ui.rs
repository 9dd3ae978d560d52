//! The status panel: the big STOP button and REPRISE beside it, what the arm is doing in words
//! (a controller that died is shown as down, with a restart), the joints with their limits as bars, the pose of the
//! active OT point in both angle systems, the speed, the coordinations in force, singularity
//! warnings, faults, and the controller loop's timing.

use super::workstation::{Restart, Workstation};
use crate::control::runtime::Fault;
use crate::interpreter::report::{attitude, deg, fixed, mm3, motion_words};

impl Workstation {
    pub(super) fn status_ui(&mut self, ui: &mut egui::Ui) {
        let s = self.snapshot;
        let down = matches!(
            s.fault,
            Some(Fault::Panicked | Fault::WorkerGone | Fault::WorkerSilent | Fault::NodeSilent)
        );
        ui.horizontal(|ui| {
            let resume_width = 96.0;
            let stop = egui::Button::new(
                egui::RichText::new("STOP  (Esc)").size(26.0).strong().color(egui::Color32::WHITE),
            )
            .fill(egui::Color32::from_rgb(200, 30, 30))
            .min_size(egui::vec2(ui.available_width() - resume_width - 8.0, 56.0));
            if ui.add(stop).clicked() {
                self.stop();
            }
            let held = s.stopped || s.fault.is_some();
            let resume = egui::Button::new(egui::RichText::new("REPRISE").size(16.0).strong())
                .min_size(egui::vec2(resume_width, 56.0));
            let resume = ui
                .add_enabled(held && !down, resume)
                .on_hover_text("Resume after a STOP or a fault (the REPRISE command)");
            if resume.clicked() {
                self.execute("REPRISE");
            }
        });
        let words = motion_words(&s);
        if s.fault.is_some() || s.stopped {
            ui.colored_label(egui::Color32::from_rgb(255, 90, 80), &words);
        } else {
            ui.label(egui::RichText::new(&words).strong());
        }
        if let Some(fault) = s.fault {
            ui.colored_label(egui::Color32::from_rgb(255, 90, 80), format!("FAULT: {fault}"));
        }
        self.restart_rect = None;
        // A remote node is not restarted from here: the link comes back by itself.
        if down && self.restart.is_some() {
            let restart = ui.button("Restart the controller");
            self.restart_rect = Some(restart.rect);
            if restart.clicked() {
                self.restart_controller();
            }
        }
        singularity_status(ui, &s);
        self.cell_status(ui, &s);
        #[cfg(not(target_arch = "wasm32"))]
        self.link_ui(ui);
        ui.separator();
        // Which arm, whichever it is (the shipped RV80 or one `--robot` loaded).
        ui.label(egui::RichText::new(format!("Joints · {}", self.model.name)).strong());
        for (i, joint) in self.model.joints.iter().enumerate() {
            let q = s.joints[i];
            // A bar's fill: 0…1, no precision to lose.
            #[allow(clippy::cast_possible_truncation)]
            let fraction =
                ((q - joint.min_rad) / (joint.max_rad - joint.min_rad)).clamp(0.0, 1.0) as f32;
            ui.horizontal(|ui| {
                ui.monospace(format!("q{} {:>9}°", i + 1, deg(q)));
                ui.add(egui::ProgressBar::new(fraction).desired_width(ui.available_width()).text(
                    format!(
                        "{}…{}°",
                        fixed(joint.min_rad.to_degrees(), 0),
                        fixed(joint.max_rad.to_degrees(), 0)
                    ),
                ));
            });
        }
        ui.separator();
        ui.label(egui::RichText::new("Pose").strong());
        let memory = self.session.memory();
        ui.monospace(format!("MP{:02} ({}) mm", memory.active_tool, mm3(&(s.tool.coords * 1e3))));
        ui.monospace(format!("P    ({}) mm", mm3(&(s.wrist.coords * 1e3))));
        ui.monospace(attitude(&s.rotation, true));
        ui.monospace(format!(
            "speed {} mm/s · V {} %",
            fixed(s.tool_speed_m_s * 1e3, 0),
            fixed(memory.speed_percent, 0)
        ));
        ui.separator();
        ui.label(egui::RichText::new("Coordinations").strong());
        let commands = self.session.coordinations().commands();
        if commands.is_empty() {
            ui.label("none");
        }
        for c in commands {
            ui.label(&c.label);
        }
        ui.separator();
        controller_timing_ui(ui, s.time_secs, &s.timing);
    }

    /// Sets how a controller that died is restarted.
    pub fn set_restart(&mut self, restart: Restart) {
        self.restart = Some(restart);
    }

    /// The session's port was replaced: the gamepad's STOP goes to the new one.
    pub(super) fn port_changed(&mut self) {
        self.sticks.gamepad.set_stop_signal(self.session.port().stop_signal());
    }

    /// Starts a new controller in place of the one that died.
    pub fn restart_controller(&mut self) {
        let joints = self.snapshot.joints;
        let was_stopped = self.snapshot.stopped;
        let Some(restart) = self.restart.as_mut() else {
            return self.console.say("no way to restart this controller".to_owned(), true);
        };
        match restart(&joints) {
            Ok(port) => {
                drop(self.session.replace_port(port));
                self.port_changed();
                if was_stopped {
                    // A stop latched before the old one died stands.
                    let _ = self.session.stop();
                }
                self.snapshot = self.session.port().latest();
                self.console.say("controller restarted".to_owned(), false);
            }
            Err(e) => self.console.say(format!("the controller could not restart: {e}"), true),
        }
    }
}

impl Workstation {
    /// The work cell's line: the nearest pair, its distance, the speed the damper left, and the
    /// stop it took.
    fn cell_status(&self, ui: &mut egui::Ui, s: &crate::control::runtime::Snapshot) {
        let words = |p: &crate::cell::Proximity| {
            crate::interpreter::report::proximity_words(p, |n| self.session.obstacle_label(n))
        };
        if let Some(p) = s.cell_stop.filter(|_| s.stopped) {
            ui.colored_label(
                egui::Color32::from_rgb(255, 90, 80),
                format!("stopped {}", words(&p)),
            );
        }
        match s.nearest {
            Some(p) => {
                let margins = self
                    .session
                    .memory()
                    .margins
                    .for_pair(crate::cell::proximity::is_own(p.body, p.other));
                let t = super::cell_scene::nearness(p.distance, &margins);
                let colour = egui::Color32::from_rgb(255, 220, 120)
                    .lerp_to_gamma(egui::Color32::from_rgb(255, 70, 20), t);
                let scale = if s.cell_scale < 0.999 {
                    format!(" · speed {} %", fixed(s.cell_scale * 100.0, 0))
                } else {
                    String::new()
                };
                ui.colored_label(colour, format!("nearest: {}{scale}", words(&p)));
            }
            None => {
                ui.label(format!(
                    "nearest: nothing within {} mm",
                    fixed(self.session.memory().margins.influence_mm, 0)
                ));
            }
        }
    }
}

/// The singularity near, with its measure and whether the inversion is damped.
fn singularity_status(ui: &mut egui::Ui, s: &crate::control::runtime::Snapshot) {
    if let Some(near) = s.singularity.near {
        let r = &s.singularity;
        let measure = match near {
            crate::robot::Singularity::Shoulder => format!("{} mm", fixed(r.shoulder_mm, 0)),
            crate::robot::Singularity::Elbow => format!("{}°", fixed(r.elbow_deg, 1)),
            crate::robot::Singularity::Wrist => format!("{}°", fixed(r.wrist_deg, 1)),
        };
        let damping = if s.damped { ", damped" } else { "" };
        ui.colored_label(
            egui::Color32::from_rgb(255, 200, 60),
            format!("near the {} singularity ({measure}{damping})", near.name()),
        );
    }
}

/// The controller loop's timing: its clock, the lateness of its wake-ups (median, 99th
/// percentile, maximum), its tick, its overruns and the ticks it skipped (their time had
/// passed), and whether it has a real-time priority.
fn controller_timing_ui(
    ui: &mut egui::Ui,
    time_secs: f64,
    t: &crate::control::runtime::TimingStats,
) {
    ui.label(egui::RichText::new("Controller").strong());
    ui.monospace(format!("t {} s · {} ticks", fixed(time_secs, 1), t.ticks));
    ui.monospace(format!(
        "jitter {} µs median, {} p99, {} max",
        fixed(t.p50_jitter_us, 0),
        fixed(t.p99_jitter_us, 0),
        fixed(t.max_jitter_us, 0)
    ));
    ui.monospace(format!(
        "tick {} µs mean · {} overruns · {} skipped",
        fixed(t.mean_step_us, 1),
        t.overruns,
        t.skipped
    ));
    // A browser has no such thing to ask for; a desktop or a node may.
    #[cfg(not(target_arch = "wasm32"))]
    if t.ticks > 0 {
        ui.label(if t.realtime_priority {
            "real-time priority"
        } else {
            "normal priority: a busy machine can make ticks late (run as root, or allow the \
             user a real-time priority with an rtprio limit)"
        });
    }
}
