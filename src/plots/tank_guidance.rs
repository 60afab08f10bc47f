//! The tank's operating guidance as a picture (NR 667 Sec 1 [3.2.6]): the filling level that
//! minimises the roll against the wave encounter period, one line per loading condition, for
//! parametric roll (roll at twice the encounter period, solid) and synchronous roll (dashed).
//! The numbers are [`crate::devices::guidance::operating_guidance`]'s.

use super::{Figure, legend, padded_range, xy_chart};
use crate::devices::guidance::GuidanceRow;
use plotters::coord::Shift;
use plotters::prelude::*;

/// The figure of a guidance table.
#[derive(Debug, Clone)]
pub struct TankGuidanceFigure {
    /// Title (ship name).
    pub title: String,
    /// The rows, condition by condition (as `operating_guidance` returns them).
    pub rows: Vec<GuidanceRow>,
    /// The tank's valid range of levels, m (drawn as the y range).
    pub level_range_m: (f64, f64),
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

impl Figure for TankGuidanceFigure {
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
    ) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
        root.fill(&WHITE)?;
        let xr = padded_range(self.rows.iter().map(|r| r.encounter_period_s), 0.05, 1.0);
        let (lo, hi) = self.level_range_m;
        let mut chart = xy_chart(
            root,
            &format!(
                "{} — tank filling level against roll (NR 667 Sec 1 [3.2.6])",
                self.title
            ),
            "wave encounter period Te (s)",
            "filling level (m)",
            xr,
            lo..hi,
        )?;
        let mut names: Vec<&str> = Vec::new();
        for r in &self.rows {
            if !names.contains(&r.condition.as_str()) {
                names.push(&r.condition);
            }
        }
        for (k, name) in names.iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            let rows: Vec<&GuidanceRow> =
                self.rows.iter().filter(|r| r.condition == *name).collect();
            let par: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.parametric.level_m.is_finite())
                .map(|r| (r.encounter_period_s, r.parametric.level_m))
                .collect();
            let syn: Vec<(f64, f64)> = rows
                .iter()
                .filter(|r| r.synchronous.level_m.is_finite())
                .map(|r| (r.encounter_period_s, r.synchronous.level_m))
                .collect();
            chart
                .draw_series(LineSeries::new(par.iter().copied(), colour.stroke_width(2)))?
                .label(format!("{name}: parametric (roll at 2·Te)"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                });
            chart.draw_series(par.iter().map(|&p| Circle::new(p, 4, colour.filled())))?;
            chart
                .draw_series(DashedLineSeries::new(
                    syn.iter().copied(),
                    6,
                    4,
                    colour.stroke_width(1),
                ))?
                .label(format!("{name}: synchronous (roll at Te)"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(1))
                });
        }
        legend(&mut chart, SeriesLabelPosition::LowerRight)?;
        Ok(())
    }
}
