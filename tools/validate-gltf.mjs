// Runs the Khronos glTF validator on one file and prints its report's summary; exits 1 when the
// report has errors (warnings and infos are printed but allowed).
// Usage: node tools/validate-gltf.mjs FILE.glb|FILE.gltf
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const file = process.argv[2];
if (!file) {
    console.error('usage: validate-gltf.mjs FILE');
    process.exit(2);
}
const bytes = new Uint8Array(await readFile(file));
const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 100,
    externalResourceFunction: (uri) =>
        readFile(path.join(path.dirname(file), decodeURIComponent(uri))).then(
            (data) => new Uint8Array(data)),
});
const issues = report.issues;
for (const message of issues.messages) {
    const severity = ['error', 'warning', 'info', 'hint'][message.severity];
    console.log(`${file}: ${severity}: ${message.code} at ${message.pointer ?? '-'}: ${message.message}`);
}
console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
            `${issues.numInfos} infos, ${issues.numHints} hints`);
process.exit(issues.numErrors > 0 ? 1 : 0);
