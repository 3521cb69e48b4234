// The pinned designs of the compare view (www/compare.js) as data: checked when read
// from untrusted places (the link, local storage), and carried in the link's hash as the
// `pins` parameter beside `design` (base64url JSON, as www/state.js writes the design).
import { fromBase64Url, toBase64Url } from './state.js';

/** Pins kept: more would make the charts unreadable. */
export const MAX_PINS = 4;
const HASH_KEY = 'pins';
/** The longest name of a pin. */
export const MAX_NAME = 40;

const isObject = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);

/** At most MAX_PINS `{name, design}` from untrusted `value`; throws an Error naming `source`. */
export function checkPins(value, source) {
  if (!Array.isArray(value)) throw new Error(`${source} are not a list`);
  return value.slice(0, MAX_PINS).map((pin, i) => {
    if (!isObject(pin) || !isObject(pin.design)) throw new Error(`${source}: pin ${i + 1} holds no design`);
    const name = typeof pin.name === 'string' && pin.name.trim() ? pin.name.trim() : `pin ${i + 1}`;
    return { name: name.slice(0, MAX_NAME), design: pin.design };
  });
}

/** The pins a URL hash carries, or null; throws an Error saying what cannot be read. */
export function pinsFromHash(hash) {
  const code = new URLSearchParams(String(hash).replace(/^#/, '')).get(HASH_KEY);
  if (!code) return null;
  let value;
  try {
    value = JSON.parse(fromBase64Url(code));
  } catch (e) {
    throw new Error(`the link's pinned designs cannot be read (${e.message})`);
  }
  return checkPins(value, "the link's pinned designs");
}

/** `hash` (without '#') with its pins parameter set to `pins`, or removed when there are none. */
export function hashWithPins(hash, pins) {
  const params = new URLSearchParams(String(hash).replace(/^#/, ''));
  if (pins.length) params.set(HASH_KEY, toBase64Url(JSON.stringify(pins)));
  else params.delete(HASH_KEY);
  return params.toString();
}

