//! The thesis' proxy for link interference beside the real check (issue #22, item 5).
//!
//! Chapter 6 has no geometry: it avoids link interference by a module assembly
//! preference (Def. 6.2). Example 6.4's "minimum link interference" sets to zero the
//! MAP of the joint patterns "in which two joints are attached to the same end of the
//! prism" — the `different-ends` rule of `modrob-aim`. Here the proxy's verdict on a
//! configuration (Φ of that rule alone, eq. 6.3) is put beside what the bodies do:
//! the self-collision check of [`modrob_kinematics::collision`] (the link boxes and
//! joint cylinders of [`modrob_kinematics::solid`], pairs adjacent through a joint
//! skipped) at the postures the ACEF chose for the task points, and over seeded
//! postures drawn from the joint ranges.

use crate::acef::Acef;
use crate::error::TaskError;
use crate::preference::Preference;
use crate::space::Problem;
use modrob_aim::Aim;
use modrob_kinematics::collision::{aim_clearance, CollisionData, CollisionModel};
use modrob_kinematics::{Data, Model, Starts};

/// One configuration: the proxy's verdict and the real check's.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct InterferenceRow {
    /// The configuration's AIM, in the thesis' text form.
    pub aim: String,
    /// The proxy allows it: Φ = 1 under the proxy MAP (no joint pattern with two
    /// joints on the same end of a prism, for `different-ends`).
    pub proxy_allows: bool,
    /// Ψ of the ACEF (of the problem's own MAP, which should not contain the proxy's
    /// rule, or the proxy's refusals are never evaluated).
    pub psi: f64,
    /// Task points the ACEF reached.
    pub reached: usize,
    /// The reached task points (1-based) whose chosen posture collides with itself.
    pub colliding_points: Vec<usize>,
    /// Postures sampled.
    pub sampled: usize,
    /// Sampled postures in self-collision.
    pub sampled_colliding: usize,
}

impl InterferenceRow {
    /// The real check at the task: some chosen posture of a reached point collides.
    pub fn collides_at_task(&self) -> bool {
        !self.colliding_points.is_empty()
    }

    /// The share of sampled postures in self-collision.
    pub fn sampled_share(&self) -> f64 {
        if self.sampled == 0 {
            0.0
        } else {
            self.sampled_colliding as f64 / self.sampled as f64
        }
    }
}

/// The proxy's verdict and the real check of one AIM: the ACEF's chosen postures
/// ([`Acef::evaluate`]) and `samples` postures from [`Starts`] seeded with `seed`
/// (the NIK's own start generator: the zero posture, then uniform draws from the
/// joint ranges), each checked for self-collision.
pub fn interference_of(
    acef: &Acef<'_>,
    proxy: &Preference,
    aim: &Aim,
    samples: usize,
    seed: u64,
) -> Result<InterferenceRow, TaskError> {
    let catalog = acef.catalog();
    let proxy_allows = proxy.structural_preference(catalog, aim)? == 1;
    let evaluation = acef.evaluate(aim)?;
    // the model the ACEF solves on (base link 1), so that its angles apply
    let model = Model::new(aim, catalog, 0)?;
    let collision = CollisionModel::from_aim(aim, catalog, &model)?;
    let (mut data, mut cdata) = (Data::new(&model), CollisionData::new(&collision));
    let mut colliding_points = Vec::new();
    let mut reached = 0;
    for (k, p) in evaluation.points.iter().enumerate() {
        if !p.reached() {
            continue;
        }
        reached += 1;
        let c = aim_clearance(&model, &mut data, &collision, &mut cdata, &p.angles)?;
        if !c.collision_free {
            colliding_points.push(k + 1);
        }
    }
    let mut starts = Starts::new(&model, None, seed);
    let mut q = vec![0.0; model.dof()];
    let mut sampled_colliding = 0;
    for _ in 0..samples {
        starts.next_into(&mut q);
        let c = aim_clearance(&model, &mut data, &collision, &mut cdata, &q)?;
        sampled_colliding += usize::from(!c.collision_free);
    }
    Ok(InterferenceRow {
        aim: aim.to_string(),
        proxy_allows,
        psi: evaluation.psi,
        reached,
        colliding_points,
        sampled: samples,
        sampled_colliding,
    })
}

