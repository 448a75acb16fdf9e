//! Readers of measured profiles (SIMPACK, MiniProf, CSV) and the
//! orientation and datum checks every file goes through.
//!
//! A file's points are read in its own frame and unit, brought into the pair
//! frame of [`crate::contact`] (η toward the field side, z down, m),
//! oriented, and fitted by [`Profile::from_points`].
//!
//! # Files
//!
//! | extension | format | convention read |
//! |---|---|---|
//! | `.prr`, `.prw` | SIMPACK profile | `header.type` 0 rail / 1 wheel; the `spline` block's own modifications are applied in SIMPACK's order (point.dist.min, shift.y/z, rotate, bound.y, bound.z, mirror.y, mirror.z, inversion, units.len.f); then y → η, z → z |
//! | `.ban`, `.whl` | MiniProf | header `Key=Value` lines up to `ColumnDef=X,Y`, then X Y points in mm (a leading `"` on a line is ignored); X positive toward the track centre, Y down (as the Manchester benchmark files): η = −X, z = Y |
//! | anything else | CSV / text | two columns lateral, vertical in mm, separated by commas, semicolons, tabs or spaces; a first line that is not numeric is a header; `#` starts a comment; already in the pair frame |
//!
//! The points as read are checked against their documented ranges
//! ([`crate::ranges::profile`]: each coordinate −500 to 500 mm and a
//! finite number, at most 20 mm from the point before, 5 to 20000 points
//! of which 5 distinct), the error naming the file, the line, the point
//! and the coordinate; `NaN` or `inf` is never taken for a CSV header.
//!
//! After reading, the orientation is checked and corrected, with a note in
//! [`Profile::notes`]: a rail whose highest point is not inside the profile
//! has z flipped; a wheel whose flange tip (its lowest point) is not inside
//! has z flipped, and one whose flange is at η > 0 is mirrored. A wheel's
//! taping line is η = 0 when η = 0 lies on the tread (at least 20 mm from
//! the flange side end); otherwise it is placed 70 mm from the flange-side
//! end of the data (EN 13715: taping line 70 mm from the inner face). The
//! wheel is shifted vertically so that z = 0 at the taping line.

use super::{Profile, ProfileError, ProfileKind};
use crate::ranges::profile::{PROFILE_COORDINATE, PROFILE_POINTS, PROFILE_STEP};
use std::path::Path;

/// Options for reading measured profiles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReadOptions {
    /// Half-width of the local fit window, m; allowed 0.1 mm to 10 mm.
    pub half_window: f64,
    /// Mirror the lateral axis after reading (for files written with η to
    /// the gauge side, which cannot be told from a symmetric rail's shape).
    pub mirror_lateral: bool,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            half_window: 1e-3,
            mirror_lateral: false,
        }
    }
}

/// Points read from a file, before orientation: mm, each with its 1-based
/// line, and the kind the file declares.
struct RawProfile {
    points_mm: Vec<[f64; 2]>,
    lines: Vec<usize>,
    declared: Option<ProfileKind>,
}

/// Reads a profile file of `kind` (format from the extension, see the module
/// docs), orients it and fits its local geometry.
pub fn read_profile(
    path: &Path,
    kind: ProfileKind,
    options: &ReadOptions,
) -> Result<Profile, ProfileError> {
    let file = path.display().to_string();
    let text = crate::fsio::read_input(path)
        .map_err(|e| ProfileError::new(&file, None, format!("cannot read: {}", e.error)))?;
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    parse_profile(&text, &file, &ext, kind, options)
}

