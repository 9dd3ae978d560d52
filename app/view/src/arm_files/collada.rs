//! COLLADA (.dae) as robot makers' CAD and SketchUp export it for URDFs: the geometries'
//! triangles, polylists and polygons (fans from their first vertex), placed by the visual scene's
//! node tree — `matrix`, `translate`, `rotate` and `scale` in order, nested nodes, and nodes
//! instanced from `library_nodes` (`instance_node`, which SketchUp writes for every part) — and
//! the document's unit; within a budget of triangles and of instances, so that a hostile file
//! cannot multiply a geometry past memory. Colours, textures, `up_axis` (ROS's viewers take the
//! geometry as Z up too), `lookat`, `skew`, `trifans` and `tristrips` are left out.

use std::collections::HashMap;

use glam::{Mat4, Vec3};
use roxmltree::{Document, Node};
use teleassist_render::Mesh;

/// How deep nodes may nest (instanced nodes included): a cycle is an error, not a hang.
const DEPTH: usize = 64;
/// The most nodes and instances visited: instancing that multiplies past it is refused.
const VISITS: usize = 1_000_000;

/// What placing the scene's nodes has made so far, and what it may still make.
struct Placing {
    out: Mesh,
    /// Triangles (and vertices) it may hold.
    budget: usize,
    visits: usize,
}

/// The triangles of a COLLADA document, in metres, at most `budget` of them (and of vertices).
///
/// # Errors
/// A sentence: not XML, not COLLADA, an index or a number that does not read, more than
/// `budget` triangles or vertices, or nodes instanced past bounds.
pub fn read(bytes: &[u8], budget: usize) -> Result<Mesh, String> {
    let text = std::str::from_utf8(bytes).map_err(|_| "not UTF-8 text".to_owned())?;
    let doc = Document::parse(text).map_err(|e| format!("not XML ({e})"))?;
    let root = doc.root_element();
    if root.tag_name().name() != "COLLADA" {
        return Err("not a COLLADA document".to_owned());
    }
    let unit = child(root, "asset")
        .and_then(|a| child(a, "unit"))
        .and_then(|u| u.attribute("meter"))
        .and_then(|m| m.parse::<f32>().ok())
        .filter(|m| m.is_finite() && *m > 0.0)
        .unwrap_or(1.0);
    let ids: HashMap<&str, Node<'_, '_>> =
        root.descendants().filter_map(|n| n.attribute("id").map(|id| (id, n))).collect();
    let mut geometries: HashMap<&str, Mesh> = HashMap::new();
    for g in root.descendants().filter(|n| n.has_tag_name("geometry")) {
        if let (Some(id), Some(mesh)) = (g.attribute("id"), child(g, "mesh")) {
            geometries.insert(id, geometry(mesh, &ids)?);
        }
    }
    let scene = child(root, "scene")
        .and_then(|s| child(s, "instance_visual_scene"))
        .and_then(|i| target(i, &ids));
    let mut placing = Placing { out: Mesh::default(), budget, visits: 0 };
    let top = Mat4::from_scale(Vec3::splat(unit));
    match scene {
        Some(scene) => {
            for node in scene.children().filter(|n| n.has_tag_name("node")) {
                place(node, top, &ids, &geometries, &mut placing, 0)?;
            }
        }
        // No scene: every geometry where it is.
        None => {
            for mesh in geometries.values() {
                placing.add(mesh, top)?;
            }
        }
    }
    Ok(placing.out)
}

impl Placing {
    /// Adds `mesh` placed by `at`, within the budget (turned back where `at` mirrors it).
    fn add(&mut self, mesh: &Mesh, at: Mat4) -> Result<(), String> {
        let triangles = self.out.indices.len() / 3 + mesh.indices.len() / 3;
        let vertices = self.out.positions.len() + mesh.positions.len();
        if triangles.max(vertices) > self.budget {
            return Err(format!("more than {} triangles or vertices", self.budget));
        }
        let start = self.out.indices.len();
        self.out.append(mesh, at);
        if at.determinant() < 0.0 {
            for t in self.out.indices[start..].chunks_exact_mut(3) {
                t.swap(1, 2);
            }
        }
        Ok(())
    }
}

