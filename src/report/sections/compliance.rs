//! The layouts against the sleeper standard, as [`crate::verdict::compliance`]
//! decided them: each layout at each speed band of the standard, per
//! curvature band of the cases' sites, with the broken rules in words and
//! the maximum compliant line speed; the table written as `compliance.csv`.

use crate::report::columns::site_text;
use crate::report::doc::{Block, Cell, Draft};
use crate::report::error::ReportError;
use crate::verdict::compliance::{BandCompliance, Compliance};
use polars::prelude::*;

/// The compliance section (none without layouts); returns the table as
/// `compliance.csv` has it.
pub fn section(doc: &mut Draft, c: &Compliance) -> Result<DataFrame, ReportError> {
    let several = c.bands.len() > 1 || c.sites.len() > 1;
    let mut frames = Vec::new();
    for band in &c.bands {
        if !band.layouts.is_empty() {
            doc.extend(band_blocks(c, band, several));
        }
        frames.push(band_frame(c, band)?);
    }
    let mut df = frames.remove(0);
    for f in frames {
        df.vstack_mut(&f)?;
    }
    Ok(df)
}

/// The heading, the threshold, the table and the broken rules of one
/// curvature band (the band's sites named in the heading when the study
/// has several).
fn band_blocks(c: &Compliance, band: &BandCompliance, several: bool) -> Vec<Block> {
    let mut header = vec![
        "layout".to_string(),
        "ineffective sleepers".into(),
        "source".into(),
    ];
    header.extend(c.speed_bands.iter().cloned());
    header.push("max compliant line speed".into());
    let mut rows = Vec::new();
    let mut details = Vec::new();
    for l in &band.layouts {
        let mut row = vec![
            Cell::text(l.name.clone()),
            Cell::text(l.ineffective_text()),
            Cell::text(l.source.clone()),
        ];
        for (v, label) in l.cells.iter().zip(&c.speed_bands) {
            let kinds: Vec<&str> = v.broken.iter().map(|x| x.rule.as_str()).collect();
            row.push(if v.compliant {
                Cell::verdict("complies", true)
            } else {
                Cell::verdict(format!("breaks {}", kinds.join(", ")), false)
            });
            for x in &v.broken {
                details.push(format!("`{}` at {label}: {}", l.name, x.message));
            }
        }
        row.push(match l.max_compliant_speed {
            Some(v) => Cell::verdict(format!("{:.0} mph ({:.0} km/h)", v.mph(), v.kmh()), true),
            None => Cell::verdict("none", false),
        });
        rows.push(row);
    }
    let name = &band.curvature_band;
    let mut blocks = vec![
        Block::Heading(
            2,
            if several {
                format!(
                    "Layouts against the standard: {}, {name} (cases at {})",
                    c.title,
                    band.sites
                        .iter()
                        .map(|r| site_text(*r))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            } else {
                format!("Layouts against the standard: {}", c.title)
            },
        ),
        Block::Para(format!(
            "A sleeper is ineffective when its void gap is {} mm or more ({}). Curvature band: {name}.",
            c.void_gap_mm,
            c.ineffective_source.trim(),
        )),
        Block::Table { header, rows },
    ];
    if !details.is_empty() {
        blocks.push(Block::List(details));
    }
    blocks
}

/// One row per layout and speed band of one curvature band.
fn band_frame(c: &Compliance, band: &BandCompliance) -> Result<DataFrame, ReportError> {
    let (mut c_layout, mut c_band, mut c_ok, mut c_msg) = (vec![], vec![], vec![], vec![]);
    for l in &band.layouts {
        for (v, label) in l.cells.iter().zip(&c.speed_bands) {
            c_layout.push(l.name.clone());
            c_band.push(label.clone());
            c_ok.push(v.compliant);
            c_msg.push(
                v.broken
                    .iter()
                    .map(|x| x.message.clone())
                    .collect::<Vec<_>>()
                    .join("; "),
            );
        }
    }
    let n = c_layout.len();
    Ok(df!(
        "layout_name" => c_layout,
        "speed_band" => c_band,
        "complies" => c_ok,
        "violations" => c_msg,
        "curvature_band" => vec![band.curvature_band.clone(); n],
    )?)
}