/// Parses profile text of the format named by `extension` (`prr`, `prw`,
/// `ban`, `whl`, anything else: CSV). `origin` names the file in messages.
pub fn parse_profile(
    text: &str,
    origin: &str,
    extension: &str,
    kind: ProfileKind,
    options: &ReadOptions,
) -> Result<Profile, ProfileError> {
    let raw = match extension {
        "prr" | "prw" => parse_simpack(text, origin)?,
        "ban" | "whl" => {
            let mut r = parse_miniprof(text, origin)?;
            r.declared = Some(if extension == "ban" {
                ProfileKind::Rail
            } else {
                ProfileKind::Wheel
            });
            // MiniProf X points to the track centre: η = −X.
            for p in &mut r.points_mm {
                p[0] = -p[0];
            }
            r
        }
        _ => parse_csv(text, origin)?,
    };
    if let Some(d) = raw.declared {
        if d != kind {
            return Err(ProfileError::new(
                origin,
                None,
                format!("the file is a {d} profile, but a {kind} profile is expected here"),
            ));
        }
    }
    check_points(&raw, origin)?;
    let mut pts: Vec<[f64; 2]> = raw
        .points_mm
        .iter()
        .map(|p| [p[0] * 1e-3, p[1] * 1e-3])
        .collect();
    if options.mirror_lateral {
        for p in &mut pts {
            p[0] = -p[0];
        }
    }
    let mut notes = Vec::new();
    orient(&mut pts, kind, origin, &mut notes)?;
    let mut profile = Profile::from_points(origin, kind, &pts, options.half_window)?;
    profile.notes = notes;
    Ok(profile)
}

/// What a SIMPACK file holds before its `spline` options are applied.
struct SimpackSections {
    /// The kind `header.type` declares.
    declared: Option<ProfileKind>,
    /// `(key, value, line)` of each numeric `spline` option, in file order.
    options: Vec<(String, f64, usize)>,
    /// The `point` block's (y, z), in the file's length unit, with their lines.
    points: Vec<([f64; 2], usize)>,
}

/// The numeric `spline` options that are read (others are ignored).
const SPLINE_OPTIONS: [&str; 13] = [
    "point.dist.min",
    "shift.y",
    "shift.z",
    "rotate",
    "bound.y.min",
    "bound.y.max",
    "bound.z.min",
    "bound.z.max",
    "mirror.y",
    "mirror.z",
    "inversion",
    "units.len.f",
    "units.ang.f",
];

/// A SIMPACK profile: its sections, then the `spline` block's options
/// applied to the points in SIMPACK's order.
fn parse_simpack(text: &str, origin: &str) -> Result<RawProfile, ProfileError> {
    let sections = read_simpack_sections(text, origin)?;
    let points = apply_spline_options(sections.points, &sections.options, origin)?;
    Ok(RawProfile {
        points_mm: points.iter().map(|p| p.0).collect(),
        lines: points.iter().map(|p| p.1).collect(),
        declared: sections.declared,
    })
}

/// Reads the `header`, `spline` and `point` sections of a SIMPACK file.
fn read_simpack_sections(text: &str, origin: &str) -> Result<SimpackSections, ProfileError> {
    #[derive(PartialEq)]
    enum Sec {
        None,
        Header,
        Spline,
        Point,
    }
    let mut sec = Sec::None;
    let mut declared = None;
    let mut opts: Vec<(String, f64, usize)> = Vec::new();
    let mut pts: Vec<([f64; 2], usize)> = Vec::new();
    let mut saw_points = false;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.split('!').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        if let Some(name) = line.strip_suffix(".begin") {
            sec = match name.trim() {
                "header" => Sec::Header,
                "spline" => Sec::Spline,
                "point" => {
                    saw_points = true;
                    Sec::Point
                }
                other => {
                    return Err(ProfileError::new(
                        origin,
                        Some(line_no),
                        format!("unknown SIMPACK section `{other}` (known: header, spline, point)"),
                    ));
                }
            };
            continue;
        }
        if let Some(name) = line.strip_suffix(".end") {
            sec = match name.trim() {
                "point" => Sec::Spline,
                _ => Sec::None,
            };
            continue;
        }
        if let Some((key, value)) = line.split_once('=') {
            let key = key.trim().to_string();
            let value = value.trim();
            match sec {
                Sec::Header if key == "type" => {
                    declared = match value.parse::<i64>() {
                        Ok(0) => Some(ProfileKind::Rail),
                        Ok(1) => Some(ProfileKind::Wheel),
                        _ => {
                            return Err(ProfileError::new(
                                origin,
                                Some(line_no),
                                format!("header `type = {value}`: allowed 0 (rail) or 1 (wheel)"),
                            ));
                        }
                    }
                }
                Sec::Spline if SPLINE_OPTIONS.contains(&key.as_str()) => {
                    let v: f64 = value.parse().map_err(|_| {
                        ProfileError::new(
                            origin,
                            Some(line_no),
                            format!("`{key} = {value}`: expected a number"),
                        )
                    })?;
                    opts.push((key, v, line_no));
                }
                _ => {}
            }
            continue;
        }
        if sec == Sec::Point {
            let nums: Vec<&str> = line.split_whitespace().collect();
            let parsed: Result<Vec<f64>, _> =
                nums.iter().take(3).map(|t| t.parse::<f64>()).collect();
            match parsed {
                Ok(v) if v.len() >= 2 => {
                    finite(&v, pts.len(), origin, line_no)?;
                    too_many(pts.len(), origin, line_no)?;
                    pts.push(([v[0], v[1]], line_no))
                }
                _ => {
                    return Err(ProfileError::new(
                        origin,
                        Some(line_no),
                        format!(
                            "cannot read a point from `{line}`: expected `y z [weight]` numbers"
                        ),
                    ));
                }
            }
        }
    }
    if !saw_points {
        return Err(ProfileError::new(
            origin,
            None,
            "no `point.begin` section: not a SIMPACK profile",
        ));
    }
    Ok(SimpackSections {
        declared,
        options: opts,
        points: pts,
    })
}

