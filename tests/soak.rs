//! A soak in simulated time: one hour of random stick input through every stick coordination and
//! their combinations (a new random set of commands every 20 s, on random sticks, in modes V and
//! P; deflections that wander, jump, return to zero, or fall silent), judged from the trace at
//! every strategy tick: no joint past its limit, no number that is not finite, the active OT
//! point under the 250 mm/s stick cap, no fault and no panic. Seeded, so a failure replays.
//! CI runs the hour (seconds, with the core optimised in the test profile); `SOAK_SECS` in the
//! environment runs another length. Before the coordination level's twist stepping this seed
//! reached joint 5's mechanical stop at 11.5 minutes and a following-error fault on joint 6 at 21.
#![allow(clippy::unwrap_used, clippy::expect_used)] // tests: a failure is a test failure

use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use teleassist::control::runtime::{ControllerPort, Request, TraceSample};
use teleassist::control::sticks::StickSample;
use teleassist_tests::{rv80, script_session};

/// The stick commands drawn from, `{s}` for a stick and `{m}` for a mode.
const COMMANDS: &[&str] = &[
    "TRADRO X A 00 {m} SUR {s}",
    "TRADRO Z A 01 {m} SUR {s}",
    "TRADRO Y P 00 {m} SUR {s}",
    "ROTAXE Z A 00 {m} SUR {s}",
    "ROTAXE X P 00 {m} SUR {s}",
    "TRAPLA X A 00 Y A 00 {m} SUR {s}",
    "ORIENT {m} SUR {s}",
    "MANUEL A",
    "MANUEL P",
];

/// Simulated seconds of the soak (`SOAK_SECS` in the environment runs another length).
const SOAK_SECS: u32 = 3600;
/// Seconds between two new sets of commands.
const SEGMENT_SECS: u32 = 20;

fn check(
    model: &teleassist::robot::ArmModel,
    trace: &[TraceSample],
    previous: &mut Option<TraceSample>,
) {
    let (min, max) = (model.min_limits(), model.max_limits());
    // The cap, with the encoders' resolution over a strategy period as the only allowance.
    let cap = 0.25 + 2e-5 / 0.02;
    for sample in trace {
        let finite = sample.joints.iter().chain(sample.tool.coords.iter()).all(|v| v.is_finite());
        assert!(finite, "a NaN at t = {} s: {sample:?}", sample.time_secs);
        for i in 0..6 {
            let q = sample.joints[i];
            assert!(
                q >= min[i] - 1e-9 && q <= max[i] + 1e-9,
                "joint {} at {:.3}° past its limit at t = {} s",
                i + 1,
                q.to_degrees(),
                sample.time_secs
            );
        }
        if let Some(p) = previous {
            let dt = sample.time_secs - p.time_secs;
            if dt > 0.0 {
                let speed = (sample.tool - p.tool).norm() / dt;
                assert!(
                    speed <= cap,
                    "the OT point at {:.1} mm/s at t = {} s, joints {:.2?}°",
                    speed * 1e3,
                    sample.time_secs,
                    sample.joints.map(f64::to_degrees).as_slice()
                );
            }
        }
        *previous = Some(*sample);
    }
}

#[test]
fn an_hour_of_random_sticks_keeps_every_limit() {
    let model = rv80();
    let mut session = script_session();
    let mut rng = StdRng::seed_from_u64(0x50a4);
    let mut previous = None;
    let mut deflection = [[0.0f64; 3]; 4];
    let mut commands_run = 0;
    let soak_secs =
        std::env::var("SOAK_SECS").ok().and_then(|s| s.parse().ok()).unwrap_or(SOAK_SECS);
    for segment in 0..soak_secs / SEGMENT_SECS {
        let _ = session.execute("STOP");
        let _ = session.execute("REPRISE");
        // Now and then, back to a pose of the work cell, so that the soak visits many.
        if segment % 10 == 0 {
            let q: Vec<String> =
                ["0", "10", "-10", "0", "60", "0"].iter().map(|s| (*s).to_owned()).collect();
            // As a script does: the joint move waited for.
            teleassist_tests::script_line(&mut session, &format!("ARTIC {} V 50", q.join(" ")))
                .expect("the joint move to a pose of the work cell");
            // A joint move is not under the stick cap: its trace is not judged by it.
            let _ = session.port().take_trace();
            previous = None;
        }
        for _ in 0..rng.random_range(1..4) {
            let template = COMMANDS[rng.random_range(0..COMMANDS.len())];
            let mode = if rng.random_bool(0.5) { "V" } else { "P" };
            let stick = rng.random_range(1..5).to_string();
            let speed = rng.random_range(10..=100);
            let line =
                format!("{} V {speed}", template.replace("{m}", mode).replace("{s}", &stick));
            if session.execute(&line).is_ok() {
                commands_run += 1;
            }
        }
        for _ in 0..SEGMENT_SECS * 50 {
            for (s, axes) in deflection.iter_mut().enumerate() {
                match rng.random_range(0..100) {
                    // Silent this period.
                    0..10 => continue,
                    10..13 => *axes = [0.0; 3],
                    13..16 => *axes = std::array::from_fn(|_| rng.random_range(-1.0..=1.0)),
                    _ => {
                        for a in axes.iter_mut() {
                            *a = (*a + rng.random_range(-0.1..=0.1)).clamp(-1.0, 1.0);
                        }
                    }
                }
                session.port().stick(s, StickSample { axes: *axes }).unwrap();
            }
            session.port().send(Request::Advance { secs: 0.02 }).unwrap();
        }
        let s = session.port().latest();
        assert_eq!(s.fault, None, "a fault at t = {} s", s.time_secs);
        check(&model, &session.port().take_trace(), &mut previous);
    }
    assert!(commands_run > 40, "only {commands_run} stick commands were accepted");
    let t = session.port().latest().time_secs;
    assert!(t >= f64::from(soak_secs), "the soak ran {t:.0} s of its {soak_secs} s");
}
