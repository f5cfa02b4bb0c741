// The demo page (web/demo/) in headless Chromium: its server starts, a compressed .glb given to
// its file input loads, the panel shows sizes, decode time and the triangle count, and the page
// is not blank. The screenshot goes to web/test-output/demo.png (web/demo/screenshot.png in the
// README is a copy of it).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { launchBrowser } from '../tools/browser.js';
import { corpusAssets, runNative, webDir } from './helpers.js';

test('the demo page loads a dropped .glb and shows its figures', async () => {
  const out = join(webDir, 'test-output');
  mkdirSync(out, { recursive: true });
  const source = corpusAssets().find((f) => /CesiumMan\.glb$/.test(f)) || corpusAssets()[0];
  const glb = join(out, 'demo_input.glb');
  runNative(['compress', source, glb, '--quiet']);
  const server = spawn(process.execPath, [join(webDir, 'demo/server.js'), '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  const url = await new Promise((resolve, reject) => {
    server.stdout.on('data', (d) => { const m = /http:\S+/.exec(String(d)); if (m) resolve(m[0]); });
    server.on('exit', (c) => reject(new Error(`demo server exited ${c}`)));
  });
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 900, height: 560 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(url);
    const input = await page.$('#file');
    await input.uploadFile(glb);
    await page.waitForFunction(() => document.body.dataset.loaded, { timeout: 60000 });
    assert.notEqual(await page.evaluate(() => document.body.dataset.loaded), 'error',
      await page.evaluate(() => document.getElementById('error').textContent));
    const stats = await page.evaluate(() => Object.fromEntries([...document.querySelectorAll('#stats tr')].map((r) => [r.cells[0].textContent, r.cells[1].textContent])));
    assert.match(stats['GEncode streams'], /^[1-9]\d* \(/);
    assert.match(stats['decode time'], /ms$/);
    assert.ok(Number(stats.triangles.replace(/,/g, '')) > 0, JSON.stringify(stats));
    await new Promise((r) => setTimeout(r, 300));
    await page.screenshot({ path: join(out, 'demo.png') });
    // Not blank: the model's pixels differ from the background.
    const drawn = await page.evaluate(() => {
      const c = document.querySelector('#view canvas');
      const g = document.createElement('canvas');
      g.width = c.width; g.height = c.height;
      const x = g.getContext('2d');
      x.drawImage(c, 0, 0);
      const d = x.getImageData(0, 0, g.width, g.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - 0x1d) + Math.abs(d[i + 1] - 0x26) + Math.abs(d[i + 2] - 0x30) > 12) n++;
      return n;
    });
    assert.ok(drawn > 500, `only ${drawn} pixels drawn`);
    assert.deepEqual(errors, []);
    console.log('demo:', JSON.stringify(stats));
  } finally {
    await browser.close();
    server.kill();
  }
});
