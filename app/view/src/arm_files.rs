//! An arm's own look, from its URDF: each link's visual elements ([`visuals`]) made into the
//! seven bodies' meshes in their frames — mesh files (STL binary and ASCII and OBJ read by
//! mesh-loader, COLLADA by [`collada`]) with their scales and origins, boxes, cylinders, capsules and spheres — and, for
//! a body with none, the shape generated from the arm's geometry ([`super::arm_meshes`]).
//! Reading is bounded (a file's size, the arm's triangles); a body denser than the view needs is
//! simplified (vertices clustered on a grid); every error names the link and the file.

use glam::{Mat4, Quat, Vec3};
use teleassist_core::robot::urdf::packages::PackagePaths;
use teleassist_core::robot::urdf::visuals::{BodyVisual, VisualShape, visuals};
use teleassist_render::Mesh;

use super::{arm_meshes, convert};
use crate::robot::{ArmModel, RobotError};

/// The largest mesh file read, bytes.
pub const MAX_FILE_BYTES: u64 = 64 << 20;
/// The most bytes read for one arm, all its files together.
pub const MAX_ARM_BYTES: u64 = 512 << 20;
/// The most triangles (and vertices) the arm's files may hold in all, as read.
pub const MAX_TRIANGLES: usize = 4_000_000;
/// The most triangles a body is drawn with: a denser one is simplified.
pub const VIEW_TRIANGLES: usize = 30_000;

/// Gives a mesh file's bytes from its name as the URDF writes it: its path (for the format) and
/// its bytes, or why not.
pub type ReadFile<'a> = dyn FnMut(&str) -> Result<(String, Vec<u8>), String> + 'a;

/// Why an arm's look could not be had from its URDF.
#[derive(Debug, thiserror::Error)]
pub enum ArmFilesError {
    /// The URDF itself.
    #[error(transparent)]
    Urdf(#[from] RobotError),
    /// A visual element's file.
    #[error("link {link}: {why}")]
    File {
        /// The URDF link.
        link: String,
        /// What went wrong, with the file's name.
        why: String,
    },
    /// Too many triangles or vertices in all.
    #[error(
        "the arm's meshes hold more than {MAX_TRIANGLES} triangles or vertices (at link {link})"
    )]
    TooLarge {
        /// The link whose mesh went over.
        link: String,
    },
}

/// The seven bodies' meshes, and how many visual elements came from the URDF.
pub struct ArmLook {
    /// Base, links 1 to 6, each in its frame.
    pub meshes: [Mesh; 7],
    /// The visual elements read.
    pub visuals: usize,
    /// The bodies drawn with the generated shape (they had no visual element).
    pub generated: Vec<usize>,
}

/// The look of `model` from its URDF `text` (a file's, whose files `paths` finds), files read
/// from the disk.
///
/// # Errors
/// As [`from_urdf`]; a file not found, unreadable or larger than [`MAX_FILE_BYTES`].
pub fn from_urdf_file(
    model: &ArmModel,
    text: &str,
    paths: &PackagePaths,
) -> Result<ArmLook, ArmFilesError> {
    let mut total = 0_u64;
    from_urdf(model, text, &mut disk_reader(paths, &mut total))
}

/// Reads mesh files named as a URDF writes them from the disk, found by `paths`: bounded by
/// [`MAX_FILE_BYTES`] a file and [`MAX_ARM_BYTES`] in all (counted in `total`).
pub(crate) fn disk_reader<'a>(
    paths: &'a PackagePaths,
    total: &'a mut u64,
) -> impl FnMut(&str) -> Result<(String, Vec<u8>), String> + 'a {
    move |filename| {
        let path = paths.resolve(filename)?;
        let known = path
            .extension()
            .is_some_and(|e| ["stl", "dae", "obj"].iter().any(|k| e.eq_ignore_ascii_case(k)));
        if !known {
            return Err(format!(
                "{}: not a mesh file this reads (STL, COLLADA .dae or OBJ)",
                path.display()
            ));
        }
        let file = std::fs::File::open(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        // Read no more than the bound, whatever the file says its size is.
        let mut bytes = Vec::new();
        std::io::Read::read_to_end(&mut std::io::Read::take(file, MAX_FILE_BYTES + 1), &mut bytes)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(format!(
                "{} is larger than the {} MB a mesh file may be",
                path.display(),
                MAX_FILE_BYTES >> 20
            ));
        }
        *total += bytes.len() as u64;
        if *total > MAX_ARM_BYTES {
            return Err(format!(
                "{}: the arm's files come to more than {} MB",
                path.display(),
                MAX_ARM_BYTES >> 20
            ));
        }
        Ok((path.display().to_string(), bytes))
    }
}

