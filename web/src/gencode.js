// GEncode decoder for the web: the codec's C++ decoder (codec/src) compiled to WebAssembly
// (web/src/cpp/gencode_wasm.cpp is its C ABI), with this small ES module around it. The same
// file runs in browsers, in web workers and in node (18+); it has no dependency.
//
//   import { createDecoder } from 'gencode-web';
//   const decoder = await createDecoder();            // loads ../dist/gencode_decoder.wasm
//   const small = await createDecoder({ module: 'core' });  // ../dist/gencode_core.wasm, 1/3 the size
//   const info = decoder.readInfo(bytes);             // the header only: sizes, attributes
//   const mesh = decoder.decode(bytes);               // { info, positions, cells, attributes }
//
// Errors (a bad stream, a stream beyond the limits) are thrown as GencodeError, whose message
// is the decoder's own.

/** glTF componentType of each codec ComponentType (Float32, Int8, UInt8, Int16, UInt16, UInt32). */
export const GLTF_COMPONENT_TYPES = [5126, 5120, 5121, 5122, 5123, 5125];
const ARRAY_TYPES = [Float32Array, Int8Array, Uint8Array, Int16Array, Uint16Array, Uint32Array];
/** Names of the codec's AttributeKind values. */
export const ATTRIBUTE_KINDS = ['generic', 'normal', 'tangent', 'weights', 'integer'];

/**
 * The decoder's limits for untrusted input (gencode::Limits). A stream beyond one is refused
 * before anything is allocated for it. Omitted fields take these defaults.
 */
export const DEFAULT_LIMITS = Object.freeze({
  maxVertices: 2 ** 27,
  maxDimension: 16,
  maxVerticesPerByte: 2 ** 12,
  maxCells: 2 ** 28,
  maxCellsPerByte: 2 ** 12,
  maxAttributeBytes: 2 ** 32,
});
const LIMIT_KEYS = Object.keys(DEFAULT_LIMITS);
// The module is wasm32 with at most 4 GB of memory: no one allocation reaches that.
const MAX_ALLOCATION = 2 ** 32 - 2 ** 24;

/** An error of the decoder: a stream it refuses, with the decoder's message. */
export class GencodeError extends Error {
  constructor(message) {
    super(message);
    this.name = 'GencodeError';
  }
}

/** The typed-array constructor of a glTF componentType (5120 .. 5126). */
export function arrayTypeOfComponentType(componentType) {
  const i = GLTF_COMPONENT_TYPES.indexOf(componentType);
  if (i < 0) throw new GencodeError(`unknown componentType ${componentType}`);
  return ARRAY_TYPES[i];
}

const isNode = typeof process === 'object' && process.versions != null && process.versions.node != null &&
  typeof window === 'undefined';

