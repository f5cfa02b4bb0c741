#!/usr/bin/env node
// Runs the Khronos glTF-Validator (npm package gltf-validator) on each file given and prints one
// line per file: "<errors> <warnings> <path>" followed by the error codes. Exit status 0 when the
// validator ran on every file (the counts are for the caller to compare), 1 when it could not.
// The package is looked for in $GLTF_VALIDATOR_DIR/node_modules, then the usual Node paths.
'use strict';
const fs = require('fs');
const path = require('path');
let validator;
try {
  const dir = process.env.GLTF_VALIDATOR_DIR;
  validator = require(dir ? path.resolve(dir, 'node_modules', 'gltf-validator') : 'gltf-validator');
} catch (e) {
  console.error('gltf_validate: the npm package gltf-validator is not installed (scripts/install_deps.sh installs it)');
  process.exit(1);
}

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 1000,
    externalResourceFunction: (uri) => new Promise((resolve, reject) => {
      fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)),
                  (err, data) => err ? reject(err.toString()) : resolve(new Uint8Array(data)));
    }),
  });
  const errors = report.issues.messages.filter((m) => m.severity === 0).map((m) => m.code + ' ' + m.pointer);
  console.log(`${report.issues.numErrors} ${report.issues.numWarnings} ${file}`);
  for (const e of errors) console.log('  ' + e);
}

(async () => {
  for (const f of process.argv.slice(2)) {
    try {
      await validate(f);
    } catch (e) {
      console.error(`gltf_validate: ${f}: ${e}`);
      process.exit(1);
    }
  }
})();
