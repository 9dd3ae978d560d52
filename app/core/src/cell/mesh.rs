//! An obstacle given as a mesh (`DEFIOB MAILLE file.obj`, SPEC §7): the OBJ file read (tobj),
//! its triangles decomposed into convex pieces (parry's V-HACD, exact hulls of the mesh's own
//! vertices, so each piece covers its part of the surface), and the hull's triangles for the
//! view. The memory keeps the pieces, not the file: a saved cell needs no OBJ to load, and the
//! controller checks convex pieces as it does the arm's.

// parry3d computes in f32: millimetres up to 100 m keep a hundredth of a millimetre.
#![allow(clippy::cast_possible_truncation)]

use std::path::Path;

use nalgebra::Vector3;
use parry3d::math::Vector;
use parry3d::transformation::vhacd::{VHACD, VHACDParameters};
use thiserror::Error;

use crate::memory::MAX_EXTENT_MM;

/// The most triangles an OBJ file may bring (the decomposition runs in the session, while the
/// console waits: BENCHMARKS.md has its time at this size).
pub const MAX_TRIANGLES: usize = 20_000;

/// The largest OBJ file read, bytes (a mesh at [`MAX_TRIANGLES`] in text is a few MB).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// The most convex pieces a mesh is decomposed into.
pub const MAX_PIECES: usize = 32;

/// The most vertices all of a mesh's pieces may have together (each is scanned in every
/// distance query: this keeps a mesh within a fraction of a millisecond a tick).
pub const MAX_PIECE_VERTICES: usize = 4096;

/// The most vertices the meshes of one cell may have together: the distances stay within a
/// fraction of a millisecond a tick, and a cell crosses to the controller in a few hundred kB.
pub const MAX_CELL_VERTICES: usize = 16_384;

/// What goes wrong with a mesh, in words for the operator.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum MeshError {
    /// The file could not be read.
    #[error("cannot read {path}: {why}")]
    Read {
        /// The file.
        path: String,
        /// Why, as the system or the OBJ reader says it.
        why: String,
    },
    /// It has no triangles.
    #[error("{path} has no faces: a mesh needs triangles or polygons (f lines)")]
    Empty {
        /// The file.
        path: String,
    },
    /// Too large a file.
    #[error(
        "{path} is {mb} MB, more than an OBJ of {MAX_TRIANGLES} triangles needs: simplify it first"
    )]
    FileTooLarge {
        /// The file.
        path: String,
        /// Its size, MB.
        mb: u64,
    },
    /// Too many triangles.
    #[error("{path} has {count} triangles, more than {MAX_TRIANGLES}: simplify it first")]
    TooLarge {
        /// The file.
        path: String,
        /// How many.
        count: usize,
    },
    /// A coordinate is not finite or lies beyond 100 m.
    #[error("{path} has a vertex that is not finite or lies more than 100 m out (mm are expected)")]
    OutOfRange {
        /// The file.
        path: String,
    },
    /// The decomposition gave no solid piece (a flat or open sliver).
    #[error("{path} encloses no volume: its triangles are flat or too few to make a solid")]
    Flat {
        /// The file.
        path: String,
    },
    /// The pieces have too many vertices for the distance queries.
    #[error(
        "{path} decomposes into pieces of {count} vertices in all, more than {MAX_PIECE_VERTICES}: simplify it first"
    )]
    TooDetailed {
        /// The file.
        path: String,
        /// How many vertices.
        count: usize,
    },
}

/// A triangle mesh, mm: vertices and triangles (indices into them).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertices, mm.
    pub vertices: Vec<Vector3<f64>>,
    /// Triangles.
    pub triangles: Vec<[u32; 3]>,
}

/// The triangles of an OBJ file (polygons fanned into triangles, every object and group of it).
///
/// # Errors
/// [`MeshError`] when the file cannot be read or parsed, has no faces, too many, or a vertex out
/// of range.
pub fn read_obj(path: &Path) -> Result<TriangleMesh, MeshError> {
    use std::io::Read as _;
    let name = path.display().to_string();
    let read_error = |why: String| MeshError::Read { path: name.clone(), why };
    // A plain file of a sane size: not a device, a pipe or a folder, which would never end.
    let meta = std::fs::metadata(path).map_err(|e| read_error(io_words(&e)))?;
    if !meta.is_file() {
        return Err(read_error("it is not a plain file".to_owned()));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(MeshError::FileTooLarge { path: name, mb: meta.len() >> 20 });
    }
    let mut text = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(MAX_FILE_BYTES).read_to_end(&mut text))
        .map_err(|e| read_error(io_words(&e)))?;
    let options = tobj::LoadOptions {
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    // Materials are not read: an obstacle has no colour of its own, and `mtllib` could name
    // any file.
    let no_materials = |_: &Path| Ok((Vec::new(), std::collections::HashMap::new()));
    let (models, _) = tobj::load_obj_buf(&mut text.as_slice(), &options, no_materials)
        .map_err(|e| read_error(obj_error(e)))?;
    let mut mesh = TriangleMesh::default();
    for model in models {
        let m = model.mesh;
        let base = u32::try_from(mesh.vertices.len()).unwrap_or(u32::MAX);
        let index = |i: u32| base.saturating_add(i);
        if m.positions.iter().any(|v| !v.is_finite() || f64::from(v.abs()) > MAX_EXTENT_MM) {
            return Err(MeshError::OutOfRange { path: name });
        }
        mesh.vertices.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| Vector3::new(f64::from(p[0]), f64::from(p[1]), f64::from(p[2]))),
        );
        for t in m.indices.chunks_exact(3) {
            mesh.triangles.push([index(t[0]), index(t[1]), index(t[2])]);
        }
        if mesh.triangles.len() > MAX_TRIANGLES {
            return Err(MeshError::TooLarge { path: name, count: mesh.triangles.len() });
        }
    }
    if mesh.triangles.is_empty() {
        return Err(MeshError::Empty { path: name });
    }
    Ok(mesh)
}

