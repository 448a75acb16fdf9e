//! Support variability: the degradation loop over random ballast.
//!
//! A site's or study's `degradation:` section (or `degrade --variability
//! cov=0.3,samples=20,seed=1`) may ask for
//!
//! ```yaml
//! support_variability: {cov: 0.3, samples: 20, seed: 1}
//! ```
//!
//! Each sample multiplies the vertical ballast stiffness under every
//! sleeper end of the flexible section by an independent lognormal factor
//! `f` of mean 1 and coefficient of variation `cov`:
//!
//! ```text
//! ln f ~ N(μ, σ²),   σ² = ln(1 + cov²),   μ = −σ²/2
//! ```
//!
//! (`E f = exp(μ + σ²/2) = 1`, `Var f = (exp(σ²) − 1) (E f)² = cov²`), so
//! the mean stiffness is the site's. The factors enter the track model
//! ([`crate::track::TrackOptions::ballast_factors`]: the ballast spring of
//! each end, its gap element and its recorded force; the ballast damping
//! stays the mean stiffness's, an assumption) and the rest state
//! ([`super::rest::Beam::rest_varied`]). Sample `i`'s factors come from
//! its own generator, PCG-64 seeded with the SHA-256 of `(seed, i)`, in
//! the order sleeper 0 left, sleeper 0 right, sleeper 1 left, ...: a
//! sample does not depend on the others, on their order or on the number
//! of threads.
//!
//! Every sample runs the same loop as the mean support (its own step
//! sequence). The samples are run as the sweep runs cases (its
//! [`Shard`] and build fingerprint [`crate::pipeline::plan::BUILD`]):
//! in parallel on rayon's pool, each finished sample written atomically to
//! `samples/sample-NNNN.json` ([`crate::fsio`]) and skipped on a rerun when
//! its key (build, site, loop settings, cov, seed, index) matches, so a
//! killed run keeps its finished samples; `degrade --shard K/N` runs the
//! samples `i` with `i mod N = K − 1` only (a rerun without `--shard`
//! then runs what is left and collects them).
//!
//! # Percentiles
//!
//! The times to intervention (each sleeper's first date at the void
//! threshold, the standard breach, the limit exceedance, the level alert)
//! are summarised over the samples by the nearest-rank percentile: `P_q`
//! is the `⌈q n⌉`-th smallest of the `n` samples' tonnages, a sample where
//! the event does not happen within the horizon ranking after every one
//! where it does. `P_q` is therefore `null` ("beyond the horizon") exactly
//! when fewer than `⌈q n⌉` samples reach the event within the horizon:
//! P90 is null when more than 10 % of the samples never reach it, P50 when
//! half or more do not (`reached` counts the samples that do).

use super::setup::{Options, from_site};
use super::{Degradation, DegradeError, Event, FirstIneffective, Outcome};
use crate::config::ConfigError;
use crate::pipeline::site::Site;
use crate::pipeline::sweep::Shard;
use polars::prelude::*;
use rand::SeedableRng;
use rand_distr::{Distribution, LogNormal};
use rand_pcg::Pcg64;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The largest coefficient of variation accepted (the factors' spread at
/// 1.0 already puts 5 % of the ends below a third of the mean stiffness).
pub const MAX_COV: f64 = 1.0;

/// The largest number of samples accepted.
pub const MAX_SAMPLES: usize = 1000;

/// The samples' folder in a degradation's output folder.
pub const SAMPLES_DIR: &str = "samples";

/// `support_variability: {cov, samples, seed}`.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Variability {
    /// Coefficient of variation of the ballast stiffness per sleeper end,
    /// 0..=[`MAX_COV`].
    pub cov: f64,
    /// Samples, 1..=[`MAX_SAMPLES`].
    pub samples: usize,
    /// Seed of the samples.
    pub seed: u64,
}

