//! How the workstation starts: on which arm (the shipped RV80, or one `--robot` loaded), over
//! which controller (that arm simulated in a real-time thread, another arm's driver, the
//! browser's Web Worker), with which memory of space (the last session's, kept one an arm, else
//! the demonstration cell on the RV80 and an empty memory on another arm).

use std::collections::VecDeque;
use std::sync::Arc;

use teleassist_render::{Camera, Mesh, View};

use super::arm_meshes;
use super::console_ui::ConsoleState;
use super::memory_store::{self, Stored};
use super::pick_cache::PickCache;
use super::scripts::demo_memory;
use super::stick_inputs::PadMapping;
use super::sticks_ui::SticksState;
use super::tables_ui::TablesState;
use super::workstation::{MAPPING_KEY, Restart, StartError, TRACE_LENGTH, ViewState, Workstation};
use crate::control::execution::SimulatedArm;
use crate::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerPort, ControllerThread,
};
use crate::interpreter::{Session, Waiting};
use crate::memory::SpaceMemory;
use crate::robot::{ArmModel, Joints};

impl Workstation {
    /// A workstation with `memory`, its controller (the simulated arm) in a real-time thread.
    ///
    /// # Errors
    /// [`StartError`] when the robot data or the controller cannot be had.
    pub fn new(memory: SpaceMemory) -> Result<Self, StartError> {
        Self::for_arm(shipped_arm()?, memory)
    }

    /// A workstation for `model` (an arm loaded with `--robot`) with `memory`, its controller
    /// (that arm simulated) in a real-time thread.
    ///
    /// # Errors
    /// [`StartError`] when the controller cannot be had.
    pub fn for_arm(model: ArmModel, memory: SpaceMemory) -> Result<Self, StartError> {
        let (port, restart) = local_controller(&model)?;
        let mut w = Self::with_arm(model, memory, port)?;
        w.restart = Some(restart);
        Ok(w)
    }

    /// A workstation with `memory` over a controller already running: a thread (another arm's
    /// driver), or the browser's Web Worker.
    ///
    /// # Errors
    /// [`StartError::Robot`] when the robot data or meshes cannot be had.
    pub fn with_controller(
        memory: SpaceMemory,
        port: Box<dyn ControllerPort>,
    ) -> Result<Self, StartError> {
        Self::with_arm(shipped_arm()?, memory, port)
    }

    /// A workstation for `model` with `memory` over a controller of that arm already running.
    ///
    /// # Errors
    /// [`StartError::Robot`] when the shipped meshes cannot be had.
    pub fn with_arm(
        model: ArmModel,
        memory: SpaceMemory,
        port: Box<dyn ControllerPort>,
    ) -> Result<Self, StartError> {
        let meshes = arm_meshes::for_arm(&model).map_err(|e| StartError::Robot(e.to_string()))?;
        let memory_key = memory_store::memory_key(&model);
        let mut session = Session::new(model.clone(), memory, port, Waiting::Console);
        let snapshot = session.port().latest();
        let mut camera = Camera::default();
        camera.set_view(View::Iso);
        let mut sticks = SticksState::new(PadMapping::default());
        sticks.gamepad.set_stop_signal(session.port().stop_signal());
        Ok(Self {
            session,
            model,
            memory_key,
            meshes,
            view: ViewState {
                camera,
                hovered: None,
                selected: None,
                context: None,
                texture: None,
                rect: egui::Rect::NOTHING,
                pixels_per_point: 1.0,
                fit_pending: true,
            },
            console: ConsoleState::default(),
            trace: VecDeque::with_capacity(TRACE_LENGTH),
            snapshot,
            tables: TablesState::default(),
            sticks,
            script: None,
            stop_felt: false,
            file: None,
            dialog: None,
            pick_cache: PickCache::default(),
            unreadable: None,
            autosave_error: None,
            restart: None,
            restart_rect: None,
            #[cfg(not(target_arch = "wasm32"))]
            remote: None,
            #[cfg(not(target_arch = "wasm32"))]
            connect_form: None,
            #[cfg(not(target_arch = "wasm32"))]
            arm_to_open: None,
        })
    }

    /// The workstation as eframe starts it on the desktop, the simulated arm in a real-time
    /// thread: see [`Workstation::open`].
    ///
    /// # Errors
    /// As [`Workstation::new`].
    pub fn from_creation(cc: &eframe::CreationContext<'_>) -> Result<Self, StartError> {
        let model = shipped_arm()?;
        let meshes = arm_meshes::for_arm(&model).map_err(|e| StartError::Robot(e.to_string()))?;
        Self::from_creation_for(cc, model, meshes)
    }

    /// The workstation as eframe starts it on the desktop for `model` (`--robot`) drawn with
    /// `meshes` (its own, from its URDF), that arm simulated in a real-time thread.
    ///
    /// # Errors
    /// As [`Workstation::new`].
    pub fn from_creation_for(
        cc: &eframe::CreationContext<'_>,
        model: ArmModel,
        meshes: [Arc<Mesh>; 7],
    ) -> Result<Self, StartError> {
        let (port, restart) = local_controller(&model)?;
        let mut w = Self::open_arm(cc, model, port)?;
        w.meshes = meshes;
        w.restart = Some(restart);
        Ok(w)
    }

