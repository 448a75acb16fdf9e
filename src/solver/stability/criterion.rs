//! The running-stability criterion of EN 14363 (and UIC 518 before it) on
//! the sum of guiding forces ΣY of a wheelset, as a simulation applies it.
//!
//! **The quantity.** ΣY is the lateral force of a wheelset on the track,
//! the sum of its two wheels' lateral wheel–rail forces in the track frame
//! (`+y` right): with `Y` the force of a wheel on its rail toward the
//! rail's field side (the recorder's sign), `ΣY = Y_right − Y_left`. A
//! centred wheelset has `ΣY = 0` (the two outward tread forces cancel); a
//! hunting one pushes the track from side to side at its hunting frequency.
//!
//! **The processing** (EN 14363:2016 table of the assessment quantities,
//! "ΣY instability criterion": band-pass `f₀ ± 2 Hz`, sliding r.m.s.; the
//! 2005 edition and UIC 518 (2009) likewise; gensys.se's course page
//! "Acceptance test according to UIC 518 and EN 14363" tabulates the same):
//! 1. `f₀`, the frequency of the oscillation, from the signal itself: the
//!    peak of its power spectrum between [`F_MIN`] and [`F_MAX`]
//!    ([`dominant_frequency`]). The spectrum, not the spacing of zero
//!    crossings: a ΣY that holds both the vehicle's slow return to the
//!    centre (below 1 Hz) and a hunting cycle (5–10 Hz) crosses its mean at
//!    neither frequency, and the band-pass would then miss the cycle;
//! 2. a band-pass of `f₀ − 2 Hz` to `f₀ + 2 Hz`: a 2nd-order band-pass
//!    centred on `f₀` with a 4 Hz bandwidth (`Q = f₀/4`), run forward and
//!    then backward over the record so that the result has no phase lag
//!    and the gain at `f₀` is exactly 1 (a cascade of a high-pass at `f₀ −
//!    2` and a low-pass at `f₀ + 2` would take 30 % off `f₀` itself in so
//!    narrow a band) ([`band_pass`]). The standard names the band, not the
//!    filter type; this one removes the quasi-static ΣY (a curve) and
//!    slow drift (zero gain at 0 Hz) and keeps the hunting frequency whole;
//! 3. the r.m.s. of the filtered ΣY over 100 m of track, the window moved
//!    in steps of 10 m ([`sliding_rms`]; every sample is equally spaced
//!    along the track at constant speed).
//!
//! **The limit.** `ΣY_rms,lim = (10 + 2·Q₀/3)/2` kN, `Q₀` the static wheel
//! load in kN: half of Prud'homme's track-shift limit `(ΣY)₂ₘ,lim = 10 +
//! 2Q₀/3 = 10 + P₀/3` kN (`P₀ = 2Q₀` the static axle load), as EN 14363
//! (running safety, instability) and UIC 518 state it ([`limit_rms`]). For
//! a class 91 (215 kN per axle, `Q₀` = 107.5 kN) it is 40.8 kN. A run is
//! unstable by the criterion when a window's r.m.s. exceeds it.
//!
//! A simulation's record is shorter than a test section: the windows are
//! taken over the part of the run after the start transient (see
//! `super::hunting_test`), so that a decaying flange impact from the start
//! offset is not mistaken for a limit cycle.

/// Length of the sliding r.m.s. window, m (EN 14363).
pub const WINDOW: f64 = 100.0;

/// Step of the sliding window, m (EN 14363).
pub const WINDOW_STEP: f64 = 10.0;

/// Half width of the band-pass around the instability frequency, Hz (EN 14363).
pub const BAND_HALF_WIDTH: f64 = 2.0;

/// The limit of the r.m.s. of ΣY, N, for the static wheel load `q0` (N):
/// `(10 kN + 2·Q₀/3)/2`.
pub fn limit_rms(q0: f64) -> f64 {
    0.5 * (10e3 + 2.0 * q0 / 3.0)
}

