// The synthesis worker: a module worker that loads the same WebAssembly build as the page
// and runs what may take long (compute, the simulator, the JSON exports), so that the page
// keeps answering while a design at N = 1000 is synthesised. The page draws the results.
//
// Messages in: { id, type, args }; out: { id, value } or { id, error: { message, field } }.
import init, {
  compute, computeJson, controllerJson, designJson, exportController, noisyBenefit, smallestPreview, Simulator,
} from './pkg/preview_wasm.js';

const ready = init();
/** The closed-loop simulator of the last 'simulate' request. */
let simulator = null;

/** The typed arrays inside `value`, to transfer instead of copy. */
function transferables(value, found = []) {
  if (ArrayBuffer.isView(value)) {
    found.push(value.buffer);
  } else if (value !== null && typeof value === 'object') {
    for (const item of Object.values(value)) transferables(item, found);
  }
  return found;
}

const handlers = {
  compute: ({ design }) => compute(design),
  computeJson: ({ design }) => computeJson(design),
  controllerJson: ({ design }) => controllerJson(design),
  designJson: ({ design }) => designJson(design),
  exportController: ({ design, language, name }) => exportController(design, language, name),
  noisyBenefit: ({ design }) => noisyBenefit(design),
  smallestPreview: ({ design, requirements, limit }) => smallestPreview(design, requirements, limit),
  simulate: ({ design, simulation }) => {
    simulator?.free();
    simulator = null;
    simulator = new Simulator(design, simulation);
    return { total: simulator.total, labels: simulator.labels };
  },
  advance: ({ steps }) => {
    if (simulator === null) throw new Error('no simulation is running: press play first');
    return simulator.advance(steps);
  },
  reset: () => {
    simulator?.reset();
    return true;
  },
};

self.onmessage = async ({ data: { id, type, args } }) => {
  try {
    await ready;
    const started = performance.now();
    const value = handlers[type](args);
    const workerMs = performance.now() - started;
    self.postMessage({ id, value, workerMs }, transferables(value));
  } catch (e) {
    const message = e instanceof Error ? e.message : String(e);
    self.postMessage({ id, error: { message, field: e?.field ?? null } });
  }
};
