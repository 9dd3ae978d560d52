//! The controller in its worker thread: the real-time loop gives the same trajectory as
//! simulated time for the same inputs, measures its jitter, and a panic in the controller becomes
//! a fault that the caller sees, with the arm stopped and the handle still answering.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::time::{Duration, Instant};

use nalgebra::{UnitQuaternion, Vector3};
use teleassist::control::execution::SimulatedArm;
use teleassist::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerPort, ControllerThread, Event, Fault, Motion,
    Request, SteppedController,
};
use teleassist_tests::{BuggyDriver, coincide, rv80};

fn motion() -> Request {
    let model = rv80();
    let home = model.forward(&model.home);
    let start = home.point_in_world(&model.gripper_centre_in_ra);
    let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.3) * home.rotation();
    let goal = coincide(&model, start + Vector3::new(-0.2, 0.25, -0.1), rotation, 0.8);
    Request::Motion { id: 1, motion: Motion::Coincide(goal) }
}

fn controller() -> Controller<SimulatedArm> {
    let model = rv80();
    let arm = SimulatedArm::new(&model, model.home);
    Controller::new(model, ControllerConfig::default(), arm).unwrap()
}

#[test]
fn real_time_and_simulated_time_give_identical_trajectories() {
    // The same request taken at tick 0 by both.
    let mut real = controller();
    real.handle(&motion());
    let mut thread = ControllerThread::spawn(real, Clock::RealTime, 4096).unwrap();
    let mut simulated = SteppedController::new(controller(), true);
    simulated.send(motion()).unwrap();
    simulated.advance(1.5);
    std::thread::sleep(Duration::from_millis(1700));
    let timing = thread.latest().timing;
    let from_thread = thread.drain_trace();
    let from_steps = simulated.trace();
    assert!(from_thread.len() >= 60, "only {} samples in 1.7 s", from_thread.len());
    let n = from_thread.len().min(from_steps.len());
    assert!(n >= 60);
    for (a, b) in from_thread[..n].iter().zip(&from_steps[..n]) {
        assert_eq!(a, b, "trajectories differ at t = {} s", a.time_secs);
    }
    // The loop measured itself.
    assert!(timing.ticks > 200, "{timing:?}");
    assert!(timing.mean_jitter_us.is_finite() && timing.max_jitter_us >= timing.mean_jitter_us);
    println!(
        "real time: {} ticks, jitter mean {:.0} µs max {:.0} µs, step mean {:.1} µs max {:.1} µs, {} overruns",
        timing.ticks,
        timing.mean_jitter_us,
        timing.max_jitter_us,
        timing.mean_step_us,
        timing.max_step_us,
        timing.overruns
    );
    thread.shutdown();
}

#[test]
fn simulated_clock_in_the_worker_runs_only_when_asked() {
    let mut thread = ControllerThread::spawn(controller(), Clock::Simulated, 0).unwrap();
    thread.send(motion()).unwrap();
    thread.send(Request::Advance { secs: 0.5 }).unwrap();
    let deadline = Instant::now() + Duration::from_secs(5);
    while thread.latest().tick < 100 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    std::thread::sleep(Duration::from_millis(50));
    assert_eq!(thread.latest().tick, 100, "0.5 s is 100 ticks of 5 ms, no more");
    assert_eq!(thread.poll_event(), Some(Event::Started(1)));
}

#[test]
fn a_panic_in_the_controller_becomes_a_fault_not_a_hang() {
    let model = rv80();
    let driver = BuggyDriver::new(&model, 40);
    let mut real = Controller::new(model, ControllerConfig::default(), driver).unwrap();
    real.handle(&motion());
    let mut thread = ControllerThread::spawn(real, Clock::RealTime, 0).unwrap();
    let deadline = Instant::now() + Duration::from_secs(5);
    while thread.latest().fault.is_none() && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    let snapshot = thread.latest();
    assert_eq!(snapshot.fault, Some(Fault::Panicked));
    let events: Vec<Event> = std::iter::from_fn(|| thread.poll_event()).collect();
    assert!(events.contains(&Event::Faulted(Fault::Panicked)), "{events:?}");
    // The handle still answers, a dead controller confirms no stop, and the worker ends when
    // asked.
    let seq = thread.stop().unwrap();
    std::thread::sleep(Duration::from_millis(50));
    assert!(thread.latest().stop_seq < seq, "a controller that panicked took a stop");
    thread.shutdown();
}
