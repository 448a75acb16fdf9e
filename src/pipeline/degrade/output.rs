//! The dates a degradation predicts, and its files: `degradation.parquet`
//! and `degradation.csv` (one row per step, stretch sleeper and rail),
//! `degrade.json` (the [`Outcome`]) and `degradation.svg` (gap and level
//! against tonnage).
//!
//! Columns: `step, mgt, years, sleeper, rail, position_m, settlement_mm,
//! gap_mm, ballast_force_kn, level_mm` (`level_mm` is the stretch's, the
//! same on every row of a step).

use super::level::alert_limit;
use super::{
    Degradation, DegradeError, Event, FirstIneffective, Outcome, SleeperState, StepRecord,
};
use crate::config::ConfigError;
use crate::report::plot::{Chart, Line, Series, colour, svg};
use polars::prelude::*;
use std::path::Path;

/// The tonnage at which `v` (at tonnages `t`) first reaches `limit`
/// (`v[k] >= limit`), linear between the points; `None` when it does not.
fn crossing(t: &[f64], v: &[f64], limit: f64) -> Option<f64> {
    let k = v.iter().position(|&x| x >= limit)?;
    if k == 0 {
        return Some(0.0);
    }
    let (a, b) = (v[k - 1], v[k]);
    let (ta, tb) = (t[k - 1], t[k]);
    Some(ta + (limit - a) / (b - a) * (tb - ta))
}

/// The tonnage of each record, MGT.
fn tonnages(records: &[StepRecord]) -> Vec<f64> {
    records.iter().map(|r| r.mgt).collect()
}

fn event(d: &Degradation, mgt: f64, reason: String) -> Event {
    Event {
        years: mgt / d.traffic.mgt_per_year(),
        mgt,
        reason,
    }
}

/// The outcome of the records.
pub(super) fn outcome(d: &Degradation, records: Vec<StepRecord>) -> Result<Outcome, ConfigError> {
    let alert = alert_limit(d.line_speed)?;
    let threshold = d.standard.ineffective.void_gap.0;
    let last = records.last().expect("the loop records its first state");
    let len = d.stretch.len();
    let gap = |r: &StepRecord, j: usize| r.gaps[j][0].max(r.gaps[j][1]);
    // (a) each sleeper at the void threshold (or marked ineffective).
    // Over the records and the corrector's inner states between them.
    let mut crossings = vec![None; len];
    for (j, c) in crossings.iter_mut().enumerate() {
        let (mut t, mut g) = (Vec::new(), Vec::new());
        for r in &records {
            for (at, gaps) in &r.inner {
                t.push(*at);
                g.push(gaps[j][0].max(gaps[j][1]));
            }
            t.push(r.mgt);
            g.push(gap(r, j));
        }
        *c = if d.stretch.sleepers()[j].marked_ineffective {
            Some(0.0)
        } else {
            crossing(&t, &g, threshold)
        };
    }
    let first_ineffective = crossings
        .iter()
        .enumerate()
        .filter_map(|(j, c)| {
            c.map(|mgt| FirstIneffective {
                sleeper: j,
                years: mgt / d.traffic.mgt_per_year(),
                mgt,
            })
        })
        .collect();
    // (b) the first record that breaks the standard: at the latest
    // crossing within its step.
    let standard_breach = records.iter().position(|r| !r.compliant).map(|k| {
        let r = &records[k];
        let mgt = if k == 0 {
            0.0
        } else {
            crossings
                .iter()
                .flatten()
                .copied()
                .filter(|&t| t > records[k - 1].mgt && t <= r.mgt)
                .fold(r.mgt, |a: f64, t| if a == r.mgt { t } else { a.max(t) })
        };
        event(d, mgt, r.violations.clone())
    });
    // (c) the first limit over its value.
    let mut limit_exceeded: Option<Event> = None;
    for (i, (id, _, max, unit)) in records[0].limits.iter().enumerate() {
        let v: Vec<f64> = records.iter().map(|r| r.limits[i].1).collect();
        if let Some(mgt) = crossing(&tonnages(&records), &v, *max * (1.0 + 1e-12))
            && limit_exceeded.as_ref().is_none_or(|e| mgt < e.mgt)
        {
            let k = v.iter().position(|&x| x > *max).unwrap_or(0);
            limit_exceeded = Some(event(
                d,
                mgt,
                format!(
                    "{id}: {:.1} {unit} > {max} {unit} (at {:.2} MGT)",
                    v[k], records[k].mgt
                ),
            ));
        }
    }
    // (d) the longitudinal level.
    let lv: Vec<f64> = records.iter().map(|r| r.level * 1e3).collect();
    let level_alert = crossing(&tonnages(&records), &lv, alert.alert_mm).map(|mgt| {
        event(
            d,
            mgt,
            format!(
                "longitudinal level {:.2} mm over the stretch reaches the alert limit {} mm ({}, {})",
                alert.alert_mm, alert.alert_mm, alert.band, alert.source
            ),
        )
    });
    let sleepers = (0..len)
        .map(|j| SleeperState {
            index: j,
            settlement_mm: 0.5e3 * (last.settlement[j][0] + last.settlement[j][1]),
            gap_mm: gap(last, j) * 1e3,
            settlement_ends_mm: last.settlement[j].map(|s| s * 1e3),
            gap_ends_mm: last.gaps[j].map(|g| g * 1e3),
        })
        .collect();
    Ok(Outcome {
        site: d.site.clone(),
        law: d.law.name.clone(),
        traffic: d.traffic.description.clone(),
        mgt_per_year: d.traffic.mgt_per_year(),
        horizon_years: d.years,
        steps: records.len() - 1,
        max_increment_mm: d.max_increment * 1e3,
        void_threshold_mm: threshold * 1e3,
        level_alert_limit_mm: alert.alert_mm,
        level_alert_band: format!("{} ({})", alert.band, alert.source),
        level_mm: [records[0].level * 1e3, last.level * 1e3],
        sleepers,
        first_ineffective,
        standard_breach,
        limit_exceeded,
        level_alert,
        variability: None,
        records,
    })
}

