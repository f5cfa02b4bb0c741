// glTF-Transform reads every corpus asset that `gencode compress` wrote (and the conformance
// glTF assets) through EXTGencodeCompression, and its arrays (every primitive's attributes,
// morph targets and indices, with their component types) equal those it reads from the
// `gencode decompress` output without the extension. The document then writes as plain glTF.
import { test, before } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { createDecoder } from '../src/gencode.js';
import { EXTGencodeCompression, writeUncompressed } from '../src/gltf-transform/EXTGencodeCompression.js';
import { prepareConformanceGltf, prepareCorpus, repoDir, runNative } from './helpers.js';

let assets, ioGencode, ioPlain;

before(async () => {
  assets = [...prepareCorpus('transform'), ...prepareConformanceGltf('transform')];
  for (const a of assets) placeholderImages(a.compressed);
  const decoder = await createDecoder();
  ioGencode = new NodeIO().registerExtensions([...ALL_EXTENSIONS, EXTGencodeCompression])
    .registerDependencies({ 'gencode.decoder': decoder });
  ioPlain = new NodeIO().registerExtensions(ALL_EXTENSIONS);
});

// A corpus asset may name an image file it lacks (Lantern: Lantern_baseColor.png): three.js
// only warns, glTF-Transform refuses to read. Images are not what this test compares, so a 1x1
// PNG stands in for a missing one.
function placeholderImages(glbPath) {
  const png = Buffer.from('iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8DwHwAFBQIAX8jx0gAAAABJRU5ErkJggg==', 'base64');
  const glb = readFileSync(glbPath);
  const json = JSON.parse(glb.subarray(20, 20 + glb.readUInt32LE(12)).toString());
  for (const img of json.images || []) {
    if (!img.uri || img.uri.startsWith('data:')) continue;
    const f = join(dirname(glbPath), decodeURIComponent(img.uri));
    if (!existsSync(f)) { writeFileSync(f, png); console.log(`placeholder for the missing image ${f}`); }
  }
}

function primitives(doc) {
  return doc.getRoot().listMeshes().flatMap((m) => m.listPrimitives());
}

function sameArray(a, b, what) {
  assert.ok(a && b, `${what}: missing`);
  assert.equal(a.constructor.name, b.constructor.name, `${what}: component type`);
  assert.equal(a.length, b.length, `${what}: length`);
  assert.ok(Buffer.from(a.buffer, a.byteOffset, a.byteLength).equals(Buffer.from(b.buffer, b.byteOffset, b.byteLength)), `${what}: values`);
}

function sameDocuments(g, p, name) {
  const pg = primitives(g), pp = primitives(p);
  assert.equal(pg.length, pp.length, `${name}: primitives`);
  let arrays = 0;
  pg.forEach((a, i) => {
    const b = pp[i];
    const where = `${name} primitive ${i}`;
    assert.equal(a.getMode(), b.getMode(), `${where}: mode`);
    assert.deepEqual(a.listSemantics(), b.listSemantics(), `${where}: semantics`);
    for (const s of a.listSemantics()) {
      sameArray(a.getAttribute(s).getArray(), b.getAttribute(s).getArray(), `${where} ${s}`);
      assert.equal(a.getAttribute(s).getNormalized(), b.getAttribute(s).getNormalized(), `${where} ${s} normalized`);
      arrays++;
    }
    assert.equal(!!a.getIndices(), !!b.getIndices(), `${where}: indices`);
    if (a.getIndices()) { sameArray(a.getIndices().getArray(), b.getIndices().getArray(), `${where} indices`); arrays++; }
    const ta = a.listTargets(), tb = b.listTargets();
    assert.equal(ta.length, tb.length, `${where}: targets`);
    ta.forEach((t, k) => {
      for (const s of t.listSemantics()) { sameArray(t.getAttribute(s).getArray(), tb[k].getAttribute(s).getArray(), `${where} target ${k} ${s}`); arrays++; }
    });
  });
  return arrays;
}