/// A system error in words.
fn io_words(e: &std::io::Error) -> String {
    match e.kind() {
        std::io::ErrorKind::NotFound => "there is no such file".to_owned(),
        std::io::ErrorKind::PermissionDenied => "permission denied".to_owned(),
        std::io::ErrorKind::Unsupported => {
            "files cannot be read by name here (in the browser, open a memory file that holds the mesh)"
                .to_owned()
        }
        _ => format!("it could not be read ({e})"),
    }
}

/// The reader's error in words.
fn obj_error(e: tobj::LoadError) -> String {
    match e {
        tobj::LoadError::PositionParseError => "a vertex (v line) does not parse".to_owned(),
        tobj::LoadError::FaceParseError | tobj::LoadError::InvalidPolygon => {
            "a face (f line) does not parse".to_owned()
        }
        tobj::LoadError::FaceVertexOutOfBounds => "a face refers to a missing vertex".to_owned(),
        other => format!("it is not an OBJ file this reader takes ({other})"),
    }
}

/// The convex pieces of `mesh` (mm, in the mesh's frame): each a set of vertices whose hull
/// covers one part of it, at most [`MAX_PIECES`].
///
/// # Errors
/// [`MeshError::Flat`] when no piece encloses a volume, [`MeshError::TooDetailed`] when the
/// pieces have too many vertices; `path` names the file in them.
pub fn decompose(mesh: &TriangleMesh, path: &str) -> Result<Vec<Vec<Vector3<f64>>>, MeshError> {
    let n = mesh.vertices.len();
    if mesh.triangles.iter().flatten().any(|&i| i as usize >= n) {
        return Err(MeshError::Read {
            path: path.to_owned(),
            why: "a face refers to a missing vertex".to_owned(),
        });
    }
    // V-HACD works in the mesh's units; metres keep its tolerances at the cell's scale.
    let points: Vec<Vector> = mesh
        .vertices
        .iter()
        .map(|v| Vector::new((v.x / 1e3) as f32, (v.y / 1e3) as f32, (v.z / 1e3) as f32))
        .collect();
    let params = VHACDParameters {
        max_convex_hulls: MAX_PIECES as u32,
        resolution: 48,
        ..VHACDParameters::default()
    };
    // A degenerate mesh can trip the decomposition's own checks: it is the file's fault.
    let hulls = std::panic::catch_unwind(|| {
        VHACD::decompose(&params, &points, &mesh.triangles, true)
            .compute_exact_convex_hulls(&points, &mesh.triangles)
    })
    .map_err(|_| MeshError::Flat { path: path.to_owned() })?;
    let pieces: Vec<Vec<Vector3<f64>>> = hulls
        .into_iter()
        .filter(|(vertices, triangles)| vertices.len() >= 4 && !triangles.is_empty())
        .map(|(vertices, _)| {
            vertices
                .iter()
                .map(|v| Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z)) * 1e3)
                .collect()
        })
        .filter(|piece: &Vec<Vector3<f64>>| encloses_volume(piece))
        .collect();
    if pieces.is_empty() {
        return Err(MeshError::Flat { path: path.to_owned() });
    }
    let count = pieces.iter().map(Vec::len).sum();
    if count > MAX_PIECE_VERTICES {
        return Err(MeshError::TooDetailed { path: path.to_owned(), count });
    }
    Ok(pieces)
}

/// Whether the hull of `points` (mm) encloses a volume of a cubic millimetre at least: parry
/// makes a convex polyhedron only of those, and the view draws them.
#[must_use]
pub fn encloses_volume(points: &[Vector3<f64>]) -> bool {
    hull_triangles(points).is_some_and(|TriangleMesh { vertices: v, triangles: t }| {
        let volume: f64 = t
            .iter()
            .map(|[a, b, c]| v[*a as usize].dot(&v[*b as usize].cross(&v[*c as usize])))
            .sum();
        volume.abs() / 6.0 >= 1.0 && v.len() >= 4
    })
}

/// The hull of `points` (mm) as vertices and outward triangles, for drawing and for the
/// distance queries; `None` when the points are too few or flat. The points are snapped to a
/// hundredth of a millimetre and their duplicates dropped first, and the hull's own checks are
/// caught where the platform can (parry's hull asserts on some degenerate sets): a bad piece is
/// an answer, not a crash.
#[must_use]
pub fn hull_triangles(points: &[Vector3<f64>]) -> Option<TriangleMesh> {
    let mut p: Vec<Vector> = points
        .iter()
        .map(|v| (v * 100.0).map(f64::round) / 100.0)
        .map(|v| Vector::new(v.x as f32, v.y as f32, v.z as f32))
        .collect();
    p.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap_or(std::cmp::Ordering::Equal));
    p.dedup();
    if p.len() < 4 || !p.iter().all(|v| v.is_finite()) {
        return None;
    }
    let (vertices, triangles) =
        std::panic::catch_unwind(|| parry3d::transformation::try_convex_hull(&p).ok())
            .ok()
            .flatten()?;
    (triangles.len() >= 4).then(|| TriangleMesh {
        vertices: vertices
            .iter()
            .map(|v| Vector3::new(f64::from(v.x), f64::from(v.y), f64::from(v.z)))
            .collect(),
        triangles,
    })
}

mod bounded;
#[cfg(test)]
mod tests;

pub use bounded::bounded_hull;
