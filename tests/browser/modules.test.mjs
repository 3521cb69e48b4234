// The page's plain modules run in Node.js (no browser): the URL/storage code of
// www/state.js, the design↔controls mapping of www/design.js, the coalescing of
// www/latest.js, the trace buffer of www/simulation.js and the bicycle playback and
// eigenvalue chart of www/bicycle.js.
//
//   node --test modules.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  toBase64Url, fromBase64Url, designToHash, designFromHash, parseDesign, loadSaved, save,
  STORAGE_KEY,
} from '../../www/state.js';
import {
  GammaScale, domainFromEditor, domainToEditor, fieldTarget, forCompute, plantFromEditor, plantToEditor, roundGamma,
  stepsFromEditor, stepsToEditor, weightFromEditor, weightToEditor,
} from '../../www/design.js';
import { LatestOnly } from '../../www/latest.js';
import { Trace } from '../../www/simulation.js';
import { BicycleEigenvalues, PRESET_PARAMETERS, bicyclePlayback } from '../../www/bicycle.js';

const design = {
  Ts: 0.001,
  setup: { kind: 'tracking', G: { tf: '101/(s*(s^2+2*s+101))' }, domain: 'continuous', We: '100/(1-z)' },
  preview: 30, norm: 'hinf', information: 'full', gamma: null, note: 'Φ·γ — ünïcode',
};

/** A Storage-like object over a Map (setItem can be made to throw). */
function memoryStorage(initial = {}, { full = false } = {}) {
  const map = new Map(Object.entries(initial));
  return {
    getItem: (k) => (map.has(k) ? map.get(k) : null),
    setItem: (k, v) => { if (full) throw new Error('QuotaExceededError'); map.set(k, String(v)); },
    map,
  };
}

test('base64url round-trips any UTF-8 text and uses only URL-safe characters', () => {
  for (const text of ['', 'a', 'ab', 'abc', '{"γ":1}', 'Φr − zg ✓', 'x'.repeat(100_000), '\u{1F600}??>>']) {
    const code = toBase64Url(text);
    assert.match(code, /^[A-Za-z0-9_-]*$/);
    assert.equal(fromBase64Url(code), text);
  }
  // Independent encoder: Node's Buffer.
  assert.equal(toBase64Url('??>>~~'), Buffer.from('??>>~~').toString('base64url'));
});

test('a damaged link is an error that says so', () => {
  assert.throws(() => fromBase64Url('ab$cd'), /damaged/);
  assert.throws(() => fromBase64Url('a'), /damaged/);
  assert.throws(() => fromBase64Url(toBase64Url('x').slice(0, 0) + '_w'), /damaged/); // 0xFF: not UTF-8
  assert.throws(() => designFromHash(`#design=${toBase64Url('{not json')}`), /the link is not JSON/);
  assert.throws(() => designFromHash(`#design=${toBase64Url('[1,2]')}`), /an array, not a design object/);
});

