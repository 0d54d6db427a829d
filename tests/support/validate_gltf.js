// Validates a glTF file with the Khronos glTF-Validator (npm: gltf-validator), its external
// buffers and images read beside it. Prints the report's issues as JSON; exits 1 where the
// validator reports an error, 2 where it cannot run.
'use strict';
const fs = require('fs');
const path = require('path');
// npm installs it globally (tools/bootstrap), where require does not look by default.
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  try {
    const root = require('child_process').execSync('npm root -g').toString().trim();
    validator = require(path.join(root, 'gltf-validator'));
  } catch (e2) {
    console.error('validate_gltf.js: the gltf-validator npm module is not installed (tools/bootstrap installs it)');
    process.exit(2);
  }
}
const file = process.argv[2];
const bytes = new Uint8Array(fs.readFileSync(file));
const external = (uri) =>
  new Promise((resolve, reject) => {
    try {
      resolve(new Uint8Array(fs.readFileSync(path.resolve(path.dirname(file), decodeURIComponent(uri)))));
    } catch (e) {
      reject(e.toString());
    }
  });
validator
  .validateBytes(bytes, {uri: path.basename(file), externalResourceFunction: external, maxIssues: 100})
  .then((report) => {
    console.log(JSON.stringify(report.issues, null, 1));
    process.exit(report.issues.numErrors > 0 ? 1 : 0);
  })
  .catch((e) => {
    console.error('validate_gltf.js: ' + e);
    process.exit(2);
  });
