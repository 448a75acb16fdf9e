//! Wheel and rail profiles: readers, orientation, smooth resampling.
//!
//! A [`Profile`] is an ordered list of points in the **pair frame** of
//! [`super`] (η lateral, positive toward the field side; z positive down),
//! in metres, each with the tangent angle ψ = atan2(dz, dη) along the point
//! order and the curvature dψ/ds. Points run with increasing η.
//!
//! - Wheel: flange at η < 0, taping line at η = 0 with z = 0 there; z grows
//!   toward the rail, so the wheel radius at a point is `r0 + z`.
//! - Rail: gauge face at η < 0; the origin is the rail's reference point (the
//!   top of the head on its centre line, for an upright rail); inclination is
//!   applied later, as a rotation about that point.
//!
//! # Files
//!
//! | extension | format | convention read |
//! |---|---|---|
//! | `.prr`, `.prw` | SIMPACK profile | `header.type` 0 rail / 1 wheel; the `spline` block's own modifications are applied in SIMPACK's order (point.dist.min, shift.y/z, rotate, bound.y, bound.z, mirror.y, mirror.z, inversion, units.len.f); then y → η, z → z |
//! | `.ban`, `.whl` | MiniProf | header `Key=Value` lines up to `ColumnDef=X,Y`, then X Y points in mm (a leading `"` on a line is ignored); X positive toward the track centre, Y down (as the Manchester benchmark files): η = −X, z = Y |
//! | anything else | CSV / text | two columns lateral, vertical in mm, separated by commas, semicolons, tabs or spaces; a first line that is not numeric is a header; `#` starts a comment; already in the pair frame |
//!
//! After reading, the orientation is checked and corrected, with a note in
//! [`Profile::notes`]: a rail whose highest point is not inside the profile
//! has z flipped; a wheel whose flange tip (its lowest point) is not inside
//! has z flipped, and one whose flange is at η > 0 is mirrored. A wheel's
//! taping line is η = 0 when η = 0 lies on the tread (at least 20 mm from
//! the flange side end); otherwise it is placed 70 mm from the flange-side
//! end of the data (EN 13715: taping line 70 mm from the inner face). The
//! wheel is shifted vertically so that z = 0 at the taping line.
//!
//! Tangent angle and curvature of measured points come from a local
//! least-squares parabola over ± `half_window` of arc length (default 1 mm),
//! fitted in a frame aligned with the local chord (so steep flanks fit as
//! well as the tread); the point is moved onto the fitted parabola, which
//! smooths measurement noise. A larger window smooths more.

use std::fmt;
use std::path::Path;

/// Which body a profile belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ProfileKind {
    /// A wheel profile.
    Wheel,
    /// A rail profile.
    Rail,
}

impl fmt::Display for ProfileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            ProfileKind::Wheel => "wheel",
            ProfileKind::Rail => "rail",
        })
    }
}

/// A profile file that could not be read or used: file, line and what is wrong.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct ProfileError {
    /// The file (or profile name).
    pub file: String,
    /// The 1-based line, when the problem is on one line.
    pub line: Option<usize>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl fmt::Display for ProfileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.line {
            Some(l) => write!(f, "{}: line {}: {}", self.file, l, self.message),
            None => write!(f, "{}: {}", self.file, self.message),
        }
    }
}

impl ProfileError {
    fn new(file: &str, line: Option<usize>, message: impl Into<String>) -> Self {
        ProfileError {
            file: file.to_string(),
            line,
            message: message.into(),
        }
    }
}

/// One profile point with its local geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProfilePoint {
    /// η, m.
    pub lateral: f64,
    /// z (down), m.
    pub vertical: f64,
    /// ψ = atan2(dz, dη) along the point order, rad.
    pub tangent_angle: f64,
    /// dψ/ds along the point order, 1/m.
    pub curvature: f64,
}

