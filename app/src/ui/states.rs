//! Master and slave TaskMan state machines as diagrams: one node per state family, edges taken
//! from the state machines' own rules (`tasklib::master::next_state`, `tasklib::slave::check`),
//! the active node highlighted.

use tasklib::gesture::{FingerMode, Formation, Gesture, Manipulation};
use tasklib::state::{MasterState, SlaveState, TriggerState};

/// A diagram node: label and grid cell (column, row).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Node {
    /// Label.
    pub label: &'static str,
    /// Column.
    pub col: u8,
    /// Row.
    pub row: u8,
}

const fn node(label: &'static str, col: u8, row: u8) -> Node {
    Node { label, col, row }
}

/// Nodes of the master diagram (formations are master-only).
pub const MASTER_NODES: [Node; 11] = [
    node("STANDBY", 1, 0),
    node("FORM2", 0, 1),
    node("FORM3", 1, 1),
    node("PISTOL", 3, 1),
    node("GRASP2", 0, 2),
    node("GRASP3", 1, 2),
    node("GRASP5", 2, 2),
    node("PISTOL:SQ", 3, 2),
    node("MANIP2", 0, 3),
    node("MANIP3", 1, 3),
    node("MANIP5", 2, 3),
];

/// Nodes of the slave diagram: the master's without formations.
pub const SLAVE_NODES: [Node; 9] = [
    node("STANDBY", 1, 0),
    node("PISTOL", 3, 1),
    node("GRASP2", 0, 2),
    node("GRASP3", 1, 2),
    node("GRASP5", 2, 2),
    node("PISTOL:SQ", 3, 2),
    node("MANIP2", 0, 3),
    node("MANIP3", 1, 3),
    node("MANIP5", 2, 3),
];

fn mode_offset(m: FingerMode) -> usize {
    match m {
        FingerMode::Two => 0,
        FingerMode::Three => 1,
        FingerMode::Five => 2,
    }
}

/// Index into [`SLAVE_NODES`] of a slave state.
pub fn slave_node(s: SlaveState) -> usize {
    match s {
        SlaveState::Standby => 0,
        SlaveState::Pistol(TriggerState::Released) => 1,
        SlaveState::Grasp(m) => 2 + mode_offset(m),
        SlaveState::Pistol(TriggerState::Squeezed) => 5,
        SlaveState::Manipulate { mode, .. } => 6 + mode_offset(mode),
    }
}

/// Index into [`MASTER_NODES`] of a master state.
pub fn master_node(s: MasterState) -> usize {
    match s {
        MasterState::Formation(Formation::Two) => 1,
        MasterState::Formation(Formation::Three) => 2,
        other => {
            let k = slave_node(other.slave_projection());
            // Slave nodes map onto the master's after the two formation nodes.
            if k == 0 { 0 } else { k + 2 }
        }
    }
}

/// One representative state per node (Manipulate with X-rotate-positive, valid in every mode).
fn slave_representatives() -> Vec<SlaveState> {
    let manip = Manipulation::ALL[1];
    let mut v = vec![
        SlaveState::Standby,
        SlaveState::Pistol(TriggerState::Released),
    ];
    v.extend(FingerMode::ALL.map(SlaveState::Grasp));
    v.push(SlaveState::Pistol(TriggerState::Squeezed));
    v.extend(FingerMode::ALL.map(|mode| SlaveState::Manipulate { mode, manip }));
    v
}

fn master_representatives() -> Vec<MasterState> {
    let manip = Manipulation::ALL[1];
    let mut v = vec![
        MasterState::Standby,
        MasterState::Formation(Formation::Two),
        MasterState::Formation(Formation::Three),
        MasterState::Pistol(TriggerState::Released),
    ];
    v.extend(FingerMode::ALL.map(MasterState::Grasp));
    v.push(MasterState::Pistol(TriggerState::Squeezed));
    v.extend(FingerMode::ALL.map(|mode| MasterState::Manipulate { mode, manip }));
    v
}

/// Edges `(from, to)` between [`MASTER_NODES`]: some gesture leads from one to the other.
pub fn master_edges() -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for s in master_representatives() {
        for g in Gesture::ALL {
            if let Ok(to) = tasklib::master::next_state(s, g) {
                let e = (master_node(s), master_node(to));
                if e.0 != e.1 && !out.contains(&e) {
                    out.push(e);
                }
            }
        }
    }
    out
}

