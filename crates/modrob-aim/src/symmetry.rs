//! Symmetric rotations of a link module, derived from its port geometry (Section 3.2).
//!
//! A symmetric rotation (Def. 3.9) is a proper rotation about the module's centre
//! that maps the set of ports — position, outward normal and, where given, the key
//! (with its `k` keyed orientations) — onto itself, each port onto one of its own
//! mating class (gender, type, size: all alike for the thesis' modules, not for a
//! real module's connectors, [`crate::module::Mating`]). Each one permutes the port
//! numbers; `π(i) = j` means "port i moves to where port j was" (eq. 3.8). The
//! permutations form the group `S` on PORT, isomorphic to the rotation group `R`
//! (Thm. 3.10), and also act on the `n·k` keyed orientations (ORIENT, 4.1.3).

use crate::catalog::Port;
use crate::tolerance;
use modrob_groups::{Perm, PermGroup};
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use std::f64::consts::TAU;

/// The largest polyhedral rotation group (the icosahedron's, 60 elements); with the
/// dihedral groups (order at most twice the number of ports) it bounds every group
/// of rotations of a rigid link acting on its ports.
pub const MAX_ROTATIONS: usize = 60;

/// One symmetric rotation: its matrix (when known) and the permutations it induces.
#[derive(Clone, Debug)]
pub struct SymmetricRotation {
    /// The rotation in the module frame; `None` for a declared group.
    pub matrix: Option<Matrix3<f64>>,
    /// Its action on ports (eq. 3.8).
    pub ports: Perm,
    /// Its action on keyed orientations: point `i·k + s` is orientation `s` of port
    /// `i` (0-based; printed 1-based as `k(i+1) − k + 1 + s`, Fig. 4.4).
    pub orientations: Perm,
}

/// The symmetric rotation group `R` of a link type, with its permutation group `S`
/// on PORT (Section 3.2) and its action on ORIENT (4.1.3).
#[derive(Clone, Debug)]
pub struct RotationGroup {
    rotations: Vec<SymmetricRotation>,
    ports: PermGroup,
    orientations: PermGroup,
    keyed: usize,
}

impl RotationGroup {
    /// The trivial group (a link that cannot be turned, such as a fixed base).
    pub fn trivial(ports: usize, orientations: usize) -> Self {
        RotationGroup {
            rotations: vec![SymmetricRotation {
                matrix: Some(Matrix3::identity()),
                ports: Perm::identity(ports),
                orientations: Perm::identity(ports * orientations),
            }],
            ports: PermGroup::trivial(ports),
            orientations: PermGroup::trivial(ports * orientations),
            keyed: orientations,
        }
    }

    /// A group declared by generators on ports (a composite link, 4.4).
    pub fn declared(
        ports: usize,
        orientations: usize,
        generators: &[Perm],
    ) -> Result<Self, String> {
        if orientations != 1 {
            return Err("a declared group acts on ports only; use orientations = 1".into());
        }
        // A rigid link's rotation group acting on its ports is cyclic (order at most
        // the number of ports), dihedral (at most twice it) or polyhedral (at most 60).
        let limit = MAX_ROTATIONS.max(2 * ports);
        let group = PermGroup::generate_with_limit(ports, generators, limit).map_err(|e| match e {
            modrob_groups::GroupError::TooLarge { .. } => format!(
                "the generators generate more than {limit} permutations; a rigid link's rotation group has at most max(60, 2 × ports) elements (cyclic, dihedral or polyhedral)"
            ),
            e => e.to_string(),
        })?;
        Ok(RotationGroup {
            rotations: group
                .elements()
                .iter()
                .map(|p| SymmetricRotation {
                    matrix: None,
                    ports: p.clone(),
                    orientations: p.clone(),
                })
                .collect(),
            orientations: group.clone(),
            ports: group,
            keyed: 1,
        })
    }

