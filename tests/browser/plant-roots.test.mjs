// The plant map's pure arithmetic (www/plant-roots.js) in Node.js: handles and roots,
// the view, keyboard steps, snapping, the accessible labels, and splitting and merging
// pairs.
//
//   node --test plant-roots.test.mjs
import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  handlesOf, inside, keyStep, label, niceStep, reshape, rootsOf, short, snap, viewOf,
} from '../../www/plant-roots.js';

test('roots become handles (a pair once, at its upper member) and back', () => {
  const poles = [{ re: 0.9, im: -0.1 }, { re: 0.5, im: 0 }, { re: 0.9, im: 0.1 }];
  const zeros = [{ re: 1.05, im: 1e-12 }];
  const handles = handlesOf(poles, zeros);
  assert.deepEqual(handles, [
    { kind: 'pole', re: 0.5, im: 0, pair: false },
    { kind: 'pole', re: 0.9, im: 0.1, pair: true },
    { kind: 'zero', re: 1.05, im: 0, pair: false },
  ]);
  assert.deepEqual(rootsOf(handles), {
    poles: [{ re: 0.5, im: 0 }, { re: 0.9, im: 0.1 }, { re: 0.9, im: -0.1 }],
    zeros: [{ re: 1.05, im: 0 }],
  });
});

test('views, steps and snapping', () => {
  assert.deepEqual(viewOf([{ re: 0.5, im: 0 }], false), { cx: 0, cy: 0, half: 1.25 });
  assert.deepEqual(viewOf([{ re: -1, im: 10 }], true), { cx: 0, cy: 0, half: 13 });
  assert.equal(niceStep(0.0125), 0.01);
  assert.equal(niceStep(0.3), 0.2);
  assert.equal(niceStep(7), 5);
  const view = { cx: 0, cy: 0, half: 1.25 };
  assert.equal(keyStep(view), 0.01);
  assert.equal(keyStep(view, { shiftKey: true }), 0.001);
  assert.equal(keyStep(view, { altKey: true }), 0.1);
  assert.equal(snap(0.1 + 0.2, 0.01), 0.3);
  assert.equal(snap(0.5 + 3 * 0.01, 0.01), 0.53);
  assert.equal(snap(-1.23456, 0.001), -1.235);
});

test('labels name the kind, the place and the size', () => {
  assert.equal(label({ kind: 'pole', re: 0.95, im: 0.1, pair: true }, false), 'pole at 0.95 ± 0.1j, |z| = 0.955');
  assert.equal(label({ kind: 'zero', re: -3, im: 0, pair: false }, true), 'zero at −3, |s| = 3');
  assert.equal(short(-0.000123456), '−0.000123');
  assert.equal(inside(0.5, 0.8, false), true);
  assert.equal(inside(0.8, 0.8, false), false);
  assert.equal(inside(-0.1, 5, true), true);
});

test('with the modifier a real root leaves the axis as a pair, and a pair lands as two real roots', () => {
  const pole = (re, im = 0) => ({ kind: 'pole', re, im, pair: im !== 0 });
  const zero = { kind: 'zero', re: 1.05, im: 0, pair: false };
  const handles = [pole(0.5), zero, pole(0.9)];
  // Within `near` of the axis nothing changes shape.
  assert.equal(reshape(handles, 0, 0.005, 0.01).handles, handles);
  // Off it, the nearest other real pole (0.9, not the zero) becomes the partner: the degree stays.
  const merged = reshape(handles, 2, 0.2, 0.01);
  assert.deepEqual(merged, { handles: [zero, pole(0.9, 0.2)], index: 1 });
  assert.deepEqual(rootsOf(merged.handles).poles, [{ re: 0.9, im: 0.2 }, { re: 0.9, im: -0.2 }]);
  // A root with no real partner of its kind gains its conjugate.
  assert.deepEqual(reshape(handles, 1, -0.3, 0.01), { handles: [pole(0.5), { ...zero, im: 0.3, pair: true }, pole(0.9)], index: 1 });
  // Back onto the axis the pair splits into a double real root, and the input is not changed.
  const split = reshape(merged.handles, 1, 0.001, 0.01);
  assert.deepEqual(split, { handles: [zero, pole(0.9), pole(0.9)], index: 1 });
  assert.deepEqual(merged.handles[1], pole(0.9, 0.2));
});