test('the design round-trips through the URL hash', () => {
  const hash = `#${designToHash(design)}`;
  assert.match(hash, /^#design=[A-Za-z0-9_-]+$/);
  assert.deepEqual(designFromHash(hash), design);
  assert.equal(designFromHash(''), null);
  assert.equal(designFromHash('#other=1'), null);
  assert.deepEqual(designFromHash(`#x=1&${designToHash(design)}`), design);
});

test('loadSaved prefers the link, then storage, and reports what it could not read', () => {
  const stored = { ...design, preview: 7 };
  const storage = memoryStorage({ [STORAGE_KEY]: JSON.stringify(stored) });
  assert.deepEqual(loadSaved({ hash: `#${designToHash(design)}` }, storage), { design, source: 'link' });
  assert.deepEqual(loadSaved({ hash: '' }, storage), { design: stored, source: 'storage' });
  const problems = [];
  assert.deepEqual(loadSaved({ hash: '#design=$$' }, storage, problems), { design: stored, source: 'storage' });
  assert.equal(problems.length, 1);
  assert.match(problems[0], /damaged/);
  const broken = memoryStorage({ [STORAGE_KEY]: '{' });
  const more = [];
  assert.equal(loadSaved({ hash: '' }, broken, more), null);
  assert.match(more[0], /kept in this browser is not JSON/);
  assert.equal(loadSaved({ hash: '' }, null), null);
  const throwing = { getItem() { throw new Error('SecurityError'); } };
  assert.equal(loadSaved({ hash: '' }, throwing), null);
});

test('save writes the hash without a history entry and the storage, surviving full storage', () => {
  const calls = [];
  const history = { replaceState: (...args) => calls.push(args) };
  const location = { pathname: '/lab/', search: '?x=1' };
  const storage = memoryStorage();
  const url = save(design, { history, location, storage });
  assert.equal(calls.length, 1);
  assert.equal(calls[0][2], url);
  assert.ok(url.startsWith('/lab/?x=1#design='));
  assert.deepEqual(designFromHash(url.slice(url.indexOf('#'))), design);
  assert.deepEqual(JSON.parse(storage.map.get(STORAGE_KEY)), design);
  assert.doesNotThrow(() => save(design, { history, location, storage: memoryStorage({}, { full: true }) }));
});

test('parseDesign names its source', () => {
  assert.throws(() => parseDesign('nope', 'the file a.json'), /the file a\.json is not JSON/);
  assert.throws(() => parseDesign('3', 'the file a.json'), /holds 3, not a design object/);
  assert.deepEqual(parseDesign('{"Ts":1}', 'x'), { Ts: 1 });
});

test('G maps to the editor and back in each of its forms', () => {
  const forms = [
    [{ tf: '101/(s*(s^2+2*s+101))' }, 'tf'],
    [{ tf: [['1/(s+1)', '2/(s+3)']] }, 'tf'],
    [{ zpk: { zeros: [], poles: [0, [-1, 10], [-1, -10]], gain: 101 } }, 'zpk'],
    [{ A: [[0.9, 1], [0, 0.5]], B: [[0], [1]], C: [[1, 0]], D: [[0]] }, 'ss'],
  ];
  for (const [g, format] of forms) {
    const shown = plantToEditor(g);
    assert.equal(shown.format, format);
    assert.deepEqual(plantFromEditor(shown.format, shown.text), g);
  }
  assert.deepEqual(plantToEditor(undefined), { format: 'tf', text: '' });
  // Text that cannot be the chosen form names the field, as the bindings' errors do.
  for (const [format, text, field] of [['zpk', '{"gain": 1', 'setup.G.zpk'], ['ss', '[1]', 'setup.G'],
    ['tf', '[["1/(s+1)"', 'setup.G.tf']]) {
    assert.throws(() => plantFromEditor(format, text), (e) => e.field === field && e.message.startsWith(`${field}: `));
  }
});

test('the time domain and the weights map to the editors and back', () => {
  for (const setup of [{ domain: 'discrete' }, { domain: 'continuous', discretise: 'tustin' },
    { domain: 'continuous', discretise: 'zoh' }]) {
    assert.deepEqual(domainFromEditor(domainToEditor(setup)), setup);
  }
  assert.equal(domainToEditor({}), 'discrete', 'the setup default');
  assert.equal(domainToEditor({ domain: 'continuous' }), 'tustin', 'the setup default method');
  for (const weight of ['100/(1-z)', 1000, ['1', '2/(z-0.5)'], [[1, 0], [0, 2]], { A: [[0.5]], B: [[1]], C: [[1]], D: [[1]] }]) {
    assert.deepEqual(weightFromEditor(weightToEditor(weight)), weight);
  }
  assert.equal(weightFromEditor('  '), undefined, 'empty: the default 1');
  assert.equal(weightToEditor(undefined), '');
});

test('the step chart compares the listed lengths with the design\'s own N', () => {
  assert.deepEqual(stepsFromEditor('0, 30  200;5'), [0, 30, 200, 5]);
  assert.equal(stepsFromEditor('  '), undefined);
  assert.throws(() => stepsFromEditor('0, -3'), (e) => e.field === 'steps' && /"-3" is not a preview length/.test(e.message));
  assert.throws(() => stepsFromEditor('1.5'), (e) => e.field === 'steps');
  assert.equal(stepsToEditor([0, 30]), '0, 30');
  assert.equal(stepsToEditor(undefined), '');
  assert.deepEqual(forCompute({ preview: 50, steps: [200, 0, 30] }).steps, [0, 30, 50, 200]);
  assert.deepEqual(forCompute({ preview: 30, steps: [0, 30] }).steps, [0, 30], 'N once');
  assert.equal(forCompute({ preview: 30 }).steps, undefined, 'the bindings choose');
});

test('error fields name the control to mark', () => {
  assert.equal(fieldTarget('steps[1]'), 'step-previews');
  assert.equal(fieldTarget('setup.G.tf'), 'plant-editor');
  assert.equal(fieldTarget('setup.G.zpk.poles[1]'), 'plant-editor');
  assert.equal(fieldTarget('setup.G'), 'plant-editor');
  assert.equal(fieldTarget('setup'), 'plant-editor', 'the problem as a whole');
  assert.equal(fieldTarget('simulation.reference.period_s'), 'sim-play');
  assert.equal(fieldTarget('setup.domain'), 'plant-domain');
  assert.equal(fieldTarget('setup.discretise'), 'plant-domain');
  assert.equal(fieldTarget('setup.We'), 'we-editor');
  assert.equal(fieldTarget('setup.Wr[0]'), 'wr-editor');
  assert.equal(fieldTarget('setup.preview_noise'), 'preview-noise');
  assert.equal(fieldTarget('setup.kind'), null);
  assert.equal(fieldTarget('preview'), 'preview-length');
  assert.equal(fieldTarget('gamma'), 'gamma');
  assert.equal(fieldTarget('Ts'), 'sample-time');
  assert.equal(fieldTarget('plant.A[0]'), null);
  assert.equal(fieldTarget(null), null);
});

test('the γ scale is logarithmic, marks both bounds, and inverts', () => {
  const scale = new GammaScale(200, 1000);
  assert.ok(scale.gamma(0) < 200 && scale.gamma(1000) > 1000 * 10);
  for (const gamma of [200, 1000, 5000]) {
    const p = scale.position(gamma);
    assert.ok(Math.abs(scale.gamma(p) / gamma - 1) < 0.01, `γ = ${gamma} at ${p}`);
  }
  // Equal ratios, equal distances.
  assert.equal(scale.position(2000) - scale.position(1000), scale.position(4000) - scale.position(2000));
  assert.equal(scale.position(1e-9), 0);
  assert.equal(scale.position(1e12), 1000);
  assert.ok(scale.fraction(200) < scale.fraction(1000));
  // γ_low missing or not below γ_opt: the scale still works.
  assert.ok(Number.isFinite(new GammaScale(undefined, 3).gamma(500)));
  assert.equal(roundGamma(1234.5678), 1235);
});

test('LatestOnly gives up a job that runs too long while a newer one waits, and only then', async () => {
  const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
  const rejecters = new Map();
  const resolvers = new Map();
  const cancelled = [];
  const finished = [];
  const runner = new LatestOnly(
    (job) => new Promise((resolve, reject) => { resolvers.set(job, resolve); rejecters.set(job, reject); }),
    (job, outcome) => finished.push([job, outcome.error?.message ?? outcome.value]),
    {
      patienceMs: 40,
      cancel: (job) => { cancelled.push(job); rejecters.get(job)(new Error(`cancelled ${job}`)); },
    },
  );
  // Alone, a slow job is left to finish.
  runner.submit('slow alone');
  await sleep(80);
  assert.deepEqual(cancelled, []);
  assert.ok(runner.elapsedMs >= 40, `${runner.elapsedMs} ms`);
  resolvers.get('slow alone')('done');
  await sleep(0);
  // A job that ends within its patience is not cancelled although a newer one waits.
  runner.submit('quick');
  runner.submit('next');
  await sleep(10);
  resolvers.get('quick')('done');
  await sleep(60);
  assert.deepEqual(cancelled, [], 'quick ended in time');
  // A newer job waits on a slow one: the slow one is cancelled once, and the newest runs.
  resolvers.get('next')('done');
  await sleep(0);
  runner.submit('slow');
  runner.submit('newer');
  runner.submit('newest');
  await sleep(80);
  assert.deepEqual(cancelled, ['slow']);
  assert.equal(runner.cancelled, 1);
  assert.equal(runner.running, 'newest');
  resolvers.get('newest')('done');
  await sleep(0);
  assert.deepEqual(finished, [
    ['slow alone', 'done'], ['quick', 'done'], ['next', 'done'], ['slow', 'cancelled slow'], ['newest', 'done'],
  ]);
  assert.equal(runner.busy, false);
  assert.equal(runner.elapsedMs, 0);
});

test('LatestOnly runs one job at a time and only the newest of those that waited', async () => {
  const ran = [];
  const finished = [];
  let release;
  const runner = new LatestOnly(
    (job) => { ran.push(job); return new Promise((resolve) => { release = () => resolve(job * 10); }); },
    (job, outcome) => finished.push([job, outcome]),
  );
  runner.submit(1);
  for (let job = 2; job <= 5; job += 1) runner.submit(job);
  await new Promise((r) => setImmediate(r));
  assert.deepEqual(ran, [1]);
  assert.equal(runner.busy, true);
  release();
  await new Promise((r) => setImmediate(r));
  assert.deepEqual(ran, [1, 5], 'jobs 2–4 were replaced by 5');
  assert.equal(runner.skipped, 3);
  release();
  await new Promise((r) => setImmediate(r));
  assert.deepEqual(finished, [[1, { value: 10 }], [5, { value: 50 }]]);
  assert.equal(runner.busy, false);

  const failing = [];
  const errors = new LatestOnly(() => Promise.reject(new Error('bad plant')), (job, o) => failing.push(o.error.message));
  errors.submit('x');
  await new Promise((r) => setImmediate(r));
  assert.deepEqual(failing, ['bad plant']);
});

test('the trace grows by chunks without losing samples', () => {
  const trace = new Trace();
  let k = 0;
  for (const size of [1, 16, 1000, 3000, 7]) {
    const t = Float64Array.from({ length: size }, (_, i) => (k + i) / 1000);
    trace.append({ t, r: t.map((x) => 2 * x), z: Array.from(t, (x) => -x), label: 'not a series' });
    k += size;
  }
  const view = trace.view();
  assert.equal(trace.length, k);
  assert.deepEqual(Object.keys(view).sort(), ['r', 't', 'z']);
  for (let i = 0; i < k; i += 1) {
    assert.equal(view.t[i], i / 1000);
    assert.equal(view.r[i], (2 * i) / 1000);
    assert.equal(view.z[i], -i / 1000);
  }
});

test('the bicycle playback hands out the recorded times in order and draws the newest', async () => {
  const recording = { kind: 'bicycle', trajectory: { t: [0, 0.02, 0.04, 0.06, 0.08] } };
  const drawn = [];
  const { source, draw } = bicyclePlayback(recording, (canvas, r, t) => drawn.push([canvas, r, t]));
  assert.deepEqual((await source.call('simulate', {})).value, { total: 5 });
  const trace = new Trace();
  for (const steps of [2, 2, 2]) trace.append((await source.call('advance', { steps })).value);
  assert.deepEqual([...trace.view().t], recording.trajectory.t);
  draw('canvas', trace.view());
  assert.deepEqual(drawn, [['canvas', recording, 0.08]]);
  // A new run starts from the beginning.
  await source.call('simulate', {});
  assert.deepEqual((await source.call('advance', { steps: 1 })).value.t, [0]);
  await assert.rejects(source.call('reset', {}), /no 'reset'/);
  assert.throws(() => bicyclePlayback({ kind: 'bicycle' }, () => {}), /trajectory\.t.*regenerate/);
});

test('the bicycle eigenvalue chart shows for a bicycle recording only, its sweep computed once per recording', () => {
  const section = { hidden: true };
  const sweeps = [];
  const drawn = [];
  const chart = new BicycleEigenvalues({ section, canvas: 'canvas' }, {
    sweep: (parameters) => { sweeps.push(parameters); return { sweep: sweeps.length }; },
    draw: (canvas, sweep, speeds) => drawn.push([canvas, sweep.sweep, speeds]),
  });
  const recording = { kind: 'bicycle', trajectory: { speed: [10, 6, 9] } };
  chart.show(recording);
  assert.equal(section.hidden, false);
  chart.redraw();
  chart.show(recording);
  assert.deepEqual(sweeps, [PRESET_PARAMETERS], 'one sweep for the recording, of the thesis set');
  assert.deepEqual(drawn, Array(3).fill(['canvas', 1, [10, 6, 9]]));
  chart.show(undefined);
  assert.equal(section.hidden, true);
  chart.redraw();
  assert.equal(drawn.length, 3, 'nothing drawn while hidden');
  chart.show({ kind: 'rig' });
  assert.equal(section.hidden, true);
  chart.show({ ...recording });
  assert.equal(sweeps.length, 2, 'a newly loaded recording is swept again');
});
