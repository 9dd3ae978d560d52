//! STOP that cannot fail and the controller boundary, judged from what the arm did (snapshots and
//! traces), on the stepped controller and on the thread: a flood of stick samples and a full
//! request queue do not delay a STOP past two strategy periods; a stick that falls silent holds
//! the arm where it is in mode V and in mode P (only a zero sent returns a P axis to its start);
//! a command joining a P group keeps the old axes' references; a refused COINCI leaves the motion
//! under way and the session as they were; REPRISE clears a fault once its cause is gone; a
//! controller that died never answers "started".
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use std::time::{Duration, Instant};

use nalgebra::{Point3, Vector3};
use teleassist::control::execution::{HardwareError, SimulatedArm};
use teleassist::control::runtime::{
    Clock, Controller, ControllerConfig, ControllerPort, ControllerThread, Event, Fault, Motion,
    MotionState, Request, SteppedController,
};
use teleassist::control::sticks::StickSample;
use teleassist::interpreter::{Session, Waiting};
use teleassist::memory::SpaceMemory;
use teleassist_tests::{BuggyDriver, FlakyDrives, coincide, rv80, simulated};

fn memory() -> SpaceMemory {
    SpaceMemory::new(rv80().gripper_centre_in_ra * 1e3)
}

fn thread(clock: Clock) -> ControllerThread {
    let model = rv80();
    let arm = SimulatedArm::new(&model, model.home);
    let controller = Controller::new(model, ControllerConfig::default(), arm).unwrap();
    ControllerThread::spawn(controller, clock, 100_000).unwrap()
}

fn sample(x: f64) -> StickSample {
    StickSample { axes: [x, 0.0, 0.0] }
}

/// Polls a console session until `done` holds or `secs` of wall time have passed.
fn poll_until<P: ControllerPort>(
    session: &mut Session<P>,
    secs: f64,
    mut done: impl FnMut(&mut Session<P>) -> bool,
) -> bool {
    let end = Instant::now() + Duration::from_secs_f64(secs);
    while Instant::now() < end {
        let _ = session.poll();
        if done(session) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(1));
    }
    false
}

#[test]
fn a_flood_of_stick_samples_and_a_full_queue_do_not_delay_a_stop() {
    let mut session = Session::new(rv80(), memory(), thread(Clock::RealTime), Waiting::Console);
    session.execute("TRADRO Y A 00 V").unwrap();
    assert!(poll_until(&mut session, 2.0, |s| !s.coordinations().is_empty()), "never in force");
    // Drive the arm along +Y, then flood: 10⁵ samples and the request queue filled to the brim.
    for _ in 0..20 {
        session.port().stick(0, sample(0.6)).unwrap();
        std::thread::sleep(Duration::from_millis(10));
    }
    for i in 0..100_000 {
        session.port().stick(0, sample(0.6 + 1e-7 * f64::from(i % 7))).unwrap();
    }
    let tool = Vector3::new(0.0, 0.0, 0.26);
    while session.port().send(Request::SetTool { point_in_ra: tool }).is_ok() {}
    assert!(session.port().latest().tool_speed_m_s > 0.02, "the arm was not moving");
    session.stop();
    assert!(poll_until(&mut session, 2.0, |s| s.stop_latency_secs().is_some()), "no confirmation");
    let latency = session.stop_latency_secs().unwrap();
    assert!(latency <= 0.04, "the stop was taken {latency} s after it was asked");
    // The sticks go on sending; the arm comes to rest and stays there.
    std::thread::sleep(Duration::from_millis(300));
    let rest = session.port().latest().tool;
    for _ in 0..50 {
        session.port().stick(0, sample(1.0)).unwrap();
        std::thread::sleep(Duration::from_millis(10));
    }
    let s = session.port().latest();
    assert!(s.stopped);
    assert!((s.tool - rest).norm() < 1e-3, "moved {} m after the stop", (s.tool - rest).norm());
}

/// A session whose controller runs in simulated time (stepped, or the thread's simulated clock),
/// with the time asked for so far.
struct Clocked<P: ControllerPort> {
    session: Session<P>,
    asked: f64,
}

impl<P: ControllerPort> Clocked<P> {
    fn new(session: Session<P>) -> Self {
        Self { session, asked: 0.0 }
    }

    /// Runs `secs` of simulated time and waits until it has run.
    fn advance(&mut self, secs: f64) {
        self.asked += secs;
        self.session.port().send(Request::Advance { secs }).unwrap();
        let end = Instant::now() + Duration::from_secs(10);
        while self.session.port().latest().time_secs < self.asked - 1e-6 && Instant::now() < end {
            std::thread::sleep(Duration::from_micros(200));
        }
        let _ = self.session.poll();
    }

