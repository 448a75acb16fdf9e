//! The rail foot bending stress against ballast stiffness, nominal and
//! voided (cf. seed Fig. 11), and its increase by speed (cf. seed Fig. 12).

use crate::quantity::Quantity;
use crate::report::columns::{AbsDiff, unique_f64};
use crate::report::doc::{Block, Draft};
use crate::report::error::ReportError;
use crate::report::plot::{Chart, Line, Marker, Series, colour, max_y, min_y};
use crate::schema::NOMINAL_LAYOUT;
use crate::table::{f64s, strs};
use polars::prelude::*;

/// The rail foot stress figures (Figs. 11 and 12).
pub fn section(doc: &mut Draft, maxima: &DataFrame) -> Result<(), ReportError> {
    // Figs. 11 and 12.
    doc.push(Block::Heading(
        2,
        "Rail foot bending stress (cf. seed Figs. 11 and 12)".into(),
    ));
    let (c11, c12) = stress_charts(maxima)?;
    doc.figure(
        "fig-rail-stress-vs-stiffness.svg",
        &c11,
        "Largest rail foot tension from vertical bending against ballast stiffness, nominal and voided; lines join the means at each stiffness.".into(),
    )?;
    doc.figure(
        "fig-rail-stress-increase.svg",
        &c12,
        "Increase of the largest rail foot stress over the nominal twin against ballast stiffness, by speed.".into(),
    )?;
    Ok(())
}

fn stress_charts(maxima: &DataFrame) -> Result<(Chart, Chart), ReportError> {
    let q = Quantity::RailFootStress.key();
    let sel = maxima
        .clone()
        .lazy()
        .filter(col("quantity").eq(lit(q)))
        .collect()?;
    let layouts: Vec<String> = {
        let v = strs(&sel, "layout_name")?;
        let mut seen = Vec::new();
        for l in v.into_iter().flatten() {
            if !seen.contains(&l) {
                seen.push(l);
            }
        }
        // nominal first
        seen.sort_by_key(|l| l != NOMINAL_LAYOUT);
        seen
    };
    let means = sel
        .clone()
        .lazy()
        .group_by([col("layout_name"), col("ballast_stiffness_kn_per_mm")])
        .agg([col("max_value").mean().alias("mean")])
        .sort(
            ["layout_name", "ballast_stiffness_kn_per_mm"],
            SortMultipleOptions::default(),
        )
        .collect()?;
    let mut c11 = Chart::new(
        "Rail foot bending stress against ballast stiffness",
        "ballast stiffness per sleeper end (kN/mm)",
        "largest rail foot stress (MPa)",
    );
    for (li, l) in layouts.iter().enumerate() {
        let s = sel
            .clone()
            .lazy()
            .filter(col("layout_name").eq(lit(l.as_str())))
            .collect()?;
        let pts: Vec<(f64, f64)> = f64s(&s, "ballast_stiffness_kn_per_mm")?
            .into_iter()
            .zip(f64s(&s, "max_value")?)
            .filter_map(|(x, y)| Some((x?, y?)))
            .collect();
        let nominal = l == NOMINAL_LAYOUT;
        c11.series.push(Series::points(
            Some(l.clone()),
            pts,
            colour(li),
            Marker::nth(li),
            !nominal,
        ));
        let m = means
            .clone()
            .lazy()
            .filter(col("layout_name").eq(lit(l.as_str())))
            .collect()?;
        let mp: Vec<(f64, f64)> = f64s(&m, "ballast_stiffness_kn_per_mm")?
            .into_iter()
            .zip(f64s(&m, "mean")?)
            .filter_map(|(x, y)| Some((x?, y?)))
            .collect();
        c11.series.push(Series::line(
            None,
            mp,
            colour(li),
            if nominal { Line::Dashed } else { Line::Solid },
        ));
    }
    let hi = max_y(&c11, 1.0);
    c11.y_range = Some((0.0, hi * 1.05));
    let mut c12 = Chart::new(
        "Rail foot bending stress increase against ballast stiffness",
        "ballast stiffness per sleeper end (kN/mm)",
        "increase over nominal (%)",
    );
    let voided = sel.clone().lazy().filter(col("voided")).collect()?;
    let speeds = unique_f64(&voided, "speed_mph")?;
    for (li, l) in layouts.iter().filter(|l| *l != NOMINAL_LAYOUT).enumerate() {
        for (si, v) in speeds.iter().enumerate() {
            let s = voided
                .clone()
                .lazy()
                .filter(
                    col("layout_name")
                        .eq(lit(l.as_str()))
                        .and((col("speed_mph") - lit(*v)).abs_diff_lt(1e-6)),
                )
                .collect()?;
            let pts: Vec<(f64, f64)> = f64s(&s, "ballast_stiffness_kn_per_mm")?
                .into_iter()
                .zip(f64s(&s, "increase_pct")?)
                .filter_map(|(x, y)| Some((x?, y?)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let mut series = Series::points(
                Some(format!("{l}, {v:.0} mph")),
                pts,
                colour(si),
                Marker::nth(li + 1),
                li == 0,
            );
            series.line = Line::Solid;
            c12.series.push(series);
        }
    }
    let hi = max_y(&c12, 10.0);
    c12.y_range = Some((0f64.min(min_y(&c12)), hi * 1.05));
    Ok((c11, c12))
}
