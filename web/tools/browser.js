// Debian's Chromium, headless, driven by puppeteer-core (no browser download). The flags are
// those that work on this machine kind: no sandbox (root), no network but loopback, WebGL 2
// through SwiftShader (ANGLE), a fresh profile each time.
import puppeteer from 'puppeteer-core';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

// CHROMIUM_FLAGS (space-separated) adds flags, for experiments (e.g. --js-flags=--no-liftoff).
export async function launchBrowser() {
  const profile = mkdtempSync(join(tmpdir(), 'gencode-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    userDataDir: profile,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--ignore-gpu-blocklist', '--disable-dev-shm-usage', ...(process.env.CHROMIUM_FLAGS || '').split(' ').filter(Boolean)],
  });
  const close = browser.close.bind(browser);
  browser.close = async () => { try { await close(); } finally { rmSync(profile, { recursive: true, force: true }); } };
  return browser;
}
