// A live session recorded by evrace, checked by independent readers.
// usage: node recorded_bag_check.mjs <evrace executable> <scratch dir> <tests/interop dir>
// Runs `evrace record` (all topics, zstd) and `evrace drive` (synthetic stream, reliable) as two
// processes on a domain of its own, stops the recorder with SIGINT, then for every .mcap of the
// bag: @mcap/core's indexed reader (summary CRC at open, chunk CRCs while reading) and stream
// reader (CRCs on), the data section CRC recomputed, every message decoded with
// @foxglove/rosmsg2-serialization from the schema stored in the file; EventPackets must be the
// driver's (evt3, 240x180, seq without gaps from the first recorded packet to the last one the driver says it published) and
// metadata.yaml must agree with the files.
import { spawn, execFileSync } from "node:child_process";
import { createRequire } from "node:module";
import fs from "node:fs";
import path from "node:path";

const [evrace, scratch, interopDir] = process.argv.slice(2);
if (!evrace || !scratch || !interopDir) {
  console.error("usage: node recorded_bag_check.mjs <evrace> <scratch dir> <tests/interop dir>");
  process.exit(2);
}
const require = createRequire(path.join(path.resolve(interopDir), "package.json"));
let McapIndexedReader, McapStreamReader, loadDecompressHandlers, parse, MessageReader, crc32;
try {
  ({ McapIndexedReader, McapStreamReader } = require("@mcap/core"));
  ({ loadDecompressHandlers } = require("@mcap/support"));
  ({ parse } = require("@foxglove/rosmsg"));
  ({ MessageReader } = require("@foxglove/rosmsg2-serialization"));
  ({ crc32 } = require("@foxglove/crc"));
} catch (err) {
  console.error(`FAIL: node packages missing in ${interopDir} (${err.code ?? err.message}): run npm ci there`);
  process.exit(1);
}

let failures = 0;
function check(cond, what) {
  if (!cond) {
    failures++;
    console.error(`FAIL: ${what}`);
  }
}

fs.rmSync(scratch, { recursive: true, force: true });
fs.mkdirSync(scratch, { recursive: true });
const bagDir = path.join(scratch, "live");
const env = { ...process.env, ROS_DOMAIN_ID: String(1 + (process.pid % 230)) };
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

const recorder = spawn(evrace, ["record", "-o", bagDir, "--compression", "zstd", "-q"], { env, stdio: ["ignore", "pipe", "inherit"] });
let recorderOut = "";
recorder.stdout.on("data", (d) => (recorderOut += d));
const recorderExit = new Promise((resolve) => recorder.on("exit", (code, signal) => resolve({ code, signal })));
await sleep(1000);
const driveOut = execFileSync(evrace, ["drive", "--duration-s", "1.0", "--reliable", "--wait-for-subscribers-s", "10", "-q"], { env, encoding: "utf8" });
const published = Number(/published (\d+) packets/.exec(driveOut)?.[1] ?? -1);
check(published > 500, `driver published ${published} packets`);
await sleep(1000);
recorder.kill("SIGINT");
const { code } = await recorderExit;
check(code === 0, `evrace record exited with ${code}: ${recorderOut}`);

const metadata = fs.readFileSync(path.join(bagDir, "metadata.yaml"), "utf8");
const files = fs.readdirSync(bagDir).filter((f) => f.endsWith(".mcap"));
check(files.length === 1 && files[0] === "live_0.mcap", `files ${files}`);
const decompressHandlers = await loadDecompressHandlers();
let totalMessages = 0;
for (const f of files) {
  const bytes = new Uint8Array(fs.readFileSync(path.join(bagDir, f)));
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  check(reader.header.profile === "ros2", `${f}: profile`);
  const dataEnd = Number(reader.footer.summaryStart) - 13;
  check(bytes[dataEnd] === 0x0f && crc32(bytes.subarray(0, dataEnd)) === reader.dataSectionCrc, `${f}: data section CRC`);
  check(reader.chunkIndexes.every((c) => c.compression === "zstd"), `${f}: chunk compression`);
  const decoders = new Map();
  const topicOf = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    check(schema?.encoding === "ros2msg" && ch.messageEncoding === "cdr", `${f}: ${ch.topic} encodings`);
    check((ch.metadata.get("offered_qos_profiles") ?? "").includes("reliability: 1"), `${f}: ${ch.topic} offered QoS reliable`);
    decoders.set(id, new MessageReader(parse(new TextDecoder().decode(schema.data), { ros2: true })));
    topicOf.set(id, ch.topic);
  }
  check([...topicOf.values()].includes("/event_camera/events"), `${f}: no /event_camera/events channel`);
  // The driver waits for the recorder's reader (--wait-for-subscribers-s) before publishing; a packet
  // published before the match would not be part of the recording (volatile). From the first recorded
  // packet on, nothing may be missing.
  let nextSeq = -1n;
  let firstSeq = 0n;
  let events = 0;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    const msg = decoders.get(m.channelId).readMessage(m.data);
    totalMessages++;
    if (topicOf.get(m.channelId) !== "/event_camera/events") continue;
    check(msg.encoding === "evt3" && msg.width === 240 && msg.height === 180, `${f}: packet fields`);
    if (nextSeq < 0n) {
      firstSeq = BigInt(msg.seq);
      check(firstSeq < 50n, `${f}: the first ${firstSeq} packets (more than 50 ms) were not recorded`);
    } else {
      check(BigInt(msg.seq) === nextSeq, `${f}: seq ${msg.seq}, expected ${nextSeq}`);
    }
    nextSeq = BigInt(msg.seq) + 1n;
    events++;
  }
  check(events === published - Number(firstSeq),
        `${f}: ${events} event packets recorded from seq ${firstSeq}, driver published ${published}`);
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0;
  let rec;
  while ((rec = stream.nextRecord())) if (rec.type === "Message") streamed++;
  check(stream.done(), `${f}: stream reader not done`);
  check(streamed === Number(reader.statistics.messageCount), `${f}: streamed ${streamed} messages`);
  console.log(`${f}: ${streamed} messages (${events} event packets), ${reader.chunkIndexes.length} chunks: checked`);
}
check(new RegExp(`^  message_count: ${totalMessages}$`, "m").test(metadata), `metadata.yaml message_count != ${totalMessages}`);
if (failures > 0) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
console.log("recorded_bag_check: the live recording opens, validates and decodes in @mcap/core + rosmsg2-serialization");
