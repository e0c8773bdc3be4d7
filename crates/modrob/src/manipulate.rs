//! `modrob grasp manipulate`: dextrous manipulation planned automatically
//! (thesis 7.4.5): rolling by (7.52)–(7.53) and finger gaits with the fewest
//! relocations (`modrob_grasp::planar::gaits`).

use crate::common::{emit, print_json, read_input, write_picture};
use crate::grasp2d::ObjectArgs;
use modrob_draw::manipulation::{contact_paths, plan_frames, player_html};
use modrob_draw::picture::sheet;
use modrob_grasp::planar::{
    contacts_text, finger_sets_text, plan_manipulation, Hand, Manipulation, ManipulationPlan,
    PhaseKind, PlanOptions, RegionGrid2,
};
use serde_json::json;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The hand of thesis Fig. 7.14 as this project chose it (the default of `--hand`).
pub const FIG7_14_HAND: &str = include_str!("../../../fixtures/hands/fig7-14-three-fingers.toml");

/// Flags of `modrob grasp manipulate`.
#[derive(clap::Args, Debug, Clone)]
pub struct ManipulateArgs {
    #[command(flatten)]
    pub object: ObjectArgs,
    /// The number of fingers (the planner takes three; it must match the hand).
    #[arg(long, default_value_t = 3)]
    pub fingers: usize,
    /// The goal: the object's turn about its centre, in degrees (counter-clockwise).
    #[arg(long, allow_hyphen_values = true)]
    pub turn: f64,
    /// The hand (TOML; fixtures/hands/fig7-14-three-fingers.toml when omitted).
    #[arg(long, value_name = "FILE")]
    pub hand: Option<PathBuf>,
    /// The largest object-angle step of the search graph, in degrees.
    #[arg(long, default_value_t = 2.0)]
    pub step: f64,
    /// Rolling labels per finger of the search graph.
    #[arg(long, default_value_t = 72)]
    pub grid: usize,
    /// Integration and check points per angle step.
    #[arg(long, default_value_t = 4)]
    pub sub_steps: usize,
    /// Fingertip posture families of the search graph.
    #[arg(long, default_value_t = 3)]
    pub families: usize,
    /// Write snapshots (SVG, as Fig. 7.16), the contact paths (Fig. 7.15) and an
    /// HTML player into DIR.
    #[arg(long, value_name = "DIR")]
    pub frames: Option<PathBuf>,
}