impl Variability {
    /// Checks the ranges, naming `field` (e.g.
    /// `degradation.support_variability`) of `origin`.
    pub fn check(&self, origin: &str, field: &str) -> Result<(), ConfigError> {
        let mut c = crate::config::Checker::new(origin);
        if !(self.cov.is_finite() && (0.0..=MAX_COV).contains(&self.cov)) {
            c.fail(
                &format!("{field}.cov"),
                format!(
                    "the coefficient of variation must be between 0 and {MAX_COV}; got {}",
                    self.cov
                ),
            );
        }
        if !(1..=MAX_SAMPLES).contains(&self.samples) {
            c.fail(
                &format!("{field}.samples"),
                format!(
                    "the number of samples must be between 1 and {MAX_SAMPLES}; got {}",
                    self.samples
                ),
            );
        }
        c.finish()
    }

    /// Parses `--variability cov=0.3,samples=20,seed=1` (`seed` optional,
    /// default 1) and checks it.
    pub fn parse_flag(text: &str) -> Result<Variability, ConfigError> {
        let bad = |m: String| ConfigError::new("--variability", "variability", m);
        let (mut cov, mut samples, mut seed) = (None, None, 1u64);
        for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
            let (k, v) = part.split_once('=').ok_or_else(|| {
                bad(format!(
                    "`{part}`: give key=value, e.g. cov=0.3,samples=20,seed=1"
                ))
            })?;
            let num = |what: &str| bad(format!("`{part}`: {what}"));
            match k.trim() {
                "cov" => cov = Some(v.trim().parse().map_err(|_| num("a number"))?),
                "samples" => samples = Some(v.trim().parse().map_err(|_| num("a whole number"))?),
                "seed" => seed = v.trim().parse().map_err(|_| num("a whole number >= 0"))?,
                other => {
                    return Err(bad(format!(
                        "`{other}` is not a key: cov, samples and seed are"
                    )));
                }
            }
        }
        let v = Variability {
            cov: cov.ok_or_else(|| bad("give cov=, e.g. cov=0.3,samples=20,seed=1".into()))?,
            samples: samples
                .ok_or_else(|| bad("give samples=, e.g. cov=0.3,samples=20,seed=1".into()))?,
            seed,
        };
        v.check("--variability", "variability")?;
        Ok(v)
    }

    /// `σ = sqrt(ln(1 + cov²))`.
    pub fn sigma(&self) -> f64 {
        self.cov.mul_add(self.cov, 1.0).ln().sqrt()
    }

    /// `μ = −σ²/2` (the factors' mean is 1).
    pub fn mu(&self) -> f64 {
        -0.5 * self.sigma().powi(2)
    }

    /// Sample `index`'s stiffness factors for `n` sleepers `[left, right]`.
    pub fn factors(&self, index: usize, n: usize) -> Vec<[f64; 2]> {
        let mut h = Sha256::new();
        h.update(b"voidtrack support_variability");
        h.update(self.seed.to_le_bytes());
        h.update((index as u64).to_le_bytes());
        let mut rng = Pcg64::from_seed(h.finalize().into());
        let d = LogNormal::new(self.mu(), self.sigma()).expect("a checked cov gives a valid sigma");
        (0..n)
            .map(|_| {
                let l = d.sample(&mut rng);
                [l, d.sample(&mut rng)]
            })
            .collect()
    }
}

impl Degradation {
    /// Puts the ballast stiffness factors `f` (per section sleeper `[left,
    /// right]`) under every passage and the rest state.
    pub fn set_factors(&mut self, f: Vec<[f64; 2]>) {
        for (_, r) in self.runners.iter_mut() {
            r.setup.options.ballast_factors = f.clone();
        }
        self.factors = f;
    }
}

