// Undo and redo of design edits. A step is one committed edit: a form 'change' event (a
// slider released, a text field left or entered, a menu chosen; a drag that ends in one
// such edit is one step) or a preset chosen. Each step keeps the page's saved state
// `{preset, edited, design}`; the list survives a reload in local storage.

/** Steps kept; the oldest go first. */
export const MAX_STEPS = 100;
const STORAGE_KEY = 'preview-lab-history';

/** A list of states with a cursor: `record` drops the redo branch, as editors do. */
export class History {
  constructor(entries = [], at = entries.length - 1) {
    this.entries = entries;
    this.at = Math.min(Math.max(at, -1), entries.length - 1);
  }

  get current() { return this.at >= 0 ? this.entries[this.at] : null; }
  get canUndo() { return this.at > 0; }
  get canRedo() { return this.at < this.entries.length - 1; }

  /** Records `state` as the newest step unless it equals the current one; true if recorded. */
  record(state) {
    const text = JSON.stringify(state);
    if (this.current !== null && JSON.stringify(this.current) === text) return false;
    this.entries = [...this.entries.slice(0, this.at + 1), JSON.parse(text)].slice(-MAX_STEPS);
    this.at = this.entries.length - 1;
    return true;
  }

  undo() { if (this.canUndo) this.at -= 1; return this.current; }
  redo() { if (this.canRedo) this.at += 1; return this.current; }

  toJSON() { return { entries: this.entries, at: this.at }; }

  /** The history kept in `storage`, empty when there is none or it cannot be read. */
  static load(storage) {
    try {
      const kept = JSON.parse(storage?.getItem(STORAGE_KEY) ?? 'null');
      if (kept && Array.isArray(kept.entries) && Number.isInteger(kept.at)) return new History(kept.entries, kept.at);
    } catch {
      // A corrupt history is dropped: the page still opens with the current design.
    }
    return new History();
  }

  save(storage) {
    try {
      storage?.setItem(STORAGE_KEY, JSON.stringify(this));
    } catch {
      // Full or switched-off storage: undo still works until the page is closed.
    }
  }
}

/** Whether a key event belongs to a text field, whose own undo the browser keeps. */
const typing = (event) => event.target instanceof HTMLElement
  && (event.target.tagName === 'TEXTAREA' || (event.target.tagName === 'INPUT' && event.target.type === 'text'));

/**
 * Wires #undo and #redo, Ctrl+Z / Ctrl+Shift+Z (Cmd on macOS) and the recording of steps.
 * `current()` is the page's state `{preset, edited, design}`; `apply(state)` shows it and
 * re-synthesises. Call after the page has opened its first design. Returns `{history,
 * commit}`: `commit()` records an edit that arrives by another way than a 'change' event
 * of `sources` (a file opened).
 */
export function setUpHistory({ undoButton, redoButton, sources, current, apply, storage }) {
  const history = History.load(storage);
  history.record(current());
  const refresh = () => {
    undoButton.disabled = !history.canUndo;
    redoButton.disabled = !history.canRedo;
    history.save(storage);
  };
  const step = (move) => {
    const state = move();
    if (state) apply(state);
    refresh();
  };
  /** Records the page's state as a step (unless it is the current one). */
  const commit = () => { if (history.record(current())) refresh(); };
  for (const source of sources) source.addEventListener('change', commit);
  undoButton.addEventListener('click', () => step(() => history.canUndo && history.undo()));
  redoButton.addEventListener('click', () => step(() => history.canRedo && history.redo()));
  addEventListener('keydown', (event) => {
    if (!(event.ctrlKey || event.metaKey) || event.key.toLowerCase() !== 'z' || typing(event)) return;
    event.preventDefault();
    if (event.shiftKey) redoButton.click();
    else undoButton.click();
  });
  refresh();
  return { history, commit };
}