/// Adds the geometries under `node` to `out`, `parent` being the transform above it.
fn place<'a, 'i>(
    node: Node<'a, 'i>,
    parent: Mat4,
    ids: &HashMap<&str, Node<'a, 'i>>,
    geometries: &HashMap<&str, Mesh>,
    placing: &mut Placing,
    depth: usize,
) -> Result<(), String> {
    if depth > DEPTH {
        return Err(format!("its nodes nest deeper than {DEPTH} (a cycle?)"));
    }
    placing.visits += 1;
    if placing.visits > VISITS {
        return Err(format!("its nodes are instanced more than {VISITS} times"));
    }
    let mut at = parent;
    for t in node.children().filter(Node::is_element) {
        let name = t.tag_name().name();
        if !matches!(name, "matrix" | "translate" | "rotate" | "scale") {
            continue;
        }
        let v = floats(t.text().unwrap_or_default())?;
        let step = match (name, v.as_slice()) {
            ("matrix", m) if m.len() == 16 => Mat4::from_cols_array(&to_16(m)).transpose(),
            ("translate", [x, y, z]) => Mat4::from_translation(Vec3::new(*x, *y, *z)),
            ("rotate", [x, y, z, deg]) => {
                let axis =
                    Vec3::new(*x, *y, *z).try_normalize().ok_or("a <rotate> about no axis")?;
                Mat4::from_axis_angle(axis, deg.to_radians())
            }
            ("scale", [x, y, z]) => Mat4::from_scale(Vec3::new(*x, *y, *z)),
            _ => return Err(format!("a <{name}> of {} numbers", v.len())),
        };
        at *= step;
        if !at.is_finite() {
            return Err(format!("a <{name}> that makes the placement not finite"));
        }
    }
    for c in node.children().filter(Node::is_element) {
        match c.tag_name().name() {
            "node" => place(c, at, ids, geometries, placing, depth + 1)?,
            "instance_node" => {
                if let Some(n) = target(c, ids) {
                    place(n, at, ids, geometries, placing, depth + 1)?;
                }
            }
            "instance_geometry" => {
                let url = c.attribute("url").unwrap_or_default().trim_start_matches('#');
                if let Some(mesh) = geometries.get(url) {
                    placing.add(mesh, at)?;
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// One `<mesh>`'s triangles, indexed on its positions.
fn geometry<'a, 'i>(mesh: Node<'a, 'i>, ids: &HashMap<&str, Node<'a, 'i>>) -> Result<Mesh, String> {
    let mut out = Mesh::default();
    // The positions: the <vertices>' POSITION input, a <source>'s float array, 3 a vertex.
    let vertices = child(mesh, "vertices").ok_or("a mesh without <vertices>")?;
    let position = vertices
        .children()
        .find(|i| i.has_tag_name("input") && i.attribute("semantic") == Some("POSITION"))
        .and_then(|i| target_of(i.attribute("source"), ids))
        .ok_or("a mesh without positions")?;
    let array = child(position, "float_array").ok_or("positions without a <float_array>")?;
    let stride = child(position, "technique_common")
        .and_then(|t| child(t, "accessor"))
        .and_then(|a| a.attribute("stride"))
        .and_then(|s| s.parse::<usize>().ok())
        .unwrap_or(3)
        .max(3);
    let values = floats(array.text().unwrap_or_default())?;
    out.positions = values.chunks_exact(stride).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
    if out.positions.iter().any(|p| !p.is_finite()) {
        return Err("a position that is not a finite number".to_owned());
    }
    out.normals = vec![Vec3::Z; out.positions.len()];
    let count = out.positions.len();
    for prim in mesh.children().filter(Node::is_element) {
        let kind = prim.tag_name().name();
        if !matches!(kind, "triangles" | "polylist" | "polygons") {
            continue;
        }
        let inputs: Vec<Node<'_, '_>> =
            prim.children().filter(|i| i.has_tag_name("input")).collect();
        let offset = |i: &Node<'_, '_>| i.attribute("offset").and_then(|o| o.parse::<usize>().ok());
        let width = inputs.iter().filter_map(offset).max().map_or(1, |m| m + 1);
        let vertex = inputs
            .iter()
            .find(|i| i.attribute("semantic") == Some("VERTEX"))
            .and_then(offset)
            .unwrap_or(0);
        let polygons: Vec<Vec<u32>> = match kind {
            "triangles" => {
                let p = indices(child(prim, "p"), width, vertex)?;
                p.chunks_exact(3).map(<[u32]>::to_vec).collect()
            }
            "polylist" => {
                let p = indices(child(prim, "p"), width, vertex)?;
                let counts = child(prim, "vcount").map(|v| v.text().unwrap_or_default());
                let mut at: usize = 0;
                let mut out = Vec::new();
                for n in counts.unwrap_or_default().split_whitespace() {
                    let n: usize = n.parse().map_err(|_| format!("a vcount of {n}"))?;
                    let end = at.checked_add(n).ok_or("a vcount past any polylist")?;
                    let polygon = p.get(at..end).ok_or("a polylist shorter than its vcount")?;
                    out.push(polygon.to_vec());
                    at += n;
                }
                out
            }
            _ => prim
                .children()
                .filter(|c| c.has_tag_name("p"))
                .map(|p| indices(Some(p), width, vertex))
                .collect::<Result<_, _>>()?,
        };
        for polygon in polygons {
            if polygon.iter().any(|&i| i as usize >= count) {
                return Err(format!("an index past its {count} positions"));
            }
            for k in 1..polygon.len().saturating_sub(1) {
                out.indices.extend([polygon[0], polygon[k], polygon[k + 1]]);
            }
        }
    }
    Ok(out)
}

/// The vertex indices of a `<p>`: every `width`-th number from `offset`.
fn indices(p: Option<Node<'_, '_>>, width: usize, offset: usize) -> Result<Vec<u32>, String> {
    let text = p.and_then(|p| p.text()).unwrap_or_default();
    text.split_whitespace()
        .skip(offset)
        .step_by(width.max(1))
        .map(|n| n.parse::<u32>().map_err(|_| format!("an index of {n}")))
        .collect()
}

fn floats(text: &str) -> Result<Vec<f32>, String> {
    text.split_whitespace()
        .map(|n| n.parse::<f32>().map_err(|_| format!("a number of {n}")))
        .collect()
}

fn to_16(m: &[f32]) -> [f32; 16] {
    std::array::from_fn(|i| m[i])
}

fn child<'a, 'input>(node: Node<'a, 'input>, name: &str) -> Option<Node<'a, 'input>> {
    node.children().find(|c| c.has_tag_name(name))
}

/// The element an `url` attribute (`#id`) points at.
fn target<'a, 'input>(
    node: Node<'a, 'input>,
    ids: &HashMap<&str, Node<'a, 'input>>,
) -> Option<Node<'a, 'input>> {
    target_of(node.attribute("url"), ids)
}

fn target_of<'a, 'input>(
    url: Option<&str>,
    ids: &HashMap<&str, Node<'a, 'input>>,
) -> Option<Node<'a, 'input>> {
    ids.get(url?.trim_start_matches('#')).copied()
}
