//! Module assembly preferences (MAP, Def. 6.2) and the structural preference Φ
//! (Def. 6.3, eq. 6.3).
//!
//! A MAP `φ : F/R → {0, 1}` is given as a list of [`PatternRule`]s (the
//! `different-ends` and `no-collinear` rules of `modrob-aim`, or user rules): a
//! joint pattern scores 1 when every rule allows it. Rules are invariant under the
//! link's rotations, so φ is a function on distinct patterns as Def. 6.2 asks.

use crate::error::TaskError;
use modrob_aim::patterns::JointPattern;
use modrob_aim::rules::{builtin_rule, PatternRule};
use modrob_aim::{Aim, Catalog, JointType};

/// A module assembly preference (Def. 6.2): the rules a joint pattern must pass.
pub struct Preference {
    rules: Vec<Box<dyn PatternRule>>,
}

impl std::fmt::Debug for Preference {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.rule_names()).finish()
    }
}

impl Preference {
    /// The MAP of `rules`.
    pub fn new(rules: Vec<Box<dyn PatternRule>>) -> Self {
        Preference { rules }
    }

    /// The MAP of built-in rules named `names` (`different-ends`, `no-collinear`).
    pub fn builtin(names: &[impl AsRef<str>]) -> Result<Self, TaskError> {
        let rules = names
            .iter()
            .map(|n| {
                builtin_rule(n.as_ref())
                    .ok_or_else(|| TaskError::UnknownRule(n.as_ref().to_string()))
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Preference { rules })
    }

    /// Example 6.4's MAP: no joint redundancy (`no-collinear`) and minimum link
    /// interference (`different-ends`).
    pub fn example_6_4() -> Self {
        Preference::builtin(&["different-ends", "no-collinear"])
            .unwrap_or_else(|_| unreachable!("built-in rules"))
    }

    /// The rules' names.
    pub fn rule_names(&self) -> Vec<String> {
        self.rules.iter().map(|r| r.name().to_string()).collect()
    }

    /// The rules, to hand to RobotEnumerate.
    pub fn rules(&self) -> &[Box<dyn PatternRule>] {
        &self.rules
    }

    /// Def. 6.2: the MAP value `w_i = φ([f])` of the joint pattern on link `link`
    /// (0-based row of the AIM): 1 when every rule allows it.
    pub fn link_preference(
        &self,
        catalog: &Catalog,
        aim: &Aim,
        link: usize,
    ) -> Result<u8, TaskError> {
        let link_type = catalog
            .link(&aim.link_types()[link])
            .map_err(modrob_aim::enumerate::EnumerateError::from)?;
        let at = aim.joints_at(link);
        let joints: Vec<&JointType> = at
            .iter()
            .map(|(j, _)| catalog.joint(&aim.joint_types()[*j]))
            .collect::<Result<_, _>>()
            .map_err(modrob_aim::enumerate::EnumerateError::from)?;
        let pattern = JointPattern {
            ports: at.iter().map(|(_, e)| e.port).collect(),
            orientations: at.iter().map(|(_, e)| e.orientation).collect(),
        };
        Ok(u8::from(
            self.rules
                .iter()
                .all(|r| r.allows(link_type, &joints, &pattern)),
        ))
    }

    /// Eq. (6.3): `Φ(A) = Π_i w_i`, the product of the MAP over every link's joint
    /// pattern (a row of the AIM).
    ///
    /// Example 6.4: `Φ(A₁) = 1`, `Φ(A₂) = 0`.
    /// ```
    /// use modrob_aim::{Aim, Catalog};
    /// use modrob_task::preference::Preference;
    /// let c = Catalog::thesis();
    /// let map = Preference::example_6_4();
    /// let a1 = Aim::parse("1 0 0 FB\n1 2 0 L\n0 5 2 L\n0 0 2 L\nR R R 0").unwrap();
    /// let a2 = Aim::parse("1 0 0 FB\n1 2 0 L\n0 1 9 L\n0 0 2 L\nR R R 0").unwrap();
    /// assert_eq!(map.structural_preference(&c, &a1).unwrap(), 1);
    /// assert_eq!(map.structural_preference(&c, &a2).unwrap(), 0);
    /// ```
    pub fn structural_preference(&self, catalog: &Catalog, aim: &Aim) -> Result<u8, TaskError> {
        for i in 0..aim.link_count() {
            if self.link_preference(catalog, aim, i)? == 0 {
                return Ok(0);
            }
        }
        Ok(1)
    }
}
