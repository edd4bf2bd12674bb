// Independent ROS 2 peer for evrace's message types.
// usage: node cdr_check.mjs <msgs_interop_dump executable> <scratch dir>
// For each sample the dump writes, this script parses our ros2msg schema with @foxglove/rosmsg
// (ROS 2 mode), decodes our CDR with @foxglove/rosmsg2-serialization's MessageReader and
// compares it with the expected values (JSON), checks every field of every type was exercised
// with a non-default value, then encodes the values with MessageWriter and requires our exact bytes.
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

const HINT = "run `bash tools/quickstart.sh test` (it runs `npm ci` in tests/interop)";

let parse, MessageReader, MessageWriter;
try {
  ({ parse } = await import("@foxglove/rosmsg"));
  ({ MessageReader, MessageWriter } = await import("@foxglove/rosmsg2-serialization"));
} catch (err) {
  console.error(`FAIL: node packages missing (${err.code ?? err.message}): ${HINT}`);
  process.exit(1);
}

const [dumpExe, scratch] = process.argv.slice(2);
if (!dumpExe || !scratch) {
  console.error("usage: node cdr_check.mjs <msgs_interop_dump> <scratch dir>");
  process.exit(2);
}
fs.rmSync(scratch, { recursive: true, force: true });
execFileSync(dumpExe, [scratch], { stdio: "inherit" });

const INT64 = new Set(["int64", "uint64"]);
const FLOATS = new Set(["float32", "float64"]);

// JSON float encoding of the dump: numbers, or "NaN"/"Infinity"/"-Infinity".
function jsonFloat(v) {
  if (typeof v === "string") {
    return Number(v);
  }
  return v;
}

function samePrimitive(type, actual, expected) {
  if (INT64.has(type)) {
    return typeof actual === "bigint" && actual.toString() === String(expected);
  }
  if (FLOATS.has(type)) {
    const e = type === "float32" ? Math.fround(jsonFloat(expected)) : jsonFloat(expected);
    return Object.is(actual, e) || (actual === e);
  }
  return actual === expected;
}

function isDefaultPrimitive(type, v) {
  if (INT64.has(type)) return BigInt(v) === 0n;
  if (FLOATS.has(type)) return jsonFloat(v) === 0;
  if (type === "string") return v === "";
  if (type === "bool") return v === false;
  return v === 0;
}

class Checker {
  constructor(defs) {
    this.byName = new Map(defs.map((d) => [d.name ?? "", d.definitions]));
    this.root = defs.find((d) => d.definitions.some((f) => !f.isConstant)).definitions;
    this.errors = [];
    this.exercised = new Set(); // "Type.field" seen with a non-default value
    this.fields = new Set(); // every "Type.field" reachable
  }

  // Compare a decoded value against the expected JSON, walking the definition.
  compare(fields, typeName, actual, expected, where) {
    for (const f of fields) {
      if (f.isConstant) continue;
      const key = `${typeName}.${f.name}`;
      this.fields.add(key);
      const a = actual?.[f.name];
      const e = expected?.[f.name];
      const at = `${where}.${f.name}`;
      if (e === undefined) {
        this.errors.push(`${at}: missing in expected JSON`);
        continue;
      }
      if (f.isArray) {
        const list = a === undefined ? undefined : Array.from(a);
        if (!Array.isArray(e) || list === undefined || list.length !== e.length) {
          this.errors.push(`${at}: length ${list?.length} != expected ${e?.length}`);
          continue;
        }
        if (f.arrayLength !== undefined && list.length !== f.arrayLength) {
          this.errors.push(`${at}: fixed array of ${f.arrayLength} has ${list.length}`);
        }
        for (let i = 0; i < e.length; i++) {
          this.compareOne(f, typeName, list[i], e[i], `${at}[${i}]`);
        }
      } else {
        this.compareOne(f, typeName, a, e, at);
      }
    }
  }

