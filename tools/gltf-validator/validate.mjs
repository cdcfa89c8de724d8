// Runs the Khronos glTF validator on each .glb/.gltf named on the command line.
//
//     npm install --prefix tools/gltf-validator        # once
//     node tools/gltf-validator/validate.mjs out/bake/*.glb
//
// Prints one line per file: "<file>: N errors, N warnings, N infos, N hints", then every
// error and warning with its code, pointer and message. Exits 1 when any file has errors
// or warnings, 2 when a file cannot be read or validated at all.
import { readFileSync } from "node:fs";
import validator from "gltf-validator";

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error("usage: node validate.mjs FILE.glb...");
  process.exit(2);
}

let status = 0;
for (const file of files) {
  let report;
  try {
    report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
      uri: file,
      maxIssues: 0,
      writeTimestamp: false,
    });
  } catch (error) {
    console.error(`${file}: cannot validate: ${error}`);
    status = 2;
    continue;
  }
  const i = report.issues;
  console.log(
    `${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints`,
  );
  for (const message of i.messages) {
    if (message.severity <= 1) {
      const kind = message.severity === 0 ? "error" : "warning";
      console.log(`  ${kind} ${message.code} at ${message.pointer ?? "-"}: ${message.message}`);
    }
  }
  if (status === 0 && (i.numErrors > 0 || i.numWarnings > 0)) status = 1;
}
process.exit(status);
