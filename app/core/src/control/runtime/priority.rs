//! The controller thread's scheduling: a real-time priority where the user may have one, so that
//! the fixed-rate loop's wake-ups keep their time while the console, the renderer and anything
//! else keep the machine's cores busy.

/// The real-time priority the controller thread asks for (SCHED_FIFO, 1 to 99): above every
/// normal thread, below the kernel's own real-time threads.
#[cfg(all(unix, not(target_arch = "wasm32")))]
const FIFO_PRIORITY: u8 = 50;

/// Moves the calling thread to SCHED_FIFO where the user may (root, or an `rtprio` limit):
/// a busy machine's other threads then wait for its wake-ups, not the other way round. Elsewhere
/// it stays a normal thread, and says so. The thread keeps that priority for good: a thread that
/// then spins starves every normal thread of its core (a UI thread must never call this). Public
/// so that a probe of the machine (the real-time bench's) runs at the controller's own priority.
#[cfg(all(unix, not(target_arch = "wasm32")))]
#[must_use]
pub fn take_realtime_priority() -> bool {
    use thread_priority::{
        RealtimeThreadSchedulePolicy, ThreadPriority, ThreadPriorityValue, ThreadSchedulePolicy,
    };
    let Ok(value) = ThreadPriorityValue::try_from(FIFO_PRIORITY) else { return false };
    thread_priority::set_thread_priority_and_policy(
        thread_priority::thread_native_id(),
        ThreadPriority::Crossplatform(value),
        ThreadSchedulePolicy::Realtime(RealtimeThreadSchedulePolicy::Fifo),
    )
    .is_ok()
}

/// Elsewhere (no SCHED_FIFO): the thread stays a normal one.
#[cfg(not(all(unix, not(target_arch = "wasm32"))))]
#[must_use]
pub fn take_realtime_priority() -> bool {
    false
}
