//! Per-instance and split metrics, exactly as TEACH_FACTS section 5.
//!
//! - `gc_i = 1 - (F_tot - F_sat) / (I_tot - I_sat)`, 1 when the denominator is 0,
//!   clamped to [0, 1]; a crashed instance has gc 0 and no success.
//! - `w_i = L* / max(L, L*)` (1 when both are 0).
//! - Split: SR = successes / n; GC = sum of completed conditions / sum of
//!   conditions to complete (a micro-average; completed = (I_tot - I_sat) -
//!   (F_tot - F_sat), clamped to [0, to complete]; a crashed instance completes 0
//!   and counts its initial conditions to complete); TLW-SR =
//!   sum(success_i w_i L*_i) / sum(L*_i), TLW-GC likewise with gc_i. Crashed
//!   instances stay in every denominator (TEACh's script drops them; we do not).

/// What one episode (an EDH, TfD or TATC instance) ended with.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InstanceResult {
    /// Every goal condition satisfied at the end.
    pub success: bool,
    /// Satisfied goal conditions at the start.
    pub init_sat: u32,
    /// Goal conditions at the start.
    pub init_total: u32,
    /// Satisfied goal conditions at the end.
    pub final_sat: u32,
    /// Goal conditions at the end.
    pub final_total: u32,
    /// Predicted path length L (actions taken).
    pub path_len: u32,
    /// Reference (human) path length L*.
    pub ref_len: u32,
    /// The agent crashed or produced no output (a failure with gc 0).
    pub crashed: bool,
}

impl InstanceResult {
    /// Conditions to complete: I_tot - I_sat.
    pub fn to_complete(&self) -> u32 {
        self.init_total.saturating_sub(self.init_sat)
    }
    /// Conditions completed: (I_tot - I_sat) - (F_tot - F_sat), within [0, to_complete].
    pub fn completed(&self) -> u32 {
        if self.crashed {
            return 0;
        }
        let left = self.final_total.saturating_sub(self.final_sat) as i64;
        (self.to_complete() as i64 - left).clamp(0, self.to_complete() as i64) as u32
    }
    /// Whether it counts as a success (crashed instances never do).
    pub fn succeeded(&self) -> bool {
        self.success && !self.crashed
    }
    /// Goal-condition success gc_i.
    pub fn gc(&self) -> f64 {
        if self.crashed {
            return 0.0;
        }
        let den = self.to_complete();
        if den == 0 {
            return 1.0;
        }
        let left = self.final_total.saturating_sub(self.final_sat) as f64;
        (1.0 - left / den as f64).clamp(0.0, 1.0)
    }
    /// Path-length weight w_i = L* / max(L, L*).
    pub fn weight(&self) -> f64 {
        let m = self.path_len.max(self.ref_len);
        if m == 0 {
            1.0
        } else {
            self.ref_len as f64 / m as f64
        }
    }
}

/// Split-level metrics.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SplitMetrics {
    /// Success rate.
    pub sr: f64,
    /// Goal-condition rate (micro-average).
    pub gc: f64,
    /// Path-length weighted SR.
    pub tlw_sr: f64,
    /// Path-length weighted GC.
    pub tlw_gc: f64,
    /// Instances.
    pub n: usize,
}

