//! Triangle meshes: read from and written to Wavefront OBJ (the link meshes in `assets/` are OBJ
//! files), and the procedural primitives markers and generated meshes are made of.

use std::f32::consts::TAU;
use std::fmt::Write as _;

use glam::{Mat4, Vec3};
use thiserror::Error;

use crate::scene::Mesh;

/// A length as the GPU's `u32` count or index (meshes and instance lists are far below 2³²;
/// a larger one saturates rather than wraps).
#[must_use]
pub fn gpu_count(len: usize) -> u32 {
    u32::try_from(len).unwrap_or(u32::MAX)
}

/// Why an OBJ text could not be read.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("OBJ line {line}: {reason}")]
pub struct ObjError {
    /// The line (1-based).
    pub line: usize,
    /// What is wrong.
    pub reason: String,
}

impl Mesh {
    /// Reads the `v`, `vn` and `f` lines of an OBJ text (other lines are ignored). Faces may be
    /// polygons (fanned into triangles) and use `v`, `v//vn` or `v/vt/vn`; a face without normals
    /// gets its flat normal.
    ///
    /// # Errors
    /// [`ObjError`] at the first line that does not parse or refers to a missing vertex.
    pub fn from_obj(text: &str) -> Result<Self, ObjError> {
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut mesh = Self::default();
        for (i, line) in text.lines().enumerate() {
            let err = |reason: &str| ObjError { line: i + 1, reason: reason.to_owned() };
            let mut words = line.split_whitespace();
            match words.next() {
                Some("v" | "vn") => {
                    let v: Vec<f32> = words
                        .take(3)
                        .map(str::parse)
                        .collect::<Result<_, _>>()
                        .map_err(|_| err("bad number"))?;
                    let [x, y, z] = v[..] else { return Err(err("three numbers expected")) };
                    if line.starts_with("vn") {
                        normals.push(Vec3::new(x, y, z));
                    } else {
                        positions.push(Vec3::new(x, y, z));
                    }
                }
                Some("f") => {
                    let mut corners = Vec::new();
                    for word in words {
                        let mut parts = word.split('/');
                        let index =
                            |s: Option<&str>, len: usize| -> Result<Option<usize>, ObjError> {
                                match s.filter(|s| !s.is_empty()) {
                                    None => Ok(None),
                                    Some(s) => {
                                        let n: usize = s.parse().map_err(|_| err("bad index"))?;
                                        if n == 0 || n > len {
                                            Err(err("index out of range"))
                                        } else {
                                            Ok(Some(n - 1))
                                        }
                                    }
                                }
                            };
                        let v = index(parts.next(), positions.len())?
                            .ok_or_else(|| err("vertex index expected"))?;
                        let _texture = parts.next();
                        let n = index(parts.next(), normals.len())?;
                        corners.push((v, n));
                    }
                    if corners.len() < 3 {
                        return Err(err("a face needs three corners"));
                    }
                    let flat = (positions[corners[1].0] - positions[corners[0].0])
                        .cross(positions[corners[2].0] - positions[corners[0].0])
                        .normalize_or_zero();
                    let base = gpu_count(mesh.positions.len());
                    for (v, n) in &corners {
                        mesh.positions.push(positions[*v]);
                        mesh.normals.push(n.map_or(flat, |n| normals[n]));
                    }
                    for k in 1..gpu_count(corners.len()) - 1 {
                        mesh.indices.extend([base, base + k, base + k + 1]);
                    }
                }
                _ => {}
            }
        }
        Ok(mesh)
    }