/// The look of `model` from its URDF `text`, each mesh file's bytes given by `read` (from its name
/// as written: its path, for the format, and its bytes).
///
/// # Errors
/// [`ArmFilesError::Urdf`] for the URDF, [`ArmFilesError::File`] for a file `read` could not give
/// or that is not a mesh, [`ArmFilesError::TooLarge`] past [`MAX_TRIANGLES`].
pub fn from_urdf(
    model: &ArmModel,
    text: &str,
    read: &mut ReadFile<'_>,
) -> Result<ArmLook, ArmFilesError> {
    let elements = visuals(text, model)?;
    let mut meshes: [Mesh; 7] = Default::default();
    let mut read_so_far = 0;
    for v in &elements {
        let part = shape_mesh(v, read, MAX_TRIANGLES.saturating_sub(read_so_far))?;
        read_so_far += (part.indices.len() / 3).max(part.positions.len());
        if read_so_far > MAX_TRIANGLES {
            return Err(ArmFilesError::TooLarge { link: v.link.clone() });
        }
        if let Some(body) = meshes.get_mut(v.body) {
            body.append(&part, convert::transform(&v.body_from_visual));
        }
    }
    let proxies = arm_meshes::generate(model);
    let mut generated = Vec::new();
    for (k, (mesh, proxy)) in meshes.iter_mut().zip(proxies).enumerate() {
        let drawn = flat(&simplify(mesh, VIEW_TRIANGLES));
        // No visual, or only triangles without area: the shape made from the arm's geometry.
        if drawn.indices.is_empty() {
            *mesh = proxy;
            generated.push(k);
        } else {
            *mesh = drawn;
        }
    }
    Ok(ArmLook { meshes, visuals: elements.len(), generated })
}

/// One visual element's mesh in its own frame.
pub(crate) fn shape_mesh(
    v: &BodyVisual,
    read: &mut ReadFile<'_>,
    budget: usize,
) -> Result<Mesh, ArmFilesError> {
    let scaled = |mesh: Mesh, scale: Vec3, at: Vec3| {
        let mut out = Mesh::default();
        out.append(&mesh, Mat4::from_scale_rotation_translation(scale, Quat::IDENTITY, at));
        out
    };
    #[allow(clippy::cast_possible_truncation)] // metres, to the renderer's f32
    let f = |v: f64| v as f32;
    Ok(match &v.shape {
        VisualShape::Box { size } => {
            scaled(Mesh::cube(), Vec3::new(f(size[0]), f(size[1]), f(size[2])) * 0.5, Vec3::ZERO)
        }
        VisualShape::Cylinder { radius, length } => {
            let (r, l) = (f(*radius), f(*length));
            scaled(Mesh::frustum(32, 1.0), Vec3::new(r, r, l), Vec3::new(0.0, 0.0, -l / 2.0))
        }
        VisualShape::Capsule { radius, length } => {
            let (r, l) = (f(*radius), f(*length));
            let mut mesh =
                scaled(Mesh::frustum(32, 1.0), Vec3::new(r, r, l), Vec3::new(0.0, 0.0, -l / 2.0));
            for z in [-l / 2.0, l / 2.0] {
                mesh.append(
                    &scaled(Mesh::sphere(12, 32), Vec3::splat(r), Vec3::Z * z),
                    Mat4::IDENTITY,
                );
            }
            mesh
        }
        VisualShape::Sphere { radius } => {
            scaled(Mesh::sphere(16, 32), Vec3::splat(f(*radius)), Vec3::ZERO)
        }
        VisualShape::Mesh { filename, scale } => {
            let fail = |why: String| ArmFilesError::File { link: v.link.clone(), why };
            let (path, bytes) = read(filename).map_err(fail)?;
            let dae = std::path::Path::new(&path)
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("dae"));
            let mut mesh = if dae {
                collada::read(&bytes, budget).map_err(|e| fail(format!("{path}: {e}")))?
            } else {
                other_format(&bytes, &path).map_err(fail)?
            };
            if mesh.positions.iter().any(|p| !p.is_finite()) {
                return Err(fail(format!("{path} holds a vertex that is not a finite number")));
            }
            if mesh.indices.is_empty() {
                return Err(fail(format!("{path} holds no triangle")));
            }
            mesh.normals = vec![Vec3::Z; mesh.positions.len()];
            let s = Vec3::new(f(scale[0]), f(scale[1]), f(scale[2]));
            if s.x * s.y * s.z < 0.0 {
                // A mirrored mesh: its triangles turned back outwards.
                for t in mesh.indices.chunks_exact_mut(3) {
                    t.swap(1, 2);
                }
            }
            scaled(mesh, s, Vec3::ZERO)
        }
    })
}

