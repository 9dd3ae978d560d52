//! Finding the files a URDF names, as ROS does and as people keep them without ROS:
//! `package://NAME/PATH` in the folders given (`--package-path`, then `ROS_PACKAGE_PATH`) — a
//! folder NAME in one, one that is NAME, or one whose `package.xml` says NAME — and then in the
//! URDF's own folder and its ancestors (a folder NAME in one, or one that is NAME; failing
//! those, one holding PATH: the URDF's own package checked out under another folder's name); `file://PATH` and plain paths as
//! they are, relative ones from the URDF's folder.

use std::path::{Path, PathBuf};

/// Where a URDF's files are looked for.
#[derive(Debug, Clone, Default)]
pub struct PackagePaths {
    /// Folders that hold packages, or are packages, in the order searched.
    pub roots: Vec<PathBuf>,
    /// The URDF's own folder, if it came from a file.
    pub urdf_dir: Option<PathBuf>,
}

impl PackagePaths {
    /// For the URDF `urdf_file`: the folders `extra` (`--package-path`), then those of
    /// `ROS_PACKAGE_PATH`, then the URDF's folder and its ancestors.
    #[must_use]
    pub fn for_file(urdf_file: &Path, extra: &[PathBuf]) -> Self {
        let mut roots = extra.to_vec();
        if let Some(path) = std::env::var_os("ROS_PACKAGE_PATH") {
            roots.extend(std::env::split_paths(&path).filter(|p| !p.as_os_str().is_empty()));
        }
        let dir = urdf_file.parent().map(Path::to_path_buf);
        Self { roots, urdf_dir: dir }
    }

    /// The file `filename` (as a URDF writes it) names.
    ///
    /// # Errors
    /// A sentence naming the file and where it was looked for, when it is not there.
    pub fn resolve(&self, filename: &str) -> Result<PathBuf, String> {
        if let Some(rest) = filename.strip_prefix("package://") {
            let (name, path) = rest.split_once('/').unwrap_or((rest, ""));
            return self.in_package(name, path).ok_or_else(|| {
                format!("{filename}: no package {name} holding {path} was found {}", self.where_())
            });
        }
        let plain = filename.strip_prefix("file://").unwrap_or(filename);
        let path = Path::new(plain);
        let path = match &self.urdf_dir {
            Some(dir) if path.is_relative() => dir.join(path),
            _ => path.to_path_buf(),
        };
        if path.is_file() { Ok(path) } else { Err(format!("{filename}: no such file")) }
    }

    fn in_package(&self, name: &str, path: &str) -> Option<PathBuf> {
        let is = |dir: &Path| dir.file_name().is_some_and(|n| n == name);
        let file = |p: PathBuf| p.is_file().then_some(p);
        for root in &self.roots {
            let found = file(root.join(name).join(path))
                .or_else(|| is(root).then(|| file(root.join(path))).flatten())
                .or_else(|| named_package(root, name).and_then(|dir| file(dir.join(path))));
            if found.is_some() {
                return found;
            }
        }
        // The package by its name first, in every folder above the URDF; only then a folder
        // above it that holds the path (the URDF's own package, checked out under another name).
        let ancestors = || self.urdf_dir.iter().flat_map(|d| d.ancestors());
        for dir in ancestors() {
            let found = file(dir.join(name).join(path))
                .or_else(|| is(dir).then(|| file(dir.join(path))).flatten());
            if found.is_some() {
                return found;
            }
        }
        ancestors().find_map(|dir| file(dir.join(path)))
    }

    fn where_(&self) -> String {
        let mut places: Vec<String> = self.roots.iter().map(|p| p.display().to_string()).collect();
        if let Some(dir) = &self.urdf_dir {
            places.push(format!("{} and the folders above it", dir.display()));
        }
        if places.is_empty() {
            "(no folder to look in: give --package-path)".to_owned()
        } else {
            format!("in {} (more with --package-path or ROS_PACKAGE_PATH)", places.join(", "))
        }
    }
}

/// A folder of `root` (or `root` itself) whose `package.xml` names the package `name`.
fn named_package(root: &Path, name: &str) -> Option<PathBuf> {
    let says = |dir: &Path| {
        std::fs::read_to_string(dir.join("package.xml"))
            .is_ok_and(|xml| xml.contains(&format!("<name>{name}</name>")))
    };
    if says(root) {
        return Some(root.to_path_buf());
    }
    std::fs::read_dir(root).ok()?.flatten().map(|e| e.path()).find(|d| d.is_dir() && says(d))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;

    fn tree() -> PathBuf {
        let dir = std::env::temp_dir().join(format!("teleassist-packages-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // A package checked out under another name, its URDF in urdf/, its meshes beside.
        std::fs::create_dir_all(dir.join("src/arm_desc/urdf")).unwrap();
        std::fs::create_dir_all(dir.join("src/arm_desc/meshes")).unwrap();
        std::fs::write(dir.join("src/arm_desc/meshes/l1.stl"), b"solid").unwrap();
        std::fs::write(dir.join("src/arm_desc/urdf/arm.urdf"), b"<robot/>").unwrap();
        // A package found by its package.xml.
        std::fs::create_dir_all(dir.join("ws/other_folder/meshes")).unwrap();
        std::fs::write(
            dir.join("ws/other_folder/package.xml"),
            b"<package><name>grip_support</name></package>",
        )
        .unwrap();
        std::fs::write(dir.join("ws/other_folder/meshes/g.dae"), b"<COLLADA/>").unwrap();
        dir
    }

    #[test]
    fn package_paths_resolve_as_ros_and_as_a_checkout_without_ros() {
        let dir = tree();
        let paths = PackagePaths::for_file(
            &dir.join("src/arm_desc/urdf/arm.urdf"),
            std::slice::from_ref(&dir.join("ws")),
        );
        let mesh = paths.resolve("package://arm_support/meshes/l1.stl").unwrap();
        assert_eq!(mesh, dir.join("src/arm_desc/meshes/l1.stl"), "an ancestor holding the path");
        let grip = paths.resolve("package://grip_support/meshes/g.dae").unwrap();
        assert_eq!(grip, dir.join("ws/other_folder/meshes/g.dae"), "by its package.xml");
        // A package of that name beside, higher up, wins over the URDF's own package's path.
        std::fs::create_dir_all(dir.join("grip/meshes")).unwrap();
        std::fs::write(dir.join("grip/meshes/l1.stl"), b"solid").unwrap();
        let other = paths.resolve("package://grip/meshes/l1.stl").unwrap();
        assert_eq!(other, dir.join("grip/meshes/l1.stl"));
        let relative = paths.resolve("../meshes/l1.stl").unwrap();
        assert!(relative.ends_with("urdf/../meshes/l1.stl"));
        let err = paths.resolve("package://nothing/meshes/x.stl").unwrap_err();
        assert!(err.contains("no package nothing") && err.contains("--package-path"), "{err}");
        let err = paths.resolve("file:///no/such/file.stl").unwrap_err();
        assert!(err.contains("no such file"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
