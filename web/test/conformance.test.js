// The WebAssembly decoder against the native one on every conformance stream fixture
// (conformance/streams and conformance/attributes): a valid stream decodes to exactly the
// native `gencode dump` text (and the committed .txt); an invalid one throws a GencodeError
// whose message contains the committed .err text (the native decoder's message).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { createDecoder, GencodeError } from '../src/gencode.js';
import { canonicalDump, nativeGencode, repoDir, runNative } from './helpers.js';

const decoder = await createDecoder();
const native = nativeGencode();

for (const set of ['streams', 'attributes']) {
  for (const kind of ['valid', 'invalid']) {
    const dir = join(repoDir, 'conformance', set, kind);
    const files = readdirSync(dir).filter((f) => f.endsWith('.gnc')).sort();
    test(`conformance/${set}/${kind}: ${files.length} fixtures`, () => {
      assert.ok(files.length > 0);
      for (const f of files) {
        const path = join(dir, f);
        const bytes = readFileSync(path);
        if (kind === 'valid') {
          const got = canonicalDump(decoder.decode(bytes, { gridCoords: true }));
          assert.equal(got, readFileSync(path.replace(/\.gnc$/, '.txt'), 'utf8'), `${set}/${kind}/${f} vs its .txt`);
          if (native) assert.equal(got, runNative(['dump', path]).toString(), `${set}/${kind}/${f} vs native dump`);
        } else {
          const want = readFileSync(path.replace(/\.gnc$/, '.err'), 'utf8').trim();
          assert.throws(() => decoder.decode(bytes), (e) => {
            assert.ok(e instanceof GencodeError, `${f}: ${e}`);
            assert.ok(e.message.includes(want), `${f}: wanted '${want}', got '${e.message}'`);
            return true;
          }, `${set}/${kind}/${f} must fail`);
        }
      }
    });
  }
}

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