/// [`interference_of`] for every configuration of `problem`, in its order.
pub fn interference_rows(
    problem: &Problem<'_>,
    proxy: &Preference,
    samples: usize,
    seed: u64,
) -> Result<Vec<InterferenceRow>, TaskError> {
    problem
        .configurations()
        .iter()
        .map(|c| interference_of(problem.acef(), proxy, &problem.aim(c)?, samples, seed))
        .collect()
}

/// How the proxy and the real check agree over a space: configurations counted by
/// (proxy allows or refuses) × (some chosen task posture collides or none does),
/// those that reach no task point apart, and the mean share of sampled postures in
/// collision on each side of the proxy.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct InterferenceSummary {
    /// Proxy allows; no chosen task posture collides.
    pub allows_free: usize,
    /// Proxy allows; some chosen task posture collides (the proxy misses it).
    pub allows_colliding: usize,
    /// Proxy refuses; no chosen task posture collides (the proxy refuses a robot
    /// that does the task without interference).
    pub refuses_free: usize,
    /// Proxy refuses; some chosen task posture collides.
    pub refuses_colliding: usize,
    /// Proxy allows; no task point reached (nothing to check at the task).
    pub allows_unreached: usize,
    /// Proxy refuses; no task point reached.
    pub refuses_unreached: usize,
    /// Mean share of sampled postures in collision where the proxy allows.
    pub allows_sampled_share: f64,
    /// Mean share of sampled postures in collision where the proxy refuses.
    pub refuses_sampled_share: f64,
}

impl InterferenceSummary {
    /// The summary of `rows`.
    pub fn of(rows: &[InterferenceRow]) -> Self {
        let mut s = InterferenceSummary::default();
        let (mut allows, mut refuses) = (0usize, 0usize);
        for r in rows {
            let slot = match (r.proxy_allows, r.reached > 0, r.collides_at_task()) {
                (true, false, _) => &mut s.allows_unreached,
                (false, false, _) => &mut s.refuses_unreached,
                (true, true, false) => &mut s.allows_free,
                (true, true, true) => &mut s.allows_colliding,
                (false, true, false) => &mut s.refuses_free,
                (false, true, true) => &mut s.refuses_colliding,
            };
            *slot += 1;
            if r.proxy_allows {
                allows += 1;
                s.allows_sampled_share += r.sampled_share();
            } else {
                refuses += 1;
                s.refuses_sampled_share += r.sampled_share();
            }
        }
        if allows > 0 {
            s.allows_sampled_share /= allows as f64;
        }
        if refuses > 0 {
            s.refuses_sampled_share /= refuses as f64;
        }
        s
    }

    /// Configurations reaching some task point on which the proxy and the real
    /// check at the task disagree.
    pub fn disagreements(&self) -> usize {
        self.allows_colliding + self.refuses_free
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::acef::WorkspaceCheck;
    use crate::space::Structure;
    use crate::task::{Criterion, TaskSpec};
    use modrob_aim::Catalog;

    #[test]
    fn example_6_6_space_splits_by_the_proxy() {
        let c = Catalog::thesis();
        let acef = Acef::new(
            &c,
            TaskSpec::table_6_2(),
            Criterion::Manipulability,
            Preference::builtin(&["no-collinear"]).unwrap(),
            WorkspaceCheck::default(),
        )
        .unwrap();
        let p = Problem::new(acef, &Structure::serial_r(3)).unwrap();
        let proxy = Preference::builtin(&["different-ends"]).unwrap();
        let rows = interference_rows(&p, &proxy, 16, 7).unwrap();
        assert_eq!(rows.len(), p.configurations().len());
        // the proxy allows some and refuses some of this space
        assert!(rows.iter().any(|r| r.proxy_allows) && rows.iter().any(|r| !r.proxy_allows));
        let s = InterferenceSummary::of(&rows);
        let total = s.allows_free
            + s.allows_colliding
            + s.refuses_free
            + s.refuses_colliding
            + s.allows_unreached
            + s.refuses_unreached;
        assert_eq!(total, rows.len());
        // a sampled posture in collision is one the check finds again
        let r = rows
            .iter()
            .find(|r| r.sampled_colliding > 0)
            .expect("some robot folds onto itself");
        assert!(r.sampled_share() > 0.0 && r.sampled_share() <= 1.0);
    }
}
