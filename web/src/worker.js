// The worker side of worker_pool.js: one Decoder per worker. Browsers: a module worker
// (new Worker(url, { type: 'module' })); node: a worker_threads Worker.
import { createDecoder } from './gencode.js';

let decoderPromise = null;
let post;
const isNodeWorker = typeof self === 'undefined';

async function onMessage(msg) {
  const { id, type } = msg;
  try {
    if (type === 'init') {
      decoderPromise = createDecoder({ wasm: msg.wasm, fullWasm: msg.fullWasm, limits: msg.limits });
      await decoderPromise;
      post({ id, ok: true });
      return;
    }
    const decoder = await decoderPromise;
    await decoder.prepare(msg.bytes); // the core module: the full one, when this stream needs it
    const mesh = decoder.decode(msg.bytes, msg.options || {});
    const { attribute, ...plain } = mesh;
    const transfer = [];
    for (const a of [plain.positions, plain.gridCoords, plain.cells, ...plain.attributes.map((x) => x.array)])
      if (a && !transfer.includes(a.buffer)) transfer.push(a.buffer); // once (options.sharedBuffer)
    post({ id, ok: true, mesh: plain }, transfer);
  } catch (e) {
    post({ id, ok: false, name: e && e.name, message: e && e.message ? e.message : String(e) });
  }
}

if (isNodeWorker) {
  const { parentPort } = await import('node:worker_threads');
  post = (m, t) => parentPort.postMessage(m, t);
  parentPort.on('message', onMessage);
} else {
  post = (m, t) => self.postMessage(m, t);
  self.onmessage = (e) => onMessage(e.data);
}
