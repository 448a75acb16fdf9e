//! Issue 12 item 5: no step where the flexible section meets the track
//! beyond it. With the rails' ends on the static continuation of the track
//! (`rail_ends: elastic`, the default; `src/track/continuation.rs`) the
//! track sags uniformly under its weight, a load at the end of the section
//! deflects the rail as one in the middle does, and a vehicle enters and
//! leaves the section without the transients of the seed's pinned ends.

use super::track::seed_track;
use voidtrack::case::{CaseFile, run_case};
use voidtrack::frame::Rail;
use voidtrack::quantity::Quantity;
use voidtrack::track::model::{RailEnds, TrackModel, TrackOptions};
use voidtrack::track::statics::StaticLoad;

fn model(ends: RailEnds) -> TrackModel {
    let p = seed_track();
    let mut o = TrackOptions::defaults(&p);
    o.sleepers = 30;
    o.ends = ends;
    TrackModel::new(&p, &o).unwrap()
}

fn both(x: f64, p: f64) -> [StaticLoad; 2] {
    [Rail::Left, Rail::Right].map(|rail| StaticLoad {
        rail,
        x,
        vertical: p,
        lateral: 0.0,
    })
}

/// Under its own weight alone the unloaded track sags nearly as the
/// infinite track does: every sleeper carries about the same ballast force
/// (within 3 % measured, at the end sleepers; 25 % with pinned ends, which
/// hold part of the weight of the end bays).
#[test]
fn the_unloaded_track_sags_uniformly_on_elastic_ends() {
    let spread = |ends| {
        let sol = model(ends).solve_static(&[], true).unwrap();
        let f: Vec<f64> = sol.sleepers.iter().map(|s| s.ballast_vertical[0]).collect();
        let mid = f[f.len() / 2];
        f.iter().map(|v| (v / mid - 1.0).abs()).fold(0.0, f64::max)
    };
    let (elastic, pinned) = (spread(RailEnds::Elastic), spread(RailEnds::Pinned));
    println!("self-weight ballast force spread: elastic {elastic:.2e}, pinned {pinned:.2e}");
    assert!(elastic < 0.04, "{elastic}");
    assert!(pinned > 5.0 * elastic, "{pinned}");
}

/// A wheel load over the first sleeper deflects the rail under it within
/// 3 % of the same load in the middle of the section (2.4 % measured:
/// discrete against continuous support beyond the end); with pinned ends
/// the rail is held (15 % less).
#[test]
fn a_load_at_the_section_end_deflects_the_rail_as_in_the_middle() {
    let under = |ends, sleeper: usize| {
        let m = model(ends);
        let x = m.sleeper_x(sleeper);
        let sol = m.solve_static(&both(x, 107.5e3), false).unwrap();
        let base = m.solve_static(&[], false).unwrap();
        let node = sleeper_node(&m, sleeper);
        let at = |s: &voidtrack::track::statics::StaticSolution| {
            s.nodes.iter().find(|n| n.node == node).unwrap().deflection[0]
        };
        at(&sol) - at(&base)
    };
    let mid = under(RailEnds::Elastic, 15);
    let end = under(RailEnds::Elastic, 0);
    let pinned = under(RailEnds::Pinned, 0);
    println!(
        "deflection under 107.5 kN: middle {:.4} mm, first sleeper {:.4} mm elastic, {:.4} mm pinned",
        mid * 1e3,
        end * 1e3,
        pinned * 1e3
    );
    assert!((end / mid - 1.0).abs() < 0.03, "{end} vs {mid}");
    assert!(pinned < 0.9 * mid, "{pinned} vs {mid}");
}

fn sleeper_node(m: &TrackModel, sleeper: usize) -> usize {
    let epb = m.options.elements_per_bay;
    (sleeper + 1) * epb
}

fn nominal(ends: &str) -> voidtrack::case::CaseOutput {
    let text = format!(
        "vehicle: class91\nspeed: 125 mph\nballast_stiffness: 100 kN/mm\nrail_ends: {ends}\n"
    );
    run_case(&CaseFile::from_yaml(&text, "test case").unwrap(), None).unwrap()
}

/// The largest change of a sleeper's peak pad or ballast force from one
/// sleeper to the next along the monitored zone, as a fraction.
fn largest_jump(out: &voidtrack::case::CaseOutput, q: Quantity) -> f64 {
    let peaks: Vec<f64> = (out.result.sleepers.iter())
        .filter_map(|s| s.get(q))
        .map(|v| v[0].max(v[1]))
        .collect();
    assert!(peaks.len() >= 20, "{}", peaks.len());
    peaks
        .windows(2)
        .map(|w| (w[1] / w[0] - 1.0).abs())
        .fold(0.0, f64::max)
}

