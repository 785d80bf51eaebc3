//! Per-instance and split metrics, computed as TEACh's evaluation computes them.
//!
//! Per instance, with I and F the (satisfied, total) goal conditions at the
//! start and at the end, each satisfied count first capped at its total:
//! - conditions to complete `T = I_tot - I_sat`; completed `T - (F_tot - F_sat)`
//!   (negative when the agent undid progress);
//! - `gc_i = 1 - (F_tot - F_sat) / T`, 1 when `T = 0`, not clamped below 0;
//! - `w_i = min(1, L* / max(L, L*))`, with L every action the agent took
//!   (Stop included) and L* the reference length.
//!
//! Split: SR = successes / instances; GC = sum completed / sum T (a
//! micro-average); TLW-SR = sum(success_i w_i L*_i) / sum L*_i and TLW-GC the
//! same with gc_i (0 when sum L* is 0).
//!
//! An instance whose agent crashed (or that could not start) is a failure that
//! counts in SR's denominator only: like TEACh's runner, it contributes no
//! goal conditions and no reference length. [`SplitMetrics::crashed`] says how
//! many there were.

/// What one episode (an EDH, TfD or TATC instance) ended with.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InstanceResult {
    /// The task (or segment) was judged done at the end.
    pub success: bool,
    /// Satisfied goal conditions at the start (may exceed `init_total`).
    pub init_sat: u32,
    /// Goal conditions at the start.
    pub init_total: u32,
    /// Satisfied goal conditions at the end (may exceed `final_total`).
    pub final_sat: u32,
    /// Goal conditions at the end.
    pub final_total: u32,
    /// Predicted path length L (every action taken, Stop included).
    pub path_len: u32,
    /// Reference (human) path length L*.
    pub ref_len: u32,
    /// The agent crashed or produced no output.
    pub crashed: bool,
}

