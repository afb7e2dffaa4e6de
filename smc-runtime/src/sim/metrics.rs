//! Closed-loop performance metrics, accumulated online in O(1) memory.
//!
//! Feed one sample per controller period with [`Metrics::update`] (σ, tracking error and the
//! applied control); read the result with [`Metrics::report`] at any time.
//!
//! "After reaching" statistics need the reaching time, which is only known at the end: the
//! reaching time is the first entry into `|σ| ≤ ε` *after which σ stays inside*, i.e. the first
//! inside sample after the **last exit**. So every sample outside the band resets the
//! after-reaching accumulators, and whatever they hold at the end is exactly the statistics over
//! the final stay inside the band. The same trick gives the recovery time after a surge.
//!
//! Definitions (σ and e are the magnitudes the caller passes: |σ| or ‖σ‖, |e| or ‖e‖):
//! - reaching time `t_r`: the time of the first sample of the final run of samples with
//!   `|σ| ≤ ε` (absolute time, not relative to the first sample); `None` if the last sample is
//!   outside.
//! - max |σ|, max |e| and RMS e after reaching: over the samples with `t ≥ t_r`.
//! - chattering index: total variation of u per second, `Σ_k Σ_i |u_i[k] − u_i[k−1]| / (t_last − t_first)`;
//!   also over `t ≥ t_r` only (the reaching transient excluded).
//! - recovery time after a surge at `t_s`: (first sample of the final run inside the recovery
//!   band among the samples with `t ≥ t_s`) − `t_s`; 0 when σ never leaves the band after `t_s`.
//! - share inside the precision bound: fraction of samples with `|σ| ≤ bound` (samples are
//!   equally spaced, so this is the share of time).
//!
//! A NaN σ counts as outside every band.

/// What to measure against.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetricsConfig {
    /// The reaching band ε of `|σ| ≤ ε`.
    pub eps: f64,
    /// The precision bound for the share-of-time metric (often the thesis' α).
    pub precision_bound: f64,
    /// The time of a disturbance surge, if any.
    pub surge_time: Option<f64>,
    /// The band σ must return to after the surge (defaults to `eps`).
    pub recovery_band: f64,
}

impl MetricsConfig {
    /// Reaching band and precision bound both `eps`, no surge.
    pub const fn new(eps: f64) -> Self {
        MetricsConfig {
            eps,
            precision_bound: eps,
            surge_time: None,
            recovery_band: eps,
        }
    }

    /// Sets the precision bound of the share-of-time metric.
    pub const fn with_precision_bound(mut self, bound: f64) -> Self {
        self.precision_bound = bound;
        self
    }

    /// Declares a surge at `t` and the band σ must return to.
    pub const fn with_surge(mut self, t: f64, recovery_band: f64) -> Self {
        self.surge_time = Some(t);
        self.recovery_band = recovery_band;
        self
    }
}

/// The metrics at the time of the call (see the module docs for definitions).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MetricsReport {
    /// Reaching time t_r (absolute), `None` if σ is outside the band at the last sample.
    pub reaching_time: Option<f64>,
    /// max |σ| over t ≥ t_r.
    pub max_abs_sigma_after_reach: Option<f64>,
    /// max |e| over t ≥ t_r.
    pub max_error_after_reach: Option<f64>,
    /// RMS of e over t ≥ t_r.
    pub rms_error_after_reach: Option<f64>,
    /// Total variation of u per second over the whole run (0 for fewer than two samples).
    pub chattering_index: f64,
    /// Total variation of u per second over t ≥ t_r (`None` before reaching or if t_r is the
    /// last sample).
    pub chattering_index_after_reach: Option<f64>,
    /// Recovery time after the surge; `None` without a surge, before it, or while still outside.
    pub recovery_time: Option<f64>,
    /// Share of samples with |σ| ≤ precision bound (0 when there are no samples).
    pub share_inside_bound: f64,
    /// Number of samples fed.
    pub samples: u64,
}

/// Accumulators over the final stay inside the band (reset at every exit).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Stay {
    t_start: f64,
    t_last: f64,
    n: u64,
    max_sigma: f64,
    max_err: f64,
    sum_sq_err: f64,
    tv_u: f64,
}

/// Online metric accumulators for a control of dimension `M`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics<const M: usize> {
    cfg: MetricsConfig,
    n: u64,
    t_first: f64,
    t_last: f64,
    u_prev: [f64; M],
    tv_u: f64,
    inside_bound: u64,
    stay: Option<Stay>,
    seen_after_surge: bool,
    left_after_surge: bool,
    recovered_at: Option<f64>,
}

