//! The controller thread's real-time loop on this machine (`cargo bench -p teleassist-tests
//! --bench realtime`; not criterion: it prints distributions): the lateness of its wake-ups
//! (median, 99th percentile, maximum) and its overruns (a tick more than one period late), over
//! `REALTIME_SECS` seconds (60 by default) in each of two runs, after a probe of the machine:
//!
//! - the machine alone: a thread at the controller's priority that spins 400 ms at a time without
//!   sleeping (then sleeps 100 ms, to stay under the kernel's real-time throttling) and only reads
//!   the clock; a gap between two readings is time the machine took the core from it (the
//!   hypervisor of a virtual machine, interrupts), which the controller's wake-ups cannot beat
//!   either;
//! - idle: the controller thread alone, holding the arm still;
//! - with the workstation: the real `Workstation` (egui_kittest, 10 000 points in MA, the arm in
//!   a joint move back and forth, the pointer over the view) stepping frames without a pause on
//!   this process's main thread, each frame's 3D view drawn and read back on lavapipe at
//!   1280×720 with 4× MSAA, as the window would draw it on a machine without a GPU. Its own
//!   controller thread is the one measured, as its status panel shows it.
#![allow(clippy::unwrap_used, clippy::expect_used, missing_docs)] // a benchmark

use std::time::{Duration, Instant};

use egui_kittest::Harness;
use teleassist::console::workstation::Workstation;
use teleassist::control::execution::SimulatedArm;
use teleassist::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerPort, ControllerThread, TimingStats,
};
use teleassist_render::{Gpu, OFFSCREEN_FORMAT, Offscreen, Renderer, View};

fn report(what: &str, t: &TimingStats, secs: f64, frames: Option<u64>, stolen: &str) {
    println!(
        "{what:<22} {:>7} ticks in {secs:.0} s · lateness p50 {:>5.0} µs, p99 {:>5.0} µs, max {:>6.0} µs · {} overruns (period {:.0} ms) · tick {:.1} µs mean{}{stolen}",
        t.ticks,
        t.p50_jitter_us,
        t.p99_jitter_us,
        t.max_jitter_us,
        t.overruns,
        t.period_secs * 1e3,
        t.mean_step_us,
        frames.map_or(String::new(), |f| format!(
            " · {f} workstation frames ({:.1} a second)",
            f as f64 / secs
        )),
    );
}

/// Time stolen from this virtual machine's CPUs by its hypervisor so far, ms, summed over the CPUs
/// (`/proc/stat`, in USER_HZ: steps of 10 ms), where Linux tells.
fn stolen_ms() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/stat").ok()?;
    let jiffies: u64 = stat.lines().next()?.split_whitespace().nth(8)?.parse().ok()?;
    Some(jiffies as f64 * 10.0)
}

fn stolen_since(before: Option<f64>) -> String {
    match (before, stolen_ms()) {
        (Some(a), Some(b)) => format!(" · {:.0} ms stolen by the hypervisor (all CPUs)", b - a),
        _ => String::new(),
    }
}

fn machine_alone(secs: f64) {
    let before = stolen_ms();
    let probe = std::thread::spawn(move || {
        let realtime = teleassist::control::runtime::take_realtime_priority();
        let start = Instant::now();
        let (mut gaps, mut spun) = (Vec::with_capacity(4096), Duration::ZERO);
        while start.elapsed().as_secs_f64() < secs {
            let chunk = Instant::now();
            let mut last = chunk;
            while last - chunk < Duration::from_millis(400) {
                let now = Instant::now();
                if now - last > Duration::from_micros(100) {
                    gaps.push(now - last);
                }
                last = now;
            }
            spun += last - chunk;
            std::thread::sleep(Duration::from_millis(100));
        }
        (realtime, gaps, spun)
    });
    let (realtime, gaps, spun) = probe.join().unwrap();
    let over = |ms: u64| gaps.iter().filter(|g| **g > Duration::from_millis(ms)).count();
    println!(
        "the machine alone      {:.0} s spun{} · gaps over 1 ms: {}, over 5 ms (a period): {}, longest {:.0} µs{}",
        spun.as_secs_f64(),
        if realtime { " at real-time priority" } else { " at normal priority" },
        over(1),
        over(5),
        gaps.iter().max().map_or(0.0, |g| g.as_secs_f64() * 1e6),
        stolen_since(before),
    );
}

fn idle(secs: f64) {
    let model = teleassist_tests::rv80();
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model, ControllerConfig::default(), arm).unwrap();
    let mut thread = ControllerThread::spawn(controller, Clock::RealTime, 4096).unwrap();
    let before = stolen_ms();
    std::thread::sleep(Duration::from_secs_f64(secs));
    report("idle", &thread.latest().timing, secs, None, &stolen_since(before));
}

fn with_workstation(secs: f64) {
    let mut h = Harness::builder()
        .with_size(egui::vec2(1280.0, 800.0))
        .build_eframe(|_| Workstation::new(teleassist_tests::many_points()).unwrap());
    h.step();
    let gpu = Gpu::headless().unwrap();
    let mut renderer =
        Renderer::new(&gpu.device, &gpu.queue, OFFSCREEN_FORMAT, if gpu.msaa { 4 } else { 1 });
    let target = Offscreen::new(&gpu, &renderer, 1280, 720).unwrap();
    let model = teleassist_tests::rv80();
    let meshes = teleassist::console::arm_meshes::rv80_meshes().unwrap();
    let coordinations = teleassist::interpreter::CoordinationSet::default();
    let over_view = egui::pos2(640.0, 200.0);
    let before = stolen_ms();
    let start = Instant::now();
    let (mut frames, mut leg) = (0u64, 0u32);
    while start.elapsed().as_secs_f64() < secs {
        // A joint move back and forth, a new leg every 6 s.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // seconds, ≥ 0
        let due = (start.elapsed().as_secs_f64() / 6.0) as u32;
        if due >= leg {
            let goal =
                if leg % 2 == 0 { "ARTIC 120 0 0 0 90 0 V 20" } else { "ARTIC 0 0 0 0 90 0 V 20" };
            h.state_mut().execute(goal);
            leg = due + 1;
        }
        h.hover_at(over_view);
        h.step();
        let joints = h.state().snapshot().joints;
        let scene = teleassist::console::scene::ViewInputs::still(
            &model,
            &meshes,
            joints,
            h.state().memory(),
            &coordinations,
        )
        .scene(View::Iso, 1280.0 / 720.0);
        target.render(&gpu, &mut renderer, &scene).unwrap();
        frames += 1;
    }
    let stolen = stolen_since(before);
    report("with the workstation", &h.state().snapshot().timing, secs, Some(frames), &stolen);
}

fn main() {
    let secs = std::env::var("REALTIME_SECS").ok().and_then(|s| s.parse().ok()).unwrap_or(60.0);
    println!(
        "the controller thread's wake-ups, {} cores",
        std::thread::available_parallelism().map_or(0, usize::from)
    );
    machine_alone(secs);
    idle(secs);
    with_workstation(secs);
}
