//! What crosses between the page and the controller's Web Worker: [`ToWorker`] messages go in as
//! JSON text (a stop, posted at once; the sticks' latest values, at most one message a frame; the
//! queued requests), and the worker answers with [`FromWorker`] messages, also JSON (postMessage
//! carries strings between the page and the worker). A message with a number that is not finite
//! is refused on either side. Kept free of any browser API, so that the round trip is tested
//! natively.

use super::{Event, Request, Snapshot, StickSlots, TraceSample};
use crate::cell::CellModel;

/// A message from the page to the worker.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
// Made, serialised and dropped at once.
#[allow(clippy::large_enum_variant)]
pub enum ToWorker {
    /// Take the protective stop of this number.
    Stop {
        /// The stop's number.
        seq: u64,
    },
    /// The sticks' latest values.
    Sticks(StickSlots),
    /// A request, in order.
    Request(Request),
    /// The work cell (the newest replaces the last).
    Cell(CellModel),
}

/// Why a message was refused.
#[derive(Debug, thiserror::Error)]
pub enum MessageError {
    /// Not JSON of the right shape.
    #[error("{0}")]
    Json(#[from] serde_json::Error),
    /// A number in it is not finite.
    #[error("a number in the message is not finite")]
    NotFinite,
    /// A work cell that is not valid.
    #[error(
        "the work cell is not valid: the floor must be OB00, every number finite, each obstacle numbered once, one held at most, {} obstacles at most",
        crate::cell::model::MAX_OBSTACLES
    )]
    InvalidCell,
    /// A name that is not one to show an operator (blank, too long, a control character).
    #[error(
        "a name in the message is not one to show (blank, over 200 characters, or with a control character)"
    )]
    UnfitName,
}

/// Whether every number of a snapshot is finite (what the page shows and the session reads).
#[must_use]
pub fn snapshot_is_finite(s: &Snapshot) -> bool {
    let joints = s.joints.iter().chain(s.joints_reference.iter()).chain(s.joint_rates.iter());
    let points = s.wrist.coords.iter().chain(s.tool.coords.iter()).chain(s.tool_in_ra.iter());
    joints.chain(points).chain(s.rotation.coords.iter()).all(|v| v.is_finite())
        && s.time_secs.is_finite()
        && s.tool_speed_m_s.is_finite()
}

/// Whether every number of a trace sample is finite.
#[must_use]
pub fn trace_is_finite(t: &TraceSample) -> bool {
    t.time_secs.is_finite()
        && t.joints.iter().chain(t.tool.coords.iter()).all(|v| v.is_finite())
        && t.rotation.coords.iter().all(|v| v.is_finite())
}

/// A message from the worker to the page.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
// Made, serialised and dropped at once: boxing the snapshot would only add an allocation.
#[allow(clippy::large_enum_variant)]
pub enum FromWorker {
    /// The worker started; `scope` is the name of its global scope's type (what a test checks
    /// to know the loop runs in a dedicated worker, not on the page).
    Hello {
        /// e.g. `DedicatedWorkerGlobalScope`.
        scope: String,
    },
    /// The controller's code panicked (the worker's wasm then traps): what it said.
    Panicked {
        /// The panic's message and place.
        message: String,
    },
    /// The latest state, and the events and the trace samples since the last message, in
    /// order.
    State {
        /// The snapshot.
        snapshot: Snapshot,
        /// The events.
        events: Vec<Event>,
        /// The encoder trace of the strategy ticks run since the last message.
        #[serde(default)]
        trace: Vec<TraceSample>,
    },
}

/// A message as the worker reads it (a motion's own numbers are checked by its admission).
///
/// # Errors
/// [`MessageError`] for text that is not a message, or stick values that are not finite.
pub fn decode_request(text: &str) -> Result<ToWorker, MessageError> {
    let message: ToWorker = serde_json::from_str(text)?;
    check_request(&message)?;
    Ok(message)
}

/// The checks of a message for the controller that JSON alone does not make: finite sticks, a
/// valid cell (wherever the message came from: the page, a remote console).
///
/// # Errors
/// [`MessageError::NotFinite`] for stick values or a tool that are not finite;
/// [`MessageError::InvalidCell`] for a cell that is not valid.
pub fn check_request(message: &ToWorker) -> Result<(), MessageError> {
    if let ToWorker::Sticks(slots) = message
        && !slots.samples.iter().flat_map(|s| s.axes).all(f64::is_finite)
    {
        return Err(MessageError::NotFinite);
    }
    if let ToWorker::Cell(cell) = message
        && !cell.is_valid()
    {
        return Err(MessageError::InvalidCell);
    }
    if let ToWorker::Request(Request::SetTool { point_in_ra }) = message
        && !point_in_ra.iter().all(|v| v.is_finite())
    {
        return Err(MessageError::NotFinite);
    }
    Ok(())
}