impl InstanceResult {
    /// Conditions to complete: `I_tot - min(I_sat, I_tot)` (0 when crashed).
    pub fn to_complete(&self) -> u32 {
        if self.crashed {
            return 0;
        }
        self.init_total - self.init_sat.min(self.init_total)
    }
    /// Conditions still unmet at the end: `F_tot - min(F_sat, F_tot)`.
    pub fn unmet(&self) -> u32 {
        self.final_total - self.final_sat.min(self.final_total)
    }
    /// Conditions completed: `T - unmet` (negative when progress was undone; 0 when crashed).
    pub fn completed(&self) -> i64 {
        if self.crashed {
            return 0;
        }
        i64::from(self.to_complete()) - i64::from(self.unmet())
    }
    /// Whether it counts as a success (crashed instances never do).
    pub fn succeeded(&self) -> bool {
        self.success && !self.crashed
    }
    /// Goal-condition success gc_i (0 when crashed).
    pub fn gc(&self) -> f64 {
        if self.crashed {
            return 0.0;
        }
        match self.to_complete() {
            0 => 1.0,
            t => 1.0 - f64::from(self.unmet()) / f64::from(t),
        }
    }
    /// Path-length weight w_i = min(1, L* / max(L, L*)) (1 when both are 0).
    pub fn weight(&self) -> f64 {
        let m = self.path_len.max(self.ref_len);
        if m == 0 {
            1.0
        } else {
            (f64::from(self.ref_len) / f64::from(m)).min(1.0)
        }
    }
    /// The reference length the split's weighted metrics use (0 when crashed).
    pub fn weighted_ref_len(&self) -> u32 {
        if self.crashed {
            0
        } else {
            self.ref_len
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
    /// Instances whose agent crashed (failures, in SR's denominator only).
    pub crashed: usize,
}

impl SplitMetrics {
    /// Aggregates instance results. An empty split gives all zeros; a split
    /// with nothing to complete has GC 1 (0 if every instance crashed); zero
    /// total L* gives TLW 0.
    pub fn from_results(rs: &[InstanceResult]) -> SplitMetrics {
        let n = rs.len();
        if n == 0 {
            return SplitMetrics::default();
        }
        let crashed = rs.iter().filter(|r| r.crashed).count();
        let succ = rs.iter().filter(|r| r.succeeded()).count();
        let to_do: i64 = rs.iter().map(|r| i64::from(r.to_complete())).sum();
        let done: i64 = rs.iter().map(|r| r.completed()).sum();
        let ref_sum: f64 = rs.iter().map(|r| f64::from(r.weighted_ref_len())).sum();
        let tlw = |f: &dyn Fn(&InstanceResult) -> f64| {
            if ref_sum == 0.0 {
                0.0
            } else {
                rs.iter()
                    .map(|r| f(r) * r.weight() * f64::from(r.weighted_ref_len()))
                    .sum::<f64>()
                    / ref_sum
            }
        };
        SplitMetrics {
            sr: succ as f64 / n as f64,
            gc: match to_do {
                0 if crashed == n => 0.0,
                0 => 1.0,
                t => done as f64 / t as f64,
            },
            tlw_sr: tlw(&|r| if r.succeeded() { 1.0 } else { 0.0 }),
            tlw_gc: tlw(&|r| r.gc()),
            n,
            crashed,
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
        // Shorter than the reference: w = min(1, 30 / max(10, 30)) = 1.
        assert_eq!(r(true, (0, 3), (3, 3), 10, 30).weight(), 1.0);
        // Denominator 0 (everything satisfied at the start): gc = 1.
        assert_eq!(r(true, (4, 4), (4, 4), 5, 5).gc(), 1.0);
        // Worse than the start: I = 3/5, F = 1/5: 1 - 4/2 = -1, not clamped.
        let worse = r(false, (3, 5), (1, 5), 5, 5);
        assert_eq!(worse.gc(), -1.0);
        assert_eq!(worse.completed(), -2);
    }

    #[test]
    fn satisfied_counts_are_capped_at_their_totals() {
        // I = 9/8 reads as 8/8 (nothing to do); F = 12/10 as 10/10.
        let a = r(true, (9, 8), (12, 10), 3, 3);
        assert_eq!(
            (a.to_complete(), a.unmet(), a.completed(), a.gc()),
            (0, 0, 0, 1.0)
        );
        // I = 2/6, F = 7/6: T = 4, nothing unmet.
        let b = r(true, (2, 6), (7, 6), 3, 3);
        assert_eq!((b.completed(), b.gc()), (4, 1.0));
    }

    #[test]
    fn split_micro_average_and_crashes() {
        // A: success, I 1/5, F 5/5, L 10, L* 20: gc 1, w 1, to do 4, done 4.
        // B: fail, I 0/4, F 2/4, L 50, L* 25: gc 0.5, w 0.5, to do 4, done 2.
        // C: crashed: a failure in SR's denominator, no conditions, no L* weight.
        let a = r(true, (1, 5), (5, 5), 10, 20);
        let b = r(false, (0, 4), (2, 4), 50, 25);
        let c = InstanceResult {
            crashed: true,
            success: true, // ignored: a crash is a failure
            final_sat: 10,
            ..r(false, (2, 10), (10, 10), 0, 55)
        };
        let m = SplitMetrics::from_results(&[a, b, c]);
        assert_eq!((m.n, m.crashed), (3, 1));
        // SR = 1/3.
        assert!((m.sr - 1.0 / 3.0).abs() < 1e-12);
        // GC = (4 + 2 + 0) / (4 + 4 + 0) = 0.75 (mean of gc_i would be 0.5).
        assert!((m.gc - 0.75).abs() < 1e-12);
        // TLW-SR = (1*1*20) / (20 + 25) = 20/45.
        assert!((m.tlw_sr - 20.0 / 45.0).abs() < 1e-12);
        // TLW-GC = (1*1*20 + 0.5*0.5*25) / 45 = 26.25 / 45.
        assert!((m.tlw_gc - 26.25 / 45.0).abs() < 1e-12);
    }

    #[test]
    fn undone_progress_lowers_the_split_gc() {
        // A completes 4 of 4; B undoes 2 of what was done (3/5 -> 1/5, to do 2).
        let a = r(true, (0, 4), (4, 4), 4, 4);
        let b = r(false, (3, 5), (1, 5), 4, 4);
        let m = SplitMetrics::from_results(&[a, b]);
        assert!((m.gc - (4.0 - 2.0) / 6.0).abs() < 1e-12);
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
        // Only crashes: everything 0.
        let c = InstanceResult {
            crashed: true,
            ..r(false, (0, 3), (0, 3), 1, 9)
        };
        let m = SplitMetrics::from_results(&[c]);
        assert_eq!((m.sr, m.gc, m.tlw_sr, m.crashed), (0.0, 0.0, 0.0, 1));
    }
}
