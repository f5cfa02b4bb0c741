// Shared by the tests: paths, the native tool, the canonical dump (conformance/README.md).
import { copyFileSync, existsSync, mkdirSync, readdirSync, rmSync, statSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { basename, dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const webDir = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const repoDir = resolve(webDir, '..');

// The native `gencode` CLI: $GENCODE (scripts/test.sh sets it), else the first build*/.../gencode.
export function nativeGencode() {
  if (process.env.GENCODE) return process.env.GENCODE;
  const found = [];
  const walk = (d, depth) => {
    if (depth > 3) return;
    for (const e of readdirSync(d, { withFileTypes: true })) {
      const p = join(d, e.name);
      if (e.isDirectory() && e.name !== 'CMakeFiles') walk(p, depth + 1);
      else if (e.isFile() && e.name === 'gencode' && (statSync(p).mode & 0o111)) found.push(p);
    }
  };
  for (const e of readdirSync(repoDir)) if (/^build/.test(e) && !/wasm/.test(e)) walk(join(repoDir, e), 0);
  found.sort((a, b) => (a.startsWith(join(repoDir, 'build') + '/') ? -1 : 0) - (b.startsWith(join(repoDir, 'build') + '/') ? -1 : 0));
  return found[0] || null;
}

export function runNative(args, options = {}) {
  const tool = nativeGencode();
  if (!tool) throw new Error('no native gencode: set GENCODE or build it (cmake --build build --target gencode)');
  return execFileSync(tool, args, { maxBuffer: 1 << 30, stdio: ['ignore', 'pipe', 'pipe'], ...options });
}

// The corpus of glTF assets: ../shared/corpus/gltf when present, else testdata/gltf.
export function corpusDir() {
  const shared = resolve(repoDir, '../shared/corpus/gltf');
  if (process.env.GENCODE_WEB_CORPUS) return process.env.GENCODE_WEB_CORPUS;
  return existsSync(shared) ? shared : join(repoDir, 'testdata/gltf');
}

// Every .gltf/.glb of the corpus, one per asset folder (the .glb when both exist).
export function corpusAssets() {
  const dir = corpusDir();
  const out = [];
  const walk = (d) => {
    const files = readdirSync(d, { withFileTypes: true });
    const glb = files.filter((f) => f.isFile() && f.name.endsWith('.glb'));
    const gltf = files.filter((f) => f.isFile() && f.name.endsWith('.gltf'));
    for (const f of glb.length ? glb : gltf) out.push(join(d, f.name));
    for (const f of files) if (f.isDirectory()) walk(join(d, f.name));
  };
  walk(dir);
  return out.sort();
}

// C's printf("%a") of a double, as glibc writes it.
export function hexFloat(x) {
  if (Number.isNaN(x)) return 'nan';
  if (!Number.isFinite(x)) return x < 0 ? '-inf' : 'inf';
  const dv = new DataView(new ArrayBuffer(8));
  dv.setFloat64(0, x);
  const hi = dv.getUint32(0), lo = dv.getUint32(4);
  const sign = hi >>> 31 ? '-' : '';
  const e = (hi >>> 20) & 0x7ff;
  let m = ((hi & 0xfffff).toString(16).padStart(5, '0') + lo.toString(16).padStart(8, '0')).replace(/0+$/, '');
  if (e === 0 && m === '') return `${sign}0x0p+0`;
  const lead = e === 0 ? '0' : '1';
  const exp = e === 0 ? -1022 : e - 1023;
  return `${sign}0x${lead}${m ? '.' + m : ''}p${exp < 0 ? '-' : '+'}${Math.abs(exp)}`;
}

// The canonical stream dump of a decode() result (with gridCoords), as `gencode dump` prints it.
export function canonicalDump(mesh) {
  const { info } = mesh;
  const d = info.dimension;
  const lines = ['gencode-dump 1', `version ${info.versionMajor}.${info.versionMinor}`, `vertices ${info.vertexCount}`,
    `dimension ${d}`, `bits ${info.bits}`, `step ${hexFloat(info.step)}`, 'origin' + info.origin.map((o) => ' ' + hexFloat(o)).join('')];
  for (let i = 0; i < info.vertexCount; i++) {
    let s = 'v';
    for (let a = 0; a < d; a++) s += ' ' + mesh.gridCoords[i * d + a];
    for (let a = 0; a < d; a++) s += ' ' + hexFloat(mesh.positions[i * d + a]);
    lines.push(s);
  }
  if (info.cellSize > 0) {
    lines.push(`cells ${info.cellCount} size ${info.cellSize}`);
    const k = info.cellSize;
    for (let c = 0; c < info.cellCount; c++) lines.push('c ' + Array.from(mesh.cells.subarray(c * k, c * k + k)).join(' '));
  }
  for (const a of mesh.attributes) {
    lines.push(`attribute ${a.id} kind ${a.kind} components ${a.components} type ${a.type} normalized ${a.normalized ? 1 : 0} bits ${a.bits}`);
    const f = a.type === 0 ? hexFloat : String;
    for (let i = 0; i < info.vertexCount; i++) {
      let s = 'a';
      for (let c = 0; c < a.components; c++) s += ' ' + f(a.array[i * a.components + c]);
      lines.push(s);
    }
  }
  return lines.join('\n') + '\n';
}

// Compresses every corpus asset with the native `gencode compress` (default options: the
// extension required) and decompresses that with `gencode decompress`, each asset in its own
// folder of web/test-output/SUBDIR (external images are copied beside the outputs).
export function prepareCorpus(subdir, extraCompressArgs = []) {
  const out = join(webDir, 'test-output', subdir);
  rmSync(out, { recursive: true, force: true });
  const assets = [];
  for (const source of corpusAssets()) {
    const name = basename(source).replace(/\.(glb|gltf)$/, '');
    const dir = join(out, name);
    mkdirSync(dir, { recursive: true });
    const compressed = join(dir, `${name}.gencode.glb`);
    const plain = join(dir, `${name}.plain.glb`);
    runNative(['compress', source, compressed, '--quiet', ...extraCompressArgs]);
    runNative(['decompress', compressed, plain]);
    assets.push({ name, source, dir, compressed, plain });
  }
  return assets;
}

// The conformance glTF assets (conformance/gltf/valid: already compressed, with POINTS, LINES
// from a LINE_STRIP, TRIANGLE_STRIP, a fallback, morph targets with tangents, a skin), each
// decompressed by the native tool into web/test-output/SUBDIR/conformance_NAME/.
export function prepareConformanceGltf(subdir) {
  const src = join(repoDir, 'conformance/gltf/valid');
  const assets = [];
  for (const f of readdirSync(src).filter((x) => x.endsWith('.glb')).sort()) {
    const name = 'conformance_' + f.replace(/\.glb$/, '');
    const dir = join(webDir, 'test-output', subdir, name);
    mkdirSync(dir, { recursive: true });
    const compressed = join(dir, `${name}.gencode.glb`);
    const plain = join(dir, `${name}.plain.glb`);
    copyFileSync(join(src, f), compressed);
    runNative(['decompress', compressed, plain]);
    assets.push({ name, source: join(src, f), dir, compressed, plain });
  }
  return assets;
}
