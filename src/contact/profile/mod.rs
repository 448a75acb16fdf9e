//! Wheel and rail profiles: the [`Profile`] type, the readers of measured
//! files, the generated standard profiles and the smooth resampled curve.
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
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`Profile`], [`ProfilePoint`], [`ProfileKind`], [`ProfileError`]; the local fits of bare points |
//! | `read.rs` | [`read_profile`], [`parse_profile`]: SIMPACK, MiniProf and CSV files, orientation and datum |
//! | `curve.rs` | [`ProfileCurve`]: the profile resampled as z(η) for the contact search |
//! | [`s1002`], [`rail60e1`] | the standard profiles generated from their definitions |
//! | `builtin.rs` | [`resolve_profile`]: a file or a built-in profile's name |
//!
//! Tangent angle and curvature of measured points come from a local
//! least-squares parabola over ± `half_window` of arc length (default 1 mm),
//! fitted in a frame aligned with the local chord (so steep flanks fit as
//! well as the tread); the point is moved onto the fitted parabola, which
//! smooths measurement noise. A larger window smooths more.

use std::fmt;

mod builtin;
mod curve;
pub mod rail60e1;
mod read;
pub mod s1002;

pub use builtin::resolve_profile;
pub use curve::{CurvePoint, ProfileCurve};
pub use read::{ReadOptions, parse_profile, read_profile};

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
        use crate::ranges::profile::{PROFILE_HALF_WINDOW, PROFILE_POINTS};
        if !PROFILE_HALF_WINDOW.contains(half_window) {
            let got = crate::ranges::shown(half_window * 1e3, "mm");
            return Err(ProfileError::new(
                name,
                None,
                format!(
                    "the fit's half_window: {}",
                    PROFILE_HALF_WINDOW.message(&got)
                ),
            ));
        }
        let pts = dedupe(points);
        if !PROFILE_POINTS.contains(pts.len() as f64) {
            return Err(ProfileError::new(
                name,
                None,
                format!(
                    "points (their number): {}",
                    PROFILE_POINTS.message(&pts.len().to_string())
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
