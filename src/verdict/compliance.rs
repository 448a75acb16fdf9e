//! The layouts of a study against its sleeper standard: each layout at each
//! speed band of the standard, in the curvature band of each of the cases'
//! sites, with the broken rules and the maximum compliant line speed
//! ([`of_layouts`]); and one layout at one line speed on one site
//! ([`at_line_speed`], [`of_case`]).
//!
//! A case's site is its own radius (`radius_m` of the case list), or the
//! study's radius for the cases that set none.

use super::Criteria;
use super::error::VerdictError;
use crate::standards::check::{Verdict, ranges};
use crate::standards::{Context, Layout, Radius, Site, Standard, StandardError};
use crate::table::f64s;
use crate::units::Speed;
use polars::prelude::DataFrame;

/// A layout of a study, by name.
#[derive(Clone, Debug)]
pub struct StudyLayout {
    /// Name.
    pub name: String,
    /// Where it came from, in words.
    pub source: String,
    /// The layout the standard is checked on.
    pub layout: Layout,
}

impl StudyLayout {
    /// The sleepers with a void gap, ascending.
    pub fn voids(&self) -> Vec<usize> {
        self.layout
            .sleepers()
            .iter()
            .enumerate()
            .filter(|(_, s)| s.gap.0 > 0.0)
            .map(|(i, _)| i)
            .collect()
    }
}

/// The layouts of a study against its standard.
#[derive(Clone, Debug, PartialEq)]
pub struct Compliance {
    /// The standard's short name.
    pub standard: String,
    /// The standard's title.
    pub title: String,
    /// The void gap from which a sleeper is ineffective, mm.
    pub void_gap_mm: f64,
    /// Where that threshold comes from, as the standard says.
    pub ineffective_source: String,
    /// The labels of the standard's speed bands, in its order.
    pub speed_bands: Vec<String>,
    /// The distinct sites of the cases, ascending: `None` for tangent
    /// track, else the curve radius, m.
    pub sites: Vec<Option<f64>>,
    /// One entry per curvature band of those sites, in the order the sites
    /// first fall into them.
    pub bands: Vec<BandCompliance>,
}

/// The layouts in one curvature band.
#[derive(Clone, Debug, PartialEq)]
pub struct BandCompliance {
    /// The curvature band's label.
    pub curvature_band: String,
    /// The cases' sites in this band (as [`Compliance::sites`]).
    pub sites: Vec<Option<f64>>,
    /// Each layout of the study.
    pub layouts: Vec<LayoutCompliance>,
}

/// One layout in one curvature band.
#[derive(Clone, Debug, PartialEq)]
pub struct LayoutCompliance {
    /// The layout's name.
    pub name: String,
    /// Where it came from.
    pub source: String,
    /// Its ineffective sleepers, ascending.
    pub ineffective: Vec<usize>,
    /// The verdict at each speed band, in the standard's order.
    pub cells: Vec<CellVerdict>,
    /// The upper limit of the fastest band at which it complies.
    pub max_compliant_speed: Option<Speed>,
}

impl LayoutCompliance {
    /// The ineffective sleepers as ranges (`3-5, 8`), or `none`.
    pub fn ineffective_text(&self) -> String {
        if self.ineffective.is_empty() {
            "none".into()
        } else {
            ranges(&self.ineffective)
        }
    }
}

/// A layout at one speed band.
#[derive(Clone, Debug, PartialEq)]
pub struct CellVerdict {
    /// No rule is broken.
    pub compliant: bool,
    /// The broken rules, in rule-set order.
    pub broken: Vec<BrokenRule>,
}

/// One broken rule.
#[derive(Clone, Debug, PartialEq)]
pub struct BrokenRule {
    /// The rule kind's name.
    pub rule: String,
    /// What was found, in words.
    pub message: String,
}

impl From<&Verdict> for CellVerdict {
    fn from(v: &Verdict) -> Self {
        CellVerdict {
            compliant: v.compliant,
            broken: v
                .violations
                .iter()
                .map(|x| BrokenRule {
                    rule: x.rule.name().to_string(),
                    message: x.message.clone(),
                })
                .collect(),
        }
    }
}

