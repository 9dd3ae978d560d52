//! The console's two threads beside its loop: the link thread beats (while the console's loop
//! runs), measures the round trip and asks for the node's memory and cell when it has newer
//! ones; the bulk thread sends the memory and the lines, so that a congested link blocks it and
//! never the console.

use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use zenoh::Wait as _;
use zenoh::qos::{CongestionControl, Priority};

use super::{ALIVE_SECS, HEARTBEAT_SECS, MEMORY_RETRY, PING_SECS, Shared};
use crate::wire::{LeaseAsk, ToNode, encode_to_node};

/// Sends what waits in the outbox: the lines in order, then the newest memory.
pub(super) fn bulk_loop(shared: &Arc<Shared>) {
    loop {
        let (lines, memory) = {
            let mut out = shared.outbox();
            out.sending = false;
            while out.memory.is_none() && out.lines.is_empty() {
                if !shared.running.load(Ordering::Relaxed) {
                    return;
                }
                shared.outbox_ready.notify_all();
                out = shared
                    .outbox_ready
                    .wait_timeout(out, Duration::from_millis(100))
                    .map_or_else(|e| e.into_inner().0, |(g, _)| g);
            }
            out.sending = true;
            (out.lines.drain(..).collect::<Vec<_>>(), out.memory.take())
        };
        for l in lines {
            let _ = shared.put_bulk(&ToNode::Lines(l));
        }
        if let Some(json) = memory {
            let _ = shared.put_bulk(&ToNode::Memory(json));
        }
    }
}

/// Beats, measures the round trip, fetches a newer memory.
pub(super) fn link_loop(shared: &Arc<Shared>) {
    let mut last_ping: Option<Instant> = None;
    let mut memory_asked: Option<(u64, Instant)> = None;
    let mut cell_asked: Option<(u64, Instant)> = None;
    while shared.running.load(Ordering::Relaxed) {
        let alive = shared.alive.lock().is_ok_and(|t| t.elapsed().as_secs_f64() < ALIVE_SECS);
        if alive {
            let _ = shared.put_droppable(&ToNode::Heartbeat);
        }
        // Control held on a node this console is refused (it restarted on another arm) goes
        // back at once, not by the node's watch stopping the arm.
        if std::mem::take(&mut shared.inbox().hand_back_due) {
            let _ = shared.urgent.put(encode_to_node(&ToNode::Lease(LeaseAsk::HandBack))).wait();
        }
        if last_ping.is_none_or(|t| t.elapsed().as_secs_f64() >= PING_SECS) {
            let sent = Instant::now();
            last_ping = Some(sent);
            let answer = Arc::clone(shared);
            let _ = shared
                .session
                .get(shared.keys.ping())
                .timeout(Duration::from_secs_f64(PING_SECS))
                // Never waits behind a large memory on a slow link: the heartbeats would.
                .congestion_control(CongestionControl::Drop)
                .priority(Priority::InteractiveHigh)
                .callback(move |_reply| {
                    let took = sent.elapsed();
                    answer.inbox().round_trip = Some(took);
                    let us = u64::try_from(took.as_micros()).unwrap_or(u64::MAX);
                    answer.node_heard.round_trip_us.store(us, Ordering::SeqCst);
                })
                .wait();
        }
        let (wanted, have, cell_wanted, cell_have) = {
            let inbox = shared.inbox();
            let cell_have = inbox.cell.as_ref().map_or(0, |(v, _)| *v);
            (inbox.node_memory_version, inbox.memory_have, inbox.node_cell_version, cell_have)
        };
        // Asked again if the answer was lost.
        let asked = memory_asked.is_some_and(|(v, t)| v == wanted && t.elapsed() < MEMORY_RETRY);
        if wanted > have && !asked {
            memory_asked = Some((wanted, Instant::now()));
            ask(shared, shared.keys.memory());
        }
        let asked = cell_asked.is_some_and(|(v, t)| v == cell_wanted && t.elapsed() < MEMORY_RETRY);
        if cell_wanted > cell_have && !asked {
            cell_asked = Some((cell_wanted, Instant::now()));
            ask(shared, shared.keys.cell_in_force());
        }
        std::thread::sleep(Duration::from_secs_f64(HEARTBEAT_SECS));
    }
}

/// Asks the node for what it keeps under `key` (the memory, the cell); the answer is read as any
/// message from the node.
fn ask(shared: &Arc<Shared>, key: String) {
    let answer = Arc::clone(shared);
    let _ = shared
        .session
        .get(key)
        .congestion_control(CongestionControl::Drop)
        .priority(Priority::InteractiveHigh)
        .callback(move |reply| {
            if let Ok(sample) = reply.result() {
                answer.receive(sample);
            }
        })
        .wait();
}
