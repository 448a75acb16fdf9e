//! The independent reference solutions checked against each other and
//! against the published reference figures for the seed's Table 3 track
//! (static deflection, receptance peaks, pinned–pinned frequency). Run with `--nocapture` to see the
//! reference numbers.

use voidtrack::analytic::{
    BeamTheory, DiscreteSupport, PointLoad,
    discrete::{DiscreteTrack, bloch_support_deflections},
    end_length,
    moving_load::MovingLoadBeam,
    passing, pinned_pinned,
    receptance::{PeriodicTrack, ReceptanceOptions, peak_frequencies},
    reference,
    winkler::WinklerBeam,
};

const WHEEL_LOAD: f64 = 107.5e3;

fn vertical(kb: f64) -> DiscreteSupport {
    reference::table3_vertical_support(kb).unwrap()
}

#[test]
fn table3_static_reference_figures() {
    // Table 3 track, 60 kN/mm ballast, 107.5 kN: rail deflection over a sleeper
    // ≈ 1.02 mm and pad force ≈ 47 kN.
    let rail = reference::rail_60e1_vertical();
    println!("ballast  w_over_sleeper  pad_force  pad_i±1  w_midspan(load there)  L     1.25πL");
    for kb in reference::seed_ballast_stiffnesses() {
        let sup = vertical(kb);
        let track = DiscreteTrack::new(&rail, BeamTheory::Timoshenko, &sup).unwrap();
        let over = track.solve(&[PointLoad::new(0.0, WHEEL_LOAD)]).unwrap();
        let mid = track.solve(&[PointLoad::new(0.325, WHEEL_LOAD)]).unwrap();
        let s0 = over.support(0).unwrap();
        let s1 = over.support(1).unwrap();
        let ei = rail.bending_stiffness();
        let k = sup.foundation_modulus();
        let l = voidtrack::analytic::characteristic_length(ei, k);
        println!(
            "{:>4} kN/mm  {:.4} mm  {:.2} kN  {:.2} kN  {:.4} mm  {:.3} m  {:.2} m",
            kb / 1e6,
            s0.rail_deflection * 1e3,
            s0.pad_force / 1e3,
            s1.pad_force / 1e3,
            mid.response(0.325).deflection * 1e3,
            l,
            end_length(ei, k)
        );
        // independent: the Fourier–Bloch series gives the same support deflections
        let bloch =
            bloch_support_deflections(&rail, BeamTheory::Timoshenko, &sup, WHEEL_LOAD, 3).unwrap();
        assert!((bloch[0] - s0.rail_deflection).abs() < 1e-9 * bloch[0]);
        assert!((bloch[1] - s1.rail_deflection).abs() < 1e-9 * bloch[0]);
        if kb == 60e6 {
            assert!((s0.rail_deflection - 1.02e-3).abs() < 0.01e-3);
            assert!((s0.pad_force - 47e3).abs() < 0.5e3);
        }
    }
}

#[test]
fn low_frequency_receptance_is_the_independent_static_compliance() {
    // the receptance at 0 Hz above a sleeper against the Fourier–Bloch
    // static series (no shared code path but the section data)
    let rail = reference::rail_60e1_vertical();
    for kb in reference::seed_ballast_stiffnesses() {
        let sup = vertical(kb);
        let track = PeriodicTrack::new(&rail, &sup, ReceptanceOptions::default()).unwrap();
        let bloch =
            bloch_support_deflections(&rail, BeamTheory::Timoshenko, &sup, 1.0, 1).unwrap()[0];
        let r0 = track.receptance(0.0, 0.0).unwrap();
        assert!((r0.re - bloch).abs() < 1e-9 * bloch && r0.im.abs() < 1e-12 * bloch);
        let r1 = track.receptance(1.0, 0.0).unwrap();
        assert!(
            (r1.norm() / bloch - 1.0).abs() < 0.01,
            "{kb}: {} vs {bloch}",
            r1.norm()
        );
    }
}