/// A voided case against the standard at its own speed and site.
#[derive(Clone, Debug, PartialEq)]
pub enum CaseCompliance {
    /// Its layout is not one of the study's.
    UnknownLayout,
    /// Checked against the rules of the band of its speed.
    Checked {
        /// The speed band's label.
        speed_band: String,
        /// No rule is broken.
        compliant: bool,
    },
    /// The standard cannot check it (e.g. a speed outside its bands), in
    /// words.
    Unchecked(String),
}

fn site_of(r: Radius) -> Option<f64> {
    match r {
        Radius::Tangent => None,
        Radius::Curve(l) => Some(l.0),
    }
}

/// The distinct sites of the cases (the case list's `radius_m`, when it
/// has one; else the study's radius), ascending, tangent first.
fn case_sites(criteria: &Criteria, cases: &DataFrame) -> Result<Vec<Radius>, VerdictError> {
    let mut radii: Vec<Radius> = Vec::new();
    let values = if cases.column("radius_m").is_ok() {
        f64s(cases, "radius_m").map_err(super::error::polars("the cases' sites"))?
    } else {
        vec![None; cases.height()]
    };
    for r in values {
        let site = r.map_or(criteria.radius, Radius::curve_m);
        if !radii.contains(&site) {
            radii.push(site);
        }
    }
    if radii.is_empty() {
        radii.push(criteria.radius);
    }
    let key = |r: &Radius| match r {
        Radius::Tangent => 0.0,
        Radius::Curve(l) => l.0,
    };
    radii.sort_by(|a, b| key(a).total_cmp(&key(b)));
    Ok(radii)
}

/// The layouts against the standard of `criteria`, at each speed band, for
/// each curvature band of the sites of `cases` (the case list).
pub fn of_layouts(
    criteria: &Criteria,
    layouts: &[StudyLayout],
    cases: &DataFrame,
) -> Result<Compliance, VerdictError> {
    let s = &criteria.standard;
    let sites = case_sites(criteria, cases)?;
    let mut bands: Vec<(usize, Vec<Radius>)> = Vec::new();
    for &r in &sites {
        let c = s.curvature_band_index(Site::plain(r))?;
        match bands.iter_mut().find(|b| b.0 == c) {
            Some(b) => b.1.push(r),
            None => bands.push((c, vec![r])),
        }
    }
    let bands = bands
        .into_iter()
        .map(|(c, radii)| band(s, layouts, c, &radii))
        .collect::<Result<_, StandardError>>()?;
    Ok(Compliance {
        standard: s.name.clone(),
        title: s.title.clone(),
        void_gap_mm: s.ineffective.void_gap.mm(),
        ineffective_source: s.ineffective.source.clone(),
        speed_bands: s.speed_bands.iter().map(|b| b.label()).collect(),
        sites: sites.into_iter().map(site_of).collect(),
        bands,
    })
}

/// The layouts at each speed band of curvature band `c` (sites `radii`;
/// the maximum compliant speed on the first).
fn band(
    s: &Standard,
    layouts: &[StudyLayout],
    c: usize,
    radii: &[Radius],
) -> Result<BandCompliance, StandardError> {
    let threshold = s.ineffective.void_gap;
    let layouts = layouts
        .iter()
        .map(|l| {
            let flags = l.layout.ineffective(threshold);
            let cells = (0..s.speed_bands.len())
                .map(|si| Ok(CellVerdict::from(&s.check_cell(&l.layout, &s.cell(si, c))?)))
                .collect::<Result<_, StandardError>>()?;
            Ok(LayoutCompliance {
                name: l.name.clone(),
                source: l.source.clone(),
                ineffective: (0..flags.len()).filter(|&i| flags[i]).collect(),
                cells,
                max_compliant_speed: s.max_compliant_speed(&l.layout, Site::plain(radii[0]))?,
            })
        })
        .collect::<Result<_, StandardError>>()?;
    Ok(BandCompliance {
        curvature_band: s.curvature_bands[c].label().to_string(),
        sites: radii.iter().copied().map(site_of).collect(),
        layouts,
    })
}

