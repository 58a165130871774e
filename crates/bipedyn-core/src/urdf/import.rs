//! URDF → [`Model`].

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap, HashSet};
use std::path::Path;
use std::string::String;
use std::vec::Vec;

use super::scan;
use super::{FloatingBase, UrdfOptions};
use crate::error::{Error, Result};
use crate::math::{JointIndex, Matrix3, Real, Vector3};
use crate::model::{FrameKind, JointKind, JointLimits, JointSpec, Model, ModelBuilder};
use crate::spatial::{Inertia, SE3};

fn urdf(reason: String) -> Error {
    Error::Urdf { reason }
}

/// Reads a URDF document from a file; see [the module docs](super). [`Error::Urdf`] messages are prefixed
/// with the path.
pub fn from_file(path: impl AsRef<Path>, opts: &UrdfOptions) -> Result<Model> {
    let path = path.as_ref();
    let xml = std::fs::read_to_string(path)
        .map_err(|e| urdf(format!("cannot read '{}': {e}", path.display())))?;
    from_str(&xml, opts).map_err(|e| match e {
        Error::Urdf { reason } => urdf(format!("{}: {reason}", path.display())),
        other => other,
    })
}

/// Reads a URDF document; see [the module docs](super) for what is supported and the errors.
pub fn from_str(xml: &str, opts: &UrdfOptions) -> Result<Model> {
    let scanned = scan::scan(xml)?;
    let robot = urdf_rs::read_from_string(xml).map_err(|e| scan::diagnose(xml, &scanned, &e))?;
    // The pre-pass and urdf-rs see the same top-level elements; if they ever disagree, fall back to reading
    // every <limit> literally.
    let has_limit: Vec<bool> = if scanned.joints.len() == robot.joints.len() {
        scanned.joints.iter().map(|j| j.has_limit).collect()
    } else {
        vec![true; robot.joints.len()]
    };
    build(&robot, &has_limit, opts)
}

/// Where a URDF link ended up: on which model joint's body, and its placement in that joint's frame.
#[derive(Clone, Copy)]
struct Location {
    joint: JointIndex,
    placement: SE3,
}

/// A number of the URDF document (urdf-rs reads `f64`) as a [`Real`] (rounded to nearest with the feature
/// `f32`, where a magnitude beyond `f32::MAX` becomes infinite and fails the model's checks).
#[inline]
fn real(x: f64) -> Real {
    x as Real
}

fn pose(p: &urdf_rs::Pose) -> SE3 {
    SE3::from_rpy_xyz(p.rpy.0.map(real), p.xyz.0.map(real))
}

/// The inertia of a URDF link in its own frame, validated.
fn link_inertia(link: &urdf_rs::Link) -> Result<Inertia> {
    let ine = &link.inertial;
    let frame = pose(&ine.origin);
    let t = &ine.inertia;
    let tensor = Matrix3::new(
        real(t.ixx),
        real(t.ixy),
        real(t.ixz), //
        real(t.ixy),
        real(t.iyy),
        real(t.iyz), //
        real(t.ixz),
        real(t.iyz),
        real(t.izz),
    );
    // Check the numbers as written first, so that the message is about the URDF values.
    Inertia::new(real(ine.mass.value), frame.translation, tensor).validate(&link.name)?;
    let rotated = frame.rotation * tensor * frame.rotation.transpose();
    let inertia = Inertia::new(
        real(ine.mass.value),
        frame.translation,
        (rotated + rotated.transpose()) * 0.5,
    );
    inertia.validate(&link.name)?;
    Ok(inertia)
}

fn is_zero(i: &Inertia) -> bool {
    i.mass == 0.0 && i.inertia.iter().all(|&x| x == 0.0)
}

/// `base`, or `base_0`, `base_1`, … : the first not in `taken`.
fn unique_name(base: &str, taken: &HashSet<&str>) -> String {
    if !taken.contains(base) {
        return String::from(base);
    }
    (0..=taken.len())
        .map(|k| format!("{base}_{k}"))
        .find(|n| !taken.contains(n.as_str()))
        .unwrap_or_else(|| format!("{base}_{}", taken.len() + 1))
}

fn limits(j: &urdf_rs::Joint, has_limit: bool, continuous: bool) -> JointLimits {
    if !has_limit {
        return JointLimits::unlimited();
    }
    let l = &j.limit;
    let (lower, upper) = if continuous {
        (Real::NEG_INFINITY, Real::INFINITY)
    } else {
        (real(l.lower), real(l.upper))
    };
    JointLimits {
        lower,
        upper,
        velocity: real(l.velocity),
        effort: real(l.effort),
    }
}

