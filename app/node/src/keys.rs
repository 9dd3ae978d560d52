//! The key expressions of one cell, all under `teleassist/<cell>/`: the node puts its state,
//! the memory of space, the operator's lines and each console's refusals under `node/`, and
//! answers for the memory there; each console puts its messages on
//! `console/<user>/request`, where `<user>` is the name it authenticated with. The node reads
//! who sent a message from that key, and Zenoh's access control lets a user put on its own key
//! alone (README, "Two machines"), so that the key is an identity a console cannot forge.

use crate::wire::ConsoleId;

/// The prefix of every key.
pub const ROOT: &str = "teleassist";

/// A cell or user name that cannot be a chunk of a key expression.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} {name:?} is not a name: 1 to 64 letters, digits, '-' or '_' (it becomes part of the network's keys)"
)]
pub struct NameError {
    what: &'static str,
    name: String,
}

fn check(what: &'static str, name: &str) -> Result<(), NameError> {
    let ok = (1..=64).contains(&name.len())
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if ok { Ok(()) } else { Err(NameError { what, name: name.to_owned() }) }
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

    /// The node's answers to one console.
    #[must_use]
    pub fn reply(&self, console: &ConsoleId) -> String {
        format!("{ROOT}/{}/node/reply/{}", self.cell, console.0)
    }

    /// Where console `console` puts its messages.
    #[must_use]
    pub fn request(&self, console: &ConsoleId) -> String {
        format!("{ROOT}/{}/console/{}/request", self.cell, console.0)
    }

    /// What the node subscribes to: every console's requests.
    #[must_use]
    pub fn requests(&self) -> String {
        format!("{ROOT}/{}/console/*/request", self.cell)
    }

    /// The console a request came from, read from the key it was put on.
    #[must_use]
    pub fn console_of(&self, key: &str) -> Option<ConsoleId> {
        let rest = key.strip_prefix(ROOT)?.strip_prefix('/')?.strip_prefix(self.cell.as_str())?;
        let user = rest.strip_prefix("/console/")?.strip_suffix("/request")?;
        check("the user name", user).ok()?;
        Some(ConsoleId(user.to_owned()))
    }
}

/// A console's identity, checked as a key chunk.
///
/// # Errors
/// [`NameError`] for a name that cannot be part of a key.
pub fn console_id(user: &str) -> Result<ConsoleId, NameError> {
    check("the user name", user)?;
    Ok(ConsoleId(user.to_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_request_key_names_its_console_and_nothing_else_does() {
        let keys = CellKeys::new("rv80-a").unwrap();
        let alice = console_id("alice").unwrap();
        assert_eq!(keys.request(&alice), "teleassist/rv80-a/console/alice/request");
        assert_eq!(keys.console_of(&keys.request(&alice)), Some(alice));
        for key in [
            "teleassist/rv80-b/console/alice/request",
            "teleassist/rv80-a/console/al/ice/request",
            "teleassist/rv80-a/console//request",
            "teleassist/rv80-a/node/state",
        ] {
            assert_eq!(keys.console_of(key), None, "{key}");
        }
        assert!(CellKeys::new("a/b").is_err());
        assert!(console_id("*").is_err());
        assert!(console_id("").is_err());
    }
}