    /// The mesh as OBJ text (positions, normals, faces `v//vn`), with a comment line first.
    #[must_use]
    pub fn to_obj(&self, comment: &str) -> String {
        let mut out = String::new();
        for line in comment.lines() {
            let _ = writeln!(out, "# {line}");
        }
        let r = |v: f32| (v * 1e5).round() / 1e5 + 0.0;
        for p in &self.positions {
            let _ = writeln!(out, "v {} {} {}", r(p.x), r(p.y), r(p.z));
        }
        for n in &self.normals {
            let _ = writeln!(out, "vn {} {} {}", r(n.x), r(n.y), r(n.z));
        }
        for t in self.indices.chunks_exact(3) {
            let _ = writeln!(
                out,
                "f {a}//{a} {b}//{b} {c}//{c}",
                a = t[0] + 1,
                b = t[1] + 1,
                c = t[2] + 1
            );
        }
        out
    }

    /// Adds another mesh, transformed.
    pub fn append(&mut self, other: &Self, transform: Mat4) {
        let base = gpu_count(self.positions.len());
        self.positions.extend(other.positions.iter().map(|p| transform.transform_point3(*p)));
        self.normals.extend(
            other.normals.iter().map(|n| transform.transform_vector3(*n).normalize_or_zero()),
        );
        self.indices.extend(other.indices.iter().map(|i| base + i));
    }

    /// A unit sphere (radius 1) of `rings` × `segments`.
    #[must_use]
    pub fn sphere(rings: u32, segments: u32) -> Self {
        let mut mesh = Self::default();
        for r in 0..=rings {
            let phi = std::f32::consts::PI * r as f32 / rings as f32;
            for s in 0..=segments {
                let theta = TAU * s as f32 / segments as f32;
                let n = Vec3::new(phi.sin() * theta.cos(), phi.sin() * theta.sin(), phi.cos());
                mesh.positions.push(n);
                mesh.normals.push(n);
            }
        }
        let row = segments + 1;
        for r in 0..rings {
            for s in 0..segments {
                let (a, b) = (r * row + s, (r + 1) * row + s);
                mesh.indices.extend([a, b, a + 1, a + 1, b, b + 1]);
            }
        }
        mesh
    }

    /// A closed cylinder along +Z from z = 0 to z = 1, radius 1, or a cone (`top_radius` 0).
    #[must_use]
    pub fn frustum(segments: u32, top_radius: f32) -> Self {
        let mut mesh = Self::default();
        let slope = 1.0 - top_radius;
        for s in 0..=segments {
            let theta = TAU * s as f32 / segments as f32;
            let (c, si) = (theta.cos(), theta.sin());
            let normal = Vec3::new(c, si, slope).normalize();
            mesh.positions
                .extend([Vec3::new(c, si, 0.0), Vec3::new(c * top_radius, si * top_radius, 1.0)]);
            mesh.normals.extend([normal, normal]);
        }
        for s in 0..segments {
            let a = 2 * s;
            mesh.indices.extend([a, a + 2, a + 1]);
            // A cone's top is one point: its second triangle would have no area.
            if top_radius > 0.0 {
                mesh.indices.extend([a + 1, a + 2, a + 3]);
            }
        }
        for (z, radius, normal) in [(0.0, 1.0, -Vec3::Z), (1.0, top_radius, Vec3::Z)] {
            if radius == 0.0 {
                continue;
            }
            let centre = gpu_count(mesh.positions.len());
            mesh.positions.push(Vec3::new(0.0, 0.0, z));
            mesh.normals.push(normal);
            for s in 0..=segments {
                let theta = TAU * s as f32 / segments as f32;
                mesh.positions.push(Vec3::new(theta.cos() * radius, theta.sin() * radius, z));
                mesh.normals.push(normal);
            }
            for s in 0..segments {
                let (a, b) = (centre + 1 + s, centre + 2 + s);
                if normal.z > 0.0 {
                    mesh.indices.extend([centre, a, b]);
                } else {
                    mesh.indices.extend([centre, b, a]);
                }
            }
        }
        mesh
    }

