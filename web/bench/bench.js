#!/usr/bin/env node
// Decode speed of the WebAssembly decoder (in node and in headless Chromium) against the native
// decoder, on the same streams, in process, measured in interleaved rounds after warm-up:
//   node web/bench/bench.js [--module core|full] [--repeats ROUNDS] [--warmup W] [--batch-ms MS] [--stat min|median]
//                           [--no-browser] [--check] [--shared-buffer] [STREAM.gnc ...]
// Without files: the GEncode streams of every corpus glTF asset (`gencode compress`, default
// options; one row per asset, its primitives' streams decoded one after the other) and, when the
// shared corpus is there, three large scanned surfaces (`gencode encode --bits 14`). The native
// side is bench/native_decode.cpp compiled with g++ -O2 from the codec's GENCODE_SOURCES (as
// the Release build), so both decode the same source. Prints a table with each row's ratio
// (wasm / native), marks the rows above the goal (1.5x), and the largest ratio and that of the
// summed times; --check makes a row above the goal an exit status of 1. GENCODE: the native tool (default: found under build*/).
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
// --check: exit status 1 when a row is above the goal (for scripts).
const check = flag('--check');
// --shared-buffer: decode(bytes, { sharedBuffer: true }), the arrays as views of one ArrayBuffer.
const decodeOptions = flag('--shared-buffer') ? { sharedBuffer: true } : {};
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

// The machine is shared (other builds run beside, load average 3 to 11 on 2 cores: a process
// waits for a core most of the time), so every side measures CPU time, not wall-clock time:
// native, its process's (CLOCK_PROCESS_CPUTIME_ID); node, process.cpuUsage(); Chromium, the
// renderer main thread's (the DevTools protocol's Performance.getMetrics ThreadTime, in
// thread ticks), less the cost of an empty page.evaluate (measured the same way). A run of a
// row decodes it `batch` times and divides, `batch` chosen so that a run lasts at least
// --batch-ms (a tiny stream decodes in microseconds). The three decoders are measured in rounds,
// row by row one after the other, so that what load remains falls on all three alike (the
// native runs are a process per row; the time is measured inside it); per round and row,
// the best of `inner` runs; per row, the best over the rounds (--stat min, the default: load
// only ever adds time) or their median (--stat median).
const inner = 3;
const stat = opt('--stat', 'min');
const runMs = Number(opt('--batch-ms', 5));
const goal = 1.5;
const cpuMs = () => { const u = process.cpuUsage(); return (u.user + u.system) / 1e3; };

async function nodeDecoder(rows) {
  const decoder = await createDecoder({ module: wasmModule });
  const bytes = rows.map((r) => r.files.map((f) => readFileSync(f)));
  for (const list of bytes) for (const b of list) await decoder.prepare(b);
  const batch = rows.map(() => 1);
  const once = (i) => {
    const t = cpuMs();
    for (let k = 0; k < batch[i]; k++) for (const b of bytes[i]) decoder.decode(b, decodeOptions);
    return (cpuMs() - t) / batch[i];
  };
  for (let w = 0; w < warmup; w++) rows.forEach((_, i) => { batch[i] = Math.max(1, Math.ceil(runMs / Math.max(once(i), 1e-4))); });
  return (i) => Math.min(...Array.from({ length: inner }, () => once(i)));
}

async function chromiumDecoder(rows) {
  const { startServer } = await import('../tools/static_server.js');
  const { launchBrowser } = await import('../tools/browser.js');
  const server = await startServer({ '/': webDir, '/bench-data/': work });
  const b = await launchBrowser();
  const page = await b.newPage();
  await page.goto(server.url + 'bench/bench.html?module=' + wasmModule + (decodeOptions.sharedBuffer ? '&shared=1' : ''));
  await page.waitForFunction('window.ready === true');
  await page.evaluate((u) => window.load(u), rows.map((r) => r.files.map((f) => '/bench-data/' + basename(f))));
  const cdp = await page.createCDPSession();
  await cdp.send('Performance.enable', { timeDomain: 'threadTicks' });
  const threadMs = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'ThreadTime').value * 1e3;
  // The CPU time of one measured call: the batch's, plus the evaluate's own (subtracted).
  const timed = async (i, k) => { const t = await threadMs(); await page.evaluate((r, n) => window.run(r, n), i, k); return (await threadMs()) - t; };
  let overhead = Infinity;
  for (let r = 0; r < 20; r++) overhead = Math.min(overhead, await timed(-1, 0));
  const batch = rows.map(() => 1);
  const once = async (i) => Math.max(0, (await timed(i, batch[i])) - overhead) / batch[i];
  for (let w = 0; w < warmup; w++) for (let i = 0; i < rows.length; i++) batch[i] = Math.max(1, Math.ceil(runMs / Math.max(await once(i), 1e-4)));
  return {
    row: async (i) => { let best = Infinity; for (let r = 0; r < inner; r++) best = Math.min(best, await once(i)); return best; },
    close: async () => { await b.close(); await server.close(); },
  };
}