/// What a sample keeps (`samples/sample-NNNN.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SampleOutcome {
    /// What the sample was computed from (a hash): a file whose key
    /// differs is run again.
    pub key: String,
    /// Its index.
    pub sample: usize,
    /// Loop steps.
    pub steps: usize,
    /// The sleepers at the void threshold within the horizon.
    pub first_ineffective: Vec<FirstIneffective>,
    /// The standard breach.
    pub standard_breach: Option<Event>,
    /// The limit exceedance.
    pub limit_exceeded: Option<Event>,
    /// The level alert.
    pub level_alert: Option<Event>,
    /// The stiffness factors per section sleeper `[left, right]`.
    pub factors: Vec<[f64; 2]>,
}

/// A time, years and MGT from now.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct When {
    /// Years.
    pub years: f64,
    /// MGT.
    pub mgt: f64,
}

/// P10/P50/P90 of an event over the samples (`null`: beyond the horizon).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Percentiles {
    /// 10th percentile.
    pub p10: Option<When>,
    /// Median.
    pub p50: Option<When>,
    /// 90th percentile.
    pub p90: Option<When>,
    /// Samples where the event happens within the horizon.
    pub reached: usize,
}

/// A sleeper's first date at the void threshold over the samples.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SleeperPercentiles {
    /// Index in the stretch.
    pub sleeper: usize,
    /// Its percentiles.
    #[serde(flatten)]
    pub percentiles: Percentiles,
}

/// `variability` of `degrade --json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VariabilitySummary {
    /// Coefficient of variation.
    pub cov: f64,
    /// Samples.
    pub samples: usize,
    /// Seed.
    pub seed: u64,
    /// Of them run now (the others were finished earlier).
    pub ran: usize,
    /// How a percentile treats the samples that do not reach an event.
    pub percentile_rule: String,
    /// Each stretch sleeper that reaches the void threshold in at least one
    /// sample.
    pub first_ineffective: Vec<SleeperPercentiles>,
    /// The standard breach.
    pub standard_breach: Percentiles,
    /// The limit exceedance.
    pub limit_exceeded: Percentiles,
    /// The level alert.
    pub level_alert: Percentiles,
}

/// The nearest-rank P10/P50/P90 of tonnages (`None`: not within the
/// horizon), `mgt_per_year` to give the years.
pub fn percentiles(values: &[Option<f64>], mgt_per_year: f64) -> Percentiles {
    let mut v: Vec<f64> = values.iter().map(|x| x.unwrap_or(f64::INFINITY)).collect();
    v.sort_by(f64::total_cmp);
    let n = v.len();
    let at = |q: f64| {
        let rank = ((q * n as f64).ceil() as usize).clamp(1, n.max(1));
        v.get(rank - 1)
            .copied()
            .filter(|x| x.is_finite())
            .map(|mgt| When {
                years: mgt / mgt_per_year,
                mgt,
            })
    };
    Percentiles {
        p10: at(0.1),
        p50: at(0.5),
        p90: at(0.9),
        reached: values.iter().flatten().count(),
    }
}

/// The key of sample `index` of `v` for `site` under `o`.
fn key(site: &Site, o: &Options, v: &Variability, index: usize) -> String {
    let mut file = site.file.clone();
    file.degradation = None;
    let text = format!(
        "{}\n{}\n{:?}\n{}\n{:?}\n{}\n{:?}\ncov {:?} seed {} sample {index}",
        crate::pipeline::plan::BUILD,
        serde_yaml::to_string(&file).expect("a site serialises"),
        o.traffic,
        o.years,
        o.law,
        o.max_increment,
        o.case,
        v.cov,
        v.seed,
    );
    let h = Sha256::digest(text.as_bytes());
    h.iter().map(|b| format!("{b:02x}")).collect()
}

/// The file of sample `index` in `dir`.
pub fn sample_file(dir: &Path, index: usize) -> PathBuf {
    dir.join(SAMPLES_DIR)
        .join(format!("sample-{index:04}.json"))
}

/// Sample `index`'s finished file with key `key`, if there is one.
fn finished(dir: &Path, index: usize, key: &str) -> Option<SampleOutcome> {
    let text = std::fs::read_to_string(sample_file(dir, index)).ok()?;
    let s: SampleOutcome = serde_json::from_str(&text).ok()?;
    (s.key == key && s.sample == index).then_some(s)
}

