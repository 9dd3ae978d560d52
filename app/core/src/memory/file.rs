//! The memory of space on disk: a readable JSON file with a format name and a version. Saving is
//! atomic (a temporary file beside the target, fsync, rename, fsync of the folder): a crash
//! mid-save leaves the old file whole. Loading checks everything before anything is replaced: a
//! damaged, truncated or foreign file is refused with the reason and, where it has one, the line.
//!
//! Version 2 added the work cell: the `ob` table (SPEC §7) and the `margins`; a version 1 file
//! still loads, with the floor alone in OB and the default margins. Version 3 added the `arm` the
//! memory was made with (its name and the hash of its geometry, [`crate::robot::ArmIdentity`]);
//! an older file has none.

use std::fs::{self, File};
use std::io::Write;
use std::path::{Path, PathBuf};

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use super::{Element, MAX_ELEMENTS, Obstacle, SpaceMemory, Table, TableKind};

mod arm;
mod obstacles;

use arm::ArmForm;
use obstacles::{MarginsForm, ObstacleForm};

/// The `format` field of a memory file.
pub const FORMAT: &str = "teleassist-memory";
/// The version this build writes (and the newest it reads).
pub const VERSION: u32 = 3;
/// The oldest version this build reads.
pub const OLDEST_VERSION: u32 = 1;