fn build(robot: &urdf_rs::Robot, has_limit: &[bool], opts: &UrdfOptions) -> Result<Model> {
    if robot.links.is_empty() {
        return Err(urdf(String::from("the robot has no <link>")));
    }
    let link_index = index_links(&robot.links)?;
    let graph = Graph::connect(robot, link_index)?;
    graph.check_shared_names(robot)?;
    graph.check_cycles(robot)?;
    let root = graph.root(robot, opts)?;
    let mut tree = Tree::skeleton(robot, &graph, root, opts)?;
    tree.add_joints(robot, &graph, root, has_limit)?;
    tree.finish()
}

/// Names: every link named, no two alike. Returns the index of each link by name.
fn index_links(links: &[urdf_rs::Link]) -> Result<HashMap<&str, usize>> {
    let mut link_index: HashMap<&str, usize> = HashMap::with_capacity(links.len());
    for (k, l) in links.iter().enumerate() {
        if l.name.is_empty() {
            return Err(urdf(format!("link #{} has an empty name", k + 1)));
        }
        if link_index.insert(l.name.as_str(), k).is_some() {
            return Err(urdf(format!("two links are named '{}'", l.name)));
        }
    }
    Ok(link_index)
}

/// The links and joints of a URDF document as a graph (indices into `robot.links` and `robot.joints`).
struct Graph<'a> {
    link_index: HashMap<&'a str, usize>,
    joint_names: HashSet<&'a str>,
    /// For each link, the joint it is the child of (`None` for a root).
    parent_joint: Vec<Option<usize>>,
    /// For each joint, its parent link.
    parent_link: Vec<usize>,
    /// For each joint, its child link.
    child_link: Vec<usize>,
}

