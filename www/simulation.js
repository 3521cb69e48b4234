// The closed-loop simulation in real time: 1/Ts steps per second of wall time (1000 at
// the rig's 1 kHz), times the chosen speed, advanced once per animation frame by the
// worker's Simulator over the preset's reference signal, or by a playback of a preset's
// recorded run (`recordings[kind]`, e.g. the bicycle's: bicycle.js). The trace grows in
// typed arrays and is drawn on the main thread.

/** At most this many steps per frame, so that a stalled tab does not jump ahead. */
const MAX_STEPS_PER_FRAME = 5000;

/** A growing set of typed-array series, `{ t, r, z, u }` as `Simulator.advance` returns. */
export class Trace {
  constructor() {
    this.length = 0;
    this.series = new Map();
  }

  /** Appends a chunk `{ key: Float64Array | number[] }` whose series have equal lengths. */
  append(chunk) {
    let added = 0;
    for (const [key, values] of Object.entries(chunk)) {
      if (!ArrayBuffer.isView(values) && !Array.isArray(values)) continue;
      let buffer = this.series.get(key) ?? new Float64Array(1024);
      const needed = this.length + values.length;
      if (needed > buffer.length) {
        const grown = new Float64Array(Math.max(needed, 2 * buffer.length));
        grown.set(buffer.subarray(0, this.length));
        buffer = grown;
      }
      buffer.set(values, this.length);
      this.series.set(key, buffer);
      added = values.length;
    }
    this.length += added;
  }

  /** The series so far, as views (no copies). */
  view() {
    const out = {};
    for (const [key, buffer] of this.series) out[key] = buffer.subarray(0, this.length);
    return out;
  }
}

export class Simulation {
  /**
   * `recordings` maps a recording's `kind` to a function of the recording that returns
   * `{ source, draw, label }`: a stand-in for the worker (`call('simulate' | 'advance', …)`),
   * the draw function of its trace and the canvas' accessible description.
   */
  constructor(worker, { canvas, draw, play, reset, speed, rate, time, length, empty, onError, recordings = {} }) {
    Object.assign(this, {
      worker, canvas, draw, playButton: play, speed, rateNode: rate, time, lengthNode: length, empty, onError, recordings,
    });
    this.source = worker; // what simulates: the worker, or a recording's playback
    this.drawTrace = draw;
    this.label = canvas.getAttribute('aria-label');
    this.emptyNote = empty.innerHTML; // what Play does, until the first frame is drawn
    this.ts = 0.001;
    speed.addEventListener('input', () => this.showRate());
    this.trace = new Trace();
    this.playing = false;
    this.built = null; // the design the worker's simulator was built for
    this.design = null;
    this.reference = undefined;
    this.labels = undefined;
    this.steps = Infinity;
    this.inFlight = false;
    this.carry = 0;
    this.lastFrame = null;
    this.generation = 0; // bumped when the trace is cleared: older answers are dropped
    this.loop = 0;
    this.nextDraw = 0; // performance.now() time before which a frame skips drawing
    play.addEventListener('click', () => {
      if (!this.playing) {
        this.play();
        return;
      }
      this.pause();
      this.redraw();
    });
    reset.addEventListener('click', () => this.clear());
  }

  /**
   * A new good design and what Play shows: `{simulation}`, the preset's simulation
   * ({kind: 'reference' | 'rig' | 'walk', duration_s, …}), which the worker runs, or
   * `{recording}`, a recorded run ({kind: 'bicycle', duration_s, …}), which the page
   * plays back. The next play simulates or plays it; a running simulation restarts.
   */
  designChanged(design, { simulation, recording }) {
    const playback = recording ? this.playbackOf(recording) : undefined;
    if (playback === null) return;
    this.source = playback?.source ?? this.worker;
    this.drawTrace = playback?.draw ?? this.draw;
    this.canvas.setAttribute('aria-label', playback?.label ?? this.label);
    if (playback?.note) {
      const note = document.createElement('span');
      note.textContent = playback.note;
      this.empty.replaceChildren(note);
    } else {
      this.empty.innerHTML = this.emptyNote;
    }
    this.design = design;
    this.ts = design.Ts;
    this.showRate();
    const shown = recording ?? simulation;
    this.reference = shown;
    this.lengthNode.textContent = typeof shown?.duration_s === 'number' ? String(shown.duration_s) : '–';
    this.playButton.disabled = !shown;
    if (this.playing || this.trace.length > 0) this.restart();
  }

