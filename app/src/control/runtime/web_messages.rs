//! What crosses between the page and the controller's Web Worker: requests go in as JSON text,
//! and the worker answers with [`FromWorker`] messages, also JSON (postMessage carries strings
//! between the two copies of the same wasm module). Kept free of any browser API, so that the
//! round trip is tested natively.

use super::{Event, Request, Snapshot};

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
    /// The latest state, and the events since the last message, in order.
    State {
        /// The snapshot.
        snapshot: Snapshot,
        /// The events.
        events: Vec<Event>,
    },
}

/// A request as the worker reads it.
///
/// # Errors
/// [`serde_json::Error`] for text that is not a request.
pub fn decode_request(text: &str) -> Result<Request, serde_json::Error> {
    serde_json::from_str(text)
}

/// A request as the page sends it.
#[must_use]
pub fn encode_request(request: &Request) -> String {
    // A Request holds only numbers and enums: serialising it cannot fail.
    serde_json::to_string(request).unwrap_or_default()
}

/// A worker message as the page reads it.
///
/// # Errors
/// [`serde_json::Error`] for text that is not a worker message.
pub fn decode(text: &str) -> Result<FromWorker, serde_json::Error> {
    serde_json::from_str(text)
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
    use crate::robot::ArmModel;

    #[test]
    fn requests_and_states_cross_as_json_unchanged() {
        let goal = CoincideGoal {
            point_in_ra: Vector3::new(0.0, 0.0, 0.26),
            target: Point3::new(1.3, 0.2, 1.1),
            rotation: UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3),
            speed_fraction: 0.5,
        };
        let requests = [
            Request::Stop,
            Request::Stick { stick: 2, sample: StickSample { axes: [0.25, -1.0, 0.0] } },
            Request::SetTool { point_in_ra: Vector3::new(0.0, 0.0, 0.26) },
            Request::Motion { id: 7, motion: Motion::Coincide(goal) },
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
        let m = FromWorker::State { snapshot, events: vec![Event::Done(3), Event::Started(4)] };
        assert_eq!(decode(&encode(&m)).unwrap(), m);
        assert!(decode("{\"nonsense\": 1}").is_err());
    }
}