  compareOne(f, typeName, a, e, at) {
    const key = `${typeName}.${f.name}`;
    if (f.type === "time" || f.type === "duration") {
      const ok = a && a.sec === e.sec && a.nanosec === e.nanosec;
      if (!ok) this.errors.push(`${at}: ${JSON.stringify(a)} != ${JSON.stringify(e)}`);
      if (e.sec !== 0 || e.nanosec !== 0) this.exercised.add(key);
    } else if (f.isComplex) {
      const nested = this.byName.get(f.type);
      if (!nested) {
        this.errors.push(`${at}: type ${f.type} missing from the schema`);
        return;
      }
      this.exercised.add(key);
      this.compare(nested, f.type, a, e, at);
    } else {
      if (!samePrimitive(f.type, a, e)) {
        this.errors.push(`${at} (${f.type}): decoded ${String(a)} != expected ${JSON.stringify(e)}`);
      }
      if (!isDefaultPrimitive(f.type, e)) this.exercised.add(key);
    }
  }

  // Expected JSON -> the JS values MessageWriter takes (BigInt for 64-bit, numbers for floats).
  toWritable(fields, expected) {
    const out = {};
    for (const f of fields) {
      if (f.isConstant) continue;
      const e = expected[f.name];
      const one = (v) => {
        if (f.type === "time" || f.type === "duration") return { sec: v.sec, nanosec: v.nanosec };
        if (f.isComplex) return this.toWritable(this.byName.get(f.type), v);
        if (INT64.has(f.type)) return BigInt(v);
        if (FLOATS.has(f.type)) return jsonFloat(v);
        return v;
      };
      out[f.name] = f.isArray ? e.map(one) : one(e);
    }
    return out;
  }
}

const hex = (bytes) => Buffer.from(bytes).toString("hex").replace(/(..)/g, "$1 ").trim();

const labels = JSON.parse(fs.readFileSync(path.join(scratch, "index.json"), "utf8"));
let failures = 0;
for (const label of labels) {
  const schema = fs.readFileSync(path.join(scratch, `${label}.schema`), "utf8");
  const ours = new Uint8Array(fs.readFileSync(path.join(scratch, `${label}.cdr`)));
  const { type, value } = JSON.parse(fs.readFileSync(path.join(scratch, `${label}.json`), "utf8"));
  const problems = [];
  try {
    const defs = parse(schema, { ros2: true });
    const checker = new Checker(defs);
    const reader = new MessageReader(defs);
    const decoded = reader.readMessage(ours);
    if (reader.lastReadHadTrailingBytes()) {
      problems.push(`decoder stopped at byte ${reader.lastReadByteLength()} of ${ours.length}`);
    }
    const rootName = type.replace("/msg/", "/");
    checker.compare(checker.root, rootName, decoded, value, rootName);
    problems.push(...checker.errors);
    for (const f of checker.fields) {
      if (!checker.exercised.has(f)) problems.push(`${f}: never set to a non-default value in the sample`);
    }
    // @foxglove/cdr 3.5's CdrWriter sizes strings by UTF-16 length, not UTF-8 bytes, so it
    // cannot encode non-ASCII strings correctly; for those samples only the decode is checked.
    const asciiOnly = !/[^\x00-\x7f]/.test(JSON.stringify(value));
    const written = asciiOnly ? new MessageWriter(defs).writeMessage(checker.toWritable(checker.root, value)) : ours;
    if (!asciiOnly) {
      console.log(`note ${label}: non-ASCII strings, encode check skipped (peer writer limitation)`);
    }
    if (Buffer.compare(Buffer.from(written), Buffer.from(ours)) !== 0) {
      problems.push(`MessageWriter bytes differ:\n  ours  ${hex(ours)}\n  peer  ${hex(written)}`);
    }
  } catch (err) {
    problems.push(`exception: ${err.stack ?? err}`);
  }
  if (problems.length > 0) {
    failures++;
    console.error(`FAIL ${label} (${type}):\n  ${problems.join("\n  ")}`);
  } else {
    console.log(`ok   ${label} (${type}, ${ours.length} bytes)`);
  }
}
console.log(`${labels.length - failures}/${labels.length} types agree with @foxglove/rosmsg2-serialization`);
process.exit(failures === 0 && labels.length > 0 ? 0 : 1);