  /** The playback of a recording (null, said, if it fails). */
  playbackOf(recording) {
    const make = this.recordings[recording.kind];
    try {
      if (!make) throw new Error(`the preset's recording is of kind ${JSON.stringify(recording.kind)}, which the page cannot play`);
      return make(recording);
    } catch (e) {
      this.playButton.disabled = true;
      this.onError(e);
      return null;
    }
  }

  /** Steps per second of wall time: real time (1/Ts) times the chosen speed. */
  get rate() {
    return Number(this.speed.value) / this.ts;
  }

  showRate() {
    const rate = this.rate;
    this.rateNode.textContent = rate >= 1000 ? `${Number((rate / 1000).toPrecision(3))} kHz` : `${Number(rate.toPrecision(3))} Hz`;
  }

  /** Forget the trace (a new preset). */
  clear() {
    this.pause();
    this.generation += 1;
    this.built = null;
    this.trace = new Trace();
    this.time.textContent = '0.000';
    this.canvas.getContext('2d').clearRect(0, 0, this.canvas.width, this.canvas.height);
    this.empty.hidden = false;
  }

  async build() {
    const generation = this.generation;
    const { value } = await this.source.call('simulate', { design: this.design, simulation: this.reference });
    if (generation !== this.generation) return false;
    this.built = this.design;
    this.steps = value.total;
    this.labels = value.labels; // what the trace's series are (the rig's are forces or angles)
    return true;
  }

  async play() {
    if (!this.design || !this.reference) return;
    if (this.trace.length >= this.steps) this.clear();
    this.setPlaying(true);
    const generation = this.generation;
    try {
      if (this.built !== this.design && !(await this.build())) return;
    } catch (e) {
      this.setPlaying(false);
      this.onError(e);
      return;
    }
    if (generation !== this.generation || !this.playing) return;
    this.lastFrame = null;
    this.carry = 0;
    const loop = ++this.loop;
    requestAnimationFrame((now) => this.frame(now, loop));
  }

  pause() {
    this.setPlaying(false);
  }

  /** Back to t = 0 with the current design (keeps playing if it was). */
  async restart() {
    const wasPlaying = this.playing;
    this.clear();
    if (wasPlaying) await this.play();
  }

  setPlaying(on) {
    this.playing = on;
    this.playButton.textContent = on ? 'Pause' : 'Play';
    this.playButton.setAttribute('aria-pressed', String(on));
  }

  /** One animation frame of the play loop `loop` (a newer play() ends older loops). */
  frame(now, loop) {
    if (!this.playing || loop !== this.loop) return;
    if (this.lastFrame !== null) this.carry += ((now - this.lastFrame) * this.rate) / 1000;
    this.lastFrame = now;
    const remaining = this.steps - this.trace.length;
    const steps = Math.min(Math.floor(this.carry), MAX_STEPS_PER_FRAME, remaining);
    if (steps > 0 && !this.inFlight) {
      this.carry -= steps;
      this.advance(steps);
    }
    if (this.carry > MAX_STEPS_PER_FRAME) this.carry = MAX_STEPS_PER_FRAME;
    requestAnimationFrame((t) => this.frame(t, loop));
  }

  async advance(steps) {
    const generation = this.generation;
    this.inFlight = true;
    try {
      const { value } = await this.source.call('advance', { steps });
      if (generation !== this.generation) return;
      this.trace.append(value);
      const done = this.trace.length >= this.steps;
      // A long trace takes long to draw: draw at most a third of the time, and whenever
      // the run stops (the end, a pause) so that the last samples show.
      if (done || !this.playing || performance.now() >= this.nextDraw) this.redraw();
      if (done) this.pause();
    } catch (e) {
      if (generation === this.generation) {
        this.pause();
        this.onError(e);
      }
    } finally {
      this.inFlight = false;
    }
  }

  redraw() {
    if (this.trace.length === 0) return;
    const trace = this.trace.view();
    const started = performance.now();
    this.drawTrace(this.canvas, { ...trace, labels: this.labels });
    const took = performance.now() - started;
    this.nextDraw = started + 3 * took;
    this.empty.hidden = true;
    const t = trace.t?.[trace.t.length - 1];
    this.time.textContent = typeof t === 'number' ? t.toFixed(3) : '–';
  }
}
