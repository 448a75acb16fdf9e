//! Ballast settlement laws as data (`standards/settlement-laws.yaml`): the
//! settlement of one sleeper end per load cycle from the peak ballast force
//! of each axle, with the law's history.
//!
//! The two time-hardening laws multiply a force factor
//!
//! ```text
//! φ(F) = (F / F_ref)^m   for F > F_th,   0 otherwise
//! ```
//!
//! by their dependence on the cycles already carried:
//!
//! - `sato` (Sato 1995): `y(N) = φ(F) [γ (1 − e^(−αN)) + βN]`, time
//!   hardening: a block of `ΔN` cycles from `N₀` adds
//!   `φ̄ [g(N₀ + ΔN) − g(N₀)]` with `g` the bracket and `φ̄` the mean factor
//!   of the cycles in the block (interleaved axles);
//! - `shenton` (Shenton 1985): `g(N) = k₁ N^0.2 + k₂ N`, the same way.
//!
//! (Sato's and Shenton's curves are in the number of cycles alone; the
//! force factor is this program's assumption, labelled in the YAML.)
//!
//! - `varandas` (Varandas et al. 2014), the settlement of load cycle `n`:
//!
//! ```text
//! u_n = γ / M · ∫_0^F̄n F^α (h(F) + 1)^(−β) dF,
//! M   = F₀^(α+1) / (α+1) · Σ_{k=1..N₀} k^(−β)
//! ```
//!
//!   with `h(F)` the number of earlier cycles at this end with an amplitude
//!   `≥ F` (the end keeps the exact amplitude of every cycle) and
//!   `γ` the settlement of the reference test (`N₀` cycles at `F₀`).
//!   Under a constant force `u(N) = γ (F/F₀)^(α+1) S(N) / S(N₀)` with
//!   `S(N) = Σ_{k=1..N} k^(−β)`: a load above all earlier ones settles as
//!   on fresh ballast over the band above them, a load below them little.
//!
//! A block of `P` passages, each with axle forces `F_1..F_a`, adds for the
//! Varandas law `γ/M ∫_0^max F_j c(F) F^α Σ_{p=0..P−1} (h₀(F) + 1 +
//! c(F) p)^(−β) dF`, `c(F)` the number of the passage's axles with a force
//! `≥ F` (a passage's axles counted together): exact over the bands where
//! `h₀` and `c` are constant (between the amplitudes carried and the axle
//! forces), the sum over
//! `p` exact while `h₀ + 1 + c p < ` [`EXACT_RATIO`]` · c` and by the
//! midpoint rule (`∫` over `[p − ½, p + ½]`, relative error below 2e-5 per
//! term) beyond.

use crate::config::{ConfigError, parse_yaml};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The shipped laws (repository path, text).
pub const LAWS_FILE: (&str, &str) = (
    "standards/settlement-laws.yaml",
    include_str!(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/standards/settlement-laws.yaml"
    )),
);

/// The terms of a power sum `Σ (n₀ + c p)^(−β)` are summed one by one
/// while `n₀ + c p < EXACT_RATIO · c`, by the midpoint integral beyond.
pub const EXACT_RATIO: f64 = 64.0;

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LawsFile {
    #[allow(dead_code)]
    name: String,
    #[allow(dead_code)]
    title: String,
    default: String,
    laws: Vec<LawSpec>,
}

#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LawSpec {
    name: String,
    title: String,
    equation: String,
    source: String,
    parameters: BTreeMap<String, Parameter>,
}

/// One parameter of a law as written.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// The value in `unit`.
    pub value: f64,
    /// Its unit.
    pub unit: String,
    /// The documented range `[min, max]`.
    pub range: [f64; 2],
    /// Where the value comes from.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub source: Option<String>,
    /// The assumption behind it, where the literature is silent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub assumption: Option<String>,
}

