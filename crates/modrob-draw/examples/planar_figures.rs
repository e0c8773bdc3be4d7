//! Renders the planar pictures of thesis Chapter 7 for one object.
//!
//! `cargo run -p modrob-draw --example planar_figures -- OBJECT MU OUT_DIR`
//! with OBJECT as on the command line (`disk:1`, `ellipse:4,2.5`,
//! `bspline:fixtures/objects/bean8.toml`). Writes `c2.png`, `slice0.png` and
//! `antipodal.png`, and prints the critical points of the grasping energy.

use modrob_draw::grasp;
use modrob_grasp::planar::{
    critical_points, AntipodalOptions, ModeSlice, Object, PlanarCurve, RegionGrid2,
};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [spec, mu, out] = args.as_slice() else {
        return Err("usage: planar_figures OBJECT MU OUT_DIR".into());
    };
    let object = Object::parse(spec)?;
    let mu: f64 = mu.parse()?;
    let out = PathBuf::from(out);
    std::fs::create_dir_all(&out)?;
    let grid = RegionGrid2::compute(&object, mu, 240)?;
    grasp::c2_regions(
        &object,
        mu,
        &grid,
        &format!("FC-regions of C2, {spec}, mu = {mu}"),
        (700, 700),
    )?
    .write(&out.join("c2.png"))?;
    let u3 = object.domain().0;
    let slice = ModeSlice::compute(&object, mu, u3, 240)?;
    grasp::c3_slice(
        &object,
        &slice,
        &format!("C3 slice u3 = {u3}, mu = {mu}"),
        (700, 700),
    )
    .write(&out.join("slice0.png"))?;
    let report = critical_points(&object, mu, &AntipodalOptions::default())?;
    for c in &report.critical_points {
        println!(
            "{:?} q=({:.3}, {:.3}) p1=({:.3}, {:.3}) p2=({:.3}, {:.3}) E={:.4} {:?} antipodal={} {:?}",
            c.kind, c.q[0], c.q[1], c.points[0][0], c.points[0][1], c.points[1][0], c.points[1][1], c.energy, c.grasp, c.antipodal, c.found_by
        );
    }
    println!(
        "global max: {:?}; tunnelling path: {:?}; searches: {}",
        report.global_max, report.tunnelling_path, report.local_searches
    );
    grasp::antipodal(
        &object,
        &report,
        &format!("antipodal grasps, {spec}, mu = {mu}"),
        (700, 700),
    )
    .write(&out.join("antipodal.png"))?;
    Ok(())
}
