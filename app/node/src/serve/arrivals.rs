//! How a console's message reaches the node's loop: the transport's callback dates it, takes a
//! STOP at once (never behind the loop), and queues the rest; the memories are read apart, in
//! the order they came, by a thread of their own.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::time::Instant;

use zenoh::sample::Sample;

use super::ServeError;
use crate::wire::ConsoleId;

/// How many memories may wait to be read.
const MEMORIES_WAITING: usize = 4;

/// A memory to read: from whom, the lease's generation when it came, the message.
pub(super) type MemoryJob = (ConsoleId, u64, String);

/// The thread that reads the memories apart from the loop, in the order they came.
#[allow(clippy::type_complexity)] // a pair of channels, named at their use
pub(super) fn memory_checker()
-> Result<(SyncSender<MemoryJob>, Receiver<(ConsoleId, u64, Result<String, String>)>), ServeError> {
    let (check, to_check) = sync_channel::<MemoryJob>(MEMORIES_WAITING);
    let (checked, results) = sync_channel(MEMORIES_WAITING);
    std::thread::Builder::new()
        .name("teleassist-memory-check".to_owned())
        .spawn(move || {
            for (console, generation, text) in to_check {
                let result = match crate::wire::decode_to_node(&text) {
                    Ok(crate::ToNode::Memory(json)) => {
                        crate::node::check_memory(&json).map(|()| json)
                    }
                    Ok(_) => Err("the node could not read the message".to_owned()),
                    Err(e) => Err(format!("the node could not read the message: {e}")),
                };
                if checked.send((console, generation, result)).is_err() {
                    return;
                }
            }
        })
        .map_err(|e| ServeError::Zenoh(format!("the memory checker: {e}")))?;
    Ok((check, results))
}

/// A console's message as the transport's callback hands it to the loop.
pub(super) struct Arrival {
    pub(super) came: Instant,
    pub(super) sample: Sample,
    /// It was a STOP, and the callback took it.
    pub(super) stop_taken: bool,
}

/// Whether a console's message is a STOP (a short message: the longer ones are not read here).
pub(super) fn is_stop(sample: &Sample) -> bool {
    let payload = sample.payload();
    payload.len() <= 128 && payload.try_to_string().is_ok_and(|text| is_stop_text(&text))
}

/// Whether `text` is a console's STOP, as the wire writes it.
fn is_stop_text(text: &str) -> bool {
    matches!(
        crate::wire::decode_to_node(text),
        Ok(crate::ToNode::Controller(
            teleassist_core::control::runtime::web_messages::ToWorker::Stop { .. }
        ))
    )
}

#[cfg(test)]
mod tests {
    use teleassist_core::control::runtime::web_messages::ToWorker;

    use super::is_stop_text;
    use crate::wire::encode_to_node;
    use crate::{LeaseAsk, ToNode};

    #[test]
    fn a_stop_is_told_from_every_other_message() {
        let stop = encode_to_node(&ToNode::Controller(ToWorker::Stop { seq: 3 }));
        assert!(stop.len() <= 128, "short enough to be read in the callback: {stop}");
        assert!(is_stop_text(&stop));
        for other in
            [ToNode::Heartbeat, ToNode::Lease(LeaseAsk::Take), ToNode::Lines(vec!["STOP".into()])]
        {
            assert!(!is_stop_text(&encode_to_node(&other)));
        }
        assert!(!is_stop_text("{\"Controller\":{\"Stop\":{\"seq\":\"x\"}}}"));
    }
}
