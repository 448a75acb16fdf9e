//! The validation of a standard file: every number in its range
//! ([`crate::ranges::standard`]), the bands ordered, named once and
//! covering every radius, and one rule set per band pair.

use super::*;

/// Checks ranges, band ordering and names, and builds the rule-set table.
pub(super) fn validate(file: StandardFile, origin: &str) -> Result<Standard, ConfigError> {
    let mut c = Checker::new(origin);
    if file.name.trim().is_empty() {
        c.fail("name", "must not be empty");
    }
    let g = file.ineffective.void_gap.0;
    c.range(
        "ineffective.void_gap",
        &R::VOID_GAP,
        g,
        &shown(g * 1e3, "mm"),
    );
    check_speed_bands(&mut c, &file.speed_bands);
    check_curvature_bands(&mut c, &file.curvature_bands);
    check_curve_coverage(&mut c, &file.curvature_bands);
    let table = rule_set_table(&mut c, &file);
    check_every_cell(&mut c, &file, &table);
    c.finish()?;
    Ok(Standard {
        name: file.name,
        title: file.title,
        source: file.source,
        origin: origin.to_string(),
        ineffective: file.ineffective,
        speed_bands: file.speed_bands,
        curvature_bands: file.curvature_bands,
        table,
        rule_sets: file.rule_sets,
    })
}

/// Speed bands: ascending, not overlapping, unique names and classes.
fn check_speed_bands(c: &mut Checker, speed_bands: &[SpeedBand]) {
    if speed_bands.is_empty() {
        c.fail("speed_bands", "at least one speed band is needed");
    }
    for (i, b) in speed_bands.iter().enumerate() {
        let p = format!("speed_bands[{i}]");
        for (f, v) in [("above", b.above.0), ("up_to", b.up_to.0)] {
            c.range(&format!("{p}.{f}"), &R::BAND_SPEED, v, &shown(v, "m/s"));
        }
        if let Some(tc) = b.track_class {
            c.range(
                &format!("{p}.track_class"),
                &R::TRACK_CLASS,
                tc as f64,
                &tc.to_string(),
            );
        }
        if !(b.up_to.0.is_finite() && b.up_to.0 > b.above.0) {
            c.fail(
                &format!("{p}.up_to"),
                format!(
                    "must be above `above` ({} mph); got {} mph",
                    trim_number(b.above.mph()),
                    trim_number(b.up_to.mph())
                ),
            );
        }
        if i > 0 {
            let prev = &speed_bands[i - 1];
            if b.above.0 < prev.up_to.0 * (1.0 - EDGE_TOLERANCE) {
                c.fail(
                    &format!("{p}.above"),
                    format!(
                        "bands must be ascending and must not overlap: this band starts at {} mph, \
                         below the end of `{}` ({} mph)",
                        trim_number(b.above.mph()),
                        prev.name,
                        trim_number(prev.up_to.mph())
                    ),
                );
            }
        }
        if speed_bands[..i].iter().any(|o| o.name == b.name) {
            c.fail(
                &format!("{p}.name"),
                format!("duplicate speed band name `{}`", b.name),
            );
        }
        if let Some(tc) = b
            .track_class
            .filter(|tc| speed_bands[..i].iter().any(|o| o.track_class == Some(*tc)))
        {
            c.fail(
                &format!("{p}.track_class"),
                format!("duplicate track class {tc}"),
            );
        }
    }
}

/// Curvature bands: valid bounds, each a tangent, turnout or curve band,
/// unique names, one tangent band and at most one turnout band.
fn check_curvature_bands(c: &mut Checker, curvature_bands: &[CurvatureBand]) {
    if curvature_bands.is_empty() {
        c.fail("curvature_bands", "at least one curvature band is needed");
    }
    for (i, b) in curvature_bands.iter().enumerate() {
        let p = format!("curvature_bands[{i}]");
        for (f, v) in [
            ("radius_above", b.radius_above),
            ("radius_up_to", b.radius_up_to),
        ] {
            if let Some(v) = v {
                c.range(&format!("{p}.{f}"), &R::BAND_RADIUS, v.0, &shown(v.0, "m"));
            }
        }
        if let Some(v) = b.radius_up_to {
            c.positive(&format!("{p}.radius_up_to"), v.0, "m");
        }
        for (f, v) in [
            ("degree_above", b.degree_above),
            ("degree_up_to", b.degree_up_to),
        ] {
            if let Some(v) = v {
                let deg = v.0.to_degrees();
                c.range(
                    &format!("{p}.{f}"),
                    &R::BAND_DEGREE,
                    v.0,
                    &shown(deg, "deg"),
                );
            }
        }
        if !b.tangent && !b.turnouts && !b.has_curve_bounds() {
            c.fail(
                &p,
                "a curvature band needs `tangent: true`, `turnouts: true` or a radius or degree bound",
            );
        }
        if curvature_bands[..i].iter().any(|o| o.name == b.name) {
            c.fail(
                &format!("{p}.name"),
                format!("duplicate curvature band name `{}`", b.name),
            );
        }
    }
    let tangent: Vec<&str> = curvature_bands
        .iter()
        .filter(|b| b.tangent)
        .map(|b| b.name.as_str())
        .collect();
    if tangent.len() != 1 && !curvature_bands.is_empty() {
        c.fail(
            "curvature_bands",
            format!(
                "exactly one band must have `tangent: true`; found {}",
                or_none(&tangent, ", ")
            ),
        );
    }
    if curvature_bands.iter().filter(|b| b.turnouts).count() > 1 {
        c.fail(
            "curvature_bands",
            "at most one band may have `turnouts: true`",
        );
    }
}