impl SplitMetrics {
    /// Aggregates instance results. An empty split gives all zeros; a split whose
    /// instances have nothing to complete has GC 1; zero total L* gives TLW 0.
    pub fn from_results(rs: &[InstanceResult]) -> SplitMetrics {
        let n = rs.len();
        if n == 0 {
            return SplitMetrics::default();
        }
        let succ = rs.iter().filter(|r| r.succeeded()).count();
        let to_do: u64 = rs.iter().map(|r| r.to_complete() as u64).sum();
        let done: u64 = rs.iter().map(|r| r.completed() as u64).sum();
        let ref_sum: f64 = rs.iter().map(|r| r.ref_len as f64).sum();
        let tlw = |f: &dyn Fn(&InstanceResult) -> f64| {
            if ref_sum == 0.0 {
                0.0
            } else {
                rs.iter()
                    .map(|r| f(r) * r.weight() * r.ref_len as f64)
                    .sum::<f64>()
                    / ref_sum
            }
        };
        SplitMetrics {
            sr: succ as f64 / n as f64,
            gc: if to_do == 0 {
                1.0
            } else {
                done as f64 / to_do as f64
            },
            tlw_sr: tlw(&|r| if r.succeeded() { 1.0 } else { 0.0 }),
            tlw_gc: tlw(&|r| r.gc()),
            n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(s: bool, i: (u32, u32), f: (u32, u32), l: u32, lr: u32) -> InstanceResult {
        InstanceResult {
            success: s,
            init_sat: i.0,
            init_total: i.1,
            final_sat: f.0,
            final_total: f.1,
            path_len: l,
            ref_len: lr,
            crashed: false,
        }
    }

    #[test]
    fn instance_gc_and_weight() {
        // I = 2/6, F = 5/6: gc = 1 - (6-5)/(6-2) = 1 - 1/4 = 0.75.
        let a = r(false, (2, 6), (5, 6), 40, 20);
        assert!((a.gc() - 0.75).abs() < 1e-12);
        assert_eq!(a.completed(), 3);
        // w = 20 / max(40, 20) = 0.5.
        assert!((a.weight() - 0.5).abs() < 1e-12);
        // Shorter than the reference: w = 30 / max(10, 30) = 1.
        assert_eq!(r(true, (0, 3), (3, 3), 10, 30).weight(), 1.0);
        // Denominator 0 (everything satisfied at the start): gc = 1.
        assert_eq!(r(true, (4, 4), (4, 4), 5, 5).gc(), 1.0);
        // Worse than the start: I = 3/5, F = 1/5: 1 - 4/2 = -1, clamped to 0.
        let worse = r(false, (3, 5), (1, 5), 5, 5);
        assert_eq!(worse.gc(), 0.0);
        assert_eq!(worse.completed(), 0);
    }

    #[test]
    fn split_micro_average_and_crashes() {
        // A: success, I 1/5, F 5/5, L 10, L* 20: gc 1, w 1, to do 4, done 4.
        // B: fail, I 0/4, F 2/4, L 50, L* 25: gc 0.5, w 0.5, to do 4, done 2.
        // C: crashed, I 2/10 (to do 8, done 0, gc 0), L* 55.
        let a = r(true, (1, 5), (5, 5), 10, 20);
        let b = r(false, (0, 4), (2, 4), 50, 25);
        let c = InstanceResult {
            crashed: true,
            success: true, // ignored: a crash is a failure
            final_sat: 10,
            ..r(false, (2, 10), (10, 10), 0, 55)
        };
        let m = SplitMetrics::from_results(&[a, b, c]);
        assert_eq!(m.n, 3);
        // SR = 1/3.
        assert!((m.sr - 1.0 / 3.0).abs() < 1e-12);
        // GC = (4 + 2 + 0) / (4 + 4 + 8) = 6/16 = 0.375 (mean of gc_i would be 0.5).
        assert!((m.gc - 0.375).abs() < 1e-12);
        // TLW-SR = (1*1*20) / (20 + 25 + 55) = 20/100 = 0.2.
        assert!((m.tlw_sr - 0.2).abs() < 1e-12);
        // TLW-GC = (1*1*20 + 0.5*0.5*25 + 0) / 100 = (20 + 6.25) / 100 = 0.2625.
        assert!((m.tlw_gc - 0.2625).abs() < 1e-12);
    }

    #[test]
    fn split_edge_cases() {
        assert_eq!(SplitMetrics::from_results(&[]), SplitMetrics::default());
        // Nothing to complete anywhere and no reference lengths: GC 1, TLW 0.
        let m = SplitMetrics::from_results(&[r(true, (3, 3), (3, 3), 0, 0)]);
        assert_eq!(
            (m.sr, m.gc, m.tlw_sr, m.tlw_gc, m.n),
            (1.0, 1.0, 0.0, 0.0, 1)
        );
    }
}