#[test]
fn table3_receptance_peaks() {
    // With Table 3's heavy damping the lower resonances are broad:
    // a broad maximum in the 40–60 Hz range above a sleeper (60 kN/mm) and
    // the pinned–pinned peak at about 940 Hz at mid-span (an independent
    // Green's-function solution of the same data). Reported, not tuned.
    let rail = reference::rail_60e1_vertical();
    let f_pp = pinned_pinned::frequency(&rail, BeamTheory::Timoshenko, 0.65, 1).unwrap();
    for kb in reference::seed_ballast_stiffnesses() {
        let track = PeriodicTrack::new(&rail, &vertical(kb), ReceptanceOptions::default()).unwrap();
        let above = track.sweep(0.0, 10.0, 2000.0, 5.0).unwrap();
        let mid = track.sweep(0.325, 10.0, 2000.0, 5.0).unwrap();
        let pa = peak_frequencies(&above);
        let pm = peak_frequencies(&mid);
        println!(
            "vertical {} kN/mm: above sleeper peaks {pa:.1?} Hz; mid-span peaks {pm:.1?} Hz",
            kb / 1e6
        );
        // one broad low-frequency maximum below 600 Hz above the sleeper
        let low: Vec<f64> = pa.iter().copied().filter(|&f| f < 600.0).collect();
        assert_eq!(low.len(), 1, "{pa:?}");
        if kb == 60e6 {
            assert!(low[0] > 40.0 && low[0] < 60.0, "{low:?}");
        }
        // the mid-span pinned–pinned peak within 1 % of the closed form
        let pp = pm
            .iter()
            .copied()
            .filter(|&f| f > 600.0)
            .min_by(|a, b| (a - f_pp).abs().total_cmp(&(b - f_pp).abs()))
            .unwrap();
        assert!((pp / f_pp - 1.0).abs() < 0.01, "{pp} vs {f_pp}");
    }
}

#[test]
fn lighter_damping_separates_the_in_phase_and_rail_on_pad_resonances() {
    // seed §3.1.1, Fig. 3: rail and sleeper in phase on the ballast (~100 Hz)
    // and rail on the pad out of phase with the sleeper (~410 Hz). With
    // Table 3's damping they merge into one broad maximum; with a tenth of
    // the pad and ballast damping they separate.
    let rail = reference::rail_60e1_vertical();
    let mut sup = vertical(60e6);
    sup.pad_c *= 0.1;
    sup.ballast_c *= 0.1;
    let track = PeriodicTrack::new(&rail, &sup, ReceptanceOptions::default()).unwrap();
    let sweep = track.sweep(0.0, 10.0, 800.0, 1.0).unwrap();
    let peaks = peak_frequencies(&sweep);
    println!("vertical 60 kN/mm, damping ×0.1, above a sleeper: peaks {peaks:.1?} Hz");
    assert_eq!(peaks.len(), 2, "{peaks:?}");
    let phase = |f: f64| {
        sup.sleeper_to_rail_ratio(2.0 * std::f64::consts::PI * f)
            .arg()
            .to_degrees()
    };
    // lower: sleeper in phase with the rail; upper: out of phase
    assert!(phase(peaks[0]).abs() < 30.0, "{}", phase(peaks[0]));
    assert!(phase(peaks[1]).abs() > 150.0, "{}", phase(peaks[1]));
    assert!(peaks[0] > 50.0 && peaks[0] < 150.0 && peaks[1] > 300.0 && peaks[1] < 500.0);
    // and each of them is sharper than the merged Table 3 maximum
    let heavy = PeriodicTrack::new(&rail, &vertical(60e6), ReceptanceOptions::default()).unwrap();
    let heavy_max = heavy
        .sweep(0.0, 10.0, 800.0, 1.0)
        .unwrap()
        .iter()
        .map(|p| p.magnitude())
        .fold(0.0, f64::max);
    assert!(track.receptance(peaks[0], 0.0).unwrap().norm() > 2.0 * heavy_max);
}

#[test]
fn lateral_receptance_peaks() {
    // lateral bending (I 512 cm⁴), Table 3's lateral pad; the lateral ballast
    // is not in the seed: assumption for this report, 30 kN/mm and
    // 9.06e4 N·s/m per sleeper end (the seed's softest vertical pair).
    let rail = reference::rail_60e1_lateral();
    let sup = reference::table3_lateral_support(30e6, 9.06e4);
    let track = PeriodicTrack::new(&rail, &sup, ReceptanceOptions::default()).unwrap();
    let f_pp = pinned_pinned::frequency(&rail, BeamTheory::Timoshenko, 0.65, 1).unwrap();
    let above = peak_frequencies(&track.sweep(0.0, 10.0, 2000.0, 5.0).unwrap());
    let mid = peak_frequencies(&track.sweep(0.325, 10.0, 2000.0, 5.0).unwrap());
    println!(
        "lateral (ballast 30 kN/mm assumed): pinned–pinned {f_pp:.1} Hz; above sleeper peaks {above:.1?} Hz; mid-span peaks {mid:.1?} Hz"
    );
    let pp = mid
        .iter()
        .copied()
        .min_by(|a, b| (a - f_pp).abs().total_cmp(&(b - f_pp).abs()))
        .unwrap();
    assert!((pp / f_pp - 1.0).abs() < 0.01, "{pp} vs {f_pp}");
}

