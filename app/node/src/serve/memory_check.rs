//! The memories of space a console sends are read apart from the node's loop, in the order
//! they came, by a thread of their own: a memory of megabytes takes a while to read, and the
//! loop goes on watching meanwhile.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};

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
