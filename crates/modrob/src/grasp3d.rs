//! `modrob grasp fc3d`: the 3-D frictional force-closure test by ray shooting
//! (Zheng & Qian 2005, Thm. 2), with exact Coulomb cones as an option; and
//! `modrob grasp antipodal3d`: antipodal grasps of a spherical-product surface
//! (thesis 7.3.2, Prop. 7.8).

use modrob_grasp::spatial::{
    antipodal_grasps, grasp_from_json, AntipodalOptions, ContactModel, ForceClosureTest, Grasp,
    Reason, Report, SphericalProduct, WrenchScaling,
};
use std::path::PathBuf;

/// Flags of `modrob grasp fc3d`.
#[derive(clap::Args, Debug, Clone)]
pub struct Fc3dArgs {
    /// The grasp (JSON: mu, sides, contacts with position and frame row by row; or a
    /// grasp of Zheng & Qian's snuff bottle: mu, sides, bottle {a, b1, b2}, contacts
    /// with alpha_over_pi and beta_over_pi).
    #[arg(long, value_name = "FILE")]
    pub input: PathBuf,
    /// Use the true Coulomb cones (second-order cones) instead of m-sided pyramids.
    #[arg(long)]
    pub exact: bool,
    /// Unit-length (the paper's convention) or raw primitive wrenches; default unit,
    /// raw with --exact (exact cones are defined for raw wrenches only).
    #[arg(long, value_name = "unit|raw")]
    pub wrenches: Option<WrenchScaling>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs the test on the file and prints the report.
pub fn run_fc3d(args: &Fc3dArgs) -> Result<(), String> {
    let text = crate::common::read_input(&args.input)?;
    let (grasp, _) =
        grasp_from_json(&text).map_err(|e| format!("{}: {e}", args.input.display()))?;
    let report = ForceClosureTest::new()
        .decide(&grasp, args.exact, args.wrenches)
        .map_err(|e| e.to_string())?;
    if args.json {
        let s = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
        crate::out!("{s}")?;
    } else {
        print_text(&report, &grasp)?;
    }
    Ok(())
}

fn print_text(r: &Report, grasp: &Grasp) -> Result<(), String> {
    let (sides, mu) = (grasp.sides(), grasp.mu());
    let cones = if r.exact {
        "exact Coulomb cones".to_string()
    } else {
        format!(
            "{sides}-sided friction pyramids, {} primitive wrenches",
            r.primitive_wrenches
        )
    };
    crate::out!("wrenches: {} ({cones})", r.wrenches)?;
    if let Some(n) = &r.normalised {
        if n.mu < mu {
            crate::out!(
                "mu = {mu:e} decided as mu = {:e} (friction saturation: the cone is a \
                 half-space to within {:.0e} rad)",
                n.mu,
                n.mu.atan().cos()
            )?;
        }
        if let (Some(g), ContactModel::SoftFinger { gamma }) = (n.gamma, grasp.model()) {
            if g * n.length < gamma {
                crate::out!(
                    "gamma = {gamma:e} decided as gamma = {:e} (torsion saturation: {:e} times \
                     the grasp's size)",
                    g * n.length,
                    modrob_grasp::spatial::tolerance::FRICTION_SATURATION
                )?;
            }
        }
        if n.length != 1.0 || n.origin != [0.0; 3] {
            let o: Vec<String> = n.origin.iter().map(|x| format!("{x:e}")).collect();
            crate::out!(
                "decided in normalised coordinates: positions about [{}] in units of {:e} \
                 (P, z_max and Liu's steps below are in these coordinates)",
                o.join(", "),
                n.length
            )?;
        }
    }
    let p: Vec<String> = r.centroid.iter().map(|x| format!("{x:.4}")).collect();
    crate::out!("P = [{}]", p.join(", "))?;
    match r.z_max {
        Some(z) => crate::out!("z_max(-P) = {z:.4}")?,
        None => crate::out!("z_max(-P) = undefined (+inf)")?,
    }
    let why = match r.reason {
        Reason::RayShooting => {
            if r.force_closure {
                "z_max < 1 (Thm. 2)".to_string()
            } else {
                "z_max >= 1 (Thm. 2)".to_string()
            }
        }
        Reason::CentroidAtOrigin => "P is the origin and the wrenches span R^6".to_string(),
        Reason::TooFewWrenches { count } => format!("only {count} primitive wrenches (< 7)"),
        Reason::RankDeficient { rank } => format!("the wrenches span only {rank} dimensions (< 6)"),
        Reason::Unbounded => "LP (2) is unbounded: the origin is outside H(W)".to_string(),
    };
    let verdict = if r.force_closure {
        "force closure"
    } else {
        "not force closure"
    };
    crate::out!("verdict: {verdict} ({why})")?;
    if let Some(liu) = r.liu {
        crate::out!(
            "Liu's check (Thm. 1): d1 = |PQ| = {:.4}, d2 = |PO| = {:.4}, d1 > d2: {}",
            liu.d1,
            liu.d2,
            liu.force_closure
        )?;
    }
    Ok(())
}

/// Flags of `modrob grasp antipodal3d`.
#[derive(clap::Args, Debug, Clone)]
pub struct Antipodal3dArgs {
    /// The surface (JSON: {"profile": curve, "section": curve}, each curve
    /// {"kind": "bspline", "control": [[x, y], ...]} or
    /// {"kind": "superquadric", "axes": [a1, a2], "epsilon": e}).
    #[arg(long, value_name = "FILE")]
    pub surface: PathBuf,
    /// Friction coefficient of the two-finger FC regions.
    #[arg(long, default_value_t = 0.2)]
    pub mu: f64,
    /// Starting values of u per finger for the multi-start search.
    #[arg(long, default_value_t = 5)]
    pub starts_u: usize,
    /// Starting values of v per finger for the multi-start search.
    #[arg(long, default_value_t = 6)]
    pub starts_v: usize,
    /// Also list saddles of E_3 (Prop. 7.8 makes them antipodal too; Table 7.2 omits them).
    #[arg(long)]
    pub saddles: bool,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Lists the antipodal grasps (critical points of E_3 in G*, maxima and minima).
pub fn run_antipodal3d(args: &Antipodal3dArgs) -> Result<(), String> {
    if !(args.mu.is_finite() && args.mu > 0.0) {
        return Err(format!("--mu {} must be positive", args.mu));
    }
    if args.starts_u == 0 || args.starts_v == 0 || args.starts_u * args.starts_v > 400 {
        return Err(
            "--starts-u and --starts-v must be positive with a product of at most 400".into(),
        );
    }
    let text = crate::common::read_input(&args.surface)?;
    let surface = SphericalProduct::from_json(&text)
        .map_err(|e| format!("{}: {e}", args.surface.display()))?;
    let options = AntipodalOptions {
        mu: args.mu,
        starts_u: args.starts_u,
        starts_v: args.starts_v,
        saddles: args.saddles,
        ..AntipodalOptions::default()
    };
    let grasps = antipodal_grasps(&surface, options);
    if args.json {
        let s = serde_json::to_string_pretty(&grasps).map_err(|e| e.to_string())?;
        crate::out!("{s}")?;
        return Ok(());
    }
    crate::out!(
        "{} antipodal grasps (E_3 = |s1 - s2|^2 / 2, mu = {}); u in [0, {:.4}], v in [0, {:.4})",
        grasps.len(),
        args.mu,
        surface.u_max(),
        surface.v_max()
    )?;
    crate::out!(
        "{:<10} {:<7} {:<34} {:<26} {:<26} {:>8}",
        "extremum",
        "subset",
        "(u1, v1, u2, v2)",
        "p1",
        "p2",
        "E_3"
    )?;
    for g in &grasps {
        let kind = match (g.global_max, g.extremum) {
            (true, _) => "global max".to_string(),
            (false, e) => format!(
                "local {}",
                serde_json::to_value(e)
                    .ok()
                    .and_then(|v| v.as_str().map(String::from))
                    .unwrap_or_default()
            ),
        };
        let q = format!(
            "({:.2}, {:.2}, {:.2}, {:.2})",
            g.q[0], g.q[1], g.q[2], g.q[3]
        );
        let p = |x: [f64; 3]| format!("({:.2}, {:.2}, {:.2})", x[0], x[1], x[2]);
        crate::out!(
            "{:<10} {:<7} {:<34} {:<26} {:<26} {:>8.4}",
            kind,
            g.subset.name(),
            q,
            p(g.p1),
            p(g.p2),
            g.energy
        )?;
    }
    Ok(())
}
