//! The time histories a study asks for (`traces:`): each trace of every
//! case against the wheel's position, together (cf. seed Fig. 5: the
//! flexible track against the moving track), and their statistics over the
//! monitored zone.

use crate::reduce::Tables;
use crate::report::columns::{cap, fmt_opt, signed_pct};
use crate::report::doc::{Block, Cell, Draft};
use crate::report::error::ReportError;
use crate::report::plot::{Chart, GREY, Line, Series, colour, max_y, min_y};
use crate::table::{bools, f64s, strs};
use polars::prelude::*;

/// The traces section: each trace of every case against distance, together
/// (seed Fig. 5), and their statistics over the monitored zone.
pub fn section(doc: &mut Draft, tables: &Tables) -> Result<(), ReportError> {
    doc.push(Block::Heading(
        2,
        "Time histories of the cases together (cf. seed Fig. 5)".into(),
    ));
    let t = &tables.traces;
    let mut names: Vec<String> = Vec::new();
    for n in strs(t, "trace")?.into_iter().flatten() {
        if !names.contains(&n) {
            names.push(n);
        }
    }
    for trace in &names {
        trace_figure(doc, t, trace)?;
    }
    stats_table(doc, &tables.trace_stats)
}

/// One trace of every case against distance, the monitored zone marked.
fn trace_figure(doc: &mut Draft, t: &DataFrame, trace: &str) -> Result<(), ReportError> {
    let sel = t
        .clone()
        .lazy()
        .filter(col("trace").eq(lit(trace)))
        .collect()?;
    let case = strs(&sel, "case_name")?;
    let rail = strs(&sel, "rail")?;
    let x = f64s(&sel, "position_m")?;
    let v = f64s(&sel, "value")?;
    let zone = bools(&sel, "in_zone")?;
    let mut cases: Vec<String> = Vec::new();
    let mut rails: Vec<String> = Vec::new();
    for i in 0..sel.height() {
        if let Some(c) = &case[i]
            && !cases.contains(c)
        {
            cases.push(c.clone());
        }
        if let Some(r) = &rail[i]
            && !rails.contains(r)
        {
            rails.push(r.clone());
        }
    }
    rails.sort_by_key(|r| !(r == "high" || r == "left"));
    let wheelset = trace.rsplit('-').next().unwrap_or("0");
    let mut chart = Chart::new(
        format!(
            "{} of wheelset {wheelset} against distance",
            cap(&trace_axis(trace))
        ),
        "wheel position along the track (m)",
        trace_axis(trace),
    );
    chart.size = (900, 520);
    for (ci, c) in cases.iter().enumerate() {
        for (ri, r) in rails.iter().enumerate() {
            let pts: Vec<(f64, f64)> = (0..sel.height())
                .filter(|&i| case[i].as_ref() == Some(c) && rail[i].as_ref() == Some(r))
                .filter_map(|i| Some((x[i]?, v[i]?)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            chart.series.push(Series::line(
                Some(format!("{c}, {r} rail")),
                pts,
                colour(ci),
                if ri == 0 { Line::Solid } else { Line::Dashed },
            ));
        }
    }
    // The monitored zone, as two grey lines.
    let zx: Vec<f64> = (0..sel.height())
        .filter(|&i| zone[i] == Some(true))
        .filter_map(|i| x[i])
        .collect();
    let (lo, hi) = (min_y(&chart), max_y(&chart, 0.0));
    if let (Some(z0), Some(z1)) = (
        zx.iter().copied().reduce(f64::min),
        zx.iter().copied().reduce(f64::max),
    ) {
        for (k, z) in [z0, z1].into_iter().enumerate() {
            chart.series.push(Series::line(
                (k == 0).then(|| "monitored zone".to_string()),
                vec![(z, lo), (z, hi)],
                GREY,
                Line::Dashed,
            ));
        }
    }
    doc.figure(
        &format!("fig-trace-{}.svg", trace.replace('_', "-")),
        &chart,
        format!(
            "{} of wheelset {wheelset} (both wheels: solid the {} rail, dashed the {}) against the wheel's position, every case together; the flexible section starts at 0 m (sleeper 0), on rigid track before and after it; the grey lines bound the monitored zone (the flexible section less its end zones), over which the statistics below are taken.",
            cap(&trace_axis(trace)),
            rails.first().map_or("first", String::as_str),
            rails.get(1).map_or("second", String::as_str),
        ),
    )?;
    Ok(())
}

/// The statistics of the traces over the monitored zone.
fn stats_table(doc: &mut Draft, s: &DataFrame) -> Result<(), ReportError> {
    let trace = strs(s, "trace")?;
    let case = strs(s, "case_name")?;
    let rail = strs(s, "rail")?;
    let n = f64s(s, "samples")?;
    let mx = f64s(s, "max_value")?;
    let mn = f64s(s, "min_value")?;
    let rms = f64s(s, "rms_value")?;
    let sd = f64s(s, "std_value")?;
    let dmax = f64s(s, "max_diff_pct")?;
    let drms = f64s(s, "rms_diff_pct")?;
    let rows: Vec<Vec<Cell>> = (0..s.height())
        .map(|i| {
            vec![
                Cell::text(trace[i].clone().unwrap_or_default()),
                Cell::text(case[i].clone().unwrap_or_default()),
                Cell::text(rail[i].clone().unwrap_or_default()),
                Cell::text(fmt_opt(n[i], 0)),
                Cell::text(fmt_opt(mx[i], 2)),
                Cell::text(fmt_opt(mn[i], 2)),
                Cell::text(fmt_opt(rms[i], 2)),
                Cell::text(fmt_opt(sd[i], 2)),
                Cell::text(signed_pct(dmax[i])),
                Cell::text(signed_pct(drms[i])),
            ]
        })
        .collect();
    doc.push(Block::Para(format!(
        "Over the monitored zone: the largest and smallest value, the RMS sqrt(mean(v²)) and the standard deviation (the fluctuation about the mean), and the differences of the largest value and of the RMS against the first case of the study ({}), per rail (`trace_stats.csv`; the samples in `traces.csv`).",
        case.first().cloned().flatten().unwrap_or_default()
    )));
    doc.push(Block::Table {
        header: [
            "trace",
            "case",
            "rail",
            "samples",
            "max",
            "min",
            "RMS",
            "std",
            "max vs first case",
            "RMS vs first case",
        ]
        .map(String::from)
        .to_vec(),
        rows,
    });
    Ok(())
}

/// Words for the y axis of a trace (a column of wheels.parquet).
fn trace_axis(trace: &str) -> String {
    let column = trace.split("-wheelset-").next().unwrap_or(trace);
    match column {
        "contact_force_kn" => "vertical wheel-rail force Q (kN)".into(),
        "lateral_force_kn" => "lateral wheel-rail force Y (kN)".into(),
        "y_over_q" => "Y/Q (-)".into(),
        other => other.to_string(),
    }
}
