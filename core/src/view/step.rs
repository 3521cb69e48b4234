//! Unit step responses of the closed loop through K̄'s structure: for a step, the FIR
//! output v(k) = Σ_j F_j r(k−N+j) is a suffix sum of the taps (which taps the step has
//! reached), so the sums are formed once, O(N·h), and each sample costs the plant's and
//! the IIR part's products only, independent of N.

use super::closed_loop::{LoopCore, OutputSignal};
use super::figures::{StepFigures, step_figures};
use crate::design::{Design, Synthesis};
use crate::error::Result;

/// Step responses run at most this many samples after the step.
pub const MAX_STEP_SAMPLES: usize = 20_000;

/// A step response at full resolution: time (s) and the plant's reference, the output
/// and u, sample by sample, up to the first sample that leaves the range of doubles.
#[derive(Debug, Clone, PartialEq)]
pub struct StepRun {
    pub preview: usize,
    pub closed_loop_norm: f64,
    pub t: Vec<f64>,
    pub reference: Vec<f64>,
    pub output: Vec<f64>,
    pub control: Vec<f64>,
    /// Whether the response stops early because its next sample was not finite (an
    /// unstable loop, or rounding errors an unstable plant amplifies).
    pub diverged: bool,
}

impl StepRun {
    /// The response's figures ([`step_figures`]); a response that diverged never settles,
    /// so it has no final value and no figures relative to one.
    pub fn figures(&self) -> StepFigures {
        let figures = step_figures(&self.t, &self.reference, &self.output, &self.control);
        if !self.diverged {
            return figures;
        }
        StepFigures { rise_time: None, overshoot_percent: None, settling_time: None, ..figures }
    }
}

/// The response to r₁ = 1 from sample `lead` on (as the plant sees it) of one design,
/// advanced sample by sample.
struct Runner {
    core: LoopCore,
    /// suffix[s] = Σ_{j ≥ s} F_j (channel 1), h values per s, s = 0 … N.
    suffix: Vec<f64>,
    h: usize,
    preview: usize,
    lead: usize,
    ts: f64,
    output: OutputSignal,
    run: StepRun,
    /// The last sample at which the output or u moved.
    last_change: usize,
    /// The first regulated output of the previous sample ([`OutputSignal::value`]).
    previous_z1: f64,
    /// r(k−N) and r(k) of the current sample (only channel 1 steps).
    r_old: Vec<f64>,
    r_new: Vec<f64>,
}

impl Runner {
    fn new(design: &Design, k: &Synthesis, lead: usize, output: OutputSignal) -> Result<Self> {
        let c = &k.controller;
        let (h, lr, n) = (c.fir.nrows(), c.previewed, c.preview);
        let mut suffix = vec![0.0; h * (n + 1)];
        for s in (0..n).rev() {
            for i in 0..h {
                suffix[s * h + i] = suffix[(s + 1) * h + i] + c.fir[(i, s * lr)];
            }
        }
        let run = StepRun {
            preview: n,
            closed_loop_norm: k.closed_loop_norm,
            t: Vec::new(),
            reference: Vec::new(),
            output: Vec::new(),
            control: Vec::new(),
            diverged: false,
        };
        Ok(Runner {
            core: LoopCore::new(design, c)?,
            suffix,
            h,
            preview: n,
            lead,
            ts: design.ts,
            output,
            run,
            last_change: 0,
            previous_z1: 0.0,
            r_old: vec![0.0; lr],
            r_new: vec![0.0; lr],
        })
    }

    /// Sample i: the window slot j holds r(i − N + j) = [i + j ≥ lead]. Before the
    /// controller sees the step (i + N < lead) the loop is at rest, its state and inputs
    /// zero, so the sample is zero without running it. A sample that is not finite ends
    /// the run instead (`diverged`).
    fn step(&mut self) {
        let i = self.run.t.len();
        let (n, lead, h) = (self.preview, self.lead, self.h);
        let (reference, out, u) = if i + n < lead {
            (0.0, 0.0, 0.0)
        } else {
            self.r_old[0] = if i >= lead { 1.0 } else { 0.0 };
            self.r_new[0] = 1.0;
            let from = lead.saturating_sub(i).min(n);
            self.core.step(&self.r_old, &self.r_new, &self.suffix[from * h..(from + 1) * h]);
            let z = self.core.z();
            let out = self.output.value_of(&self.r_old, z, self.previous_z1);
            self.previous_z1 = z[0];
            (self.r_old[0], out, self.core.u()[0])
        };
        if !(out.is_finite() && u.is_finite()) {
            self.run.diverged = true;
            return;
        }
        let moved = |prev: Option<&f64>, now: f64| prev.is_none_or(|p| (now - p).abs() > 1e-6 * (1.0 + now.abs()));
        if moved(self.run.output.last(), out) || moved(self.run.control.last(), u) {
            self.last_change = i;
        }
        self.run.t.push((i as f64 - lead as f64) * self.ts);
        self.run.reference.push(reference);
        self.run.output.push(out);
        self.run.control.push(u);
    }

    /// Runs until output and control have settled (or the sample limit).
    fn run_until_settled(&mut self) {
        let min_after = (2 * self.lead).max(50);
        for i in 0..self.lead + MAX_STEP_SAMPLES {
            self.step();
            if self.run.diverged || i > self.lead + min_after && i - self.last_change > min_after / 2 {
                break;
            }
        }
    }
}

/// The step lead: samples before the plant's reference steps, enough for the longest
/// preview to be seen.
pub fn lead_for(previews: &[usize]) -> usize {
    let longest = previews.iter().copied().max().unwrap_or(0);
    longest + longest / 10 + 5
}

/// The unit step responses of the designs `ks` on a common time axis: each is run until
/// it settles, then all are run to the longest of those lengths.
pub fn step_runs(design: &Design, ks: &[&Synthesis], output: OutputSignal) -> Result<Vec<StepRun>> {
    let lead = lead_for(&ks.iter().map(|k| k.preview()).collect::<Vec<_>>());
    let mut runners = ks.iter().map(|k| Runner::new(design, k, lead, output)).collect::<Result<Vec<_>>>()?;
    for r in &mut runners {
        r.run_until_settled();
    }
    let length = runners.iter().map(|r| r.run.t.len()).max().unwrap_or(0);
    Ok(runners
        .into_iter()
        .map(|mut r| {
            while r.run.t.len() < length && !r.run.diverged {
                r.step();
            }
            r.run
        })
        .collect())
}