impl<const M: usize> Metrics<M> {
    /// Empty accumulators.
    pub const fn new(cfg: MetricsConfig) -> Self {
        Metrics {
            cfg,
            n: 0,
            t_first: 0.0,
            t_last: 0.0,
            u_prev: [0.0; M],
            tv_u: 0.0,
            inside_bound: 0,
            stay: None,
            seen_after_surge: false,
            left_after_surge: false,
            recovered_at: None,
        }
    }

    /// Adds the sample at time `t` (times must increase): sliding variable `sigma`, tracking error
    /// `err` (their absolute values are used) and the control `u` applied from `t` on.
    pub fn update(&mut self, t: f64, sigma: f64, err: f64, u: &[f64; M]) {
        let (s, e) = (libm::fabs(sigma), libm::fabs(err));
        let mut du = 0.0;
        if self.n == 0 {
            self.t_first = t;
        } else {
            for (a, b) in u.iter().zip(&self.u_prev) {
                du += libm::fabs(a - b);
            }
            self.tv_u += du;
        }
        self.u_prev = *u;
        self.t_last = t;
        self.n += 1;
        if s <= self.cfg.precision_bound {
            self.inside_bound += 1;
        }
        // Reaching: the final stay inside the band.
        if s <= self.cfg.eps {
            match &mut self.stay {
                Some(stay) => {
                    stay.t_last = t;
                    stay.n += 1;
                    stay.max_sigma = stay.max_sigma.max(s);
                    stay.max_err = stay.max_err.max(e);
                    stay.sum_sq_err += e * e;
                    stay.tv_u += du;
                }
                None => {
                    self.stay = Some(Stay {
                        t_start: t,
                        t_last: t,
                        n: 1,
                        max_sigma: s,
                        max_err: e,
                        sum_sq_err: e * e,
                        tv_u: 0.0,
                    })
                }
            }
        } else {
            self.stay = None;
        }
        // Recovery after the surge.
        if let Some(ts) = self.cfg.surge_time {
            if t >= ts {
                self.seen_after_surge = true;
                if s <= self.cfg.recovery_band {
                    if self.recovered_at.is_none() {
                        self.recovered_at = Some(t);
                    }
                } else {
                    self.left_after_surge = true;
                    self.recovered_at = None;
                }
            }
        }
    }

