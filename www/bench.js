// The teaching bench's read-outs: the time-domain figures of each step response in the
// #specs table (computed in the core, view.steps[i].figures, from the full-resolution
// responses the step chart draws), and the requirements on them.

const number = new Intl.NumberFormat('en', { maximumSignificantDigits: 4 });
/** A figure to 4 significant digits; magnitudes below 10⁻³ (a rounding residue, or tiny) in exponent form. */
const show = (x, unit = '') => {
  if (typeof x !== 'number' || !Number.isFinite(x)) return '–';
  const text = x !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(2) : number.format(x);
  return `${text}${unit}`;
};

/** The figures of one step response as the table's cells, in column order. */
export function specCells(step) {
  const f = step.figures ?? {};
  return [
    String(step.preview),
    show(f.riseTime, ' s'),
    show(f.overshootPercent, ' %'),
    show(f.settlingTime, ' s'),
    show(f.steadyStateError),
    show(f.peakControl),
    typeof f.anticipationSamples === 'number' ? `${f.anticipationSamples} samples` : '–',
  ];
}

/**
 * Fills `table` (#specs) with one row per step response of `view`, each marked whether it
 * meets `requirements` when there are any.
 */
export function showSpecs(table, view, requirements = {}) {
  const judged = Object.keys(requirements).length > 0;
  const rows = (view.steps ?? []).map((step) => {
    const row = document.createElement('tr');
    row.dataset.preview = String(step.preview);
    if (judged) row.dataset.meets = String(meets(step.figures, requirements));
    for (const text of specCells(step)) {
      const cell = document.createElement('td');
      cell.textContent = text;
      row.append(cell);
    }
    return row;
  });
  table.tBodies[0].replaceChildren(...rows);
}

// ---------------------------------------------------------------------------------------
// Requirements on the step response (overshoot ≤, settling ≤, |u| ≤): shaded on the step
// chart (drawCompared), marked in #specs, and the smallest N meeting them all, searched by
// the bench's worker (smallestPreview: N = 0, 1, 2, … up to a limit, so N − 1 fails).

const STORAGE_KEY = 'preview-lab.requirements';
/** The longest preview searched: H∞ syntheses cost far more than H2's. */
export const SEARCH_LIMIT = { h2: 400, hinf: 60 };

/** The bounds `{overshootPercent, settlingTime, peakControl}` typed in `inputs`, and what is wrong. */
export function readRequirements(inputs) {
  const requirements = {};
  const problems = [];
  for (const [key, input] of Object.entries(inputs)) {
    const text = input.value.trim();
    input.removeAttribute('aria-invalid');
    if (text === '') continue;
    const v = Number(text);
    if (Number.isFinite(v) && v >= 0) {
      requirements[key] = v;
    } else {
      input.setAttribute('aria-invalid', 'true');
      problems.push(`${input.dataset.name} is “${text}”, not a number ≥ 0`);
    }
  }
  return { requirements, problems };
}

/** Whether step figures `f` meet every bound of `r` (a figure the response lacks fails). */
export function meets(f, r) {
  const within = (bound, value) => bound === undefined || (typeof value === 'number' && value <= bound);
  return within(r.overshootPercent, f?.overshootPercent) && within(r.settlingTime, f?.settlingTime)
    && within(r.peakControl, f?.peakControl);
}

export class Requirements {
  /** `inputs` maps each bound to its text input; `onChange()` redraws the step chart. */
  constructor({ inputs, result, worker, onChange, usePreview, storage }) {
    Object.assign(this, { inputs, result, worker, onChange, usePreview, storage });
    this.value = {};
    this.searched = null; // the key of the last search started
    this.design = null;
    try {
      const kept = JSON.parse(storage?.getItem(STORAGE_KEY) ?? '{}');
      for (const [key, input] of Object.entries(inputs)) if (typeof kept?.[key] === 'number') input.value = String(kept[key]);
    } catch {
      // Unreadable stored bounds are dropped.
    }
    for (const input of Object.values(inputs)) input.addEventListener('change', () => this.read());
    this.read(false);
  }

  /** Reads the inputs; keeps them, redraws and searches again when they changed. */
  read(redraw = true) {
    const { requirements, problems } = readRequirements(this.inputs);
    this.value = requirements;
    try {
      this.storage?.setItem(STORAGE_KEY, JSON.stringify(requirements));
    } catch {
      // Full or switched-off storage: the bounds last until the page is closed.
    }
    if (problems.length) this.say(`${problems.join('; ')}: give numbers, or leave a bound empty`);
    if (redraw) this.onChange();
    if (this.design) this.search(this.design);
  }

  /** Searches the smallest N for `design` unless the last search was of the same problem. */
  async search(design) {
    this.design = design;
    if (Object.keys(this.value).length === 0) {
      this.searched = null;
      this.say('');
      return;
    }
    const problem = { ...design, preview: 0 };
    delete problem.steps; // the search runs its own step responses
    const key = JSON.stringify([problem, this.value]);
    if (key === this.searched) return;
    this.searched = key;
    const limit = SEARCH_LIMIT[design.norm] ?? SEARCH_LIMIT.h2;
    this.say(`searching N = 0 … ${limit} for the smallest N that meets them…`);
    try {
      const { value } = await this.worker.call('smallestPreview', { design: problem, requirements: this.value, limit });
      if (key !== this.searched) return;
      this.showFound(value, design.Ts);
    } catch (e) {
      if (key === this.searched) this.say(`the search failed: ${e.message}`);
    }
  }

  showFound({ preview, limit }, ts) {
    if (preview === null || preview === undefined) {
      this.say(`no N up to ${limit} meets them all`);
      return;
    }
    this.say(`smallest N meeting them all: N = ${preview} (${show(preview * ts, ' s')} ahead) `);
    this.result.dataset.preview = String(preview);
    const use = document.createElement('button');
    Object.assign(use, { type: 'button', id: 'requirements-use', textContent: `Use N = ${preview}` });
    use.addEventListener('click', () => this.usePreview(preview));
    this.result.append(use);
  }

  say(text) {
    delete this.result.dataset.preview;
    this.result.replaceChildren(text);
  }
}
