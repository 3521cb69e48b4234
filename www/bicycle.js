// The bicycle preset's recorded closed-loop run (thesis §9.9.4, Fig. 9.9), played by the
// page's Simulation (simulation.js) in real time: a stand-in for the worker's Simulator
// that hands out the recording's sample times, and a draw function that shows the frame
// at the newest of them through the wasm export drawBicycle (top view of the planned
// path with the bicycle at t, roll and steer traces with a cursor at t). Below it, the
// bicycle's linearised eigenvalues against speed (Meijaard et al. 2007, Fig. 3) with the
// run's speeds: BicycleEigenvalues.

/**
 * The parameter set the bicycle preset was generated with: its run is of
 * BicycleParameters::thesis (core/src/presets/bicycle.rs runs the scenario on
 * Bicycle::thesis). The recording does not name it.
 */
export const PRESET_PARAMETERS = 'thesis';

/**
 * The playback of `recording` (a preset's `recording` block, kind "bicycle") for
 * `new Simulation(…, { recordings: { bicycle: (r) => bicyclePlayback(r, drawBicycle) } })`.
 * @param {{ trajectory: { t: number[] } }} recording
 * @param {(canvas: HTMLCanvasElement, recording: object, t: number) => void} drawBicycle
 */
export function bicyclePlayback(recording, drawBicycle) {
  const times = recording?.trajectory?.t;
  if (!Array.isArray(times) || times.length < 2) {
    throw new Error('the bicycle recording has no trajectory.t of two or more times: regenerate www/presets/bicycle-chicane.json');
  }
  let done = 0;
  const source = {
    async call(method, args) {
      if (method === 'simulate') {
        done = 0;
        return { value: { total: times.length } };
      }
      if (method === 'advance') {
        const t = times.slice(done, done + args.steps);
        done += t.length;
        return { value: { t } };
      }
      throw new Error(`the bicycle playback has no '${method}'`);
    },
  };
  const draw = (canvas, trace) => drawBicycle(canvas, recording, trace.t[trace.t.length - 1]);
  const label = 'Recorded closed-loop bicycle run: top view of the planned path and the bicycle, roll and steer angles against time';
  const note = 'Play replays the recorded closed-loop run (the gain-scheduled controller on the nonlinear bicycle) '
    + 'in real time, 50 samples a second: the top view with the bicycle on its path, and its roll and steer angles.';
  return { source, draw, label, note };
}

/**
 * The eigenvalue chart of the bicycle preset: shown while a preset with a bicycle
 * recording is loaded, hidden otherwise. The sweep is computed once per loaded recording
 * (`sweep(parameters)`, the wasm export bicycleEigenvalues) and drawn again on `redraw`
 * (`draw(canvas, sweep, speeds)`, drawBicycleEigenvalues, with the run's forward speeds).
 */
export class BicycleEigenvalues {
  /**
   * @param {{ section: HTMLElement, canvas: HTMLCanvasElement }} nodes
   * @param {{ sweep: (parameters: string) => object,
   *           draw: (canvas: HTMLCanvasElement, sweep: object, speeds: number[]) => void }} wasm
   */
  constructor({ section, canvas }, { sweep, draw }) {
    Object.assign(this, { section, canvas, sweep, draw });
    this.recording = null;
    this.data = null;
  }

  /** Shows the chart for `recording` (a preset's `recording`, or none: hidden). */
  show(recording) {
    const bicycle = recording?.kind === 'bicycle' ? recording : null;
    this.section.hidden = !bicycle;
    if (bicycle !== this.recording) {
      this.recording = bicycle;
      this.data = bicycle ? { sweep: this.sweep(PRESET_PARAMETERS), speeds: bicycle.trajectory?.speed ?? [] } : null;
    }
    this.redraw();
  }

  /** Draws the chart again (e.g. at a new size); nothing while it is hidden. */
  redraw() {
    if (this.data) this.draw(this.canvas, this.data.sweep, this.data.speeds);
  }
}