#[test]
fn rotational_pad_springs_raise_the_pinned_pinned_peak() {
    // a rotational restraint at the supports stiffens the two-bay-wavelength
    // mode (its rotations are largest at the supports) and leaves the static
    // deflection over a sleeper almost unchanged.
    let rail = reference::rail_60e1_vertical();
    let mut sup = vertical(60e6);
    let free = PeriodicTrack::new(&rail, &sup, ReceptanceOptions::default()).unwrap();
    sup.pad_rotational_k = 2e6;
    let held = PeriodicTrack::new(&rail, &sup, ReceptanceOptions::default()).unwrap();
    let peak = |t: &PeriodicTrack| {
        t.sweep(0.325, 800.0, 1300.0, 1.0)
            .unwrap()
            .into_iter()
            .max_by(|a, b| a.magnitude().total_cmp(&b.magnitude()))
            .unwrap()
            .freq_hz
    };
    let (f_free, f_held) = (peak(&free), peak(&held));
    println!("pinned–pinned peak: {f_free} Hz free, {f_held} Hz with 2 MNm/rad pads");
    assert!(f_held > f_free + 5.0);
    let r_free = free.receptance(0.0, 0.0).unwrap().re;
    let r_held = held.receptance(0.0, 0.0).unwrap().re;
    assert!(r_held < r_free && r_held > 0.97 * r_free);
}

#[test]
fn moving_load_on_the_equivalent_winkler_track() {
    // the seed's speeds are far below the critical speed of the track:
    // the steady-state deflection under a constant moving load hardly grows.
    let rail = reference::rail_60e1_vertical();
    let k = vertical(60e6).foundation_modulus();
    let beam = MovingLoadBeam::new(&rail, BeamTheory::Timoshenko, k, 0.0).unwrap();
    let euler = MovingLoadBeam::new(&rail, BeamTheory::EulerBernoulli, k, 0.0).unwrap();
    let vcr = beam.critical_speed();
    let static_w = WinklerBeam::new(&rail, BeamTheory::Timoshenko, k)
        .unwrap()
        .deflection_under_load(WHEEL_LOAD);
    let w200 = beam.solve(WHEEL_LOAD, 200.0 / 3.6).unwrap().deflection(0.0);
    println!(
        "critical speed: Timoshenko {vcr:.0} m/s, Euler {:.0} m/s; w at 200 km/h / static = {:.5}",
        euler.critical_speed(),
        w200 / static_w
    );
    assert!(w200 / static_w > 1.0 && w200 / static_w < 1.01);
    assert!((beam.solve(WHEEL_LOAD, 0.0).unwrap().deflection(0.0) / static_w - 1.0).abs() < 1e-9);
}

#[test]
fn passing_frequencies_and_local_compliance_for_the_default_mesh() {
    let rail = reference::rail_60e1_vertical();
    let v = 161.0 / 3.6;
    let fs = passing::sleeper_passing_frequency(v, 0.65);
    let fe = passing::element_passing_frequency(v, 0.65, 8);
    let l = 0.65 / 8.0;
    let c_exact = passing::local_compliance(&rail, BeamTheory::Timoshenko, 0.5, l).unwrap();
    let c_shear = passing::local_shear_compliance(0.5, l, rail.shear_stiffness());
    let kc = passing::hertz_linear_stiffness(9.6e10, WHEEL_LOAD);
    println!(
        "161 km/h: sleeper passing {fs:.1} Hz, element passing (8/bay) {fe:.0} Hz; \
         local compliance at mid-element {c_exact:.3e} m/N (shear part {c_shear:.3e}); \
         ripple estimate {:.1} % (8/bay), {:.1} % (32/bay) peak-to-peak",
        100.0 * passing::element_passing_ripple(kc, &rail, l).unwrap(),
        100.0 * passing::element_passing_ripple(kc, &rail, 0.65 / 32.0).unwrap()
    );
    assert!(c_exact > c_shear && c_exact < 1.01 * c_shear);
}
