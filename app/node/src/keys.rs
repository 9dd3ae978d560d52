//! The key expressions of one cell, all under `teleassist/<cell>/`: the node puts its state,
//! the memory of space, its cell, the operator's lines and each console's refusals under
//! `node/`, and answers for the memory and the cell there; each console session puts its
//! requests on `console/<user>/<session>/request` and its STOP on
//! `console/<user>/<session>/stop`, where `<user>` is the name it authenticated with and
//! `<session>` its own Zenoh session. The node reads who sent a message from that key, and
//! Zenoh's access control lets a user put on its own keys alone — the requests only for the
//! operators, the STOP for every known user (`teleassist cell-keys` writes those rules) — so
//! that the key is an identity a console cannot forge. Two sessions of one user are two
//! consoles.

use crate::wire::ConsoleId;

/// The prefix of every key.
pub const ROOT: &str = "teleassist";

/// A cell, user or session name that cannot be a chunk of a key expression.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} {name:?} is not a name: 1 to 64 letters, digits, '-' or '_' (it becomes part of the network's keys)"
)]
pub struct NameError {
    what: &'static str,
    name: String,
}

fn check(what: &'static str, name: &str) -> Result<(), NameError> {
    if is_name(name) { Ok(()) } else { Err(NameError { what, name: name.to_owned() }) }
}

/// Whether `name` may be a chunk of a key: 1 to 64 ASCII letters, digits, '-' or '_'.
#[must_use]
pub fn is_name(name: &str) -> bool {
    (1..=64).contains(&name.len())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
}

/// What a console put on the node's side: its requests, or its STOP.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Channel {
    /// `…/request`: the lease, the heartbeat, the controller's requests, the memory, the lines.
    Request,
    /// `…/stop`: a STOP, whoever puts it.
    Stop,
}

impl Channel {
    fn suffix(self) -> &'static str {
        match self {
            Self::Request => "request",
            Self::Stop => "stop",
        }
    }
}

/// The keys of one cell.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CellKeys {
    cell: String,
}

impl CellKeys {
    /// The keys of the cell `cell`.
    ///
    /// # Errors
    /// [`NameError`] for a name that cannot be part of a key.
    pub fn new(cell: &str) -> Result<Self, NameError> {
        check("the cell name", cell)?;
        Ok(Self { cell: cell.to_owned() })
    }

    /// The cell's name.
    #[must_use]
    pub fn cell(&self) -> &str {
        &self.cell
    }

    /// The node's state, at its state rate.
    #[must_use]
    pub fn state(&self) -> String {
        format!("{ROOT}/{}/node/state", self.cell)
    }

    /// The memory of space the node keeps (put when it changes, and answered when asked).
    #[must_use]
    pub fn memory(&self) -> String {
        format!("{ROOT}/{}/node/memory", self.cell)
    }

    /// The work cell the node guards (put when it changes, and answered when asked).
    #[must_use]
    pub fn cell_in_force(&self) -> String {
        format!("{ROOT}/{}/node/cell", self.cell)
    }

    /// Answered at once, for a console to measure the round trip.
    #[must_use]
    pub fn ping(&self) -> String {
        format!("{ROOT}/{}/node/ping", self.cell)
    }

    /// The operator's console lines, relayed.
    #[must_use]
    pub fn lines(&self) -> String {
        format!("{ROOT}/{}/node/lines", self.cell)
    }

    /// The node's answers to one console session.
    #[must_use]
    pub fn reply(&self, console: &ConsoleId) -> String {
        format!("{ROOT}/{}/node/reply/{}/{}", self.cell, console.user, console.session)
    }

    /// Where console session `console` puts what goes on `channel`.
    #[must_use]
    pub fn console(&self, console: &ConsoleId, channel: Channel) -> String {
        let suffix = channel.suffix();
        format!("{ROOT}/{}/console/{}/{}/{suffix}", self.cell, console.user, console.session)
    }

    /// What the node subscribes to on `channel`: every console session's.
    #[must_use]
    pub fn every_console(&self, channel: Channel) -> String {
        format!("{ROOT}/{}/console/*/*/{}", self.cell, channel.suffix())
    }

    /// The keys on `channel` of every session of `user` (what access control grants a user).
    #[must_use]
    pub fn user_sessions(&self, user: &str, channel: Channel) -> String {
        format!("{ROOT}/{}/console/{user}/*/{}", self.cell, channel.suffix())
    }

    /// The console session a message came from and what it put it on, read from its key
    /// alone (nothing of the payload is read for it).
    #[must_use]
    pub fn console_of(&self, key: &str) -> Option<(ConsoleId, Channel)> {
        let rest = key.strip_prefix(ROOT)?.strip_prefix('/')?.strip_prefix(self.cell.as_str())?;
        let rest = rest.strip_prefix("/console/")?;
        let mut chunks = rest.split('/');
        let (user, session, last) = (chunks.next()?, chunks.next()?, chunks.next()?);
        if chunks.next().is_some() || !is_name(user) || !is_name(session) {
            return None;
        }
        let channel = match last {
            "request" => Channel::Request,
            "stop" => Channel::Stop,
            _ => return None,
        };
        Some((ConsoleId { user: user.to_owned(), session: session.to_owned() }, channel))
    }
}

/// A console session's identity, checked as key chunks.
///
/// # Errors
/// [`NameError`] for a name that cannot be part of a key.
pub fn console_id(user: &str, session: &str) -> Result<ConsoleId, NameError> {
    check("the user name", user)?;
    check("the session name", session)?;
    Ok(ConsoleId { user: user.to_owned(), session: session.to_owned() })
}

/// A user name, checked as a key chunk.
///
/// # Errors
/// [`NameError`] for a name that cannot be part of a key.
pub fn user_name(user: &str) -> Result<String, NameError> {
    check("the user name", user)?;
    Ok(user.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_console_key_names_its_session_and_channel_and_nothing_else_does() {
        let keys = CellKeys::new("rv80-a").unwrap();
        let alice = console_id("alice", "s1").unwrap();
        let request = keys.console(&alice, Channel::Request);
        assert_eq!(request, "teleassist/rv80-a/console/alice/s1/request");
        assert_eq!(keys.console_of(&request), Some((alice.clone(), Channel::Request)));
        let stop = keys.console(&alice, Channel::Stop);
        assert_eq!(keys.console_of(&stop), Some((alice, Channel::Stop)));
        for key in [
            "teleassist/rv80-b/console/alice/s1/request",
            "teleassist/rv80-a/console/alice/request",
            "teleassist/rv80-a/console/al/ice/s1/request",
            "teleassist/rv80-a/console//s1/request",
            "teleassist/rv80-a/console/alice/s1/other",
            "teleassist/rv80-a/console/alice/*/stop",
            "teleassist/rv80-a/node/state",
        ] {
            assert_eq!(keys.console_of(key), None, "{key}");
        }
        assert_eq!(
            keys.user_sessions("bob", Channel::Stop),
            "teleassist/rv80-a/console/bob/*/stop"
        );
        assert!(CellKeys::new("a/b").is_err());
        assert!(console_id("*", "s").is_err());
        assert!(console_id("alice", "").is_err());
    }
}