/// Every radius must fall in exactly one band: probes both sides of every
/// bound (the only places where membership changes) and the extremes.
fn check_curve_coverage(c: &mut Checker, curvature_bands: &[CurvatureBand]) {
    let mut probes = vec![16.0, 1e6];
    for b in curvature_bands {
        let bounds = [
            b.radius_above.map(|v| v.0),
            b.radius_up_to.map(|v| v.0),
            b.degree_above.map(|v| radius_of_degree(v.0)),
            b.degree_up_to.map(|v| radius_of_degree(v.0)),
        ];
        for r in bounds.into_iter().flatten() {
            if r.is_finite() && r > 0.0 {
                probes.extend([r * (1.0 - 1e-6), r, r * (1.0 + 1e-6)]);
            }
        }
    }
    for r in probes {
        let bands: Vec<&str> = curvature_bands
            .iter()
            .filter(|b| b.holds_curve(r).unwrap_or(false))
            .map(|b| b.name.as_str())
            .collect();
        if bands.len() != 1 && !curvature_bands.is_empty() {
            c.fail(
                "curvature_bands",
                format!(
                    "every curve radius must be in exactly one band; a {} m radius is in {}",
                    trim_number(r),
                    or_none(&bands, " and ")
                ),
            );
            break;
        }
    }
}

/// Rule sets: known bands, each cell at most once, valid rules; the table
/// of rule-set indices per (speed band, curvature band), `usize::MAX` where
/// no set was given.
fn rule_set_table(c: &mut Checker, file: &StandardFile) -> Vec<Vec<usize>> {
    let ns = file.speed_bands.len();
    let nc = file.curvature_bands.len();
    let mut table = vec![vec![usize::MAX; nc]; ns];
    for (k, set) in file.rule_sets.iter().enumerate() {
        let p = format!("rule_sets[{k}]");
        let s = file
            .speed_bands
            .iter()
            .position(|b| b.name == set.speed_band);
        let cb = file
            .curvature_bands
            .iter()
            .position(|b| b.name == set.curvature_band);
        if s.is_none() {
            c.fail(
                &format!("{p}.speed_band"),
                format!(
                    "unknown speed band `{}` (speed bands: {})",
                    set.speed_band,
                    names(file.speed_bands.iter().map(|b| b.name.as_str()))
                ),
            );
        }
        if cb.is_none() {
            c.fail(
                &format!("{p}.curvature_band"),
                format!(
                    "unknown curvature band `{}` (curvature bands: {})",
                    set.curvature_band,
                    names(file.curvature_bands.iter().map(|b| b.name.as_str()))
                ),
            );
        }
        if let (Some(s), Some(cb)) = (s, cb) {
            if table[s][cb] != usize::MAX {
                c.fail(
                    &p,
                    format!(
                        "a second rule set for `{}` × `{}`",
                        set.speed_band, set.curvature_band
                    ),
                );
            } else {
                table[s][cb] = k;
            }
        }
        if set.rules.is_empty() {
            c.fail(&format!("{p}.rules"), "a rule set needs at least one rule");
        }
        check_rules(c, &p, &set.rules);
    }
    table
}

/// Every (speed band, curvature band) cell needs a rule set.
fn check_every_cell(c: &mut Checker, file: &StandardFile, table: &[Vec<usize>]) {
    for (s, row) in table.iter().enumerate() {
        for (cb, &k) in row.iter().enumerate() {
            if k == usize::MAX {
                c.fail(
                    "rule_sets",
                    format!(
                        "no rule set for speed band `{}` × curvature band `{}`: every pair needs one",
                        file.speed_bands[s].name, file.curvature_bands[cb].name
                    ),
                );
            }
        }
    }
}

/// The rules of the rule set at `p`.
fn check_rules(c: &mut Checker, p: &str, rules: &[Rule]) {
    for (j, rule) in rules.iter().enumerate() {
        let rp = format!("{p}.rules[{j}].{}", rule.kind());
        let count = |c: &mut Checker, f: &str, range: &crate::ranges::Range, n: u32| {
            c.range(&format!("{rp}.{f}"), range, n as f64, &n.to_string());
        };
        let window = |c: &mut Checker, w: Length| {
            c.range(
                &format!("{rp}.window"),
                &R::RULE_WINDOW,
                w.0,
                &shown(w.0, "m"),
            );
        };
        match rule {
            Rule::InLength(r) => {
                count(c, "max", &R::RULE_MAX, r.max);
                window(c, r.window);
            }
            Rule::Consecutive(r) => count(c, "max", &R::RULE_MAX, r.max),
            Rule::Separation(r) => count(c, "min_sound", &R::RULE_MIN, r.min_sound),
            Rule::MinEffective(r) => {
                count(c, "min", &R::RULE_MIN, r.min);
                window(c, r.window);
            }
        }
    }
}

fn names<'a>(it: impl Iterator<Item = &'a str>) -> String {
    it.collect::<Vec<_>>().join(", ")
}

fn or_none(names: &[&str], sep: &str) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(sep)
    }
}
