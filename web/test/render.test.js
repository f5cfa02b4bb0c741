// Headless Chromium (Debian's, through puppeteer-core) renders every corpus asset twice: as
// `gencode compress` wrote it (the extension required) through GLTFLoader with the GEncode
// plugin, and as `gencode decompress` wrote it back through the stock GLTFLoader. The two
// renders must be identical up to RENDER_TOLERANCE, and neither may be blank. Also: the worker
// pool in the page, the fallback with and without a decoder, and a required extension without
// a decoder. Screenshots go to web/test-output/render/NAME/*.png.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { copyFileSync, existsSync, mkdirSync, readdirSync, writeFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { prepareConformanceGltf, prepareCorpus, repoDir, webDir, runNative } from './helpers.js';
import { startServer } from '../tools/static_server.js';
import { launchBrowser, CHROMIUM } from '../tools/browser.js';

// The stated bound: at most this many pixels (of 320 x 240) may differ at all, by at most
// RENDER_TOLERANCE in any channel. Both loaders hand the GPU the same arrays (the plugin's
// decode is the decompressed file's data), so the expected difference is zero.
export const RENDER_TOLERANCE = 0;
export const RENDER_MAX_DIFFERING = 0;
const MIN_FOREGROUND = 20; // not blank: at least this many pixels that are not the background (60 one-pixel points draw 59)

let server, browser, page, assets;
const outRoot = join(webDir, 'test-output', 'render');

before(async () => {
  assets = [...prepareCorpus('render'), ...prepareConformanceGltf('render')];
  server = await startServer({ '/': webDir });
  browser = await launchBrowser();
  page = await browser.newPage();
  page.on('pageerror', (e) => console.error('page error:', e.message));
  await page.goto(server.url + 'test/render.html');
  await page.waitForFunction('window.ready === true', { timeout: 30000 });
});

after(async () => {
  if (browser) await browser.close();
  if (server) await server.close();
});

const urlOf = (file) => server.url + relative(webDir, file);
const savePng = (file, dataUrl) => writeFileSync(file, Buffer.from(dataUrl.split(',')[1], 'base64'));

test('chromium is there', () => assert.ok(existsSync(CHROMIUM), CHROMIUM));

test('every corpus asset renders through the plugin as its decompressed form through the stock loader', async (t) => {
  assert.ok(assets.length > 0);
  const rows = [];
  for (const a of assets) {
    await t.test(a.name, async () => {
      const g = await page.evaluate((u) => window.renderAsset(u, 'gencode', 'g'), urlOf(a.compressed));
      const s = await page.evaluate((u) => window.renderAsset(u, 'stock', 's'), urlOf(a.plain));
      savePng(join(a.dir, 'gencode.png'), g.png);
      savePng(join(a.dir, 'stock.png'), s.png);
      const c = await page.evaluate((tol) => window.compareShots('g', 's', tol), RENDER_TOLERANCE);
      rows.push({ asset: a.name, ...c, ...g.counts, decodedPrimitives: g.decoded, loadMs: Math.round(g.loadMs) });
      assert.ok(g.decoded > 0, `${a.name}: the plugin decoded no primitive`);
      assert.deepEqual(g.counts, s.counts, `${a.name}: the same triangles, lines, points, morph targets and skins`);
      assert.ok(c.foregroundA >= MIN_FOREGROUND, `${a.name}: the plugin's render is blank (${c.foregroundA} pixels)`);
      assert.ok(c.foregroundB >= MIN_FOREGROUND, `${a.name}: the stock render is blank (${c.foregroundB} pixels)`);
      assert.ok(c.beyond <= RENDER_MAX_DIFFERING && c.maxDiff <= RENDER_TOLERANCE,
        `${a.name}: ${c.differing} pixels differ, the largest by ${c.maxDiff}`);
    });
  }
  writeFileSync(join(outRoot, 'summary.json'), JSON.stringify(rows, null, 1));
  console.log(rows.map((r) => `${r.asset}: ${r.differing} px differ (max ${r.maxDiff}), ${r.foregroundA} px drawn, ` +
    `${r.triangles} tri ${r.lines} lines ${r.points} pts ${r.morphs} morphs ${r.skins} skins, ${r.loadMs} ms`).join('\n'));
});

test('the worker pool decodes in the page, the same pixels', async () => {
  const a = assets.find((x) => x.name === 'CesiumMan') || assets[0];
  const p = await page.evaluate((u) => window.renderAsset(u, 'pool', 'p'), urlOf(a.compressed));
  const g = await page.evaluate((u) => window.renderAsset(u, 'gencode', 'g'), urlOf(a.compressed));
  const c = await page.evaluate(() => window.compareShots('p', 'g', 0));
  assert.ok(p.decoded > 0);
  assert.equal(c.differing, 0);
});

test('fallback: decoded with a decoder, the fallback data without; required without a decoder fails', async () => {
  const a = assets.find((x) => x.name === 'Duck') || assets[0];
  const fb = join(a.dir, `${a.name}.fallback.glb`);
  runNative(['compress', a.source, fb, '--quiet', '--fallback']);
  const g = await page.evaluate((u) => window.renderAsset(u, 'gencode', 'fg'), urlOf(fb));
  const n = await page.evaluate((u) => window.renderAsset(u, 'nodecoder', 'fn'), urlOf(fb));
  const s = await page.evaluate((u) => window.renderAsset(u, 'stock', 'fs'), urlOf(fb));
  assert.ok(g.decoded > 0);
  assert.equal(n.decoded, 0);
  for (const k of ['fn', 'fs']) {
    const c = await page.evaluate((k) => window.compareShots('fg', k, 0), k);
    assert.equal(c.differing, 0, `fallback render ${k}`);
    assert.ok(c.foregroundA >= MIN_FOREGROUND);
  }
  const err = await page.evaluate((u) => window.renderAsset(u, 'nodecoder', 'x').then(() => 'loaded', (e) => e.message), urlOf(a.compressed));
  assert.match(err, /EXT_gencode_compression/);
  // three's stock loader only warns about an unknown required extension and loads the
  // data-less accessors as zeros: nothing is drawn.
  const stock = await page.evaluate((u) => window.renderAsset(u, 'stock', 'sx').then(() => 'loaded', (e) => e.message), urlOf(a.compressed));
  if (stock === 'loaded') assert.equal((await page.evaluate(() => window.compareShots('sx', 'sx', 0))).foregroundA, 0);
});

test('every invalid conformance glTF asset fails to load through the plugin, with a message', async () => {
  const dir = join(repoDir, 'conformance/gltf/invalid');
  const files = readdirSync(dir).filter((f) => f.endsWith('.glb'));
  assert.ok(files.length > 0);
  const copies = join(outRoot, 'invalid');
  mkdirSync(copies, { recursive: true });
  for (const f of files) {
    copyFileSync(join(dir, f), join(copies, f));
    const err = await page.evaluate((u) => window.renderAsset(u, 'gencode', 'bad').then(() => 'loaded', (e) => e.message), urlOf(join(copies, f)));
    assert.notEqual(err, 'loaded', `${f} must not load`);
    assert.match(err, /EXT_gencode_compression: mesh \d+ primitive \d+: /, `${f}: ${err}`);
  }
});