async function loadBytes(url) {
  if (isNode && url.protocol === 'file:') {
    const { readFile } = await import('node:fs/promises');
    return readFile(url);
  }
  const response = await fetch(url);
  if (!response.ok) throw new GencodeError(`cannot load ${url}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

// The two builds of the same decoder (web/CMakeLists.txt): the full module decodes every
// stream; the core module every stream without a connectivity section (the mixed method, what
// gencode compress writes for triangles; point sets; every attribute), in a third of the bytes.
const MODULE_FILES = { full: 'gencode_decoder.wasm', core: 'gencode_core.wasm' };

/**
 * Compiles the decoder's WebAssembly module once, to hand to createDecoder({ wasm }) in many
 * places (workers: a WebAssembly.Module can be posted to a worker).
 * @param {string|URL|ArrayBuffer|ArrayBufferView|WebAssembly.Module} [source]
 *   default: dist/gencode_decoder.wasm (or dist/gencode_core.wasm) beside this package's src/
 * @param {'full'|'core'} [which='full']  the default file, when no source is given
 */
export async function compileDecoderModule(source, which = 'full') {
  if (source instanceof WebAssembly.Module) return source;
  if (source instanceof ArrayBuffer || ArrayBuffer.isView(source)) return WebAssembly.compile(source);
  if (!source && !MODULE_FILES[which]) throw new GencodeError(`unknown module ${which} (full or core)`);
  const url = source ? new URL(source, typeof location === 'object' ? location.href : import.meta.url)
    : new URL('../dist/' + MODULE_FILES[which], import.meta.url);
  // Browsers: compile while downloading (needs the application/wasm type), else the plain way.
  if (!(isNode && url.protocol === 'file:') && typeof WebAssembly.compileStreaming === 'function') {
    try {
      return await WebAssembly.compileStreaming(fetch(url));
    } catch { /* a server without the wasm MIME type: fall through */ }
  }
  return WebAssembly.compile(await loadBytes(url));
}

// The module's imports. Both builds import two functions (web/README.md, "Build"):
// emscripten_notify_memory_growth and WASI's proc_exit (abort). The codec prints nothing, reads
// no environment, files or clock; an import that a later build might add and this does not
// know fails the call with a message naming it, not the load.
function instantiate(module) {
  const known = {
    emscripten_notify_memory_growth() {},
    proc_exit(code) { throw new GencodeError(`the decoder aborted (exit ${code})`); },
  };
  const imports = {};
  for (const i of WebAssembly.Module.imports(module)) {
    if (i.kind !== 'function') continue;
    imports[i.module] ||= {};
    imports[i.module][i.name] = known[i.name] ||
      (() => { throw new GencodeError(`the decoder called ${i.module}.${i.name}, which this module does not provide`); });
  }
  return {
    imports,
    make() { return new WebAssembly.Instance(module, imports); },
  };
}

/**
 * One decoder: a WebAssembly instance with its own memory. Calls are synchronous; use one
 * decoder per thread (see worker_pool.js for decoding off the main thread).
 */
export class Decoder {
  /** @param {WebAssembly.Instance} instance  @param {WebAssembly.Module} module */
  constructor(instance, module, limits, fullWasm) {
    this._module = module;
    this._limits = { ...DEFAULT_LIMITS, ...(limits || {}) };
    this._fullWasm = fullWasm;
    this._full = null; // the full module's decoder, once a stream needed it (core module only)
    this._attach(instance);
  }

  _attach(instance) {
    const x = this._x = instance.exports;
    if (x._initialize) x._initialize();
    this._limitsPtr = x.gc_limits() >>> 0;
    this._tablePtr = x.gc_table() >>> 0;
    this._outputsPtr = x.gc_outputs() >>> 0;
    this._written = null; // the limits object whose values the module holds
  }

  /** The format version this decoder implements, as [major, minor]. */
  get version() {
    const v = this._x.gc_version();
    return [Math.floor(v / 1000), v % 1000];
  }

  _writeLimits(limits) {
    const l = limits ? { ...this._limits, ...limits } : this._limits;
    // The defaults stay written from one call to the next.
    if (l === this._written) return this._limitsPtr;
    this._written = null;
    const f = new Float64Array(this._x.memory.buffer, this._limitsPtr, LIMIT_KEYS.length);
    LIMIT_KEYS.forEach((k, i) => {
      const v = Number(l[k]);
      if (!(v >= 0)) throw new GencodeError(`limit ${k} must be a number >= 0`);
      f[i] = Math.min(Math.floor(v), 2 ** 53);
    });
    if (!limits) this._written = l;
    return this._limitsPtr;
  }

  _message() {
    const x = this._x;
    const m = new Uint8Array(x.memory.buffer);
    const p = x.gc_error() >>> 0;
    let e = p;
    while (m[e] !== 0) e++;
    return new TextDecoder().decode(m.subarray(p, e));
  }

  // The module's table, as a view made again only when the memory has grown.
  _table() {
    const b = this._x.memory.buffer;
    if (this._t?.buffer !== b) this._t = new Float64Array(b, this._tablePtr, 16 + 32 + 8 * 256);
    return this._t;
  }

  _readTable() {
    const t = this._table();
    const d = t[4], origin = [], extent = [];
    for (let a = 0; a < d; a++) origin.push(t[16 + a]), extent.push(t[16 + d + a]);
    const info = {
      versionMajor: t[0], versionMinor: t[1], flags: t[2], vertexCount: t[3], dimension: d, bits: t[5],
      step: t[6], cellSize: t[7], cellCount: t[8], headerBytes: t[10], totalBytes: t[11], origin, extent,
      attributes: [],
    };
    for (let k = 0; k < t[9]; k++) info.attributes.push(this._attribute(k, d));
    return info;
  }

  // Attribute record k of the table (a fresh object each call).
  _attribute(k, d) {
    const t = this._t, r = 16 + 2 * d + 8 * k;
    return {
      id: t[r], kind: t[r + 1], kindName: ATTRIBUTE_KINDS[t[r + 1]], components: t[r + 2], type: t[r + 3],
      componentType: GLTF_COMPONENT_TYPES[t[r + 3]], normalized: t[r + 4] === 1, bits: t[r + 5],
      outputBytes: t[r + 6], section: t[r + 7],
    };
  }

  // Copies the stream into the module's input buffer (kept from call to call), and after it
  // (8-byte aligned) the float64 values `ids`; returns the stream's length.
  _copyIn(bytes, ids = []) {
    if (ArrayBuffer.isView(bytes)) bytes = new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    else if (bytes instanceof ArrayBuffer) bytes = new Uint8Array(bytes);
    else throw new GencodeError('the stream must be an ArrayBuffer or a typed array');
    const n = bytes.length, at = (n + 7) & ~7;
    if (n > MAX_ALLOCATION) throw new GencodeError(`a stream of ${n} bytes does not fit the decoder's 4 GB memory`);
    const p = this._x.gc_input(at + 8 * ids.length) >>> 0;
    if (!p) throw new GencodeError(`cannot allocate ${n} bytes for the stream`);
    const buf = this._x.memory.buffer;
    new Uint8Array(buf, p, n).set(bytes);
    new Float64Array(buf, p + at, ids.length).set(ids);
    this._idsPtr = p + at;
    return n;
  }

  // A trap (out of memory, a decoder bug) leaves the instance's memory in an unknown state: it
  // is replaced by a fresh one, and the call throws.
  _guard(fn) {
    try {
      return fn();
    } catch (e) {
      if (e instanceof GencodeError) throw e;
      try { this._attach(instantiate(this._module).make()); } catch { /* next call fails again */ }
      throw new GencodeError(`the decoder trapped: ${e && e.message}`);
    }
  }

  /**
   * Reads and validates a stream's header and section table (no section is decoded).
   * @param {ArrayBuffer|ArrayBufferView} bytes  one whole stream
   * @param {object} [limits]  overrides of the decoder's limits (DEFAULT_LIMITS' keys)
   * @returns {object} { versionMajor, versionMinor, flags, vertexCount, dimension, bits, step,
   *   origin, extent, cellSize, cellCount, headerBytes, totalBytes, attributes: [{ id, kind,
   *   kindName, components, type, componentType, normalized, bits, outputBytes, section }] }
   */
  readInfo(bytes, limits) {
    return this._guard(() => {
      if (!this._x.gc_decode(this._copyIn(bytes), this._writeLimits(limits), 16)) throw new GencodeError(this._message());
      return this._readTable();
    });
  }

  /** Whether this decoder runs the core module (src/cpp/core_stubs.cpp). */
  get isCore() { return this._x.gc_is_core() === 1; }

  /**
   * Makes sure this decoder can decode `bytes` synchronously: with the core module, a stream
   * whose cells the classic method coded (a connectivity section: lines, and some triangle
   * meshes) or whose mixed section has surface points (vertices in no triangle, on the surface:
   * some scans) needs the full module, which is loaded (once) here. Nothing to do otherwise; a
   * stream the header check refuses is left for decode() to report.
   * @param {ArrayBuffer|ArrayBufferView} bytes  one whole stream
   */
  async prepare(bytes) {
    if (this._full || !this.isCore) return;
    let needs = false;
    // A stream with a connectivity section or surface points, read by the core module: only the
    // full one decodes it.
    try { this.readInfo(bytes); needs = this._t[12] > 0; } catch { return; }
    if (needs) this._full = await createDecoder({ wasm: this._fullWasm, limits: this._limits });
  }

  /** prepare(bytes), then decode(bytes, options). */
  async decodeAsync(bytes, options) {
    await this.prepare(bytes);
    return this.decode(bytes, options);
  }

  /**
   * Decodes one stream. The sizes come from its header first (and are checked against the
   * limits before anything is allocated); the outputs are fresh typed arrays.
   * @param {ArrayBuffer|ArrayBufferView} bytes  one whole stream
   * @param {object} [options]
   * @param {object} [options.limits]  overrides of the limits (DEFAULT_LIMITS' keys)
   * @param {boolean} [options.gridCoords=false]  also return the grid coordinates (Uint32Array)
   * @param {boolean} [options.positions=true]
   * @param {boolean} [options.cells=true]
   * @param {boolean|number[]} [options.attributes=true]  true, false, or the ids wanted
   * @param {boolean} [options.sharedBuffer=false]  the arrays as views of one fresh ArrayBuffer
   *   (one allocation per call, not one per array: faster for small streams)
   * @returns {{ info: object, positions: Float32Array|null, gridCoords: Uint32Array|null,
   *   cells: Uint32Array|null, attributes: Array<object> }} positions: vertexCount x dimension,
   *   cells: cellCount x cellSize vertex indices (null for a point set), attributes: the info's
   *   attribute records, each with `array`, vertexCount x components values of its component
   *   type (null when not wanted). `attribute(id)` finds one by id.
   */
  decode(bytes, options = {}) {
    return this._guard(() => {
      const x = this._x;
      const want = options.attributes === undefined ? true : options.attributes;
      // One call reads the header and decodes into the module's own output buffers; the ids
      // wanted go in as float64 (a value that is not a number matches no id, as before).
      const ids = Array.isArray(want) ? want.map((v) => (typeof v === 'number' ? v : NaN)) : [];
      const n = this._copyIn(bytes, ids);
      const r = x.gc_decode(n, this._writeLimits(options.limits), (options.positions === false ? 0 : 1) |
        (options.gridCoords ? 2 : 0) | (options.cells === false ? 0 : 4) | (want === true ? 8 : 0), this._idsPtr, ids.length);
      if (!r) throw new GencodeError(this._message());
      if (r === 2) {
        // A stream with a connectivity section or surface points, read by the core module: only
        // the full one decodes it.
        if (this._full) return this._full.decode(bytes, options);
        throw new GencodeError('this stream needs the full module (the classic method\'s cells, or surface points): ' +
          'await decoder.prepare(bytes) first, or createDecoder({ module: \'full\' })');
      }
      const info = this._readTable();
      const buf = x.memory.buffer;
      const o = new Uint32Array(buf, this._outputsPtr, 3 + info.attributes.length);
      const values = info.vertexCount * info.dimension;
      // Fresh copies, not views of the module's memory (the next call reuses it); with
      // sharedBuffer, views of one copy of the outputs' block (one ArrayBuffer, not one each).
      const t = this._t, at = t[14], one = options.sharedBuffer && buf.slice(at, at + t[15]);
      const copy = (T, p, count) => (p ? (one ? new T(one, p - at, count) : new T(buf, p, count).slice()) : null);
      return {
        info,
        positions: copy(Float32Array, o[0], values),
        gridCoords: copy(Uint32Array, o[1], values),
        cells: copy(Uint32Array, o[2], info.cellSize * info.cellCount),
        // The info's records again with their arrays (an object spread of each was a seventh of a
        // small stream's decode in node).
        attributes: info.attributes.map((a, k) => {
          const T = ARRAY_TYPES[a.type], r = this._attribute(k, info.dimension);
          r.array = copy(T, o[3 + k], a.outputBytes / T.BYTES_PER_ELEMENT);
          return r;
        }),
        attribute(id) { return this.attributes.find((a) => a.id === id) || null; },
      };
    });
  }
}

/**
 * Creates a decoder.
 * @param {object} [options]
 * @param {'full'|'core'} [options.module='full']  which build, when `wasm` is not given: the
 *   full module, or the core one (a third of the size; the full one is loaded by prepare() when
 *   a stream needs it)
 * @param {string|URL|ArrayBuffer|ArrayBufferView|WebAssembly.Module} [options.wasm]  the
 *   module or where to load it from (default: dist/gencode_decoder.wasm, or gencode_core.wasm)
 * @param {string|URL|ArrayBuffer|ArrayBufferView|WebAssembly.Module} [options.fullWasm]  where
 *   prepare() finds the full module (default: dist/gencode_decoder.wasm)
 * @param {object} [options.limits]  the decoder's default limits (DEFAULT_LIMITS' keys)
 * @returns {Promise<Decoder>}
 */
export async function createDecoder(options = {}) {
  const module = await compileDecoderModule(options.wasm, options.module || 'full');
  const instance = await WebAssembly.instantiate(module, instantiate(module).imports);
  return new Decoder(instance, module, options.limits, options.fullWasm);
}
