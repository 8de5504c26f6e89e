#!/usr/bin/env node
// Validates glTF files with the Khronos glTF-Validator (node_modules/gltf-validator, installed by
// scripts/setup.sh) and prints each file's counts and every issue. Exit 0 when no file has an
// error (warnings and infos are printed, not failed), 1 when one has, 2 on bad usage.
"use strict";
const fs = require("fs");
const path = require("path");
const validator = require("gltf-validator");

async function main(files) {
  if (files.length === 0) {
    console.error("usage: validate.js FILE.glb|FILE.gltf...");
    return 2;
  }
  let failed = false;
  for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      maxIssues: 100,
      externalResourceFunction: (uri) =>
        Promise.resolve(new Uint8Array(fs.readFileSync(path.join(path.dirname(file), decodeURIComponent(uri))))),
    });
    const i = report.issues;
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ` +
                `${i.numHints} hints (glTF-Validator ${report.validatorVersion})`);
    for (const m of i.messages) {
      const severity = ["error", "warning", "info", "hint"][m.severity] || m.severity;
      console.log(`  ${severity} ${m.code} ${m.pointer || ""}: ${m.message}`);
    }
    if (i.numErrors > 0) failed = true;
  }
  return failed ? 1 : 0;
}

main(process.argv.slice(2)).then((code) => process.exit(code), (e) => {
  console.error("validate.js: " + (e && e.message ? e.message : e));
  process.exit(1);
});