/// Runs sample `index` and writes its file.
fn run_one(
    site: &Site,
    o: &Options,
    v: &Variability,
    index: usize,
    dir: &Path,
) -> Result<SampleOutcome, DegradeError> {
    let mut d = from_site(site, o)?;
    let f = v.factors(index, d.runners[0].1.sleepers());
    d.set_factors(f.clone());
    let out = d.run(&mut |_, _| {})?;
    let s = SampleOutcome {
        key: key(site, o, v, index),
        sample: index,
        steps: out.steps,
        first_ineffective: out.first_ineffective,
        standard_breach: out.standard_breach,
        limit_exceeded: out.limit_exceeded,
        level_alert: out.level_alert,
        factors: f,
    };
    let json = serde_json::to_string_pretty(&s).expect("a sample serialises");
    crate::fsio::write_atomic(&sample_file(dir, index), |w| w.write_all(json.as_bytes()))?;
    // The sample as a rerun reads it (JSON's decimal floats may differ from
    // the computed ones in the last bit): a resumed run's summary is then
    // the uninterrupted one's.
    Ok(serde_json::from_str(&json).expect("a sample reads back"))
}

/// What [`run_samples`] did.
#[derive(Clone, Debug)]
pub struct SampleRun {
    /// The samples of the shard, finished (now or earlier), by index.
    pub samples: Vec<SampleOutcome>,
    /// Of them run now.
    pub ran: usize,
}

/// Runs the samples of `shard` of `v` for `site` under `o` into `dir`
/// (skipping those finished earlier), in parallel; `done(index)` as each
/// finishes. A failed sample fails the run once the others have finished
/// (theirs are written).
pub fn run_samples(
    site: &Site,
    o: &Options,
    v: &Variability,
    dir: &Path,
    shard: Shard,
    done: &(dyn Fn(usize) + Sync),
) -> Result<SampleRun, DegradeError> {
    let ours: Vec<usize> = (0..v.samples).filter(|&i| shard.holds(i)).collect();
    let prior: Vec<Option<SampleOutcome>> = ours
        .iter()
        .map(|&i| finished(dir, i, &key(site, o, v, i)))
        .collect();
    let todo: Vec<usize> = ours
        .iter()
        .zip(&prior)
        .filter(|(_, p)| p.is_none())
        .map(|(&i, _)| i)
        .collect();
    let fresh: Vec<Result<SampleOutcome, DegradeError>> = todo
        .par_iter()
        .map(|&i| {
            let r = run_one(site, o, v, i, dir);
            done(i);
            r
        })
        .collect();
    let mut samples: Vec<SampleOutcome> = prior.into_iter().flatten().collect();
    for r in fresh {
        samples.push(r?);
    }
    samples.sort_by_key(|s| s.sample);
    Ok(SampleRun {
        samples,
        ran: todo.len(),
    })
}

/// The summary of every sample (`stretch`: the stretch's sleepers).
pub fn summary(
    v: &Variability,
    run: &SampleRun,
    stretch: usize,
    mgt_per_year: f64,
) -> VariabilitySummary {
    let s = &run.samples;
    let ev = |f: &dyn Fn(&SampleOutcome) -> Option<f64>| {
        percentiles(&s.iter().map(f).collect::<Vec<_>>(), mgt_per_year)
    };
    let first_ineffective = (0..stretch)
        .map(|j| SleeperPercentiles {
            sleeper: j,
            percentiles: ev(&|x| first_at(x, j)),
        })
        .filter(|p| p.percentiles.reached > 0)
        .collect();
    VariabilitySummary {
        cov: v.cov,
        samples: v.samples,
        seed: v.seed,
        ran: run.ran,
        percentile_rule: "nearest rank over the samples, a sample that does not reach the event within the horizon ranking last: P_q is null (beyond the horizon) when fewer than ceil(q n) samples reach it".into(),
        first_ineffective,
        standard_breach: ev(&|x| x.standard_breach.as_ref().map(|e| e.mgt)),
        limit_exceeded: ev(&|x| x.limit_exceeded.as_ref().map(|e| e.mgt)),
        level_alert: ev(&|x| x.level_alert.as_ref().map(|e| e.mgt)),
    }
}