/// The plan as JSON: `{"turned_deg", "phases": [{"kind", "contacts",
/// "object_angle", "fc_modes", "finger_angles", "lifted"}]}`; angles in degrees,
/// contacts as the object curve's parameters, fingers 1-based.
pub fn plan_json(plan: &ManipulationPlan) -> serde_json::Value {
    let phases: Vec<serde_json::Value> = plan
        .phases
        .iter()
        .map(|p| {
            let st = &p.states;
            json!({
                "kind": match p.kind { PhaseKind::Roll => "roll", PhaseKind::Gait => "gait" },
                "contacts": st.iter().map(|s| s.contacts.clone()).collect::<Vec<_>>(),
                "object_angle": st.iter().map(|s| s.psi.to_degrees()).collect::<Vec<_>>(),
                "fc_modes": st.iter().map(|s| s.fc_sets.iter().map(|f| f.iter().map(|i| i + 1).collect::<Vec<_>>()).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "finger_angles": st.iter().map(|s| s.joints.iter().map(|q| q.map(f64::to_degrees)).collect::<Vec<_>>()).collect::<Vec<_>>(),
                "lifted": p.lifted.map(|j| j + 1),
            })
        })
        .collect();
    json!({ "turned_deg": plan.turned.to_degrees(), "phases": phases })
}

/// `modrob grasp manipulate`.
pub fn run(args: &ManipulateArgs) -> Result<(), String> {
    let object =
        modrob_grasp::planar::Object::parse(&args.object.object).map_err(|e| e.to_string())?;
    let hand_text = match &args.hand {
        Some(p) => read_input(p)?,
        None => FIG7_14_HAND.to_string(),
    };
    let hand_name = args
        .hand
        .as_ref()
        .map_or("the built-in Fig. 7.14 hand".to_string(), |p| {
            p.display().to_string()
        });
    let hand = Hand::from_toml(&hand_text).map_err(|e| format!("{hand_name}: {e}"))?;
    if args.fingers != hand.len() {
        return Err(format!(
            "--fingers {} does not match {hand_name}, which has {} fingers",
            args.fingers,
            hand.len()
        ));
    }
    if !args.turn.is_finite() || !args.step.is_finite() {
        return Err("--turn and --step must be finite numbers of degrees".into());
    }
    let m = Manipulation::new(&object, args.object.mu, &hand).map_err(|e| e.to_string())?;
    let opts = PlanOptions {
        turn: args.turn.to_radians(),
        angle_step: args.step.to_radians(),
        sub_steps: args.sub_steps,
        grid: args.grid,
        families: args.families,
    };
    let plan = plan_manipulation(&m, &opts).map_err(|e| e.to_string())?;
    if let Some(dir) = &args.frames {
        write_frames(dir, &object, &hand, args.object.mu, &plan)?;
    }
    if args.object.json {
        return print_json(&plan_json(&plan));
    }
    let s = &plan.stats;
    let mut o = String::new();
    let _ = writeln!(
        o,
        "turned {:.2}° in {} phases: {} rolls, {} relocations in {} gaiting motions",
        plan.turned.to_degrees(),
        plan.phases.len(),
        plan.rolls,
        plan.relocations,
        plan.gaiting_motions
    );
    let _ = writeln!(
        o,
        "fewest relocations of the graph ({} angles of {:.3}°, {} rolling labels per finger, {} posture families, {} nodes): every one of the {} grasps reachable with fewer was expanded",
        s.angles,
        s.angle_step.to_degrees(),
        s.grid,
        s.families,
        s.nodes,
        s.expanded_below
    );
    for (k, p) in plan.phases.iter().enumerate() {
        let (a, b) = (&p.states[0], &p.states[p.states.len() - 1]);
        match p.kind {
            PhaseKind::Roll => {
                let _ = writeln!(
                    o,
                    "{:>3}  roll  psi {:7.2}° → {:7.2}°  u {} → {}  modes {} → {}",
                    k + 1,
                    a.psi.to_degrees(),
                    b.psi.to_degrees(),
                    contacts_text(&a.contacts),
                    contacts_text(&b.contacts),
                    finger_sets_text(&a.fc_sets),
                    finger_sets_text(&b.fc_sets)
                );
            }
            PhaseKind::Gait => {
                let j = p.lifted.unwrap_or(0);
                let _ = writeln!(
                    o,
                    "{:>3}  gait  psi {:7.2}°  lift finger {}: u{} {:.3} → {:.3}  modes {} → {}",
                    k + 1,
                    a.psi.to_degrees(),
                    j + 1,
                    j + 1,
                    a.contacts[j],
                    b.contacts[j],
                    finger_sets_text(&a.fc_sets),
                    finger_sets_text(&b.fc_sets)
                );
            }
        }
    }
    if let Some(dir) = &args.frames {
        let _ = writeln!(
            o,
            "wrote frame-NNN.svg, snapshots.svg|png, contacts.svg|png and player.html to {}",
            dir.display()
        );
    }
    emit(o.strip_suffix('\n').unwrap_or(&o))
}

/// Writes `frame-NNN.svg` (Fig. 7.16's snapshots), `snapshots.svg|png` (them on
/// one sheet), `contacts.svg|png` (Fig. 7.15) and `player.html` into `dir`.
fn write_frames(
    dir: &std::path::Path,
    object: &modrob_grasp::planar::Object,
    hand: &Hand,
    mu: f64,
    plan: &ManipulationPlan,
) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let frames = plan_frames(object, hand, plan, None, 420);
    for (k, f) in frames.iter().enumerate() {
        write_picture(f, &dir.join(format!("frame-{:03}.svg", k + 1)))?;
    }
    let snapshots = sheet(&frames, 5, Some("snapshots (Fig. 7.16)"));
    write_picture(&snapshots, &dir.join("snapshots.svg"))?;
    write_picture(&snapshots, &dir.join("snapshots.png"))?;
    let grid = RegionGrid2::compute(object, mu, 180).map_err(|e| e.to_string())?;
    let mut panels = Vec::new();
    for (a, b) in [(0, 1), (0, 2), (1, 2)] {
        let title = format!("F{}{} (u{}, u{})", a + 1, b + 1, a + 1, b + 1);
        panels.push(
            contact_paths(object, mu, &grid, plan, (a, b), &title, (480, 540))
                .map_err(|e| e.to_string())?,
        );
    }
    let contacts = sheet(
        &panels,
        3,
        Some("contact trajectories over the FC-2 regions (Fig. 7.15)"),
    );
    write_picture(&contacts, &dir.join("contacts.svg"))?;
    write_picture(&contacts, &dir.join("contacts.png"))?;
    let movie = plan_frames(object, hand, plan, Some(4), 560);
    let html = player_html(&movie, "modrob grasp manipulate", 120);
    std::fs::write(dir.join("player.html"), html)
        .map_err(|e| format!("cannot write {}: {e}", dir.join("player.html").display()))
}
