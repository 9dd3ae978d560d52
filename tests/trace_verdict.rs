//! The verdict on what the arm did, from its encoder trace, for the tests of motion that stays
//! clear (issue 23) on every port: every pair's distance computed again from each strategy tick's
//! encoder joints (not the controller's own number), and the arm's rest one second after it
//! stopped.

use teleassist::cell::{CellModel, Monitor, Other, Proximity};
use teleassist::control::runtime::TraceSample;
use teleassist::robot::ArmModel;

/// What the arm did, from its trace.
#[derive(Debug)]
pub struct Verdict {
    /// The nearest any pair came, metres, and which.
    pub nearest: f64,
    /// That pair in words.
    pub pair: String,
    /// How far the tool moved in the second after it came to rest, metres.
    pub drift: f64,
    /// When it came to rest, seconds.
    pub rest_secs: f64,
}

fn describe(p: &Proximity) -> String {
    let other = match p.other {
        Other::Obstacle(n) => format!("OB{n:02}"),
        Other::Body(b) => format!("body {b}"),
    };
    format!("body {} to {other}", p.body)
}

/// The verdict on `trace` in `cell`, the rest judged after `after_secs`.
#[must_use]
pub fn judge(
    model: &ArmModel,
    cell: &CellModel,
    trace: &[TraceSample],
    after_secs: f64,
) -> Verdict {
    let monitor = Monitor::new(model, cell);
    let (mut nearest, mut pair) = (f64::INFINITY, String::new());
    for t in trace {
        if let Some(p) = monitor.proximities(model, &t.joints).into_iter().find(|p| !p.resting)
            && p.distance < nearest
        {
            nearest = p.distance;
            pair = describe(&p);
        }
    }
    let tool =
        |t: &TraceSample| model.forward(&t.joints).point_in_world(&model.gripper_centre_in_ra);
    // At rest: the tool within 0.05 mm of where it is for the next 0.1 s (a turning point of
    // an overshoot is not a rest; the encoders' last count is some 0.03 mm at the tool).
    let rest = trace
        .windows(6)
        .find(|w| {
            w[0].time_secs >= after_secs && w.iter().all(|t| (tool(t) - tool(&w[0])).norm() < 5e-5)
        })
        .map(|w| w[0])
        .expect("the arm comes to rest");
    let at = tool(&rest);
    let drift = trace
        .iter()
        .filter(|t| t.time_secs >= rest.time_secs && t.time_secs <= rest.time_secs + 1.0)
        .map(|t| (tool(t) - at).norm())
        .fold(0.0, f64::max);
    assert!(
        trace.last().expect("a trace").time_secs >= rest.time_secs + 1.0,
        "the trace goes on a second after the rest"
    );
    Verdict { nearest, pair, drift, rest_secs: rest.time_secs }
}

/// Asserts the bounds on `verdict` for the stop distance `stop` (metres), and prints it
/// with the worst following error at the tool (metres) where the port lets it be read.
pub fn holds(name: &str, verdict: &Verdict, stop: f64, following: Option<f64>) {
    let following = following.map_or_else(
        || "not read on this port".to_owned(),
        |f| format!("{:.1} mm at the tool", f * 1e3),
    );
    println!(
        "{name}: nearest {:.1} mm ({}), at rest at {:.2} s, drift {:.3} mm in the next second, \
         worst following error {following}",
        verdict.nearest * 1e3,
        verdict.pair,
        verdict.rest_secs,
        verdict.drift * 1e3,
    );
    assert!(
        verdict.nearest >= stop - 1e-3,
        "{name}: {} came {:.1} mm near, within {:.0} mm − 1",
        verdict.pair,
        verdict.nearest * 1e3,
        stop * 1e3
    );
    assert!(verdict.drift <= 1e-4, "{name}: crept {:.3} mm after it stopped", verdict.drift * 1e3);
}
