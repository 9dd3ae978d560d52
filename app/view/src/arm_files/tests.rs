//! The arm's look from its URDF's files: bodies, formats, bounds, simplification.

#![allow(clippy::unwrap_used)]

use super::*;
use crate::robot::urdf::{from_urdf as arm_from_urdf, to_urdf};

/// A binary STL of one triangle in the xy plane, millimetres.
fn binary_stl() -> Vec<u8> {
    let mut bytes = vec![0u8; 80];
    bytes.extend(1u32.to_le_bytes());
    for v in [[0.0f32, 0.0, 1.0], [0.0, 0.0, 0.0], [100.0, 0.0, 0.0], [0.0, 100.0, 0.0]] {
        for x in v {
            bytes.extend(x.to_le_bytes());
        }
    }
    bytes.extend([0, 0]);
    bytes
}

const ASCII_STL: &str = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n\
                         vertex 0 1 0\nendloop\nendfacet\nendsolid t\n";

/// The shipped arm's URDF with visuals: a mesh on link 2 (scaled from mm), an ASCII STL and a
/// box on link 3; the other links have none.
fn arm() -> (ArmModel, String) {
    let model = ArmModel::rv80().unwrap();
    let text = to_urdf(&model)
        .replace(
            "<link name=\"link_2\"/>",
            "<link name=\"link_2\"><visual><geometry><mesh filename=\"package://arm/l2.stl\" \
             scale=\"0.001 0.001 0.001\"/></geometry></visual></link>",
        )
        .replace(
            "<link name=\"link_3\"/>",
            "<link name=\"link_3\"><visual><geometry><mesh filename=\"l3.stl\"/></geometry>\
             </visual><visual><origin xyz=\"0 0 0.5\" rpy=\"0 0 0\"/><geometry><box \
             size=\"0.2 0.4 0.6\"/></geometry></visual></link>",
        );
    let loaded = arm_from_urdf(&text, &model).unwrap();
    (loaded, text)
}

fn files(name: &str) -> Result<(String, Vec<u8>), String> {
    match name {
        "package://arm/l2.stl" => Ok(("l2.stl".to_owned(), binary_stl())),
        "l3.stl" => Ok(("l3.stl".to_owned(), ASCII_STL.as_bytes().to_vec())),
        "broken.stl" => Ok(("broken.dae".to_owned(), b"<COLLADA><oops".to_vec())),
        other => Err(format!("{other}: no such file")),
    }
}

fn bounds(mesh: &Mesh) -> (Vec3, Vec3) {
    mesh.positions.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| {
        (lo.min(*p), hi.max(*p))
    })
}

#[test]
fn each_body_gets_its_links_files_and_shapes_and_the_others_their_generated_one() {
    let (model, text) = arm();
    let look = from_urdf(&model, &text, &mut files).unwrap();
    assert_eq!(look.visuals, 3);
    assert_eq!(look.generated, vec![0, 1, 4, 5, 6]);
    // Link 2: the STL's triangle scaled from millimetres.
    let (lo, hi) = bounds(&look.meshes[2]);
    assert!(lo.abs_diff_eq(Vec3::ZERO, 1e-6) && hi.abs_diff_eq(Vec3::new(0.1, 0.1, 0.0), 1e-6));
    assert_eq!(look.meshes[2].indices.len(), 3);
    // Link 3: the ASCII triangle and the box 0.5 up.
    let (lo, hi) = bounds(&look.meshes[3]);
    assert!(lo.abs_diff_eq(Vec3::new(-0.1, -0.2, 0.0), 1e-6), "{lo}");
    assert!(hi.abs_diff_eq(Vec3::new(1.0, 1.0, 0.8), 1e-6), "{hi}");
    assert_eq!(look.meshes[3].indices.len(), 3 + 36, "flat: every triangle its own vertices");
    // A body with none: the generated shape.
    assert_eq!(look.meshes[1], arm_meshes::generate(&model)[1]);
}

#[test]
fn a_file_missing_or_not_a_mesh_names_its_link_and_file() {
    let (model, text) = arm();
    let missing = text.replace("l3.stl", "gone.stl");
    let err = from_urdf(&model, &missing, &mut files).err().unwrap().to_string();
    assert!(err.contains("link link_3") && err.contains("gone.stl: no such file"), "{err}");
    let broken = text.replace("l3.stl", "broken.stl");
    let err = from_urdf(&model, &broken, &mut files).err().unwrap().to_string();
    assert!(err.contains("link link_3") && err.contains("broken.dae"), "{err}");
}

