// Decoding many streams off the main thread, as three.js's DRACOLoader does: a pool of workers,
// each with its own decoder (the WebAssembly module is compiled once and posted to them).
//
//   import { GencodeWorkerPool } from 'gencode-web/worker-pool';
//   const pool = await GencodeWorkerPool.create({ workers: 4 });
//   const mesh = await pool.decode(bytes);      // same result as Decoder.decode, as a promise
//   pool.terminate();
//
// A pool can stand in for a Decoder in the three.js plugin and the glTF-Transform extension.
// Browsers use module workers; node uses worker_threads.
import { compileDecoderModule, GencodeError } from './gencode.js';

const isNode = typeof process === 'object' && process.versions != null && process.versions.node != null &&
  typeof window === 'undefined';

async function spawn(url) {
  if (!isNode) {
    const w = new Worker(url, { type: 'module' });
    return { post: (m, t) => w.postMessage(m, t), on: (f) => { w.onmessage = (e) => f(e.data); w.onerror = (e) => f({ crash: e.message || 'worker error' }); }, terminate: () => w.terminate() };
  }
  const threads = await import('node:worker_threads');
  const w = new threads.Worker(url);
  return { post: (m, t) => w.postMessage(m, t), on: (f) => { w.on('message', f); w.on('error', (e) => f({ crash: e.message })); }, terminate: () => w.terminate() };
}

export class GencodeWorkerPool {
  /**
   * @param {object} [options]
   * @param {number} [options.workers]  default: hardware concurrency - 1, at least 1, at most 4
   * @param {'full'|'core'} [options.module]  as createDecoder's
   * @param {string|URL|ArrayBuffer|WebAssembly.Module} [options.wasm]  as createDecoder's
   * @param {string|URL} [options.fullWasm]  as createDecoder's (a string or URL: each worker
   *   that meets a stream needing the full module loads it)
   * @param {object} [options.limits]  the workers' decoder limits
   * @param {string|URL} [options.workerURL]  default: worker.js beside this file
   */
  static async create(options = {}) {
    const hc = (typeof navigator === 'object' && navigator.hardwareConcurrency) ||
      (isNode ? (await import('node:os')).availableParallelism?.() || 2 : 2);
    const n = options.workers || Math.max(1, Math.min(4, hc - 1));
    const module = await compileDecoderModule(options.wasm, options.module || 'full');
    const pool = new GencodeWorkerPool();
    const url = options.workerURL || new URL('./worker.js', import.meta.url);
    pool._workers = await Promise.all(Array.from({ length: n }, () => spawn(url)));
    pool._pending = new Map();
    pool._load = new Array(n).fill(0);
    pool._next = 1;
    pool._workers.forEach((w, i) => w.on((m) => pool._settle(i, m)));
    await Promise.all(pool._workers.map((w, i) => pool._call(i, { type: 'init', wasm: module, fullWasm: options.fullWasm && String(options.fullWasm), limits: options.limits })));
    return pool;
  }

  get size() { return this._workers.length; }

  _settle(i, m) {
    if (m.crash) {
      for (const [id, p] of this._pending) if (p.worker === i) { this._pending.delete(id); p.reject(new GencodeError(`worker ${i}: ${m.crash}`)); }
      return;
    }
    const p = this._pending.get(m.id);
    if (!p) return;
    this._pending.delete(m.id);
    this._load[i]--;
    if (!m.ok) { const e = m.name === 'GencodeError' ? new GencodeError(m.message) : new Error(m.message); p.reject(e); return; }
    if (m.mesh) m.mesh.attribute = function (aid) { return this.attributes.find((a) => a.id === aid) || null; };
    p.resolve(m.mesh);
  }

  _call(i, msg, transfer) {
    const id = this._next++;
    msg.id = id;
    this._load[i]++;
    return new Promise((resolve, reject) => {
      this._pending.set(id, { resolve, reject, worker: i });
      this._workers[i].post(msg, transfer || []);
    });
  }

  /**
   * Decodes one stream in the least busy worker. The bytes are copied (the caller's buffer
   * stays usable). Same options and result as Decoder.decode.
   */
  decode(bytes, options = {}) {
    if (!this._workers) return Promise.reject(new GencodeError('the pool is terminated'));
    const view = ArrayBuffer.isView(bytes) ? new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength) : new Uint8Array(bytes);
    const copy = view.slice();
    let best = 0;
    for (let i = 1; i < this._load.length; i++) if (this._load[i] < this._load[best]) best = i;
    return this._call(best, { type: 'decode', bytes: copy, options }, [copy.buffer]);
  }

  terminate() {
    if (!this._workers) return;
    for (const w of this._workers) w.terminate();
    for (const p of this._pending.values()) p.reject(new GencodeError('the pool was terminated'));
    this._pending.clear();
    this._workers = null;
  }
}
