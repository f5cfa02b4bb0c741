// The package's entry points (package.json "exports") resolve by name and export the documented API.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

test('the package exports resolve', async () => {
  const main = await import('gencode-web');
  for (const k of ['createDecoder', 'compileDecoderModule', 'Decoder', 'GencodeError', 'DEFAULT_LIMITS', 'GLTF_COMPONENT_TYPES'])
    assert.ok(k in main, k);
  assert.ok((await import('gencode-web/three')).GLTFGencodeExtension);
  assert.ok((await import('gencode-web/gltf-transform')).EXTGencodeCompression);
  assert.ok((await import('gencode-web/worker-pool')).GencodeWorkerPool);
  const d = await main.createDecoder();
  assert.ok(d.version.length === 2 && d.version.every(Number.isInteger), String(d.version));
  // Both builds, by their package names as well.
  for (const [name, core] of [['gencode_decoder.wasm', false], ['gencode_core.wasm', true]]) {
    const url = import.meta.resolve('gencode-web/' + name);
    const m = await main.createDecoder({ wasm: new URL(url) });
    assert.equal(m.isCore, core, name);
    assert.deepEqual(m.version, d.version);
  }
  for (const f of ['../src/gencode.d.ts', '../src/worker_pool.d.ts', '../src/three/GLTFGencodeExtension.d.ts', '../src/gltf-transform/EXTGencodeCompression.d.ts'])
    assert.ok(existsSync(fileURLToPath(new URL(f, import.meta.url))), f);
});
