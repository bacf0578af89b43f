#!/usr/bin/env node
// Runs the Khronos glTF validator on each file: node validate.js [--strict] VALIDATOR_DIR FILE...
// VALIDATOR_DIR is the npm prefix holding node_modules/gltf-validator (env MIEN_GLTF_VALIDATOR_DIR
// overrides it). Prints the issue counts per file; exits 1 if any file has errors (with --strict,
// errors or warnings), 77 (ctest SKIP_RETURN_CODE) if the validator package is not installed.
'use strict';
const fs = require('fs');
const path = require('path');

const args = process.argv.slice(2);
const strict = args[0] === '--strict';
const [dirArgument, ...files] = strict ? args.slice(1) : args;
const dir = process.env.MIEN_GLTF_VALIDATOR_DIR || dirArgument;
if (!dir || files.length === 0) {
  console.error('usage: node validate.js VALIDATOR_DIR FILE...');
  process.exit(2);
}
let validator;
try {
  validator = require(path.resolve(dir, 'node_modules', 'gltf-validator'));
} catch (e) {
  console.log(`SKIP: gltf-validator is not installed under ${path.resolve(dir)} ` +
              '(npm install --prefix <that dir> gltf-validator@2.0.0-dev.3.10, or set MIEN_GLTF_VALIDATOR_DIR)');
  process.exit(77);
}

async function main() {
  let failed = false;
  for (const file of files) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, {uri: path.basename(file), maxIssues: 1000});
    const issues = report.issues;
    console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
                `${issues.numInfos} infos, ${issues.numHints} hints (validator ${report.validatorVersion})`);
    for (const message of issues.messages) {
      const severity = ['error', 'warning', 'info', 'hint'][message.severity];
      console.log(`  ${severity} ${message.code} ${message.pointer || ''} ${message.message}`);
    }
    if (issues.numErrors > 0 || (strict && issues.numWarnings > 0)) failed = true;
  }
  process.exit(failed ? 1 : 0);
}
main().catch((e) => {
  console.error(`validator failed: ${e}`);
  process.exit(1);
});
