//! `modrob enumerate --links B,L,L --joints R,R`: every distinct tree-structured
//! assembly configuration of an inventory (RobotEnumerate, thesis 4.3); with
//! `--loops 1`, every distinct pure single loop, closed and its mobility measured
//! (4.4, Example 4.19).

use crate::common::{big_json, emit, print_json, CommonArgs};
use modrob_aim::enumerate::{count_configurations, Enumeration, Inventory, ShapeCount, Topology};
use modrob_aim::rules::builtin_rules;
use modrob_aim::trees::Tree;
use num_bigint::BigUint;
use serde_json::json;
use std::io::IsTerminal;

/// The most configurations `--kinematic-classes` holds as AIMs at once (it compares
/// every pair's kinematics, Def. 5.12): a million AIMs of a few links is about a
/// gigabyte.
pub const MAX_KINEMATIC_AIMS: u64 = 200_000;

/// Arguments of `modrob enumerate`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The link modules (LINK), comma separated; the base excluded.
    #[arg(long, value_delimiter = ',', required_unless_present = "liu")]
    pub links: Vec<String>,
    /// The joint modules (JOINT), comma separated: one fewer than the links (with the base).
    #[arg(long, value_delimiter = ',', required_unless_present = "liu")]
    pub joints: Vec<String>,
    /// Liu's serial rules over a module database (--catalog modules.json), as
    /// Timor-python's Science2019 iterator: counts `{"liu", "distinct"}`, or --list
    /// streams the assemblies as CoBRA assembly JSON lines.
    #[arg(long, conflicts_with_all = ["links", "joints", "base", "topology", "rule", "gallery", "kinematic_classes"])]
    pub liu: bool,
    /// --liu: fewest joints (Timor's default 0).
    #[arg(long, requires = "liu", default_value_t = 0)]
    pub min_dof: usize,
    /// --liu: most joints (Timor's default 6).
    #[arg(long, requires = "liu", default_value_t = 6)]
    pub max_dof: usize,
    /// --liu: fewest links between two joint modules (default 0).
    #[arg(long, requires = "liu", default_value_t = 0)]
    pub min_links_between_joints: usize,
    /// --liu: most links between two joint modules (default 3).
    #[arg(long, requires = "liu", default_value_t = 3)]
    pub max_links_between_joints: usize,
    /// --liu: most links between the base and the first joint (default 0).
    #[arg(long, requires = "liu", default_value_t = 0)]
    pub max_links_before_first_joint: usize,
    /// --liu: most links between the last joint and the end-effector (default 0).
    #[arg(long, requires = "liu", default_value_t = 0)]
    pub max_links_after_last_joint: usize,
    /// A fixed base (a `fixed` link type): the trees are rooted at it.
    #[arg(long)]
    pub base: Option<String>,
    /// The base's port (1-based) the first joint is mounted on; default: the base
    /// type's own (`base_port` in the catalog; the built-in FB's top face, port 5).
    #[arg(long, requires = "base")]
    pub base_port: Option<usize>,
    /// all, serial (paths; the base at an end) or star.
    #[arg(long, default_value = "all")]
    pub topology: String,
    /// Rules restricting link patterns: different-ends, no-collinear.
    #[arg(long, value_delimiter = ',')]
    pub rule: Vec<String>,
    /// Attach P joints in keyed orientations (Remark of 4.2).
    #[arg(long)]
    pub keyed_p: bool,
    /// Closed loops instead of trees: `--loops 1` enumerates the pure single loops
    /// of the inventory (every link and joint on one cycle, as many joints as
    /// links; 4.4, Example 4.19), closes each numerically and reports its mobility
    /// beside the Grübler–Kutzbach count.
    #[arg(long, value_name = "N", conflicts_with_all = ["liu", "base", "base_port", "rule", "keyed_p", "kinematic_classes", "gallery"])]
    pub loops: Option<usize>,
    /// --loops: seeded starts of each loop's closure solve.
    #[arg(long, requires = "loops", default_value_t = modrob_kinematics::tolerance::CLOSURE_STARTS)]
    pub closure_starts: usize,
    /// --loops: seed of the closure starts.
    #[arg(long, requires = "loops", default_value_t = 0)]
    pub seed: u64,
    /// With --count: also partition the configurations into kinematic equivalence
    /// classes (Def. 5.12; serial robots, rooted at link 1) and report their number.
    #[arg(long)]
    pub kinematic_classes: bool,
    /// Only count (the default when --list is not given).
    #[arg(long, conflicts_with = "list")]
    pub count: bool,
    /// List every configuration: thesis text form separated by blank lines, or JSON lines.
    #[arg(long)]
    pub list: bool,
    /// Refuse to list more configurations than this.
    #[arg(long, default_value_t = 10_000_000)]
    pub max: u64,
    /// Also write a browsable gallery (DIR/index.html, a page per 1000 configurations):
    /// one card per configuration with its drawing, AIM, hashed AIM and rule verdicts.
    #[arg(long, value_name = "DIR")]
    pub gallery: Option<std::path::PathBuf>,
    /// Refuse a gallery of more configurations than this.
    #[arg(long, default_value_t = crate::gallery::DEFAULT_LIMIT)]
    pub gallery_max: usize,
    #[command(flatten)]
    pub dist: crate::dist::DistArgs,
    #[command(flatten)]
    pub common: CommonArgs,
}

