//! The layouts against the sleeper standard: each layout at each speed
//! band of the standard, per curvature band of the cases' sites, with the
//! broken rules in words and the maximum compliant line speed; the table
//! written as `compliance.csv`.

use crate::report::doc::{Block, Cell};
use crate::report::error::ReportError;
use crate::report::input::ReportInput;
use crate::standards::check::ranges;
use crate::standards::{Context, Radius, Site};
use polars::prelude::*;

/// Layouts × speed bands of the standard, for each curvature band of the
/// cases' sites.
pub fn compliance(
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
pub fn complies_at(input: &ReportInput, layout_name: &str, kmh: f64, site: Radius) -> Cell {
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