/// A wheel or rail profile in the pair frame (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Profile {
    /// A name for messages and outputs (file name or `s1002`, `60e1`).
    pub name: String,
    /// Wheel or rail.
    pub kind: ProfileKind,
    /// The points, with increasing η.
    pub points: Vec<ProfilePoint>,
    /// Adjustments made when reading (orientation, datum).
    pub notes: Vec<String>,
}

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

impl Profile {
    /// A profile from points that already carry their tangent angle and
    /// curvature (the generated S1002 and 60E1); sorted to increasing η.
    pub fn from_oriented(name: &str, kind: ProfileKind, mut points: Vec<ProfilePoint>) -> Profile {
        if points.len() >= 2 && points[0].lateral > points[points.len() - 1].lateral {
            points = reverse_points(&points);
        }
        Profile {
            name: name.to_string(),
            kind,
            points,
            notes: Vec::new(),
        }
    }

    /// A profile from bare points (η, z) in metres, ordered along the curve;
    /// tangent and curvature from local fits (see the module docs).
    pub fn from_points(
        name: &str,
        kind: ProfileKind,
        points: &[[f64; 2]],
        half_window: f64,
    ) -> Result<Profile, ProfileError> {
        if !(1e-4..=1e-2).contains(&half_window) {
            return Err(ProfileError::new(
                name,
                None,
                format!(
                    "the fit half-window must be between 0.1 mm and 10 mm; got {} mm",
                    half_window * 1e3
                ),
            ));
        }
        let pts = dedupe(points);
        if pts.len() < 5 {
            return Err(ProfileError::new(
                name,
                None,
                format!(
                    "a profile needs at least 5 distinct points; got {}",
                    pts.len()
                ),
            ));
        }
        let fitted = local_fits(&pts, half_window);
        Ok(Profile::from_oriented(name, kind, fitted))
    }

    /// The profile rotated about its origin by `angle` (rad), with the pair
    /// frame's sense: `(η, z) → (η cos θ − z sin θ, η sin θ + z cos θ)`
    /// (positive turns the field side down). A rail inclined toward the
    /// track centre by α is `rotated(−α)`.
    pub fn rotated(&self, angle: f64) -> Profile {
        let (s, c) = angle.sin_cos();
        let points = self
            .points
            .iter()
            .map(|p| ProfilePoint {
                lateral: p.lateral * c - p.vertical * s,
                vertical: p.lateral * s + p.vertical * c,
                tangent_angle: p.tangent_angle + angle,
                curvature: p.curvature,
            })
            .collect();
        let mut out = Profile::from_oriented(&self.name, self.kind, points);
        out.notes = self.notes.clone();
        out
    }

    /// The profile mirrored about η = 0.
    pub fn mirrored(&self) -> Profile {
        let mirrored: Vec<ProfilePoint> = self
            .points
            .iter()
            .rev()
            .map(|p| ProfilePoint {
                lateral: -p.lateral,
                vertical: p.vertical,
                tangent_angle: -p.tangent_angle,
                curvature: p.curvature,
            })
            .collect();
        let mut out = Profile::from_oriented(&self.name, self.kind, mirrored);
        out.notes = self.notes.clone();
        out
    }

    /// The profile moved by (dη, dz).
    pub fn translated(&self, d_lateral: f64, d_vertical: f64) -> Profile {
        let mut out = self.clone();
        for p in &mut out.points {
            p.lateral += d_lateral;
            p.vertical += d_vertical;
        }
        out
    }

    /// (min η, max η), m.
    pub fn lateral_range(&self) -> (f64, f64) {
        let lo = self
            .points
            .iter()
            .map(|p| p.lateral)
            .fold(f64::INFINITY, f64::min);
        let hi = self
            .points
            .iter()
            .map(|p| p.lateral)
            .fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }

    /// The bare (η, z) points, m.
    pub fn xy(&self) -> Vec<[f64; 2]> {
        self.points
            .iter()
            .map(|p| [p.lateral, p.vertical])
            .collect()
    }
}