/// Lowest instability frequency searched, Hz: the band `f₀ ± 2 Hz` must
/// not reach 0 Hz (a band-pass there would keep the quasi-static ΣY of a
/// curve), so the criterion is defined only above 2 Hz; a wheelset or
/// bogie hunts above it at any speed it can be unstable at (kinematic
/// wavelength 10–30 m at 30–150 m/s). An assumption of this program where
/// the standard is silent.
pub const F_MIN: f64 = 2.0;

/// Highest instability frequency searched, Hz: above any hunting of a
/// railway vehicle (a 10 m kinematic wavelength at 540 km/h is 15 Hz);
/// higher components of ΣY are wheel and track vibration. An assumption
/// of this program where the standard is silent.
pub const F_MAX: f64 = 30.0;

/// Resolution of the search for `f₀`, Hz (a fortieth of the 4 Hz band).
const F_STEP: f64 = 0.1;

/// The frequency (Hz) of the oscillation in `signal` (sampled every `dt`
/// s): the peak of its periodogram `|Σ wₖ (xₖ − x̄) e^{−iωk dt}|²` (`w` a
/// Hann window, which keeps the leakage of a strong slow component off
/// the band searched) over a grid of 0.1 Hz from [`F_MIN`] to
/// [`F_MAX`] (or 0.45 of the sampling rate), refined by a parabola
/// through the peak and its two neighbours. `None` when the signal is
/// constant, shorter than one period of [`F_MIN`], or its spectrum peaks
/// at an end of the range (a slow drift's leakage, no oscillation inside
/// it; a drift whose leakage peaks inside gives a frequency there, and
/// its small band-passed r.m.s. then passes the criterion).
pub fn dominant_frequency(signal: &[f64], dt: f64) -> Option<f64> {
    if dt <= 0.0 || (signal.len() as f64) * dt < 1.0 / F_MIN {
        return None;
    }
    let n = signal.len();
    let mean = signal.iter().sum::<f64>() / n as f64;
    let window = |k: usize| {
        let s = (std::f64::consts::PI * k as f64 / (n - 1) as f64).sin();
        s * s
    };
    let x: Vec<f64> = signal
        .iter()
        .enumerate()
        .map(|(k, v)| window(k) * (v - mean))
        .collect();
    let top = F_MAX.min(0.45 / dt);
    let power = |f: f64| {
        // e^{−iωk dt} by rotation: one complex product per sample.
        let (s, c) = (2.0 * std::f64::consts::PI * f * dt).sin_cos();
        let (mut re, mut im, mut pr, mut pi) = (0.0, 0.0, 1.0f64, 0.0f64);
        for v in &x {
            re += v * pr;
            im -= v * pi;
            (pr, pi) = (pr * c - pi * s, pr * s + pi * c);
        }
        re * re + im * im
    };
    let grid: Vec<f64> = (0..)
        .map(|k| F_MIN + k as f64 * F_STEP)
        .take_while(|f| *f <= top)
        .collect();
    let p: Vec<f64> = grid.iter().map(|&f| power(f)).collect();
    let (k, &peak) = p.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1))?;
    if peak <= 0.0 || k == 0 || k + 1 == p.len() {
        return None;
    }
    let (a, b, c) = (p[k - 1], peak, p[k + 1]);
    let shift = 0.5 * (a - c) / (a - 2.0 * b + c);
    Some(grid[k] + shift.clamp(-0.5, 0.5) * F_STEP)
}

/// The band-pass centred on `centre` Hz with the bandwidth `width` Hz
/// for the sample interval `dt` s: one biquad (R. Bristow-Johnson, "Audio
/// EQ cookbook", band-pass with 0 dB peak gain: `α = sin ω₀/(2Q)`, `Q =
/// centre/width`, `b = [α, 0, −α]/a₀`, `a = [−2 cos ω₀, 1 − α]/a₀`, `a₀ = 1
/// + α`), the bilinear transform of `H(s) = (s/Qω₀)/(1 + s/Qω₀ + s²/ω₀²)`
/// with the centre pre-warped: gain 1 at `centre`, ½ in power at about
/// `centre ± width/2`, 0 at 0 Hz.
#[derive(Clone, Copy, Debug)]
struct BandPass {
    b0: f64,
    a: [f64; 2],
}