/// The class 91 at 201 km/h on sound 100 kN/mm track (the seed-tangent
/// case with the largest entry transient): along the monitored zone the
/// peak pad and ballast forces change by at most 1.2 % from one sleeper to
/// the next (1.0 % measured; 4.3 % with pinned ends), and no wheel force
/// anywhere in the run, on the section or beyond it, exceeds the zone's
/// largest by more than 10 % (8.7 % measured, just beyond the exit: the
/// wheels leave the section's dynamic track for its static continuation;
/// pinned: they run up the ramp of the pinned end, 2.4 times the zone's).
#[test]
fn a_vehicle_crosses_the_section_ends_without_a_step() {
    let elastic = nominal("elastic");
    let pinned = nominal("pinned");
    let report = |out: &voidtrack::case::CaseOutput| {
        let jumps = [Quantity::PadForce, Quantity::BallastForce].map(|q| largest_jump(out, q));
        let zone = out
            .result
            .maxima
            .get(Quantity::WheelRailForce)
            .unwrap()
            .value;
        let anywhere = (out.result.history.wheel(Quantity::WheelRailForce).iter())
            .flatten()
            .fold(0.0f64, |a, v| a.max(*v));
        (jumps, anywhere / zone)
    };
    let (e_jumps, e_ratio) = report(&elastic);
    let (p_jumps, p_ratio) = report(&pinned);
    println!(
        "elastic: jumps {e_jumps:?}, wheel force anywhere / zone {e_ratio:.3}; pinned: {p_jumps:?}, {p_ratio:.3}"
    );
    for j in e_jumps {
        assert!(
            j < 0.012,
            "elastic ends: a sleeper-to-sleeper change of {j}"
        );
    }
    assert!(
        e_ratio < 1.10,
        "a wheel force outside the zone {e_ratio} times the zone's"
    );
    assert!(p_jumps.iter().any(|j| *j > 0.03), "pinned: {p_jumps:?}");
    assert!(p_ratio > 1.5, "pinned: {p_ratio}");
}

/// Full mode on the seed's 1200 m curve with 150 mm cant at 201 km/h on
/// 100 kN/mm (the case whose exit transient was largest): with the
/// vertical continuation no wheel force anywhere exceeds the zone's
/// largest by more than 12 % (1.10 measured, just beyond the exit) and the
/// largest lateral wheel force anywhere is within 30 % of the zone's (43
/// against 34.5 kN measured); the peak pad and ballast forces change by at
/// most 1 % from one sleeper to the next (0.2 % measured). Pinned, the
/// wheels climb the pinned end at the exit: 476 kN, 3.0 times the zone's,
/// and 106 kN laterally.
#[test]
fn the_full_vehicle_leaves_a_curved_section_without_a_step() {
    let run = |ends: &str| {
        let text = format!(
            "vehicle: class91\nspeed: 125 mph\nradius: 1200 m\ncant: 150 mm\nballast_stiffness: 100 kN/mm\nrail_ends: {ends}\n"
        );
        run_case(&CaseFile::from_yaml(&text, "test case").unwrap(), None).unwrap()
    };
    let ratios = |out: &voidtrack::case::CaseOutput| {
        let r = &out.result;
        [Quantity::WheelRailForce, Quantity::LateralForce].map(|q| {
            let zone = r.maxima.get(q).unwrap().value;
            let anywhere =
                (r.history.wheel(q).iter().flatten()).fold(0.0f64, |a, v| a.max(v.abs()));
            anywhere / zone
        })
    };
    let elastic = run("elastic");
    let pinned = run("pinned");
    let (e, p) = (ratios(&elastic), ratios(&pinned));
    let jumps = [Quantity::PadForce, Quantity::BallastForce].map(|q| largest_jump(&elastic, q));
    println!(
        "full mode, anywhere / zone (Q, Y): elastic {e:?}, pinned {p:?}; elastic jumps {jumps:?}"
    );
    assert!(e[0] < 1.12 && e[1] < 1.3, "elastic: {e:?}");
    assert!(p[0] > 2.0 && p[1] > 2.0, "pinned: {p:?}");
    for j in jumps {
        assert!(j < 0.01, "elastic ends: a sleeper-to-sleeper change of {j}");
    }
}
