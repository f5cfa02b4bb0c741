#!/usr/bin/env node
// The demo's server: serves web/ (the page, the package's src/ and dist/, three.js from
// node_modules/) on 127.0.0.1. Open the printed address and drop a .glb on the page.
//   node web/demo/server.js [PORT]        (default 8080; 0 picks a free port)
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { startServer } from '../tools/static_server.js';

const webDir = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const port = process.argv[2] !== undefined ? Number(process.argv[2]) : 8080;
const server = await startServer({ '/': webDir }, port);
console.log(`GEncode demo: ${server.url}demo/index.html`);
