// The plant map's arithmetic, free of the page: roots as handles (a real root, or a
// conjugate pair held by its upper member), the view box of the s- or z-plane, keyboard
// steps and the accessible labels. Pure functions (tests/browser/modules.test.mjs style:
// they run in Node.js).

/** How small an imaginary part counts as a real root (relative to max(1, |λ|)). */
const REAL_TOL = 1e-9;

/**
 * Handles from `plantRoots` lists: poles first, then zeros; each real root one handle,
 * each conjugate pair one handle at its upper member (`pair: true`, `im > 0`).
 */
export function handlesOf(poles, zeros) {
  const handles = [];
  for (const [kind, roots] of [['pole', poles], ['zero', zeros]]) {
    for (const { re, im } of roots) {
      const real = Math.abs(im) <= REAL_TOL * Math.max(1, Math.hypot(re, im));
      if (real) handles.push({ kind, re, im: 0, pair: false });
      else if (im > 0) handles.push({ kind, re, im, pair: true });
    }
  }
  return handles;
}

/** The roots the handles stand for, each pair with its conjugate: `{ poles, zeros }`. */
export function rootsOf(handles) {
  const out = { poles: [], zeros: [] };
  for (const h of handles) {
    const list = h.kind === 'pole' ? out.poles : out.zeros;
    list.push({ re: h.re, im: h.pair ? h.im : 0 });
    if (h.pair) list.push({ re: h.re, im: -h.im });
  }
  return out;
}

/** The largest of 1, 2 and 5 times a power of ten not above `x` (> 0). */
export function niceStep(x) {
  const power = 10 ** Math.floor(Math.log10(x));
  const m = x / power;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * power;
}

/**
 * The square part of the plane shown: `{ cx, cy, half }` (centre and half-width). The
 * z-plane always holds the unit circle; the s-plane is centred on the origin's
 * imaginary axis and holds every root with a margin.
 */
export function viewOf(handles, continuous) {
  const reach = handles.reduce((m, h) => Math.max(m, Math.abs(h.re), Math.abs(h.im)), 0);
  if (!continuous) return { cx: 0, cy: 0, half: Math.max(1.25, 1.15 * reach) };
  return { cx: 0, cy: 0, half: Math.max(1, 1.3 * reach) };
}

/** The keyboard step in the view: 1/200 of its width (Shift: 1/10 of that; Alt: ×10). */
export function keyStep(view, { shiftKey = false, altKey = false } = {}) {
  const base = niceStep((2 * view.half) / 200);
  return shiftKey ? base / 10 : altKey ? base * 10 : base;
}

/** `x` rounded to the grid `step` (and its floating-point noise removed). */
export function snap(x, step) {
  const digits = Math.max(0, -Math.floor(Math.log10(step)) + 1);
  return Number((Math.round(x / step) * step).toFixed(digits));
}

/** A number for a label: three significant digits, a true minus sign. */
export function short(x) {
  const text = String(Number(x.toPrecision(3)));
  return text.replace(/^-/, '−');
}

/** "pole at 0.95 ± 0.1j, |z| = 0.955" (s for a continuous plant). */
export function label(h, continuous) {
  const at = h.pair ? `${short(h.re)} ± ${short(h.im)}j` : short(h.re);
  const size = Math.hypot(h.re, h.pair ? h.im : 0);
  return `${h.kind} at ${at}, |${continuous ? 's' : 'z'}| = ${short(size)}`;
}

/** Whether a root at (re, im) is stable (a pole) or minimum phase (a zero). */
export function inside(re, im, continuous) {
  return continuous ? re < 0 : Math.hypot(re, im) < 1;
}

/**
 * A drag with the modifier that changes a root's shape: the real root `handles[index]`
 * dragged off the real axis (|im| > `near`) becomes a conjugate pair, taking the nearest
 * other real root of its kind as its partner (the degree stays) or, with none, gaining
 * its conjugate; a pair dragged onto the axis (|im| ≤ `near`) splits into two real roots
 * at the same place. Returns the new handles and the dragged handle's index in them
 * (the same ones when nothing changes shape).
 */
export function reshape(handles, index, im, near) {
  const h = handles[index];
  if (h.pair === Math.abs(im) > near) return { handles, index };
  const moved = handles.map((o, i) => (i === index ? { ...o, im: h.pair ? 0 : Math.abs(im), pair: !h.pair } : o));
  if (h.pair) return { handles: [...moved, { kind: h.kind, re: h.re, im: 0, pair: false }], index };
  let partner = -1;
  handles.forEach((o, i) => {
    const closer = partner < 0 || Math.abs(o.re - h.re) < Math.abs(handles[partner].re - h.re);
    if (i !== index && o.kind === h.kind && !o.pair && closer) partner = i;
  });
  if (partner < 0) return { handles: moved, index };
  return { handles: moved.filter((_, i) => i !== partner), index: partner < index ? index - 1 : index };
}
