//! ETAT, SAUVE, CHARGE, MANCHE, ATTEND, HELP.

use std::path::Path;

use super::report::{attitude, deg, fixed, mm3, motion_words};
use super::{Session, Waiting};
use crate::control::runtime::{ControllerPort, Request};
use crate::control::sticks::StickSample;
use crate::interpreter::error::{InterpretError, Spot};
use crate::interpreter::help;
use crate::memory::file;

type Answer = Result<Vec<String>, InterpretError>;

/// How often a held stick is sent again in a script, so that it never reads as released.
const STICK_REFRESH_SECS: f64 = 0.05;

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
        out.push(format!("arm: {}", motion_words(&s)));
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
        self.replace_memory(memory);
        let m = &self.memory;
        Ok(vec![format!(
            "memory loaded from {path}: {} MA, {} TA, {} MP, {} TP",
            m.ma.len(),
            m.ta.len(),
            m.mp.len(),
            m.tp.len()
        )])
    }

    fn script_only(&self, command: &str) -> Result<(), InterpretError> {
        if self.waiting == Waiting::Script {
            Ok(())
        } else {
            Err(Spot { word: command.to_owned(), column: 1 }
                .error(command, "runs in scripts; in the console the sticks and time are live"))
        }
    }

    /// Runs `secs` of simulated time in short steps.
    fn run_time(
        &mut self,
        secs: f64,
        mut each_step: impl FnMut(&mut P),
    ) -> Result<(), InterpretError> {
        let mut left = secs;
        while left > 1e-9 {
            let step = left.min(STICK_REFRESH_SECS);
            each_step(&mut self.port);
            self.port.send(Request::Advance { secs: step }).map_err(|e| {
                Spot { word: String::new(), column: 1 }.error("ATTEND", e.to_string())
            })?;
            left -= step;
        }
        Ok(())
    }

    pub(super) fn manche(&mut self, stick: usize, axes: [f64; 3], secs: Option<f64>) -> Answer {
        self.script_only("MANCHE")?;
        let secs = secs.unwrap_or(1.0);
        let sample = StickSample { axes };
        self.run_time(secs, |port| {
            let _ = port.stick(stick - 1, sample);
        })?;
        // The operator's release: a zero sent (silence would hold the arm where it is).
        let _ = self.port.stick(stick - 1, StickSample::default());
        Ok(vec![format!(
            "MANCHE {stick} ({}, {}, {}) for {} s",
            fixed(axes[0], 2),
            fixed(axes[1], 2),
            fixed(axes[2], 2),
            fixed(secs, 2)
        )])
    }

    pub(super) fn attend(&mut self, secs: f64) -> Answer {
        self.script_only("ATTEND")?;
        self.run_time(secs, |_| {})?;
        Ok(Vec::new())
    }
}
