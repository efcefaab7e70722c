#!/usr/bin/env node
// Independent check of an MCAP file written by `hil bag export --mcap`, with
// the readers Foxglove itself uses:
//   - @mcap/core McapStreamReader: every record in file order, chunk CRCs
//     validated; the data-section CRC recomputed here (zlib);
//   - @mcap/core McapIndexedReader: summary CRC, statistics, chunk and message
//     indexes (readMessages through the index);
//   - @foxglove/omgidl-parser + @foxglove/omgidl-serialization: each schema's
//     IDL parsed, every message decoded from its CDR bytes.
// With EXPECTED.json (written by the C++ test from the session's SQLite file),
// every decoded value is compared with the expected one exactly (doubles bit
// for bit, 64-bit integers as decimal strings, NaN/Infinity as strings).
//
//   node check_mcap.js FILE.mcap [EXPECTED.json]
// Prints a JSON summary on stdout; exit 0 if everything holds, 1 otherwise
// (the first problems on stderr), 2 on usage errors.
"use strict";

const fs = require("fs");
const zlib = require("zlib");
const { McapStreamReader, McapIndexedReader } = require("@mcap/core");
const { parseIDL } = require("@foxglove/omgidl-parser");
const { MessageReader } = require("@foxglove/omgidl-serialization");

function crc32(buf) {
  if (typeof zlib.crc32 === "function") return zlib.crc32(buf) >>> 0;
  const { crc32: c } = require("@foxglove/crc");
  return c(buf) >>> 0;
}

const problems = [];
function problem(msg) {
  if (problems.length < 20) process.stderr.write(msg + "\n");
  problems.push(msg);
}

function isTyped(v) {
  return ArrayBuffer.isView(v) && !(v instanceof DataView);
}

// Compares a decoded value with its expected JSON; reports at `path`.
function same(decoded, expected, path) {
  if (expected === null || expected === undefined) {
    problem(`${path}: no expected value`);
    return;
  }
  if (typeof expected === "string") {
    if (typeof decoded === "bigint") {
      if (decoded.toString() !== expected) problem(`${path}: ${decoded} != expected ${expected}`);
    } else if (typeof decoded === "number") {
      if (expected === "NaN") {
        if (!Number.isNaN(decoded)) problem(`${path}: ${decoded} != expected NaN`);
      } else if (expected === "Infinity" || expected === "-Infinity") {
        if (decoded !== Number(expected)) problem(`${path}: ${decoded} != expected ${expected}`);
      } else if (String(decoded) !== expected) {
        problem(`${path}: ${decoded} != expected ${expected}`);
      }
    } else if (decoded !== expected) {
      problem(`${path}: ${JSON.stringify(decoded)} != expected ${JSON.stringify(expected)}`);
    }
    return;
  }
  if (typeof expected === "number") {
    const d = typeof decoded === "bigint" ? Number(decoded) : decoded;
    if (!Object.is(d, expected)) problem(`${path}: ${decoded} != expected ${expected}`);
    return;
  }
  if (typeof expected === "boolean") {
    if (decoded !== expected) problem(`${path}: ${decoded} != expected ${expected}`);
    return;
  }
  if (Array.isArray(expected)) {
    if (!(Array.isArray(decoded) || isTyped(decoded))) {
      problem(`${path}: not an array`);
      return;
    }
    if (decoded.length !== expected.length) {
      problem(`${path}: length ${decoded.length} != expected ${expected.length}`);
      return;
    }
    for (let i = 0; i < expected.length; ++i) same(decoded[i], expected[i], `${path}[${i}]`);
    return;
  }
  if (typeof expected === "object") {
    if (typeof decoded !== "object" || decoded === null) {
      problem(`${path}: not a struct`);
      return;
    }
    for (const k of Object.keys(expected)) same(decoded[k], expected[k], path ? `${path}.${k}` : k);
    for (const k of Object.keys(decoded)) {
      if (!(k in expected)) problem(`${path}.${k}: decoded but not expected`);
    }
  }
}

