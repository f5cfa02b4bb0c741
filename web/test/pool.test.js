// The worker pool in node (worker_threads), with either module: every valid conformance stream decodes through two
// workers to the same arrays as on the main thread; an invalid one rejects with the decoder's
// message; the caller's buffer stays usable.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { createDecoder, GencodeError } from '../src/gencode.js';
import { GencodeWorkerPool } from '../src/worker_pool.js';
import { repoDir } from './helpers.js';

for (const module of ['full', 'core'])
test(`the worker pool (${module} module) decodes as the main thread does`, async () => {
  const decoder = await createDecoder();
  const pool = await GencodeWorkerPool.create({ workers: 2, module });
  try {
    assert.equal(pool.size, 2);
    // Both kinds of stream: with the core module, those with a connectivity section load the
    // full module in the worker.
    const files = ['conformance/attributes/valid', 'conformance/streams/valid'].flatMap((d) =>
      readdirSync(join(repoDir, d)).filter((f) => f.endsWith('.gnc')).map((f) => readFileSync(join(repoDir, d, f))));
    const results = await Promise.all(files.map((b) => pool.decode(b)));
    files.forEach((b, i) => {
      const want = decoder.decode(b);
      const got = results[i];
      assert.deepEqual(got.info, want.info);
      assert.deepEqual(got.positions, want.positions);
      assert.deepEqual(got.cells, want.cells);
      want.attributes.forEach((a) => assert.deepEqual(got.attribute(a.id).array, a.array));
      assert.ok(b.length > 0, 'the caller keeps its bytes');
    });
    // One buffer for all of a stream's arrays: transferred once.
    const shared = await pool.decode(files[0], { sharedBuffer: true });
    assert.deepEqual(shared.positions, decoder.decode(files[0]).positions);
    const bad = readFileSync(join(repoDir, 'conformance/streams/invalid/bad_magic.gnc'));
    await assert.rejects(pool.decode(bad), (e) => e instanceof GencodeError && /bad magic/.test(e.message));
  } finally {
    pool.terminate();
  }
  await assert.rejects(pool.decode(new Uint8Array(4)), GencodeError);
});