fn reverse_points(points: &[ProfilePoint]) -> Vec<ProfilePoint> {
    // Reversing the order turns the tangent by π and flips dψ/ds.
    points
        .iter()
        .rev()
        .map(|p| ProfilePoint {
            lateral: p.lateral,
            vertical: p.vertical,
            tangent_angle: wrap_angle(p.tangent_angle + std::f64::consts::PI),
            curvature: -p.curvature,
        })
        .collect()
}

fn wrap_angle(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut x = a % two_pi;
    if x > std::f64::consts::PI {
        x -= two_pi;
    } else if x <= -std::f64::consts::PI {
        x += two_pi;
    }
    x
}

/// Drops repeated points (closer than 0.1 µm to the previous one).
fn dedupe(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for p in points {
        if let Some(q) = out.last() {
            if (p[0] - q[0]).hypot(p[1] - q[1]) < 1e-7 {
                continue;
            }
        }
        out.push(*p);
    }
    out
}

/// Local parabola fits in the chord frame over ± `half_window` of arc length.
fn local_fits(pts: &[[f64; 2]], half_window: f64) -> Vec<ProfilePoint> {
    let n = pts.len();
    let mut s = vec![0.0; n];
    for i in 1..n {
        s[i] = s[i - 1] + (pts[i][0] - pts[i - 1][0]).hypot(pts[i][1] - pts[i - 1][1]);
    }
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut lo = i;
        while lo > 0 && (s[i] - s[lo - 1] <= half_window || i - (lo - 1) <= 2) {
            lo -= 1;
        }
        let mut hi = i;
        while hi + 1 < n && (s[hi + 1] - s[i] <= half_window || hi + 1 - i <= 2) {
            hi += 1;
        }
        let (chord_e, chord_z) = (pts[hi][0] - pts[lo][0], pts[hi][1] - pts[lo][1]);
        let beta = chord_z.atan2(chord_e);
        let (sb, cb) = beta.sin_cos();
        // Normal equations for v = c0 + c1 u + c2 u².
        let mut m = [[0.0f64; 3]; 3];
        let mut r = [0.0f64; 3];
        for p in &pts[lo..=hi] {
            let de = p[0] - pts[i][0];
            let dz = p[1] - pts[i][1];
            let u = de * cb + dz * sb;
            let v = -de * sb + dz * cb;
            let basis = [1.0, u, u * u];
            for a in 0..3 {
                r[a] += basis[a] * v;
                for b in 0..3 {
                    m[a][b] += basis[a] * basis[b];
                }
            }
        }
        let c = solve3(m, r).unwrap_or([0.0, 0.0, 0.0]);
        let slope = c[1];
        let psi = beta + slope.atan();
        let kappa = 2.0 * c[2] / (1.0 + slope * slope).powf(1.5);
        out.push(ProfilePoint {
            lateral: pts[i][0] - c[0] * sb,
            vertical: pts[i][1] + c[0] * cb,
            tangent_angle: wrap_angle(psi),
            curvature: kappa,
        });
    }
    out
}

/// Solves a 3×3 system by Gaussian elimination with partial pivoting.
fn solve3(mut m: [[f64; 3]; 3], mut r: [f64; 3]) -> Option<[f64; 3]> {
    for col in 0..3 {
        let piv = (col..3).max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))?;
        if m[piv][col].abs() < 1e-300 {
            return None;
        }
        m.swap(col, piv);
        r.swap(col, piv);
        for row in col + 1..3 {
            let f = m[row][col] / m[col][col];
            let pivot_row = m[col];
            for (k, v) in m[row].iter_mut().enumerate().skip(col) {
                *v -= f * pivot_row[k];
            }
            r[row] -= f * r[col];
        }
    }
    let mut x = [0.0; 3];
    for row in (0..3).rev() {
        let mut acc = r[row];
        for k in row + 1..3 {
            acc -= m[row][k] * x[k];
        }
        x[row] = acc / m[row][row];
    }
    if x.iter().all(|v| v.is_finite()) {
        Some(x)
    } else {
        None
    }
}

