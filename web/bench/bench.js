#!/usr/bin/env node
// Decode speed of the WebAssembly decoder (in node and in headless Chromium) against the native
// decoder, on the same streams, in process, measured in interleaved rounds after warm-up:
//   node web/bench/bench.js [--module core|full] [--repeats ROUNDS] [--warmup W] [--stat min|median] [--no-browser] [STREAM.gnc ...]
// Without files: the GEncode streams of every corpus glTF asset (`gencode compress`, default
// options; one row per asset, its primitives' streams decoded one after the other) and, when the
// shared corpus is there, three large scanned surfaces (`gencode encode --bits 14`). The native
// side is bench/native_decode.cpp compiled with g++ -O2 from the codec's GENCODE_SOURCES (as
// the Release build), so both decode the same source. Prints a table and the ratio of the
// summed times (wasm / native). GENCODE: the native tool (default: found under build*/).
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, readdirSync, statSync, writeFileSync } from 'node:fs';
import { basename, join, resolve } from 'node:path';
import { createDecoder } from '../src/gencode.js';
import { corpusAssets, nativeGencode, repoDir, runNative, webDir } from '../test/helpers.js';

const args = process.argv.slice(2);
const opt = (name, def) => { const i = args.indexOf(name); if (i < 0) return def; const v = args[i + 1]; args.splice(i, 2); return v; };
const flag = (name) => { const i = args.indexOf(name); if (i < 0) return false; args.splice(i, 1); return true; };
const repeats = Number(opt('--repeats', 7)); // rounds
const warmup = Number(opt('--warmup', 3));
const browser = !flag('--no-browser');
// The wasm build: the full module, or the core one (which hands the streams with a
// connectivity section to the full module, loaded before timing).
const wasmModule = opt('--module', 'full');
const work = resolve(opt('--dir', join(repoDir, 'build-wasm', 'bench')));
mkdirSync(work, { recursive: true });

// The native decoder, from the codec's own source list.
function buildNative() {
  const codec = join(repoDir, 'codec');
  const cmake = readFileSync(join(codec, 'CMakeLists.txt'), 'utf8');
  const m = /set\(GENCODE_SOURCES([^)]*)\)/.exec(cmake);
  if (!m) throw new Error('no GENCODE_SOURCES in codec/CMakeLists.txt');
  const sources = m[1].split(/\s+/).filter(Boolean).map((s) => join(codec, s));
  const includes = new Set([join(codec, 'include'), join(codec, 'src')]);
  const walk = (d) => { for (const e of readdirSync(d, { withFileTypes: true })) if (e.isDirectory()) { includes.add(join(d, e.name)); walk(join(d, e.name)); } };
  walk(join(codec, 'src'));
  const exe = join(work, 'native_decode');
  const inputs = [...sources, join(webDir, 'bench/native_decode.cpp')];
  if (existsSync(exe) && inputs.every((f) => statSync(f).mtimeMs < statSync(exe).mtimeMs)) return exe;
  console.error('building bench/native_decode (g++ -O2) ...');
  execFileSync('g++', ['-O2', '-std=c++17', '-ffp-contract=off', '-fno-fast-math', ...[...includes].map((i) => '-I' + i), ...inputs, '-o', exe], { stdio: 'inherit' });
  return exe;
}

// The streams: one group of files per row.
function streams() {
  if (args.length) return args.map((f) => ({ name: basename(f), files: [resolve(f)] }));
  const rows = [];
  for (const source of corpusAssets()) {
    const name = basename(source).replace(/\.(glb|gltf)$/, '');
    const glb = join(work, name + '.glb');
    runNative(['compress', source, glb, '--quiet']);
    const b = readFileSync(glb);
    const jsonLength = b.readUInt32LE(12);
    const json = JSON.parse(b.subarray(20, 20 + jsonLength).toString());
    const bin = b.subarray(20 + jsonLength + 8);
    const files = [];
    for (const mesh of json.meshes || []) for (const p of mesh.primitives) {
      const e = p.extensions && p.extensions.EXT_gencode_compression;
      if (!e) continue;
      const v = json.bufferViews[e.bufferView];
      const f = join(work, `${name}_${files.length}.gnc`);
      writeFileSync(f, bin.subarray(v.byteOffset || 0, (v.byteOffset || 0) + v.byteLength));
      files.push(f);
    }
    if (files.length) rows.push({ name, files });
  }
  const surfaces = resolve(repoDir, '../shared/corpus/surfaces');
  for (const s of ['horse', 'stanford-bunny', 'elephant']) {
    const obj = join(surfaces, s + '.obj');
    if (!existsSync(obj)) continue;
    const f = join(work, s + '.gnc');
    runNative(['encode', obj, f, '--bits', '14']);
    rows.push({ name: s + ' (14 bits)', files: [f] });
  }
  return rows;
}

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[s.length >> 1]; };
const statOf = (xs) => (stat === 'median' ? median(xs) : Math.min(...xs));

