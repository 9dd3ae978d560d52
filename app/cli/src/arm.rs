//! The arm `--robot` names, the same way for the workstation, `run`, `kin` and `serve`: a robot
//! data file (`.toml`) or a URDF (`.urdf`), else the shipped RV80; its URDF as given (what a node
//! publishes on `robot_description`); and, with the renderer, its look: the URDF's own meshes and
//! shapes (found through `--package-path`, `ROS_PACKAGE_PATH` and the URDF's folders), the
//! generated shapes where a link has none.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::UsageError;
use crate::robot::collision::ArmCollision;
use crate::robot::data::RobotData;
use crate::robot::{ArmModel, urdf};

/// An arm as `--robot` named it.
pub struct NamedArm {
    /// Its model.
    pub model: ArmModel,
    /// Its URDF: the file as given when it is one, else the one generated from the robot data.
    pub urdf: String,
    /// The URDF file it came from, if one.
    pub urdf_file: Option<PathBuf>,
    /// Where its `package://` files are looked for first (`--package-path`).
    pub package_paths: Vec<PathBuf>,
}

impl NamedArm {
    /// The arm in `path` (the shipped RV80 when none), its files looked for in `package_paths`
    /// first: its kinematics ([`NamedArm::guarded`] adds the shapes the cell guards).
    ///
    /// # Errors
    /// A usage error naming the file when it cannot be read or is not an arm teleassist drives.
    pub fn load(path: Option<&Path>, package_paths: &[PathBuf]) -> anyhow::Result<Self> {
        let shipped = ArmModel::rv80()?;
        let package_paths = package_paths.to_vec();
        let Some(path) = path else {
            let urdf = urdf::to_urdf(&shipped);
            return Ok(Self { model: shipped, urdf, urdf_file: None, package_paths });
        };
        let text = std::fs::read_to_string(path)
            .map_err(|e| UsageError(format!("cannot read {}: {e}", path.display())))?;
        // A URDF by its name or by its text (XML: a `.xml`, an expanded xacro), else robot data.
        let is_urdf = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("urdf"))
            || text.trim_start().starts_with('<');
        let model = if is_urdf {
            urdf::from_urdf(&text, &shipped)
        } else {
            RobotData::parse(&text).and_then(|d| d.to_model())
        };
        let model = model.map_err(|e| UsageError(format!("{}: {e}", path.display())))?;
        Ok(if is_urdf {
            Self { model, urdf: text, urdf_file: Some(path.to_path_buf()), package_paths }
        } else {
            let urdf = urdf::to_urdf(&model);
            Self { model, urdf, urdf_file: None, package_paths }
        })
    }

    /// The arm with the shapes the work cell guards: its URDF's collision elements, where it
    /// gives them (what `run`, `serve` and the workstation need; `kin` does not).
    ///
    /// # Errors
    /// A usage error naming the link and the file when a collision mesh cannot be had, and in a
    /// build without the renderer for any collision element (no mesh file is read there).
    pub fn guarded(mut self) -> anyhow::Result<Self> {
        if let Some(file) = &self.urdf_file {
            let found = collision(&self.model, &self.urdf, file, &self.package_paths)?;
            self.model.collision = found.map(Arc::new);
        }
        Ok(self)
    }

    /// The seven bodies' meshes the view draws, and a sentence saying where they came from.
    ///
    /// # Errors
    /// A usage error naming the link and the file when a mesh the URDF names cannot be had.
    #[cfg(feature = "render")]
    pub fn meshes(&self) -> anyhow::Result<([Arc<teleassist_render::Mesh>; 7], String)> {
        use teleassist_core::robot::urdf::packages::PackagePaths;
        use teleassist_view::{arm_files, arm_meshes};
        let Some(file) = &self.urdf_file else {
            let meshes = arm_meshes::for_arm(&self.model)?;
            return Ok((meshes, "the shapes made from the arm's geometry".to_owned()));
        };
        let paths = PackagePaths::for_file(file, &self.package_paths);
        let look = arm_files::from_urdf_file(&self.model, &self.urdf, &paths)
            .map_err(|e| UsageError(format!("{}: {e}", file.display())))?;
        let generated = look.generated.len();
        let said = match (look.visuals, generated) {
            (0, _) => "the shapes made from the arm's geometry (its URDF has no visual)".to_owned(),
            (n, 0) => format!("the {n} visual elements of its URDF"),
            (n, g) => format!(
                "the {n} visual elements of its URDF, and the shapes made from its geometry for \
                 the {g} bodies without one"
            ),
        };
        Ok((look.meshes.map(Arc::new), said))
    }
}

/// The collision shapes of the arm `model` its URDF `text` (the file `path`) gives, if any: the
/// cell guards those rather than the shapes it generates.
#[cfg(feature = "render")]
fn collision(
    model: &ArmModel,
    text: &str,
    path: &Path,
    package_paths: &[PathBuf],
) -> anyhow::Result<Option<ArmCollision>> {
    use teleassist_core::robot::urdf::packages::PackagePaths;
    let paths = PackagePaths::for_file(path, package_paths);
    Ok(teleassist_view::arm_files::collision::from_urdf_file(model, text, &paths)
        .map_err(|e| UsageError(format!("{} (its collision elements): {e}", path.display())))?)
}

/// Without the renderer no mesh file is read: an arm whose URDF gives collision elements is
/// refused by the commands that guard it (`run`, `serve`) rather than guarded with shapes that
/// are not its own.
#[cfg(not(feature = "render"))]
fn collision(
    model: &ArmModel,
    text: &str,
    path: &Path,
    _package_paths: &[PathBuf],
) -> anyhow::Result<Option<ArmCollision>> {
    let found = urdf::visuals::collisions(text, model)
        .map_err(|e| UsageError(format!("{}: {e}", path.display())))?;
    if found.is_empty() {
        return Ok(None);
    }
    Err(UsageError(format!(
        "{}: its URDF gives the arm's collision shapes, and this build reads no mesh file (it \
         was built without its renderer), so it cannot guard this arm: build teleassist with its \
         default features",
        path.display()
    ))
    .into())
}

/// The arm `--robot` names (see [`NamedArm::load`]), its model alone.
///
/// # Errors
/// As [`NamedArm::load`].
pub fn load_model(path: Option<&Path>) -> anyhow::Result<ArmModel> {
    Ok(NamedArm::load(path, &[])?.model)
}
