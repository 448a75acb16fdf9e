//! Stage 4: the report of a study, from the reduced tables
//! ([`crate::reduce::Tables`]).
//!
//! `REPORT/` holds `index.html` (self-contained: the figures inline as SVG),
//! `report.md` (the same text; the figures as the SVG files next to it), the
//! figures `fig-*.svg`, and CSV tables: `maxima.csv`, `distribution.csv`,
//! `trends.csv`, `cases.csv` (as reduced), `compliance.csv` (each layout at
//! each speed band of the standard), `limit-checks.csv` (each case against
//! each engineering limit) and `receptance.csv`.
//!
//! Figures, after the seed's: the force distribution around the void
//! (Fig. 9; per sleeper i−3..i+3 as a percentage of the nominal twin's value
//! at the same sleeper, around the middle void of each layout), the increase
//! of wheel-rail, pad and ballast force against speed with the seed's trend
//! laws (Fig. 10), the rail foot bending stress against ballast stiffness,
//! nominal and voided (Fig. 11), its increase (Fig. 12), and the track's
//! vertical receptance above a sleeper and at mid-span for each ballast
//! stiffness of the study (Fig. 3).
//!
//! The report holds no wall times or dates, so regenerating it from the
//! same results gives the same files.

pub mod doc;
pub mod plot;

use crate::fsio::{FileError, write_bytes_atomic};
use crate::reduce::{Law, Measure, Tables};
use crate::standards::check::ranges;
use crate::standards::{Context, Layout, Radius, Site, Standard, StandardError};
use crate::table::{TableError, bools, f64s, strs, write_csv};
use crate::track::receptance::{Direction, Excitation, Position, peaks, receptance};
use crate::track::{TrackOptions, TrackParams};
use crate::verdict::{Limits, VerdictError};
use doc::{Block, Cell};
use plot::{Chart, Line, Marker, Series, colour};
use polars::prelude::*;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A report that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// A table query.
    #[error("report: {0}")]
    Polars(String),
    /// A table file.
    #[error(transparent)]
    Table(#[from] TableError),
    /// A file.
    #[error(transparent)]
    File(#[from] FileError),
    /// A figure.
    #[error("{0}")]
    Plot(String),
    /// The standard.
    #[error(transparent)]
    Standard(#[from] StandardError),
    /// The track model (receptance).
    #[error(transparent)]
    Track(#[from] crate::track::TrackError),
    /// A verdict (the limit checks).
    #[error(transparent)]
    Verdict(#[from] VerdictError),
}

impl From<PolarsError> for ReportError {
    fn from(e: PolarsError) -> Self {
        ReportError::Polars(e.to_string())
    }
}

/// A layout of the study, as checked against the standard.
#[derive(Clone, Debug)]
pub struct ReportLayout {
    /// Name.
    pub name: String,
    /// Where it came from.
    pub source: String,
    /// The layout.
    pub layout: Layout,
}

/// The track of the study, for the receptance figure.
#[derive(Clone, Debug)]
pub struct ReportTrack {
    /// Its argument (name or path).
    pub name: String,
    /// The parameters.
    pub params: TrackParams,
    /// Sleepers of the flexible section.
    pub sleepers: usize,
    /// Rail elements per bay.
    pub elements_per_bay: usize,
}

/// What the report says about the study besides the tables.
#[derive(Clone, Debug)]
pub struct ReportInput {
    /// Short name.
    pub study: String,
    /// Title.
    pub title: String,
    /// Description.
    pub description: String,
    /// The study file.
    pub origin: String,
    /// The program that ran the cases.
    pub program: String,
    /// The sleeper standard.
    pub standard: Standard,
    /// Where the layouts lie.
    pub radius: Radius,
    /// The engineering limits.
    pub limits: Limits,
    /// The layouts.
    pub layouts: Vec<ReportLayout>,
    /// The track (receptance figure), when it could be read.
    pub track: Option<ReportTrack>,
    /// The command that regenerates the report.
    pub command: String,
}

/// What was written.
#[derive(Clone, Debug, PartialEq)]
pub struct ReportSummary {
    /// The files written.
    pub files: Vec<PathBuf>,
    /// Cases by status (`ok`, `error`, `missing`).
    pub statuses: BTreeMap<String, usize>,
    /// Case × limit checks that failed.
    pub limit_failures: usize,
    /// Figures.
    pub figures: usize,
}

/// What the seed's section 7.2 reports for one quantity on tangent track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SeedFinding {
    /// The quantity.
    pub quantity: Measure,
    /// The trend law of the increase against speed and its r², if given.
    pub law: Option<(Law, f64)>,
    /// The range of the increases, per cent.
    pub range_pct: (f64, f64),
}

/// The seed's tangent-track findings the report sets its results against
/// (seed 7.2.1-7.2.3; the rail stress range is over Fig. 12).
pub const SEED_TANGENT: [SeedFinding; 4] = [
    SeedFinding {
        quantity: Measure::WheelRailForce,
        law: Some((Law::Exponential, 0.927)),
        range_pct: (10.0, 30.0),
    },
    SeedFinding {
        quantity: Measure::PadForce,
        law: Some((Law::Linear, 0.97)),
        range_pct: (30.0, 60.0),
    },
    SeedFinding {
        quantity: Measure::BallastForce,
        law: Some((Law::Linear, 0.964)),
        range_pct: (30.0, 60.0),
    },
    SeedFinding {
        quantity: Measure::RailFootStress,
        law: None,
        range_pct: (22.0, 42.0),
    },
];

fn fmt_opt(v: Option<f64>, digits: usize) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:.digits$}"),
        _ => "–".into(),
    }
}

fn signed_pct(v: Option<f64>) -> String {
    match v {
        Some(x) if x.is_finite() => format!("{x:+.1} %"),
        _ => "–".into(),
    }
}

fn speed_text(kmh: f64, mph: f64) -> String {
    format!("{mph:.0} mph ({kmh:.0} km/h)")
}

