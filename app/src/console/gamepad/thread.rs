//! The gamepad on the desktop, read by a thread of its own every [`READ_EVERY`]: a press of its
//! STOP button goes at once to the controller's port through the port's own STOP that any
//! thread may give ([`StopSignal`]: the thread's stop counter, or the remote console's stop
//! thread), and only then to the window, which ends the coordinations when it next draws. The
//! axes and the pad's name wait for the window in a slot; the rumble the window asks for is
//! played from here, since gilrs' force feedback lives with the reader.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::super::stick_inputs::PadAxis;
use super::{read_axes, stop_presses};
use crate::control::runtime::StopSignal;

/// How often the thread reads the gamepad.
pub const READ_EVERY: Duration = Duration::from_millis(2);

/// What the pad says: its name (or why there is none), its axes, and when the thread read it.
type Reading = (String, Option<Vec<(PadAxis, f64)>>, Instant);

/// A reading older than this is no reading: the thread is not reading any more (stuck in the
/// platform's gamepad code, or gone), and the pad's axes count as released.
pub const STALE: Duration = Duration::from_millis(100);

/// What the thread and the window share.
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
        let shared = Arc::new(Shared {
            running: AtomicBool::new(true),
            read: Mutex::new(("opening the gamepad".to_owned(), None, Instant::now())),
            signal: Mutex::new(None),
            presses: AtomicU64::new(0),
            taken: AtomicU64::new(0),
            feel: Mutex::new((0.0, false)),
        });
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
        let read = lock(&self.shared.read);
        let reading = self.thread.as_ref().is_some_and(|t| !t.is_finished());
        if read.2.elapsed() > STALE && reading {
            return format!("{}: its reader is not answering (the pad counts as released)", read.0);
        }
        read.0.clone()
    }

    /// Whether the STOP button was pressed since the last call (its STOP went to the port as
    /// it came).
    pub fn take_stop(&mut self) -> bool {
        let presses = self.shared.presses.load(Ordering::SeqCst);
        self.shared.taken.swap(presses, Ordering::SeqCst) < presses
    }

    /// The axes of the first connected gamepad, or `None` without one, or when its reader has
    /// not read it for [`STALE`]: a stuck reader never holds a stick deflected.
    pub fn poll(&mut self) -> Option<Vec<(PadAxis, f64)>> {
        let read = lock(&self.shared.read);
        if read.2.elapsed() > STALE {
            return None;
        }
        read.1.clone()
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

/// The thread: opens gilrs, then reads every [`READ_EVERY`] until the window lets it go; a
/// panic in the platform's gamepad code ends it, the pad released.
fn read_loop(shared: &Shared) {
    let read = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| read_pad(shared)));
    if read.is_err() {
        *lock(&shared.read) = ("the gamepad's reader failed".to_owned(), None, Instant::now());
    }
}

fn read_pad(shared: &Shared) {
    let mut gilrs = match gilrs::Gilrs::new() {
        Ok(g) => g,
        Err(e) => {
            *lock(&shared.read) = (format!("no gamepad support: {e}"), None, Instant::now());
            return;
        }
    };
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
        let (status, axes) = read_axes(&gilrs);
        *lock(&shared.read) = (status, axes, Instant::now());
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