fn first_at(s: &SampleOutcome, sleeper: usize) -> Option<f64> {
    s.first_ineffective
        .iter()
        .find(|f| f.sleeper == sleeper)
        .map(|f| f.mgt)
}

/// The per-sample outcomes as a table (`variability.parquet`): one row per
/// sample and event (`first_ineffective` once per stretch sleeper),
/// `years` and `mgt` null when the event does not happen within the
/// horizon. Columns: `sample, steps, event, sleeper, years, mgt`.
pub fn table(run: &SampleRun, stretch: usize, mgt_per_year: f64) -> PolarsResult<DataFrame> {
    let (mut sample, mut steps, mut event, mut sleeper) = (vec![], vec![], vec![], vec![]);
    let (mut years, mut mgt) = (vec![], vec![]);
    for s in &run.samples {
        let mut row = |e: &'static str, j: Option<u32>, t: Option<f64>| {
            sample.push(s.sample as u32);
            steps.push(s.steps as u32);
            event.push(e);
            sleeper.push(j);
            years.push(t.map(|t| t / mgt_per_year));
            mgt.push(t);
        };
        for j in 0..stretch {
            row("first_ineffective", Some(j as u32), first_at(s, j));
        }
        row(
            "standard_breach",
            None,
            s.standard_breach.as_ref().map(|e| e.mgt),
        );
        row(
            "limit_exceeded",
            None,
            s.limit_exceeded.as_ref().map(|e| e.mgt),
        );
        row("level_alert", None, s.level_alert.as_ref().map(|e| e.mgt));
    }
    df!(
        "sample" => sample,
        "steps" => steps,
        "event" => event,
        "sleeper" => sleeper,
        "years" => years,
        "mgt" => mgt,
    )
}

