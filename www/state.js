// Keeping the work: the design as a shareable link (base64url JSON in the URL's hash)
// and in local storage. Pure functions apart from `loadSaved`/`save`, so that they run in
// Node.js as well (tests/browser/state.test.mjs).

/** The hash parameter that carries the design: `#design=<base64url JSON>`. */
const HASH_KEY = 'design';
/** The local-storage key of the last design. */
export const STORAGE_KEY = 'preview-lab.design';

/** UTF-8 text as base64url (RFC 4648 §5, no padding). */
export function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) {
    binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  }
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

/**
 * The longest design code or stored design read (characters): the presets' designs are
 * at most a few kB and a hand-made plant rarely more; anything far longer is not one of
 * ours, and parsing it would only stall the page.
 */
export const MAX_SAVED_LENGTH = 1_000_000;

/** The inverse of `toBase64Url`; throws an Error naming the problem. */
export function fromBase64Url(code) {
  if (code.length > MAX_SAVED_LENGTH) {
    throw new Error(`the link is damaged: its design code is ${code.length} characters long, far more than a design needs`);
  }
  if (!/^[A-Za-z0-9_-]*$/.test(code)) {
    throw new Error('the link is damaged: its design code has characters base64url does not use');
  }
  const base64 = code.replace(/-/g, '+').replace(/_/g, '/');
  const padded = base64 + '='.repeat((4 - (base64.length % 4)) % 4);
  let binary;
  try {
    binary = atob(padded);
  } catch {
    throw new Error('the link is damaged: its design code is cut short');
  }
  const bytes = Uint8Array.from(binary, (c) => c.charCodeAt(0));
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    throw new Error('the link is damaged: its design code is not UTF-8 text');
  }
}

/** The design as the hash of a shareable URL (without the leading `#`). */
export function designToHash(design) {
  return `${HASH_KEY}=${toBase64Url(JSON.stringify(design))}`;
}

/**
 * The design a URL hash carries, or null when it carries none. Throws an Error naming
 * the problem when the hash has a design that cannot be read.
 */
export function designFromHash(hash) {
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  const code = params.get(HASH_KEY);
  if (code === null || code === '') return null;
  return parseDesign(fromBase64Url(code), 'the link');
}

/** A design from JSON text; throws an Error naming `source` and the problem. */
export function parseDesign(text, source) {
  if (typeof text !== 'string' || text.length > MAX_SAVED_LENGTH) {
    throw new Error(`${source} is not a design: it is ${typeof text === 'string' ? `${text.length} characters long` : typeof text}`);
  }
  let value;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw new Error(`${source} is not JSON (${e.message}): export a design again and use that file`);
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value)) {
    throw new Error(`${source} holds ${Array.isArray(value) ? 'an array' : String(value)}, not a design object: `
      + 'a design is a JSON object like {"Ts": 0.001, "preview": 30, …}');
  }
  return value;
}

/** Whether `v` is a JSON object (not null, not an array). */
const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

/**
 * What `save` keeps, `{ preset, edited, design }`, checked as untrusted input: `design`
 * an object, `preset` a short name or null, `edited` a boolean. Throws an Error naming
 * `source` when it is not that shape.
 */
export function checkSaved(value, source) {
  if (!isObject(value.design)) {
    throw new Error(`${source} holds no design (its "design" is ${Array.isArray(value.design) ? 'an array' : typeof value.design})`);
  }
  const preset = typeof value.preset === 'string' && /^[\w.-]{1,64}$/.test(value.preset) ? value.preset : null;
  return { preset, edited: value.edited === true, design: value.design };
}

/**
 * The page's local storage, or null where the browser refuses it (reading
 * `window.localStorage` itself throws when storage is switched off).
 */
export function browserStorage() {
  try {
    return globalThis.localStorage ?? null;
  } catch {
    return null;
  }
}

/**
 * The design to start with: the link's, else the stored one, else null. `problems`
 * collects messages for a link or a stored design that could not be read; `check(value,
 * source)` returns the value to use or throws (the page passes `checkSaved`).
 */
export function loadSaved(location, storage, problems = [], check = (value) => value) {
  try {
    const fromLink = designFromHash(String(location.hash ?? ''));
    if (fromLink) return { design: check(fromLink, 'the link'), source: 'link' };
  } catch (e) {
    problems.push(e.message);
  }
  let stored = null;
  try {
    stored = storage?.getItem(STORAGE_KEY) ?? null;
  } catch {
    // Storage can be switched off by the browser; the page works without it.
  }
  if (stored) {
    const source = 'the design kept in this browser';
    try {
      return { design: check(parseDesign(stored, source), source), source: 'storage' };
    } catch (e) {
      problems.push(e.message);
    }
  }
  return null;
}

/**
 * Writes the design into the URL (without a new history entry; the hash's other
 * parameters, e.g. the pinned designs, stay) and local storage.
 */
export function save(design, { history, location, storage }) {
  const others = new URLSearchParams(String(location.hash ?? '').replace(/^#/, ''));
  others.delete(HASH_KEY);
  const rest = others.toString();
  const url = `${location.pathname}${location.search}#${designToHash(design)}${rest ? `&${rest}` : ''}`;
  history.replaceState(null, '', url);
  try {
    storage?.setItem(STORAGE_KEY, JSON.stringify(design));
  } catch {
    // Full or switched-off storage: the link still keeps the design.
  }
  return url;
}

/** A deep copy of a JSON value. */
export const clone = (value) => JSON.parse(JSON.stringify(value));