/// Applies the `spline` options to the points in SIMPACK's processing order
/// (see the module docs); the result is in mm.
fn apply_spline_options(
    mut pts: Vec<([f64; 2], usize)>,
    opts: &[(String, f64, usize)],
    origin: &str,
) -> Result<Vec<([f64; 2], usize)>, ProfileError> {
    let get = |k: &str| opts.iter().rev().find(|o| o.0 == k).map(|o| o.1);
    // SIMPACK's processing order.
    if let Some(d) = get("point.dist.min") {
        if d > 1e-12 {
            let mut kept: Vec<([f64; 2], usize)> = Vec::with_capacity(pts.len());
            for p in &pts {
                if kept.last().is_none_or(|q| (p.0[0] - q.0[0]).abs() > d) {
                    kept.push(*p);
                }
            }
            pts = kept;
        }
    }
    let (sy, sz) = (get("shift.y").unwrap_or(0.0), get("shift.z").unwrap_or(0.0));
    for (p, _) in &mut pts {
        p[0] += sy;
        p[1] += sz;
    }
    if let Some(rot) = get("rotate") {
        let ang = rot / get("units.ang.f").unwrap_or(1.0);
        let (s, c) = ang.sin_cos();
        for (p, _) in &mut pts {
            *p = [p[0] * c - p[1] * s, p[0] * s + p[1] * c];
        }
    }
    if let (Some(lo), Some(hi)) = (get("bound.y.min"), get("bound.y.max")) {
        if lo < hi {
            pts.retain(|(p, _)| p[0] >= lo && p[0] <= hi);
        }
    }
    if let (Some(lo), Some(hi)) = (get("bound.z.min"), get("bound.z.max")) {
        if lo < hi {
            for (p, _) in &mut pts {
                p[1] = p[1].clamp(lo, hi);
            }
        }
    }
    if get("mirror.y") == Some(1.0) {
        for (p, _) in &mut pts {
            p[0] = -p[0];
        }
    }
    if get("mirror.z") == Some(1.0) {
        for (p, _) in &mut pts {
            p[1] = -p[1];
        }
    }
    if get("inversion") == Some(1.0) {
        pts.reverse();
    }
    // Lengths: units.len.f = length[user]/length[m]; convert to mm.
    if let Some(f) = get("units.len.f") {
        if !(f.is_finite() && f > 0.0) {
            return Err(ProfileError::new(
                origin,
                None,
                format!("`units.len.f = {f}`: must be > 0"),
            ));
        }
        for (p, _) in &mut pts {
            p[0] *= 1e3 / f;
            p[1] *= 1e3 / f;
        }
    }
    Ok(pts)
}