/// A message as the page sends it.
#[must_use]
pub fn encode_request(message: &ToWorker) -> String {
    // Numbers and enums only: serialising cannot fail.
    serde_json::to_string(message).unwrap_or_default()
}

/// A worker message as the page reads it.
///
/// # Errors
/// [`MessageError`] for text that is not a worker message, or a snapshot or a trace sample with
/// a number that is not finite.
pub fn decode(text: &str) -> Result<FromWorker, MessageError> {
    let message: FromWorker = serde_json::from_str(text)?;
    if let FromWorker::State { snapshot, trace, .. } = &message
        && !(snapshot_is_finite(snapshot) && trace.iter().all(trace_is_finite))
    {
        return Err(MessageError::NotFinite);
    }
    Ok(message)
}

/// A worker message as the worker sends it.
#[must_use]
pub fn encode(message: &FromWorker) -> String {
    serde_json::to_string(message).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use nalgebra::{Point3, UnitQuaternion, Vector3};

    use super::*;
    use crate::control::execution::SimulatedArm;
    use crate::control::runtime::{Controller, ControllerConfig, Fault, Motion};
    use crate::control::sticks::StickSample;
    use crate::control::strategy::CoincideGoal;
    use crate::robot::{ArmModel, Joints};

    fn model_home() -> Joints {
        ArmModel::rv80().unwrap().home
    }

    #[test]
    fn requests_and_states_cross_as_json_unchanged() {
        let goal = CoincideGoal {
            point_in_ra: Vector3::new(0.0, 0.0, 0.26),
            target: Point3::new(1.3, 0.2, 1.1),
            rotation: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
            speed_fraction: 0.5,
        };
        let mut slots = StickSlots::default();
        slots.write(2, StickSample { axes: [0.25, -1.0, 0.0] });
        let requests = [
            ToWorker::Stop { seq: 3 },
            ToWorker::Sticks(slots),
            ToWorker::Request(Request::SetTool { point_in_ra: Vector3::new(0.0, 0.0, 0.26) }),
            ToWorker::Request(Request::Motion { id: 7, motion: Motion::Coincide(goal) }),
            ToWorker::Request(Request::Resume { epoch: 3 }),
        ];
        for r in requests {
            assert_eq!(decode_request(&encode_request(&r)).unwrap(), r);
        }
        let model = ArmModel::rv80().unwrap();
        let arm = SimulatedArm::new(&model, model.home);
        let controller = Controller::new(model, ControllerConfig::default(), arm).unwrap();
        let mut snapshot = controller.snapshot();
        snapshot.tick = 1234;
        snapshot.fault = Some(Fault::WorkerGone);
        let sample = TraceSample {
            time_secs: 1.25,
            joints: model_home(),
            tool: Point3::new(1.08, 0.0, 1.46),
            rotation: UnitQuaternion::from_euler_angles(0.0, 0.5, 0.0),
        };
        let m = FromWorker::State {
            snapshot,
            events: vec![Event::Done(3), Event::Started(4)],
            trace: vec![sample, sample],
        };
        assert_eq!(decode(&encode(&m)).unwrap(), m);
        assert!(decode("{\"nonsense\": 1}").is_err());
    }

    #[test]
    fn non_finite_numbers_are_refused_on_both_sides() {
        // JSON has no NaN: serde_json writes it as null, and a huge exponent overflows to
        // infinity; neither may pass.
        let mut slots = StickSlots::default();
        slots.write(0, StickSample { axes: [0.5, 0.0, 0.0] });
        let text = encode_request(&ToWorker::Sticks(slots));
        assert!(decode_request(&text).is_ok());
        assert!(decode_request(&text.replace("0.5", "1e400")).is_err());
        assert!(decode_request(&text.replace("0.5", "null")).is_err());
        let model = ArmModel::rv80().unwrap();
        let arm = SimulatedArm::new(&model, model.home);
        let controller = Controller::new(model, ControllerConfig::default(), arm).unwrap();
        let mut snapshot = controller.snapshot();
        snapshot.tool_speed_m_s = 0.125;
        let state = |snapshot, trace| FromWorker::State { snapshot, events: vec![], trace };
        let text = encode(&state(snapshot, vec![]));
        assert!(decode(&text).is_ok());
        assert!(decode(&text.replace("0.125", "1e999")).is_err());
        let mut sample = TraceSample {
            time_secs: 0.5,
            joints: model_home(),
            tool: Point3::new(1.08, 0.0, 1.46),
            rotation: UnitQuaternion::identity(),
        };
        assert!(decode(&encode(&state(snapshot, vec![sample]))).is_ok());
        sample.tool.z = f64::INFINITY;
        assert!(decode(&encode(&state(snapshot, vec![sample]))).is_err(), "a trace sample too");
        snapshot.joints[2] = f64::NAN;
        assert!(decode(&encode(&state(snapshot, vec![]))).is_err());
    }
}
