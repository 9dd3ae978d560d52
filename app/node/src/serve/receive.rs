//! One console's message in the node's loop: refused unread when larger than its sender may
//! send, a memory of space sent to be read apart (the holder's alone), anything else through the
//! node's rules; the refusals and the operator's lines handed to the sending thread.

use std::time::Instant;

use super::Served;
use super::mailroom::Mail;
use super::outbox::Outgoing;
use crate::wire::{ConsoleId, FromNode, encode_from_node};

impl Served {
    /// One console's message.
    pub(super) fn receive(
        &mut self,
        console: &ConsoleId,
        mail: Mail,
        dated: &mut impl FnMut(Instant) -> f64,
    ) {
        let (came, text) = match mail {
            Mail::TooLarge { came, bytes } => {
                self.note_heard(console, came);
                let came = dated(came);
                let reason = if self.node.lease().holds(console) {
                    format!("a message of {bytes} bytes is not read")
                } else {
                    crate::node::observers_message_unread(bytes)
                };
                self.node.heard_from(console, came);
                return self.reply(&FromNode::Refused {
                    console: console.clone(),
                    reason,
                    motion: None,
                });
            }
            Mail::Text { came, bytes } => {
                self.note_heard(console, came);
                (dated(came), String::from_utf8(bytes))
            }
        };
        let Ok(text) = text else {
            let reason = "the node could not read the message: not UTF-8 text".to_owned();
            self.node.heard_from(console, came);
            return self.reply(&FromNode::Refused {
                console: console.clone(),
                reason,
                motion: None,
            });
        };
        if text.starts_with("{\"Memory\"") && text.len() <= self.node.max_bytes(console) {
            // Every memory is read apart, in order, so that the loop goes on watching
            // meanwhile; only the holder's, and only while it holds control.
            self.node.heard_from(console, came);
            let generation = self.node.lease().state().generation;
            let refusal = if !self.node.lease().holds(console) {
                Some(crate::node::OBSERVERS_KEEP_NOTHING)
            } else if self.memory_check.try_send((console.clone(), generation, text)).is_err() {
                Some("the node is still reading the memories sent before: send it again")
            } else {
                None
            };
            if let Some(reason) = refusal {
                let refused = FromNode::Refused {
                    console: console.clone(),
                    reason: reason.to_owned(),
                    motion: None,
                };
                self.reply(&refused);
            }
            return;
        }
        match self.node.receive(console, &text, came) {
            Some(refused @ FromNode::Refused { .. }) => self.reply(&refused),
            Some(lines @ FromNode::Lines { .. }) => self.outbox.send(Outgoing::Put {
                key: self.keys.lines(),
                payload: encode_from_node(&lines).into(),
                bulk: false,
            }),
            _ => {}
        }
    }

    /// The memories read apart: kept if their console held control when it sent them and holds
    /// it still.
    pub(super) fn take_checked_memories(&mut self) {
        while let Ok((console, generation, checked)) = self.memory_checked.try_recv() {
            let refused = match checked {
                Ok(json) => self.node.keep_checked_memory(&console, generation, json),
                Err(reason) => {
                    Some(FromNode::Refused { console: console.clone(), reason, motion: None })
                }
            };
            if let Some(refused) = refused {
                self.reply(&refused);
            }
        }
    }

    /// An answer to one console, from the sending thread.
    pub(super) fn reply(&self, reply: &FromNode) {
        let FromNode::Refused { console, .. } = reply else { return };
        let key = self.keys.reply(console);
        let payload = encode_from_node(reply).into();
        self.outbox.send(Outgoing::Put { key, payload, bulk: false });
    }
}
