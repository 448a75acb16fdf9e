//! The equivalent conicity of a wheelset from its rigid rows.
//!
//! With the rolling radius difference `Δr = r_right − r_left` of the rigid
//! rows (positive for y > 0), the equivalent conicity at amplitude Â is the
//! harmonic linearisation (EN 15302's linear-regression form of it)
//! `λ = (1/(2πÂ)) ∫₀^{2π} Δr(Â sin τ) sin τ dτ`.

use super::wheelset::WheelsetRow;
use crate::contact::{ContactError, check_range};

/// Equivalent conicity at amplitude `amplitude` (m) from rigid rows sorted
/// by shift (harmonic linearisation of Δr, see the module docs).
pub fn equivalent_conicity(rows: &[WheelsetRow], amplitude: f64) -> Result<f64, ContactError> {
    check_range(
        "amplitude",
        amplitude,
        1e-5,
        0.05,
        "the conicity amplitude must be between 0.01 mm and 50 mm",
    )?;
    let pts: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| r.rolling_radius_difference().map(|d| (r.shift, d)))
        .collect();
    if pts.len() < 2 {
        return Err(ContactError::Parameter {
            name: "rows",
            value: pts.len() as f64,
            allowed: "at least two wheelset rows are needed",
        });
    }
    let (lo, hi) = (pts[0].0, pts[pts.len() - 1].0);
    if -amplitude < lo - 1e-12 || amplitude > hi + 1e-12 {
        return Err(ContactError::OutOfTable {
            what: "conicity amplitude",
            value: amplitude,
            min: lo.abs().min(hi),
            max: hi.min(lo.abs()),
        });
    }
    let dr = |y: f64| -> f64 {
        let k = pts.partition_point(|p| p.0 < y).clamp(1, pts.len() - 1);
        let (a, b) = (pts[k - 1], pts[k]);
        if b.0 > a.0 {
            a.1 + (b.1 - a.1) * (y - a.0) / (b.0 - a.0)
        } else {
            a.1
        }
    };
    let n = 2048;
    let mut sum = 0.0;
    for i in 0..n {
        let tau = 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / n as f64;
        sum += dr(amplitude * tau.sin()) * tau.sin();
    }
    let integral = sum * 2.0 * std::f64::consts::PI / n as f64;
    Ok(integral / (2.0 * std::f64::consts::PI * amplitude))
}

#[cfg(test)]
mod tests {
    use super::super::testing::{upright, wheel_from};
    use super::super::wheelset::WheelsetGeometry;
    use super::*;
    use crate::contact::rail60e1;
    use crate::frame::Rail;

    /// A conical wheelset (conicity λ) on upright 60E1 rails: the contact
    /// lies on the crown (radius R) where its slope matches the wheel's. To
    /// first order in the shift y the wheelset rolls by
    /// `φ = −λ y / (L − λ r0 + u0)` and
    /// `Δr = 2 λ y (1 + λ (r0 + R + z0) / (L − λ r0 + u0))`: the roll moves
    /// the wheels' reference points sideways by −r0 φ and the contact points
    /// along the crowns by R φ (u0, z0: the contact point on the wheel at
    /// nominal). The equivalent conicity likewise.
    #[test]
    fn cone_wheelset_conicity() {
        let lambda = 0.02;
        let wheel = wheel_from(|e| (-lambda * e, -lambda, 0.0));
        let cfg = upright();
        let ws = WheelsetGeometry::symmetric(&wheel, &rail60e1::profile(), &cfg).unwrap();
        let pair = ws.pair(Rail::Right);
        let rail_point = -rail60e1::CROWN_RADIUS * lambda / (1.0 + lambda * lambda).sqrt();
        let c0 = pair.contacts(0.0, 0.0).tread.unwrap();
        assert!((c0.rail_lateral - rail_point).abs() < 1e-6);
        let u0 = c0.wheel_lateral;
        let z0 = -lambda * u0;
        let l = cfg.wheelset.taping_half_spacing();
        let r0 = cfg.wheelset.nominal_radius;
        let big_r = rail60e1::CROWN_RADIUS;
        let expected = lambda * (1.0 + lambda * (r0 + big_r + z0) / (l - lambda * r0 + u0));
        let row = ws.rigid_row(1e-4).unwrap();
        let phi = -lambda * 1e-4 / (l - lambda * r0 + u0);
        assert!(
            (row.roll - phi).abs() < 1e-4 * phi.abs(),
            "φ {} vs {phi}",
            row.roll
        );
        let dr = row.rolling_radius_difference().unwrap();
        assert!(
            (dr / 2e-4 - expected).abs() < 1e-4 * expected,
            "Δr/2y {} vs {expected}",
            dr / 2e-4
        );
        let rows = ws.rigid_table(-0.003, 0.003, 1e-4).unwrap();
        let lam = equivalent_conicity(&rows, 0.002).unwrap();
        assert!(
            (lam - expected).abs() < 2e-3 * expected,
            "λ {lam} vs {expected}"
        );
        // Both wheels touch, nothing else does.
        for r in &rows {
            for side in [&r.left, &r.right] {
                assert!(side.closest().unwrap().gap.abs() < 1e-9);
            }
        }
    }
}
