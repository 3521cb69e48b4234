// The page's "Export controller" control: the synthesised controller as the command
// line's JSON (one file) or as C, Python or MATLAB/Octave code with its test vectors
// (a small zip, as `preview export` would write them). The code is generated in the
// synthesis worker (exportController in wasm/src/export.rs).

/** The formats offered: menu label, `preview export --lang` value (null: JSON). */
export const FORMATS = [
  { label: 'JSON', language: null },
  { label: 'C', language: 'c' },
  { label: 'Python', language: 'python' },
  { label: 'MATLAB/Octave', language: 'matlab' },
];

/** A C/Python/MATLAB name from a preset id: letters, digits, underscores, a letter first. */
export function controllerName(presetId) {
  const name = String(presetId ?? '').replace(/\.json$/, '').replace(/[^A-Za-z0-9_]/g, '_').slice(0, 63);
  return /^[A-Za-z]/.test(name) ? name : 'preview_controller';
}

// --- zip (stored, no compression): local headers, central directory, end record -------

const CRC_TABLE = (() => {
  const table = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    table[n] = c >>> 0;
  }
  return table;
})();

/** CRC-32 (IEEE 802.3) of `bytes`. */
export function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

/** A little-endian record of 16- and 32-bit fields: [[value, bytes], …]. */
function record(fields) {
  const out = new Uint8Array(fields.reduce((n, [, size]) => n + size, 0));
  const view = new DataView(out.buffer);
  let at = 0;
  for (const [value, size] of fields) {
    if (size === 2) view.setUint16(at, value, true);
    else view.setUint32(at, value, true);
    at += size;
  }
  return out;
}

/** A zip archive (method 0, stored) of `files` = [{name, contents}], as a Blob. */
export function zip(files) {
  const encoder = new TextEncoder();
  const parts = [];
  const central = [];
  let offset = 0;
  for (const file of files) {
    const name = encoder.encode(file.name);
    const data = encoder.encode(file.contents);
    const crc = crc32(data);
    // version, flags (bit 11: UTF-8 names), method, time, date (1980-01-01), crc, sizes.
    const common = [[20, 2], [0x0800, 2], [0, 2], [0, 2], [0x21, 2], [crc, 4], [data.length, 4], [data.length, 4],
      [name.length, 2]];
    const local = record([[0x04034b50, 4], ...common, [0, 2]]);
    parts.push(local, name, data);
    central.push(record([[0x02014b50, 4], [20, 2], ...common, [0, 2], [0, 2], [0, 2], [0, 2], [0, 4], [offset, 4]]), name);
    offset += local.length + name.length + data.length;
  }
  const size = central.reduce((n, p) => n + p.length, 0);
  const end = record([[0x06054b50, 4], [0, 2], [0, 2], [files.length, 2], [files.length, 2], [size, 4], [offset, 4],
    [0, 2]]);
  return new Blob([...parts, ...central, end], { type: 'application/zip' });
}

// --- the control ----------------------------------------------------------------------

/**
 * Wires the button `#export-controller` and the format menu `#export-format`.
 * `worker` is the synthesis worker client, `current()` returns { design, presetId },
 * `download(name, blobOrText)` saves a file, `status(text)` and `showError(error)` report
 * back on the page.
 */
export function setUpExport({ worker, current, download, status, showError }) {
  const button = document.getElementById('export-controller');
  const menu = document.getElementById('export-format');
  menu.replaceChildren(...FORMATS.map(({ label }, i) => new Option(label, String(i))));
  button.addEventListener('click', async () => {
    const { label, language } = FORMATS[Number(menu.value)];
    const { design, presetId } = current();
    try {
      if (language === null) {
        const { value } = await worker.call('controllerJson', { design });
        download('preview-controller.json', value);
        status('controller downloaded (JSON)');
        return;
      }
      const name = controllerName(presetId);
      const { value: files } = await worker.call('exportController', { design, language, name });
      download(`${name}-${language}.zip`, zip(files));
      status(`controller downloaded (${label}: ${files.map((f) => f.name).join(', ')})`);
    } catch (e) {
      showError(e);
    }
  });
}
