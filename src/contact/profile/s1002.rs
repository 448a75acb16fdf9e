//! The S1002 wheel profile generated from its published piecewise definition
//! (UIC 510-2 Appendix, EN 13715 "profile S1002"): eight sections A–H of
//! polynomials, a straight flank and circle arcs, as a height F(S) in mm
//! below the taping line at lateral coordinate S (mm) from the taping line,
//! S < 0 toward the flange.
//!
//! ```text
//!     A  32.15796 ≤ S ≤ 60          F = 1.364323640 − 0.066666667 S            (field-side chamfer 1:15)
//!     B −26 ≤ S ≤ 32.15796          F = −Σ b_k S^k, k = 1…8 (tread)
//!     C −35 ≤ S ≤ −26               F = −Σ c_k S^k, k = 0…7 (tread to flange root)
//!     D −38.426669071 ≤ S ≤ −35     F = 16.446 − √(13² − (S + 26.210665)²)      (flange root, R13, concave)
//!     E −39.764473993 ≤ S ≤ −38.4…  F = −93.576667419 − 2.747477419 S          (flange flank, 70°)
//!     F −49.662510381 ≤ S ≤ −39.7…  F = 8.834924130 + √(20² − (S + 58.558326413)²)  (R20)
//!     G −62.764705882 ≤ S ≤ −49.6…  F = 16 + √(12² − (S + 55)²)                (flange tip, R12)
//!     H −70 ≤ S ≤ −62.764705882     F = 9.519259302 + √(20.5² − (S + 49.5)²)  (flange back, R20.5)
//! ```
//!
//! In the pair frame of [`crate::contact`] this is directly η = S, z = F (flange at
//! η < 0, z down toward the rail). The flange height is 28 mm (F at S = −55)
//! and the taping line lies 70 mm from the back of the flange (S = −70).
//! Tangent angle and curvature are the exact derivatives of F.

use super::{Profile, ProfileKind, ProfilePoint};

/// Section B (tread) polynomial: F = Σ B[k] S^k, k = 0…8 (signs included).
const B: [f64; 9] = [
    0.0,
    -3.358537058e-2,
    1.565681624e-3,
    -2.810427944e-5,
    5.844240864e-8,
    -1.562379023e-8,
    5.309217349e-15,
    -5.957839843e-12,
    2.646656573e-13,
];

/// Section C polynomial: F = Σ C[k] S^k, k = 0…7 (signs included).
const C: [f64; 8] = [
    -4.320221063e3,
    -1.038384026e3,
    -1.065501873e2,
    -6.051367875,
    -2.054332446e-1,
    -4.169739389e-3,
    -4.687195829e-5,
    -2.252755540e-7,
];

/// Section bounds, mm, from the flange back to the field side.
pub const BOUNDS: [f64; 9] = [
    -70.0,
    -62.764705882,
    -49.662510381,
    -39.764473993,
    -38.426669071,
    -35.0,
    -26.0,
    32.15796,
    60.0,
];

/// Distance from the back of the flange (inner face) to the taping line, m.
pub const TAPING_LINE_FROM_BACK: f64 = 0.070;

/// A circle section `F = c0 ± √(r² − (S + c1)²)`: `convex` is the `+` sign
/// (the arc bulges toward the rail).
struct Arc {
    c0: f64,
    r: f64,
    c1: f64,
    convex: bool,
}

const D: Arc = Arc {
    c0: 16.446,
    r: 13.0,
    c1: 26.210665,
    convex: false,
};
const F_ARC: Arc = Arc {
    c0: 8.834924130,
    r: 20.0,
    c1: 58.558326413,
    convex: true,
};
const G: Arc = Arc {
    c0: 16.0,
    r: 12.0,
    c1: 55.0,
    convex: true,
};
const H: Arc = Arc {
    c0: 9.519259302,
    r: 20.5,
    c1: 49.5,
    convex: true,
};

/// Height F (mm), tangent angle ψ = atan(dF/dS) (rad) and graph curvature
/// (1/mm) at S (mm), or None outside −70…60.
pub fn height(s: f64) -> Option<(f64, f64, f64)> {
    if !(BOUNDS[0]..=BOUNDS[8]).contains(&s) {
        return None;
    }
    let section = (0..8).find(|&i| s <= BOUNDS[i + 1]).unwrap_or(7);
    Some(match section {
        0 => arc(&H, s),
        1 => arc(&G, s),
        2 => arc(&F_ARC, s),
        3 => {
            let slope = -2.747477419;
            (-93.576667419 + slope * s, slope.atan(), 0.0)
        }
        4 => arc(&D, s),
        5 => poly(&C, s),
        6 => poly(&B, s),
        _ => {
            let slope = -0.066666667;
            (1.364323640 + slope * s, f64::atan(slope), 0.0)
        }
    })
}

