// Validates hil monitor snapshots against the schema with ajv (draft
// 2020-12), independently of the C++ validator in hil_monitor.
//   node validate_snapshot.js SCHEMA.json SNAPSHOT.json [MORE.json ...]
// A file may hold one JSON object or one object per line (--json output).
"use strict";
const fs = require("fs");
const path = require("path");
const Ajv2020 = require(path.join(__dirname, "../../tools/web/node_modules/ajv/dist/2020")).default;

const [schemaFile, ...files] = process.argv.slice(2);
if (!schemaFile || files.length === 0) {
  console.error("usage: node validate_snapshot.js SCHEMA.json SNAPSHOT.json [...]");
  process.exit(2);
}
const ajv = new Ajv2020({ allErrors: true, strict: false });
const validate = ajv.compile(JSON.parse(fs.readFileSync(schemaFile, "utf8")));
let bad = 0;
let n = 0;
for (const f of files) {
  const text = fs.readFileSync(f, "utf8").trim();
  const docs = text.startsWith("{\n") || !text.includes("\n{") ? [JSON.parse(text)]
    : text.split("\n").filter((l) => l.startsWith("{")).map((l) => JSON.parse(l));
  for (const d of docs) {
    n += 1;
    if (!validate(d)) {
      bad += 1;
      console.error(`${f}: ${ajv.errorsText(validate.errors, { separator: "\n  " })}`);
    }
  }
}
console.log(`validate_snapshot: ${n - bad} of ${n} snapshots valid`);
process.exit(bad === 0 ? 0 : 1);
