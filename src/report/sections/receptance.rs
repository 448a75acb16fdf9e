//! The track's vertical receptance above a sleeper and at mid-span, for
//! each ballast stiffness of the study (cf. seed Fig. 3), and its local
//! maxima; the curves written as `receptance.csv`.

use crate::report::doc::{Block, Cell, Draft};
use crate::report::error::ReportError;
use crate::report::input::ReportTrack;
use crate::report::plot::{Chart, Line, Series, colour};
use crate::track::TrackOptions;
use crate::track::receptance::{Direction, Excitation, Position, peaks, receptance};
use polars::prelude::*;

/// The receptance section for the ballast stiffnesses `stiffnesses` (kN/mm;
/// the track's own when empty); returns the curves as `receptance.csv` has
/// them.
pub fn section(
    doc: &mut Draft,
    track: &ReportTrack,
    stiffnesses: &[f64],
) -> Result<DataFrame, ReportError> {
    doc.push(Block::Heading(
        2,
        "Track receptance (cf. seed Fig. 3)".into(),
    ));
    let (chart, df, table) = receptance_figure(track, stiffnesses)?;
    doc.figure(
        "fig-receptance.svg",
        &chart,
        format!(
            "Vertical receptance of track `{}` ({} sleepers, {} rail elements per bay), both rails excited in phase, above the middle sleeper (solid) and at mid-span (dashed).",
            track.name, track.sleepers, track.elements_per_bay
        ),
    )?;
    doc.push(table);
    Ok(df)
}

fn receptance_figure(
    track: &ReportTrack,
    stiffnesses_kn_per_mm: &[f64],
) -> Result<(Chart, DataFrame, Block), ReportError> {
    let n = 120;
    let freqs: Vec<f64> = (0..n)
        .map(|k| 10.0 * 200f64.powf(k as f64 / (n - 1) as f64))
        .collect();
    let mut chart = Chart::new(
        "Track vertical receptance",
        "frequency (Hz)",
        "receptance (mm/MN)",
    );
    chart.log_x = true;
    chart.log_y = true;
    chart.x_range = Some((10.0, 2000.0));
    let (mut ck, mut cpos, mut cf, mut cr, mut cph) = (vec![], vec![], vec![], vec![], vec![]);
    let mut rows = Vec::new();
    let ks: Vec<f64> = if stiffnesses_kn_per_mm.is_empty() {
        vec![track.params.ballast.vertical.default_stiffness.0 * 1e-6]
    } else {
        stiffnesses_kn_per_mm.to_vec()
    };
    for (ki, k) in ks.iter().enumerate() {
        let mut o = TrackOptions::defaults(&track.params);
        o.sleepers = track.sleepers;
        o.elements_per_bay = track.elements_per_bay;
        o.ballast_stiffness = k * 1e6;
        for (pos, line, name) in [
            (Position::Sleeper, Line::Solid, "above a sleeper"),
            (Position::Midspan, Line::Dashed, "at mid-span"),
        ] {
            let curve = receptance(
                &track.params,
                &o,
                Direction::Vertical,
                pos,
                Excitation::Both,
                &freqs,
            )?;
            chart.series.push(Series::line(
                Some(format!("{k:.0} kN/mm, {name}")),
                curve
                    .iter()
                    .map(|p| (p.freq_hz, p.magnitude() * 1e9))
                    .collect(),
                colour(ki),
                line,
            ));
            for p in &curve {
                ck.push(*k);
                cpos.push(name);
                cf.push(p.freq_hz);
                cr.push(p.magnitude());
                cph.push(p.phase_deg());
            }
            let pk: Vec<String> = peaks(&curve)
                .iter()
                .map(|p| format!("{:.0} Hz ({:.1} mm/MN)", p.freq_hz, p.magnitude() * 1e9))
                .collect();
            rows.push(vec![
                Cell::text(format!("{k:.0}")),
                Cell::text(name),
                Cell::text(if pk.is_empty() {
                    "none".into()
                } else {
                    pk.join(", ")
                }),
            ]);
        }
    }
    let df = df!(
        "ballast_stiffness_kn_per_mm" => ck,
        "position" => cpos,
        "freq_hz" => cf,
        "receptance_m_per_n" => cr,
        "phase_deg" => cph,
    )?;
    let table = Block::Table {
        header: ["ballast (kN/mm)", "force and displacement", "local maxima"]
            .map(String::from)
            .to_vec(),
        rows,
    };
    Ok((chart, df, table))
}
