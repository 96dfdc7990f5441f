//! The bars rounded to the simulation grid: whole cells of c0·Δt, the gauge
//! at a whole number of cells from the specimen face, a note where the
//! rounding moved either.

use super::bars::Line;
use super::components::RodParams;
use super::recorder::GaugeCells;
use crate::BarProps;

/// A bar rounded to the simulation grid.
pub(super) struct GridBar {
    pub(super) props: BarProps,
    pub(super) line: Line,
    pub(super) gauge: GaugeCells,
}

/// `p` on the grid of step `dt`, s; `key` names the bar in the note.
pub(super) fn grid_bar(p: &RodParams, dt: f64, key: &str, notes: &mut Vec<String>) -> GridBar {
    let mut props = p.props();
    let c0 = props.wave_speed_m_s();
    let dx = c0 * dt;
    let cells = ((props.length_m / dx).round() as usize).max(2);
    let to_spec = ((p.gauge_to_specimen_mm * 1e-3 / dx).round() as usize).clamp(1, cells - 1);
    let (len, gauge) = (cells as f64 * dx, to_spec as f64 * dx);
    if (len - props.length_m).abs() > 1e-9 || (gauge - p.gauge_to_specimen_mm * 1e-3).abs() > 1e-9 {
        notes.push(format!(
            "{key}: simulated length {:.2} mm and gauge-to-specimen {:.2} mm (rounded to whole cells of {:.3} mm)",
            len * 1e3,
            gauge * 1e3,
            dx * 1e3
        ));
    }
    props.length_m = len;
    GridBar {
        line: Line {
            cells,
            impedance_kg_s: props.impedance_kg_s(),
        },
        gauge: GaugeCells {
            bar: cells,
            to_specimen: to_spec,
        },
        props,
    }
}