// ---------------------------------------------------------------- readers

/// Points read from a file, before orientation: mm, with the kind the file declares.
struct RawProfile {
    points_mm: Vec<[f64; 2]>,
    declared: Option<ProfileKind>,
}

/// A profile argument: an existing file of `kind`, or the name of a
/// built-in profile (`s1002` for wheels; `60e1` or `uic60` for rails).
pub fn resolve_profile(arg: &str, kind: ProfileKind) -> Result<Profile, ProfileError> {
    let path = Path::new(arg);
    if path.is_file() {
        return read_profile(path, kind, &ReadOptions::default());
    }
    match (kind, arg.to_ascii_lowercase().as_str()) {
        (ProfileKind::Wheel, crate::embedded::DEFAULT_WHEEL_PROFILE) => Ok(super::s1002::profile()),
        (ProfileKind::Rail, crate::embedded::DEFAULT_RAIL_PROFILE | "uic60") => {
            Ok(super::rail60e1::profile())
        }
        (ProfileKind::Wheel, _) => Err(ProfileError::new(
            arg,
            None,
            "no such file, and not a built-in wheel profile (built-in: s1002)",
        )),
        (ProfileKind::Rail, _) => Err(ProfileError::new(
            arg,
            None,
            "no such file, and not a built-in rail profile (built-in: 60e1)",
        )),
    }
}

/// Reads a profile file of `kind` (format from the extension, see the module
/// docs), orients it and fits its local geometry.
pub fn read_profile(
    path: &Path,
    kind: ProfileKind,
    options: &ReadOptions,
) -> Result<Profile, ProfileError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ProfileError::new(&file, None, format!("cannot read: {e}")))?;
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

fn parse_simpack(text: &str, origin: &str) -> Result<RawProfile, ProfileError> {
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
    let mut pts: Vec<[f64; 2]> = Vec::new();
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
                Sec::Spline => {
                    let numeric = [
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
                    if numeric.contains(&key.as_str()) {
                        let v: f64 = value.parse().map_err(|_| {
                            ProfileError::new(
                                origin,
                                Some(line_no),
                                format!("`{key} = {value}`: expected a number"),
                            )
                        })?;
                        opts.push((key, v, line_no));
                    }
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
                Ok(v) if v.len() >= 2 && v[0].is_finite() && v[1].is_finite() => {
                    pts.push([v[0], v[1]])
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
    let get = |k: &str| opts.iter().rev().find(|o| o.0 == k).map(|o| o.1);
    // SIMPACK's processing order.
    if let Some(d) = get("point.dist.min") {
        if d > 1e-12 {
            let mut kept: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
            for p in &pts {
                if kept.last().is_none_or(|q| (p[0] - q[0]).abs() > d) {
                    kept.push(*p);
                }
            }
            pts = kept;
        }
    }
    let (sy, sz) = (get("shift.y").unwrap_or(0.0), get("shift.z").unwrap_or(0.0));
    for p in &mut pts {
        p[0] += sy;
        p[1] += sz;
    }
    if let Some(rot) = get("rotate") {
        let ang = rot / get("units.ang.f").unwrap_or(1.0);
        let (s, c) = ang.sin_cos();
        for p in &mut pts {
            *p = [p[0] * c - p[1] * s, p[0] * s + p[1] * c];
        }
    }
    if let (Some(lo), Some(hi)) = (get("bound.y.min"), get("bound.y.max")) {
        if lo < hi {
            pts.retain(|p| p[0] >= lo && p[0] <= hi);
        }
    }
    if let (Some(lo), Some(hi)) = (get("bound.z.min"), get("bound.z.max")) {
        if lo < hi {
            for p in &mut pts {
                p[1] = p[1].clamp(lo, hi);
            }
        }
    }
    if get("mirror.y") == Some(1.0) {
        for p in &mut pts {
            p[0] = -p[0];
        }
    }
    if get("mirror.z") == Some(1.0) {
        for p in &mut pts {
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
        for p in &mut pts {
            p[0] *= 1e3 / f;
            p[1] *= 1e3 / f;
        }
    }
    Ok(RawProfile {
        points_mm: pts,
        declared,
    })
}

fn parse_miniprof(text: &str, origin: &str) -> Result<RawProfile, ProfileError> {
    let mut in_data = false;
    let mut saw_columns = false;
    let mut pts = Vec::new();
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
            Ok(v) if v.len() == 2 && v[0].is_finite() && v[1].is_finite() => pts.push([v[0], v[1]]),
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
        declared: None,
    })
}

fn parse_csv(text: &str, origin: &str) -> Result<RawProfile, ProfileError> {
    let mut pts = Vec::new();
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
            Ok(v) if v.len() == 2 && v[0].is_finite() && v[1].is_finite() => pts.push([v[0], v[1]]),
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
        declared: None,
    })
}