    /// A box from −1 to 1 on each axis, with flat faces.
    #[must_use]
    pub fn cube() -> Self {
        let mut mesh = Self::default();
        for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
            for sign in [1.0f32, -1.0] {
                let n = axis * sign;
                let u = if axis == Vec3::Z { Vec3::X } else { Vec3::Z.cross(axis) } * sign;
                let v = n.cross(u);
                let base = gpu_count(mesh.positions.len());
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    mesh.positions.push(n + u * a + v * b);
                    mesh.normals.push(n);
                }
                mesh.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
            }
        }
        mesh
    }

    /// An arrow along +Z of length 1: a shaft and a head.
    #[must_use]
    pub fn arrow() -> Self {
        Self::arrow_of(12, 16, true)
    }

    /// The same arrow in a few triangles (12 against 80), for an arrow a few pixels across,
    /// where the finer one's facets and the shaft's ends cannot be seen and only cost the
    /// rasteriser: a three-sided shaft without ends, a three-sided head. lavapipe pays by the
    /// triangle and the 4×4 block it touches: a five-sided head (16 triangles) cost the busy
    /// scene's 3 000 arrows 6 ms more a frame.
    #[must_use]
    pub fn arrow_coarse() -> Self {
        Self::arrow_of(3, 3, false)
    }

    fn arrow_of(shaft: u32, head: u32, shaft_ends: bool) -> Self {
        let mut mesh = Self::default();
        let mut rod = Self::frustum(shaft, 1.0);
        if !shaft_ends {
            // The rod's two end discs are its last 2 × `shaft` triangles.
            rod.indices.truncate(rod.indices.len() - 6 * shaft as usize);
        }
        mesh.append(&rod, Mat4::from_scale(Vec3::new(0.035, 0.035, 0.78)));
        mesh.append(
            &Self::frustum(head, 0.0),
            Mat4::from_translation(Vec3::Z * 0.78) * Mat4::from_scale(Vec3::new(0.09, 0.09, 0.22)),
        );
        mesh
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn obj_round_trip_keeps_the_triangles() {
        let cube = Mesh::cube();
        let back = Mesh::from_obj(&cube.to_obj("a cube")).unwrap();
        assert_eq!(back.indices.len(), cube.indices.len());
        // The reader gives each face corner its own vertex: compare triangle by triangle.
        for (t, u) in back.indices.chunks_exact(3).zip(cube.indices.chunks_exact(3)) {
            for k in 0..3 {
                let (a, b) = (back.positions[t[k] as usize], cube.positions[u[k] as usize]);
                assert!((a - b).length() < 1e-4);
                assert!(
                    (back.normals[t[k] as usize] - cube.normals[u[k] as usize]).length() < 1e-4
                );
            }
        }
    }

    #[test]
    fn faces_outward() {
        for mesh in [Mesh::cube(), Mesh::sphere(8, 12), Mesh::frustum(10, 0.5)] {
            for t in mesh.indices.chunks_exact(3) {
                let (a, b, c) = (
                    mesh.positions[t[0] as usize],
                    mesh.positions[t[1] as usize],
                    mesh.positions[t[2] as usize],
                );
                let face = (b - a).cross(c - a);
                if face.length() > 1e-6 {
                    assert!(face.dot(mesh.normals[t[0] as usize]) > 0.0, "a triangle winds inward");
                }
            }
        }
    }

    #[test]
    fn the_coarse_arrow_is_the_same_arrow_in_fewer_triangles() {
        let (fine, coarse) = (Mesh::arrow(), Mesh::arrow_coarse());
        assert_eq!((fine.indices.len() / 3, coarse.indices.len() / 3), (80, 12));
        for mesh in [&fine, &coarse] {
            let top = mesh.positions.iter().map(|p| p.z).fold(f32::MIN, f32::max);
            let wide = mesh.positions.iter().map(|p| p.x.hypot(p.y)).fold(0.0, f32::max);
            assert!((top - 1.0).abs() < 1e-6 && (wide - 0.09).abs() < 1e-6);
        }
    }

    #[test]
    fn a_bad_obj_names_its_line() {
        let err = Mesh::from_obj("v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap_err();
        assert_eq!(err, ObjError { line: 3, reason: "index out of range".into() });
    }
}
