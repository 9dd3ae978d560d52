//! The gamepad on the desktop, read by a thread of its own every [`READ_EVERY`]: a press of its
//! STOP button goes at once to the controller's port through the port's own STOP that any
//! thread may give ([`StopSignal`]: the thread's stop counter, or the remote console's stop
//! thread), and only then to the window, which ends the coordinations when it next draws. The
//! axes and the pad's name wait for the window in a slot; the rumble the window asks for is
//! played from here, since gilrs' force feedback lives with the reader.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;

use super::super::stick_inputs::PadAxis;
use super::{read_axes, stop_presses};
use crate::control::runtime::StopSignal;

/// How often the thread reads the gamepad.
pub const READ_EVERY: Duration = Duration::from_millis(2);

/// What the pad says: its name (or why there is none) and its axes.
type Reading = (String, Option<Vec<(PadAxis, f64)>>);

/// What the thread and the window share.
#[derive(Default)]
struct Shared {
    running: AtomicBool,
    /// The pad's name, or why there is none; its axes.
    read: Mutex<Reading>,
    /// Where a press's STOP goes.
    signal: Mutex<Option<Arc<dyn StopSignal>>>,
    /// STOP presses seen, and those the window has taken.
    presses: AtomicU64,
    taken: AtomicU64,
    /// The rumble asked for: its strength, and a pulse not yet played.
    feel: Mutex<(f32, bool)>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The gamepad reader.
pub struct Gamepad {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl Gamepad {
    /// Opens the platform's gamepad support on a thread of its own.
    #[must_use]
    pub fn new() -> Self {
        let shared = Arc::new(Shared { running: AtomicBool::new(true), ..Shared::default() });
        let reader = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("teleassist-gamepad".to_owned())
            .spawn(move || read_loop(&reader));
        let thread = match thread {
            Ok(t) => Some(t),
            Err(e) => {
                lock(&shared.read).0 = format!("no gamepad: its thread could not start ({e})");
                None
            }
        };
        Self { shared, thread }
    }

    /// Where a press of the STOP button goes from now (the port's own STOP; none: the window's,
    /// when it next draws).
    pub fn set_stop_signal(&mut self, signal: Option<Arc<dyn StopSignal>>) {
        *lock(&self.shared.signal) = signal;
    }

    /// Lets the operator feel the cell: the rumble's `strength` (0 to 1), and the stop's pulse.
    pub fn feel(&mut self, strength: f32, pulse: bool) {
        let mut feel = lock(&self.shared.feel);
        feel.0 = strength;
        feel.1 |= pulse;
    }

    /// What the reader has: the gamepad's name, or why there is none.
    #[must_use]
    pub fn status(&self) -> String {
        lock(&self.shared.read).0.clone()
    }

    /// Whether the STOP button was pressed since the last call (its STOP went to the port as
    /// it came).
    pub fn take_stop(&mut self) -> bool {
        let presses = self.shared.presses.load(Ordering::SeqCst);
        self.shared.taken.swap(presses, Ordering::SeqCst) < presses
    }

    /// The axes of the first connected gamepad, or `None` without one.
    pub fn poll(&mut self) -> Option<Vec<(PadAxis, f64)>> {
        lock(&self.shared.read).1.clone()
    }
}

impl Drop for Gamepad {
    fn drop(&mut self) {
        self.shared.running.store(false, Ordering::SeqCst);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// The thread: opens gilrs, then reads every [`READ_EVERY`] until the window lets it go.
fn read_loop(shared: &Shared) {
    let mut gilrs = match gilrs::Gilrs::new() {
        Ok(g) => g,
        Err(e) => {
            lock(&shared.read).0 = format!("no gamepad support: {e}");
            return;
        }
    };
    "no gamepad connected".clone_into(&mut lock(&shared.read).0);
    let mut motors: Option<super::super::rumble::Motors> = None;
    let mut played = None;
    while shared.running.load(Ordering::SeqCst) {
        let presses = stop_presses(&mut gilrs);
        if presses > 0 {
            // The STOP first, straight to the port; the window hears of it after.
            if let Some(signal) = lock(&shared.signal).clone() {
                signal.stop();
            }
            shared.presses.fetch_add(presses, Ordering::SeqCst);
        }
        *lock(&shared.read) = read_axes(&gilrs);
        let (strength, pulse) = {
            let mut feel = lock(&shared.feel);
            (feel.0, std::mem::take(&mut feel.1))
        };
        let pad = gilrs.gamepads().find(|(_, g)| g.is_connected()).map(|(id, _)| id);
        if pad != motors.as_ref().map(super::super::rumble::Motors::pad) {
            motors = pad.and_then(|id| super::super::rumble::Motors::new(&mut gilrs, id));
            played = None;
        }
        // Only what changed goes to the motors.
        if let Some(m) = &motors
            && (pulse || played != Some(strength))
        {
            m.update(strength, pulse);
            played = Some(strength);
        }
        std::thread::sleep(READ_EVERY);
    }
}