/// Prints RobotEnumerate's counts: JSON `{distinct, by_topology, brute_force}` (with
/// `kinematic_classes` when computed) or lines of text.
fn print_count(args: &Args, c: &ShapeCount, classes: Option<usize>) -> Result<(), String> {
    let fixed = args.base.is_some();
    if args.common.json {
        let by: Vec<_> = c
            .by_tree
            .iter()
            .map(|(levels, n)| json!({"topology": Tree::shape_name(levels, fixed), "levels": levels, "distinct": big_json(n)}))
            .collect();
        let mut out = json!({
            "distinct": big_json(&c.distinct),
            "by_topology": by,
            "brute_force": big_json(&c.brute_force),
        });
        if let Some(k) = classes {
            out["kinematic_classes"] = json!(k);
        }
        return print_json(&out);
    }
    crate::out!(
        "{} distinct configurations ({} with symmetry ignored)",
        c.distinct,
        c.brute_force
    )?;
    if let Some(k) = classes {
        crate::out!("{k} kinematic equivalence classes (Def. 5.12)")?;
    }
    for (levels, n) in &c.by_tree {
        crate::out!("  {:<24} {n}", Tree::shape_name(levels, fixed))?;
    }
    Ok(())
}

/// Counts or lists.
pub fn run(args: &Args) -> Result<(), String> {
    if args.liu {
        return run_liu(args);
    }
    if let Some(loops) = args.loops {
        return run_loops(args, loops);
    }
    let catalog = args.common.load_catalog()?;
    let rules = builtin_rules(&args.rule).map_err(|e| e.to_string())?;
    let inventory = Inventory {
        links: args.links.iter().map(|s| s.trim().to_string()).collect(),
        joints: args.joints.iter().map(|s| s.trim().to_string()).collect(),
        base: args.base.clone(),
        base_port: match args.base_port {
            Some(0) => return Err("--base-port counts ports from 1".into()),
            p => p.map(|p| p - 1),
        },
    };
    let topology = Topology::parse(&args.topology).map_err(|e| e.to_string())?;
    if args.dist.sharded() {
        return run_sharded(args, catalog, inventory, topology);
    }
    let listing = args.list || args.gallery.is_some() || args.kinematic_classes;
    // a bar while the trees are prepared (Steps 1–5a), when someone is watching
    let bar = std::io::stderr()
        .is_terminal()
        .then(|| crate::progress::Bar::new("enumerate: preparing"));
    let draw = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.plain(done as u64, total as u64, "tree shapes");
        }
    };
    if !listing {
        let counted =
            count_configurations(&catalog, &inventory, &topology, &rules, args.keyed_p, &draw);
        if let Some(b) = &bar {
            b.finish();
        }
        return print_count(args, &counted.map_err(|e| e.to_string())?, None);
    }
    let prepared =
        Enumeration::with_progress(&catalog, &inventory, &topology, &rules, args.keyed_p, &draw);
    if let Some(b) = &bar {
        b.finish();
    }
    let e = prepared.map_err(|e| e.to_string())?;
    let count = e.count();
    if let Some(dir) = &args.gallery {
        write_gallery(args, &e, &catalog, &count.distinct, dir)?;
    }
    if !args.list {
        let classes = if args.kinematic_classes {
            let limit = args.max.min(MAX_KINEMATIC_AIMS);
            if count.distinct > BigUint::from(limit) {
                return Err(format!(
                    "{} configurations exceed the limit of {limit} (--max {}, at most MAX_KINEMATIC_AIMS = {MAX_KINEMATIC_AIMS}); kinematic classes need every AIM in memory: narrow with --rule or --topology, or count without --kinematic-classes",
                    count.distinct, args.max
                ));
            }
            let aims: Vec<_> = e.aims().collect();
            Some(
                modrob_kinematics::kinematic_classes(&aims, &catalog, 0)
                    .map_err(|e| e.to_string())?
                    .len(),
            )
        } else {
            None
        };
        return print_count(args, &count.into(), classes);
    }
    if count.distinct > BigUint::from(args.max) {
        return Err(format!(
            "{} configurations exceed --max {}; use --count, or raise --max",
            count.distinct, args.max
        ));
    }
    let total = u64::try_from(&count.distinct).unwrap_or(u64::MAX);
    let bar = (std::io::stderr().is_terminal() && total > 10_000)
        .then(|| crate::progress::Bar::new("enumerate: listing"));
    let mut listed = 0u64;
    for aim in e.aims() {
        if args.common.json {
            let line = json!({"links": aim.link_types(), "joints": aim.joint_types(), "matrix": aim.matrix()});
            crate::out!("{line}")?;
        } else {
            if listed > 0 {
                crate::out!("")?;
            }
            crate::out!("{}", aim.to_text().trim_end())?;
        }
        listed += 1;
        if let Some(b) = bar.as_ref().filter(|_| listed.is_multiple_of(1_000)) {
            b.plain(listed, total, "configurations");
        }
    }
    if let Some(b) = &bar {
        b.finish();
    }
    Ok(())
}

