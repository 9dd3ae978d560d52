//! ETAT, SAUVE, CHARGE, HELP, and the refusal of MANCHE and ATTEND outside a script.

use std::path::Path;

use super::Session;
use super::report::{attitude, deg, fixed, mm3, motion_words, proximity_words};
use crate::control::runtime::ControllerPort;
use crate::interpreter::error::{InterpretError, Spot};
use crate::interpreter::help;
use crate::memory::file;

type Answer = Result<Vec<String>, InterpretError>;

/// MANCHE and ATTEND outside a script: the script engine carries them out.
pub fn script_only(command: &str) -> InterpretError {
    Spot { word: command.to_owned(), column: 1 }
        .error(command, "runs in scripts; in the console the sticks and time are live")
}

/// HELP and HELP name.
pub fn help(name: Option<&str>) -> Vec<String> {
    let text = name.and_then(help::text).map_or_else(help::overview, str::to_owned);
    text.lines().map(str::to_owned).collect()
}

impl<P: ControllerPort> Session<P> {
    pub(super) fn etat(&mut self) -> Vec<String> {
        let s = self.port.latest();
        let pose = self.model.forward(&s.joints);
        let tool = self.tool_m();
        let joints: Vec<String> =
            (0..6).map(|i| format!("q{} {}", i + 1, deg(s.joints[i]))).collect();
        let mut out = vec![
            format!("t = {} s", fixed(s.time_secs, 3)),
            format!("joints (°)  {}", joints.join("  ")),
            format!("P           ({}) mm", mm3(&(pose.wrist().coords * 1e3))),
            format!(
                "MP{:02} (OT)   ({}) mm",
                self.memory.active_tool,
                mm3(&(pose.point_in_world(&tool).coords * 1e3))
            ),
            format!("attitude    {}", attitude(&pose.rotation(), true)),
        ];
        if self.coordinations.is_empty() {
            out.push("coordinations: none".to_owned());
        } else {
            out.push("coordinations:".to_owned());
            out.extend(self.coordinations.commands().iter().map(|c| format!("  {}", c.label)));
        }
        out.push(format!("speed {} %", fixed(self.memory.speed_percent, 0)));
        if let Some((n, held)) = self.memory.held_obstacle() {
            out.push(format!("holding OB{n:02} {}", held.name));
        }
        out.push(format!("arm: {}", motion_words(&s)));
        out.push(match s.nearest {
            Some(p) => format!("nearest: {}", proximity_words(&p, |n| self.obstacle_label(n))),
            None => {
                format!("nearest: nothing within {} mm", fixed(self.memory.margins.influence_mm, 0))
            }
        });
        if let Some(near) = s.singularity.near {
            out.push(format!("warning: near the {} singularity", near.name()));
        }
        out
    }

    pub(super) fn sauve(&mut self, path: &str, spot: &Spot) -> Answer {
        file::save(&self.memory, Path::new(path))
            .map_err(|e| spot.error("SAUVE", e.to_string()))?;
        Ok(vec![format!("memory saved to {path}")])
    }

    pub(super) fn charge(&mut self, path: &str, spot: &Spot) -> Answer {
        let memory =
            file::load(Path::new(path)).map_err(|e| spot.error("CHARGE", e.to_string()))?;
        let warning = memory.other_arm_warning(&self.model);
        self.replace_memory(memory);
        let m = &self.memory;
        let mut out = vec![format!(
            "memory loaded from {path}: {} MA, {} TA, {} MP, {} TP, {} OB",
            m.ma.len(),
            m.ta.len(),
            m.mp.len(),
            m.tp.len(),
            m.ob.len()
        )];
        out.extend(warning);
        Ok(out)
    }
}
