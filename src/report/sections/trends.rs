//! The increase of wheel-rail, pad and ballast force against speed with
//! the seed's trend laws (cf. seed Fig. 10), the fitted trends, and on
//! tangent track the increases beside the seed's ranges (seed section 7.2).

use crate::quantity::Quantity;
use crate::reduce::Tables;
use crate::report::columns::fmt_opt;
use crate::report::doc::{Block, Cell, Draft};
use crate::report::error::ReportError;
use crate::report::input::ReportInput;
use crate::report::plot::{Chart, Line, Marker, Series, colour, max_y, min_y};
use crate::seed::Law;
use crate::seed::SEED_TANGENT;
use crate::table::{bools, f64s, strs};
use polars::prelude::*;

/// The increase against speed (Fig. 10), the trends, and on tangent track
/// (`curved` false) the seed's findings beside this study's.
pub fn section(
    doc: &mut Draft,
    input: &ReportInput,
    tables: &Tables,
    curved: bool,
) -> Result<(), ReportError> {
    // Fig. 10.
    doc.push(Block::Heading(
        2,
        "Increase against speed (cf. seed Fig. 10)".into(),
    ));
    let chart = increase_chart(input, &tables.maxima, &tables.trends)?;
    doc.figure(
        "fig-increase-vs-speed.svg",
        &chart,
        "Increase of the largest wheel-rail (triangles), pad (diamonds) and ballast (squares) force over the nominal twin, every voided case (filled: the first layout, hollow: the others), with the trend laws of the seed fitted over all layouts.".into(),
    )?;
    doc.extend(trends_table(&tables.trends)?);
    if !curved {
        doc.extend(seed_comparison(&tables.maxima)?);
    }
    Ok(())
}

fn law_formula(law: &str, a: Option<f64>, b: Option<f64>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if law == "exponential" => format!("{a:.3}·exp({b:.5}·v)"),
        (Some(a), Some(b)) => format!(
            "{a:.2} {} {:.4}·v",
            if b < 0.0 { "−" } else { "+" },
            b.abs()
        ),
        _ => "– (needs 3 cases over 2 speeds)".into(),
    }
}