impl<'a> Graph<'a> {
    /// Structure: every joint named (uniquely) and connecting two existing links, every link the child of at
    /// most one joint.
    fn connect(robot: &'a urdf_rs::Robot, link_index: HashMap<&'a str, usize>) -> Result<Self> {
        let (links, joints) = (&robot.links, &robot.joints);
        let mut joint_names: HashSet<&str> = HashSet::with_capacity(joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
        let mut parent_link = Vec::with_capacity(joints.len());
        let mut child_link = Vec::with_capacity(joints.len());
        for (k, j) in joints.iter().enumerate() {
            if j.name.is_empty() {
                return Err(urdf(format!("joint #{} has an empty name", k + 1)));
            }
            if !joint_names.insert(j.name.as_str()) {
                return Err(urdf(format!("two joints are named '{}'", j.name)));
            }
            let p = *link_index.get(j.parent.link.as_str()).ok_or_else(|| {
                urdf(format!(
                    "joint '{}': parent link '{}' does not exist",
                    j.name, j.parent.link
                ))
            })?;
            let c = *link_index.get(j.child.link.as_str()).ok_or_else(|| {
                urdf(format!(
                    "joint '{}': child link '{}' does not exist",
                    j.name, j.child.link
                ))
            })?;
            if p == c {
                return Err(urdf(format!(
                    "cycle: joint '{}' connects link '{}' to itself",
                    j.name, j.parent.link
                )));
            }
            if let Some(other) = parent_joint[c] {
                return Err(urdf(format!(
                    "link '{}' is the child of two joints, '{}' and '{}' (a URDF must be a tree)",
                    links[c].name, joints[other].name, j.name
                )));
            }
            parent_joint[c] = Some(k);
            parent_link.push(p);
            child_link.push(c);
        }
        Ok(Self {
            link_index,
            joint_names,
            parent_joint,
            parent_link,
            child_link,
        })
    }

    /// Frame names are unique in a model (joint frames are named after joints, body frames after links), so a
    /// joint and a link may share a name only where they are one frame: a fixed joint and its own child link
    /// (bipedyn's export writes every extra frame that way), which import as one fixed frame.
    fn check_shared_names(&self, robot: &urdf_rs::Robot) -> Result<()> {
        for (k, j) in robot.joints.iter().enumerate() {
            if let Some(&l) = self.link_index.get(j.name.as_str()) {
                let own_fixed_child =
                    self.child_link[k] == l && matches!(j.joint_type, urdf_rs::JointType::Fixed);
                if !own_fixed_child {
                    return Err(urdf(format!(
                        "joint '{}' and link '{}' share a name: bipedyn names a frame after every joint \
                         and link, and frame names must be unique (rename one of them)",
                        j.name, robot.links[l].name
                    )));
                }
            }
        }
        Ok(())
    }

    /// Cycles: walk up from every link; 0 = not seen, 1 = on the current path, 2 = leads to a root.
    fn check_cycles(&self, robot: &urdf_rs::Robot) -> Result<()> {
        let (links, joints) = (&robot.links, &robot.joints);
        let mut state = vec![0u8; links.len()];
        let mut path: Vec<usize> = Vec::new();
        for start in 0..links.len() {
            path.clear();
            let mut cur = start;
            // Each link enters a path at most once over the whole loop, so this is bounded by the link count.
            for _ in 0..=links.len() {
                match state[cur] {
                    2 => break,
                    1 => {
                        // `cur` is on the path: the cycle is the part of the path from `cur` on.
                        let from = path.iter().position(|&l| l == cur).unwrap_or(0);
                        let mut names: Vec<String> = path[from..]
                            .iter()
                            .filter_map(|&l| {
                                self.parent_joint[l].map(|j| format!("'{}'", joints[j].name))
                            })
                            .collect();
                        names.reverse();
                        return Err(urdf(format!(
                            "cycle through joints {} (link '{}' is its own ancestor)",
                            names.join(", "),
                            links[cur].name
                        )));
                    }
                    _ => {}
                }
                state[cur] = 1;
                path.push(cur);
                match self.parent_joint[cur] {
                    Some(j) => cur = self.parent_link[j],
                    None => break,
                }
            }
            for &l in &path {
                state[l] = 2;
            }
        }
        Ok(())
    }

    /// Root: the link named by `UrdfOptions::root_link`, else the one link without a parent joint.
    fn root(&self, robot: &urdf_rs::Robot, opts: &UrdfOptions) -> Result<usize> {
        let links = &robot.links;
        match &opts.root_link {
            Some(name) => {
                self.link_index
                    .get(name.as_str())
                    .copied()
                    .ok_or_else(|| Error::UnknownName {
                        kind: "link",
                        name: name.clone(),
                    })
            }
            None => {
                let roots: Vec<usize> = (0..links.len())
                    .filter(|&l| self.parent_joint[l].is_none())
                    .collect();
                if roots.len() != 1 {
                    let names: Vec<String> = roots
                        .iter()
                        .map(|&l| format!("'{}'", links[l].name))
                        .collect();
                    return Err(urdf(format!(
                        "the robot has {} root links ({}): a URDF tree has exactly one (choose one with \
                         UrdfOptions::root_link)",
                        roots.len(),
                        names.join(", ")
                    )));
                }
                Ok(roots[0])
            }
        }
    }
}

/// The model being built from a URDF tree: the builder, the body inertia of every model joint (accumulated
/// over merged links; index = model joint index) and where each URDF link ended up.
struct Tree {
    builder: ModelBuilder,
    bodies: Vec<Inertia>,
    location: Vec<Option<Location>>,
}

impl Tree {
    /// The model skeleton: the root link (fixed base), or a free-flyer carrying it below a universe link
    /// (names of the free-flyer's universe and joint: free among links and joints alike).
    fn skeleton(
        robot: &urdf_rs::Robot,
        graph: &Graph,
        root: usize,
        opts: &UrdfOptions,
    ) -> Result<Self> {
        let links = &robot.links;
        let link_taken: HashSet<&str> = graph
            .link_index
            .keys()
            .copied()
            .chain(graph.joint_names.iter().copied())
            .collect();
        let mut builder;
        let root_joint: JointIndex;
        match opts.floating_base {
            FloatingBase::Fixed => {
                builder = ModelBuilder::new(&robot.name, &links[root].name, Inertia::zero());
                root_joint = 0;
            }
            FloatingBase::FreeFlyer => {
                let universe = unique_name("universe", &link_taken);
                builder = ModelBuilder::new(&robot.name, &universe, Inertia::zero());
                let mut taken = link_taken.clone();
                taken.insert(universe.as_str());
                let ff = unique_name("root_joint", &taken);
                root_joint = builder.add_joint(JointSpec {
                    name: ff,
                    kind: JointKind::FreeFlyer,
                    parent: 0,
                    placement: SE3::identity(),
                    offset: 0.0,
                    limits: JointLimits::unlimited(),
                    link: links[root].name.clone(),
                    inertia: Inertia::zero(),
                });
            }
        }
        let mut bodies: Vec<Inertia> = vec![Inertia::zero(); root_joint + 1];
        bodies[root_joint] = link_inertia(&links[root])?;
        let mut location: Vec<Option<Location>> = vec![None; links.len()];
        location[root] = Some(Location {
            joint: root_joint,
            placement: SE3::identity(),
        });
        Ok(Self {
            builder,
            bodies,
            location,
        })
    }