/// `--gallery DIR`: every configuration's card, in RobotEnumerate's order.
fn write_gallery(
    args: &Args,
    e: &Enumeration,
    catalog: &modrob_aim::Catalog,
    distinct: &BigUint,
    dir: &std::path::Path,
) -> Result<(), String> {
    let count = u128::try_from(distinct).unwrap_or(u128::MAX);
    let mut hint = String::from("narrow the enumeration");
    if args.rule.is_empty() {
        hint += " with --rule different-ends or --rule no-collinear";
    }
    if args.topology == "all" {
        hint += ", or with --topology serial or star";
    }
    hint += &format!(", or raise --gallery-max (now {})", args.gallery_max);
    modrob_draw::gallery::check_limit(count, args.gallery_max, &hint).map_err(|e| e.to_string())?;
    let maker = crate::gallery::card_maker(catalog, &args.rule)?;
    let cards = e
        .aims()
        .enumerate()
        .map(|(k, aim)| {
            maker
                .card(&aim, format!("configuration {}", k + 1), &[])
                .map_err(|e| e.to_string())
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut description = format!(
        "RobotEnumerate (thesis 4.3): {} distinct configurations of LINK = {{{}}}, JOINT = {{{}}}",
        cards.len(),
        args.links.join(", "),
        args.joints.join(", ")
    );
    if let Some(b) = &args.base {
        description += &format!(", fixed base {b}");
    }
    description += &format!("; topology {}", args.topology);
    if !args.rule.is_empty() {
        description += &format!("; filtered by {}", args.rule.join(", "));
    }
    description += ". Drawn at the zero posture (iso view, base dark); reach is the farthest link origin from the base's.";
    crate::gallery::write(
        dir,
        &modrob_draw::gallery::Gallery {
            title: "modrob enumerate".into(),
            description,
            cards,
            sort: None,
        },
    )
}

/// `modrob enumerate --liu --catalog modules.json …`: Liu's serial rules over a module
/// database (`modrob_aim::liu`), counted — `liu`, Timor's `len(Science2019(…))`, and
/// `distinct`, the assemblies that are distinct robots up to module symmetry
/// (canonical forms), and `kinematic_classes` (Def. 5.12) where there are at most
/// [`KINEMATIC_CLASSES_LIMIT`] — or listed as CoBRA assembly JSON lines.
fn run_liu(args: &Args) -> Result<(), String> {
    let db = args.common.load_module_db()?;
    let rules = modrob_aim::liu::LiuRules {
        min_dof: args.min_dof,
        max_dof: args.max_dof,
        min_links_between_joints: args.min_links_between_joints,
        max_links_between_joints: args.max_links_between_joints,
        max_links_before_first_joint: args.max_links_before_first_joint,
        max_links_after_last_joint: args.max_links_after_last_joint,
    };
    if args.dist.sharded() {
        return run_liu_sharded(args, db, rules);
    }
    let space = rules.space(&db)?;
    let liu = space.count()?;
    if args.list {
        if liu > u128::from(args.max) {
            return Err(format!(
                "{liu} assemblies; --max {} refuses to list more (raise --max, or --count)",
                args.max
            ));
        }
        let mut failure = None;
        space.for_each(|chain| {
            let ids: Vec<&str> = chain.iter().map(|&i| db.modules[i].id()).collect();
            match modrob_aim::cobra::Assembly::serial(&db, &ids) {
                Ok(a) => match emit(&a.to_json().to_string()) {
                    Ok(()) => true,
                    Err(e) => {
                        failure = Some(e);
                        false
                    }
                },
                Err(e) => {
                    failure = Some(format!("assembly {}: {e}", ids.join(" ")));
                    false
                }
            }
        });
        return failure.map_or(Ok(()), Err);
    }
    print_liu_count(args, &db, &rules, &space, liu)
}

/// Prints Liu's counts: `liu` (the number of assemblies), and, computed on this
/// process, the distinct robots and the kinematic classes.
fn print_liu_count(
    args: &Args,
    db: &modrob_aim::ModuleDb,
    rules: &modrob_aim::liu::LiuRules,
    space: &modrob_aim::liu::LiuSpace<'_>,
    liu: u128,
) -> Result<(), String> {
    let distinct = space.distinct_robots(modrob_aim::liu::DISTINCT_LISTING_LIMIT)?;
    let classes = liu_kinematic_classes(space, liu);
    let (classes_json, classes_text) = match &classes {
        Ok(n) => (serde_json::json!(n), n.to_string()),
        Err(reason) => (serde_json::Value::Null, format!("not computed ({reason})")),
    };
    if args.common.json {
        let mut v = serde_json::json!({
            "liu": big_json(&BigUint::from(liu)),
            "distinct": distinct.map(|(n, _)| big_json(&BigUint::from(n))),
            "distinct_method": distinct.map(|(_, m)| m.as_str()),
            "kinematic_classes": classes_json,
            "module_set": db.name,
            "rules": {
                "min_dof": rules.min_dof,
                "max_dof": rules.max_dof,
                "min_links_between_joints": rules.min_links_between_joints,
                "max_links_between_joints": rules.max_links_between_joints,
                "max_links_before_first_joint": rules.max_links_before_first_joint,
                "max_links_after_last_joint": rules.max_links_after_last_joint,
            },
        });
        if let Err(reason) = &classes {
            v["kinematic_classes_reason"] = serde_json::json!(reason);
        }
        print_json(&v)
    } else {
        let distinct = distinct.map_or("an unknown number".to_string(), |(n, _)| n.to_string());
        emit(&format!(
            "{liu} assemblies by Liu's rules (Timor's Science2019), {distinct} of them distinct robots up to module symmetry (canonical forms: identical modules merged, connectors up to each module's rotation group); kinematic classes (Def. 5.12): {classes_text}"
        ))
    }
}

/// The most assemblies whose kinematic classes `enumerate --liu` computes: each is
/// built into its kinematic model and compared with the others of its `(d, α)`
/// bucket, up to `n²/2` equivalence tests.
pub const KINEMATIC_CLASSES_LIMIT: u128 = 2_000;

/// The number of kinematic equivalence classes (Def. 5.12) of the `liu` assemblies of
/// `space`, or why it is not computed (more than [`KINEMATIC_CLASSES_LIMIT`]).
fn liu_kinematic_classes(
    space: &modrob_aim::liu::LiuSpace<'_>,
    liu: u128,
) -> Result<usize, String> {
    use modrob_kinematics::assembly::AssemblyModel;
    use modrob_kinematics::equivalence::{assembly_chain, chain_classes};
    if liu > KINEMATIC_CLASSES_LIMIT {
        return Err(format!(
            "{liu} assemblies are more than the {KINEMATIC_CLASSES_LIMIT} whose kinematic models are compared pairwise"
        ));
    }
    let db = space.db();
    let mut chains = Vec::new();
    let mut failure = None;
    space.for_each(|chain| {
        let ids: Vec<&str> = chain.iter().map(|&i| db.modules[i].id()).collect();
        let built = modrob_aim::cobra::Assembly::serial(db, &ids)
            .and_then(|a| AssemblyModel::new(db, &a))
            .and_then(|m| assembly_chain(&m));
        match built {
            Ok(c) => {
                chains.push(c);
                true
            }
            Err(e) => {
                failure = Some(format!("assembly {}: {e}", ids.join(" ")));
                false
            }
        }
    });
    if let Some(e) = failure {
        return Err(e);
    }
    Ok(chain_classes(&chains).len())
}

/// What every process of a sharded enumeration must agree on: the catalog's (or
/// module database's) bytes and every flag that shapes the output.
fn description(args: &Args) -> Result<Vec<u8>, String> {
    let mut d = match &args.common.catalog {
        Some(p) => crate::common::read_input(p)?.into_bytes(),
        None => b"thesis catalog".to_vec(),
    };
    d.extend(
        format!(
            "\0{:?}",
            (
                &args.links,
                &args.joints,
                &args.base,
                &args.base_port,
                &args.topology,
                &args.rule,
                args.keyed_p,
                args.list,
                args.max,
                args.common.json,
                args.dist.range,
            )
        )
        .bytes(),
    );
    d.extend(
        format!(
            "\0{:?}",
            (
                args.liu,
                args.min_dof,
                args.max_dof,
                args.min_links_between_joints,
                args.max_links_between_joints,
                args.max_links_before_first_joint,
                args.max_links_after_last_joint,
            )
        )
        .bytes(),
    );
    Ok(d)
}

/// The progress of a sharded enumeration on process 0 when someone is watching (as
/// on one process): the blocks done by all workers together, drawn as worker 0
/// receives them.
type ShardProgress = std::sync::Arc<dyn Fn(modrob_dist::Share) + Send + Sync>;

/// A bar labelled `label` on process 0 when stderr is a terminal, and the progress
/// callback that draws it (nothing otherwise).
fn sharded_bar(
    cluster: &modrob_dist::Cluster,
    label: &str,
) -> (Option<std::sync::Arc<crate::progress::Bar>>, ShardProgress) {
    if cluster.process != 0 || !std::io::stderr().is_terminal() {
        return (None, std::sync::Arc::new(|_| {}));
    }
    let bar = std::sync::Arc::new(crate::progress::Bar::new(label));
    let drawn = std::sync::Arc::clone(&bar);
    let progress: ShardProgress = std::sync::Arc::new(move |s: modrob_dist::Share| {
        drawn.plain(s.done, s.total, "blocks");
    });
    (Some(bar), progress)
}

/// `enumerate --count | --list` sharded (`--workers`, `--processes`, `--resume`):
/// the configurations visited by block on every worker (`modrob_dist::enumerate`),
/// the counts per tree shape and the listing put together on process 0, which
/// prints what one process prints. The others print nothing.
fn run_sharded(
    args: &Args,
    catalog: modrob_aim::Catalog,
    inventory: Inventory,
    topology: Topology,
) -> Result<(), String> {
    if args.gallery.is_some() || args.kinematic_classes {
        return Err("--gallery and --kinematic-classes are not available with --workers, --processes or --resume: they need every AIM on one process".into());
    }
    let cluster = crate::dist::cluster(&args.dist, &description(args)?)?;
    let catalog: &'static modrob_aim::Catalog = Box::leak(Box::new(catalog));
    let names = args.rule.clone();
    let keyed = args.keyed_p;
    let (inv, top) = (inventory.clone(), topology.clone());
    let make = move || {
        let rules = builtin_rules(&names)?;
        Enumeration::new(catalog, &inv, &top, &rules, keyed)
    };
    // Refused on every process alike before they connect, as one process refuses.
    let e = make().map_err(|e| e.to_string())?;
    let count = e.count();
    if args.list && count.distinct > BigUint::from(args.max) {
        return Err(format!(
            "{} configurations exceed --max {}; use --count, or raise --max",
            count.distinct, args.max
        ));
    }
    let limit = if args.list {
        usize::try_from(&count.distinct).map_err(|_| "too many configurations to list")?
    } else {
        0
    };
    let run = format!("modrob enumerate, run {:016x}", cluster.fingerprint);
    let plan = modrob_dist::Plan {
        range: args.dist.range,
        resume: args.dist.resume.clone(),
    };
    let (bar, progress) = sharded_bar(&cluster, "enumerate: sharded");
    let tally =
        modrob_dist::enumerate(&cluster, make, |_, _, _| true, limit, &run, &plan, progress)
            .map_err(|e| e.to_string());
    if let Some(b) = &bar {
        b.finish();
    }
    let Some(tally) = tally? else {
        return Ok(());
    };
    if args.list {
        for (i, l) in tally.listed.iter().enumerate() {
            let aim = e.aim(l.tree, &l.tuple).map_err(|e| e.to_string())?;
            if args.common.json {
                let line = json!({"links": aim.link_types(), "joints": aim.joint_types(), "matrix": aim.matrix()});
                crate::out!("{line}")?;
            } else {
                if i > 0 {
                    crate::out!("")?;
                }
                crate::out!("{}", aim.to_text().trim_end())?;
            }
        }
        return Ok(());
    }
    // The one-process count, for its order of tree shapes and its count with
    // symmetry ignored; the distinct counts are the sharded listing's, which must
    // agree with it shape by shape.
    let rules = builtin_rules(&args.rule).map_err(|e| e.to_string())?;
    let one = count_configurations(
        catalog,
        &inventory,
        &topology,
        &rules,
        args.keyed_p,
        &|_, _| {},
    )
    .map_err(|e| e.to_string())?;
    let mut by_tree: Vec<(Vec<usize>, BigUint)> = one
        .by_tree
        .iter()
        .map(|(levels, _)| (levels.clone(), BigUint::from(0u8)))
        .collect();
    for (k, n) in tally.matched_by_tree.iter().enumerate() {
        let shape = e
            .tree_shape(k)
            .ok_or("a specialised tree beyond the enumeration's")?;
        match by_tree.iter_mut().find(|(t, _)| *t == shape) {
            Some((_, c)) => *c += *n,
            None => by_tree.push((shape, BigUint::from(*n))),
        }
    }
    let sharded = ShapeCount {
        distinct: BigUint::from(tally.tuples),
        by_tree,
        brute_force: one.brute_force.clone(),
    };
    if sharded.distinct != one.distinct || sharded.by_tree != one.by_tree {
        return Err(format!(
            "the sharded listing counts {} configurations, the one-process count {}: please report this",
            sharded.distinct, one.distinct
        ));
    }
    print_count(args, &sharded, None)
}

/// `enumerate --liu --count | --list` sharded: the assemblies listed by block on
/// every worker (`modrob_dist::liu`), the CoBRA lines rendered there, put back in
/// Timor's order on process 0, which prints what one process prints (the distinct
/// robots and kinematic classes of `--count` computed there, as on one process).
fn run_liu_sharded(
    args: &Args,
    db: modrob_aim::ModuleDb,
    rules: modrob_aim::liu::LiuRules,
) -> Result<(), String> {
    let cluster = crate::dist::cluster(&args.dist, &description(args)?)?;
    let db: &'static modrob_aim::ModuleDb = Box::leak(Box::new(db));
    let space = rules.space(db)?;
    let liu = space.count()?;
    if args.list && liu > u128::from(args.max) {
        return Err(format!(
            "{liu} assemblies; --max {} refuses to list more (raise --max, or --count)",
            args.max
        ));
    }
    let limit = if args.list {
        usize::try_from(liu).map_err(|_| "too many assemblies to list")?
    } else {
        0
    };
    let r = rules.clone();
    let make = move || r.space(db);
    let run = format!("modrob enumerate --liu, run {:016x}", cluster.fingerprint);
    let plan = modrob_dist::Plan {
        range: args.dist.range,
        resume: args.dist.resume.clone(),
    };
    let (bar, progress) = sharded_bar(&cluster, "enumerate --liu: sharded");
    let tally =
        modrob_dist::liu(&cluster, make, limit, &run, &plan, progress).map_err(|e| e.to_string());
    if let Some(b) = &bar {
        b.finish();
    }
    let Some(tally) = tally? else {
        return Ok(());
    };
    if tally.assemblies != liu {
        return Err(format!(
            "the sharded listing has {} assemblies, the count {liu}: please report this",
            tally.assemblies
        ));
    }
    if args.list {
        for l in &tally.lines {
            emit(l)?;
        }
        return Ok(());
    }
    print_liu_count(args, db, &rules, &space, tally.assemblies)
}

/// `modrob enumerate --links L,L,L,L --joints R,R,R,R --loops 1`: the distinct pure
/// loops (`modrob_aim::loops`), each closed and its mobility measured
/// (`modrob_kinematics::closure`). Counts `{distinct, labelled, assemblable,
/// not_assemblable, by_mobility, overconstrained, unverified}`, or with --list one
/// loop per entry: its AIM, mobility, the Grübler–Kutzbach counts and a closed
/// posture.
fn run_loops(args: &Args, loops: usize) -> Result<(), String> {
    use modrob_kinematics::closure::{close_loops, ClosureOptions, LoopTally};
    if loops != 1 {
        return Err(format!(
            "--loops {loops}: only single loops are enumerated (--loops 1); trees are the default"
        ));
    }
    if args.topology != "all" {
        return Err("--topology chooses tree shapes; a loop is one cycle (drop --topology)".into());
    }
    if args.dist.sharded() {
        return Err("--loops runs on one process; drop --workers/--processes".into());
    }
    if args.closure_starts == 0 {
        return Err("--closure-starts 0: a loop needs one start at least to be closed".into());
    }
    let catalog = args.common.load_catalog()?;
    let links: Vec<String> = args.links.iter().map(|s| s.trim().to_string()).collect();
    let joints: Vec<String> = args.joints.iter().map(|s| s.trim().to_string()).collect();
    let e = modrob_aim::loops::LoopEnumeration::new(&catalog, &links, &joints, None)
        .map_err(|e| e.to_string())?;
    let count = e.count();
    if count.distinct > BigUint::from(args.max) {
        return Err(format!(
            "{} distinct loops exceed --max {}; every loop is closed numerically: raise --max or take a smaller inventory",
            count.distinct, args.max
        ));
    }
    let aims: Vec<modrob_aim::Aim> = e.iter().collect();
    let options = ClosureOptions {
        starts: args.closure_starts,
        seed: args.seed,
        ..ClosureOptions::default()
    };
    let closures = close_loops(&aims, &catalog, &options).map_err(|e| e.to_string())?;
    if args.list {
        for (k, (aim, c)) in aims.iter().zip(&closures).enumerate() {
            let posture = c.postures.first().map(|p| p.angles.clone());
            if args.common.json {
                let line = json!({
                    "links": aim.link_types(),
                    "joints": aim.joint_types(),
                    "matrix": aim.matrix(),
                    "closes": c.closes(),
                    "mobility": c.mobility,
                    "first_order_mobility": c.first_order_mobility,
                    "mobility_verified": c.mobility_verified,
                    "rank": c.rank,
                    "kind": c.kind.map(|k| k.as_str()),
                    "gruebler_spatial": c.gruebler_spatial,
                    "gruebler_planar": c.gruebler_planar,
                    "posture": posture,
                    "residual": c.postures.first().map(|p| p.residual),
                    "postures_found": c.postures.len(),
                });
                crate::out!("{line}")?;
            } else {
                if k > 0 {
                    crate::out!("")?;
                }
                crate::out!("# loop {}: {}", k + 1, describe(c))?;
                crate::out!("{}", aim.to_text().trim_end())?;
            }
        }
        return Ok(());
    }
    let t = LoopTally::of(&closures);
    if args.common.json {
        let by: Vec<_> = t
            .by_mobility
            .iter()
            .map(|((m, kind), n)| json!({"mobility": m, "kind": kind, "loops": n}))
            .collect();
        return print_json(&json!({
            "distinct": big_json(&count.distinct),
            "labelled": big_json(&count.labelled),
            "assemblable": t.loops - t.not_assemblable,
            "not_assemblable": t.not_assemblable,
            "mobile": t.mobile(),
            "by_mobility": by,
            "overconstrained": t.overconstrained,
            "unverified": t.unverified,
            "gruebler_spatial": closures.first().map(|c| c.gruebler_spatial),
        }));
    }
    crate::out!(
        "{} distinct single loops ({} with symmetry ignored)",
        count.distinct,
        count.labelled
    )?;
    crate::out!(
        "  {} close ({} mobile), {} have no closed posture from {} starts",
        t.loops - t.not_assemblable,
        t.mobile(),
        t.not_assemblable,
        args.closure_starts
    )?;
    for ((m, kind), n) in &t.by_mobility {
        crate::out!("  mobility {m}, {kind:<9} {n}")?;
    }
    if let Some(c) = closures.first() {
        crate::out!(
            "  Grübler–Kutzbach: spatial 6(m − 1 − n) + Σf = {}, planar/spherical 3(m − 1 − n) + Σf = {}; {} closing loops are more mobile than the spatial count",
            c.gruebler_spatial,
            c.gruebler_planar,
            t.overconstrained
        )?;
    }
    if t.unverified > 0 {
        crate::out!(
            "  {} closing loops are shaky: more mobile to first order than by continuation",
            t.unverified
        )?;
    }
    Ok(())
}

/// One line on a loop's closure for the text listing.
fn describe(c: &modrob_kinematics::LoopClosure) -> String {
    match (c.mobility, c.kind, c.postures.first()) {
        (Some(m), Some(k), Some(p)) => format!(
            "{} loop, mobility {m}{} (Grübler–Kutzbach spatial {}, planar {}), closed at [{}]",
            k.as_str(),
            match c.first_order_mobility {
                Some(f) if !c.mobility_verified => format!(" (first order {f}: shaky)"),
                _ => String::new(),
            },
            c.gruebler_spatial,
            c.gruebler_planar,
            p.angles
                .iter()
                .map(|a| format!("{a:.6}"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        _ => format!(
            "not assemblable: no closed posture found (Grübler–Kutzbach spatial {})",
            c.gruebler_spatial
        ),
    }
}