/// Edges `(from, to)` between [`SLAVE_NODES`] that the slave accepts.
pub fn slave_edges() -> Vec<(usize, usize)> {
    let reps = slave_representatives();
    let mut out = Vec::new();
    for &a in &reps {
        for &b in &reps {
            let e = (slave_node(a), slave_node(b));
            if e.0 != e.1 && tasklib::slave::check(a, b).is_ok() && !out.contains(&e) {
                out.push(e);
            }
        }
    }
    out
}

/// Draws a diagram of `nodes` and `edges` with node `active` highlighted; `detail` is shown
/// under the diagram (e.g. the full state label).
pub fn draw(
    ui: &mut egui::Ui,
    nodes: &[Node],
    edges: &[(usize, usize)],
    active: usize,
    highlight: egui::Color32,
) {
    let width = ui.available_width().max(200.0);
    let cell = egui::vec2(width / 4.0, 26.0);
    let (rect, _) = ui.allocate_exact_size(egui::vec2(width, cell.y * 4.0), egui::Sense::hover());
    let p = ui.painter_at(rect);
    let centre = |n: &Node| {
        rect.min
            + egui::vec2(
                (f32::from(n.col) + 0.5) * cell.x,
                (f32::from(n.row) + 0.5) * cell.y,
            )
    };
    let edge_stroke = egui::Stroke::new(1.0, egui::Color32::from_gray(90));
    for &(a, b) in edges {
        if let (Some(na), Some(nb)) = (nodes.get(a), nodes.get(b)) {
            p.line_segment([centre(na), centre(nb)], edge_stroke);
        }
    }
    let font = egui::FontId::monospace(11.0);
    for (i, n) in nodes.iter().enumerate() {
        let r = egui::Rect::from_center_size(centre(n), cell - egui::vec2(8.0, 6.0));
        let on = i == active;
        let fill = if on {
            highlight
        } else {
            egui::Color32::from_gray(45)
        };
        p.rect_filled(r, 4.0, fill);
        p.rect_stroke(
            r,
            4.0,
            egui::Stroke::new(1.0, egui::Color32::from_gray(110)),
            egui::StrokeKind::Inside,
        );
        let text = if on {
            egui::Color32::BLACK
        } else {
            egui::Color32::from_gray(200)
        };
        p.text(
            r.center(),
            egui::Align2::CENTER_CENTER,
            n.label,
            font.clone(),
            text,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_state_has_a_node() {
        for s in master_representatives() {
            assert!(master_node(s) < MASTER_NODES.len());
        }
        assert_eq!(
            MASTER_NODES[master_node(MasterState::Standby)].label,
            "STANDBY"
        );
        assert_eq!(
            MASTER_NODES[master_node(MasterState::Grasp(FingerMode::Five))].label,
            "GRASP5"
        );
        assert_eq!(
            SLAVE_NODES[slave_node(SlaveState::Pistol(TriggerState::Squeezed))].label,
            "PISTOL:SQ"
        );
        for s in slave_representatives() {
            // The master's node of a slave-visible state carries the same label.
            let m = match s {
                SlaveState::Standby => MasterState::Standby,
                SlaveState::Grasp(m) => MasterState::Grasp(m),
                SlaveState::Manipulate { mode, manip } => MasterState::Manipulate { mode, manip },
                SlaveState::Pistol(t) => MasterState::Pistol(t),
            };
            assert_eq!(
                SLAVE_NODES[slave_node(s)].label,
                MASTER_NODES[master_node(m)].label
            );
        }
    }

    #[test]
    fn edges_follow_the_state_machines() {
        let m = master_edges();
        let idx = |l: &str| MASTER_NODES.iter().position(|n| n.label == l);
        let (Some(standby), Some(form3), Some(grasp3), Some(manip3)) =
            (idx("STANDBY"), idx("FORM3"), idx("GRASP3"), idx("MANIP3"))
        else {
            panic!("missing nodes");
        };
        assert!(m.contains(&(standby, form3)), "{m:?}");
        assert!(m.contains(&(form3, grasp3)), "{m:?}");
        assert!(m.contains(&(grasp3, manip3)), "{m:?}");
        assert!(!m.contains(&(standby, manip3)), "{m:?}");
        let s = slave_edges();
        assert!(!s.is_empty());
    }
}
