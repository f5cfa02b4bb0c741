// The WebAssembly decoder against the native one on every conformance stream fixture
// (conformance/streams and conformance/attributes): a valid stream decodes to exactly the
// native `gencode dump` text (and the committed .txt); an invalid one throws a GencodeError
// whose message contains the committed .err text (the native decoder's message). Both builds:
// the full module, and the core module (which hands a stream with a connectivity section to the
// full one that prepare() loads).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { createDecoder, GencodeError } from '../src/gencode.js';
import { canonicalDump, nativeGencode, repoDir, runNative } from './helpers.js';

const decoder = await createDecoder();
const core = await createDecoder({ module: 'core' });
const native = nativeGencode();
const fixtures = (set, kind) => readdirSync(join(repoDir, 'conformance', set, kind)).filter((f) => f.endsWith('.gnc')).sort()
  .map((f) => join(repoDir, 'conformance', set, kind, f));

for (const [name, under] of [['full', decoder], ['core', core]])
for (const set of ['streams', 'attributes']) {
  for (const kind of ['valid', 'invalid']) {
    const files = fixtures(set, kind);
    test(`${name} module: conformance/${set}/${kind}: ${files.length} fixtures`, async () => {
      assert.ok(files.length > 0);
      for (const path of files) {
        const f = path.slice(path.lastIndexOf('/') + 1);
        const bytes = readFileSync(path);
        await under.prepare(bytes);
        if (kind === 'valid') {
          const got = canonicalDump(under.decode(bytes, { gridCoords: true }));
          assert.equal(got, readFileSync(path.replace(/\.gnc$/, '.txt'), 'utf8'), `${set}/${kind}/${f} vs its .txt`);
          if (native) assert.equal(got, runNative(['dump', path]).toString(), `${set}/${kind}/${f} vs native dump`);
        } else {
          const want = readFileSync(path.replace(/\.gnc$/, '.err'), 'utf8').trim();
          assert.throws(() => under.decode(bytes), (e) => {
            assert.ok(e instanceof GencodeError, `${f}: ${e}`);
            assert.ok(e.message.includes(want), `${f}: wanted '${want}', got '${e.message}'`);
            return true;
          }, `${set}/${kind}/${f} must fail`);
        }
      }
    });
  }
}

// What the core module leaves to the full one (src/cpp/core_stubs.cpp):
// the classic method's cells and the mixed section's surface points.
const needsFull = (path) => /section connectivity|surface points/.test(runNative(['info', path]).toString());

test('the core module decodes every stream without a connectivity section or surface points itself, and no other', async () => {
  const fresh = await createDecoder({ module: 'core' });
  assert.equal(fresh.isCore, true);
  assert.equal(decoder.isCore, false);
  const valid = [...fixtures('streams', 'valid'), ...fixtures('attributes', 'valid')];
  let own = 0, classic = 0;
  for (const path of valid) {
    const bytes = readFileSync(path);
    if (needsFull(path)) {
      classic++;
      assert.throws(() => fresh.decode(bytes), (e) => e instanceof GencodeError && /prepare\(bytes\)/.test(e.message), path);
    } else {
      own++;
      assert.equal(canonicalDump(fresh.decode(bytes, { gridCoords: true })), canonicalDump(decoder.decode(bytes, { gridCoords: true })), path);
    }
  }
  assert.equal(fresh._full, null, 'the full module was not loaded for those');
  assert.ok(own > 10 && classic > 10, `${own} streams without, ${classic} with a connectivity section`);
  // prepare() loads the full module once, and the refused streams decode as the full module's.
  const withCells = valid.find((p) => /section connectivity/.test(runNative(['info', p]).toString()));
  const bytes = readFileSync(withCells);
  assert.deepEqual((await fresh.decodeAsync(bytes)).cells, decoder.decode(bytes).cells);
  assert.notEqual(fresh._full, null);
  // A stream with surface points too, in a fresh core decoder.
  const withPoints = valid.find((p) => /surface points/.test(runNative(['info', p]).toString()));
  assert.ok(withPoints, 'a fixture with surface points');
  const points = readFileSync(withPoints), other = await createDecoder({ module: 'core' });
  assert.equal(canonicalDump(await other.decodeAsync(points, { gridCoords: true })),
    canonicalDump(decoder.decode(points, { gridCoords: true })));
  assert.notEqual(other._full, null);
});

