// The design as the page's controls show it, and back: the one place that knows how the
// design JSON's `"setup"` (core/src/design/setup.rs: G as tf / zpk / state space, the
// setup's domain and discretisation, weights We, Wu, Wr) maps onto the editors. Pure
// functions (tests/browser/modules.test.mjs runs them in Node.js).

/** The weights of a tracking setup, in the order the weights editor shows them. */
export const WEIGHTS = [
  { key: 'We', id: 'we-editor', label: 'We, on the tracking error e' },
  { key: 'Wu', id: 'wu-editor', label: 'Wu, on the control u' },
  { key: 'Wr', id: 'wr-editor', label: 'Wr, shaping the reference r = Wr·η' },
];

/** What each form of G looks like, for the editor's placeholder and error messages. */
export const EXAMPLES = {
  tf: '101/(s*(s^2+2*s+101))',
  zpk: '{"zeros": [], "poles": [0, [-1, 10], [-1, -10]], "gain": 101}',
  ss: '{"A": [[0.9]], "B": [[1]], "C": [[1]], "D": [[0]]}',
};

/** An Error that names the design field at fault, as the bindings' errors do. */
function fieldError(field, message) {
  const error = new Error(`${field}: ${message}`);
  error.field = field;
  return error;
}

/** JSON text, or undefined when it is not JSON. */
function tryJson(text) {
  try {
    return JSON.parse(text);
  } catch {
    return undefined;
  }
}