/// How a law depends on the cycles already carried.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// Sato (1995): `γ (1 − e^(−αN)) + βN`, mm.
    Sato {
        /// Initial consolidation, mm.
        gamma: f64,
        /// Its rate, 1/cycle.
        alpha: f64,
        /// Long-term settlement, mm/cycle.
        beta: f64,
    },
    /// Shenton (1985): `k₁ N^0.2 + k₂ N`, mm.
    Shenton {
        /// mm.
        k1: f64,
        /// mm/cycle.
        k2: f64,
    },
    /// Varandas et al. (2014): `γ/M ∫_0^F̄ F^α (h(F) + 1)^(−β) dF` per
    /// cycle, mm.
    Varandas {
        /// Load amplitude exponent.
        alpha: f64,
        /// History exponent.
        beta: f64,
        /// Settlement of the reference test, mm.
        gamma: f64,
        /// `S(N₀) = Σ_{k=1..N₀} k^(−β)`, `N₀` the reference test's cycles.
        s_ref: f64,
    },
}

/// A settlement law, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct Law {
    /// Its name (`--law`).
    pub name: String,
    /// One line.
    pub title: String,
    /// The equation in words.
    pub equation: String,
    /// The source.
    pub source: String,
    /// The parameters as written.
    pub parameters: BTreeMap<String, Parameter>,
    /// The cycle dependence.
    pub kind: Kind,
    /// Reference force, N.
    pub force_ref: f64,
    /// Force exponent.
    pub exponent: f64,
    /// Threshold force, N.
    pub threshold: f64,
}

/// The laws of a file, and its default.
#[derive(Clone, Debug)]
pub struct Laws {
    /// The file.
    pub origin: String,
    /// The default law's name.
    pub default: String,
    /// The laws in file order.
    pub laws: Vec<Law>,
}

impl Laws {
    /// The shipped laws.
    pub fn shipped() -> Laws {
        Laws::parse(LAWS_FILE.1, LAWS_FILE.0).expect("the shipped settlement laws are valid")
    }

    /// Parses and validates a laws file: every parameter within its
    /// documented range, the parameters each kind needs and no others.
    pub fn parse(text: &str, origin: &str) -> Result<Laws, ConfigError> {
        let f: LawsFile = parse_yaml(text, origin)?;
        let mut laws = Vec::new();
        for (i, spec) in f.laws.into_iter().enumerate() {
            laws.push(law(spec, origin, i)?);
        }
        if !laws.iter().any(|l| l.name == f.default) {
            return Err(ConfigError::new(
                origin,
                "default",
                format!("`{}` is not one of the laws ({})", f.default, names(&laws)),
            ));
        }
        Ok(Laws {
            origin: origin.into(),
            default: f.default,
            laws,
        })
    }

    /// The law called `name` (the default when `None`).
    pub fn get(&self, name: Option<&str>) -> Result<&Law, ConfigError> {
        let name = name.unwrap_or(&self.default);
        self.laws.iter().find(|l| l.name == name).ok_or_else(|| {
            ConfigError::new(
                "--law",
                "law",
                format!(
                    "no settlement law `{name}` in {}; the laws are: {}",
                    self.origin,
                    names(&self.laws)
                ),
            )
        })
    }
}

