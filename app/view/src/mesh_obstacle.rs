//! The view's mesh of an obstacle read from an OBJ file: its convex pieces drawn flat-shaded,
//! the shapes the controller checks rather than the file's triangles (what the operator sees is
//! what is checked). Built once per set of pieces and kept while the memory holds it, so that the
//! renderer, which keeps meshes on the GPU by identity, uploads it once.

use std::sync::{Arc, Mutex, OnceLock};

use glam::Vec3;
use nalgebra::Vector3;
use teleassist_render::Mesh;

use super::convert;
use crate::cell::mesh::hull_triangles;

/// Pieces (mm) and the mesh made of them.
type Cached = (Vec<Vec<Vector3<f64>>>, Arc<Mesh>);

/// How many meshes are kept: more than a cell holds (its meshes have 16 384 vertices in all, most
/// of them many to a mesh), few enough to scan.
const KEPT: usize = 256;

/// The mesh of `pieces` (mm, in the obstacle's frame), in metres.
#[must_use]
pub fn mesh_of(pieces: &[Vec<Vector3<f64>>]) -> Arc<Mesh> {
    static CACHE: OnceLock<Mutex<Vec<Cached>>> = OnceLock::new();
    let cache = CACHE.get_or_init(|| Mutex::new(Vec::new()));
    // A poisoned cache only means another frame panicked while holding it: its entries are whole.
    let mut kept = cache.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some(at) = kept.iter().position(|(p, _)| p.as_slice() == pieces) {
        let entry = kept.remove(at);
        let mesh = Arc::clone(&entry.1);
        kept.push(entry);
        return mesh;
    }
    let mesh = Arc::new(build(pieces));
    if kept.len() >= KEPT {
        kept.remove(0);
    }
    kept.push((pieces.to_vec(), Arc::clone(&mesh)));
    mesh
}

fn build(pieces: &[Vec<Vector3<f64>>]) -> Mesh {
    let mut mesh = Mesh::default();
    for piece in pieces {
        let Some(hull) = hull_triangles(piece) else { continue };
        let (vertices, triangles) = (hull.vertices, hull.triangles);
        let v: Vec<Vec3> = vertices.iter().map(|p| convert::vector(&(p / 1e3))).collect();
        let centre = v.iter().copied().sum::<Vec3>() / v.len().max(1) as f32;
        for [a, b, c] in triangles {
            let (mut a, mut b, c) = (v[a as usize], v[b as usize], v[c as usize]);
            let mut n = (b - a).cross(c - a).normalize_or_zero();
            if n.dot(a - centre) < 0.0 {
                std::mem::swap(&mut a, &mut b);
                n = -n;
            }
            let base = teleassist_render::mesh::gpu_count(mesh.positions.len());
            mesh.positions.extend([a, b, c]);
            mesh.normals.extend([n, n, n]);
            mesh.indices.extend([base, base + 1, base + 2]);
        }
    }
    mesh
}

#[cfg(test)]
mod tests {
    use nalgebra::Vector3;

    use super::mesh_of;

    fn cube(at: f64, side: f64) -> Vec<Vector3<f64>> {
        let mut v = Vec::new();
        for i in 0..8 {
            let bit = |k: u32| if i & (1 << k) == 0 { 0.0 } else { side };
            v.push(Vector3::new(at + bit(0), bit(1), bit(2)));
        }
        v
    }

    #[test]
    fn pieces_are_drawn_outward_and_kept() {
        let pieces = vec![cube(0.0, 100.0), cube(200.0, 50.0)];
        let mesh = mesh_of(&pieces);
        // Two cubes: twelve triangles each.
        assert_eq!(mesh.indices.len(), 2 * 12 * 3);
        for (tri, n) in mesh.indices.chunks(3).zip(mesh.normals.iter().step_by(3)) {
            let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[tri[k] as usize]);
            assert!((b - a).cross(c - a).normalize().dot(*n) > 0.99);
        }
        // In metres.
        let top = mesh.positions.iter().map(|p| p.z).fold(0.0, f32::max);
        assert!((top - 0.1).abs() < 1e-6);
        // The same pieces give the same mesh, by identity: the GPU keeps it.
        assert!(std::sync::Arc::ptr_eq(&mesh, &mesh_of(&pieces)));
        assert!(!std::sync::Arc::ptr_eq(&mesh, &mesh_of(&pieces[..1])));
    }
}