    /// Holds stick 1 at `x` for `ms` milliseconds, sending every 20 ms.
    fn hold(&mut self, x: f64, ms: u32) {
        for _ in 0..ms / 20 {
            self.session.port().stick(0, sample(x)).unwrap();
            self.advance(0.02);
        }
    }

    /// The largest distance of the OT point from `from` over `ms` milliseconds, no stick sent.
    fn drift(&mut self, from: Point3<f64>, ms: u32) -> f64 {
        let mut worst: f64 = 0.0;
        for _ in 0..ms / 20 {
            self.advance(0.02);
            worst = worst.max((self.tool() - from).norm());
        }
        worst
    }

    fn tool(&mut self) -> Point3<f64> {
        self.session.port().latest().tool
    }
}

/// A stick held, then silent: the arm holds where it was 200 ms after the last sample; in mode
/// P, the operator's own release (a zero sent) then returns it to the command's start.
fn silence_holds<P: ControllerPort>(session: Session<P>, command: &str, deflection: f64) {
    let mut c = Clocked::new(session);
    c.session.execute(command).unwrap();
    c.advance(0.1);
    assert!(!c.session.coordinations().is_empty(), "{command} not in force");
    let start = c.tool();
    c.hold(deflection, 3000);
    assert!((c.tool() - start).norm() > 0.02, "{command}: the stick moved nothing");
    c.advance(0.2);
    let held = c.tool();
    let moved = c.drift(held, 1500);
    assert!(moved < 1e-3, "{command}: silent stick, the arm moved {} mm", moved * 1e3);
    if command.contains(" P") {
        c.hold(0.0, 3000);
        let back = (c.tool() - start).norm();
        assert!(back < 1e-3, "{command}: released, {} mm from the start", back * 1e3);
    }
}

#[test]
fn a_silent_stick_holds_the_arm_on_the_stepped_controller() {
    silence_holds(teleassist_tests::script_session(), "TRADRO Y A 00 V", 0.5);
    silence_holds(teleassist_tests::script_session(), "TRADRO Y A 00 P", 0.1);
}

#[test]
fn a_silent_stick_holds_the_arm_on_the_thread() {
    let console = || Session::new(rv80(), memory(), thread(Clock::Simulated), Waiting::Console);
    silence_holds(console(), "TRADRO Y A 00 V", 0.5);
    silence_holds(console(), "TRADRO Y A 00 P", 0.1);
}

#[test]
fn a_command_joining_a_p_group_keeps_the_old_axes_references() {
    let mut c = Clocked::new(teleassist_tests::script_session());
    c.session.execute("TRADRO Y A 00 P").unwrap();
    let start = c.tool();
    c.hold(0.1, 3000);
    // Stick 1 still deflected, a second axis joins the group on stick 2.
    c.session.port().stick(0, sample(0.1)).unwrap();
    let mut out = c.session.execute("TRADRO Z A 00 P SUR 2").unwrap();
    out.extend(c.session.poll().iter().map(teleassist::interpreter::Notice::text));
    assert!(out.iter().any(|l| l.contains("joins the group")), "{out:?}");
    c.hold(0.1, 500);
    let y_held = c.tool().y;
    assert!((y_held - start.y).abs() > 0.02, "stick 1's axis did not hold its deflection");
    // Released, stick 1's axis returns to where the first command started, not where it joined.
    c.hold(0.0, 3000);
    let back = c.tool();
    assert!((back.y - start.y).abs() < 1e-3, "Y is {} mm off its start", (back.y - start.y) * 1e3);
}

/// A refused COINCI: the motion under way goes on, the session and the memory unchanged.
fn refusal_changes_nothing<P: ControllerPort>(mut c: Clocked<P>) {
    c.session.execute("DEFIPT AB CO 1300 200 1100").unwrap();
    c.session.execute("DEFIPT AB CO 5000 0 0").unwrap();
    c.session.execute("COINCI MP 01 MA 01 V 40").unwrap();
    c.advance(0.05);
    let session = &mut c.session;
    let before = session.port().latest();
    assert_eq!(before.motion_state, MotionState::Running);
    let memory = session.memory().clone();
    let id = session.last_motion_id();
    let e = session.execute("COINCI MP 01 MA 02 V 90").unwrap_err();
    assert_eq!((e.word.as_str(), e.column), ("MA02", 14), "{e}");
    assert!(e.message.contains("out of reach"), "{e}");
    assert_eq!(session.memory(), &memory, "the refused COINCI changed the memory");
    assert!((session.memory().speed_percent - 40.0).abs() < 1e-9);
    assert_eq!(session.last_motion_id(), id);
    c.advance(0.05);
    let after = c.session.port().latest();
    assert_eq!((after.motion_id, after.motion_state), (id, MotionState::Running));
    c.advance(10.0);
    let done = c.session.port().latest();
    assert_eq!(done.motion_state, MotionState::Done);
    assert!((done.tool - Point3::new(1.3, 0.2, 1.1)).norm() < 5e-4, "at {}", done.tool);
}

