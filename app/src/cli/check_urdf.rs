//! `taskman check-urdf`: load a URDF hand and report what was found, what its adapter
//! declares, and — with `--verify` — what of that measurably works.

use anyhow::Context;
use engine::report::UrdfReport;
use engine::urdf::LoadOptions;
use generic_urdf::findings::Refusal;
use tasklib::adapter::TaskSupport;
use workcell::WorkcellConfig;

use super::args::HandArgs;
use super::progress::{Progress, Unit};
use crate::scenario::{Verification, verify};

/// Arguments of `taskman check-urdf`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// URDF file, or `builtin:dlr_hit_hand` (the same as `--hand`, which every command that
    /// takes a hand has).
    #[arg(value_name = "HAND", conflicts_with = "hand")]
    pub path: Option<String>,
    /// The hand (when not given as the first argument) and its overrides.
    #[command(flatten)]
    pub hand: HandArgs,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// `NAME=DIR`: resolve `package://NAME/…` in DIR (repeatable).
    #[arg(long = "package", value_name = "NAME=DIR")]
    pub packages: Vec<String>,
    /// Run every declared task in the simulated workcell (a fresh grasp; 5 mm / 5° in each
    /// direction; the pistol's trigger) and declare only those that work.
    #[arg(long)]
    pub verify: bool,
}

impl Args {
    /// The hand to check: the first argument, else `--hand`.
    fn spec(&self) -> &str {
        self.path.as_deref().unwrap_or(&self.hand.hand)
    }
}

/// What the hand declares, split as the report shows it: supported codes and refusals (a
/// declared task that failed verification is refused with what was measured).
fn declaration(
    declared: &[TaskSupport],
    verification: Option<&Verification>,
) -> (Vec<String>, Vec<Refusal>) {
    let mut supported = Vec::new();
    let mut refused = Vec::new();
    for s in declared {
        let code = s.code();
        let failed = verification
            .and_then(|v| v.verdicts.get(&code))
            .filter(|v| !v.ok);
        match (&s.refusal, failed) {
            (Some(reason), _) => refused.push(Refusal {
                task: code,
                reason: reason.clone(),
            }),
            (None, Some(v)) => refused.push(Refusal {
                task: code,
                reason: format!("declared, but verification failed: {}", v.note),
            }),
            (None, None) => supported.push(code),
        }
    }
    (supported, refused)
}

/// Verifies `declared` on `model`, with its progress on standard error.
fn run_verification(
    args: &Args,
    model: &engine::HandModel,
    declared: &[TaskSupport],
) -> anyhow::Result<Verification> {
    let mut progress = Progress::new("verifying", declared.len() as f64, Unit::Count);
    let base = WorkcellConfig {
        hand: args.spec().to_string(),
        hand_toml: args.hand.hand_toml.clone(),
        ..WorkcellConfig::default()
    };
    let v = verify(model, &base, declared, &mut |done, total, task| {
        progress.set_total(total as f64);
        progress.update(done as f64, task);
    })
    .with_context(|| format!("{}: verifying its tasks", args.spec()))?;
    progress.finish();
    Ok(v)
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
    let model = engine::builtin::load_hand(args.spec(), &options)?;
    // Building the simulation checks what loading alone cannot (e.g. joint loops).
    engine::Sim::new(&model, &engine::SimConfig::default())
        .with_context(|| format!("{}: cannot be simulated", args.spec()))?;
    let r = UrdfReport::new(&model);
    // Fingers and thumb as the generic analysis finds them; the tasks as the adapter the
    // workcell runs for this hand declares them (the built-in hand's own adapter).
    let toml = args.hand.hand_toml.as_deref();
    let hand = generic_urdf::analyse_with_toml(&model, toml)?;
    let adapter = workcell::hand::adapter_for(args.spec(), &model, toml)?;
    let declared = adapter.supported_tasks();
    let sites = grasp_sites(adapter.as_ref());
    let verification = if args.verify {
        Some(run_verification(args, &model, &declared)?)
    } else {
        None
    };
    let (supported, refused) = declaration(&declared, verification.as_ref());
    if args.json {
        let mut v = serde_json::to_value(&r)?;
        if let Some(obj) = v.as_object_mut() {
            obj.insert("fingers".into(), serde_json::to_value(&hand.fingers)?);
            obj.insert("thumb".into(), serde_json::to_value(&hand.thumb)?);
            obj.insert("supported_tasks".into(), serde_json::to_value(&supported)?);
            obj.insert("refused".into(), serde_json::to_value(&refused)?);
            obj.insert("problems".into(), serde_json::to_value(&hand.problems)?);
            obj.insert("grasp_sites".into(), serde_json::to_value(&sites)?);
            if let Some(ver) = &verification {
                obj.insert("verified".into(), serde_json::to_value(&ver.verdicts)?);
            }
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
    print_hand(&hand, &supported, &refused, verification.as_ref());
    for (mode, site) in &sites {
        let [x, y, z] = site.centre_mm;
        println!(
            "  grasp site ({mode} fingers): a {:.1} mm {} at ({x:.1}, {y:.1}, {z:.1}) mm",
            site.width_mm, site.shape
        );
    }
    Ok(())
}

/// Where the adapter places the object for a grasp (`check-urdf`'s `grasp_sites`).
#[derive(Debug, serde::Serialize)]
struct SiteReport {
    /// The object's centre in the hand's root frame (mm).
    centre_mm: [f32; 3],
    /// The object's width (mm): a box's side, a ball's diameter.
    width_mm: f32,
    /// What the site is made for: `box` (the thumb and fingers press across it) or `ball`
    /// (the fingertips press at its centre from around it); `--object auto` places that.
    shape: &'static str,
    /// Its orientation as a unit quaternion `[x, y, z, w]`: its x axis from the thumb
    /// towards the opposing fingers.
    rotation: [f32; 4],
}

/// The grasp site of every finger mode the adapter places an object for, keyed by the
/// number of fingers.
fn grasp_sites(
    adapter: &dyn tasklib::adapter::Adapter,
) -> std::collections::BTreeMap<String, SiteReport> {
    tasklib::FingerMode::ALL
        .into_iter()
        .filter_map(|mode| {
            let s = adapter.grasp_site(mode)?;
            Some((
                mode.fingers().to_string(),
                SiteReport {
                    centre_mm: s.pose.origin.map(|v| v * 1000.0),
                    width_mm: s.width * 1000.0,
                    shape: if s.round { "ball" } else { "box" },
                    rotation: s.pose.rotation,
                },
            ))
        })
        .collect()
}

fn print_hand(
    hand: &generic_urdf::HandAnalysis,
    supported: &[String],
    refused: &[Refusal],
    verification: Option<&Verification>,
) {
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
    let what = if verification.is_some() {
        "verified tasks"
    } else {
        "supported tasks (declared, not verified: add --verify)"
    };
    println!("  {what} ({}): {}", supported.len(), supported.join(" "));
    if let Some(v) = verification {
        for code in supported {
            if let Some(d) = v.verdicts.get(code).filter(|d| !d.unit.is_empty()) {
                println!(
                    "    {code}: {:.1} {} (unintended {:.1})",
                    d.achieved, d.unit, d.unintended
                );
            }
        }
    }
    for r in refused {
        println!("  refused {}: {}", r.task, r.reason);
    }
    for p in &hand.problems {
        println!("  problem: {p}");
    }
}
