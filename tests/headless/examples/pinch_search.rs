//! Tries box pinch placements for the built-in hand in physics: each candidate is pinched in
//! the simulated workcell under gravity, at its placement and at jittered copies (±0.1 mm,
//! ±2 mrad on every number), and each DoF is commanded Table IV's range both ways
//! ([`headless::spans`]). A candidate's figure is its least span share over the copies: a
//! pinch near its limits is chaotic, and one good only to the last digit drops the box at
//! the next.
//!
//! `workspace_search --two --candidates | cargo run --release -p headless --example
//! pinch_search [-- --copies N] [--seed S]`: reads one candidate per line, the last 11
//! numbers of each (box centre x y z in m, pitch and yaw in rad, thumb and index
//! `[abd, MCP, PIP]` in rad; `dlr_hit_hand::site::BoxGrasp`), and prints per candidate the
//! least share, each DoF's least share and the numbers, then the best. Keep the best as the
//! next `--around` and repeat to climb.
#![allow(clippy::unwrap_used, clippy::expect_used)] // a tool: a panic is its error report

use std::io::BufRead;

use dlr_hit_hand::site::{BOX_GRASP, BoxGrasp};
use dlr_hit_hand::{DlrHitHand, GraspConfig};
use headless::spans::{dofs, shares, spans};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tasklib::FingerMode;
use taskman::scenario::DirectSlave;
use workcell::{ObjectKind, Workcell, WorkcellConfig};

/// The pinch placement the 11 numbers describe.
fn pinch(v: &[f32; 11]) -> BoxGrasp {
    BoxGrasp {
        size: BOX_GRASP.size,
        centre: [v[0], v[1], v[2]],
        pitch: v[3],
        yaw: v[4],
        contact: [[v[5], v[6], v[7]], [v[8], v[9], v[10]], [0.0; 3]],
    }
}

/// The least span share of each 2-finger DoF ([`headless::spans::TABLE_IV`] order).
fn pinch_shares(v: &[f32; 11]) -> [f32; 6] {
    let sites = [pinch(v), BOX_GRASP, BOX_GRASP];
    let fresh = || {
        let adapter = DlrHitHand::with_placements(GraspConfig::default(), sites).unwrap();
        let config = WorkcellConfig {
            object: ObjectKind::Box,
            mode: FingerMode::Two,
            ..WorkcellConfig::default()
        };
        let model = engine::builtin::dlr_hit_hand().unwrap();
        DirectSlave::new(Workcell::with_adapter(model, config, Box::new(adapter)).unwrap())
    };
    shares(&spans(fresh, FingerMode::Two).0)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let flag = |name: &str, default: u64| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1))
            .map_or(default, |v| v.parse().expect("a whole number"))
    };
    let copies = flag("--copies", 3).max(1);
    let mut rng = ChaCha8Rng::seed_from_u64(flag("--seed", 1));
    let mut best: Option<(f32, String)> = None;
    for line in std::io::stdin().lock().lines() {
        let line = line.expect("stdin");
        let numbers: Vec<f32> = line
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        let Some(tail) = numbers.len().checked_sub(11).map(|k| &numbers[k..]) else {
            continue;
        };
        let v: [f32; 11] = tail.try_into().expect("11 numbers");
        let mut least = [f32::INFINITY; 6];
        for copy in 0..copies {
            let mut w = v;
            if copy > 0 {
                for (i, x) in w.iter_mut().enumerate() {
                    let jitter = if i < 3 { 1e-4 } else { 2e-3 };
                    *x += rng.random_range(-jitter..jitter);
                }
            }
            let s = pinch_shares(&w);
            for d in 0..6 {
                least[d] = least[d].min(s[d]);
            }
        }
        let worst = dofs(FingerMode::Two)
            .map(|d| least[d.index()])
            .fold(f32::INFINITY, f32::min);
        let row: Vec<String> = dofs(FingerMode::Two)
            .map(|d| format!("{d} {:.2}", least[d.index()]))
            .collect();
        let text: Vec<String> = v.iter().map(|x| format!("{x:.6}")).collect();
        let text = text.join(" ");
        println!("{worst:.2} [{}] {text}", row.join(", "));
        if best.as_ref().is_none_or(|(b, _)| worst > *b) {
            best = Some((worst, text));
        }
    }
    if let Some((worst, text)) = best {
        println!("best {worst:.2}: {text}");
    }
}
