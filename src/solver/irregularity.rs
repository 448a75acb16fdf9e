//! Synthetic rail irregularities drawn from a published track-quality
//! spectrum, with a fixed seed (for when no measured file is at hand, as for
//! the seed's Fig. 5 run).
//!
//! Spectrum: the US FRA track-class power spectral densities (Hamid & Yang
//! 1981, as reproduced e.g. by Garg & Dukkipati, *Dynamics of Railway Vehicle
//! Systems*, 1984), one-sided, in cm²/(rad/m) over the spatial frequency
//! Ω (rad/m), with k = 0.25 and Ω_c = 0.8245 rad/m:
//!
//! ```text
//! vertical profile   S_v(Ω) = k A_v Ω_c² / (Ω² (Ω² + Ω_c²))
//! alignment          S_a(Ω) = k A_a Ω_c² / (Ω² (Ω² + Ω_c²))
//! ```
//!
//! | class | A_v (cm²·rad/m) | A_a (cm²·rad/m) |
//! |---|---|---|
//! | 1 | 1.2107 | 3.3634 |
//! | 2 | 1.0181 | 1.2107 |
//! | 3 | 0.6816 | 0.4128 |
//! | 4 | 0.5376 | 0.3027 |
//! | 5 | 0.2095 | 0.0762 |
//! | 6 | 0.0339 | 0.0339 |
//!
//! Realisation: `z(x) = Σ_k sqrt(2 S(Ω_k) ΔΩ_k) cos(Ω_k x + θ_k)` over 600
//! log-spaced frequencies between the wavelengths given (default 1 m to
//! 70 m, the EN 13848 D1 and D2 ranges together), with phases θ_k uniform
//! from a seeded generator. Simplification (assumption): the same vertical
//! profile and the same alignment on both rails (no cross-level or gauge
//! variation).

use super::problem::Irregularity;
use rand::{RngExt, SeedableRng};
use serde::{Deserialize, Serialize};

/// Which component.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Component {
    /// Vertical profile.
    Vertical,
    /// Alignment.
    Lateral,
}

/// A synthetic irregularity request.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SyntheticIrregularity {
    /// FRA track class, 1 to 6 (6: the best).
    pub fra_class: u8,
    /// Seed of the phase generator.
    pub seed: u64,
    /// Shortest wavelength, m (default 1 m).
    #[serde(default = "default_min")]
    pub min_wavelength: f64,
    /// Longest wavelength, m (default 70 m).
    #[serde(default = "default_max")]
    pub max_wavelength: f64,
}

fn default_min() -> f64 {
    1.0
}
fn default_max() -> f64 {
    70.0
}

const K: f64 = 0.25;
const OMEGA_C: f64 = 0.8245;
const A_V: [f64; 6] = [1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339];
const A_A: [f64; 6] = [3.3634, 1.2107, 0.4128, 0.3027, 0.0762, 0.0339];

impl SyntheticIrregularity {
    /// Checks the ranges; the message names the field.
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=6).contains(&self.fra_class) {
            return Err(format!("fra_class must be 1 to 6; got {}", self.fra_class));
        }
        if !(self.min_wavelength >= 0.1
            && self.max_wavelength > self.min_wavelength
            && self.max_wavelength <= 500.0)
        {
            return Err(format!(
                "wavelengths must satisfy 0.1 m <= min_wavelength < max_wavelength <= 500 m; got {} m and {} m",
                self.min_wavelength, self.max_wavelength
            ));
        }
        Ok(())
    }

    /// The one-sided PSD of `component`, m²/(rad/m), at Ω (rad/m).
    pub fn psd(&self, component: Component, omega: f64) -> f64 {
        let a = match component {
            Component::Vertical => A_V[(self.fra_class - 1) as usize],
            Component::Lateral => A_A[(self.fra_class - 1) as usize],
        };
        K * a * OMEGA_C * OMEGA_C / (omega * omega * (omega * omega + OMEGA_C * OMEGA_C)) * 1e-4
    }

    /// A realisation over `[from, to]` sampled every `step` (m). The vertical
    /// and lateral components use independent phases from the same seed.
    pub fn realise(&self, component: Component, from: f64, to: f64, step: f64) -> Irregularity {
        let n = 600;
        let (w0, w1) = (
            2.0 * std::f64::consts::PI / self.max_wavelength,
            2.0 * std::f64::consts::PI / self.min_wavelength,
        );
        let ratio = (w1 / w0).powf(1.0 / n as f64);
        let salt = match component {
            Component::Vertical => 0x5eed_0001,
            Component::Lateral => 0x5eed_0002,
        };
        let mut rng = rand::rngs::StdRng::seed_from_u64(self.seed ^ salt);
        let waves: Vec<(f64, f64, f64)> = (0..n)
            .map(|k| {
                let lo = w0 * ratio.powi(k);
                let hi = lo * ratio;
                let w = (lo * hi).sqrt();
                let amp = (2.0 * self.psd(component, w) * (hi - lo)).sqrt();
                (w, amp, rng.random_range(0.0..2.0 * std::f64::consts::PI))
            })
            .collect();
        let m = ((to - from) / step).ceil() as usize + 1;
        let x: Vec<f64> = (0..m).map(|i| from + i as f64 * step).collect();
        let z: Vec<f64> = x
            .iter()
            .map(|&xi| waves.iter().map(|(w, a, p)| a * (w * xi + p).cos()).sum())
            .collect();
        Irregularity {
            x,
            z: [z.clone(), z],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn realisation_has_the_spectrums_variance_and_is_reproducible() {
        let s = SyntheticIrregularity {
            fra_class: 6,
            seed: 7,
            min_wavelength: 1.0,
            max_wavelength: 70.0,
        };
        let r = s.realise(Component::Vertical, 0.0, 3000.0, 0.25);
        let z = &r.z[0];
        let mean = z.iter().sum::<f64>() / z.len() as f64;
        let var = z.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / z.len() as f64;
        // ∫ S dΩ over the band (closed form of the PSD's antiderivative).
        let (w0, w1) = (
            2.0 * std::f64::consts::PI / 70.0,
            2.0 * std::f64::consts::PI,
        );
        let f = |w: f64| -(1.0 / w) - (w / OMEGA_C).atan() / OMEGA_C;
        let expect = K * A_V[5] * (f(w1) - f(w0)) * 1e-4;
        assert!(
            (var / expect - 1.0).abs() < 0.15,
            "variance {var:.3e} vs {expect:.3e}"
        );
        assert_eq!(
            s.realise(Component::Vertical, 0.0, 10.0, 0.5).z,
            s.realise(Component::Vertical, 0.0, 10.0, 0.5).z
        );
        assert_ne!(
            s.realise(Component::Vertical, 0.0, 10.0, 0.5).z,
            s.realise(Component::Lateral, 0.0, 10.0, 0.5).z
        );
        assert!(
            SyntheticIrregularity {
                fra_class: 7,
                ..s.clone()
            }
            .validate()
            .is_err()
        );
    }
}