fn names(laws: &[Law]) -> String {
    laws.iter()
        .map(|l| l.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

fn law(spec: LawSpec, origin: &str, i: usize) -> Result<Law, ConfigError> {
    let at = |field: &str| format!("laws[{i}].{field}");
    let kind_name = spec.name.split('-').next().unwrap_or("").to_string();
    let needs: &[&str] = match kind_name.as_str() {
        "sato" => &["gamma", "alpha", "beta", "exponent", "threshold"],
        "shenton" => &["k1", "k2", "exponent", "threshold"],
        "varandas" => &["alpha", "beta", "gamma", "n_ref"],
        _ => {
            return Err(ConfigError::new(
                origin,
                at("name"),
                format!(
                    "`{}`: a law's name starts with its kind: sato-..., shenton-... or varandas-...",
                    spec.name
                ),
            ));
        }
    };
    let common = ["force_ref"];
    for (name, p) in &spec.parameters {
        let path = at(&format!("parameters.{name}.value"));
        if !needs.contains(&name.as_str()) && !common.contains(&name.as_str()) {
            return Err(ConfigError::new(
                origin,
                at(&format!("parameters.{name}")),
                format!(
                    "not a parameter of a {kind_name} law (it has {} and {})",
                    needs.join(", "),
                    common.join(", ")
                ),
            ));
        }
        let [lo, hi] = p.range;
        if !(p.value.is_finite() && p.value >= lo && p.value <= hi) {
            return Err(ConfigError::new(
                origin,
                path,
                format!(
                    "{} {} is outside the documented range [{lo}, {hi}] {}",
                    p.value, p.unit, p.unit
                ),
            ));
        }
        if p.source.is_none() && p.assumption.is_none() {
            return Err(ConfigError::new(
                origin,
                at(&format!("parameters.{name}")),
                "give its `source`, or the `assumption` behind it",
            ));
        }
    }
    let get = |name: &str| -> Result<f64, ConfigError> {
        spec.parameters
            .get(name)
            .map(|p| p.value)
            .ok_or_else(|| ConfigError::new(origin, at(&format!("parameters.{name}")), "missing"))
    };
    let kind = match kind_name.as_str() {
        "sato" => Kind::Sato {
            gamma: get("gamma")?,
            alpha: get("alpha")?,
            beta: get("beta")?,
        },
        "shenton" => Kind::Shenton {
            k1: get("k1")?,
            k2: get("k2")?,
        },
        _ => {
            let beta = get("beta")?;
            Kind::Varandas {
                alpha: get("alpha")?,
                beta,
                gamma: get("gamma")?,
                s_ref: power_sum(1.0, 1.0, get("n_ref")?.round(), beta),
            }
        }
    };
    let force_ref = get("force_ref")? * 1e3;
    // The Varandas law has no threshold; its constant-amplitude force
    // factor is (F/F₀)^(α+1).
    let (threshold, exponent) = match kind {
        Kind::Varandas { alpha, .. } => (0.0, alpha + 1.0),
        _ => (get("threshold")? * 1e3, get("exponent")?),
    };
    if threshold >= force_ref {
        return Err(ConfigError::new(
            origin,
            at("parameters.threshold.value"),
            "must be below force_ref",
        ));
    }
    Ok(Law {
        name: spec.name,
        title: spec.title,
        equation: spec.equation,
        source: spec.source,
        parameters: spec.parameters,
        kind,
        force_ref,
        exponent,
        threshold,
    })
}

/// What one sleeper end remembers of the cycles it has carried.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EndHistory {
    /// Cycles carried.
    pub cycles: f64,
    /// Cycles carried per amplitude (the exact peak force, N, keyed by its
    /// bits: the order of positive floats): the Varandas law's history.
    ///
    /// The amplitudes are kept exactly, not in bins: under the law a band
    /// of force above every earlier cycle settles as fresh ballast, about
    /// `(h + 1)^β` (≈ 1900 at `h` = 10⁴, β 0.82) times faster per newton
    /// than the bands below it, so rounding a slowly rising force up to a
    /// 0.1 kN bin edge hid that band's settlement by an amount that grew
    /// as the loop's steps got shorter: one of the two reasons why the
    /// tonnage to a void threshold moved by 6 to 8 % at every halving of
    /// the step bound instead of converging (the other, fractions of a
    /// passage on young ballast, is the loop's: `run.rs`).
    amplitudes: BTreeMap<u64, f64>,
}

impl EndHistory {
    /// Cycles carried with a force `>= f`.
    pub fn cycles_at_least(&self, f: f64) -> f64 {
        self.amplitudes
            .range(f.max(0.0).to_bits()..)
            .map(|(_, n)| n)
            .sum()
    }

    /// The bands of `[0, top)` over which `h(F)` is constant, with its
    /// value: `(from, to, h)` in ascending order, split at each amplitude
    /// carried and at `cuts`.
    fn bands(&self, top: f64, cuts: &[f64]) -> Vec<(f64, f64, f64)> {
        let mut edges: Vec<f64> = self
            .amplitudes
            .keys()
            .map(|&b| f64::from_bits(b))
            .chain(cuts.iter().copied())
            .filter(|&e| e > 0.0 && e < top)
            .collect();
        edges.push(top);
        edges.sort_by(f64::total_cmp);
        edges.dedup();
        let total: f64 = self.amplitudes.values().sum();
        let mut below = 0.0;
        let mut amps = self.amplitudes.iter().peekable();
        let mut from = 0.0;
        let mut out = Vec::with_capacity(edges.len());
        for to in edges {
            // Cycles with an amplitude below the band's top (so below the
            // whole band: every amplitude is an edge).
            while let Some(&(&k, &n)) = amps.peek() {
                if f64::from_bits(k) < to {
                    below += n;
                    amps.next();
                } else {
                    break;
                }
            }
            out.push((from, to, total - below));
            from = to;
        }
        out
    }

    /// Records `passages` passages with axle forces `forces`.
    pub fn add(&mut self, forces: &[f64], passages: f64) {
        self.cycles += passages * forces.len() as f64;
        for &f in forces {
            *self.amplitudes.entry(f.max(0.0).to_bits()).or_default() += passages;
        }
    }
}

impl Law {
    /// The force factor `φ(F)`.
    pub fn factor(&self, f: f64) -> f64 {
        if f <= self.threshold || f <= 0.0 {
            0.0
        } else {
            (f / self.force_ref).powf(self.exponent)
        }
    }

    /// The settlement, mm, under a constant peak force `f` after `n`
    /// cycles from fresh ballast: the closed form.
    pub fn closed_form(&self, f: f64, n: u64) -> f64 {
        let phi = self.factor(f);
        match self.kind {
            Kind::Varandas {
                beta, gamma, s_ref, ..
            } => gamma * phi * (1..=n).map(|k| (k as f64).powf(-beta)).sum::<f64>() / s_ref,
            _ => phi * self.cycle_curve(n as f64),
        }
    }

    /// The time-hardening laws' cycle curve `g(N)`, mm.
    fn cycle_curve(&self, n: f64) -> f64 {
        match self.kind {
            Kind::Sato { gamma, alpha, beta } => gamma * (-(-alpha * n).exp_m1()) + beta * n,
            Kind::Shenton { k1, k2 } => k1 * n.powf(0.2) + k2 * n,
            Kind::Varandas { .. } => unreachable!("the Varandas law is not time hardening"),
        }
    }

    /// The settlement, mm, of an end with history `h` over `passages`
    /// passages (real: a block) with the axle forces `forces`, N.
    pub fn increment(&self, h: &EndHistory, forces: &[f64], passages: f64) -> f64 {
        if forces.is_empty() || passages <= 0.0 {
            return 0.0;
        }
        self.increment_prepared(&self.prepare(h, forces), passages)
    }

    /// What [`Law::increment`] needs of `h` and `forces` whatever the
    /// number of passages.
    pub fn prepare(&self, h: &EndHistory, forces: &[f64]) -> Prepared {
        if forces.is_empty() {
            return Prepared::Nothing;
        }
        match self.kind {
            Kind::Varandas { alpha, beta, .. } => {
                let top = forces.iter().copied().fold(0.0, f64::max);
                let e = alpha + 1.0;
                let scaled = |f: f64| (f / self.force_ref).powf(e);
                Prepared::Bands(
                    h.bands(top, forces)
                        .into_iter()
                        .filter_map(|(a, b, h0)| {
                            let c = forces.iter().filter(|&&g| g >= b).count() as f64;
                            (c > 0.0).then(|| {
                                (
                                    c * (scaled(b) - scaled(a)),
                                    PowerSum::new(1.0 + h0, c, beta),
                                )
                            })
                        })
                        .collect(),
                )
            }
            _ => Prepared::Hardening {
                phi: forces.iter().map(|&f| self.factor(f)).sum::<f64>() / forces.len() as f64,
                axles: forces.len() as f64,
                cycles: h.cycles,
            },
        }
    }

    /// [`Law::increment`] over `passages` passages from what
    /// [`Law::prepare`] kept: the same arithmetic in the same order.
    pub fn increment_prepared(&self, p: &Prepared, passages: f64) -> f64 {
        if passages <= 0.0 {
            return 0.0;
        }
        match (p, self.kind) {
            (Prepared::Nothing, _) => 0.0,
            (Prepared::Bands(bands), Kind::Varandas { gamma, s_ref, .. }) => {
                bands.iter().map(|(w, ps)| w * ps.at(passages)).sum::<f64>() * gamma / s_ref
            }
            (&Prepared::Hardening { phi, axles, cycles }, _) => {
                let dn = passages * axles;
                phi * (self.cycle_curve(cycles + dn) - self.cycle_curve(cycles))
            }
            (Prepared::Bands(_), _) => unreachable!("bands are prepared by a Varandas law"),
        }
    }
}

/// One end's law for one vehicle's axle forces over a step, prepared for
/// many block lengths ([`Law::prepare`]): what [`Law::increment`] computes
/// from the history and the forces before it looks at the number of
/// passages. The step length's search evaluates the increment of every
/// end many times with the same history and forces; preparing it once
/// builds the Varandas bands (a sort over every amplitude carried) and
/// their power sums' fixed parts ([`PowerSum`]) once instead of at each
/// evaluation.
#[derive(Clone, Debug, PartialEq)]
pub enum Prepared {
    /// No forces: no settlement.
    Nothing,
    /// The Varandas law: per band with `c > 0`, its weight `c ((b/F₀)^e −
    /// (a/F₀)^e)` and its power sum in `1 + h₀ + c p`, ascending.
    Bands(Vec<(f64, PowerSum)>),
    /// A time-hardening law: the mean force factor, the axles and the
    /// cycles carried.
    Hardening {
        /// Mean `φ` of the axles.
        phi: f64,
        /// Axles per passage.
        axles: f64,
        /// Cycles carried.
        cycles: f64,
    },
}

/// `Σ_{p=0..P−1} (n0 + c p)^(−γ)` for real `P`: exact while
/// `n0 + c p < EXACT_RATIO · c`, the midpoint integral after, and the
/// fractional rest of `P` as a fraction of the next term.
pub fn power_sum(n0: f64, c: f64, passages: f64, gamma: f64) -> f64 {
    let whole = passages.floor();
    let exact = (((EXACT_RATIO * c - n0) / c).ceil().max(0.0) as usize).min(whole as usize);
    let mut s: f64 = (0..exact).map(|p| (n0 + c * p as f64).powf(-gamma)).sum();
    let rest = whole - exact as f64;
    if rest > 0.0 {
        // ∫ over x = n0 + c p for p in [exact − ½, whole − ½], divided by c.
        let a = n0 + c * (exact as f64 - 0.5);
        let b = n0 + c * (whole - 0.5);
        s += if (1.0 - gamma).abs() < 1e-12 {
            (b / a).ln() / c
        } else {
            (b.powf(1.0 - gamma) - a.powf(1.0 - gamma)) / ((1.0 - gamma) * c)
        };
    }
    let frac = passages - whole;
    if frac > 0.0 {
        s += frac * (n0 + c * whole).powf(-gamma);
    }
    s
}

/// [`power_sum`] for one `(n0, c, γ)` and many `P`: the terms summed
/// one by one and `a^(1−γ)` of the midpoint integral kept, so that an
/// evaluation costs at most two `powf`; the same arithmetic in the same
/// order as [`power_sum`], so the same bits.
#[derive(Clone, Debug, PartialEq)]
pub struct PowerSum {
    n0: f64,
    c: f64,
    gamma: f64,
    /// Terms summed exactly (before the midpoint integral), at most.
    exact: usize,
    /// `prefix[k]`: the sum of the first `k` terms, `k = 0..=exact`.
    prefix: Vec<f64>,
    /// `a = n0 + c (exact − ½)`: `a^(1−γ)`, or `a` itself when `γ = 1`.
    a_term: f64,
}

impl PowerSum {
    /// Prepares `Σ_{p=0..P−1} (n0 + c p)^(−γ)`.
    pub fn new(n0: f64, c: f64, gamma: f64) -> PowerSum {
        let exact = ((EXACT_RATIO * c - n0) / c).ceil().max(0.0) as usize;
        let mut prefix = Vec::with_capacity(exact + 1);
        let mut acc: f64 = std::iter::empty::<f64>().sum();
        prefix.push(acc);
        for p in 0..exact {
            acc += (n0 + c * p as f64).powf(-gamma);
            prefix.push(acc);
        }
        let a = n0 + c * (exact as f64 - 0.5);
        let a_term = if (1.0 - gamma).abs() < 1e-12 {
            a
        } else {
            a.powf(1.0 - gamma)
        };
        PowerSum {
            n0,
            c,
            gamma,
            exact,
            prefix,
            a_term,
        }
    }

    /// The sum over `passages` (real) passages: [`power_sum`].
    pub fn at(&self, passages: f64) -> f64 {
        let (n0, c, gamma) = (self.n0, self.c, self.gamma);
        let whole = passages.floor();
        let exact = self.exact.min(whole as usize);
        let mut s = self.prefix[exact];
        let rest = whole - exact as f64;
        if rest > 0.0 {
            // Then exact is self.exact: a is the one kept.
            let b = n0 + c * (whole - 0.5);
            s += if (1.0 - gamma).abs() < 1e-12 {
                (b / self.a_term).ln() / c
            } else {
                (b.powf(1.0 - gamma) - self.a_term) / ((1.0 - gamma) * c)
            };
        }
        let frac = passages - whole;
        if frac > 0.0 {
            s += frac * (n0 + c * whole).powf(-gamma);
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_prepared_power_sum_gives_the_same_bits() {
        for gamma in [0.82, 0.5, 1.0] {
            for (n0, c) in [
                (1.0, 1.0),
                (1.0, 44.0),
                (30.5, 8.0),
                (2.0e4, 44.0),
                (1e7, 3.0),
            ] {
                let p = PowerSum::new(n0, c, gamma);
                for passages in [0.0, 0.3, 1.0, 2.5, 63.0, 64.7, 65.0, 1000.25, 3.7e6] {
                    let (a, b) = (p.at(passages), power_sum(n0, c, passages, gamma));
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{n0} {c} {passages} {gamma}: {a} {b}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_shipped_laws_load_and_the_default_is_one_of_them() {
        let l = Laws::shipped();
        assert!(l.laws.len() >= 3);
        assert_eq!(l.get(None).unwrap().name, "varandas-2014");
        let e = l.get(Some("nope")).unwrap_err().to_string();
        assert!(e.contains("sato-1995") && e.contains("nope"), "{e}");
    }

    #[test]
    fn a_block_of_passages_adds_what_the_closed_form_gives() {
        // One axle, a constant force: a block of P passages from fresh
        // ballast is the closed form after P cycles, for every law; two
        // half blocks are the whole block.
        let laws = Laws::shipped();
        for law in &laws.laws {
            let f = 62e3;
            for n in [1u64, 10, 1000, 200_000] {
                let h = EndHistory::default();
                let block = law.increment(&h, &[f], n as f64);
                let cf = law.closed_form(f, n);
                assert!(
                    (block - cf).abs() <= 1e-5 * cf,
                    "{}: N = {n}: block {block} vs closed form {cf}",
                    law.name
                );
                if n < 10 {
                    continue;
                }
                let mut h = EndHistory::default();
                let a = law.increment(&h, &[f], n as f64 / 2.0);
                h.add(&[f], n as f64 / 2.0);
                let b = law.increment(&h, &[f], n as f64 / 2.0);
                assert!(
                    (a + b - block).abs() <= 2e-5 * block,
                    "{}: N = {n}: halves {a} + {b} vs {block}",
                    law.name
                );
            }
        }
    }

    #[test]
    fn the_closed_forms_are_the_published_equations() {
        let laws = Laws::shipped();
        let sato = laws.get(Some("sato-1995")).unwrap();
        let (f, n) = (75e3, 300_000u64);
        let phi = (75.0f64 / 50.0).powf(sato.exponent);
        let y = phi * (1.5 * (1.0 - (-5e-5 * n as f64).exp()) + 2.1e-6 * n as f64);
        assert!((sato.closed_form(f, n) - y).abs() < 1e-12 * y);
        let v = laws.get(Some("varandas-2014")).unwrap();
        // γ is the settlement of the reference test (N₀ cycles at F₀), and
        // the amplitude enters as (F/F₀)^(α+1).
        let reference = v.closed_form(50e3, 1_000_000);
        assert!((reference - 10.0).abs() < 1e-4, "{reference}");
        let got = v.closed_form(f, 1_000_000);
        let expected = 10.0 * 1.5f64.powf(1.6);
        assert!((got - expected).abs() < 1e-5 * got, "{got} vs {expected}");
        // Σ k^−β ≈ N^(1−β)/(1−β) + ζ(β) for large N (ζ(0.82) = −4.99160):
        // the reference sum the law computes.
        let Kind::Varandas { s_ref, .. } = v.kind else {
            panic!("a Varandas law")
        };
        let approx = 1e6f64.powf(0.18) / 0.18 - 4.99160;
        assert!((s_ref - approx).abs() < 1e-4 * s_ref, "{s_ref} vs {approx}");
    }

    #[test]
    fn loads_below_those_already_carried_settle_less_under_the_varandas_law() {
        let v = Laws::shipped().get(Some("varandas-2014")).unwrap().clone();
        let mut heavy = EndHistory::default();
        heavy.add(&[100e3], 10_000.0);
        let mut light = EndHistory::default();
        light.add(&[40e3], 10_000.0);
        let after_heavy = v.increment(&heavy, &[60e3], 1.0);
        let after_light = v.increment(&light, &[60e3], 1.0);
        let fresh = v.increment(&EndHistory::default(), &[60e3], 1.0);
        assert!(after_heavy < 0.1 * fresh, "{after_heavy} vs {fresh}");
        // After the 40 kN cycles the band above settles as on fresh
        // ballast, the band below as after 10 000 cycles: the integral over
        // the load histogram.
        let Kind::Varandas { s_ref, .. } = v.kind else {
            panic!("a Varandas law")
        };
        let band = |a: f64, b: f64| (b / 50.0f64).powf(1.6) - (a / 50.0f64).powf(1.6);
        let expected = 10.0 / s_ref * (band(40.0, 60.0) + band(0.0, 40.0) * 10_001f64.powf(-0.82));
        assert!(
            (after_light - expected).abs() < 1e-9 * expected,
            "{after_light} vs {expected}"
        );
        assert!(after_heavy < after_light && after_light < fresh);
    }

    #[test]
    fn a_parameter_out_of_its_range_is_refused_naming_the_field() {
        let text = LAWS_FILE.1.replace("value: 0.82\n", "value: 1.5\n");
        let e = Laws::parse(&text, "laws.yaml").unwrap_err().to_string();
        assert!(
            e.contains("laws[2].parameters.beta.value") && e.contains("[0, 0.99]"),
            "{e}"
        );
        let text = LAWS_FILE
            .1
            .replace("  - name: shenton-1985", "  - name: bogus-1985");
        let e = Laws::parse(&text, "laws.yaml").unwrap_err().to_string();
        assert!(e.contains("laws[1].name"), "{e}");
    }
}
