//! The kinematic graph of an AIM (Section 3.5) as a petgraph graph: links are
//! vertices, joints are edges (Def. 3.14: a specialised graph, with the types as the
//! vertex and edge assignments), and every edge keeps the ports at its two ends so
//! that the graph is the whole assembly configuration.
//!
//! Vertex `NodeIndex::new(i)` is link `v_{i+1}` and edge `EdgeIndex::new(j)` is joint
//! `e_{j+1}`; [`Aim::from_kinematic_graph`] reads a graph back in index order.
//!
//! ```
//! use modrob_aim::Aim;
//! let aim = Aim::parse("10 5 1 L\n0 1 0 B\n9 0 0 L\n0 0 2 B\nC C R 0").unwrap();
//! let g = aim.kinematic_graph();
//! assert_eq!((g.node_count(), g.edge_count()), (4, 3));
//! assert_eq!(g.neighbors(petgraph::graph::NodeIndex::new(0)).count(), 3);
//! assert_eq!(Aim::from_kinematic_graph(&g).unwrap(), aim);
//! ```

use crate::aim::{Aim, End, Entry};
use crate::error::AimError;
use crate::name::TypeName;
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::visit::EdgeRef;

/// A vertex of the kinematic graph: a link and its type (`f_v`, Def. 3.14).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LinkVertex {
    /// The link type's name.
    pub link_type: TypeName,
}

/// An edge of the kinematic graph: a joint, its type (`f_e`, Def. 3.14) and the
/// entries (port and keyed orientation) at its source and target links.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JointEdge {
    /// The joint type's name.
    pub joint_type: TypeName,
    /// The entry on the edge's source link.
    pub source: Entry,
    /// The entry on the edge's target link.
    pub target: Entry,
}

/// The kinematic graph of a robot (Section 3.5): undirected, links as vertices,
/// joints as edges.
pub type KinematicGraph = UnGraph<LinkVertex, JointEdge>;

impl Aim {
    /// The kinematic graph (Section 3.5): vertex `i` is link `i`, edge `j` is joint
    /// `j`, from the end on the lower row to the end on the higher.
    pub fn kinematic_graph(&self) -> KinematicGraph {
        let mut g = KinematicGraph::with_capacity(self.link_count(), self.joint_count());
        for t in self.link_types() {
            g.add_node(LinkVertex {
                link_type: t.clone(),
            });
        }
        for (j, pair) in self.all_ends().iter().enumerate() {
            g.add_edge(
                NodeIndex::new(pair[0].link),
                NodeIndex::new(pair[1].link),
                JointEdge {
                    joint_type: self.joint_types()[j].clone(),
                    source: pair[0].entry,
                    target: pair[1].entry,
                },
            );
        }
        g
    }

    /// The AIM of a kinematic graph: links in vertex-index order, joints in
    /// edge-index order. Fails on self-loops and unprintable type names.
    pub fn from_kinematic_graph(g: &KinematicGraph) -> Result<Aim, AimError> {
        let links = g.node_weights().map(|v| v.link_type.clone()).collect();
        let mut joints = Vec::with_capacity(g.edge_count());
        let mut ends = Vec::with_capacity(g.edge_count());
        for e in g.edge_references() {
            joints.push(e.weight().joint_type.clone());
            ends.push([
                End {
                    link: e.source().index(),
                    entry: e.weight().source,
                },
                End {
                    link: e.target().index(),
                    entry: e.weight().target,
                },
            ]);
        }
        Aim::new(links, joints, ends)
    }
}