/** Numbers-only JSON on one line, spaced for reading: {"gain": 100, "poles": [[1, 10]]}. */
const spaced = (value) => JSON.stringify(value).replace(/,/g, ', ').replace(/":/g, '": ');

/** The editor's form and text for the setup's G. */
export function plantToEditor(g) {
  if (g && typeof g === 'object' && 'zpk' in g) {
    return { format: 'zpk', text: spaced(g.zpk) };
  }
  if (g && typeof g === 'object' && 'A' in g) {
    const { A, B, C, D } = g;
    return { format: 'ss', text: ['A', 'B', 'C', 'D'].map((k) => `"${k}": ${spaced({ A, B, C, D }[k])}`).join(',\n')
      .replace(/^/, '{').concat('}') };
  }
  const tf = g?.tf ?? '';
  return { format: 'tf', text: typeof tf === 'string' ? tf : JSON.stringify(tf) };
}

/**
 * The setup's G from the editor's form and text. A transfer function is text, or a
 * transfer matrix as JSON rows of text; zpk and state space are JSON objects. Throws a
 * `fieldError` naming `setup.G.<form>` when the text cannot be that form.
 */
export function plantFromEditor(format, text) {
  const trimmed = text.trim();
  if (format === 'tf') {
    if (trimmed.startsWith('[')) {
      const rows = tryJson(trimmed);
      if (rows === undefined) {
        throw fieldError('setup.G.tf', 'a transfer matrix is JSON rows of text, e.g. [["1/(s+1)", "2/(s+3)"]]');
      }
      return { tf: rows };
    }
    return { tf: text };
  }
  const value = tryJson(trimmed);
  const isObject = value !== null && typeof value === 'object' && !Array.isArray(value);
  if (format === 'zpk') {
    if (!isObject) {
      throw fieldError('setup.G.zpk', `write the zeros, poles and gain as JSON, e.g. ${EXAMPLES.zpk} (a complex root is [re, im])`);
    }
    return { zpk: value };
  }
  if (!isObject) {
    throw fieldError('setup.G', `write the state space as JSON matrices (arrays of rows), e.g. ${EXAMPLES.ss}`);
  }
  return value;
}

/** The editor's time choice for a setup: "discrete", "tustin" or "zoh". */
export function domainToEditor(setup) {
  if (setup?.domain !== 'continuous') return 'discrete';
  return setup.discretise === 'zoh' ? 'zoh' : 'tustin';
}

/** The setup's `domain` and `discretise` keys for the editor's time choice. */
export function domainFromEditor(choice) {
  return choice === 'discrete' ? { domain: 'discrete' } : { domain: 'continuous', discretise: choice };
}

/** A weight as its editor shows it: text as is, numbers, arrays and objects as JSON. */
export function weightToEditor(weight) {
  if (weight === undefined || weight === null) return '';
  return typeof weight === 'string' ? weight : JSON.stringify(weight);
}

/**
 * A weight from its editor: empty means the default (1, left out); JSON (a number, a
 * diagonal of texts, a matrix, {"A","B","C","D"}) is taken as such; anything else is a
 * transfer function as text.
 */
export function weightFromEditor(text) {
  const trimmed = text.trim();
  if (trimmed === '') return undefined;
  const value = tryJson(trimmed);
  return value === undefined ? text : value;
}

/** Which control a JSON path of a design error names (an element id), or null. */
export function fieldTarget(path) {
  if (!path) return null;
  if (/^setup\.(domain|discretise)\b/.test(path)) return 'plant-domain';
  // The whole setup (an assumption or Riccati failure of the problem it makes): beside G.
  if (/^setup(\.G\b|$)/.test(path)) return 'plant-editor';
  if (/^setup\.preview_noise\b/.test(path)) return 'preview-noise';
  const weight = /^setup\.(\w+)/.exec(path);
  if (weight) return WEIGHTS.find((w) => w.key === weight[1])?.id ?? null;
  const top = /^(\w+)/.exec(path)?.[1];
  return {
    Ts: 'sample-time', preview: 'preview-length', gamma: 'gamma', norm: 'norm', information: 'information',
    steps: 'step-previews', simulation: 'sim-play',
  }[top] ?? null;
}

/**
 * The step chart's comparison lengths from their editor: whole numbers separated by
 * commas or spaces; empty means the bindings' default (undefined). Throws a
 * `fieldError` on "steps" for anything else.
 */
export function stepsFromEditor(text) {
  const parts = text.split(/[\s,;]+/).filter(Boolean);
  if (parts.length === 0) return undefined;
  return parts.map((part) => {
    if (!/^\d+$/.test(part)) {
      throw fieldError('steps', `"${part}" is not a preview length: write whole numbers of samples, e.g. 0, 30, 200`);
    }
    return Number(part);
  });
}

/** The step chart's lengths as their editor shows them. */
export const stepsToEditor = (steps) => (Array.isArray(steps) ? steps.join(', ') : '');

/**
 * The design as `compute` takes it: the step chart shows the comparison lengths and
 * the design's own N (sorted, once each); without comparison lengths the bindings
 * choose (0, N/4, N/2, N).
 */
export function forCompute(design) {
  if (!Array.isArray(design.steps) || !Number.isInteger(design.preview)) return design;
  const steps = [...new Set([...design.steps, design.preview])].sort((a, b) => a - b);
  return { ...design, steps };
}

/**
 * A log-scaled γ slider: integer positions 0…steps map to γ from `lo` to `hi` (both > 0).
 * Built around the latest γ_low and γ_opt so that both can be marked on the track.
 */
export class GammaScale {
  constructor(gammaLow, gammaOpt, steps = 1000) {
    const opt = gammaOpt > 0 ? gammaOpt : 1;
    const low = gammaLow > 0 && gammaLow < opt ? gammaLow : opt;
    this.lo = Math.log10(low) - 0.15;
    this.hi = Math.log10(opt) + 1.3;
    this.steps = steps;
  }

  /** γ at slider position `p`. */
  gamma(p) {
    return 10 ** (this.lo + (this.hi - this.lo) * (p / this.steps));
  }

  /** The slider position nearest to γ (clamped to the track). */
  position(gamma) {
    const f = (Math.log10(gamma) - this.lo) / (this.hi - this.lo);
    return Math.round(Math.min(1, Math.max(0, f)) * this.steps);
  }

  /** Where γ sits along the track, 0…1. */
  fraction(gamma) {
    return this.position(gamma) / this.steps;
  }
}

/** γ rounded for the design: 4 significant digits, enough for a slider. */
export const roundGamma = (gamma) => Number(gamma.toPrecision(4));