async function main() {
  const [file, expectedFile] = process.argv.slice(2);
  if (!file) {
    process.stderr.write("usage: node check_mcap.js FILE.mcap [EXPECTED.json]\n");
    process.exit(2);
  }
  const buf = fs.readFileSync(file);
  const out = { file, bytes: buf.length };

  // ---- 1. linear read of every record ----
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(buf);
  const schemas = new Map();
  const channels = new Map();
  const messages = [];
  let header, footer, dataEnd, statistics;
  const metadata = [];
  for (let r; (r = stream.nextRecord()); ) {
    switch (r.type) {
      case "Header": header = r; break;
      case "Footer": footer = r; break;
      case "DataEnd": dataEnd = r; break;
      case "Statistics": statistics = r; break;
      case "Schema": schemas.set(r.id, r); break;
      case "Channel": channels.set(r.id, r); break;
      case "Message": messages.push(r); break;
      case "Metadata": metadata.push(r); break;
      default: break;
    }
  }
  if (!stream.done()) problem("stream reader: file not read to its end (trailing magic missing?)");
  if (!header) problem("no Header record");
  if (!footer) problem("no Footer record");
  if (!dataEnd) problem("no DataEnd record");
  if (!statistics) problem("no Statistics record");
  out.profile = header ? header.profile : null;
  out.library = header ? header.library : null;
  if (dataEnd && footer) {
    const dataEndStart = Number(footer.summaryStart) - 13; // opcode + length + crc
    const crc = crc32(buf.subarray(0, dataEndStart));
    if (dataEnd.dataSectionCrc === 0) problem("data section CRC not written");
    else if (crc !== dataEnd.dataSectionCrc) problem(`data section CRC ${crc} != recorded ${dataEnd.dataSectionCrc}`);
    if (footer.summaryCrc === 0) problem("summary CRC not written");
  }

  // ---- 2. indexed read (summary, chunk indexes, message indexes) ----
  const readable = {
    size: async () => BigInt(buf.length),
    read: async (offset, size) => buf.subarray(Number(offset), Number(offset + size)),
  };
  const indexed = await McapIndexedReader.Initialize({ readable }); // validates the summary CRC
  const stats = indexed.statistics;
  if (!stats) problem("indexed reader: no statistics");
  const indexedCounts = new Map();
  let lastLog = -1n;
  let indexedTotal = 0;
  for await (const m of indexed.readMessages()) {
    indexedCounts.set(m.channelId, (indexedCounts.get(m.channelId) || 0) + 1);
    if (m.logTime < lastLog) problem(`indexed read: log time goes back at message ${indexedTotal}`);
    lastLog = m.logTime;
    ++indexedTotal;
  }
  if (stats && BigInt(messages.length) !== stats.messageCount) {
    problem(`statistics say ${stats.messageCount} messages, the file holds ${messages.length}`);
  }
  if (indexedTotal !== messages.length) problem(`indexed read gave ${indexedTotal} messages, linear ${messages.length}`);
  if (stats) {
    for (const [id, n] of stats.channelMessageCounts) {
      if (Number(n) !== (indexedCounts.get(id) || 0)) {
        problem(`channel ${id}: statistics ${n}, indexed read ${indexedCounts.get(id) || 0}`);
      }
    }
    if (stats.chunkCount !== indexed.chunkIndexes.length) problem("statistics chunk count != chunk indexes");
    if (stats.channelCount !== channels.size) problem("statistics channel count != channels");
    if (stats.schemaCount !== schemas.size) problem("statistics schema count != schemas");
  }
  for (const [id, ch] of indexed.channelsById) {
    if (!channels.has(id)) problem(`summary channel ${id} not in the data section`);
    if (ch.messageEncoding !== "cdr") problem(`channel ${ch.topic}: message encoding ${ch.messageEncoding}`);
  }

  // ---- 3. decode every message from its schema ----
  const readers = new Map();
  for (const [id, s] of schemas) {
    if (s.encoding !== "omgidl") {
      problem(`schema ${s.name}: encoding ${s.encoding}, expected omgidl`);
      continue;
    }
    try {
      const defs = parseIDL(new TextDecoder().decode(s.data));
      readers.set(id, new MessageReader(s.name, defs));
    } catch (e) {
      problem(`schema ${s.name}: ${e.message}`);
    }
  }
  const perTopic = {};
  const decoded = new Map(); // topic -> [{logTime, publishTime, sequence, value}]
  for (const m of messages) {
    const ch = channels.get(m.channelId);
    if (!ch) {
      problem(`message on unknown channel ${m.channelId}`);
      continue;
    }
    const reader = readers.get(ch.schemaId);
    if (!reader) continue;
    let value;
    try {
      value = reader.readMessage(m.data);
    } catch (e) {
      problem(`${ch.topic}: message ${m.sequence} does not decode: ${e.message}`);
      continue;
    }
    if (!decoded.has(ch.topic)) decoded.set(ch.topic, []);
    decoded.get(ch.topic).push({ logTime: m.logTime, publishTime: m.publishTime, sequence: m.sequence, value });
    perTopic[ch.topic] = (perTopic[ch.topic] || 0) + 1;
  }
  out.messages = messages.length;
  out.chunks = indexed.chunkIndexes.length;
  out.schemas = [...schemas.values()].map((s) => s.name);
  out.topics = perTopic;
  out.metadata = metadata.map((m) => m.name);

  // ---- 4. every value against the expected ones ----
  if (expectedFile) {
    const expected = JSON.parse(fs.readFileSync(expectedFile, "utf8"));
    let compared = 0;
    for (const [topic, exp] of Object.entries(expected.topics)) {
      const got = decoded.get(topic) || [];
      if (got.length !== exp.messages.length) {
        problem(`${topic}: ${got.length} messages decoded, ${exp.messages.length} expected`);
        continue;
      }
      const ch = [...channels.values()].find((c) => c.topic === topic);
      const schema = ch && schemas.get(ch.schemaId);
      if (exp.type && schema && schema.name !== exp.type) problem(`${topic}: schema ${schema.name} != ${exp.type}`);
      const byKey = new Map(got.map((g) => [`${g.logTime}:${g.sequence}`, g]));
      for (let i = 0; i < exp.messages.length; ++i) {
        const e = exp.messages[i];
        const g = byKey.get(`${e.log_time}:${Number(BigInt(e.sequence) & 0xffffffffn)}`);
        if (!g) {
          problem(`${topic}: message log_time ${e.log_time} sequence ${e.sequence} not found`);
          continue;
        }
        if (g.publishTime.toString() !== e.publish_time) {
          problem(`${topic}[${i}]: publish_time ${g.publishTime} != ${e.publish_time}`);
        }
        same(g.value, e.value, `${topic}[${i}]`);
        ++compared;
      }
    }
    for (const topic of decoded.keys()) {
      if (!(topic in expected.topics)) problem(`${topic}: in the file but not expected`);
    }
    out.compared = compared;
  }
  out.problems = problems.length;
  process.stdout.write(JSON.stringify(out) + "\n");
  process.exit(problems.length === 0 ? 0 : 1);
}

main().catch((e) => {
  process.stderr.write(`check_mcap: ${e.stack || e}\n`);
  process.exit(1);
});
