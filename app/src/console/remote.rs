//! The workstation on a remote controller node (`teleassist --connect ENDPOINT`, File >
//! Connect…): the session's port becomes a [`RemotePort`], so that the console, the view and
//! the sticks work as on the local arm, and this file adds what only a link has. Each frame:
//! the operator's new console lines go to the node for the observers, and its memory of space
//! (checked twice a second) when it changed; an observer shows the operator's lines and takes
//! the node's memory whenever the node has a newer one; a console that gains control sends its
//! tool and cell again. The status panel's link line and its buttons (take control, hand it
//! back, take it over) are here too. Disconnect goes back to the local simulated arm, where the
//! remote one stood.

use std::time::{Duration, Instant};

use teleassist_node::LeaseAsk;
use teleassist_node::keys::{CellKeys, user_name};
use teleassist_node::remote::{LinkStatus, RemoteLink, RemoteOptions, RemotePort};

use super::workstation::Workstation;
use crate::interpreter::report::fixed;
use crate::memory::file;
use crate::robot::ArmIdentity;

/// How often the operator's memory is compared with what the node has.
const MEMORY_CHECK: Duration = Duration::from_millis(500);

/// Where to connect, as typed in File > Connect… or given on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConnectForm {
    /// The node's endpoint.
    pub endpoint: String,
    /// The cell's name.
    pub cell: String,
    /// Who this console is.
    pub user: String,
    /// Zenoh's configuration file (security), if any.
    pub zenoh: String,
}

impl Default for ConnectForm {
    fn default() -> Self {
        Self {
            endpoint: "tcp/127.0.0.1:7447".to_owned(),
            cell: "rv80".to_owned(),
            // A name of its own: two consoles of one name would be one identity.
            user: format!("console-{}", std::process::id()),
            zenoh: String::new(),
        }
    }
}

impl ConnectForm {
    /// The form from the workstation's arguments: `--connect ENDPOINT [--cell NAME] [--user
    /// NAME] [--zenoh CONFIG.json5]`.
    ///
    /// # Errors
    /// In words, for an argument that is not one of these or lacks its value.
    pub fn from_args(args: &[String]) -> Result<Self, String> {
        let mut form = Self::default();
        let mut endpoint = None;
        let mut it = args.iter();
        while let Some(flag) = it.next() {
            let field = match flag.as_str() {
                "--connect" => endpoint.insert(String::new()),
                "--cell" => &mut form.cell,
                "--user" => &mut form.user,
                "--zenoh" => &mut form.zenoh,
                other => {
                    return Err(format!(
                        "{other}: the workstation takes --connect ENDPOINT [--cell NAME] [--user NAME] [--zenoh CONFIG.json5]"
                    ));
                }
            };
            field.clone_from(it.next().ok_or_else(|| format!("{flag} needs a value"))?);
        }
        form.endpoint = endpoint.ok_or("--connect ENDPOINT is needed")?;
        Ok(form)
    }
}

/// The link, while the workstation is on a node.
pub struct RemoteState {
    link: RemoteLink,
    endpoint: String,
    /// Console lines already relayed.
    relayed: u64,
    /// The memory as last sent, and when it was last compared.
    memory_sent: Option<String>,
    memory_checked: Instant,
    /// The node's memory number last taken in.
    memory_taken: u64,
    /// The node's cell number last taken in.
    cell_taken: u64,
    /// Whether this console held control in the last frame.
    held: bool,
}

impl Workstation {
    /// Puts the workstation on the node `form` names; the local controller is given up.
    ///
    /// # Errors
    /// In words, when the form or the link fails.
    pub fn connect(&mut self, form: &ConnectForm) -> Result<(), String> {
        let keys = CellKeys::new(form.cell.trim()).map_err(|e| e.to_string())?;
        let user = user_name(form.user.trim()).map_err(|e| e.to_string())?;
        let zenoh = form.zenoh.trim();
        let options = RemoteOptions {
            endpoints: vec![form.endpoint.trim().to_owned()],
            zenoh_config: (!zenoh.is_empty()).then(|| zenoh.into()),
            keys,
            user,
            arm: ArmIdentity::of(&self.model),
        };
        let (port, link) =
            RemotePort::connect(&options, self.snapshot).map_err(|e| e.to_string())?;
        drop(self.session.replace_port(Box::new(port)));
        self.port_changed();
        self.restart = None;
        self.remote = Some(RemoteState {
            link,
            endpoint: options.endpoints.join(", "),
            relayed: self.console.said(),
            memory_sent: None,
            memory_checked: Instant::now(),
            memory_taken: 0,
            cell_taken: 0,
            held: false,
        });
        self.console.say(
            format!(
                "connected to {} as {}: observing (Take control in the status panel to drive)",
                form.endpoint.trim(),
                form.user.trim()
            ),
            false,
        );
        Ok(())
    }