fn parse_miniprof(text: &str, origin: &str) -> Result<RawProfile, ProfileError> {
    let mut in_data = false;
    let mut saw_columns = false;
    let (mut pts, mut lines) = (Vec::new(), Vec::new());
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.trim().trim_start_matches('"').trim();
        if line.is_empty() {
            continue;
        }
        if !in_data {
            if let Some(v) = line.strip_prefix("ColumnDef=") {
                let cols: Vec<String> = v
                    .split(',')
                    .map(|c| c.trim().to_ascii_uppercase())
                    .collect();
                if cols.len() < 2 || cols[0] != "X" || cols[1] != "Y" {
                    return Err(ProfileError::new(
                        origin,
                        Some(line_no),
                        format!("`ColumnDef={v}`: only X,Y columns first are supported"),
                    ));
                }
                saw_columns = true;
                in_data = true;
            }
            continue;
        }
        let nums: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
            .filter(|t| !t.is_empty())
            .collect();
        let parsed: Result<Vec<f64>, _> = nums.iter().take(2).map(|t| t.parse::<f64>()).collect();
        match parsed {
            Ok(v) if v.len() == 2 => {
                finite(&v, pts.len(), origin, line_no)?;
                too_many(pts.len(), origin, line_no)?;
                pts.push([v[0], v[1]]);
                lines.push(line_no);
            }
            _ => {
                return Err(ProfileError::new(
                    origin,
                    Some(line_no),
                    format!("cannot read a point from `{line}`: expected `X Y` in mm"),
                ));
            }
        }
    }
    if !saw_columns {
        return Err(ProfileError::new(
            origin,
            None,
            "no `ColumnDef=X,Y` line: not a MiniProf profile",
        ));
    }
    Ok(RawProfile {
        points_mm: pts,
        lines,
        declared: None,
    })
}

fn parse_csv(text: &str, origin: &str) -> Result<RawProfile, ProfileError> {
    let (mut pts, mut lines) = (Vec::new(), Vec::new());
    let mut first_data = true;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let toks: Vec<&str> = line
            .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
            .filter(|t| !t.is_empty())
            .collect();
        let parsed: Result<Vec<f64>, _> = toks.iter().take(2).map(|t| t.parse::<f64>()).collect();
        match parsed {
            // Not a header: `NaN` and `inf` read as numbers.
            Ok(v) if v.len() == 2 => {
                finite(&v, pts.len(), origin, line_no)?;
                too_many(pts.len(), origin, line_no)?;
                pts.push([v[0], v[1]]);
                lines.push(line_no);
            }
            _ if first_data => {} // a header line
            _ => {
                return Err(ProfileError::new(
                    origin,
                    Some(line_no),
                    format!(
                        "cannot read a point from `{line}`: expected two numbers, lateral and vertical in mm"
                    ),
                ));
            }
        }
        first_data = false;
    }
    Ok(RawProfile {
        points_mm: pts,
        lines,
        declared: None,
    })
}

/// A point's two numbers are finite (`NaN`, `inf` and `1e999` read as
/// numbers, but are none).
fn finite(v: &[f64], read: usize, origin: &str, line: usize) -> Result<(), ProfileError> {
    match v.iter().take(2).position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(ProfileError::new(
            origin,
            Some(line),
            format!(
                "point {} ({}): must be {}; got {}",
                read + 1,
                ["lateral", "vertical"][k],
                PROFILE_COORDINATE.text,
                crate::ranges::shown(v[k], "mm")
            ),
        )),
    }
}

/// Refuses a point beyond the most a profile may have, as it is read.
fn too_many(read: usize, origin: &str, line: usize) -> Result<(), ProfileError> {
    if (read as f64) < PROFILE_POINTS.max {
        Ok(())
    } else {
        Err(ProfileError::new(
            origin,
            Some(line),
            format!(
                "points (their number): must be {}; this is point {}",
                PROFILE_POINTS.text,
                read + 1
            ),
        ))
    }
}