test('the native tool was found and compared with', { skip: native ? false : 'no native gencode (set GENCODE)' }, () => {
  assert.ok(native);
});

test('readInfo reads the sizes and refuses a stream beyond the limits', () => {
  const bytes = readFileSync(join(repoDir, 'conformance/attributes/valid/box_0.gnc'));
  const info = decoder.readInfo(bytes);
  assert.equal(info.vertexCount, 24);
  assert.equal(info.cellSize, 3);
  assert.equal(info.cellCount, 12);
  assert.equal(info.attributes.length, 1);
  assert.equal(info.attributes[0].outputBytes, 24 * 3 * 4);
  assert.throws(() => decoder.readInfo(bytes, { maxVertices: 10 }), GencodeError);
  assert.throws(() => decoder.decode(bytes, { limits: { maxCells: 5 } }), GencodeError);
  assert.throws(() => decoder.decode(bytes, { limits: { maxAttributeBytes: 100 } }), GencodeError);
  // The decoder is still usable after errors, and outputs can be left out.
  const m = decoder.decode(bytes, { positions: false, attributes: [] });
  assert.equal(m.positions, null);
  assert.equal(m.cells.length, 36);
  assert.equal(m.attributes[0].array, null);
  assert.throws(() => decoder.decode(bytes.subarray(0, 40)), GencodeError);
  assert.throws(() => decoder.decode('not bytes'), GencodeError);
});

// The module keeps its input and output buffers from call to call (web/README.md, "Speed"):
// what decode returns must still be the caller's own arrays.
test('each decode gives its own arrays: later decodes (larger, smaller, other limits, some ids) leave them as they were', () => {
  const dir = join(repoDir, 'conformance/attributes/valid');
  const streams = readdirSync(dir).filter((f) => f.endsWith('.gnc')).map((f) => readFileSync(join(dir, f)))
    .filter((b) => decoder.readInfo(b).attributes.length > 0).sort((x, y) => x.length - y.length);
  const small = streams[0], large = streams[streams.length - 1];
  const a = decoder.decode(small, { gridCoords: true }), dumpA = canonicalDump(a);
  const b = decoder.decode(large, { gridCoords: true }), dumpB = canonicalDump(b);
  assert.notEqual(dumpA, dumpB);
  decoder.decode(small);
  decoder.decode(large);
  assert.equal(canonicalDump(a), dumpA);
  assert.equal(canonicalDump(b), dumpB);
  assert.equal(canonicalDump(decoder.decode(small, { gridCoords: true })), dumpA);
  // A limit given for one call only: the next call has the defaults again.
  assert.throws(() => decoder.decode(large, { limits: { maxVertices: 1 } }), GencodeError);
  assert.equal(canonicalDump(decoder.decode(large, { gridCoords: true })), dumpB);
  // Attributes by id: only those, the others null; an id that is not a number matches none.
  const ids = b.info.attributes.map((x) => x.id);
  const one = decoder.decode(large, { attributes: [ids[0]] });
  assert.deepEqual(one.attributes.map((x) => x.array !== null), ids.map((_, k) => k === 0));
  assert.deepEqual(one.attributes[0].array, b.attributes[0].array);
  assert.ok(decoder.decode(large, { attributes: [String(ids[0])] }).attributes.every((x) => x.array === null));
});

test('sharedBuffer: the same arrays as views of one fresh ArrayBuffer, which later decodes leave as they were', async () => {
  for (const [name, under] of [['full', decoder], ['core', core]])
  for (const path of [...fixtures('streams', 'valid'), ...fixtures('attributes', 'valid')]) {
    const bytes = readFileSync(path);
    await under.prepare(bytes);
    const want = canonicalDump(under.decode(bytes, { gridCoords: true }));
    const got = under.decode(bytes, { gridCoords: true, sharedBuffer: true });
    assert.equal(canonicalDump(got), want, `${name}: ${path}`);
    const arrays = [got.positions, got.gridCoords, got.cells, ...got.attributes.map((a) => a.array)].filter(Boolean);
    assert.equal(new Set(arrays.map((a) => a.buffer)).size, 1, `${name}: ${path}: one buffer`);
    assert.ok(arrays.every((a) => a.buffer !== (under._full || under)._x.memory.buffer), 'not the module memory');
    under.decode(bytes, { sharedBuffer: true });
    assert.equal(canonicalDump(got), want, `${name}: ${path}: left as it was`);
  }
});