fn arc(a: &Arc, s: f64) -> (f64, f64, f64) {
    let u = s + a.c1;
    let root = (a.r * a.r - u * u).max(0.0).sqrt();
    if a.convex {
        // F = c0 + root, dF/dS = −u/root: tangent (root, −u)/r.
        (a.c0 + root, (-u).atan2(root), -1.0 / a.r)
    } else {
        (a.c0 - root, u.atan2(root), 1.0 / a.r)
    }
}

fn poly(c: &[f64], s: f64) -> (f64, f64, f64) {
    let (mut f, mut d1, mut d2) = (0.0, 0.0, 0.0);
    for &ck in c.iter().rev() {
        d2 = d2 * s + 2.0 * d1;
        d1 = d1 * s + f;
        f = f * s + ck;
    }
    (f, d1.atan(), d2 / (1.0 + d1 * d1).powf(1.5))
}

/// The S1002 profile in the pair frame (m), sampled every `step_mm` of S
/// (plus every section boundary).
pub fn profile_sampled(step_mm: f64) -> Profile {
    let mut pts = Vec::new();
    for w in BOUNDS.windows(2) {
        let n = ((w[1] - w[0]) / step_mm).ceil().max(1.0) as usize;
        for i in 0..n {
            let s = w[0] + (w[1] - w[0]) * i as f64 / n as f64;
            pts.push(point(s));
        }
    }
    pts.push(point(BOUNDS[8]));
    Profile::from_oriented("s1002", ProfileKind::Wheel, pts)
}

/// The S1002 profile (sampled every 0.01 mm).
pub fn profile() -> Profile {
    profile_sampled(0.01)
}

fn point(s: f64) -> ProfilePoint {
    let (f, psi, k) = height(s).unwrap_or((f64::NAN, 0.0, 0.0));
    ProfilePoint {
        lateral: s * 1e-3,
        vertical: f * 1e-3,
        tangent_angle: psi,
        curvature: k * 1e3,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The published coefficients join: F continuous to 1 µm and the
    /// tangent to 1 mrad at every inner section boundary (a check on the
    /// transcription of all eight sections).
    #[test]
    fn sections_join_smoothly() {
        for &s in &BOUNDS[1..8] {
            let left = height(s - 1e-9).unwrap();
            let right = height(s + 1e-9).unwrap();
            assert!(
                (left.0 - right.0).abs() < 1e-3,
                "F jumps at S = {s}: {left:?} {right:?}"
            );
            assert!(
                (left.1 - right.1).abs() < 1e-3,
                "tangent jumps at S = {s}: {left:?} {right:?}"
            );
        }
    }

    /// Landmarks of the standard: F(0) = 0 at the taping line, 28 mm flange
    /// height at S = −55, the 70° flank, the 1:15 chamfer.
    #[test]
    fn landmarks() {
        assert_eq!(height(0.0).unwrap().0, 0.0);
        let tip = height(-55.0).unwrap();
        assert!((tip.0 - 28.0).abs() < 1e-12 && tip.1.abs() < 1e-12);
        let flank = height(-39.0).unwrap();
        assert!((flank.1.abs().to_degrees() - 70.0).abs() < 0.05);
        assert!((height(45.0).unwrap().1 + (1.0f64 / 15.0).atan()).abs() < 1e-8);
        assert!(height(-70.5).is_none() && height(60.5).is_none());
        // Curvatures: the flange tip R12 is convex toward the rail, the root R13 concave.
        assert!((height(-55.0).unwrap().2 + 1.0 / 12.0).abs() < 1e-12);
        assert!((height(-36.0).unwrap().2 - 1.0 / 13.0).abs() < 1e-12);
    }

    /// The exact tangent agrees with a finite difference of F.
    #[test]
    fn derivatives_match_finite_differences() {
        for &s in &[
            -66.0, -58.0, -45.0, -39.0, -37.0, -30.0, -10.0, 0.0, 20.0, 50.0,
        ] {
            // Section C sums terms of order 1e4 to heights of order 1: use
            // steps large enough to stay clear of the rounding.
            let h = 1e-3;
            let f = |x: f64| height(x).unwrap().0;
            let d = (f(s + h) - f(s - h)) / (2.0 * h);
            assert!(
                (d.atan() - height(s).unwrap().1).abs() < 1e-6,
                "S = {s}: {} vs {}",
                d.atan(),
                height(s).unwrap().1
            );
            let h2 = 1e-2;
            let d2 = (f(s + h2) - 2.0 * f(s) + f(s - h2)) / (h2 * h2);
            let k = d2 / (1.0 + d * d).powf(1.5);
            assert!(
                (k - height(s).unwrap().2).abs() < 1e-4,
                "S = {s}: {k} vs {}",
                height(s).unwrap().2
            );
        }
    }
}