/// Orientation and datum checks (see the module docs). Points in m.
fn orient(
    pts: &mut [[f64; 2]],
    kind: ProfileKind,
    origin: &str,
    notes: &mut Vec<String>,
) -> Result<(), ProfileError> {
    let n = pts.len();
    if n < 5 {
        return Err(ProfileError::new(
            origin,
            None,
            format!("a profile needs at least 5 points; got {n}"),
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

// ------------------------------------------------------- resampled curve

/// The local geometry of a profile at one lateral position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// z (down), m.
    pub z: f64,
    /// dz/dη.
    pub slope: f64,
    /// Graph curvature `z'' / (1 + z'²)^1.5`, 1/m: positive where the
    /// profile bends toward +z (a convex rail head, a concave wheel).
    pub curvature: f64,
}

/// A profile resampled as a function z(η) on a uniform grid: the surface a
/// mating body meets from outside (the top envelope of a rail, the bottom
/// envelope of a wheel, where the profile folds back). Between nodes, z is
/// cubic Hermite in (z, dz/dη) and the curvature linear.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileCurve {
    /// Wheel or rail.
    pub kind: ProfileKind,
    eta0: f64,
    h: f64,
    z: Vec<f64>,
    dz: Vec<f64>,
    kappa: Vec<f64>,
}

impl ProfileCurve {
    /// Resamples `profile` at spacing `spacing` (m; allowed 1 µm to 1 mm).
    pub fn new(profile: &Profile, spacing: f64) -> Result<ProfileCurve, ProfileError> {
        if !(1e-6..=1e-3).contains(&spacing) {
            return Err(ProfileError::new(
                &profile.name,
                None,
                format!(
                    "the resampling spacing must be between 0.001 mm and 1 mm; got {} mm",
                    spacing * 1e3
                ),
            ));
        }
        let (lo, hi) = profile.lateral_range();
        if hi - lo <= 10.0 * spacing || hi.is_nan() || lo.is_nan() {
            return Err(ProfileError::new(
                &profile.name,
                None,
                "the profile has no lateral extent",
            ));
        }
        let eta0 = (lo / spacing).ceil() * spacing;
        let n = ((hi - eta0) / spacing).floor() as usize + 1;
        let mut z = vec![f64::NAN; n];
        let mut dz = vec![f64::NAN; n];
        let mut kappa = vec![f64::NAN; n];
        let keep_lower_z = profile.kind == ProfileKind::Rail;
        for w in profile.points.windows(2) {
            let (p, q) = (w[0], w[1]);
            let d = q.lateral - p.lateral;
            if d.abs() < 1e-12 {
                continue;
            }
            let (e_lo, e_hi) = if d > 0.0 {
                (p.lateral, q.lateral)
            } else {
                (q.lateral, p.lateral)
            };
            let k_lo = ((e_lo - eta0) / spacing).ceil().max(0.0) as usize;
            let k_hi = (((e_hi - eta0) / spacing).floor() as isize).min(n as isize - 1);
            if k_hi < k_lo as isize {
                continue;
            }
            let sp = p.tangent_angle.tan();
            let sq = q.tangent_angle.tan();
            let steep = sp.abs() > 20.0 || sq.abs() > 20.0 || !sp.is_finite() || !sq.is_finite();
            let sign = d.signum();
            for k in k_lo..=(k_hi as usize) {
                let eta = eta0 + k as f64 * spacing;
                let t = ((eta - p.lateral) / d).clamp(0.0, 1.0);
                let (zv, sv) = if steep {
                    let s = (q.vertical - p.vertical) / d;
                    (p.vertical + t * (q.vertical - p.vertical), s)
                } else {
                    hermite(p.vertical, sp, q.vertical, sq, d, t)
                };
                let kv = sign * (p.curvature + t * (q.curvature - p.curvature));
                let better = z[k].is_nan() || if keep_lower_z { zv < z[k] } else { zv > z[k] };
                if better {
                    z[k] = zv;
                    dz[k] = sv;
                    kappa[k] = kv;
                }
            }
        }
        Ok(ProfileCurve {
            kind: profile.kind,
            eta0,
            h: spacing,
            z,
            dz,
            kappa,
        })
    }

    /// The grid spacing, m.
    pub fn spacing(&self) -> f64 {
        self.h
    }

    /// Number of grid nodes.
    pub fn len(&self) -> usize {
        self.z.len()
    }

    /// Whether the curve has no nodes.
    pub fn is_empty(&self) -> bool {
        self.z.is_empty()
    }

    /// η of node `k`, m.
    pub fn node_lateral(&self, k: usize) -> f64 {
        self.eta0 + k as f64 * self.h
    }

    /// The geometry at node `k` (None where there is no surface).
    pub fn node(&self, k: usize) -> Option<CurvePoint> {
        let z = *self.z.get(k)?;
        if z.is_nan() {
            return None;
        }
        Some(CurvePoint {
            z,
            slope: self.dz[k],
            curvature: self.kappa[k],
        })
    }

    /// z at node `k` (NaN where there is no surface).
    #[inline]
    pub fn node_z(&self, k: usize) -> f64 {
        self.z[k]
    }

    /// The lateral range covered, m.
    pub fn lateral_range(&self) -> (f64, f64) {
        (self.eta0, self.eta0 + (self.z.len() - 1) as f64 * self.h)
    }

    /// The geometry at η (None outside the curve or where there is no surface).
    #[inline]
    pub fn at(&self, eta: f64) -> Option<CurvePoint> {
        let x = (eta - self.eta0) / self.h;
        if x.is_nan() || x < 0.0 {
            return None;
        }
        let k = x as usize;
        if k + 1 >= self.z.len() {
            if k + 1 == self.z.len() && x - k as f64 == 0.0 {
                return self.node(k);
            }
            return None;
        }
        let t = x - k as f64;
        let (z0, z1) = (self.z[k], self.z[k + 1]);
        if z0.is_nan() || z1.is_nan() {
            return None;
        }
        let (z, slope) = hermite(z0, self.dz[k], z1, self.dz[k + 1], self.h, t);
        Some(CurvePoint {
            z,
            slope,
            curvature: self.kappa[k] + t * (self.kappa[k + 1] - self.kappa[k]),
        })
    }

    /// z at η only (NaN outside).
    #[inline]
    pub fn z_at(&self, eta: f64) -> f64 {
        let x = (eta - self.eta0) / self.h;
        if x.is_nan() || x < 0.0 {
            return f64::NAN;
        }
        let k = x as usize;
        if k + 1 >= self.z.len() {
            return f64::NAN;
        }
        let t = x - k as f64;
        hermite(
            self.z[k],
            self.dz[k],
            self.z[k + 1],
            self.dz[k + 1],
            self.h,
            t,
        )
        .0
    }
}

/// Cubic Hermite on [0, 1] over a step `d`: value and derivative (per unit of the step's variable).
#[inline]
fn hermite(z0: f64, s0: f64, z1: f64, s1: f64, d: f64, t: f64) -> (f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    let h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
    let h10 = t3 - 2.0 * t2 + t;
    let h01 = -2.0 * t3 + 3.0 * t2;
    let h11 = t3 - t2;
    let z = h00 * z0 + h10 * d * s0 + h01 * z1 + h11 * d * s1;
    let dh00 = 6.0 * t2 - 6.0 * t;
    let dh10 = 3.0 * t2 - 4.0 * t + 1.0;
    let dh01 = -6.0 * t2 + 6.0 * t;
    let dh11 = 3.0 * t2 - 2.0 * t;
    let dz = (dh00 * z0 + dh01 * z1) / d + dh10 * s0 + dh11 * s1;
    (z, dz)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A circle arc sampled as bare points: the local fits recover its
    /// curvature and tangent; the resampled curve its height.
    #[test]
    fn local_fit_recovers_a_circle() {
        let r = 0.3;
        let pts: Vec<[f64; 2]> = (0..=200)
            .map(|i| {
                let e = -0.03 + 0.06 * i as f64 / 200.0;
                [e, r - (r * r - e * e).sqrt()]
            })
            .collect();
        let p = Profile::from_points("arc", ProfileKind::Rail, &pts, 1e-3).unwrap();
        for q in &p.points[5..195] {
            assert!((q.curvature - 1.0 / r).abs() < 1e-3 / r, "{}", q.curvature);
            let slope = q.lateral / (r * r - q.lateral * q.lateral).sqrt();
            assert!((q.tangent_angle - slope.atan()).abs() < 1e-6);
        }
        let c = ProfileCurve::new(&p, 2e-5).unwrap();
        for e in [-0.02, -0.0031, 0.0, 0.011, 0.025] {
            let g = c.at(e).unwrap();
            assert!((g.z - (r - (r * r - e * e).sqrt())).abs() < 1e-9, "{e}");
            assert!((g.curvature - 1.0 / r).abs() < 1e-3 / r);
        }
        // Reversed input order gives the same profile.
        let rev: Vec<[f64; 2]> = pts.iter().rev().copied().collect();
        let q = Profile::from_points("arc", ProfileKind::Rail, &rev, 1e-3).unwrap();
        assert!((q.points[50].curvature - p.points[50].curvature).abs() < 1e-9);
        assert!((q.points[50].tangent_angle - p.points[50].tangent_angle).abs() < 1e-9);
    }

    /// Rotation and mirroring keep curvature and turn tangents as they must.
    #[test]
    fn rotate_and_mirror() {
        let pts: Vec<[f64; 2]> = (0..=100)
            .map(|i| {
                let e = -0.01 + 0.02 * i as f64 / 100.0;
                [e, 0.05 - (0.05f64 * 0.05 - e * e).sqrt()]
            })
            .collect();
        let p = Profile::from_points("arc", ProfileKind::Rail, &pts, 1e-3).unwrap();
        let r = p.rotated(-0.025);
        // The top of the rotated arc moves to the field side (η > 0).
        let top = r
            .points
            .iter()
            .min_by(|a, b| a.vertical.total_cmp(&b.vertical))
            .unwrap();
        assert!(top.lateral > 0.0);
        // (the points are 0.2 mm apart)
        assert!((top.lateral - 0.05 * 0.025f64.sin()).abs() < 1.01e-4);
        let m = p.mirrored();
        assert!((m.points[10].curvature - p.points[90].curvature).abs() < 1e-12);
        assert!((m.points[10].tangent_angle + p.points[90].tangent_angle).abs() < 1e-12);
    }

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
