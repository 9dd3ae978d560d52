//! The memory of space kept between runs, in eframe's storage (a file in the user's data folder
//! on the desktop, the browser's local storage on the page). Nothing stored is ever lost: the
//! autosave writes only what it has read back equal to the memory, and a stored memory that
//! cannot be read at start is kept aside, under a key of its own (and, on the desktop, in a file
//! beside eframe's), before anything is written over it; the operator is told where.

use crate::memory::{SpaceMemory, file};
use crate::robot::{ArmIdentity, ArmModel};

/// The storage key of the memory of space of the shipped arm.
pub const MEMORY_KEY: &str = "teleassist-memory";

/// The storage key of `model`'s memory: [`MEMORY_KEY`] for the shipped arm, else one of its own
/// after the arm's name (letters, digits, `-` and `_` kept) and a hash of its geometry (two arms
/// of one name are two arms), so that a session on another arm never writes over the RV80's
/// memory, nor the RV80's over it.
#[must_use]
pub fn memory_key(model: &ArmModel) -> String {
    if model.is_shipped() {
        return MEMORY_KEY.to_owned();
    }
    let name = key_name(model);
    // The geometry's hash, as consoles and memory files name the arm (not the shapes: a change
    // in how they are read keeps the memory where it was).
    let hash = ArmIdentity::of(model).geometry;
    format!("{MEMORY_KEY}:arm:{name}:{hash:016x}")
}

/// The key an arm's memory was kept under before its key came from its identity (the hash of
/// the text its self-collision matrix is keyed by, its shapes the generated ones); `None` for
/// the shipped arm, whose key never changed. Read when the new key holds nothing: nothing stored
/// is lost.
#[must_use]
pub fn earlier_memory_key(model: &ArmModel) -> Option<String> {
    if model.is_shipped() {
        return None;
    }
    let name = key_name(model);
    let mut generated = model.clone();
    generated.collision = None;
    let hash = crate::robot::fnv1a(&crate::cell::proximity::fingerprint(&generated));
    Some(format!("{MEMORY_KEY}:arm:{name}:{hash:016x}"))
}

/// The arm's name as a storage key's part.
fn key_name(model: &ArmModel) -> String {
    model
        .name
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' })
        .collect()
}

/// What the start found in the storage.
pub enum Stored {
    /// Nothing: a first start.
    Nothing,
    /// The memory of the last session (boxed: it is large beside the other two).
    Memory(Box<SpaceMemory>),
    /// Text that is not a memory: kept aside, with why.
    Unreadable {
        /// The text as it was stored.
        text: String,
        /// Why it could not be read.
        why: String,
    },
}

/// Reads the memory stored under `key`.
#[must_use]
pub fn read(storage: Option<&dyn eframe::Storage>, key: &str) -> Stored {
    match storage.and_then(|s| s.get_string(key)) {
        None => Stored::Nothing,
        Some(text) => match file::from_json(&text, None) {
            Ok(m) => Stored::Memory(Box::new(m)),
            Err(e) => Stored::Unreadable { text, why: e.to_string() },
        },
    }
}

/// Where an unreadable memory is kept aside on the desktop: a file beside eframe's storage.
#[must_use]
pub fn aside_path() -> Option<std::path::PathBuf> {
    #[cfg(not(target_arch = "wasm32"))]
    {
        let secs = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs());
        eframe::storage_dir("teleassist")
            .map(|dir| dir.join(format!("memory-unreadable-{secs}.json")))
    }
    #[cfg(target_arch = "wasm32")]
    {
        None
    }
}

/// Keeps an unreadable memory stored under `key` aside: in a file where there is one, and under
/// the key with `-unreadable` after it (`teleassist-memory-unreadable` for the shipped arm's). Returns
/// where, for the operator.
pub fn keep_aside(storage: &mut dyn eframe::Storage, key: &str, text: &str) -> String {
    let aside = format!("{key}-unreadable");
    storage.set_string(&aside, text.to_owned());
    let mut at = format!("the storage key {aside}");
    if let Some(path) = aside_path() {
        let written = path.parent().is_some_and(|d| std::fs::create_dir_all(d).is_ok())
            && std::fs::write(&path, text).is_ok();
        if written {
            at = format!("{} and {at}", path.display());
        }
    }
    at
}

/// The memory as the autosave writes it, if it reads back equal; else why not.
///
/// # Errors
/// A text for the operator when the memory would not read back.
pub fn checked_text(memory: &SpaceMemory) -> Result<String, String> {
    let text = file::to_json(memory);
    match file::from_json(&text, None) {
        Ok(back) if back == *memory => Ok(text),
        Ok(_) => Err("it reads back different".to_owned()),
        Err(e) => Err(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_memory_reads_back_before_it_is_written() {
        let mut memory = SpaceMemory::new(nalgebra::Vector3::new(0.0, 0.0, 260.0));
        memory.ma.add(nalgebra::Vector3::new(1.0, 2.0, 3.0)).unwrap();
        let text = checked_text(&memory).unwrap();
        assert!(matches!(file::from_json(&text, None), Ok(m) if m == memory));
        // A number the file cannot hold: the autosave must not write it.
        memory.speed_percent = f64::NAN;
        assert!(checked_text(&memory).is_err());
    }
}