    /// Back to the local simulated arm, from where the remote one stood.
    pub fn disconnect(&mut self) {
        if self.remote.take().is_none() {
            return;
        }
        let joints = self.snapshot.joints;
        match super::workstation_start::simulated_arm_thread(&self.model, joints) {
            Ok(port) => {
                drop(self.session.replace_port(port));
                self.port_changed();
                self.restart = Some(super::workstation_start::local_restart(self.model.clone()));
                self.snapshot = self.session.port().latest();
                self.console.say("disconnected: the local simulated arm again".to_owned(), false);
            }
            Err(e) => self.console.say(format!("the local controller could not start: {e}"), true),
        }
    }

    /// Says something wrong in the console (what the command line could not do at start).
    pub fn say_error(&mut self, text: &str) {
        self.console.say(text.to_owned(), true);
    }

    /// The link's status, when on a node.
    #[must_use]
    pub fn link_status(&self) -> Option<LinkStatus> {
        self.remote.as_ref().map(|r| r.link.status())
    }

    /// Once a frame on a node: lines and memory to and from it, refusals shown.
    pub(super) fn remote_poll(&mut self) {
        let Some(remote) = self.remote.as_mut() else { return };
        let status = remote.link.status();
        // The console draws the node's joints on its own model, and aims its motions with it:
        // on another arm than the node's it would show a pose the arm is not in.
        if let Some(why) = status.refused {
            let endpoint = remote.endpoint.clone();
            self.console.say(
                format!(
                    "{endpoint}: {why}: a workstation draws the arm and aims its motions with its \
                     own model of it, so it is not this node's console (start it with --robot and \
                     the node's URDF)"
                ),
                true,
            );
            self.disconnect();
            return;
        }
        let holds = status.holds();
        let gained = holds && !remote.held;
        remote.held = holds;
        if gained {
            // What the node refused while this console did not hold control (a memory sent
            // as control was lost) goes again now.
            remote.memory_sent = None;
            remote.memory_checked =
                Instant::now().checked_sub(MEMORY_CHECK).unwrap_or_else(Instant::now);
        }
        let refusals = remote.link.refusals();
        let relayed_lines = remote.link.lines();
        let (said, relayed) = (self.console.said(), remote.relayed);
        let mut send_lines = Vec::new();
        if holds && said > relayed {
            send_lines = self.console.since(relayed);
        }
        for why in refusals {
            self.console.say(format!("the node refused: {why}"), true);
        }
        if !holds {
            for (from, lines) in relayed_lines {
                for line in lines {
                    self.console.say(format!("{from}: {line}"), false);
                }
            }
        }
        let Some(remote) = self.remote.as_mut() else { return };
        if !send_lines.is_empty() {
            remote.link.send_lines(send_lines);
        }
        // Past what this frame said too: the refusals and the operator's lines are not sent
        // back.
        remote.relayed = self.console.said();
        if holds {
            if remote.memory_checked.elapsed() >= MEMORY_CHECK {
                remote.memory_checked = Instant::now();
                let json = file::to_json(self.session.memory());
                if remote.memory_sent.as_ref() != Some(&json) {
                    remote.link.send_memory(json.clone());
                    remote.memory_sent = Some(json);
                }
            }
        } else if let Some((version, json)) = remote.link.memory()
            && version > remote.memory_taken
        {
            remote.memory_taken = version;
            match file::from_json(&json, None) {
                Ok(memory) => {
                    remote.memory_sent = Some(json);
                    self.session.replace_memory(memory);
                }
                Err(e) => self.console.say(format!("the node's memory of space: {e}"), true),
            }
        }
        // The cell is the node's: a console whose cell differs takes it; the operator's says so
        // (the node did not take all it was sent), an observer's follows it quietly.
        if let Some(remote) = self.remote.as_mut()
            && let Some((version, cell)) = remote.link.node_cell()
            && version > remote.cell_taken
        {
            remote.cell_taken = version;
            if self.session.adopt_cell(&cell) && holds {
                self.console.say(
                    format!(
                        "the node's work cell (number {version}) differs from this console's: \
                         taken from the node (EDITAB OB lists it)"
                    ),
                    true,
                );
            }
        }
        if gained {
            self.session.send_to_controller();
            self.console.say("you hold control".to_owned(), false);
        }
    }