fn increase_chart(
    input: &ReportInput,
    maxima: &DataFrame,
    trends: &DataFrame,
) -> Result<Chart, ReportError> {
    let mut chart = Chart::new(
        "Effect of the voids on wheel-rail and track forces",
        "speed (km/h)",
        "increase over nominal (%)",
    );
    let layouts: Vec<&str> = input.layouts.iter().map(|l| l.name.as_str()).collect();
    let quantities = [
        (Quantity::WheelRailForce, Marker::Triangle, 0usize),
        (Quantity::PadForce, Marker::Diamond, 1),
        (Quantity::BallastForce, Marker::Square, 2),
    ];
    for &(m, marker, ci) in &quantities {
        for (li, l) in layouts.iter().enumerate() {
            let sel = maxima
                .clone()
                .lazy()
                .filter(
                    col("voided")
                        .and(col("quantity").eq(lit(m.key())))
                        .and(col("layout_name").eq(lit(*l))),
                )
                .collect()?;
            let pts: Vec<(f64, f64)> = f64s(&sel, "speed_kmh")?
                .into_iter()
                .zip(f64s(&sel, "increase_pct")?)
                .filter_map(|(x, y)| Some((x?, y?)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let label = format!("{}, {l}", m.label());
            chart.series.push(Series::points(
                Some(label),
                pts,
                colour(ci),
                marker,
                li == 0,
            ));
        }
        // The seed's law, fitted over all layouts.
        let Some(law) = crate::seed::trend_law(m) else {
            continue;
        };
        let t = trends
            .clone()
            .lazy()
            .filter(
                col("layout_name")
                    .eq(lit("all"))
                    .and(col("quantity").eq(lit(m.key())))
                    .and(col("law").eq(lit(law.key()))),
            )
            .collect()?;
        if t.height() == 0 {
            continue;
        }
        let (a, b, r2) = (
            f64s(&t, "a_pct")?[0],
            f64s(&t, "b_per_kmh")?[0],
            f64s(&t, "r2")?[0],
        );
        let (lo, hi) = (f64s(&t, "speed_min_kmh")?[0], f64s(&t, "speed_max_kmh")?[0]);
        if let (Some(a), Some(b), Some(lo), Some(hi)) = (a, b, lo, hi) {
            let pts = (0..=40)
                .map(|k| {
                    let v = lo + (hi - lo) * k as f64 / 40.0;
                    (
                        v,
                        if law == Law::Exponential {
                            a * (b * v).exp()
                        } else {
                            a + b * v
                        },
                    )
                })
                .collect();
            chart.series.push(Series::line(
                Some(format!(
                    "{} trend: {}, r² = {}",
                    law.key(),
                    law_formula(law.key(), Some(a), Some(b)),
                    fmt_opt(r2, 3)
                )),
                pts,
                colour(ci),
                Line::Dashed,
            ));
        }
    }
    let y_hi = max_y(&chart, 10.0);
    chart.y_range = Some((0f64.min(min_y(&chart)), y_hi * 1.05));
    Ok(chart)
}

fn trends_table(trends: &DataFrame) -> Result<Vec<Block>, ReportError> {
    let layout = strs(trends, "layout_name")?;
    let q = strs(trends, "quantity")?;
    let law = strs(trends, "law")?;
    let n = f64s(trends, "n")?;
    let a = f64s(trends, "a_pct")?;
    let b = f64s(trends, "b_per_kmh")?;
    let r2 = f64s(trends, "r2")?;
    let seed = bools(trends, "seed_law")?;
    let mut rows = Vec::new();
    for i in 0..trends.height() {
        if b[i].is_none() {
            continue;
        }
        let m = q[i].as_deref().and_then(Quantity::from_key);
        let l = law[i].clone().unwrap_or_default();
        let seed_r2 = SEED_TANGENT
            .iter()
            .find(|s| Some(s.quantity) == m)
            .and_then(|s| s.law)
            .filter(|(sl, _)| sl.key() == l)
            .map(|(_, r)| format!("{r}"))
            .unwrap_or_else(|| "–".into());
        rows.push(vec![
            Cell::text(layout[i].clone().unwrap_or_default()),
            Cell::text(m.map_or("?", Quantity::label)),
            Cell::text(if seed[i] == Some(true) {
                format!("{l} (the seed's)")
            } else {
                l.clone()
            }),
            Cell::text(format!("increase % = {}", law_formula(&l, a[i], b[i]))),
            Cell::text(fmt_opt(r2[i], 3)),
            Cell::text(seed_r2),
            Cell::text(fmt_opt(n[i], 0)),
        ]);
    }
    if rows.is_empty() {
        return Ok(vec![Block::Para(
            "No trend against speed: a trend needs 3 or more voided cases over 2 or more speeds."
                .into(),
        )]);
    }
    Ok(vec![
        Block::Para("Least-squares trends of the increase against speed v in km/h, over the voided cases of each layout and of all layouts together; the exponential law is fitted to ln(increase), and its r² is that of the log-linear fit.".into()),
        Block::Table {
            header: ["layout", "quantity", "law", "trend", "r²", "seed's r²", "cases"].map(String::from).to_vec(),
            rows,
        },
    ])
}

fn seed_comparison(maxima: &DataFrame) -> Result<Vec<Block>, ReportError> {
    let t = maxima
        .clone()
        .lazy()
        .filter(col("voided").and(col("increase_pct").is_not_null()))
        .group_by([col("quantity")])
        .agg([
            col("increase_pct").min().alias("lo"),
            col("increase_pct").max().alias("hi"),
            len().alias("n"),
        ])
        .collect()?;
    let q = strs(&t, "quantity")?;
    let lo = f64s(&t, "lo")?;
    let hi = f64s(&t, "hi")?;
    let rows = SEED_TANGENT
        .iter()
        .map(|f| {
            let (m, (slo, shi)) = (&f.quantity, f.range_pct);
            let i = q.iter().position(|x| x.as_deref() == Some(m.key()));
            vec![
                Cell::text(m.label()),
                Cell::text(match i {
                    Some(i) => format!("{} to {} %", fmt_opt(lo[i], 1), fmt_opt(hi[i], 1)),
                    None => "–".into(),
                }),
                Cell::text(format!("{slo:.0} to {shi:.0} %")),
            ]
        })
        .collect();
    Ok(vec![
        Block::Para("The increases of this study beside the ranges the seed reports for its tangent cases (section 7.2; sanity ranges, not targets):".into()),
        Block::Table {
            header: ["quantity", "this study", "seed section 7.2"].map(String::from).to_vec(),
            rows,
        },
    ])
}