/// When `o` asks for support variability: runs every sample of it for
/// `site` into `dir` (those finished earlier kept), writes
/// `variability.parquet` and `.csv` there and puts the summary into
/// `outcome`; `done(index)` as each sample finishes.
pub fn attach(
    site: &Site,
    o: &Options,
    d: &Degradation,
    outcome: &mut Outcome,
    dir: &Path,
    done: &(dyn Fn(usize) + Sync),
) -> Result<(), DegradeError> {
    let Some(v) = &o.variability else {
        return Ok(());
    };
    let run = run_samples(site, o, v, dir, Shard::ALL, done)?;
    let (n, rate) = (d.stretch.len(), d.traffic.mgt_per_year());
    let path = dir.join("variability.parquet");
    let mut df = table(&run, n, rate).map_err(|e| crate::table::TableError::Polars {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    crate::table::write_parquet(&path, &mut df)?;
    crate::table::write_csv(&dir.join("variability.csv"), &mut df)?;
    outcome.variability = Some(summary(v, &run, n, rate));
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_factors_are_lognormal_with_mean_one_and_the_asked_cov() {
        // 2 × 20 000 factors: the sample mean's standard error is cov/200
        // (0.0015 at 0.3), the log's sample deviation's 0.35 % of σ, the
        // sample cov's under 0.8 % of cov (the lognormal's kurtosis at
        // cov 0.6). The wrong formulas fail: σ = cov instead of
        // sqrt(ln(1 + cov²)) is 2.2 % off σ at cov 0.3 and gives a cov
        // 10 % high at 0.6; μ = ln m without −σ²/2 moves the mean by
        // 4.5 % at 0.3.
        for cov in [0.1, 0.3, 0.6] {
            let v = Variability {
                cov,
                samples: 1,
                seed: 7,
            };
            let f: Vec<f64> = v.factors(0, 20_000).into_iter().flatten().collect();
            let n = f.len() as f64;
            let mean = f.iter().sum::<f64>() / n;
            let var = f.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
            let got = var.sqrt() / mean;
            assert!(
                (mean - 1.0).abs() < 5.0 * cov / n.sqrt(),
                "cov {cov}: mean {mean}"
            );
            assert!((got - cov).abs() < 0.03 * cov, "cov {cov}: {got}");
            // The logs are normal with σ² = ln(1 + cov²).
            let logs: Vec<f64> = f.iter().map(|x| x.ln()).collect();
            let lm = logs.iter().sum::<f64>() / n;
            let ls = (logs.iter().map(|x| (x - lm).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
            assert!(
                (ls - v.sigma()).abs() < 0.012 * v.sigma(),
                "{ls} vs {}",
                v.sigma()
            );
            assert!(
                (lm - v.mu()).abs() < 5.0 * v.sigma() / n.sqrt(),
                "{lm} vs {}",
                v.mu()
            );
        }
        let none = Variability {
            cov: 0.0,
            samples: 1,
            seed: 1,
        };
        assert!(none.factors(3, 10).iter().flatten().all(|&f| f == 1.0));
    }

    #[test]
    fn a_seed_and_an_index_fix_the_factors() {
        let v = |seed| Variability {
            cov: 0.3,
            samples: 20,
            seed,
        };
        assert_eq!(v(1).factors(4, 50), v(1).factors(4, 50));
        assert_ne!(v(1).factors(4, 50), v(2).factors(4, 50));
        assert_ne!(v(1).factors(4, 50), v(1).factors(5, 50));
        // A longer section extends the same stream.
        assert_eq!(v(1).factors(4, 60)[..50], v(1).factors(4, 50)[..]);
    }

    #[test]
    fn percentiles_rank_the_samples_beyond_the_horizon_last() {
        let t: Vec<Option<f64>> = (1..=10).map(|k| Some(k as f64)).collect();
        let p = percentiles(&t, 2.0);
        assert_eq!(p.p10.unwrap().mgt, 1.0);
        assert_eq!(p.p50.unwrap().mgt, 5.0);
        assert_eq!(p.p90.unwrap().mgt, 9.0);
        assert_eq!(p.p90.unwrap().years, 4.5);
        // Two of ten never reach it: P90 is beyond the horizon, P50 not.
        let mut t2 = t.clone();
        t2[3] = None;
        t2[7] = None;
        let p = percentiles(&t2, 1.0);
        assert_eq!((p.p50.unwrap().mgt, p.p90, p.reached), (6.0, None, 8));
        // One of ten: the 9th of ten is still reached.
        let mut t1 = t.clone();
        t1[0] = None;
        assert_eq!(percentiles(&t1, 1.0).p90.unwrap().mgt, 10.0);
    }

    #[test]
    fn bad_variability_is_refused_naming_the_field() {
        let e = Variability::parse_flag("cov=1.5,samples=20")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("variability.cov") && e.contains("between 0 and 1"),
            "{e}"
        );
        let e = Variability::parse_flag("cov=0.3,samples=0")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("variability.samples") && e.contains("1000"),
            "{e}"
        );
        let e = Variability::parse_flag("cov=0.3").unwrap_err().to_string();
        assert!(e.contains("samples="), "{e}");
        let e = Variability::parse_flag("cov=0.3,samples=2,sed=4")
            .unwrap_err()
            .to_string();
        assert!(e.contains("`sed`"), "{e}");
        let v = Variability::parse_flag("cov=0.3, samples=20, seed=4").unwrap();
        assert_eq!((v.cov, v.samples, v.seed), (0.3, 20, 4));
        let v = Variability {
            cov: -0.1,
            samples: 2000,
            seed: 1,
        };
        let e = v
            .check("site.yaml", "degradation.support_variability")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("site.yaml") && e.contains("degradation.support_variability.cov"),
            "{e}"
        );
    }
}