#[test]
fn a_refused_coinci_leaves_the_motion_and_the_session_as_they_were() {
    let model = rv80();
    let stepped =
        Session::new(model.clone(), memory(), simulated(&model, model.home), Waiting::Console);
    refusal_changes_nothing(Clocked::new(stepped));
    let threaded = Session::new(model, memory(), thread(Clock::Simulated), Waiting::Console);
    refusal_changes_nothing(Clocked::new(threaded));
}

#[test]
fn reprise_clears_a_fault_once_its_cause_is_gone() {
    let model = rv80();
    let hardware = FlakyDrives::new(&model, 50..400);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), hardware).unwrap();
    let mut ctl = SteppedController::new(controller, false);
    let target = ctl.latest().tool + Vector3::new(0.0, 0.2, 0.0);
    let goal = coincide(&model, target, ctl.latest().rotation, 0.5);
    ctl.send(Request::Motion { id: 1, motion: Motion::Coincide(goal) }).unwrap();
    ctl.advance(0.5);
    assert_eq!(ctl.latest().fault, Some(Fault::Hardware(HardwareError::Disconnected)));
    let _: Vec<Event> = std::iter::from_fn(|| ctl.poll_event()).collect();
    let epoch = ctl.latest().stop_epoch;
    assert_eq!(epoch, 1, "the fault is a latch of its own");
    ctl.send(Request::Resume { epoch }).unwrap();
    assert_eq!(
        ctl.poll_event(),
        Some(Event::ResumeRefused(Fault::Hardware(HardwareError::Disconnected))),
        "the drives are still down"
    );
    ctl.advance(2.0);
    assert_eq!(ctl.latest().stop_epoch, 1, "a fault that persists is one latch");
    let held = ctl.latest().joints;
    ctl.send(Request::Resume { epoch }).unwrap();
    assert_eq!(ctl.poll_event(), Some(Event::Resumed));
    assert_eq!(ctl.latest().fault, None);
    ctl.advance(0.5);
    assert!((ctl.latest().joints - held).amax() < 1e-4, "REPRISE alone moved the arm");
    ctl.send(Request::Motion { id: 2, motion: Motion::Coincide(goal) }).unwrap();
    assert_eq!(ctl.poll_event(), Some(Event::Started(2)));
    assert!(ctl.run_until(10.0, |s| s.motion_state == MotionState::Done));
}

#[test]
fn a_controller_that_died_never_answers_started() {
    let model = rv80();
    let driver = BuggyDriver::new(&model, 40);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), driver).unwrap();
    let port = ControllerThread::spawn(controller, Clock::RealTime, 0).unwrap();
    let mut session = Session::new(model, memory(), port, Waiting::Console);
    assert!(poll_until(&mut session, 3.0, |s| s.port().latest().fault.is_some()));
    session.execute("DEFIPT AB CO 1300 200 1100").unwrap();
    let e = session.execute("COINCI MP 01 MA 01").unwrap_err();
    assert!(e.message.contains("fault"), "{e}");
    session.stop();
    std::thread::sleep(Duration::from_millis(100));
    let notices = session.poll();
    let texts: Vec<String> = notices.iter().map(teleassist::interpreter::Notice::text).collect();
    assert!(texts.iter().any(|t| t.contains("has not confirmed")), "{texts:?}");
    assert!(!texts.iter().any(|t| t.contains("started")), "{texts:?}");
}

#[test]
fn the_controller_itself_refuses_motions_while_stopped_and_a_resume_sent_before_a_stop_is_void() {
    let model = rv80();
    let mut ctl = simulated(&model, model.home);
    let target = ctl.latest().tool + Vector3::new(0.0, 0.2, 0.0);
    let goal = coincide(&model, target, ctl.latest().rotation, 0.5);
    ctl.send(Request::Motion { id: 1, motion: Motion::Coincide(goal) }).unwrap();
    ctl.advance(0.3);
    let before = ctl.latest().stop_epoch;
    let seq = ctl.stop().unwrap();
    let epoch = ctl.latest().stop_epoch;
    assert_eq!((ctl.latest().stop_seq, epoch), (seq, before + 1));
    let events: Vec<Event> = std::iter::from_fn(|| ctl.poll_event()).collect();
    assert!(events.contains(&Event::ProtectiveStop(epoch)), "{events:?}");
    // Past the session's admission: the controller's own latch refuses.
    ctl.send(Request::Motion { id: 2, motion: Motion::Coincide(goal) }).unwrap();
    assert!(matches!(ctl.poll_event(), Some(Event::Refused(2, _))));
    // A REPRISE given before this stop (it names the epoch before) does not undo it.
    ctl.send(Request::Resume { epoch: before }).unwrap();
    assert_eq!(ctl.poll_event(), Some(Event::ResumeOutdated { named: before, current: epoch }));
    ctl.advance(1.0);
    let s = ctl.latest();
    assert!(s.stopped, "the stop was undone");
    assert!((s.tool - target).norm() > 0.05, "the arm went on to its target");
    ctl.send(Request::Resume { epoch }).unwrap();
    assert_eq!(ctl.poll_event(), Some(Event::Resumed));
    ctl.send(Request::Motion { id: 3, motion: Motion::Coincide(goal) }).unwrap();
    assert_eq!(ctl.poll_event(), Some(Event::Started(3)));
}

