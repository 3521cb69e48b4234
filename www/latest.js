// Coalescing work so that only the latest request runs: while one job runs, newer
// submissions replace each other, and the newest starts when the running one ends. A
// slider dragged faster than the synthesis keeps up thus never queues stale designs.
// A job that has run longer than `patienceMs` while a newer one waits is given up
// (`cancel(job)`, e.g. the worker restarted), so that a slow design never holds up the
// edits after it.

export class LatestOnly {
  /**
   * `run(job)` starts a job and returns a promise; `done(job, outcome)` receives
   * `{ value }` or `{ error }` for each job that ran, in order (a cancelled job's error
   * is what its promise rejected with). `cancel(job)`, if given, must make the running
   * job's promise settle soon; it is called once the job has run `patienceMs` with a
   * newer one waiting.
   */
  constructor(run, done, { cancel = null, patienceMs = 400 } = {}) {
    this.run = run;
    this.done = done;
    this.cancel = cancel;
    this.patienceMs = patienceMs;
    this.running = null;
    this.runningSince = 0;
    this.pending = null;
    this.skipped = 0;
    this.cancelled = 0;
    this.timer = 0;
  }

  /** Whether a job runs or waits. */
  get busy() {
    return this.running !== null;
  }

  /** Milliseconds the running job has taken so far (0 when none runs). */
  get elapsedMs() {
    return this.running === null ? 0 : performance.now() - this.runningSince;
  }

  submit(job) {
    if (this.running === null) {
      this.start(job);
    } else {
      if (this.pending !== null) this.skipped += 1;
      this.pending = job;
      this.watch();
    }
  }

  /**
   * Cancels the running job once it has run `patienceMs` (a newer one waits: that is when
   * this is called; the timer is cleared when the job ends).
   */
  watch() {
    if (this.cancel === null || this.timer !== 0) return;
    const job = this.running;
    this.timer = setTimeout(() => {
      this.timer = 0;
      this.cancelled += 1;
      this.cancel(job);
    }, Math.max(0, this.patienceMs - this.elapsedMs));
  }

  start(job) {
    this.running = job;
    this.runningSince = performance.now();
    Promise.resolve()
      .then(() => this.run(job))
      .then((value) => ({ value }), (error) => ({ error }))
      .then((outcome) => {
        clearTimeout(this.timer);
        this.timer = 0;
        this.running = null;
        try {
          this.done(job, outcome);
        } finally {
          const next = this.pending;
          this.pending = null;
          if (next !== null) this.start(next);
        }
      });
  }
}