    /// The metrics over the samples fed so far.
    pub fn report(&self) -> MetricsReport {
        let duration = self.t_last - self.t_first;
        let chattering_index = if self.n >= 2 && duration > 0.0 {
            self.tv_u / duration
        } else {
            0.0
        };
        let stay = self.stay;
        let recovery_time = match self.cfg.surge_time {
            Some(ts) if self.seen_after_surge => {
                if !self.left_after_surge {
                    Some(0.0)
                } else {
                    self.recovered_at.map(|t| t - ts)
                }
            }
            _ => None,
        };
        MetricsReport {
            reaching_time: stay.map(|s| s.t_start),
            max_abs_sigma_after_reach: stay.map(|s| s.max_sigma),
            max_error_after_reach: stay.map(|s| s.max_err),
            rms_error_after_reach: stay.map(|s| libm::sqrt(s.sum_sq_err / s.n as f64)),
            chattering_index,
            chattering_index_after_reach: stay.and_then(|s| {
                let d = s.t_last - s.t_start;
                (d > 0.0).then(|| s.tv_u / d)
            }),
            recovery_time,
            share_inside_bound: if self.n > 0 {
                self.inside_bound as f64 / self.n as f64
            } else {
                0.0
            },
            samples: self.n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(
        cfg: MetricsConfig,
        n: usize,
        ts: f64,
        f: impl Fn(f64) -> (f64, f64, f64),
    ) -> MetricsReport {
        let mut m = Metrics::<1>::new(cfg);
        for k in 0..n {
            let t = k as f64 * ts;
            let (s, e, u) = f(t);
            m.update(t, s, e, &[u]);
        }
        m.report()
    }

    /// σ = e^{−t}: reaches |σ| ≤ 0.1 at the first sample after ln 10, and the after-reach
    /// statistics are those of the decaying tail.
    #[test]
    fn exponential_decay() {
        let ts = 0.01;
        let r = run(MetricsConfig::new(0.1), 1001, ts, |t| {
            (libm::exp(-t), 2.0 * libm::exp(-t), 0.0)
        });
        let k_r = libm::ceil(libm::log(10.0) / ts);
        let t_r = k_r * ts;
        assert!((r.reaching_time.unwrap() - t_r).abs() < 1e-12);
        assert!((r.max_abs_sigma_after_reach.unwrap() - libm::exp(-t_r)).abs() < 1e-12);
        assert!((r.max_error_after_reach.unwrap() - 2.0 * libm::exp(-t_r)).abs() < 1e-12);
        // RMS of 2e^{−t} over the samples k_r..=1000.
        let (mut ss, mut n) = (0.0, 0.0);
        for k in (k_r as usize)..=1000 {
            ss += 4.0 * libm::exp(-2.0 * k as f64 * ts);
            n += 1.0;
        }
        assert!((r.rms_error_after_reach.unwrap() - libm::sqrt(ss / n)).abs() < 1e-12);
        assert_eq!(r.samples, 1001);
        assert_eq!(r.chattering_index, 0.0);
    }

    /// Re-exits reset the reaching time: σ inside on [1, 2), outside at 2.5, inside from 3 on.
    #[test]
    fn last_exit_defines_reaching() {
        let r = run(MetricsConfig::new(0.5), 500, 0.01, |t| {
            let s = if t < 1.0 || (2.5..2.6).contains(&t) {
                1.0
            } else {
                0.2
            };
            (s, s, 0.0)
        });
        assert!(
            (r.reaching_time.unwrap() - 2.6).abs() < 1e-9,
            "{:?}",
            r.reaching_time
        );
        assert_eq!(r.max_abs_sigma_after_reach, Some(0.2));
        // Outside at the last sample: not reached.
        let r = run(MetricsConfig::new(0.5), 100, 0.01, |t| {
            (if t > 0.985 { 1.0 } else { 0.0 }, 0.0, 0.0)
        });
        assert_eq!(r.reaching_time, None);
        assert_eq!(r.rms_error_after_reach, None);
        assert_eq!(
            run(MetricsConfig::new(0.5), 100, 0.01, |_| (f64::NAN, 0.0, 0.0)).reaching_time,
            None
        );
    }

    /// u = A sin(2π f t) over whole periods: total variation per second = 4·A·f.
    #[test]
    fn chattering_of_a_sine() {
        let (a, f, ts) = (3.0, 5.0, 1e-4);
        let n = 20_001; // t ∈ [0, 2]
        let r = run(MetricsConfig::new(1.0), n, ts, |t| {
            (0.0, 0.0, a * libm::sin(2.0 * core::f64::consts::PI * f * t))
        });
        assert!(
            (r.chattering_index - 4.0 * a * f).abs() < 1e-3,
            "{}",
            r.chattering_index
        );
        assert!((r.chattering_index_after_reach.unwrap() - 4.0 * a * f).abs() < 1e-3);
        // A bang-bang u = ±1 switching every sample: 2/Ts per second.
        let r = run(MetricsConfig::new(1.0), 101, 0.01, |t| {
            (
                0.0,
                0.0,
                if libm::round(t / 0.01) as i64 % 2 == 0 {
                    1.0
                } else {
                    -1.0
                },
            )
        });
        assert!((r.chattering_index - 200.0).abs() < 1e-9);
    }

    /// σ = t on [0, 1): share with |σ| ≤ 0.25 is the 26 samples 0.00..=0.25 out of 100.
    #[test]
    fn share_inside_bound() {
        let r = run(
            MetricsConfig::new(1.0).with_precision_bound(0.25),
            100,
            0.01,
            |t| (t, 0.0, 0.0),
        );
        assert!(
            (r.share_inside_bound - 0.26).abs() < 1e-12,
            "{}",
            r.share_inside_bound
        );
        assert_eq!(
            run(MetricsConfig::new(1.0), 0, 0.01, |t| (t, 0.0, 0.0)).share_inside_bound,
            0.0
        );
    }

    /// A surge at 5 s kicks σ to 1 and it decays as e^{−2(t−5)}: recovery into 0.1 takes ln(10)/2
    /// (rounded up to the sample grid).
    #[test]
    fn recovery_after_surge() {
        let ts = 0.01;
        let cfg = MetricsConfig::new(0.1).with_surge(5.0, 0.1);
        let r = run(cfg, 1001, ts, |t| {
            let s = if t < 5.0 {
                0.01
            } else {
                libm::exp(-2.0 * (t - 5.0))
            };
            (s, 0.0, 0.0)
        });
        let expected = libm::ceil(libm::log(10.0) / 2.0 / ts) * ts;
        assert!(
            (r.recovery_time.unwrap() - expected).abs() < 1e-9,
            "{:?}",
            r.recovery_time
        );
        // No departure after the surge: recovery 0. No surge declared: None.
        let r = run(cfg, 1001, ts, |_| (0.01, 0.0, 0.0));
        assert_eq!(r.recovery_time, Some(0.0));
        assert_eq!(
            run(MetricsConfig::new(0.1), 10, ts, |_| (0.0, 0.0, 0.0)).recovery_time,
            None
        );
        // Run ends before the surge: None.
        assert_eq!(run(cfg, 10, ts, |_| (0.0, 0.0, 0.0)).recovery_time, None);
    }
}
