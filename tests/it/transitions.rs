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
/// 1 % of the same load in the middle of the section (0.3 % less
/// measured; 2.4 % more with the continuation's foundation smeared from
/// the seats, before it was made the section's equivalent); with pinned
/// ends the rail is held (15 % less).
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
    assert!((end / mid - 1.0).abs() < 0.01, "{end} vs {mid}");
    assert!(pinned < 0.9 * mid, "{pinned} vs {mid}");
}

/// Laterally and in roll the continuation is the section's equivalent
/// too: forces over the first sleeper, on both rails the same way (as a
/// wheelset's guiding forces load the sleepers' lateral ballast) and
/// opposite ways (the sleepers stay, the rails rest on their pads), and
/// moments on both rails move (turn) the left rail under them within 4 %
/// of the same loads over a middle sleeper (2.5 %, 3.2 % and 2.4 % less
/// measured: the continuation has the section's mean compliance, bay
/// positions averaged, and laterally the rail is stiffer over a sleeper
/// than between more than vertically; from the second sleeper on the
/// response is the middle's within 0.1 %). Statically the pinned end is
/// no worse here (2.9 %, 3.5 % more; 3.6 % less): laterally the step of
/// the pinned ends was beyond them, where the rails were rigid, which the
/// run through the section's ends checks. The two modes' moduli differ by
/// a factor of 5.1: one continuation for both would be several
/// times too soft for opposite forces.
#[test]
fn lateral_forces_and_moments_at_the_section_end_move_the_rail_as_in_the_middle() {
    use voidtrack::track::model::RailDof;
    // (same-way, opposite-way lateral, roll) response of the left rail.
    let under = |ends, sleeper: usize| -> [f64; 3] {
        let m = model(ends);
        let mut factor = voidtrack::sparse::SpdFactor::new(&m.stiffness, "test").unwrap();
        let x = m.sleeper_x(sleeper);
        let node = sleeper_node(&m, sleeper);
        [0, 1, 2].map(|k| {
            let mut f = vec![0.0; m.n_dof];
            for (rail, sign) in [
                (Rail::Left, 1.0),
                (Rail::Right, if k == 1 { -1.0 } else { 1.0 }),
            ] {
                if k < 2 {
                    m.add_lateral_load(&mut f, rail, x, sign * 30e3).unwrap();
                } else {
                    let d = m.rail_dof(node, rail, RailDof::Roll).unwrap();
                    f[d] += 3e3;
                }
            }
            factor.solve_in_place(&mut f);
            let kind = if k < 2 { RailDof::V } else { RailDof::Roll };
            f[m.rail_dof(node, Rail::Left, kind).unwrap()]
        })
    };
    let mid = under(RailEnds::Elastic, 15);
    let end = under(RailEnds::Elastic, 0);
    let pinned = under(RailEnds::Pinned, 0);
    println!(
        "same way, opposite ways (mm), roll (mrad): middle {mid:?}, first sleeper {end:?} elastic, {pinned:?} pinned"
    );
    for k in 0..3 {
        assert!(
            (end[k] / mid[k] - 1.0).abs() < 0.04,
            "{k}: {end:?} vs {mid:?}"
        );
        assert!(
            (pinned[k] / mid[k] - 1.0).abs() < 0.05,
            "{k}: {pinned:?} vs {mid:?}"
        );
    }
    let m = model(RailEnds::Elastic);
    let pair = m.lateral_continuation().unwrap();
    let [s, a] = pair.modes();
    println!(
        "lateral moduli: same way {:.3e}, opposite ways {:.3e} N/m²",
        s.modulus, a.modulus
    );
    assert!(
        a.modulus > 3.0 * s.modulus,
        "{} vs {}",
        a.modulus,
        s.modulus
    );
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
/// the next (0.67 % and 1.01 % measured, the ballast's from the zone's
/// first sleeper to its second: the entry transient, which has decayed
/// below 0.2 % by the sixth; 4.3 % with pinned ends), and no wheel force
/// anywhere in the run, on the section or beyond it, exceeds the zone's
/// largest by more than 4 %, within the sleeper-passing ripple (the zone's
/// largest is 5.6 % over the static load): 2.9 % measured, at the entry
/// over the first sleeper. (8.7 % just beyond the exit with a massless,
/// undamped continuation whose foundation was smeared from the seats;
/// pinned: the wheels run up the ramp of the pinned end, 2.4 times the
/// zone's.)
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
        e_ratio < 1.04,
        "a wheel force outside the zone {e_ratio} times the zone's"
    );
    assert!(p_jumps.iter().any(|j| *j > 0.03), "pinned: {p_jumps:?}");
    assert!(p_ratio > 1.5, "pinned: {p_ratio}");
}