/// The points as read (mm) within their ranges ([`crate::ranges::profile`]):
/// each coordinate, the distance from the point before, and the number of
/// distinct points; the error names the point, its line and the
/// coordinate.
fn check_points(raw: &RawProfile, origin: &str) -> Result<(), ProfileError> {
    let shown = |v: f64| crate::ranges::shown(v * 1e3, "mm");
    let mut distinct = usize::from(!raw.points_mm.is_empty());
    for (k, p) in raw.points_mm.iter().enumerate() {
        let line = raw.lines.get(k).copied();
        let m = [p[0] * 1e-3, p[1] * 1e-3];
        for (c, name) in ["lateral", "vertical"].iter().enumerate() {
            if !PROFILE_COORDINATE.contains(m[c]) {
                return Err(ProfileError::new(
                    origin,
                    line,
                    format!(
                        "point {} ({name}): {}",
                        k + 1,
                        PROFILE_COORDINATE.message(&shown(m[c]))
                    ),
                ));
            }
        }
        if k > 0 {
            let q = raw.points_mm[k - 1];
            let d = (p[0] - q[0]).hypot(p[1] - q[1]) * 1e-3;
            distinct += usize::from(d >= 1e-7);
            if !PROFILE_STEP.contains(d) {
                return Err(ProfileError::new(
                    origin,
                    line,
                    format!(
                        "point {} (distance from the point before): {}, in order along the profile",
                        k + 1,
                        PROFILE_STEP.message(&shown(d))
                    ),
                ));
            }
        }
    }
    if (distinct as f64) < PROFILE_POINTS.min {
        return Err(ProfileError::new(
            origin,
            None,
            format!(
                "points (their number): {}",
                PROFILE_POINTS.message(&format!("{distinct} distinct"))
            ),
        ));
    }
    Ok(())
}