test('glTF-Transform reads every compressed asset as its decompressed form', async (t) => {
  assert.ok(assets.length > 0);
  for (const a of assets) {
    await t.test(a.name, async () => {
      const g = await ioGencode.read(a.compressed);
      const p = await ioPlain.read(a.plain);
      const n = sameDocuments(g, p, a.name);
      assert.ok(n > 0);
      // Written back as plain glTF 2.0 (no extension), it reads the same again.
      const glb = await ioGencode.writeBinary(writeUncompressed(g));
      const again = await ioPlain.readBinary(glb);
      assert.ok(!again.getRoot().listExtensionsUsed().some((e) => e.extensionName === EXTGencodeCompression.EXTENSION_NAME));
      sameDocuments(again, p, `${a.name} rewritten`);
    });
  }
});

// `gencode compress --keep-quantization`: integer POSITION accessors (KHR_mesh_quantization) come
// back as their own integer arrays, equal to the native decompress output's.
test('quantized inputs kept on their own grid read with their integer positions', async () => {
  const src = join(repoDir, 'testdata/gltf_encodings');
  const files = readdirSync(src).filter((f) => f.endsWith('_quantized.glb')).sort();
  assert.ok(files.length > 0);
  const out = join(repoDir, 'web/test-output/transform_keep_quantization');
  mkdirSync(out, { recursive: true });
  let integer = 0;
  for (const f of files) {
    const compressed = join(out, f.replace(/\.glb$/, '.gencode.glb'));
    const plain = join(out, f.replace(/\.glb$/, '.plain.glb'));
    runNative(['compress', join(src, f), compressed, '--keep-quantization', '--quiet']);
    runNative(['decompress', compressed, plain, '--quiet']);
    const g = await ioGencode.read(compressed);
    sameDocuments(g, await ioPlain.read(plain), f);
    for (const p of primitives(g)) integer += !(p.getAttribute('POSITION').getArray() instanceof Float32Array);
  }
  assert.ok(integer > 0, 'no integer POSITION among the kept quantized assets');
});

test('without a decoder: a required extension fails with a message, a fallback reads', async () => {
  const io = new NodeIO().registerExtensions([...ALL_EXTENSIONS, EXTGencodeCompression]);
  const required = assets.find((a) => a.name === 'conformance_box');
  await assert.rejects(io.read(required.compressed), /gencode\.decoder/);
  const fallback = assets.find((a) => a.name === 'conformance_box_fallback');
  const doc = await io.read(fallback.compressed);
  sameDocuments(doc, await ioPlain.read(fallback.plain), 'fallback');
});

test('a damaged stream is refused with the decoder message', async () => {
  const a = assets.find((x) => x.name === 'conformance_box');
  // glTF-Transform without the extension refuses an asset that requires it.
  await assert.rejects(ioPlain.read(a.compressed), /EXT_gencode_compression/);
  const glb = new Uint8Array(readFileSync(a.compressed));
  // Corrupt the stream's first byte (its magic), at the extension's bufferView in the BIN chunk.
  const json = JSON.parse(new TextDecoder().decode(glb.subarray(20, 20 + new DataView(glb.buffer).getUint32(12, true))));
  const view = json.bufferViews[json.meshes[0].primitives[0].extensions.EXT_gencode_compression.bufferView];
  const binStart = 20 + new DataView(glb.buffer).getUint32(12, true) + 8;
  glb[binStart + (view.byteOffset || 0)] ^= 0xff;
  await assert.rejects(ioGencode.readBinary(glb), /EXT_gencode_compression\] mesh 0 primitive 0: .*magic/);
});

test('every invalid conformance glTF asset is refused, naming the extension and the primitive', async () => {
  const dir = join(repoDir, 'conformance/gltf/invalid');
  const files = readdirSync(dir).filter((f) => f.endsWith('.glb'));
  assert.ok(files.length > 0);
  for (const f of files) {
    await assert.rejects(ioGencode.read(join(dir, f)), (e) => {
      assert.match(e.message, /EXT_gencode_compression\] mesh \d+ primitive \d+: /, `${f}: ${e.message}`);
      return true;
    }, f);
  }
});

test('the glTF-Transform CLI configuration registers the extension and its decoder', async () => {
  const { default: config } = await import('../src/gltf-transform/gltf-transform.config.mjs');
  assert.ok(config.extensions.includes(EXTGencodeCompression));
  const io = new NodeIO().registerExtensions(config.extensions);
  config.onProgramReady({ program: null, io, Session: null });
  const a = assets.find((x) => x.name === 'conformance_morph_cube_tangents');
  sameDocuments(await io.read(a.compressed), await ioPlain.read(a.plain), 'through the CLI configuration');
});