if (!nativeGencode()) throw new Error('no native gencode: set GENCODE or build it');
const exe = buildNative();
const rows = streams();
// A native run of one row: a process of its own (its CPU time only, measured inside it), with
// glibc's heap kept as a long-running process's is (and as the wasm module's memory is): by
// default glibc gives back each decode's working memory above 128 KB, and the next decode
// faults it in again, 2 to 2.5x the time of Lantern and elephant.
const nativeEnv = { ...process.env, MALLOC_TRIM_THRESHOLD_: String(2 ** 30), MALLOC_MMAP_THRESHOLD_: String(2 ** 30) };
const nativeRow = (i) => {
  const out = execFileSync(exe, [String(inner), String(runMs), ...rows[i].files], { env: nativeEnv }).toString().trim().split('\n');
  return out.reduce((t, l) => t + Number(l.split(' ')[2]), 0);
};
const nodeRow = await nodeDecoder(rows);
const chromium = browser ? await chromiumDecoder(rows) : null;
const samples = { native: [], node: [], chromium: [] };
// Row by row within a round, native, node and Chromium one after the other: the three see the
// same load (it moves by 2x within seconds here, even in CPU time: the cores' caches are shared).
for (let r = 0; r < repeats; r++) {
  const round = { native: [], node: [], chromium: [] };
  for (let i = 0; i < rows.length; i++) {
    round.native.push(nativeRow(i));
    round.node.push(nodeRow(i));
    if (chromium) round.chromium.push(await chromium.row(i));
  }
  for (const k of Object.keys(samples)) samples[k].push(round[k]);
}
if (chromium) await chromium.close();
const perRow = (list) => rows.map((_, i) => (list.length ? statOf(list.map((x) => x[i])) : NaN));
const native = perRow(samples.native), inNode = perRow(samples.node), inChromium = perRow(samples.chromium);
const sum = (xs) => xs.reduce((a, b) => a + b, 0);
const pad = (s, n) => String(s).padStart(n);
const ratioNode = rows.map((_, i) => inNode[i] / native[i]), ratioChromium = rows.map((_, i) => inChromium[i] / native[i]);
const mark = (x) => (x > goal ? ' >' + goal : '');
const fmt = (x) => (x < 0.1 ? x.toFixed(4) : x.toFixed(3));
console.log(`module: ${wasmModule}${decodeOptions.sharedBuffer ? ', sharedBuffer' : ''}; decode CPU time per stream group, ms (per row: the ${stat === 'median' ? 'median' : 'best'} over ${repeats} rounds of the best of ${inner} runs, ` +
  `a run at least ${runMs} ms; ${warmup} warm-up runs); ratio = wasm / native, marked when above ${goal}`);
console.log(`${'stream'.padEnd(28)}${pad('bytes', 8)}${pad('native', 9)}${pad('node', 9)}${pad('ratio', 10)}${pad('chromium', 10)}${pad('ratio', 10)}`);
rows.forEach((r, i) => {
  const bytes = r.files.reduce((s, f) => s + statSync(f).size, 0);
  console.log(`${r.name.slice(0, 27).padEnd(28)}${pad(bytes, 8)}${pad(fmt(native[i]), 9)}${pad(fmt(inNode[i]), 9)}` +
    `${pad(ratioNode[i].toFixed(2) + mark(ratioNode[i]).padEnd(5), 10)}${pad(chromium ? fmt(inChromium[i]) : '-', 10)}` +
    `${pad(chromium ? ratioChromium[i].toFixed(2) + mark(ratioChromium[i]).padEnd(5) : '-', 10)}`);
});
const tn = sum(native), tj = sum(inNode), tc = sum(inChromium);
console.log(`${'total'.padEnd(28)}${pad('', 8)}${pad(fmt(tn), 9)}${pad(fmt(tj), 9)}${pad((tj / tn).toFixed(2), 10)}${pad(chromium ? fmt(tc) : '-', 10)}${pad(chromium ? (tc / tn).toFixed(2) : '-', 10)}`);
const worst = (ratios) => ratios.reduce((w, x, i) => (x > w.x ? { x, i } : w), { x: 0, i: 0 });
const over = (ratios) => rows.filter((_, i) => ratios[i] > goal).map((r) => r.name);
const wn = worst(ratioNode), wc = worst(ratioChromium);
console.log(`max ratio: node ${wn.x.toFixed(2)} (${rows[wn.i].name})` + (chromium ? `, chromium ${wc.x.toFixed(2)} (${rows[wc.i].name})` : '') +
  `; summed: node ${(tj / tn).toFixed(2)}` + (chromium ? `, chromium ${(tc / tn).toFixed(2)}` : '') + ` (goal <= ${goal} per stream)`);
const failing = [...new Set([...over(ratioNode), ...(chromium ? over(ratioChromium) : [])])];
console.log(failing.length ? `ABOVE ${goal}x: ${failing.join(', ')}` : `every stream within ${goal}x`);
if (check && failing.length) process.exitCode = 1;