// The machine is shared (other builds run beside): the three decoders are measured in rounds,
// native, node and Chromium one after the other in each, so that load falls on all three alike.
// Per round and row, the best of `inner` runs; per row, the best over the rounds (--stat min,
// the default: another process taking the core only ever adds time, so the least time is the
// decoder's own) or their median (--stat median). A JS run of a row decodes it `batch` times and
// divides, `batch` chosen in the warm-up so that a run lasts about 2 ms (Chromium's clock has a
// 0.1 ms step, and a tiny stream decodes in less).
const inner = 3;
const stat = opt('--stat', 'min');
const runMs = 2;

async function nodeDecoder(rows) {
  const decoder = await createDecoder({ module: wasmModule });
  const bytes = rows.map((r) => r.files.map((f) => readFileSync(f)));
  for (const list of bytes) for (const b of list) await decoder.prepare(b);
  const batch = rows.map(() => 1);
  const once = (i) => {
    const t = performance.now();
    for (let k = 0; k < batch[i]; k++) for (const b of bytes[i]) decoder.decode(b);
    return (performance.now() - t) / batch[i];
  };
  for (let w = 0; w < warmup; w++) rows.forEach((_, i) => { batch[i] = Math.max(1, Math.ceil(runMs / Math.max(once(i), 1e-3))); });
  return () => rows.map((_, i) => Math.min(...Array.from({ length: inner }, () => once(i))));
}

async function chromiumDecoder(rows) {
  const { startServer } = await import('../tools/static_server.js');
  const { launchBrowser } = await import('../tools/browser.js');
  const server = await startServer({ '/': webDir, '/bench-data/': work });
  const b = await launchBrowser();
  const page = await b.newPage();
  await page.goto(server.url + 'bench/bench.html?module=' + wasmModule);
  await page.waitForFunction('window.ready === true');
  await page.evaluate((u) => window.load(u), rows.map((r) => r.files.map((f) => '/bench-data/' + basename(f))));
  await page.evaluate((w, ms) => window.warm(w, ms), warmup, runMs);
  return {
    round: () => page.evaluate((n) => window.round(n), inner),
    close: async () => { await b.close(); await server.close(); },
  };
}

if (!nativeGencode()) throw new Error('no native gencode: set GENCODE or build it');
const exe = buildNative();
const rows = streams();
const files = rows.flatMap((r) => r.files);
const nativeRound = () => {
  const out = execFileSync(exe, [String(inner), ...files]).toString().trim().split('\n');
  const ms = new Map(out.map((l) => { const [f, , min] = l.split(' '); return [f, Number(min)]; }));
  return rows.map((r) => r.files.reduce((s, f) => s + ms.get(f), 0));
};
const nodeRound = await nodeDecoder(rows);
const chromium = browser ? await chromiumDecoder(rows) : null;
const samples = { native: [], node: [], chromium: [] };
for (let r = 0; r < repeats; r++) {
  samples.native.push(nativeRound());
  samples.node.push(nodeRound());
  if (chromium) samples.chromium.push(await chromium.round());
}
if (chromium) await chromium.close();
const perRow = (list) => rows.map((_, i) => (list.length ? statOf(list.map((x) => x[i])) : NaN));
const native = perRow(samples.native), inNode = perRow(samples.node), inChromium = perRow(samples.chromium);
const sum = (xs) => xs.reduce((a, b) => a + b, 0);
const pad = (s, n) => String(s).padStart(n);
console.log(`module: ${wasmModule}; decode time, ms (per row: the ${stat === 'median' ? 'median' : 'best'} over ${repeats} rounds of the best of ${inner} runs; ${warmup} warm-up runs); ratio = wasm / native`);
console.log(`${'stream'.padEnd(28)}${pad('bytes', 9)}${pad('native', 9)}${pad('node', 9)}${pad('ratio', 7)}${pad('chromium', 10)}${pad('ratio', 7)}`);
rows.forEach((r, i) => {
  const bytes = r.files.reduce((s, f) => s + statSync(f).size, 0);
  console.log(`${r.name.slice(0, 27).padEnd(28)}${pad(bytes, 9)}${pad(native[i].toFixed(2), 9)}${pad(inNode[i].toFixed(2), 9)}` +
    `${pad((inNode[i] / native[i]).toFixed(2), 7)}${pad(inChromium[i].toFixed(2), 10)}${pad((inChromium[i] / native[i]).toFixed(2), 7)}`);
});
const tn = sum(native), tj = sum(inNode), tc = sum(inChromium);
console.log(`${'total'.padEnd(28)}${pad('', 9)}${pad(tn.toFixed(2), 9)}${pad(tj.toFixed(2), 9)}${pad((tj / tn).toFixed(2), 7)}${pad(tc.toFixed(2), 10)}${pad((tc / tn).toFixed(2), 7)}`);
console.log(`ratio node/native ${(tj / tn).toFixed(2)}, chromium/native ${(tc / tn).toFixed(2)} (goal <= 1.5)`);