impl BandPass {
    fn new(centre: f64, width: f64, dt: f64) -> BandPass {
        let w0 = 2.0 * std::f64::consts::PI * centre * dt;
        let (s, c) = w0.sin_cos();
        let alpha = s / (2.0 * centre / width);
        let a0 = 1.0 + alpha;
        BandPass {
            b0: alpha / a0,
            a: [-2.0 * c / a0, (1.0 - alpha) / a0],
        }
    }

    /// Filters `x` in place, from rest: `y = b0 (x − x₋₂) − a1 y₋₁ − a2 y₋₂`.
    fn apply(&self, x: &mut [f64]) {
        let (mut x1, mut x2, mut y1, mut y2) = (0.0, 0.0, 0.0, 0.0);
        for v in x.iter_mut() {
            let y = self.b0 * (*v - x2) - self.a[0] * y1 - self.a[1] * y2;
            x2 = x1;
            x1 = *v;
            y2 = y1;
            y1 = y;
            *v = y;
        }
    }
}

/// `signal` (sampled every `dt` s) band-passed around `centre` Hz with
/// the bandwidth `width` Hz and no phase lag: the section runs forward,
/// then backward (see the module docs), so the gain is 1 at `centre`.
/// `centre` is held below 0.45 of the sampling rate.
pub fn band_pass(signal: &[f64], dt: f64, centre: f64, width: f64) -> Vec<f64> {
    let f = BandPass::new(centre.min(0.45 / dt), width, dt);
    let mut y = signal.to_vec();
    f.apply(&mut y);
    y.reverse();
    f.apply(&mut y);
    y.reverse();
    y
}

/// The r.m.s. of `signal` (samples `spacing` m apart along the track) over
/// windows of `window` m moved by `step` m from the first sample; each
/// window as (its centre's distance from the first sample, m, r.m.s.).
/// Empty when the record is shorter than one window.
pub fn sliding_rms(signal: &[f64], spacing: f64, window: f64, step: f64) -> Vec<(f64, f64)> {
    let per_window = (window / spacing).round().max(1.0) as usize;
    let mut out = Vec::new();
    let mut k = 0usize;
    while k + per_window <= signal.len() {
        let part = &signal[k..k + per_window];
        let rms = (part.iter().map(|v| v * v).sum::<f64>() / per_window as f64).sqrt();
        out.push(((k as f64 + 0.5 * per_window as f64) * spacing, rms));
        let next = ((out.len() as f64 * step) / spacing).round() as usize;
        if next <= k {
            break;
        }
        k = next;
    }
    out
}