#[test]
fn a_dense_body_is_simplified_to_the_views_budget_keeping_its_extent() {
    let dense = Mesh::sphere(300, 600);
    assert!(dense.indices.len() / 3 > 300_000);
    let light = simplify(&dense, VIEW_TRIANGLES);
    assert!(light.indices.len() / 3 <= VIEW_TRIANGLES, "{}", light.indices.len() / 3);
    assert!(light.indices.len() / 3 > VIEW_TRIANGLES / 4, "not more than it needs");
    let ((lo, hi), (dlo, dhi)) = (bounds(&light), bounds(&dense));
    assert!(lo.abs_diff_eq(dlo, 0.02) && hi.abs_diff_eq(dhi, 0.02), "{lo} {hi}");
}

#[test]
fn a_mirrored_mesh_faces_outwards() {
    let (model, text) = arm();
    let mirrored = text.replace("scale=\"0.001 0.001 0.001\"", "scale=\"0.001 0.001 -0.001\"");
    let look = from_urdf(&model, &mirrored, &mut files).unwrap();
    // The triangle faced +z; mirrored in z its outside faces −z (its winding turned back, else
    // the mirror would draw it inside out).
    let n = look.meshes[2].normals[0];
    assert!(n.abs_diff_eq(-Vec3::Z, 1e-6), "{n}");
}

/// A SketchUp-like document: a unit of millimetres, one square geometry as a polylist, placed
/// twice through `library_nodes` — once moved by a matrix, once turned about z by 90°.
const COLLADA: &str = r##"<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit meter="0.001" name="millimetre"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="square"><mesh>
      <source id="square-pos"><float_array id="a" count="12">0 0 0 100 0 0 100 100 0 0 100 0</float_array>
        <technique_common><accessor source="#a" count="4" stride="3"/></technique_common></source>
      <vertices id="square-v"><input semantic="POSITION" source="#square-pos"/></vertices>
      <polylist count="1"><input semantic="VERTEX" source="#square-v" offset="0"/>
        <input semantic="NORMAL" source="#n" offset="1"/>
        <vcount>4</vcount><p>0 0 1 0 2 0 3 0</p></polylist>
    </mesh></geometry>
  </library_geometries>
  <library_nodes><node id="part"><instance_geometry url="#square"/></node></library_nodes>
  <library_visual_scenes><visual_scene id="scene">
    <node><matrix>1 0 0 1000 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_node url="#part"/></node>
    <node><rotate>0 0 1 90</rotate><instance_node url="#part"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>"##;

#[test]
fn collada_places_instanced_nodes_by_their_transforms_in_its_unit() {
    let mesh = collada::read(COLLADA.as_bytes(), 1000).unwrap();
    assert_eq!(mesh.indices.len(), 2 * 2 * 3, "two squares of two triangles");
    let (lo, hi) = bounds(&mesh);
    // Moved to x = 1 m (1000 mm), and turned to x in −0.1…0: metres, both.
    assert!(lo.abs_diff_eq(Vec3::new(-0.1, 0.0, 0.0), 1e-5), "{lo}");
    assert!(hi.abs_diff_eq(Vec3::new(1.1, 0.1, 0.0), 1e-5), "{hi}");
    let cycle = COLLADA.replace(
        "<node id=\"part\"><instance_geometry url=\"#square\"/>",
        "<node id=\"part\"><instance_node url=\"#part\"/>",
    );
    let err = collada::read(cycle.as_bytes(), 1000).unwrap_err();
    assert!(err.contains("cycle"), "{err}");
    let bad = COLLADA.replace("<p>0 0 1 0 2 0 3 0</p>", "<p>0 0 1 0 2 0 9 0</p>");
    let err = collada::read(bad.as_bytes(), 1000).unwrap_err();
    assert!(err.contains("past its 4 positions"), "{err}");
    // Instanced past the budget: refused before it is made.
    let err = collada::read(COLLADA.as_bytes(), 5).unwrap_err();
    assert!(err.contains("more than 5 triangles"), "{err}");
}