/// Writes the report of `tables` into `out`.
pub fn write(
    input: &ReportInput,
    tables: &Tables,
    out: &Path,
) -> Result<ReportSummary, ReportError> {
    std::fs::create_dir_all(out).map_err(|e| FileError::new(out, e))?;
    let mut files = Vec::new();
    let mut blocks = Vec::new();
    let mut figures: Vec<(String, String)> = Vec::new();
    let mut add_figure = |blocks: &mut Vec<Block>,
                          file: &str,
                          chart: &Chart,
                          caption: String|
     -> Result<(), ReportError> {
        let svg = plot::svg(chart).map_err(ReportError::Plot)?;
        figures.push((file.to_string(), svg.clone()));
        blocks.push(Block::Figure {
            file: file.to_string(),
            svg,
            caption,
        });
        Ok(())
    };

    // Header.
    let statuses = status_counts(&tables.cases)?;
    let n_cases: usize = statuses.values().sum();
    blocks.push(Block::Heading(1, input.title.clone()));
    if !input.description.is_empty() {
        blocks.push(Block::Para(input.description.clone()));
    }
    let voided_n = bools(&tables.cases, "voided")?
        .iter()
        .filter(|v| **v == Some(true))
        .count();
    let sites = case_sites(input, &tables.cases)?;
    blocks.push(Block::Para(format!(
        "Study `{}` (`{}`): {n_cases} cases, {voided_n} voided and {} nominal; {}. Standard `{}`, limits `{}`, {}. Program {}. Regenerate with `{}`.",
        input.study,
        input.origin,
        n_cases - voided_n,
        statuses
            .iter()
            .map(|(k, v)| format!("{v} {k}"))
            .collect::<Vec<_>>()
            .join(", "),
        input.standard.name,
        input.limits.name,
        match sites[..] {
            [Radius::Tangent] => "tangent track".to_string(),
            [r] => format!("radius {r}"),
            _ => format!(
                "{} (each case checked against the standard at its own radius)",
                sites
                    .iter()
                    .map(|r| match r {
                        Radius::Tangent => "tangent track".to_string(),
                        r => format!("radius {r}"),
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
        input.program,
        input.command
    )));
    if let Some(errors) = failed_cases(&tables.cases)? {
        blocks.push(Block::Heading(2, "Failed cases".into()));
        blocks.push(Block::List(errors));
    }

    // Layouts against the standard.
    let (compliance_blocks, mut compliance_df) = compliance(input, &sites)?;
    blocks.extend(compliance_blocks);
    write_csv(&out.join("compliance.csv"), &mut compliance_df)?;
    files.push(out.join("compliance.csv"));

    let curved = sites.iter().any(|r| *r != Radius::Tangent);
    if voided_n > 0 {
        voided_sections(input, tables, curved, &mut blocks, &mut add_figure)?;
    }

    // Curves: high and low rail (Figs. 13-16) and Y/Q against Nadal.
    if curved && tables.rail_maxima.height() > 0 {
        curving_section(input, tables, &mut blocks, &mut add_figure)?;
    }

    // Time histories (Fig. 5).
    if tables.traces.height() > 0 {
        traces_section(tables, &mut blocks, &mut add_figure)?;
    }

    // Limits.
    let (limit_blocks, checks, limit_failures) = limits_section(input, &tables.maxima)?;
    blocks.extend(limit_blocks);
    let mut checks = checks
        .lazy()
        .select(
            [
                "case_index",
                "case_id",
                "case_name",
                "layout_name",
                "voided",
                "speed_kmh",
                "speed_mph",
                "ballast_stiffness_kn_per_mm",
                "radius_m",
                "cant_deficiency_mm",
                "program",
                "quantity",
                "max_value",
                "unit",
                "limit_id",
                "limit_value",
                "limit_unit",
                "utilisation_pct",
                "pass",
                "limit_name",
            ]
            .map(col),
        )
        .collect()?;
    write_csv(&out.join("limit-checks.csv"), &mut checks)?;
    files.push(out.join("limit-checks.csv"));

    // Fig. 3.
    if let Some(track) = &input.track {
        blocks.push(Block::Heading(
            2,
            "Track receptance (cf. seed Fig. 3)".into(),
        ));
        let stiffnesses = unique_f64(&tables.maxima, "ballast_stiffness_kn_per_mm")?;
        let (chart, mut df, table) = receptance_figure(track, &stiffnesses)?;
        add_figure(
            &mut blocks,
            "fig-receptance.svg",
            &chart,
            format!(
                "Vertical receptance of track `{}` ({} sleepers, {} rail elements per bay), both rails excited in phase, above the middle sleeper (solid) and at mid-span (dashed).",
                track.name, track.sleepers, track.elements_per_bay
            ),
        )?;
        blocks.push(table);
        write_csv(&out.join("receptance.csv"), &mut df)?;
        files.push(out.join("receptance.csv"));
    }

    // Files.
    blocks.push(Block::Heading(2, "Files".into()));
    blocks.push(Block::List(vec![
        "`maxima.csv`: one row per case and quantity: the maximum over the monitored zone, where and when, the nominal twin's maximum and `increase_pct`.".into(),
        "`distribution.csv`: per void, sleeper offset −3..3, rail and quantity, the largest value over time and the nominal twin's.".into(),
        "`trends.csv`: trend laws of `increase_pct` against `speed_kmh` with r².".into(),
        "`compliance.csv`, `limit-checks.csv`: the pass/fail tables above.".into(),
        "`rail_maxima.csv`: one row per case, quantity and rail (high/low on a curve, left/right on tangent track): the maximum on that rail over the monitored zone, the nominal twin's on the same rail and `increase_pct`.".into(),
        "`cases.csv`: every case with its inputs (`case_json`), status and error.".into(),
        "`receptance.csv`: the receptance curves.".into(),
    ]));
    if tables.traces.height() > 0 {
        if let Some(Block::List(items)) = blocks.last_mut() {
            items.push("`traces.csv`, `trace_stats.csv`: the time histories the study asks for (one row per sample and rail: `case_name, case_id, trace, wheelset, rail, time_s, position_m, value, in_zone`; the reduced tables' `traces` adds the case columns) and their max, min, mean, RMS and standard deviation over the monitored zone, with the differences against the first case.".into());
        }
    }

    let mut written = vec![
        ("maxima", &tables.maxima),
        ("distribution", &tables.distribution),
        ("trends", &tables.trends),
        ("cases", &tables.cases),
        ("rail_maxima", &tables.rail_maxima),
    ];
    let trace_samples;
    if tables.traces.height() > 0 {
        // The samples without the case columns (they are in cases.csv).
        trace_samples = tables
            .traces
            .clone()
            .lazy()
            .select(
                std::iter::once("case_name")
                    .chain(crate::reduce::TRACE_COLUMNS)
                    .map(col)
                    .collect::<Vec<_>>(),
            )
            .collect()?;
        written.extend([
            ("traces", &trace_samples),
            ("trace_stats", &tables.trace_stats),
        ]);
    }
    for (name, df) in written {
        let p = out.join(format!("{name}.csv"));
        write_csv(&p, &mut df.clone())?;
        files.push(p);
    }
    for (file, svg) in &figures {
        let p = out.join(file);
        write_bytes_atomic(&p, svg.as_bytes())?;
        files.push(p);
    }
    let md = doc::markdown(&blocks);
    write_bytes_atomic(&out.join("report.md"), md.as_bytes())?;
    files.push(out.join("report.md"));
    let html = doc::html(&input.title, &blocks);
    write_bytes_atomic(&out.join("index.html"), html.as_bytes())?;
    files.push(out.join("index.html"));
    Ok(ReportSummary {
        files,
        statuses,
        limit_failures,
        figures: figures.len(),
    })
}

/// The figure writer of [`write`]: adds a figure block and keeps its SVG.
type AddFigure<'a> =
    dyn FnMut(&mut Vec<Block>, &str, &Chart, String) -> Result<(), ReportError> + 'a;

/// The sections on the voided cases: their maxima, the force distribution
/// around the void (Fig. 9), the increase against speed (Fig. 10; beside the
/// seed's tangent findings when the study is on tangent track) and the rail
/// foot stress (Figs. 11, 12).
fn voided_sections(
    input: &ReportInput,
    tables: &Tables,
    curved: bool,
    blocks: &mut Vec<Block>,
    add_figure: &mut AddFigure<'_>,
) -> Result<(), ReportError> {
    blocks.extend(results_table(input, &tables.maxima)?);

    // Fig. 9.
    blocks.push(Block::Heading(
        2,
        "Force distribution around the void (cf. seed Fig. 9)".into(),
    ));
    blocks.push(Block::Para(
        "The largest force over time at each sleeper i−3..i+3 around the void i (the middle void of a layout), as a percentage of the nominal twin's largest force at the same sleeper (the larger of the two rails). The voided sleeper carries nothing; its share goes to i ± 1 and a little to i ± 2.".into(),
    ));
    let around = distribution_around_middle(&tables.distribution)?;
    for layout in &input.layouts {
        for m in [Measure::BallastForce, Measure::PadForce] {
            let chart = distribution_chart(&around, &layout.name, m)?;
            if chart.series.is_empty() {
                continue;
            }
            let file = format!(
                "fig-distribution-{}-{}.svg",
                m.key().replace('_', "-"),
                layout.name
            );
            add_figure(
                blocks,
                &file,
                &chart,
                format!(
                    "{} at sleepers i−3..i+3 around the middle void of layout `{}`, % of nominal (one line per case).",
                    cap(m.label()),
                    layout.name
                ),
            )?;
        }
    }
    blocks.extend(distribution_table(&around)?);

    // Fig. 10.
    blocks.push(Block::Heading(
        2,
        "Increase against speed (cf. seed Fig. 10)".into(),
    ));
    let chart = increase_chart(input, &tables.maxima, &tables.trends)?;
    add_figure(
        blocks,
        "fig-increase-vs-speed.svg",
        &chart,
        "Increase of the largest wheel-rail (triangles), pad (diamonds) and ballast (squares) force over the nominal twin, every voided case (filled: the first layout, hollow: the others), with the trend laws of the seed fitted over all layouts.".into(),
    )?;
    blocks.extend(trends_table(&tables.trends)?);
    if !curved {
        blocks.extend(seed_comparison(&tables.maxima)?);
    }

    // Figs. 11 and 12.
    blocks.push(Block::Heading(
        2,
        "Rail foot bending stress (cf. seed Figs. 11 and 12)".into(),
    ));
    let (c11, c12) = stress_charts(&tables.maxima)?;
    add_figure(
        blocks,
        "fig-rail-stress-vs-stiffness.svg",
        &c11,
        "Largest rail foot tension from vertical bending against ballast stiffness, nominal and voided; lines join the means at each stiffness.".into(),
    )?;
    add_figure(
        blocks,
        "fig-rail-stress-increase.svg",
        &c12,
        "Increase of the largest rail foot stress over the nominal twin against ballast stiffness, by speed.".into(),
    )?;

    Ok(())
}

/// One per-rail maximum of a case on a curve.
#[derive(Clone, Debug)]
struct RailPoint {
    case_name: String,
    layout: String,
    voided: bool,
    radius_m: f64,
    cant_deficiency_mm: f64,
    rail: String,
    value: Option<f64>,
    increase: Option<f64>,
}

/// The per-rail maxima of quantity `m` of the curved cases, in case order.
fn rail_points(rail_maxima: &DataFrame, m: Measure) -> Result<Vec<RailPoint>, ReportError> {
    let sel = rail_maxima
        .clone()
        .lazy()
        .filter(
            col("quantity")
                .eq(lit(m.key()))
                .and(col("radius_m").is_not_null()),
        )
        .sort(["case_index", "rail"], SortMultipleOptions::default())
        .collect()?;
    let name = strs(&sel, "case_name")?;
    let layout = strs(&sel, "layout_name")?;
    let voided = bools(&sel, "voided")?;
    let radius = f64s(&sel, "radius_m")?;
    let cd = f64s(&sel, "cant_deficiency_mm")?;
    let rail = strs(&sel, "rail")?;
    let v = f64s(&sel, "max_value")?;
    let inc = f64s(&sel, "increase_pct")?;
    Ok((0..sel.height())
        .map(|i| RailPoint {
            case_name: name[i].clone().unwrap_or_default(),
            layout: layout[i].clone().unwrap_or_default(),
            voided: voided[i].unwrap_or(false),
            radius_m: radius[i].unwrap_or(f64::NAN),
            cant_deficiency_mm: cd[i].unwrap_or(f64::NAN),
            rail: rail[i].clone().unwrap_or_default(),
            value: v[i],
            increase: inc[i],
        })
        .collect())
}

/// What a curving chart plots.
#[derive(Clone, Copy, PartialEq, Eq)]
enum CurvePlot {
    /// The largest value, voided and nominal.
    Value,
    /// The increase over the nominal twin, voided cases.
    Increase,
}

/// The seed's markers per curve radius (Figs. 13-16: diamond 550 m, square
/// 800 m, triangle 1200 m), then others.
const RADIUS_MARKERS: [Marker; 5] = [
    Marker::Diamond,
    Marker::Square,
    Marker::Triangle,
    Marker::Circle,
    Marker::Cross,
];

/// A chart against cant deficiency: one marker per radius (as the seed's),
/// orange solid lines for the high rail and blue dashed for the low, filled
/// markers for the first layout and hollow for the others; nominal twins as
/// grey crosses (values only).
fn curve_chart(
    points: &[RailPoint],
    layouts: &[String],
    what: CurvePlot,
    title: String,
    y_label: String,
) -> Chart {
    let mut chart = Chart::new(title, "cant deficiency (mm)", y_label);
    chart.size = (760, 540);
    let mut radii: Vec<f64> = points.iter().map(|p| p.radius_m).collect();
    radii.sort_by(|a, b| a.total_cmp(b));
    radii.dedup();
    let y = |p: &RailPoint| match what {
        CurvePlot::Value => p.value,
        CurvePlot::Increase => p.increase,
    };
    for (ri, r) in radii.iter().enumerate() {
        for rail in ["high", "low"] {
            for (li, l) in layouts.iter().enumerate() {
                let mut pts: Vec<(f64, f64)> = points
                    .iter()
                    .filter(|p| p.voided && p.radius_m == *r && p.rail == rail && &p.layout == l)
                    .filter_map(|p| Some((p.cant_deficiency_mm, y(p)?)))
                    .collect();
                if pts.is_empty() {
                    continue;
                }
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let mut s = Series::points(
                    (li == 0).then(|| format!("R {} m, {rail} rail", trim(*r))),
                    pts,
                    colour(if rail == "high" { 1 } else { 0 }),
                    RADIUS_MARKERS[ri % RADIUS_MARKERS.len()],
                    li == 0,
                );
                s.line = if rail == "high" {
                    Line::Solid
                } else {
                    Line::Dashed
                };
                chart.series.push(s);
            }
        }
    }
    for l in layouts.iter().skip(1) {
        chart.series.push(Series::points(
            Some(format!("hollow markers: layout {l}")),
            Vec::new(),
            GREY,
            Marker::Circle,
            false,
        ));
    }
    if what == CurvePlot::Value {
        for (rail, shade) in [("high", GREY), ("low", LIGHT_GREY)] {
            let pts: Vec<(f64, f64)> = points
                .iter()
                .filter(|p| !p.voided && p.rail == rail)
                .filter_map(|p| Some((p.cant_deficiency_mm, y(p)?)))
                .collect();
            if !pts.is_empty() {
                chart.series.push(Series::points(
                    Some(format!("nominal twins, {rail} rail")),
                    pts,
                    shade,
                    Marker::Cross,
                    true,
                ));
            }
        }
    }
    let lo = min_y(&chart);
    let hi = max_y(&chart, 0.0);
    chart.y_range = Some((lo.min(0.0) * 1.05, (hi * 1.08).max(1e-6)));
    chart
}

fn trim(v: f64) -> String {
    crate::standards::trim_number(v)
}

/// Lighter grey for the low-rail nominal points.
const LIGHT_GREY: plotters::style::RGBColor = plotters::style::RGBColor(170, 170, 170);

/// The smallest and largest of some values, as "a to b".
fn range_text(values: &[f64], digits: usize, unit: &str) -> String {
    let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if values.is_empty() {
        "–".into()
    } else {
        format!("{lo:.digits$} to {hi:.digits$}{unit}")
    }
}

/// The curving section: per-rail figures against cant deficiency after the
/// seed's Figs. 13-16, Y/Q against the Nadal limit, a table of the curved
/// voided cases and the seed's curved findings beside this study's.
fn curving_section(
    input: &ReportInput,
    tables: &Tables,
    blocks: &mut Vec<Block>,
    add_figure: &mut AddFigure<'_>,
) -> Result<(), ReportError> {
    let layouts: Vec<String> = input.layouts.iter().map(|l| l.name.clone()).collect();
    let rm = &tables.rail_maxima;
    blocks.push(Block::Heading(
        2,
        "Curves: high and low rail (cf. seed Figs. 13-16)".into(),
    ));
    blocks.push(Block::Para(
        "On a curve the high rail (outside) and the low rail (inside) carry different forces: with cant deficiency D = G·v²/(g·R) − E the uncompensated centrifugal force moves load to the high rail. Each value is the largest on that rail over the monitored zone; each increase is over the nominal twin's largest value on the same rail (`rail_maxima.csv`). Markers by radius as in the seed (diamond 550 m, square 800 m, triangle 1200 m); orange solid lines the high rail, blue dashed the low rail; filled markers the first layout, hollow the others.".into(),
    ));
    let figs: [(Measure, CurvePlot, &str, &str); 5] = [
        (
            Measure::BallastForce,
            CurvePlot::Increase,
            "fig-curve-ballast-force-increase.svg",
            "Increase of the largest vertical ballast force over the nominal twin against cant deficiency, high and low rail (cf. seed Fig. 13).",
        ),
        (
            Measure::LateralBallastForce,
            CurvePlot::Value,
            "fig-curve-lateral-ballast-force.svg",
            "Largest lateral ballast force per sleeper end against cant deficiency, voided and nominal (cf. seed Fig. 14, top).",
        ),
        (
            Measure::LateralBallastForce,
            CurvePlot::Increase,
            "fig-curve-lateral-ballast-force-increase.svg",
            "Increase of the largest lateral ballast force over the nominal twin against cant deficiency (cf. seed Fig. 14, bottom).",
        ),
        (
            Measure::RailLateralStress,
            CurvePlot::Value,
            "fig-curve-rail-lateral-stress.svg",
            "Largest rail foot-edge stress from lateral bending against cant deficiency, high rail (HR) and low rail (LR), voided and nominal (cf. seed Fig. 15).",
        ),
        (
            Measure::RailLateralStress,
            CurvePlot::Increase,
            "fig-curve-rail-lateral-stress-increase.svg",
            "Increase of the largest rail lateral bending stress over the nominal twin against cant deficiency, high and low rail (cf. seed Fig. 16).",
        ),
    ];
    for (m, what, file, caption) in figs {
        let pts = rail_points(rm, m)?;
        let voided = pts.iter().any(|p| p.voided && p.increase.is_some());
        if pts.is_empty() || (what == CurvePlot::Increase && !voided) {
            continue;
        }
        let (title, y_label) = match what {
            CurvePlot::Value => (
                format!("{} on curves", cap(m.label())),
                format!("largest {} ({})", m.label(), m.unit()),
            ),
            CurvePlot::Increase => (
                format!("{} increase on curves", cap(m.label())),
                "increase over nominal (%)".to_string(),
            ),
        };
        let chart = curve_chart(&pts, &layouts, what, title, y_label);
        add_figure(blocks, file, &chart, caption.to_string())?;
    }

    // Y/Q against the Nadal limit.
    let yq = rail_points(rm, Measure::DerailmentQuotient)?;
    let nadal = input
        .limits
        .limits
        .iter()
        .filter(|l| l.quantity == Measure::DerailmentQuotient)
        .min_by(|a, b| a.max.total_cmp(&b.max));
    if !yq.is_empty() {
        let all = &yq;
        let mut chart = curve_chart(
            all,
            &layouts,
            CurvePlot::Value,
            "Derailment quotient on curves".into(),
            "largest Y/Q (-)".into(),
        );
        let xs: Vec<f64> = all.iter().map(|p| p.cant_deficiency_mm).collect();
        let (x0, x1) = (
            xs.iter().copied().fold(f64::INFINITY, f64::min) - 15.0,
            xs.iter().copied().fold(f64::NEG_INFINITY, f64::max) + 15.0,
        );
        chart.x_range = Some((x0, x1));
        let mut caption =
            "Largest Y/Q per rail against cant deficiency, voided and nominal".to_string();
        if let Some(l) = nadal {
            chart.series.push(Series::line(
                Some(format!("Nadal limit {} (`{}`)", trim(l.max), l.id)),
                vec![(x0, l.max), (x1, l.max)],
                colour(6),
                Line::Dashed,
            ));
            let hi = max_y(&chart, l.max);
            chart.y_range = Some((0f64.min(min_y(&chart)), hi * 1.1));
            let (g, mu) = crate::verdict::limits::NADAL_SHIPPED;
            caption.push_str(&format!(
                ", with the Nadal limit {} of `{}` (seed section 7.3.1: 1.2; Nadal's (tan γ − μ)/(1 + μ·tan γ) at γ = {g}°, μ = {mu} gives {:.2}).",
                trim(l.max),
                input.limits.origin,
                crate::verdict::limits::nadal_limit(g.to_radians(), mu)
            ));
        } else {
            caption.push_str(" (the limits file has no Y/Q limit).");
        }
        add_figure(blocks, "fig-curve-y-over-q.svg", &chart, caption)?;
    }

    // The table of the curved voided cases.
    let shown = [
        Measure::BallastForce,
        Measure::LateralBallastForce,
        Measure::RailLateralStress,
        Measure::DerailmentQuotient,
    ];
    let per: Vec<Vec<RailPoint>> = shown
        .iter()
        .map(|m| rail_points(rm, *m))
        .collect::<Result<_, _>>()?;
    let mut header = vec!["case".to_string(), "cant deficiency (mm)".into()];
    for m in shown {
        header.push(format!("{} ({}): high / low rail", m.label(), m.unit()));
    }
    let mut names: Vec<(String, f64)> = Vec::new();
    for p in per.iter().flatten().filter(|p| p.voided) {
        if !names.iter().any(|n| n.0 == p.case_name) {
            names.push((p.case_name.clone(), p.cant_deficiency_mm));
        }
    }
    let rows: Vec<Vec<Cell>> = names
        .iter()
        .map(|(n, d)| {
            let mut row = vec![Cell::text(n.clone()), Cell::text(format!("{d:.0}"))];
            for (m, pts) in shown.iter().zip(&per) {
                let digits = if *m == Measure::DerailmentQuotient {
                    3
                } else {
                    1
                };
                let cell = ["high", "low"]
                    .iter()
                    .map(
                        |rail| match pts.iter().find(|p| &p.case_name == n && p.rail == *rail) {
                            Some(p) => {
                                format!("{} ({})", fmt_opt(p.value, digits), signed_pct(p.increase))
                            }
                            None => "–".into(),
                        },
                    )
                    .collect::<Vec<_>>()
                    .join(" / ");
                row.push(Cell::text(cell));
            }
            row
        })
        .collect();
    if !rows.is_empty() {
        blocks.push(Block::Para(
            "The voided cases on curves: the largest value on the high and on the low rail, and in brackets its increase over the nominal twin on the same rail:".into(),
        ));
        blocks.push(Block::Table { header, rows });
    }
    if !names.is_empty() {
        blocks.extend(seed_curved_comparison(rm)?);
    }
    Ok(())
}

/// This study's curved results beside the seed's (sections 7.3 and 8.4;
/// sanity ranges, not targets).
fn seed_curved_comparison(rm: &DataFrame) -> Result<Vec<Block>, ReportError> {
    let incs = |m: Measure| -> Result<Vec<f64>, ReportError> {
        Ok(rail_points(rm, m)?
            .iter()
            .filter(|p| p.voided)
            .filter_map(|p| p.increase)
            .collect())
    };
    let inc_row = |m: Measure, seed: &str| -> Result<Vec<Cell>, ReportError> {
        Ok(vec![
            Cell::text(format!("increase of {}, both rails", m.label())),
            Cell::text(range_text(&incs(m)?, 1, " %")),
            Cell::text(seed),
        ])
    };
    let yq = rail_points(rm, Measure::DerailmentQuotient)?;
    let yq_max = yq
        .iter()
        .filter(|p| p.value.is_some())
        .max_by(|a, b| a.value.unwrap_or(0.0).total_cmp(&b.value.unwrap_or(0.0)));
    let stress = rail_points(rm, Measure::RailLateralStress)?;
    let near_100 = |rail: &str| -> Vec<f64> {
        stress
            .iter()
            .filter(|p| p.rail == rail && (80.0..=130.0).contains(&p.cant_deficiency_mm))
            .filter_map(|p| p.value)
            .collect()
    };
    let mut rows = vec![vec![
        Cell::text("largest Y/Q, all cases"),
        Cell::text(match yq_max {
            Some(p) => format!(
                "{} ({}, {} rail, D {:.0} mm)",
                fmt_opt(p.value, 3),
                p.case_name,
                p.rail,
                p.cant_deficiency_mm
            ),
            None => "–".into(),
        }),
        Cell::text("0.34 at most, well below Nadal's 1.2 (7.3.1)"),
    ]];
    let yq_high: Vec<f64> = yq
        .iter()
        .filter(|p| p.voided && p.rail == "high")
        .filter_map(|p| p.increase)
        .collect();
    rows.push(vec![
        Cell::text("increase of Y/Q, high rail"),
        Cell::text(range_text(&yq_high, 1, " %")),
        Cell::text("3 to 8 % (7.3.1)"),
    ]);
    rows.push(inc_row(Measure::WheelRailForce, "up to 13 % (7.3.1)")?);
    rows.push(inc_row(
        Measure::PadForce,
        "26 to 67 %, the same on both rails (7.3.2)",
    )?);
    rows.push(inc_row(
        Measure::BallastForce,
        "25 to 59 %, the 1200 m curve the most (7.3.2, Fig. 13)",
    )?);
    rows.push(inc_row(Measure::RailFootStress, "35 to 40 % (7.3.4)")?);
    rows.push(inc_row(
        Measure::LateralBallastForce,
        "rising with D, up to 60 to 75 % (8.4, Fig. 14)",
    )?);
    rows.push(vec![
        Cell::text("rail lateral bending stress at D 80 to 130 mm: high / low rail"),
        Cell::text(format!(
            "{} / {}",
            range_text(&near_100("high"), 1, " MPa"),
            range_text(&near_100("low"), 1, " MPa")
        )),
        Cell::text("just below 80 MPa on both rails near 100 mm (7.3.4, Fig. 15)"),
    ]);
    rows.push(inc_row(
        Measure::RailLateralStress,
        "11 to 66 % (7.3.4, Fig. 16)",
    )?);
    Ok(vec![
        Block::Para("This study's curved cases beside the findings the seed reports (sections 7.3 and 8.4; sanity ranges, not targets):".into()),
        Block::Table {
            header: ["quantity", "this study", "seed"].map(String::from).to_vec(),
            rows,
        },
    ])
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

/// The traces section: each trace of every case against distance, together
/// (seed Fig. 5), and their statistics over the monitored zone.
fn traces_section(
    tables: &Tables,
    blocks: &mut Vec<Block>,
    add_figure: &mut AddFigure<'_>,
) -> Result<(), ReportError> {
    blocks.push(Block::Heading(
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
        let sel = t
            .clone()
            .lazy()
            .filter(col("trace").eq(lit(trace.as_str())))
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
        add_figure(
            blocks,
            &format!("fig-trace-{}.svg", trace.replace('_', "-")),
            &chart,
            format!(
                "{} of wheelset {wheelset} (both wheels: solid the {} rail, dashed the {}) against the wheel's position, every case together; the flexible section starts at 0 m (sleeper 0), on rigid track before and after it; the grey lines bound the monitored zone (the flexible section less its end zones), over which the statistics below are taken.",
                cap(&trace_axis(trace)),
                rails.first().map_or("first", String::as_str),
                rails.get(1).map_or("second", String::as_str),
            ),
        )?;
    }
    let s = &tables.trace_stats;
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
    blocks.push(Block::Para(format!(
        "Over the monitored zone: the largest and smallest value, the RMS sqrt(mean(v²)) and the standard deviation (the fluctuation about the mean), and the differences of the largest value and of the RMS against the first case of the study ({}), per rail (`trace_stats.csv`; the samples in `traces.csv`).",
        case.first().cloned().flatten().unwrap_or_default()
    )));
    blocks.push(Block::Table {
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

fn cap(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

fn status_counts(cases: &DataFrame) -> Result<BTreeMap<String, usize>, ReportError> {
    let counts = cases
        .clone()
        .lazy()
        .group_by([col("status")])
        .agg([len().alias("n")])
        .sort(["status"], SortMultipleOptions::default())
        .collect()?;
    Ok(strs(&counts, "status")?
        .into_iter()
        .zip(f64s(&counts, "n")?)
        .map(|(s, n)| (s.unwrap_or_default(), n.unwrap_or(0.0) as usize))
        .collect())
}

fn failed_cases(cases: &DataFrame) -> Result<Option<Vec<String>>, ReportError> {
    let status = strs(cases, "status")?;
    let names = strs(cases, "case_name")?;
    let errors = strs(cases, "error")?;
    let ids = strs(cases, "case_id")?;
    let list: Vec<String> = (0..cases.height())
        .filter(|&i| status[i].as_deref() != Some("ok"))
        .map(|i| {
            format!(
                "`{}` {} ({}): {}",
                ids[i].clone().unwrap_or_default(),
                names[i].clone().unwrap_or_default(),
                status[i].clone().unwrap_or_default(),
                errors[i].clone().unwrap_or_else(|| "no result file".into())
            )
        })
        .collect();
    Ok((!list.is_empty()).then_some(list))
}

fn unique_f64(df: &DataFrame, name: &str) -> Result<Vec<f64>, ReportError> {
    let mut v: Vec<f64> = f64s(df, name)?.into_iter().flatten().collect();
    v.sort_by(|a, b| a.total_cmp(b));
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-9 * b.abs().max(1.0));
    Ok(v)
}

/// The sites of the cases: each case's own radius, or the study's for the
/// cases that set none; distinct, in ascending order (tangent first).
fn case_sites(input: &ReportInput, cases: &DataFrame) -> Result<Vec<Radius>, ReportError> {
    let mut radii: Vec<Radius> = Vec::new();
    let values = if cases.column("radius_m").is_ok() {
        f64s(cases, "radius_m")?
    } else {
        vec![None; cases.height()]
    };
    for r in values {
        let site = r.map_or(input.radius, Radius::curve_m);
        if !radii.contains(&site) {
            radii.push(site);
        }
    }
    if radii.is_empty() {
        radii.push(input.radius);
    }
    let key = |r: &Radius| match r {
        Radius::Tangent => 0.0,
        Radius::Curve(l) => l.0,
    };
    radii.sort_by(|a, b| key(a).total_cmp(&key(b)));
    Ok(radii)
}

/// Layouts × speed bands of the standard, for each curvature band of the
/// cases' sites.
fn compliance(
    input: &ReportInput,
    sites: &[Radius],
) -> Result<(Vec<Block>, DataFrame), ReportError> {
    let s = &input.standard;
    let mut bands: Vec<(usize, Vec<Radius>)> = Vec::new();
    for &r in sites {
        let c = s.curvature_band_index(Site::plain(r))?;
        match bands.iter_mut().find(|b| b.0 == c) {
            Some(b) => b.1.push(r),
            None => bands.push((c, vec![r])),
        }
    }
    let mut blocks = Vec::new();
    let mut frames = Vec::new();
    let several = bands.len() > 1 || sites.len() > 1;
    for (c, radii) in bands {
        let (b, df) = compliance_band(input, c, radii[0], several.then_some(&radii[..]))?;
        blocks.extend(b);
        frames.push(df);
    }
    let mut df = frames.remove(0);
    for f in frames {
        df.vstack_mut(&f)?;
    }
    if input.layouts.is_empty() {
        blocks.clear();
    }
    Ok((blocks, df))
}

/// Layouts × speed bands of the standard in curvature band `c` (sites
/// `radii`, named in the heading when the study has several).
fn compliance_band(
    input: &ReportInput,
    c: usize,
    site: Radius,
    radii: Option<&[Radius]>,
) -> Result<(Vec<Block>, DataFrame), ReportError> {
    let s = &input.standard;
    let threshold = s.ineffective.void_gap;
    let mut header = vec![
        "layout".to_string(),
        "ineffective sleepers".into(),
        "source".into(),
    ];
    header.extend(s.speed_bands.iter().map(|b| b.label()));
    header.push("max compliant line speed".into());
    let mut rows = Vec::new();
    let mut details = Vec::new();
    let (mut c_layout, mut c_band, mut c_ok, mut c_msg) = (vec![], vec![], vec![], vec![]);
    for l in &input.layouts {
        let flags = l.layout.ineffective(threshold);
        let ineff: Vec<usize> = (0..flags.len()).filter(|&i| flags[i]).collect();
        let mut row = vec![
            Cell::text(l.name.clone()),
            Cell::text(if ineff.is_empty() {
                "none".into()
            } else {
                ranges(&ineff)
            }),
            Cell::text(l.source.clone()),
        ];
        for (si, band) in s.speed_bands.iter().enumerate() {
            let v = s.check_cell(&l.layout, &s.cell(si, c))?;
            let kinds: Vec<&str> = v.violations.iter().map(|x| x.rule.name()).collect();
            row.push(if v.compliant {
                Cell::verdict("complies", true)
            } else {
                Cell::verdict(format!("breaks {}", kinds.join(", ")), false)
            });
            for x in &v.violations {
                details.push(format!("`{}` at {}: {}", l.name, band.label(), x.message));
            }
            c_layout.push(l.name.clone());
            c_band.push(band.label());
            c_ok.push(v.compliant);
            c_msg.push(
                v.violations
                    .iter()
                    .map(|x| x.message.clone())
                    .collect::<Vec<_>>()
                    .join("; "),
            );
        }
        let max = s.max_compliant_speed(&l.layout, Site::plain(site))?;
        row.push(match max {
            Some(v) => Cell::verdict(format!("{:.0} mph ({:.0} km/h)", v.mph(), v.kmh()), true),
            None => Cell::verdict("none", false),
        });
        rows.push(row);
    }
    let band = s.curvature_bands[c].label().to_string();
    let mut blocks = vec![
        Block::Heading(
            2,
            match radii {
                None => format!("Layouts against the standard: {}", s.title),
                Some(r) => format!(
                    "Layouts against the standard: {}, {band} (cases at {})",
                    s.title,
                    r.iter()
                        .map(|r| r.to_string())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            },
        ),
        Block::Para(format!(
            "A sleeper is ineffective when its void gap is {} mm or more ({}). Curvature band: {band}.",
            threshold.mm(),
            s.ineffective.source.trim(),
        )),
        Block::Table { header, rows },
    ];
    if !details.is_empty() {
        blocks.push(Block::List(details));
    }
    let n = c_layout.len();
    let df = df!(
        "layout_name" => c_layout,
        "speed_band" => c_band,
        "complies" => c_ok,
        "violations" => c_msg,
        "curvature_band" => vec![band; n],
    )?;
    Ok((blocks, df))
}

/// Whether a layout complies with the standard at `speed` on `site`, in words.
fn complies_at(input: &ReportInput, layout_name: &str, kmh: f64, site: Radius) -> Cell {
    let Some(l) = input.layouts.iter().find(|l| l.name == layout_name) else {
        return Cell::text("–");
    };
    let ctx = Context::line_speed(crate::units::Speed::from_kmh(kmh), site);
    match input.standard.check(&l.layout, &ctx) {
        Ok(v) if v.compliant => Cell::verdict(format!("complies ({})", v.speed_band), true),
        Ok(v) => Cell::verdict(format!("breaks ({})", v.speed_band), false),
        Err(e) => Cell::verdict(format!("{e}"), false),
    }
}

struct MaxRow {
    value: Option<f64>,
    increase: Option<f64>,
    sleeper: Option<f64>,
}

/// The maxima table read into case × quantity.
struct CaseMaxima {
    order: Vec<String>,
    cases: BTreeMap<String, (String, String, f64, f64, f64, bool)>,
    /// Radius (m, `None` on tangent track) and cant deficiency (mm) of each case.
    curves: BTreeMap<String, (Option<f64>, Option<f64>)>,
    values: BTreeMap<(String, String), MaxRow>,
}

/// A column of f64 values, or nulls when the table predates it.
fn f64s_or_null(df: &DataFrame, name: &str) -> Result<Vec<Option<f64>>, ReportError> {
    if df.column(name).is_ok() {
        Ok(f64s(df, name)?)
    } else {
        Ok(vec![None; df.height()])
    }
}

fn case_maxima(maxima: &DataFrame) -> Result<CaseMaxima, ReportError> {
    let id = strs(maxima, "case_id")?;
    let name = strs(maxima, "case_name")?;
    let layout = strs(maxima, "layout_name")?;
    let kmh = f64s(maxima, "speed_kmh")?;
    let mph = f64s(maxima, "speed_mph")?;
    let k = f64s(maxima, "ballast_stiffness_kn_per_mm")?;
    let voided = bools(maxima, "voided")?;
    let q = strs(maxima, "quantity")?;
    let v = f64s(maxima, "max_value")?;
    let inc = f64s(maxima, "increase_pct")?;
    let sl = f64s(maxima, "sleeper")?;
    let radius = f64s_or_null(maxima, "radius_m")?;
    let cd = f64s_or_null(maxima, "cant_deficiency_mm")?;
    let mut out = CaseMaxima {
        order: Vec::new(),
        cases: BTreeMap::new(),
        curves: BTreeMap::new(),
        values: BTreeMap::new(),
    };
    for i in 0..maxima.height() {
        let cid = id[i].clone().unwrap_or_default();
        if !out.cases.contains_key(&cid) {
            out.order.push(cid.clone());
            out.curves.insert(cid.clone(), (radius[i], cd[i]));
            out.cases.insert(
                cid.clone(),
                (
                    name[i].clone().unwrap_or_default(),
                    layout[i].clone().unwrap_or_default(),
                    kmh[i].unwrap_or(f64::NAN),
                    mph[i].unwrap_or(f64::NAN),
                    k[i].unwrap_or(f64::NAN),
                    voided[i].unwrap_or(false),
                ),
            );
        }
        out.values.insert(
            (cid, q[i].clone().unwrap_or_default()),
            MaxRow {
                value: v[i],
                increase: inc[i],
                sleeper: sl[i],
            },
        );
    }
    Ok(out)
}

fn nearest_void_offset(layout: Option<&ReportLayout>, sleeper: Option<f64>) -> String {
    let (Some(l), Some(s)) = (layout, sleeper) else {
        return String::new();
    };
    let s = s as i64;
    let voids: Vec<i64> = l
        .layout
        .sleepers()
        .iter()
        .enumerate()
        .filter(|(_, x)| x.gap.0 > 0.0)
        .map(|(i, _)| i as i64)
        .collect();
    match voids.iter().min_by_key(|v| (s - **v).abs()) {
        Some(v) if s == *v => "i".into(),
        Some(v) => format!("i{:+}", s - v),
        None => String::new(),
    }
}

fn results_table(input: &ReportInput, maxima: &DataFrame) -> Result<Vec<Block>, ReportError> {
    let cm = case_maxima(maxima)?;
    let curved = cm.curves.values().any(|c| c.0.is_some());
    let mut header = vec!["layout".to_string(), "speed".into()];
    if curved {
        header.push("curve, cant deficiency".into());
    }
    header.extend([
        "ballast (kN/mm)".to_string(),
        "standard at this speed".into(),
    ]);
    for m in Measure::SIMULATED {
        header.push(format!("{} ({}) and increase", m.label(), m.unit()));
    }
    header.push("largest ballast force at".into());
    let mut rows = Vec::new();
    for cid in &cm.order {
        let (_, layout, kmh, mph, k, voided) = &cm.cases[cid];
        if !voided {
            continue;
        }
        let (radius, cd) = cm.curves[cid];
        let site = radius.map_or(input.radius, Radius::curve_m);
        let mut row = vec![
            Cell::text(layout.clone()),
            Cell::text(speed_text(*kmh, *mph)),
        ];
        if curved {
            row.push(Cell::text(match radius {
                Some(r) => format!("{}, D {} mm", Radius::curve_m(r), fmt_opt(cd, 0)),
                None => "tangent".into(),
            }));
        }
        row.extend([
            Cell::text(format!("{k:.0}")),
            complies_at(input, layout, *kmh, site),
        ]);
        for m in Measure::SIMULATED {
            row.push(Cell::text(
                match cm.values.get(&(cid.clone(), m.key().to_string())) {
                    Some(r) => format!("{} ({})", fmt_opt(r.value, 1), signed_pct(r.increase)),
                    None => "–".into(),
                },
            ));
        }
        let at = cm
            .values
            .get(&(cid.clone(), Measure::BallastForce.key().to_string()))
            .map(|r| {
                let rel = nearest_void_offset(
                    input.layouts.iter().find(|l| &l.name == layout),
                    r.sleeper,
                );
                format!("sleeper {} ({rel})", fmt_opt(r.sleeper, 0))
            })
            .unwrap_or_default();
        row.push(Cell::text(at));
        rows.push(row);
    }
    Ok(vec![
        Block::Heading(2, "Maxima of the voided cases".into()),
        Block::Para("The largest value over the monitored zone (the flexible section less 1.25·π·L at each end, seed section 5), and in brackets its increase over the nominal twin's largest value: 100·(voided / nominal − 1) (seed section 7.2). The nominal values are in `maxima.csv`.".into()),
        Block::Table { header, rows },
    ])
}

/// Distribution rows around the middle void of each case, the larger rail,
/// as a percentage of nominal.
fn distribution_around_middle(dist: &DataFrame) -> Result<DataFrame, ReportError> {
    // The middle void of each case: the median of its voided sleepers.
    let mut voids: BTreeMap<String, BTreeSet<i64>> = BTreeMap::new();
    for (id, v) in strs(dist, "case_id")?
        .into_iter()
        .zip(f64s(dist, "void_sleeper")?)
    {
        if let (Some(id), Some(v)) = (id, v) {
            voids.entry(id).or_default().insert(v as i64);
        }
    }
    let (middle_ids, middle): (Vec<String>, Vec<i64>) = voids
        .into_iter()
        .map(|(id, set)| {
            let v: Vec<i64> = set.into_iter().collect();
            (id, v[v.len() / 2])
        })
        .unzip();
    let pick = df!("case_id" => middle_ids, "void_sleeper" => middle)?;
    Ok(dist
        .clone()
        .lazy()
        .join(
            pick.lazy(),
            [col("case_id"), col("void_sleeper")],
            [col("case_id"), col("void_sleeper")],
            JoinArgs::new(JoinType::Inner),
        )
        .group_by([
            col("case_index"),
            col("case_name"),
            col("layout_name"),
            col("speed_kmh"),
            col("speed_mph"),
            col("ballast_stiffness_kn_per_mm"),
            col("quantity"),
            col("offset"),
        ])
        .agg([col("max_value").max(), col("nominal_max_value").max()])
        .with_column(
            (lit(100.0) * col("max_value") / col("nominal_max_value")).alias("pct_of_nominal"),
        )
        .sort(
            ["case_index", "quantity", "offset"],
            SortMultipleOptions::default(),
        )
        .collect()?)
}

fn distribution_chart(around: &DataFrame, layout: &str, m: Measure) -> Result<Chart, ReportError> {
    let sel = around
        .clone()
        .lazy()
        .filter(
            col("layout_name")
                .eq(lit(layout))
                .and(col("quantity").eq(lit(m.key()))),
        )
        .collect()?;
    let mut chart = Chart::new(
        format!("{} around the void, layout {layout}", cap(m.label())),
        "sleeper (void at i)",
        format!("largest {} (% of nominal)", m.label()),
    );
    let names = strs(&sel, "case_name")?;
    let mph = f64s(&sel, "speed_mph")?;
    let k = f64s(&sel, "ballast_stiffness_kn_per_mm")?;
    let off = f64s(&sel, "offset")?;
    let pct = f64s(&sel, "pct_of_nominal")?;
    let speeds = unique_f64(&sel, "speed_mph")?;
    let stiff = unique_f64(&sel, "ballast_stiffness_kn_per_mm")?;
    // case name -> (speed index, stiffness index, points, label)
    type CaseLine = (usize, usize, Vec<(f64, f64)>, String);
    let mut by_case: BTreeMap<String, CaseLine> = BTreeMap::new();
    let mut order = Vec::new();
    for i in 0..sel.height() {
        let n = names[i].clone().unwrap_or_default();
        let si = speeds
            .iter()
            .position(|v| (v - mph[i].unwrap_or(f64::NAN)).abs() < 1e-6)
            .unwrap_or(0);
        let ki = stiff
            .iter()
            .position(|v| (v - k[i].unwrap_or(f64::NAN)).abs() < 1e-6)
            .unwrap_or(0);
        let e = by_case.entry(n.clone()).or_insert_with(|| {
            order.push(n.clone());
            (
                si,
                ki,
                Vec::new(),
                format!(
                    "{:.0} mph, {:.0} kN/mm",
                    mph[i].unwrap_or(0.0),
                    k[i].unwrap_or(0.0)
                ),
            )
        });
        if let (Some(x), Some(y)) = (off[i], pct[i]) {
            e.2.push((x, y));
        }
    }
    for n in order {
        let (si, ki, pts, label) = by_case.remove(&n).expect("listed");
        let mut s = Series::points(Some(label), pts, colour(si), Marker::nth(ki), true);
        s.line = Line::Solid;
        chart.series.push(s);
    }
    chart.series.push(Series::line(
        None,
        vec![(-3.4, 100.0), (3.4, 100.0)],
        GREY,
        Line::Dashed,
    ));
    chart.x_range = Some((-3.5, 3.5));
    chart.x_format = |v| match v.round() as i64 {
        0 => "i".to_string(),
        k => format!("i{k:+}"),
    };
    chart.y_range = Some((0.0, max_y(&chart, 100.0) * 1.05));
    Ok(chart)
}

/// Grey for reference lines.
const GREY: plotters::style::RGBColor = plotters::style::RGBColor(120, 120, 120);

fn max_y(c: &Chart, floor: f64) -> f64 {
    c.series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(floor, f64::max)
}

fn distribution_table(around: &DataFrame) -> Result<Vec<Block>, ReportError> {
    let t = around
        .clone()
        .lazy()
        .group_by([col("layout_name"), col("quantity"), col("offset")])
        .agg([
            col("pct_of_nominal").mean().alias("mean"),
            col("pct_of_nominal").min().alias("min"),
            col("pct_of_nominal").max().alias("max"),
        ])
        .sort(
            ["layout_name", "quantity", "offset"],
            SortMultipleOptions::default(),
        )
        .collect()?;
    let layout = strs(&t, "layout_name")?;
    let q = strs(&t, "quantity")?;
    let off = f64s(&t, "offset")?;
    let mean = f64s(&t, "mean")?;
    let min = f64s(&t, "min")?;
    let max = f64s(&t, "max")?;
    let mut rows: BTreeMap<(String, String), Vec<String>> = BTreeMap::new();
    let mut order = Vec::new();
    for i in 0..t.height() {
        let key = (
            layout[i].clone().unwrap_or_default(),
            q[i].clone().unwrap_or_default(),
        );
        let e = rows.entry(key.clone()).or_insert_with(|| {
            order.push(key.clone());
            vec![String::new(); 7]
        });
        if let Some(o) = off[i] {
            let j = (o as i64 + 3).clamp(0, 6) as usize;
            e[j] = format!(
                "{} ({}–{})",
                fmt_opt(mean[i], 0),
                fmt_opt(min[i], 0),
                fmt_opt(max[i], 0)
            );
        }
    }
    let mut header = vec!["layout".to_string(), "quantity".into()];
    header.extend(["i−3", "i−2", "i−1", "i", "i+1", "i+2", "i+3"].map(String::from));
    let table_rows = order
        .into_iter()
        .map(|k| {
            let cells = rows.remove(&k).unwrap_or_default();
            let label = Measure::from_key(&k.1).map_or(k.1.clone(), |m| m.label().to_string());
            let mut r = vec![Cell::text(k.0), Cell::text(label)];
            r.extend(cells.into_iter().map(Cell::text));
            r
        })
        .collect();
    Ok(vec![
        Block::Para("Mean (and range over the cases) of the largest value at each sleeper as a percentage of nominal:".into()),
        Block::Table {
            header,
            rows: table_rows,
        },
    ])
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
        (Measure::WheelRailForce, Marker::Triangle, 0usize),
        (Measure::PadForce, Marker::Diamond, 1),
        (Measure::BallastForce, Marker::Square, 2),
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

fn min_y(c: &Chart) -> f64 {
    c.series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::min)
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
        let m = q[i].as_deref().and_then(Measure::from_key);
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
            Cell::text(m.map_or("?", Measure::label)),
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

fn stress_charts(maxima: &DataFrame) -> Result<(Chart, Chart), ReportError> {
    let q = Measure::RailFootStress.key();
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
        seen.sort_by_key(|l| l != crate::reduce::NOMINAL_LAYOUT);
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
        let nominal = l == crate::reduce::NOMINAL_LAYOUT;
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
    for (li, l) in layouts
        .iter()
        .filter(|l| *l != crate::reduce::NOMINAL_LAYOUT)
        .enumerate()
    {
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

trait AbsDiff {
    fn abs_diff_lt(self, tol: f64) -> Expr;
}

impl AbsDiff for Expr {
    /// |self| < tol, without the polars `abs` feature.
    fn abs_diff_lt(self, tol: f64) -> Expr {
        self.clone().lt(lit(tol)).and(self.gt(lit(-tol)))
    }
}

fn limits_section(
    input: &ReportInput,
    maxima: &DataFrame,
) -> Result<(Vec<Block>, DataFrame, usize), ReportError> {
    let checks = input.limits.check(maxima)?;
    let ids = strs(&checks, "case_id")?;
    let names = strs(&checks, "case_name")?;
    let lid = strs(&checks, "limit_id")?;
    let v = f64s(&checks, "max_value")?;
    let util = f64s(&checks, "utilisation_pct")?;
    let pass = bools(&checks, "pass")?;
    let limits = &input.limits.limits;
    let checked: BTreeSet<String> = lid.iter().flatten().cloned().collect();
    let shown: Vec<_> = limits.iter().filter(|l| checked.contains(&l.id)).collect();
    let mut rows: Vec<Vec<Cell>> = Vec::new();
    let mut index: BTreeMap<String, usize> = BTreeMap::new();
    let mut failures = 0;
    for i in 0..checks.height() {
        let cid = ids[i].clone().unwrap_or_default();
        let r = *index.entry(cid).or_insert_with(|| {
            let mut row = vec![Cell::text(names[i].clone().unwrap_or_default())];
            row.extend(shown.iter().map(|_| Cell::text("–")));
            rows.push(row);
            rows.len() - 1
        });
        let Some(j) = shown.iter().position(|l| Some(&l.id) == lid[i].as_ref()) else {
            continue;
        };
        let ok = pass[i].unwrap_or(false);
        if !ok {
            failures += 1;
        }
        let unit = limits[limits
            .iter()
            .position(|l| l.id == shown[j].id)
            .expect("shown")]
        .quantity
        .unit();
        rows[r][j + 1] = Cell::verdict(
            format!(
                "{} {unit} ({}): {}",
                fmt_opt(v[i], 1),
                format_args!("{} %", fmt_opt(util[i], 0)),
                if ok { "pass" } else { "FAIL" }
            ),
            ok,
        );
    }
    let mut header = vec!["case".to_string()];
    header.extend(shown.iter().map(|l| {
        format!(
            "`{}`: {} ≤ {} {}",
            l.id,
            l.quantity.label(),
            crate::standards::trim_number(l.max),
            l.quantity.unit()
        )
    }));
    let mut blocks = vec![
        Block::Heading(2, format!("Engineering limits ({})", input.limits.title)),
        Block::Para(format!(
            "Each case's largest value against each limit of `{}` (value, utilisation = value / limit, verdict). {} of {} checks fail.",
            input.limits.origin,
            failures,
            checks.height()
        )),
        Block::Table { header, rows },
    ];
    blocks.push(Block::List(
        limits
            .iter()
            .map(|l| {
                format!(
                    "`{}`: {} ≤ {} {} ({}). Source: {}{}{}",
                    l.id,
                    l.name,
                    crate::standards::trim_number(l.max),
                    l.quantity.unit(),
                    l.quantity.per(),
                    l.source.trim(),
                    l.assumption
                        .as_ref()
                        .map(|a| format!(" Assumption: {}", a.trim()))
                        .unwrap_or_default(),
                    if checked.contains(&l.id) {
                        String::new()
                    } else {
                        " Not checked: the cases do not compute this quantity.".into()
                    }
                )
            })
            .collect(),
    ));
    Ok((blocks, checks, failures))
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