/// The table of the records.
pub fn table(o: &Outcome, positions: &[f64]) -> PolarsResult<DataFrame> {
    let mut cols: [Vec<f64>; 7] = Default::default();
    let (mut step, mut sleeper, mut rail) = (Vec::new(), Vec::new(), Vec::new());
    let mut years = Vec::new();
    for (k, r) in o.records.iter().enumerate() {
        for j in 0..r.gaps.len() {
            for (ri, name) in ["left", "right"].iter().enumerate() {
                step.push(k as u32);
                sleeper.push(j as u32);
                rail.push(*name);
                years.push(r.years);
                cols[0].push(r.mgt);
                cols[1].push(positions[j]);
                cols[2].push(r.settlement[j][ri] * 1e3);
                cols[3].push(r.gaps[j][ri] * 1e3);
                cols[4].push(r.force[j][ri] / 1e3);
                cols[5].push(r.level * 1e3);
            }
        }
    }
    let [mgt, pos, s, g, f, l, _] = cols;
    df!(
        "step" => step,
        "mgt" => mgt,
        "years" => years,
        "sleeper" => sleeper,
        "rail" => rail,
        "position_m" => pos,
        "settlement_mm" => s,
        "gap_mm" => g,
        "ballast_force_kn" => f,
        "level_mm" => l,
    )
}

/// The plot: the gap of each sleeper that reaches 1 mm and the level,
/// against tonnage.
pub fn chart(o: &Outcome) -> Chart {
    let mut c = Chart::new(
        format!("{}: gaps and longitudinal level ({})", o.site, o.law),
        "tonnage, MGT",
        "gap, level (mm)",
    );
    let n = o.records[0].gaps.len();
    let mut shown = 0;
    for j in 0..n {
        let pts: Vec<(f64, f64)> = o
            .records
            .iter()
            .map(|r| (r.mgt, 1e3 * r.gaps[j][0].max(r.gaps[j][1])))
            .collect();
        if pts.iter().all(|p| p.1 < 1.0) {
            continue;
        }
        c.series.push(Series::line(
            Some(format!("gap, sleeper {j}")),
            pts,
            colour(shown + 1),
            Line::Solid,
        ));
        shown += 1;
    }
    c.series.push(Series::line(
        Some("longitudinal level (mean to peak)".into()),
        o.records.iter().map(|r| (r.mgt, r.level * 1e3)).collect(),
        colour(0),
        Line::Dashed,
    ));
    let last = o.records.last().map_or(0.0, |r| r.mgt).max(1e-6);
    c.series.push(Series::line(
        Some(format!("void threshold {} mm", o.void_threshold_mm)),
        vec![(0.0, o.void_threshold_mm), (last, o.void_threshold_mm)],
        colour(7),
        Line::Dashed,
    ));
    c.series.push(Series::line(
        Some(format!("level alert limit {} mm", o.level_alert_limit_mm)),
        vec![
            (0.0, o.level_alert_limit_mm),
            (last, o.level_alert_limit_mm),
        ],
        colour(8),
        Line::Dashed,
    ));
    c
}

/// Writes the files into `dir`.
pub fn write(dir: &Path, o: &Outcome, positions: &[f64]) -> Result<(), DegradeError> {
    let mut df = table(o, positions).map_err(|e| crate::table::TableError::Polars {
        path: dir.join("degradation.parquet").display().to_string(),
        message: e.to_string(),
    })?;
    crate::table::write_parquet(&dir.join("degradation.parquet"), &mut df)?;
    crate::table::write_csv(&dir.join("degradation.csv"), &mut df)?;
    let json = serde_json::to_string_pretty(o).expect("an outcome serialises");
    crate::fsio::write_atomic(&dir.join("degrade.json"), |w| w.write_all(json.as_bytes()))?;
    let plot = svg(&chart(o))?;
    crate::fsio::write_atomic(&dir.join("degradation.svg"), |w| {
        w.write_all(plot.as_bytes())
    })?;
    Ok(())
}
