//! The OBJ reader and the decomposition, on the shipped bracket (an L: not convex) and on files
//! that are wrong in each way the reader tells apart.

use std::path::{Path, PathBuf};

use nalgebra::Vector3;

use super::{MeshError, decompose, encloses_volume, hull_triangles, read_obj};

fn bracket() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cell/bracket.obj")
}

/// Whether `p` lies inside the hull of `piece` (or within `slack` mm of it).
fn inside(piece: &[Vector3<f64>], p: &Vector3<f64>, slack: f64) -> bool {
    let hull = hull_triangles(piece).unwrap();
    let (v, t) = (hull.vertices, hull.triangles);
    let centre = v.iter().sum::<Vector3<f64>>() / v.len() as f64;
    t.iter().all(|[a, b, c]| {
        let (a, b, c) = (v[*a as usize], v[*b as usize], v[*c as usize]);
        let mut n = (b - a).cross(&(c - a)).normalize();
        if n.dot(&(a - centre)) < 0.0 {
            n = -n;
        }
        n.dot(&(p - a)) <= slack
    })
}

#[test]
fn the_bracket_is_read_and_decomposed_into_pieces_that_leave_its_notch_empty() {
    let mesh = read_obj(&bracket()).unwrap();
    assert_eq!(mesh.vertices.len(), 12);
    // 4 + 4 triangles on the ends, 6 quads fanned into 2 each.
    assert_eq!(mesh.triangles.len(), 20);
    let pieces = decompose(&mesh, "bracket.obj").unwrap();
    assert!(pieces.len() >= 2, "an L is two convex pieces at least, got {}", pieces.len());
    assert!(pieces.iter().all(|p| encloses_volume(p)));
    // Every vertex of every piece is a point of the bracket's box (the exact hulls use the
    // mesh's own geometry).
    for v in pieces.iter().flatten() {
        assert!(v.x > -0.5 && v.x < 400.5 && v.y.abs() < 100.5 && v.z > -0.5 && v.z < 400.5, "{v}");
    }
    // The notch above the foot and beside the upright is free; the hull of the whole would
    // fill it.
    let notch = Vector3::new(200.0, 0.0, 200.0);
    assert!(pieces.iter().all(|p| !inside(p, &notch, 0.0)), "the notch is filled");
    let all: Vec<Vector3<f64>> = pieces.iter().flatten().copied().collect();
    assert!(inside(&all, &notch, 0.0));
    // And the solid is covered: points of the foot and of the upright are in some piece.
    for solid in [Vector3::new(350.0, 50.0, 50.0), Vector3::new(50.0, -50.0, 350.0)] {
        assert!(pieces.iter().any(|p| inside(p, &solid, 0.5)), "{solid} is not covered");
    }
}

fn write(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("teleassist-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn files_that_are_not_meshes_are_refused_in_words() {
    let missing = read_obj(Path::new("/nonexistent/part.obj")).unwrap_err();
    assert!(matches!(missing, MeshError::Read { .. }), "{missing}");
    assert!(missing.to_string().starts_with("cannot read /nonexistent/part.obj: "), "{missing}");
    let cases = [
        ("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "has no faces"),
        ("badv.obj", "v 0 zero 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "a vertex (v line) does not parse"),
        ("badf.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "missing vertex"),
        ("far.obj", "v 0 0 0\nv 1e9 0 0\nv 0 1 0\nf 1 2 3\n", "more than 100 m out"),
    ];
    for (name, text, why) in cases {
        let err = read_obj(&write(name, text)).unwrap_err().to_string();
        assert!(err.contains(why), "{name}: {err}");
        assert!(err.contains(name), "{name}: {err}");
    }
    // Not plain files: a device that never ends, a folder.
    #[cfg(unix)]
    {
        let dev = read_obj(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(dev.contains("it is not a plain file"), "{dev}");
    }
    let folder = read_obj(&std::env::temp_dir()).unwrap_err().to_string();
    assert!(folder.contains("it is not a plain file"), "{folder}");
    // A material library is not followed, wherever it points.
    let tetra = "mtllib /dev/zero\nv 0 0 0\nv 100 0 0\nv 0 100 0\nv 0 0 100\nusemtl steel\n\
                 f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    let mesh = read_obj(&write("tetra.obj", tetra)).unwrap();
    assert_eq!((mesh.vertices.len(), mesh.triangles.len()), (4, 4));
    // A single flat triangle reads, and encloses nothing.
    let flat = read_obj(&write("flat.obj", "v 0 0 0\nv 100 0 0\nv 0 100 0\nf 1 2 3\n")).unwrap();
    let err = decompose(&flat, "flat.obj").unwrap_err();
    assert_eq!(err, MeshError::Flat { path: "flat.obj".to_owned() });
    assert!(!encloses_volume(&flat.vertices));
}
