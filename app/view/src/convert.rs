//! From the kinematics' f64 nalgebra types to the renderer's f32 glam types: the one place where
//! precision is given up, on purpose (a view needs no more than a micrometre at 10 m).
#![allow(clippy::cast_possible_truncation)] // f64 → f32 at the view's boundary is the point

use glam::{Mat4, Quat, Vec3};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};

/// A point.
#[must_use]
pub fn point(p: &Point3<f64>) -> Vec3 {
    Vec3::new(p.x as f32, p.y as f32, p.z as f32)
}

/// A vector.
#[must_use]
pub fn vector(v: &Vector3<f64>) -> Vec3 {
    Vec3::new(v.x as f32, v.y as f32, v.z as f32)
}

/// A rotation.
#[must_use]
pub fn rotation(q: &UnitQuaternion<f64>) -> Quat {
    Quat::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32).normalize()
}

/// A rigid transform.
#[must_use]
pub fn transform(iso: &Isometry3<f64>) -> Mat4 {
    let m = iso.to_homogeneous();
    Mat4::from_cols_array(&std::array::from_fn(|i| m[(i % 4, i / 4)] as f32))
}

/// Millimetres (f64) to metres (f32).
#[must_use]
pub fn mm(v: &Vector3<f64>) -> Vec3 {
    vector(&(v / 1000.0))
}

/// A length or a size, to f32.
#[must_use]
pub fn scalar(v: f64) -> f32 {
    v as f32
}