/// Why a memory file could not be written or read; the memory in use is unchanged.
#[derive(Debug, Error)]
pub enum FileError {
    /// The file system refused.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's error.
        source: std::io::Error,
    },
    /// The file is not a memory file this build can read.
    #[error("{}line {line}: {reason}", path_prefix(.path.as_ref()))]
    Invalid {
        /// The file, if it came from one.
        path: Option<PathBuf>,
        /// The line (1-based) at fault, 0 when it has none.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

fn path_prefix(path: Option<&PathBuf>) -> String {
    path.as_ref().map(|p| format!("{}: ", p.display())).unwrap_or_default()
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileForm {
    format: String,
    version: u32,
    active_tool: usize,
    speed_percent: f64,
    /// From version 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    margins: Option<MarginsForm>,
    ma: Vec<PointForm>,
    ta: Vec<TrihedronForm>,
    mp: Vec<PointForm>,
    tp: Vec<TrihedronForm>,
    /// From version 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    ob: Option<Vec<ObstacleForm>>,
    /// From version 3: the arm it was made with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    arm: Option<ArmForm>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PointForm {
    n: usize,
    mm: [f64; 3],
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrihedronForm {
    n: usize,
    quaternion_wxyz: [f64; 4],
}

/// The memory as the text of its file.
#[must_use]
pub fn to_json(memory: &SpaceMemory) -> String {
    let points = |t: &Table<Vector3<f64>>| {
        t.iter().map(|(n, p)| PointForm { n, mm: [p.x, p.y, p.z] }).collect()
    };
    let trihedra = |t: &Table<UnitQuaternion<f64>>| {
        t.iter().map(|(n, q)| TrihedronForm { n, quaternion_wxyz: [q.w, q.i, q.j, q.k] }).collect()
    };
    let form = FileForm {
        format: FORMAT.to_owned(),
        version: VERSION,
        active_tool: memory.active_tool,
        speed_percent: memory.speed_percent,
        margins: Some(MarginsForm::from(&memory.margins)),
        ma: points(&memory.ma),
        ta: trihedra(&memory.ta),
        mp: points(&memory.mp),
        tp: trihedra(&memory.tp),
        ob: Some(memory.ob.iter().map(|(n, o)| ObstacleForm::from_obstacle(n, o)).collect()),
        arm: memory.made_on.as_ref().map(ArmForm::from),
    };
    // Serialising plain numbers and strings cannot fail.
    let mut text = serde_json::to_string_pretty(&form).unwrap_or_default();
    text.push('\n');
    text
}

/// Reads the text of a memory file.
///
/// # Errors
/// [`FileError::Invalid`] with the line at fault.
pub fn from_json(text: &str, path: Option<&Path>) -> Result<SpaceMemory, FileError> {
    let invalid = |line: usize, reason: String| FileError::Invalid {
        path: path.map(Path::to_path_buf),
        line,
        reason,
    };
    // First the envelope, so that a foreign file is named as such, not by its first odd field.
    let value: serde_json::Value =
        serde_json::from_str(text).map_err(|e| invalid(e.line(), json_reason(&e)))?;
    let format = value.get("format").and_then(serde_json::Value::as_str);
    if format != Some(FORMAT) {
        let line = line_of(text, "\"format\"").unwrap_or(1);
        return Err(invalid(
            line,
            format!("not a teleassist memory file (format should be \"{FORMAT}\")"),
        ));
    }
    let version = value.get("version").and_then(serde_json::Value::as_u64);
    let readable = u64::from(OLDEST_VERSION)..=u64::from(VERSION);
    if !version.is_some_and(|v| readable.contains(&v)) {
        let line = line_of(text, "\"version\"").unwrap_or(1);
        return Err(invalid(
            line,
            match version {
                Some(v) => format!(
                    "version {v} is not one this build reads ({OLDEST_VERSION} to {VERSION})"
                ),
                None => format!(
                    "no version number (this build reads versions {OLDEST_VERSION} to {VERSION})"
                ),
            },
        ));
    }
    let form: FileForm =
        serde_json::from_str(text).map_err(|e| invalid(e.line(), json_reason(&e)))?;
    let mut memory = SpaceMemory::empty();
    memory.made_on = arm::made_on(form.arm.as_ref(), form.version, text, path)?;
    let at = |table: TableKind, n: usize| line_of_element(text, table, n);
    load_table(&mut memory.ma, form.ma.iter().map(point), &at)?;
    load_table(&mut memory.ta, form.ta.iter().map(trihedron), &at)?;
    load_table(&mut memory.mp, form.mp.iter().map(point), &at)?;
    load_table(&mut memory.tp, form.tp.iter().map(trihedron), &at)?;
    match (form.version, &form.ob, &form.margins) {
        (1, None, None) => {
            let _ = memory.ob.add(Obstacle::floor());
        }
        (1, ..) => {
            let line = line_of(text, "\"ob\"").or_else(|| line_of(text, "\"margins\""));
            return Err(invalid(
                line.unwrap_or(0),
                "a version 1 file has no ob or margins (they came with version 2)".to_owned(),
            ));
        }
        (_, Some(ob), Some(margins)) => {
            load_table(&mut memory.ob, ob.iter().map(ObstacleForm::to_obstacle), &at)?;
            obstacles::check_held(&memory.ob, &at)?;
            obstacles::check_count(&memory.ob, &at)?;
            obstacles::check_mesh_budget(&memory.ob, &at)?;
            memory.margins = margins.to_margins().ok_or_else(|| {
                invalid(
                    line_of(text, "\"margins\"").unwrap_or(0),
                    "margins must be finite, with 0 ≤ padding_mm and 0 < stop_mm < influence_mm"
                        .to_owned(),
                )
            })?;
        }
        (v, ..) => {
            let what = if form.ob.is_none() { "an ob table" } else { "margins" };
            return Err(invalid(
                line_of(text, "\"version\"").unwrap_or(1),
                format!("a version {v} file has {what}, and this one has none"),
            ));
        }
    }
    let fixed = [
        (memory.ma.get(0).is_ok_and(|p| p.norm() == 0.0), TableKind::Ma, "the origin O"),
        (memory.ta.get(0).is_ok_and(|q| q.angle() == 0.0), TableKind::Ta, "the axes of R0"),
        (memory.mp.get(0).is_ok_and(|p| p.norm() == 0.0), TableKind::Mp, "the wrist point P"),
        (memory.tp.get(0).is_ok_and(|q| q.angle() == 0.0), TableKind::Tp, "the axes of R_A"),
        (memory.ob.get(0).is_ok_and(|o| *o == Obstacle::floor()), TableKind::Ob, "the floor"),
    ];
    for (ok, table, what) in fixed {
        if !ok {
            return Err(invalid(at(table, 0), format!("{table}00 must be {what}")));
        }
    }
    if memory.mp.get(form.active_tool).is_err() {
        return Err(invalid(
            line_of(text, "\"active_tool\"").unwrap_or(0),
            format!("active tool MP{:02} does not exist", form.active_tool),
        ));
    }
    if !(form.speed_percent.is_finite() && form.speed_percent > 0.0 && form.speed_percent <= 100.0)
    {
        return Err(invalid(
            line_of(text, "\"speed_percent\"").unwrap_or(0),
            "speed_percent must be in (0, 100]".to_owned(),
        ));
    }
    memory.active_tool = form.active_tool;
    memory.speed_percent = form.speed_percent;
    Ok(memory)
}

type LineOf<'a> = dyn Fn(TableKind, usize) -> usize + 'a;

/// Fills `table` from a file's elements, each already checked by its own rule; refuses a number
/// out of range or given twice. The errors carry the element's line.
fn load_table<T: Element>(
    table: &mut Table<T>,
    items: impl IntoIterator<Item = (usize, Result<T, &'static str>)>,
    at: &LineOf<'_>,
) -> Result<(), FileError> {
    let mut seen = vec![false; MAX_ELEMENTS];
    let kind = table.kind();
    for (n, value) in items {
        let invalid = |reason: String| FileError::Invalid { path: None, line: at(kind, n), reason };
        if n >= MAX_ELEMENTS {
            return Err(invalid(format!("{kind}{n:02}: numbers go up to {}", MAX_ELEMENTS - 1)));
        }
        if seen[n] {
            return Err(invalid(format!("{kind}{n:02} appears twice")));
        }
        let value = value.map_err(|why| invalid(format!("{kind}{n:02}: {why}")))?;
        seen[n] = true;
        table.insert_at(n, value).map_err(|e| invalid(format!("{kind}{n:02}: {e}")))?;
    }
    Ok(())
}

/// A point of the file: finite coordinates.
fn point(item: &PointForm) -> (usize, Result<Vector3<f64>, &'static str>) {
    let [x, y, z] = item.mm;
    let ok = item.mm.iter().all(|v| v.is_finite());
    (item.n, if ok { Ok(Vector3::new(x, y, z)) } else { Err("coordinates must be finite") })
}

/// A trihedron of the file: a unit quaternion.
fn trihedron(item: &TrihedronForm) -> (usize, Result<UnitQuaternion<f64>, &'static str>) {
    (item.n, unit_quaternion(item.quaternion_wxyz))
}

/// A unit quaternion of the file (w, x, y, z).
fn unit_quaternion(wxyz: [f64; 4]) -> Result<UnitQuaternion<f64>, &'static str> {
    let [w, x, y, z] = wxyz;
    let q = Quaternion::new(w, x, y, z);
    if !(q.coords.iter().all(|v| v.is_finite()) && (q.norm() - 1.0).abs() < 1e-6) {
        return Err("quaternion_wxyz must be a unit quaternion");
    }
    // Quaternions this program writes are unit to a few ulp: keep their bits; normalise only
    // the hand-edited ones.
    Ok(if (q.norm() - 1.0).abs() <= 1e-12 {
        UnitQuaternion::new_unchecked(q)
    } else {
        UnitQuaternion::from_quaternion(q)
    })
}

fn json_reason(e: &serde_json::Error) -> String {
    match e.classify() {
        serde_json::error::Category::Eof => format!("the file ends too soon (truncated?): {e}"),
        _ => e.to_string(),
    }
}

/// The line (1-based) of the first occurrence of `needle`.
fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.find(needle).map(|i| text[..i].matches('\n').count() + 1)
}

/// The line of element `n` of `table` in a file as this build writes it.
fn line_of_element(text: &str, table: TableKind, n: usize) -> usize {
    let key = format!("\"{}\": [", table.to_string().to_lowercase());
    let Some(start) = text.find(&key) else { return 0 };
    let needle = format!("\"n\": {n},");
    text[start..].find(&needle).map_or(0, |i| text[..start + i].matches('\n').count() + 1)
}

/// A memory file written beside its destination, not yet in place.
#[derive(Debug)]
pub struct Staged {
    temporary: PathBuf,
    destination: PathBuf,
}

impl Staged {
    /// Writes the text to a temporary file in the destination's folder and syncs it to disk.
    ///
    /// # Errors
    /// [`FileError::Io`].
    pub fn write(destination: &Path, text: &str) -> Result<Self, FileError> {
        let io = |source| FileError::Io { path: destination.to_path_buf(), source };
        let name =
            destination.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let temporary = destination.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
        let mut file = File::create(&temporary).map_err(io)?;
        file.write_all(text.as_bytes()).map_err(io)?;
        file.sync_all().map_err(io)?;
        Ok(Self { temporary, destination: destination.to_path_buf() })
    }

    /// Puts the file in place (rename, then sync of the folder).
    ///
    /// # Errors
    /// [`FileError::Io`].
    pub fn commit(self) -> Result<(), FileError> {
        let io = |source| FileError::Io { path: self.destination.clone(), source };
        fs::rename(&self.temporary, &self.destination).map_err(io)?;
        if let Some(folder) = self.destination.parent().filter(|p| !p.as_os_str().is_empty()) {
            // Syncing a folder is how the rename itself reaches the disk (POSIX); where the
            // platform cannot open folders it has no such step.
            if let Ok(dir) = File::open(folder) {
                let _ = dir.sync_all();
            }
        }
        Ok(())
    }
}

/// Saves the memory atomically.
///
/// # Errors
/// [`FileError::Io`]; the file in place, if any, is then unchanged.
pub fn save(memory: &SpaceMemory, path: &Path) -> Result<(), FileError> {
    Staged::write(path, &to_json(memory))?.commit()
}

/// Loads a memory file.
///
/// # Errors
/// [`FileError`] naming the reason and the line.
pub fn load(path: &Path) -> Result<SpaceMemory, FileError> {
    let text = fs::read_to_string(path)
        .map_err(|source| FileError::Io { path: path.to_path_buf(), source })?;
    from_json(&text, Some(path)).map_err(|e| match e {
        FileError::Invalid { line, reason, .. } => {
            FileError::Invalid { path: Some(path.to_path_buf()), line, reason }
        }
        io @ FileError::Io { .. } => io,
    })
}

#[cfg(test)]
mod tests;
