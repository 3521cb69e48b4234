// Node.js tests of the tuning bench's page modules that need no browser: the pinned
// designs in the link (www/pins.js), the undo history (www/history.js) and the
// requirement check and figure cells (www/bench.js).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MAX_PINS, checkPins, hashWithPins, pinsFromHash } from '../../www/pins.js';
import { History, MAX_STEPS } from '../../www/history.js';
import { meets, specCells } from '../../www/bench.js';
import { designFromHash, designToHash } from '../../www/state.js';

const design = { Ts: 0.1, preview: 20, norm: 'h2', information: 'full', setup: { kind: 'tracking', G: { tf: '1/(z-0.5)' } } };

test('pins travel in the hash beside the design, and damaged ones are named', () => {
  const pins = [{ name: 'short', design: { ...design, preview: 5 } }, { name: 'long', design }];
  const hash = hashWithPins(designToHash(design), pins);
  assert.match(hash, /^design=[A-Za-z0-9_-]+&pins=[A-Za-z0-9_-]+$/);
  assert.deepEqual(pinsFromHash(`#${hash}`), pins);
  assert.deepEqual(designFromHash(`#${hash}`), design, 'the design still reads');
  assert.equal(hashWithPins(hash, []), designToHash(design), 'no pins, no parameter');
  assert.equal(pinsFromHash(`#${designToHash(design)}`), null);
  assert.throws(() => pinsFromHash('#pins=%%%'), /the link's pinned designs cannot be read/);
  assert.throws(() => checkPins({}, 'x'), /x are not a list/);
  assert.throws(() => checkPins([{ name: 'a', design: [1] }], 'x'), /pin 1 holds no design/);
  const many = checkPins(Array.from({ length: 9 }, () => ({ name: ' ', design })), 'x');
  assert.equal(many.length, MAX_PINS);
  assert.equal(many[1].name, 'pin 2', 'a blank name gets one');
});

test('the history records changed states only, drops the redo branch and keeps the newest', () => {
  const h = new History();
  assert.equal(h.record({ n: 1 }), true);
  assert.equal(h.record({ n: 1 }), false, 'an equal state is not a step');
  h.record({ n: 2 });
  h.record({ n: 3 });
  assert.deepEqual(h.undo(), { n: 2 });
  assert.deepEqual(h.undo(), { n: 1 });
  assert.equal(h.canUndo, false);
  assert.deepEqual(h.redo(), { n: 2 });
  h.record({ n: 9 });
  assert.equal(h.canRedo, false, 'a new edit drops the redo branch');
  for (let i = 0; i < 2 * MAX_STEPS; i += 1) h.record({ i });
  assert.equal(h.entries.length, MAX_STEPS);
  const stored = new Map();
  const storage = { getItem: (k) => stored.get(k) ?? null, setItem: (k, v) => stored.set(k, v) };
  h.undo();
  h.save(storage);
  const back = History.load(storage);
  assert.deepEqual([back.at, back.current], [h.at, h.current], 'a reload keeps the cursor');
  stored.set('preview-lab-history', '{broken');
  assert.equal(History.load(storage).current, null, 'a corrupt history is dropped');
});

test('requirements are met only by figures within every bound', () => {
  const f = { riseTime: 1, overshootPercent: 4, settlingTime: 2, steadyStateError: 0, peakControl: 10, anticipationSamples: 3 };
  assert.equal(meets(f, {}), true);
  assert.equal(meets(f, { overshootPercent: 5, settlingTime: 2, peakControl: 10 }), true);
  assert.equal(meets(f, { overshootPercent: 3.9 }), false);
  assert.equal(meets({ ...f, settlingTime: null }, { settlingTime: 100 }), false, 'never settling fails');
  assert.deepEqual(specCells({ preview: 7, figures: f }), ['7', '1 s', '4 %', '2 s', '0', '10', '3 samples']);
});