#[test]
fn a_second_reprise_naming_an_old_stop_never_clears_a_cell_stop_it_did_not_see() {
    let model = rv80();
    let mut ctl = simulated(&model, model.home);
    ctl.stop().unwrap();
    let stop_epoch = ctl.latest().stop_epoch;
    // Two REPRISEs queued behind each other, both naming that STOP: the first resumes.
    ctl.send(Request::Resume { epoch: stop_epoch }).unwrap();
    assert!(!ctl.latest().stopped);
    // Then the cell stops the arm: a box put onto the gripper.
    let tool = ctl.latest().tool;
    let mut cell = teleassist::cell::CellModel::floor_only();
    cell.obstacles.push(teleassist::cell::CellObstacle {
        number: 1,
        name: "ONTO".into(),
        shape: teleassist::memory::ObstacleShape::Sphere { radius: 40.0 },
        centre: tool.coords + Vector3::new(0.0, 0.0, -0.03),
        rotation: nalgebra::UnitQuaternion::identity(),
        held: false,
    });
    ctl.set_cell(cell).unwrap();
    ctl.advance(0.1);
    let s = ctl.latest();
    assert!(s.stopped && s.cell_stop.is_some(), "the cell's stop");
    assert_eq!(s.stop_epoch, stop_epoch + 1, "a latch of its own");
    // The second REPRISE, naming the STOP, comes now: the cell's stop stands.
    let _: Vec<Event> = std::iter::from_fn(|| ctl.poll_event()).collect();
    ctl.send(Request::Resume { epoch: stop_epoch }).unwrap();
    assert_eq!(
        ctl.poll_event(),
        Some(Event::ResumeOutdated { named: stop_epoch, current: stop_epoch + 1 })
    );
    assert!(ctl.latest().stopped && ctl.latest().cell_stop.is_some());
}

/// A port that loses every event but the starts (as a full channel would).
struct Lossy<P: ControllerPort>(P);

impl<P: ControllerPort> ControllerPort for Lossy<P> {
    fn stop(&mut self) -> Result<u64, teleassist::control::runtime::PortError> {
        self.0.stop()
    }
    fn stick(
        &mut self,
        stick: usize,
        sample: StickSample,
    ) -> Result<(), teleassist::control::runtime::PortError> {
        self.0.stick(stick, sample)
    }
    fn send(&mut self, request: Request) -> Result<(), teleassist::control::runtime::PortError> {
        self.0.send(request)
    }
    fn latest(&mut self) -> teleassist::control::runtime::Snapshot {
        self.0.latest()
    }
    fn poll_event(&mut self) -> Option<Event> {
        while let Some(e) = self.0.poll_event() {
            if matches!(e, Event::Started(_)) {
                return Some(e);
            }
        }
        None
    }
    fn set_cell(
        &mut self,
        cell: teleassist::cell::CellModel,
    ) -> Result<(), teleassist::control::runtime::PortError> {
        self.0.set_cell(cell)
    }
}

#[test]
fn coordinations_the_controller_ended_end_in_the_session_even_when_its_events_are_lost() {
    let model = rv80();
    let hardware = FlakyDrives::new(&model, 60..80);
    let controller = Controller::new(model.clone(), ControllerConfig::default(), hardware).unwrap();
    let port = Lossy(SteppedController::new(controller, false));
    let mut session = Session::new(model, memory(), port, Waiting::Console);
    session.execute("TRADRO Y A 00 V").unwrap();
    let _ = session.poll();
    assert!(!session.coordinations().is_empty(), "not in force");
    // The drives drop out: the controller ends the stick motion; its events are lost.
    session.port().send(Request::Advance { secs: 0.5 }).unwrap();
    assert!(session.port().latest().fault.is_some());
    let notices = session.poll();
    assert!(session.coordinations().is_empty(), "the session still shows them in force");
    assert!(notices.iter().any(|n| n.text().contains("no longer follows")), "{notices:?}");
}