/// An STL (binary or ASCII) or OBJ file's triangles, by mesh-loader.
fn other_format(bytes: &[u8], path: &str) -> Result<Mesh, String> {
    let known = std::path::Path::new(path)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("stl") || e.eq_ignore_ascii_case("obj"));
    if !known {
        return Err(format!("{path}: not a mesh file this reads (STL, COLLADA .dae or OBJ)"));
    }
    // An OBJ's material library is not read: colours are not drawn, and no file is opened
    // beyond the one the URDF names.
    let scene = mesh_loader::Loader::default()
        .custom_reader(|_| Err(std::io::ErrorKind::NotFound.into()))
        .merge_meshes(true)
        .load_from_slice(bytes, path)
        .map_err(|e| format!("{path}: not a mesh this reads ({e})"))?;
    let mut mesh = Mesh::default();
    for m in &scene.meshes {
        let base = u32::try_from(mesh.positions.len()).unwrap_or(u32::MAX);
        mesh.positions.extend(m.vertices.iter().map(|p| Vec3::from_array(*p)));
        for face in &m.faces {
            if face.iter().all(|&i| (i as usize) < m.vertices.len()) {
                mesh.indices.extend(face.iter().map(|i| base + i));
            }
        }
    }
    Ok(mesh)
}

/// `mesh` with at most `budget` triangles: vertices clustered on a grid whose cell grows until
/// few enough triangles are left (each cluster at its vertices' mean); triangles that collapse
/// are dropped.
fn simplify(mesh: &Mesh, budget: usize) -> Mesh {
    if mesh.indices.len() / 3 <= budget {
        return mesh.clone();
    }
    let (lo, hi) = mesh
        .positions
        .iter()
        .fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
            (lo.min(*p), hi.max(*p))
        });
    let mut cell = (hi - lo).max_element() / 400.0;
    loop {
        let out = cluster(mesh, lo, cell.max(1e-6));
        if out.indices.len() / 3 <= budget {
            return out;
        }
        cell *= 1.4;
    }
}

fn cluster(mesh: &Mesh, lo: Vec3, cell: f32) -> Mesh {
    let mut index: std::collections::HashMap<(i32, i32, i32), u32> =
        std::collections::HashMap::new();
    let mut sums: Vec<(Vec3, f32)> = Vec::new();
    let remap: Vec<u32> = mesh
        .positions
        .iter()
        .map(|p| {
            let c = ((*p - lo) / cell).floor();
            #[allow(clippy::cast_possible_truncation)] // cells of a bounded box, a few thousand
            let key = (c.x as i32, c.y as i32, c.z as i32);
            let next = u32::try_from(sums.len()).unwrap_or(u32::MAX);
            let at = *index.entry(key).or_insert(next);
            if at == next {
                sums.push((Vec3::ZERO, 0.0));
            }
            sums[at as usize].0 += *p;
            sums[at as usize].1 += 1.0;
            at
        })
        .collect();
    let mut out = Mesh::default();
    out.positions = sums.iter().map(|(s, n)| *s / *n).collect();
    out.normals = vec![Vec3::Z; out.positions.len()];
    let mut seen = std::collections::HashSet::new();
    for t in mesh.indices.chunks_exact(3) {
        let (a, b, c) = (remap[t[0] as usize], remap[t[1] as usize], remap[t[2] as usize]);
        if a == b || b == c || a == c {
            continue;
        }
        let mut key = [a, b, c];
        key.sort_unstable();
        if seen.insert(key) {
            out.indices.extend([a, b, c]);
        }
    }
    out
}

/// `mesh` drawn flat: each triangle its own three vertices with its face's normal (the hard
/// edges of a machine's castings, whatever normals the file had).
fn flat(mesh: &Mesh) -> Mesh {
    let mut out = Mesh::default();
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[t[k] as usize]);
        let n = (b - a).cross(c - a).normalize_or_zero();
        if n == Vec3::ZERO {
            continue;
        }
        let base = u32::try_from(out.positions.len()).unwrap_or(u32::MAX);
        out.positions.extend([a, b, c]);
        out.normals.extend([n, n, n]);
        out.indices.extend([base, base + 1, base + 2]);
    }
    out
}

mod collada;
pub mod collision;
#[cfg(test)]
mod tests;
