//! The `arm` of a memory file (from version 3): the arm the memory was made with, its name and
//! the hash of its geometry in sixteen hexadecimal digits ([`ArmIdentity`]), so that a session
//! on another arm warns before its points are used.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{FileError, line_of};
use crate::robot::ArmIdentity;

/// What a valid `arm` is, for the refusal.
const RULE: &str = "the arm must have a name fit to show (up to 200 characters, no \
                               control character) and its geometry's hash in 16 hexadecimal \
                               digits (from version 3)";

/// The arm as the file writes it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ArmForm {
    name: String,
    geometry: String,
}

impl From<&ArmIdentity> for ArmForm {
    fn from(arm: &ArmIdentity) -> Self {
        Self { name: arm.name.clone(), geometry: format!("{:016x}", arm.geometry) }
    }
}

impl ArmForm {
    /// The arm, if valid in a file of `version`.
    pub(super) fn identity(&self, version: u32) -> Option<ArmIdentity> {
        let digits =
            self.geometry.len() == 16 && self.geometry.chars().all(|c| c.is_ascii_hexdigit());
        let geometry = u64::from_str_radix(&self.geometry, 16).ok().filter(|_| digits)?;
        (version >= 3 && ArmIdentity::fit_name(&self.name))
            .then(|| ArmIdentity { name: self.name.clone(), geometry })
    }
}

/// The arm a file of `version` (`text`, from `path`) says its memory was made with, if it says.
///
/// # Errors
/// [`FileError::Invalid`] at the arm's line for one that is not valid.
pub(super) fn made_on(
    arm: Option<&ArmForm>,
    version: u32,
    text: &str,
    path: Option<&Path>,
) -> Result<Option<ArmIdentity>, FileError> {
    let Some(arm) = arm else { return Ok(None) };
    arm.identity(version).map(Some).ok_or_else(|| FileError::Invalid {
        path: path.map(Path::to_path_buf),
        line: line_of(text, "\"arm\": {").unwrap_or(0),
        reason: RULE.to_owned(),
    })
}