/// ΣY of `signal` (N, sampled every `dt` s at `speed` m/s) processed as
/// EN 14363 does: the instability frequency `f₀` (Hz, `None` when the
/// signal does not oscillate) and the sliding 100 m r.m.s. values of the
/// `f₀ ± 2 Hz` band-pass (empty when there is no `f₀` or the record is
/// shorter than 100 m).
pub fn processed(signal: &[f64], dt: f64, speed: f64) -> (Option<f64>, Vec<(f64, f64)>) {
    let Some(f0) = dominant_frequency(signal, dt) else {
        return (None, Vec::new());
    };
    let filtered = band_pass(signal, dt, f0, 2.0 * BAND_HALF_WIDTH);
    (
        Some(f0),
        sliding_rms(&filtered, speed * dt, WINDOW, WINDOW_STEP),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_limit_is_half_of_prudhommes() {
        // Q0 = 107.5 kN: (10 + 71.667)/2 = 40.833 kN.
        assert!((limit_rms(107.5e3) - 40_833.33).abs() < 0.01);
    }

    #[test]
    fn a_sine_has_its_frequency_and_an_rms_of_amplitude_over_root_two() {
        // 5 Hz, 30 kN amplitude, 1 kHz sampling, 60 m/s: 6 s = 360 m.
        let dt = 1e-3;
        let s: Vec<f64> = (0..6000)
            .map(|k| 30e3 * (2.0 * std::f64::consts::PI * 5.0 * k as f64 * dt).sin())
            .collect();
        let f0 = dominant_frequency(&s, dt).unwrap();
        assert!((f0 - 5.0).abs() < 1e-3, "{f0}");
        let (_, w) = processed(&s, dt, 60.0);
        // (360 − 100)/10 + 1 = 27 windows.
        assert_eq!(w.len(), 27);
        // The band-pass is centred on f0: its gain there is 1.
        for &(_, r) in &w[3..w.len() - 3] {
            assert!((r / (30e3 / 2f64.sqrt()) - 1.0).abs() < 0.02, "{r}");
        }
    }

    #[test]
    fn the_frequency_is_the_cycle_beside_a_larger_slow_return_and_a_vibration() {
        // A 7 Hz cycle of 10 kN on a 0.66 Hz return of 40 kN (the vehicle
        // drifting back to the centre) and a 20.6 Hz vibration of 4 kN:
        // the slow return makes the mean crossings useless, the spectrum
        // still peaks at 7 Hz.
        let dt = 1e-3;
        let tau = 2.0 * std::f64::consts::PI;
        let s: Vec<f64> = (0..8000)
            .map(|k| {
                let t = k as f64 * dt;
                40e3 * (tau * 0.66 * t).sin()
                    + 10e3 * (tau * 7.0 * t).sin()
                    + 4e3 * (tau * 20.6 * t).sin()
            })
            .collect();
        let f0 = dominant_frequency(&s, dt).unwrap();
        assert!((f0 - 7.0).abs() < 0.02, "{f0}");
        // A constant ΣY (a curve taken steadily) has no f0.
        assert_eq!(dominant_frequency(&vec![3.0; 8000], dt), None);
    }

    #[test]
    fn the_band_pass_removes_a_steady_force_and_a_slow_drift() {
        // A quasi-static 20 kN (a curve) and a 0.1 Hz drift do not count.
        let dt = 1e-3;
        let s: Vec<f64> = (0..8000)
            .map(|k| {
                let t = k as f64 * dt;
                20e3 + 5e3 * (2.0 * std::f64::consts::PI * 0.1 * t).sin()
                    + 10e3 * (2.0 * std::f64::consts::PI * 4.0 * t).sin()
            })
            .collect();
        let f = band_pass(&s, dt, 4.0, 4.0);
        let mid = &f[3000..5000];
        let rms = (mid.iter().map(|v| v * v).sum::<f64>() / mid.len() as f64).sqrt();
        assert!((rms / (10e3 / 2f64.sqrt()) - 1.0).abs() < 0.03, "{rms}");
    }

    #[test]
    fn the_sliding_rms_of_a_step_matches_a_hand_calculation() {
        // 0 over the first 50 m, 3 after, samples 1 m apart: the window at
        // 0..100 m holds 50 threes: rms = 3/√2; from 50 m on, 3.
        let s: Vec<f64> = (0..200).map(|k| if k < 50 { 0.0 } else { 3.0 }).collect();
        let w = sliding_rms(&s, 1.0, 100.0, 10.0);
        assert_eq!(w.len(), 11);
        assert!((w[0].0 - 50.0).abs() < 1e-12);
        assert!((w[0].1 - 3.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((w[1].1 - (60.0 * 9.0 / 100.0f64).sqrt()).abs() < 1e-12);
        assert!(w[5..].iter().all(|&(_, r)| (r - 3.0).abs() < 1e-12));
    }
}