/// Full mode on the seed's 1200 m curve with 150 mm cant at 201 km/h on
/// 100 kN/mm (the case whose exit transient was largest). The issue's
/// criterion: nothing outside the monitored zone exceeds the zone's
/// largest by more than the sleeper-passing ripple, the zone's largest
/// over the mean along the zone of the wheel it is on (vertical 5.2 %,
/// lateral 8.3 % measured). With the vertical, lateral and roll
/// continuations the largest wheel force anywhere is 3.5 % over the
/// zone's (at the entry, over the first sleeper) and the largest lateral
/// force is the zone's own (−0.01 %); with the vertical continuation only,
/// the rails rigid laterally and in roll beyond the ends, they were 1.9 %
/// and 16.6 % (the lateral force at the exit 40.1 against the zone's
/// 34.4 kN), and with the lateral and roll continuations static, without
/// their moving mass, 4.1 % and 3.8 %. The peak pad and ballast forces
/// change by at most 1 % from one sleeper to the next (0.2 % measured).
/// Pinned, the wheels climb the pinned end at the exit: 476 kN, 3.0 times
/// the zone's, and 106 kN laterally.
#[test]
fn the_full_vehicle_leaves_a_curved_section_without_a_step() {
    let run = |ends: &str| {
        let text = format!(
            "vehicle: class91\nspeed: 125 mph\nradius: 1200 m\ncant: 150 mm\nballast_stiffness: 100 kN/mm\nrail_ends: {ends}\n"
        );
        run_case(&CaseFile::from_yaml(&text, "test case").unwrap(), None).unwrap()
    };
    // (anywhere / zone, the ripple) for Q and Y: the ripple is the zone's
    // largest over the mean, along the zone, of the wheel it is on.
    let ratios = |out: &voidtrack::case::CaseOutput| {
        let r = &out.result;
        let [z0, z1] = out.summary.monitored_zone_m;
        [Quantity::WheelRailForce, Quantity::LateralForce].map(|q| {
            let zone = r.maxima.get(q).unwrap().value;
            let h = r.history.wheel(q);
            let anywhere = (h.iter().flatten()).fold(0.0f64, |a, v| a.max(v.abs()));
            let in_zone = |c: usize| {
                let x = out.wheels[c].0;
                (r.history.position.iter().zip(&h[c]))
                    .filter(move |(p, _)| (z0..=z1).contains(&(*p + x)))
                    .map(|(_, v)| v.abs())
            };
            let top = (0..h.len())
                .max_by(|&a, &b| {
                    let m = |c| in_zone(c).fold(0.0f64, f64::max);
                    m(a).total_cmp(&m(b))
                })
                .unwrap();
            let (sum, n) = in_zone(top).fold((0.0, 0), |(s, n), v| (s + v, n + 1));
            (anywhere / zone, zone / (sum / n as f64))
        })
    };
    let elastic = run("elastic");
    let pinned = run("pinned");
    let (e, p) = (ratios(&elastic), ratios(&pinned));
    let jumps = [Quantity::PadForce, Quantity::BallastForce].map(|q| largest_jump(&elastic, q));
    println!(
        "full mode, (anywhere / zone, ripple) for Q, Y: elastic {e:?}, pinned {p:?}; \
         elastic jumps {jumps:?}"
    );
    for (what, (outside, ripple)) in ["Q", "Y"].iter().zip(e) {
        assert!(
            outside < ripple && outside < 1.05,
            "elastic, {what}: {outside} times the zone's largest outside it, ripple {ripple}"
        );
    }
    assert!(p[0].0 > 2.0 && p[1].0 > 2.0, "pinned: {p:?}");
    for j in jumps {
        assert!(j < 0.01, "elastic ends: a sleeper-to-sleeper change of {j}");
    }
}

/// A force moving slowly (36 km/h) from 8 m before the section to beyond
/// it: the rail under it far out on the continuation is at the section's
/// mean level under it (within 0.5 %: the continuation's foundation is the
/// section's equivalent, `section_compliance`; smeared from the seats it
/// was 7 % stiffer), and nowhere from the continuation through the end
/// bay to the first sleepers does it leave the sleeper-passing band of the
/// middle of the section by more than 3 % (2.6 % measured, mid end bay).
#[test]
fn a_slow_load_finds_the_sections_level_on_the_continuation() {
    let case = "vehicle: load:107.5kN\nspeed: 36 km/h\nballast_stiffness: 100 kN/mm\nstart_position: -8 m\n";
    let out = run_case(&CaseFile::from_yaml(case, "test case").unwrap(), None).unwrap();
    let h = &out.result.history;
    let at = |lo: f64, hi: f64| -> Vec<f64> {
        (h.position.iter().zip(&h.rail_deflection[0]))
            .filter(|(x, _)| **x > lo && **x < hi)
            .map(|(_, w)| *w)
            .collect()
    };
    let mid = at(6.5, 13.0);
    let (lo, hi) = mid
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), w| (a.min(*w), b.max(*w)));
    let mean = mid.iter().sum::<f64>() / mid.len() as f64;
    let far = at(-8.0, -7.0);
    let far_mean = far.iter().sum::<f64>() / far.len() as f64;
    let near = at(-7.0, 1.3);
    let (nlo, nhi) = near
        .iter()
        .fold((f64::MAX, 0.0f64), |(a, b), w| (a.min(*w), b.max(*w)));
    println!(
        "rail under a slow load: section {:.4}..{:.4} mm (mean {:.4}), far {:.4} mm, near the end {:.4}..{:.4} mm",
        lo * 1e3,
        hi * 1e3,
        mean * 1e3,
        far_mean * 1e3,
        nlo * 1e3,
        nhi * 1e3
    );
    assert!(far.len() > 10 && mid.len() > 100);
    assert!(
        (far_mean / mean - 1.0).abs() < 0.005,
        "{far_mean} vs {mean}"
    );
    assert!(
        nlo > 0.97 * lo && nhi < 1.03 * hi,
        "{nlo}..{nhi} against {lo}..{hi}"
    );
}
