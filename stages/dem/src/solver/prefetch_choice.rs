//! The integrate pass's prefetch, chosen by timing it on the CPU at hand.
//!
//! The second-side prefetch of the integrate pass (`simd::prefetch`) made
//! that pass 26–35 % faster on some CPUs and 15–21 % slower on a Zen 5,
//! whose hardware prefetcher follows the gather by itself
//! (`docs/dem-speed.md`, "The integrate prefetch chosen by timing"). A
//! prefetch is a hint and never changes a bit, so the solver may pick it by
//! measurement without touching determinism:
//! after [`WARM_STEPS`] steps it alternates the pass with and without the
//! hint for [`TRIAL_STEPS`] steps each and keeps the setting whose median
//! pass time is lower. Only the speed depends on the CPU; the state is the
//! same either way (`kernel_tests.rs`).

/// Steps before the trial (first touches of fresh buffers, a cold cache).
pub const WARM_STEPS: u32 = 8;
/// Timed passes of each setting in the trial.
pub const TRIAL_STEPS: u32 = 24;

/// The trial's state, then its choice.
#[derive(Debug, Clone, Default)]
pub struct PrefetchChoice {
    /// Passes seen so far.
    passes: u32,
    /// Pass times with the hint, s.
    on_s: Vec<f64>,
    /// Pass times without it, s.
    off_s: Vec<f64>,
    /// The choice once the trial is over.
    chosen: Option<bool>,
}

impl PrefetchChoice {
    /// Whether the next pass prefetches: on while warming up, then on and
    /// off in turn, then the choice.
    pub fn next(&self) -> bool {
        match self.chosen {
            Some(on) => on,
            None => self.passes < WARM_STEPS || (self.passes - WARM_STEPS).is_multiple_of(2),
        }
    }

    /// Book a pass of `seconds` run with the setting [`Self::next`] gave.
    pub fn record(&mut self, seconds: f64) {
        if self.chosen.is_some() {
            return;
        }
        if self.passes >= WARM_STEPS {
            match self.next() {
                true => self.on_s.push(seconds),
                false => self.off_s.push(seconds),
            }
        }
        self.passes += 1;
        if self.off_s.len() as u32 >= TRIAL_STEPS {
            self.chosen = Some(median(&mut self.on_s) <= median(&mut self.off_s));
        }
    }

    /// The choice, once made (None during the trial).
    pub fn chosen(&self) -> Option<bool> {
        self.chosen
    }

    /// A choice made beforehand, no trial (tests).
    #[cfg(test)]
    pub(crate) fn fixed(on: bool) -> Self {
        PrefetchChoice {
            chosen: Some(on),
            ..Default::default()
        }
    }
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Run a trial in which a pass takes `on` s with the hint and `off` s
    /// without, plus a slow outlier every `outlier` passes of either kind.
    fn trial(on: f64, off: f64, outlier: usize) -> PrefetchChoice {
        let mut c = PrefetchChoice::default();
        let mut settings = Vec::new();
        for k in 0..200 {
            let with = c.next();
            settings.push(with);
            let t = if with { on } else { off } * if k % outlier == 0 { 50.0 } else { 1.0 };
            c.record(t);
        }
        // Warm-up on, then strictly alternating, then the choice only.
        let trial_end = (WARM_STEPS + 2 * TRIAL_STEPS) as usize;
        assert!(settings[..WARM_STEPS as usize].iter().all(|&s| s));
        for (k, &s) in settings[WARM_STEPS as usize..trial_end].iter().enumerate() {
            assert_eq!(s, k % 2 == 0, "pass {k} of the trial");
        }
        let chosen = c.chosen().expect("decided after the trial");
        assert!(settings[trial_end..].iter().all(|&s| s == chosen));
        c
    }

    #[test]
    fn keeps_the_faster_setting_despite_outliers() {
        // The hint 20 % slower (as on a Zen 5), then 30 % faster (as on
        // the CPUs where it helps); an interrupted pass every 5th does not
        // swing the median.
        assert_eq!(trial(1.2e-3, 1.0e-3, 5).chosen(), Some(false));
        assert_eq!(trial(0.7e-3, 1.0e-3, 5).chosen(), Some(true));
        // A tie keeps the hint (the setting that helps where the data
        // does not fit the caches).
        assert_eq!(trial(1.0e-3, 1.0e-3, 7).chosen(), Some(true));
    }

    #[test]
    fn warm_up_passes_are_not_counted() {
        let mut c = PrefetchChoice::default();
        // Very slow warm-up passes (all with the hint) must not count
        // against it.
        for _ in 0..WARM_STEPS {
            assert!(c.next());
            c.record(1.0);
        }
        while c.chosen().is_none() {
            let t = if c.next() { 0.9e-3 } else { 1.0e-3 };
            c.record(t);
        }
        assert_eq!(c.chosen(), Some(true));
    }
}
