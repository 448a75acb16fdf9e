//! A profile resampled as a function z(η) on a uniform grid, for the
//! contact search: cubic Hermite in (z, dz/dη) between nodes, the curvature
//! linear.

use super::{Profile, ProfileError, ProfileKind};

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
}
