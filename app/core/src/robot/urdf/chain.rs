//! The arm's serial chain found in a URDF's tree of links, as the makers and ROS-Industrial write
//! them: from the root link, the one path of moving joints; fixed joints along it (a `world` link
//! above the base, links between two joints) folded into the next joint's origin; side branches
//! of fixed joints only (the `base` frame beside joint 1, a `Link1` frame) left out; after the
//! sixth joint, the flange `tool0` (else `flange`) reached through fixed joints. Refused in words:
//! a tree with two chains of moving joints, fewer or more than six (the seventh axis named), a
//! prismatic, continuous (no limits) or floating joint in the chain.

use std::collections::HashMap;

use nalgebra::Isometry3;

use crate::robot::model::isometry_xyz_rpy;

/// The chain: its six moving joints, each with its origin from the last one's frame (the fixed
/// joints before it folded in), and the flange in link 6's frame.
pub(super) struct Chain<'a> {
    /// The six joints and their origins.
    pub joints: Vec<(&'a urdf_rs::Joint, Isometry3<f64>)>,
    /// The flange in link 6's frame.
    pub flange: Isometry3<f64>,
}

/// The flange links looked for after the sixth joint, in order.
const FLANGES: [&str; 2] = ["tool0", "flange"];

/// Each link's child joints, and whether a link's subtree holds a moving joint.
struct Tree<'a> {
    children: HashMap<&'a str, Vec<&'a urdf_rs::Joint>>,
}

impl<'a> Tree<'a> {
    fn new(robot: &'a urdf_rs::Robot) -> Self {
        let mut children: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        for j in &robot.joints {
            children.entry(j.parent.link.as_str()).or_default().push(j);
        }
        Self { children }
    }

    fn children(&self, link: &str) -> &[&'a urdf_rs::Joint] {
        self.children.get(link).map_or(&[], Vec::as_slice)
    }

    /// Whether `joint` moves or leads to one that does (`depth` bounds a malformed cycle).
    fn moves(&self, joint: &urdf_rs::Joint, depth: usize) -> bool {
        !matches!(joint.joint_type, urdf_rs::JointType::Fixed)
            || (depth > 0
                && self.children(&joint.child.link).iter().any(|j| self.moves(j, depth - 1)))
    }

    /// The flange after link 6: the first of [`FLANGES`] reached through fixed joints, in link
    /// 6's frame.
    fn flange(&self, link: &str, depth: usize) -> Option<(usize, Isometry3<f64>)> {
        let mut best: Option<(usize, Isometry3<f64>)> = None;
        for j in self.children(link) {
            if !matches!(j.joint_type, urdf_rs::JointType::Fixed) || depth == 0 {
                continue;
            }
            let here = origin(j);
            let found = FLANGES
                .iter()
                .position(|f| *f == j.child.link)
                .map(|rank| (rank, here))
                .into_iter()
                .chain(self.flange(&j.child.link, depth - 1).map(|(r, at)| (r, here * at)));
            for (rank, at) in found {
                if best.is_none_or(|(b, _)| rank < b) {
                    best = Some((rank, at));
                }
            }
        }
        best
    }
}

fn origin(j: &urdf_rs::Joint) -> Isometry3<f64> {
    isometry_xyz_rpy(*j.origin.xyz, *j.origin.rpy)
}

/// The arm's chain from `root`.
///
/// # Errors
/// Why the tree is not one arm of six revolute joints, in words.
pub(super) fn chain<'a>(robot: &'a urdf_rs::Robot, root: &str) -> Result<Chain<'a>, String> {
    let tree = Tree::new(robot);
    let depth = robot.joints.len();
    let mut link = root.to_owned();
    let mut pending = Isometry3::identity();
    let mut joints = Vec::new();
    while joints.len() < 6 {
        let moving: Vec<&urdf_rs::Joint> =
            tree.children(&link).iter().copied().filter(|j| tree.moves(j, depth)).collect();
        let joint = match moving.as_slice() {
            [] => break,
            [one] => *one,
            several => {
                let names: Vec<&str> = several.iter().map(|j| j.name.as_str()).collect();
                return Err(format!(
                    "link {link} branches into {} chains of moving joints ({}): the arm must be \
                     one serial chain",
                    several.len(),
                    names.join(", ")
                ));
            }
        };
        let at = pending * origin(joint);
        match joint.joint_type {
            urdf_rs::JointType::Fixed => pending = at,
            urdf_rs::JointType::Revolute => {
                joints.push((joint, at));
                pending = Isometry3::identity();
            }
            urdf_rs::JointType::Continuous => {
                return Err(format!(
                    "joint {} is continuous (it has no limits): the arm's joints must be revolute, \
                     with their limits",
                    joint.name
                ));
            }
            urdf_rs::JointType::Prismatic => {
                return Err(format!(
                    "joint {} is prismatic: the arm must be six revolute joints in series",
                    joint.name
                ));
            }
            _ => {
                return Err(format!(
                    "joint {} is floating, planar or spherical: the arm must be six revolute \
                     joints in series",
                    joint.name
                ));
            }
        }
        link.clone_from(&joint.child.link);
    }
    if joints.len() < 6 {
        return Err(format!(
            "the chain from {root} has {} revolute joints: the arm must be six revolute joints in series",
            joints.len()
        ));
    }
    // A seventh axis in series (a redundant arm) is refused; a gripper's joints (prismatic
    // fingers, mimicking joints, or several branches) after the sixth are not part of the arm.
    let after: Vec<&urdf_rs::Joint> =
        tree.children(&link).iter().copied().filter(|j| tree.moves(j, depth)).collect();
    if let [next] = after.as_slice()
        && let Some(seventh) = seventh_axis(&tree, next, depth)
    {
        return Err(format!(
            "a seventh moving joint ({seventh}) follows the sixth: arms of seven axes (redundant, \
             as the LBR iiwa) are not supported; the arm must be six revolute joints in series"
        ));
    }
    let flange = tree.flange(&link, depth).map_or_else(Isometry3::identity, |(_, at)| at);
    Ok(Chain { joints, flange })
}

/// The name of the revolute joint that `next` is or leads to through fixed joints alone, if it
/// is not a gripper's (mimicking another).
fn seventh_axis(tree: &Tree<'_>, next: &urdf_rs::Joint, depth: usize) -> Option<String> {
    match next.joint_type {
        urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
            next.mimic.is_none().then(|| next.name.clone())
        }
        urdf_rs::JointType::Fixed if depth > 0 => {
            let moving: Vec<&urdf_rs::Joint> = tree
                .children(&next.child.link)
                .iter()
                .copied()
                .filter(|j| tree.moves(j, depth))
                .collect();
            match moving.as_slice() {
                [one] => seventh_axis(tree, one, depth - 1),
                _ => None,
            }
        }
        _ => None,
    }
}
