// Validate glTF/GLB files with the Khronos glTF validator; prints one JSON object:
// {"<file>": {"errors": n, "warnings": n, "infos": n, "messages": [{"code", "severity", "message", "pointer"}]}}
// Usage: node validate.mjs FILE...
import { readFile } from "node:fs/promises";
import path from "node:path";
import validator from "gltf-validator";

const out = {};
for (const file of process.argv.slice(2)) {
  const data = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    maxIssues: 200,
    externalResourceFunction: async (uri) => new Uint8Array(await readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)))),
  });
  const issues = report.issues;
  out[file] = {
    errors: issues.numErrors, warnings: issues.numWarnings, infos: issues.numInfos, hints: issues.numHints,
    messages: issues.messages.map((m) => ({ code: m.code, severity: m.severity, message: m.message, pointer: m.pointer })),
  };
}
process.stdout.write(JSON.stringify(out, null, 1) + "\n");