    /// The workstation as eframe starts it, over `port`: the memory of the last run, else the
    /// demonstration cell; the gamepad mapping of the last run.
    ///
    /// # Errors
    /// [`StartError::Robot`] when the robot data or meshes cannot be had.
    pub fn open(
        cc: &eframe::CreationContext<'_>,
        port: Box<dyn ControllerPort>,
    ) -> Result<Self, StartError> {
        Self::open_arm(cc, shipped_arm()?, port)
    }

    /// As [`Workstation::open`], for `model`: another arm than the shipped one keeps its memory
    /// under a storage key of its own, and starts empty (the demonstration cell is laid out for
    /// the RV80's reach).
    ///
    /// # Errors
    /// As [`Workstation::open`].
    pub fn open_arm(
        cc: &eframe::CreationContext<'_>,
        model: ArmModel,
        port: Box<dyn ControllerPort>,
    ) -> Result<Self, StartError> {
        let (memory, origin, unreadable) = start_memory(cc.storage, &model);
        let name = model.name.clone();
        let mut w = Self::with_arm(model, memory, port)?;
        w.unreadable = unreadable;
        if let Some(mapping) = cc
            .storage
            .and_then(|s| s.get_string(MAPPING_KEY))
            .and_then(|text| serde_json::from_str(&text).ok())
        {
            w.sticks.mapping = mapping;
        }
        let runs = if cfg!(target_arch = "wasm32") {
            "in a Web Worker"
        } else {
            "in real time in its thread"
        };
        w.console.say(
            format!("teleassist: {name}, the controller running {runs}. HELP lists the commands."),
            false,
        );
        w.console.say(format!("memory of space: {origin}"), false);
        Ok(w)
    }
}

/// The memory `model` starts with from `storage`: the last session's on that arm, else the
/// demonstration cell (the RV80's) or an empty one; where it came from, in words; a stored one
/// that could not be read, kept aside.
pub(super) fn start_memory(
    storage: Option<&dyn eframe::Storage>,
    model: &ArmModel,
) -> (SpaceMemory, String, Option<String>) {
    let mut unreadable = None;
    let key = memory_store::memory_key(model);
    let shipped = key == memory_store::MEMORY_KEY;
    let mut stored = memory_store::read(storage, &key);
    if let (Stored::Nothing, Some(earlier)) = (&stored, memory_store::earlier_memory_key(model)) {
        stored = memory_store::read(storage, &earlier);
    }
    let (memory, origin) = match stored {
        Stored::Memory(m) => (*m, "the memory of the last session".to_owned()),
        Stored::Unreadable { text, why } => {
            unreadable = Some(text);
            (
                SpaceMemory::new(model.gripper_centre_in_ra * 1e3),
                format!(
                    "the memory at start. The stored one is unreadable ({why}); it is kept \
                     aside, not written over (its place is said at the first save)"
                ),
            )
        }
        Stored::Nothing if !shipped => (
            SpaceMemory::new(model.gripper_centre_in_ra * 1e3),
            "an empty memory (the demonstration work cell is laid out for the RV80)".to_owned(),
        ),
        Stored::Nothing => match demo_memory() {
            Ok(m) => (m, "the demonstration work cell (File > New for an empty memory)".to_owned()),
            Err(e) => (
                SpaceMemory::new(model.gripper_centre_in_ra * 1e3),
                format!("the memory at start (the demonstration memory is damaged: {e})"),
            ),
        },
    };
    (memory, origin, unreadable)
}

/// The shipped arm, the RV80.
fn shipped_arm() -> Result<ArmModel, StartError> {
    ArmModel::rv80().map_err(|e| StartError::Robot(e.to_string()))
}

/// `model` simulated at home in a real-time thread, and how to restart it.
pub(super) fn local_controller(
    model: &ArmModel,
) -> Result<(Box<dyn ControllerPort>, Restart), StartError> {
    Ok((simulated_arm_thread(model, model.home)?, local_restart(model.clone())))
}

/// Restarts the local simulated arm, `model`, where the last one stood.
pub(super) fn local_restart(model: ArmModel) -> Restart {
    Box::new(move |q: &Joints| simulated_arm_thread(&model, *q).map_err(|e| e.to_string()))
}

/// The simulated arm's controller in a real-time thread, the arm at rest at `q`.
pub(super) fn simulated_arm_thread(
    model: &ArmModel,
    q: Joints,
) -> Result<Box<dyn ControllerPort>, StartError> {
    let arm = SimulatedArm::new(model, q);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), arm)
        .map_err(|e| StartError::Controller(e.to_string()))?;
    let thread = ControllerThread::spawn(controller, Clock::RealTime, 0)
        .map_err(|e| StartError::Controller(e.to_string()))?;
    Ok(Box::new(thread))
}