    /// Joints in document order, parents first (each joint is pushed once: when its parent link is placed).
    fn add_joints(
        &mut self,
        robot: &urdf_rs::Robot,
        graph: &Graph,
        root: usize,
        has_limit: &[bool],
    ) -> Result<()> {
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (k, &p) in graph.parent_link.iter().enumerate() {
            children[p].push(k);
        }
        let mut ready: BinaryHeap<Reverse<usize>> =
            children[root].iter().map(|&k| Reverse(k)).collect();
        while let Some(Reverse(k)) = ready.pop() {
            let c = graph.child_link[k];
            self.add_joint(robot, graph, k, has_limit[k])?;
            ready.extend(children[c].iter().map(|&k| Reverse(k)));
        }
        Ok(())
    }

    /// URDF joint `k`: a model joint, or (fixed) frames on its parent's body with the child's inertia merged
    /// into that body.
    fn add_joint(
        &mut self,
        robot: &urdf_rs::Robot,
        graph: &Graph,
        k: usize,
        has_limit: bool,
    ) -> Result<()> {
        let links = &robot.links;
        let j = &robot.joints[k];
        let (p, c) = (graph.parent_link[k], graph.child_link[k]);
        let Some(at) = self.location[p] else {
            return Err(urdf(format!(
                "internal error: parent link of joint '{}' not placed",
                j.name
            )));
        };
        if let Some(m) = &j.mimic {
            return Err(urdf(format!(
                "joint '{}' mimics joint '{}': <mimic> is not supported",
                j.name, m.joint
            )));
        }
        check_origin(j)?;
        let placement = at.placement * pose(&j.origin);
        let inertia = link_inertia(&links[c])?;
        let axis = Vector3::new(
            real(j.axis.xyz[0]),
            real(j.axis.xyz[1]),
            real(j.axis.xyz[2]),
        );
        let (kind, continuous) = match j.joint_type {
            urdf_rs::JointType::Fixed => {
                let b = &mut self.builder;
                b.add_frame(&j.name, at.joint, placement, FrameKind::Fixed);
                if links[c].name != j.name {
                    b.add_frame(&links[c].name, at.joint, placement, FrameKind::Body);
                }
                if !is_zero(&inertia) {
                    self.bodies[at.joint] =
                        self.bodies[at.joint].combined(&inertia.transformed(&placement));
                }
                self.location[c] = Some(Location {
                    joint: at.joint,
                    placement,
                });
                return Ok(());
            }
            urdf_rs::JointType::Revolute => (JointKind::Revolute { axis }, false),
            urdf_rs::JointType::Continuous => (JointKind::Revolute { axis }, true),
            urdf_rs::JointType::Prismatic => (JointKind::Prismatic { axis }, false),
            urdf_rs::JointType::Floating => {
                return Err(urdf(format!(
                    "joint '{}' is floating: floating joints inside the tree are not supported (for a \
                     floating base, import from its child with UrdfOptions {{ root_link: Some(\"{}\"), \
                     floating_base: FloatingBase::FreeFlyer }})",
                    j.name, links[c].name
                )));
            }
            urdf_rs::JointType::Planar => {
                return Err(urdf(format!(
                    "joint '{}' is planar: planar joints are not supported",
                    j.name
                )));
            }
            urdf_rs::JointType::Spherical => {
                return Err(urdf(format!(
                    "joint '{}' is spherical: spherical joints are not supported",
                    j.name
                )));
            }
        };
        let index = self.builder.add_joint(JointSpec {
            name: j.name.clone(),
            kind,
            parent: at.joint,
            placement,
            offset: 0.0,
            limits: limits(j, has_limit, continuous),
            link: links[c].name.clone(),
            inertia: Inertia::zero(),
        });
        self.bodies.push(inertia);
        self.location[c] = Some(Location {
            joint: index,
            placement: SE3::identity(),
        });
        Ok(())
    }

    /// The merged body inertias into the builder, then [`ModelBuilder::build`].
    fn finish(mut self) -> Result<Model> {
        self.builder.root_inertia = self.bodies[0];
        for (i, body) in self.bodies.iter().enumerate().skip(1) {
            self.builder.joints[i - 1].inertia = *body;
        }
        self.builder.build()
    }
}

/// A joint's `<origin>` must be finite.
fn check_origin(j: &urdf_rs::Joint) -> Result<()> {
    if j.origin
        .xyz
        .iter()
        .chain(j.origin.rpy.iter())
        .all(|x| x.is_finite())
    {
        return Ok(());
    }
    Err(urdf(format!(
        "joint '{}': <origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"> is not finite",
        j.name,
        j.origin.xyz[0],
        j.origin.xyz[1],
        j.origin.xyz[2],
        j.origin.rpy[0],
        j.origin.rpy[1],
        j.origin.rpy[2]
    )))
}
