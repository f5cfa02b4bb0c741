// A tiny static file server on 127.0.0.1 for the tests and the demo (no dependency).
//   import { startServer } from './static_server.js';
//   const server = await startServer({ '/': webDir, '/out/': outputDir }, port);  // port 0: any
//   server.url; await server.close();
import { createServer } from 'node:http';
import { createReadStream, statSync } from 'node:fs';
import { extname, join, normalize, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.json': 'application/json', '.wasm': 'application/wasm', '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg',
  '.glb': 'model/gltf-binary', '.gltf': 'model/gltf+json', '.bin': 'application/octet-stream', '.css': 'text/css',
};

export function startServer(mounts, port = 0, host = '127.0.0.1') {
  const prefixes = Object.keys(mounts).sort((a, b) => b.length - a.length);
  const server = createServer((req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    const prefix = prefixes.find((p) => path.startsWith(p));
    const root = prefix !== undefined ? mounts[prefix] : null;
    const rel = prefix !== undefined ? normalize(path.slice(prefix.length)).replace(/^([/\\])+/, '') : '';
    const file = root ? join(root, rel) : null;
    let st = null;
    try { if (file && (file === root || file.startsWith(root + sep)) && !rel.startsWith('..')) st = statSync(file); } catch { st = null; }
    if (!st || !st.isFile()) {
      res.writeHead(404, { 'content-type': 'text/plain' });
      res.end('not found');
      return;
    }
    res.writeHead(200, { 'content-type': TYPES[extname(file).toLowerCase()] || 'application/octet-stream',
      'content-length': st.size, 'cache-control': 'no-store' });
    createReadStream(file).pipe(res);
  });
  return new Promise((resolveStart, reject) => {
    server.once('error', reject);
    server.listen(port, host, () => {
      const a = server.address();
      resolveStart({ url: `http://${host}:${a.port}/`, close: () => new Promise((r) => server.close(r)), server });
    });
  });
}