/// `layout` against the rules of the standard's band for line speed
/// `speed` on `radius`.
pub fn at_line_speed(
    standard: &Standard,
    layout: &Layout,
    speed: Speed,
    radius: Radius,
) -> Result<Verdict, StandardError> {
    standard.check(layout, &Context::line_speed(speed, radius))
}

/// A voided case of layout `layout` at `speed_kmh` on its site (its own
/// radius `radius_m`, or the study's), against the standard.
pub fn of_case(
    criteria: &Criteria,
    layouts: &[StudyLayout],
    layout: &str,
    speed_kmh: f64,
    radius_m: Option<f64>,
) -> CaseCompliance {
    let Some(l) = layouts.iter().find(|l| l.name == layout) else {
        return CaseCompliance::UnknownLayout;
    };
    let site = radius_m.map_or(criteria.radius, Radius::curve_m);
    match at_line_speed(
        &criteria.standard,
        &l.layout,
        Speed::from_kmh(speed_kmh),
        site,
    ) {
        Ok(v) => CaseCompliance::Checked {
            speed_band: v.speed_band,
            compliant: v.compliant,
        },
        Err(e) => CaseCompliance::Unchecked(e.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::Length;
    use crate::verdict::Limits;
    use polars::prelude::*;

    #[test]
    fn each_site_is_checked_in_its_curvature_band() {
        let standard = Standard::resolve("network-rail").unwrap();
        let layout = |p: &str| standard.layout_from_pattern(p, Length(0.65), None).unwrap();
        let layouts = vec![
            StudyLayout {
                name: "sound".into(),
                source: "s".into(),
                layout: layout(&"S".repeat(40)),
            },
            StudyLayout {
                name: "two".into(),
                source: "s".into(),
                layout: layout(&format!("{}VV{}", "S".repeat(18), "S".repeat(20))),
            },
        ];
        let criteria = Criteria {
            standard: standard.clone(),
            radius: Radius::Tangent,
            limits: Limits::resolve("limits", None).unwrap(),
        };
        let cases = df!("radius_m" => [None, Some(1200.0), Some(600.0), None]).unwrap();
        let c = of_layouts(&criteria, &layouts, &cases).unwrap();
        assert_eq!(c.sites, [None, Some(600.0), Some(1200.0)]);
        assert_eq!(c.speed_bands.len(), 3);
        assert_eq!(c.void_gap_mm, 7.0);
        let names: Vec<&str> = c.bands.iter().map(|b| b.curvature_band.as_str()).collect();
        assert_eq!(
            names,
            ["radius > 800 m and tangent track", "radius <= 800 m"]
        );
        assert_eq!(c.bands[0].sites, [None, Some(1200.0)]);
        let sound = &c.bands[0].layouts[0];
        assert!(
            sound
                .cells
                .iter()
                .all(|v| v.compliant && v.broken.is_empty())
        );
        assert_eq!(sound.ineffective_text(), "none");
        let two = &c.bands[0].layouts[1];
        assert_eq!(two.ineffective, [18, 19]);
        assert_eq!(two.ineffective_text(), "18-19");
        let ok: Vec<bool> = two.cells.iter().map(|v| v.compliant).collect();
        assert_eq!(ok, [true, false, false], "two in a row: up to 60 mph only");
        assert_eq!(two.max_compliant_speed.map(|v| v.mph().round()), Some(60.0));
        assert!(two.cells[1].broken.iter().any(|b| b.rule == "consecutive"));
        let tight = &c.bands[1].layouts[1];
        assert!(tight.cells.iter().all(|v| !v.compliant));
        assert_eq!(tight.max_compliant_speed, None);

        // Each voided case at its own speed and site.
        let at = |kmh, r| of_case(&criteria, &layouts, "two", kmh, r);
        assert_eq!(
            at(80.0, None),
            CaseCompliance::Checked {
                speed_band: "up to 60 mph".into(),
                compliant: true
            }
        );
        assert_eq!(
            at(80.0, Some(600.0)),
            CaseCompliance::Checked {
                speed_band: "up to 60 mph".into(),
                compliant: false
            }
        );
        assert!(matches!(at(250.0, None), CaseCompliance::Unchecked(_)));
        assert_eq!(
            of_case(&criteria, &layouts, "other", 80.0, None),
            CaseCompliance::UnknownLayout
        );
    }
}
