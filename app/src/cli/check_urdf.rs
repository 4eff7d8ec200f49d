//! `taskman check-urdf`: load a URDF hand and report what was found.

use anyhow::Context;
use engine::report::UrdfReport;
use engine::urdf::LoadOptions;

/// Arguments of `taskman check-urdf`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// URDF file, or `builtin:dlr_hit_hand`.
    pub path: String,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// `NAME=DIR`: resolve `package://NAME/…` in DIR (repeatable).
    #[arg(long = "package", value_name = "NAME=DIR")]
    pub packages: Vec<String>,
    /// TOML overriding the automatic hand analysis (finger chains, tips, thumb, palm); see
    /// docs/new-hand.md.
    #[arg(long = "hand-toml", value_name = "FILE")]
    pub hand_toml: Option<std::path::PathBuf>,
}

/// Runs the subcommand.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let mut options = LoadOptions::default();
    for p in &args.packages {
        let (name, dir) = p
            .split_once('=')
            .with_context(|| format!("--package `{p}`: expected NAME=DIR"))?;
        options
            .package_overrides
            .insert(name.to_string(), dir.into());
    }
    let model = engine::builtin::load_hand(&args.path, &options)?;
    // Building the simulation checks what loading alone cannot (e.g. joint loops).
    engine::Sim::new(&model, &engine::SimConfig::default())
        .with_context(|| format!("{}: cannot be simulated", args.path))?;
    let r = UrdfReport::new(&model);
    // Fingers, thumb and the task library this hand supports (the generic adapter's view).
    let hand = generic_urdf::analyse_with_toml(&model, args.hand_toml.as_deref())?;
    if args.json {
        let mut v = serde_json::to_value(&r)?;
        if let Some(obj) = v.as_object_mut() {
            obj.insert("fingers".into(), serde_json::to_value(&hand.fingers)?);
            obj.insert("thumb".into(), serde_json::to_value(&hand.thumb)?);
            obj.insert(
                "supported_tasks".into(),
                serde_json::to_value(&hand.supported_tasks)?,
            );
            obj.insert("refused".into(), serde_json::to_value(&hand.refused)?);
            obj.insert("problems".into(), serde_json::to_value(&hand.problems)?);
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("{}: robot \"{}\"", r.file, r.robot);
    println!(
        "  links: {}   joints: {}   independent DoF: {} ({} free, {} locked)",
        r.links,
        r.joints,
        r.dof,
        r.free_dof,
        r.locked.len()
    );
    let types: Vec<String> = r
        .joint_types
        .iter()
        .map(|(k, v)| format!("{k} {v}"))
        .collect();
    println!("  joint types: {}", types.join(", "));
    if !r.locked.is_empty() {
        println!("  locked joints: {}", r.locked.join(", "));
    }
    println!("  mimic couplings: {}", r.mimic.len());
    for m in &r.mimic {
        println!(
            "    {} = {} * {} + {}",
            m.joint, m.multiplier, m.leader, m.offset
        );
    }
    let fmt = |m: &std::collections::BTreeMap<String, usize>| {
        m.iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    println!("  visual shapes: {}", fmt(&r.visual));
    println!("  collision shapes: {}", fmt(&r.collision));
    println!(
        "  mesh formats: {}",
        if r.mesh_formats.is_empty() {
            "none".into()
        } else {
            fmt(&r.mesh_formats)
        }
    );
    if !r.mass_fallbacks.is_empty() {
        println!(
            "  mass fallback (no/zero inertia): {}",
            r.mass_fallbacks.join(", ")
        );
    }
    for w in &r.warnings {
        println!("  warning: {w}");
    }
    print_hand(&hand);
    Ok(())
}

fn print_hand(hand: &generic_urdf::HandAnalysis) {
    println!("  palm: {}   fingers: {}", hand.palm, hand.fingers.len());
    for f in &hand.fingers {
        let thumb = if f.is_thumb { " (thumb)" } else { "" };
        println!(
            "    {}{thumb}: {} joints, tip {}",
            f.name,
            f.joints.len(),
            f.tip_link
        );
    }
    println!(
        "  supported tasks ({}): {}",
        hand.supported_tasks.len(),
        hand.supported_tasks.join(" ")
    );
    for r in &hand.refused {
        println!("  refused {}: {}", r.task, r.reason);
    }
    for p in &hand.problems {
        println!("  problem: {p}");
    }
}