/// Orientation and datum checks (see the module docs). Points in m.
fn orient(
    pts: &mut [[f64; 2]],
    kind: ProfileKind,
    origin: &str,
    notes: &mut Vec<String>,
) -> Result<(), ProfileError> {
    let n = pts.len();
    if (n as f64) < PROFILE_POINTS.min {
        return Err(ProfileError::new(
            origin,
            None,
            format!(
                "points (their number): {}",
                PROFILE_POINTS.message(&n.to_string())
            ),
        ));
    }
    if pts[0][0] > pts[n - 1][0] {
        pts.reverse();
    }
    let interior = |idx: usize, frac: f64| {
        let m = ((n as f64) * frac).ceil() as usize;
        idx >= m && idx + m < n
    };
    let argmin = |p: &[[f64; 2]]| {
        (0..p.len())
            .min_by(|&a, &b| p[a][1].total_cmp(&p[b][1]))
            .unwrap_or(0)
    };
    let argmax = |p: &[[f64; 2]]| {
        (0..p.len())
            .max_by(|&a, &b| p[a][1].total_cmp(&p[b][1]))
            .unwrap_or(0)
    };
    match kind {
        ProfileKind::Rail => {
            if !interior(argmin(pts), 0.1) {
                for p in pts.iter_mut() {
                    p[1] = -p[1];
                }
                notes.push("vertical axis flipped: the file's z points up".to_string());
                if !interior(argmin(pts), 0.1) {
                    return Err(ProfileError::new(
                        origin,
                        None,
                        "cannot find the top of the rail head: its highest point is at an end of the profile either way up",
                    ));
                }
            }
            let top = pts[argmin(pts)];
            if top[1].abs() > 5e-3 {
                for p in pts.iter_mut() {
                    p[1] -= top[1];
                }
                notes.push(format!(
                    "shifted vertically by {:.3} mm so the top of the head is at z = 0",
                    -top[1] * 1e3
                ));
            }
            let (lo, hi) = (pts[0][0], pts[n - 1][0]);
            if !(lo < 0.0 && hi > 0.0) {
                let mid = 0.5 * (lo + hi);
                for p in pts.iter_mut() {
                    p[0] -= mid;
                }
                notes.push(format!(
                    "shifted laterally by {:.3} mm to centre the head on η = 0",
                    -mid * 1e3
                ));
            }
        }
        ProfileKind::Wheel => {
            if !interior(argmax(pts), 0.03) {
                for p in pts.iter_mut() {
                    p[1] = -p[1];
                }
                notes.push("vertical axis flipped: the file's z points up".to_string());
                if !interior(argmax(pts), 0.03) {
                    return Err(ProfileError::new(
                        origin,
                        None,
                        "cannot find the flange: the wheel's lowest point is at an end of the profile either way up",
                    ));
                }
            }
            let tip = pts[argmax(pts)][0];
            let mid = 0.5 * (pts[0][0] + pts[n - 1][0]);
            if tip > mid {
                for p in pts.iter_mut() {
                    p[0] = -p[0];
                }
                pts.reverse();
                notes.push("mirrored laterally: the flange must be on the η < 0 side".to_string());
            }
            let flange_end = pts[0][0];
            let field_end = pts[pts.len() - 1][0];
            if !(flange_end < -0.020 && field_end > 0.0) {
                let shift = flange_end + 0.070;
                for p in pts.iter_mut() {
                    p[0] -= shift;
                }
                notes.push(format!(
                    "taping line placed 70 mm from the flange-side end (lateral shift {:.3} mm)",
                    -shift * 1e3
                ));
            }
            // z = 0 at the taping line (linear interpolation at η = 0).
            let z0 = (1..pts.len())
                .find(|&i| pts[i - 1][0] <= 0.0 && pts[i][0] >= 0.0)
                .map(|i| {
                    let (p, q) = (pts[i - 1], pts[i]);
                    if q[0] > p[0] {
                        p[1] + (q[1] - p[1]) * (0.0 - p[0]) / (q[0] - p[0])
                    } else {
                        p[1]
                    }
                })
                .ok_or_else(|| {
                    ProfileError::new(
                        origin,
                        None,
                        "the wheel profile does not cover its taping line",
                    )
                })?;
            for p in pts.iter_mut() {
                p[1] -= z0;
            }
            if z0.abs() > 0.5e-6 {
                notes.push(format!(
                    "shifted vertically by {:.4} mm so that z = 0 at the taping line",
                    -z0 * 1e3
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readers_report_file_and_line() {
        let opts = ReadOptions::default();
        let bad = "lateral,vertical\n0,0\n1,0.1\nx,y\n";
        let e = parse_profile(bad, "r.csv", "csv", ProfileKind::Rail, &opts).unwrap_err();
        assert_eq!(e.line, Some(4));
        assert!(e.to_string().starts_with("r.csv: line 4:"), "{e}");
        let e = parse_profile(
            "header.begin\n type = 0\nheader.end\n",
            "x.prr",
            "prr",
            ProfileKind::Rail,
            &opts,
        )
        .unwrap_err();
        assert!(e.message.contains("point.begin"), "{e}");
        let sp = "header.begin\n type = 1\nheader.end\nspline.begin\n point.begin\n 1 2\n 1 oops\n";
        let e = parse_profile(sp, "w.prr", "prr", ProfileKind::Wheel, &opts).unwrap_err();
        assert_eq!(e.line, Some(7), "{e}");
        let sp =
            "header.begin\n type = 0\nheader.end\nspline.begin\n point.begin\n 1 2\n point.end\n";
        let e = parse_profile(sp, "r.prw", "prw", ProfileKind::Wheel, &opts).unwrap_err();
        assert!(e.message.contains("rail profile"), "{e}");
        let e =
            parse_profile("Foo=1\n1 2\n", "r.ban", "ban", ProfileKind::Rail, &opts).unwrap_err();
        assert!(e.message.contains("ColumnDef"), "{e}");
    }

    /// A rail written with z up is turned over; a wheel with its flange on
    /// the field side is mirrored.
    #[test]
    fn orientation_is_fixed() {
        let opts = ReadOptions::default();
        let mut csv = String::from("y,z\n");
        for i in 0..=60 {
            let e = -30.0 + i as f64;
            csv.push_str(&format!(
                "{e},{}\n",
                -(300.0 - (300.0f64 * 300.0 - e * e).sqrt())
            ));
        }
        let p = parse_profile(&csv, "up.csv", "csv", ProfileKind::Rail, &opts).unwrap();
        assert!(p.notes.iter().any(|n| n.contains("flipped")));
        assert!(p.points[30].vertical.abs() < 1e-9 && p.points[0].vertical > 1e-3);
        // A crude wheel: flat tread and a flange hump at η = +50 mm (wrong side).
        let mut w = String::new();
        for i in 0..=130 {
            let e = -60.0 + i as f64;
            let z = if e > 40.0 {
                28.0 * (1.0 - ((e - 55.0) / 15.0).powi(2)).max(0.0)
            } else {
                0.0
            };
            w.push_str(&format!("{e} {z}\n"));
        }
        let p = parse_profile(&w, "w.txt", "txt", ProfileKind::Wheel, &opts).unwrap();
        assert!(
            p.notes.iter().any(|n| n.contains("mirrored")),
            "{:?}",
            p.notes
        );
        let tip = p
            .points
            .iter()
            .max_by(|a, b| a.vertical.total_cmp(&b.vertical))
            .unwrap();
        assert!(tip.lateral < -0.05);
    }
}
