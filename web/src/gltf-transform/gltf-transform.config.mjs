// A configuration for the glTF-Transform CLI (experimental in glTF-Transform 4: `--config`),
// so that its commands read assets that use EXT_gencode_compression:
//   gltf-transform inspect small.glb --config node_modules/gencode-web/src/gltf-transform/gltf-transform.config.mjs
//   gltf-transform copy small.glb plain.glb --config .../gltf-transform.config.mjs
// Writing drops the extension (the data is written as plain accessors): there is no encoder here.
// web/test/transform.test.js checks this file's exports on a NodeIO (the CLI itself, an npm
// package with native dependencies, is not installed by the tests).
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { createDecoder } from '../gencode.js';
import { EXTGencodeCompression } from './EXTGencodeCompression.js';

const decoder = await createDecoder();

export default {
  extensions: [...ALL_EXTENSIONS, EXTGencodeCompression],
  onProgramReady: ({ io }) => {
    io.registerDependencies({ 'gencode.decoder': decoder });
  },
};