    /// The link's line and buttons in the status panel.
    pub(super) fn link_ui(&mut self, ui: &mut egui::Ui) {
        let Some(remote) = self.remote.as_ref() else { return };
        let s = remote.link.status();
        let link = remote.link.clone();
        let endpoint = remote.endpoint.clone();
        ui.separator();
        let (colour, state) = if s.connected {
            (egui::Color32::from_rgb(120, 220, 120), "connected")
        } else {
            (egui::Color32::from_rgb(255, 90, 80), "NOT CONNECTED")
        };
        ui.colored_label(colour, format!("node {endpoint}: {state}"));
        if s.insecure {
            ui.colored_label(
                egui::Color32::from_rgb(255, 90, 80),
                "INSECURE NODE: no authentication, anyone on its network can take control",
            );
        }
        ui.monospace(link_words(&s));
        ui.horizontal(|ui| {
            let holds = s.holds();
            if !holds && s.lease.holder.is_none() && ui.button("Take control").clicked() {
                let _ = link.ask(LeaseAsk::Take);
            }
            if !holds && s.lease.holder.is_some() && ui.button("Take over").clicked() {
                let _ = link.ask(LeaseAsk::TakeOver);
            }
            if holds && ui.button("Hand back").clicked() {
                let _ = link.ask(LeaseAsk::HandBack);
            }
            if ui.button("Disconnect").clicked() {
                self.disconnect();
            }
        });
    }
}

impl Workstation {
    /// File > Connect… and File > Disconnect.
    pub(super) fn connect_items(&mut self, ui: &mut egui::Ui) {
        if ui
            .button("Connect to a node…")
            .on_hover_text("a controller node on the network")
            .clicked()
        {
            self.connect_form = Some(ConnectForm::default());
        }
        if self.remote.is_some()
            && ui.button("Disconnect").on_hover_text("back to the local simulated arm").clicked()
        {
            self.disconnect();
        }
    }

    /// The Connect… window, while open.
    pub(super) fn connect_window(&mut self, ctx: &egui::Context) {
        let Some(mut form) = self.connect_form.take() else { return };
        let (mut open, mut go) = (true, false);
        egui::Window::new("Connect to a controller node").open(&mut open).show(ctx, |ui| {
            egui::Grid::new("connect").num_columns(2).show(ui, |ui| {
                for (label, value) in [
                    ("endpoint", &mut form.endpoint),
                    ("cell", &mut form.cell),
                    ("user", &mut form.user),
                    ("Zenoh config (optional)", &mut form.zenoh),
                ] {
                    ui.label(label);
                    ui.text_edit_singleline(value);
                    ui.end_row();
                }
            });
            go = ui.button("Connect").clicked();
        });
        if go {
            match self.connect(&form) {
                Ok(()) => return,
                Err(e) => self.console.say(format!("could not connect: {e}"), true),
            }
        }
        if open {
            self.connect_form = Some(form);
        }
    }
}

/// The link in words: round trip, age of the last state, who holds control.
#[must_use]
pub fn link_words(s: &LinkStatus) -> String {
    let ms = |secs: f64| format!("{} ms", fixed(secs * 1e3, 1));
    let rtt = s.round_trip_secs.map_or_else(|| "–".to_owned(), ms);
    let age = s.state_age_secs.map_or_else(|| "none yet".to_owned(), ms);
    let control = match &s.lease.holder {
        Some(h) if *h == s.me => format!("{} (this console)", h.user),
        Some(h) if h.user == s.me.user => {
            format!("{h}, another console of this user; this one observes")
        }
        Some(h) => format!("{}; this console observes", h.user),
        None => "nobody".to_owned(),
    };
    let cell = if s.cell_version == 0 {
        "none heard yet".to_owned()
    } else {
        format!("number {} (the node's)", s.cell_version)
    };
    format!("round trip {rtt} · last state {age}\ncontrol: {control}\nwork cell: {cell}")
}