    /// Every proper rotation that maps `ports` onto themselves (Def. 3.9), found by
    /// trying every rotation that takes a reference pair of feature vectors onto a pair
    /// of the same kind, lengths and angle, and keeping those that map every port onto a
    /// port. Elements are sorted by their 1-based port images (identity first).
    pub fn derive(ports: &[Port], orientations: usize) -> Result<Self, String> {
        let scale = ports
            .iter()
            .map(|p| p.position.norm())
            .fold(1.0f64, f64::max);
        let eps = tolerance::GEOMETRY * scale * 1e3;
        let k = orientations;
        let theta = TAU / k as f64;
        let key_set = |p: &Port| -> Vec<Vector3<f64>> {
            match p.key {
                None => Vec::new(),
                Some(key) => (0..k)
                    .map(|s| {
                        Rotation3::from_axis_angle(&Unit::new_unchecked(p.normal), s as f64 * theta)
                            * key
                    })
                    .collect(),
            }
        };
        let keys: Vec<Vec<Vector3<f64>>> = ports.iter().map(key_set).collect();

        // Reference pair: u1 = normal of port 0; u2 = the first feature vector not
        // parallel to it.
        #[derive(Clone, Copy, PartialEq)]
        enum Feature {
            Position,
            Normal,
            Key,
        }
        let feature = |i: usize, f: Feature| -> Vec<Vector3<f64>> {
            match f {
                Feature::Position => vec![ports[i].position],
                Feature::Normal => vec![ports[i].normal],
                Feature::Key => keys[i].clone(),
            }
        };
        let u1 = ports[0].normal;
        let not_parallel = |v: &Vector3<f64>| {
            v.norm() > eps && u1.cross(v).norm() > tolerance::PARALLEL * v.norm()
        };
        let mut reference = None;
        'find: for i in 0..ports.len() {
            for f in [Feature::Position, Feature::Normal, Feature::Key] {
                if let Some(v) = feature(i, f).first() {
                    if not_parallel(v) {
                        reference = Some((i, f, *v));
                        break 'find;
                    }
                }
            }
        }
        let mut candidates: Vec<Matrix3<f64>> = Vec::new();
        match reference {
            None => {
                // Every port lies on one axis with normals along it: the rotations about
                // that axis fix every port, and a half turn about a perpendicular axis may
                // swap them. These two represent every permutation such a link admits.
                let perp = if u1.x.abs() < 0.9 {
                    Vector3::x()
                } else {
                    Vector3::y()
                };
                let perp = Unit::new_normalize(u1.cross(&perp));
                candidates.push(Matrix3::identity());
                candidates.push(*Rotation3::from_axis_angle(&perp, std::f64::consts::PI).matrix());
            }
            Some((q, f, u2)) => {
                let frame = |a: &Vector3<f64>, b: &Vector3<f64>| -> Matrix3<f64> {
                    let e1 = a.normalize();
                    let e2 = (b - e1 * e1.dot(b)).normalize();
                    let e3 = e1.cross(&e2);
                    Matrix3::from_columns(&[e1, e2, e3])
                };
                let src = frame(&u1, &u2);
                let (len2, cos12) = (u2.norm(), u1.dot(&u2) / u2.norm());
                for a in 0..ports.len() {
                    let v1 = ports[a].normal;
                    let targets: Vec<usize> = if q == 0 {
                        vec![a]
                    } else {
                        (0..ports.len()).filter(|&b| b != a).collect()
                    };
                    for b in targets {
                        for v2 in feature(b, f) {
                            if (v2.norm() - len2).abs() > eps
                                || (v1.dot(&v2) / v2.norm() - cos12).abs() > tolerance::PARALLEL
                            {
                                continue;
                            }
                            candidates.push(frame(&v1, &v2) * src.transpose());
                        }
                    }
                }
            }
        }
        let mut rotations: Vec<SymmetricRotation> = Vec::new();
        for r in candidates {
            if let Some((pp, op)) = induced(ports, &keys, k, &r, eps) {
                if !rotations
                    .iter()
                    .any(|s| s.ports == pp && s.orientations == op)
                {
                    rotations.push(SymmetricRotation {
                        matrix: Some(r),
                        ports: pp,
                        orientations: op,
                    });
                }
            }
        }
        rotations.sort_by(|a, b| {
            a.ports
                .cmp(&b.ports)
                .then(a.orientations.cmp(&b.orientations))
        });
        let n = ports.len();
        let port_perms: Vec<Perm> = rotations.iter().map(|s| s.ports.clone()).collect();
        let orient_perms: Vec<Perm> = rotations.iter().map(|s| s.orientations.clone()).collect();
        let port_group = PermGroup::from_elements(n, &port_perms).map_err(|e| e.to_string())?;
        let orient_group =
            PermGroup::from_elements(n * k, &orient_perms).map_err(|e| e.to_string())?;
        if orient_group.order() != rotations.len() {
            return Err(format!(
                "the rotations found ({}) do not form a group ({} elements generated); the port geometry is inconsistent within tolerance",
                rotations.len(),
                orient_group.order()
            ));
        }
        Ok(RotationGroup {
            rotations,
            ports: port_group,
            orientations: orient_group,
            keyed: k,
        })
    }

    /// The symmetric rotations, sorted by their port permutations (identity first).
    pub fn rotations(&self) -> &[SymmetricRotation] {
        &self.rotations
    }

    /// The order `|R|`. Several rotations may induce one port permutation only when
    /// keys tell them apart, so this can exceed `port_group().order()`.
    pub fn order(&self) -> usize {
        self.rotations.len()
    }

    /// The permutation group `S` on PORT (Section 3.2).
    pub fn port_group(&self) -> &PermGroup {
        &self.ports
    }

    /// The permutation group on ORIENT, the `n·k` keyed orientations (4.1.3).
    pub fn orientation_group(&self) -> &PermGroup {
        &self.orientations
    }

    /// `k`, the keyed orientations per port.
    pub fn orientations_per_port(&self) -> usize {
        self.keyed
    }
}

/// The permutations of ports and orientations induced by `r`, or `None` when `r`
/// does not map the port set onto itself.
fn induced(
    ports: &[Port],
    keys: &[Vec<Vector3<f64>>],
    k: usize,
    r: &Matrix3<f64>,
    eps: f64,
) -> Option<(Perm, Perm)> {
    let n = ports.len();
    let mut port_images = Vec::with_capacity(n);
    let mut orient_images = vec![0usize; n * k];
    for (i, p) in ports.iter().enumerate() {
        let (rp, rn) = (r * p.position, r * p.normal);
        let j = ports.iter().position(|q| {
            q.mating == p.mating
                && (q.position - rp).norm() < eps
                && (q.normal - rn).norm() < tolerance::PARALLEL
        })?;
        // shift t: R key_i = key set of j at index t
        let t = match (p.key, keys[j].is_empty()) {
            (None, true) => 0,
            (Some(key), false) => {
                let rk = r * key;
                keys[j]
                    .iter()
                    .position(|kj| (kj - rk).norm() < tolerance::PARALLEL)?
            }
            _ => return None,
        };
        port_images.push(j);
        for s in 0..k {
            orient_images[i * k + s] = j * k + (s + t) % k;
        }
    }
    let pp = Perm::from_images(port_images).ok()?;
    let op = Perm::from_images(orient_images).ok()?;
    Some((pp, op))
}
