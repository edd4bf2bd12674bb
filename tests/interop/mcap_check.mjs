// Independent MCAP peer for evrace's bag writer.
// usage: node mcap_check.mjs <bag_interop_write executable> <scratch dir>
// The executable writes one capture per chunk compression (none, zstd, lz4) and expected.json.
// For each file this script:
//  - opens it with @mcap/core's McapIndexedReader (summary CRC checked at open; chunk CRCs checked
//    by readMessages), checks header, schemas, channels, statistics and chunk indexes;
//  - recomputes the data section CRC with @foxglove/crc and compares it with DataEnd's;
//  - reads it again with McapStreamReader (CRC validation on) and requires the same messages;
//  - decodes every message with @foxglove/rosmsg2-serialization from the schema text stored in
//    the file and checks the values the writer derived from each message's log time.
import { execFileSync } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

const HINT = "run `bash tools/quickstart.sh test` (it runs `npm ci` in tests/interop)";

let McapIndexedReader, McapStreamReader, loadDecompressHandlers, parse, MessageReader, crc32;
try {
  ({ McapIndexedReader, McapStreamReader } = await import("@mcap/core"));
  ({ loadDecompressHandlers } = await import("@mcap/support"));
  ({ parse } = await import("@foxglove/rosmsg"));
  ({ MessageReader } = await import("@foxglove/rosmsg2-serialization"));
  ({ crc32 } = await import("@foxglove/crc"));
} catch (err) {
  console.error(`FAIL: node packages missing (${err.code ?? err.message}): ${HINT}`);
  process.exit(1);
}

const [writerExe, scratch] = process.argv.slice(2);
if (!writerExe || !scratch) {
  console.error("usage: node mcap_check.mjs <bag_interop_write> <scratch dir>");
  process.exit(2);
}
fs.rmSync(scratch, { recursive: true, force: true });
execFileSync(writerExe, [scratch], { stdio: "inherit" });
const expected = JSON.parse(fs.readFileSync(path.join(scratch, "expected.json"), "utf8"));
const decompressHandlers = await loadDecompressHandlers();

let failures = 0;
function check(cond, what) {
  if (!cond) {
    failures++;
    console.error(`FAIL: ${what}`);
  }
}

const TOPIC_TYPES = {
  "/event_camera/events": "event_camera_msgs/msg/EventPacket",
  "/detector/detections": "vision_msgs/msg/Detection2DArray",
  "/controller/cmd_vel": "geometry_msgs/msg/TwistStamped",
};

function near(a, b) {
  return Math.abs(a - b) < 1e-9;
}

// The values bag_test_util.cpp put into each message, from its packet index i.
function checkDecoded(file, topic, logTime, t0, msg) {
  const where = `${file} ${topic} @${logTime}`;
  const sinceT0 = Number(logTime - t0);
  const i = Math.floor(sinceT0 / 1e6);
  const stampNs = BigInt(msg.header.stamp.sec) * 1000000000n + BigInt(msg.header.stamp.nanosec);
  check(stampNs === t0 + BigInt(i) * 1000000n, `${where}: header.stamp ${stampNs}`);
  if (topic === "/event_camera/events") {
    check(sinceT0 === i * 1e6, `${where}: event packet log time`);
    check(msg.encoding === "evt3", `${where}: encoding ${msg.encoding}`);
    check(msg.width === 640 && msg.height === 480, `${where}: size ${msg.width}x${msg.height}`);
    check(msg.seq === BigInt(i), `${where}: seq ${msg.seq}`);
    check(msg.is_bigendian === false, `${where}: is_bigendian`);
    check(msg.events.length > 0 && msg.events.length % 2 === 0, `${where}: evt3 payload ${msg.events.length} bytes`);
    check(msg.header.frame_id === "event_camera", `${where}: frame_id`);
  } else if (topic === "/detector/detections") {
    check(sinceT0 === i * 1e6 + 500000 && i % 10 === 0, `${where}: detection log time`);
    check(msg.detections.length === 1 + (i % 3), `${where}: ${msg.detections.length} detections`);
    msg.detections.forEach((d, k) => {
      check(near(d.bbox.center.position.x, 100 + i + k), `${where}: det ${k} center.x ${d.bbox.center.position.x}`);
      check(near(d.bbox.size_y, 30 + k), `${where}: det ${k} size_y`);
      check(d.id === `gate${k}`, `${where}: det ${k} id ${d.id}`);
      check(d.results.length === 1 && d.results[0].hypothesis.class_id === "gate", `${where}: det ${k} class`);
      check(near(d.results[0].hypothesis.score, 0.5 + 0.1 * k), `${where}: det ${k} score`);
    });
  } else if (topic === "/controller/cmd_vel") {
    check(sinceT0 === i * 1e6 + 600000 && i % 5 === 0, `${where}: twist log time`);
    check(near(msg.twist.linear.x, 1.0) && near(msg.twist.linear.y, 0.01 * i), `${where}: twist linear`);
    check(near(msg.twist.linear.z, -0.02 * i) && near(msg.twist.angular.z, 0.5), `${where}: twist z`);
    check(msg.header.frame_id === "base_link", `${where}: frame_id`);
  } else {
    check(false, `${where}: unexpected topic`);
  }
}

for (const exp of expected.files) {
  const file = path.join(scratch, exp.path);
  const bytes = new Uint8Array(fs.readFileSync(file));
  const t0 = BigInt(exp.t0_ns);
  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
  };

  // Indexed reading (throws on a bad summary CRC).
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });
  check(reader.header.profile === "ros2", `${exp.path}: profile ${reader.header.profile}`);
  const stats = reader.statistics;
  check(stats !== undefined, `${exp.path}: no Statistics record`);
  check(stats.messageCount === BigInt(exp.messages), `${exp.path}: messageCount ${stats.messageCount} != ${exp.messages}`);
  check(stats.schemaCount === 3 && stats.channelCount === 3, `${exp.path}: schema/channel counts`);
  check(stats.chunkCount === reader.chunkIndexes.length && stats.chunkCount > 1, `${exp.path}: chunkCount ${stats.chunkCount}`);
  check(reader.chunkIndexes.every((c) => c.compression === exp.compression), `${exp.path}: chunk compression`);
  check(reader.dataSectionCrc !== undefined, `${exp.path}: DataEnd has no CRC`);
  // Data section CRC: everything before the DataEnd record (13 bytes before the summary).
  const dataEnd = Number(reader.footer.summaryStart) - 13;
  check(bytes[dataEnd] === 0x0f, `${exp.path}: no DataEnd before the summary`);
  check(crc32(bytes.subarray(0, dataEnd)) === reader.dataSectionCrc, `${exp.path}: data section CRC`);

  const decoders = new Map();
  const topicOf = new Map();
  for (const [id, ch] of reader.channelsById) {
    const schema = reader.schemasById.get(ch.schemaId);
    check(schema !== undefined, `${exp.path}: channel ${ch.topic} schema`);
    check(schema.encoding === "ros2msg" && ch.messageEncoding === "cdr", `${exp.path}: ${ch.topic} encodings`);
    check(schema.name === TOPIC_TYPES[ch.topic], `${exp.path}: ${ch.topic} schema name ${schema.name}`);
    check(typeof ch.metadata.get("offered_qos_profiles") === "string" &&
          ch.metadata.get("offered_qos_profiles").includes("reliability:"), `${exp.path}: ${ch.topic} QoS metadata`);
    const text = new TextDecoder().decode(schema.data);
    decoders.set(id, new MessageReader(parse(text, { ros2: true })));
    topicOf.set(id, ch.topic);
    const count = stats.channelMessageCounts.get(id);
    check(count === BigInt(exp.per_topic[ch.topic]), `${exp.path}: ${ch.topic} count ${count}`);
  }

  const indexed = [];
  let lastTime = 0n;
  for await (const m of reader.readMessages({ validateCrcs: true })) {
    check(m.logTime >= lastTime, `${exp.path}: indexed messages not in log-time order`);
    lastTime = m.logTime;
    indexed.push(m);
    checkDecoded(exp.path, topicOf.get(m.channelId), m.logTime, t0, decoders.get(m.channelId).readMessage(m.data));
  }
  check(indexed.length === exp.messages, `${exp.path}: indexed read ${indexed.length} messages`);
  let topicOnly = 0;
  for await (const m of reader.readMessages({ topics: ["/detector/detections"] })) {
    check(topicOf.get(m.channelId) === "/detector/detections", `${exp.path}: topic filter`);
    topicOnly++;
  }
  check(topicOnly === exp.per_topic["/detector/detections"], `${exp.path}: topic filter count ${topicOnly}`);

  // Streaming reading, CRCs validated.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  const streamed = [];
  const kinds = new Map();
  let rec;
  while ((rec = stream.nextRecord())) {
    kinds.set(rec.type, (kinds.get(rec.type) ?? 0) + 1);
    if (rec.type === "Message") streamed.push(rec);
  }
  check(stream.done(), `${exp.path}: stream reader not done (incomplete file?)`);
  check(streamed.length === exp.messages, `${exp.path}: streamed ${streamed.length} messages`);
  for (const kind of ["Header", "Schema", "Channel", "Statistics", "ChunkIndex", "SummaryOffset", "DataEnd", "Footer"]) {
    check(kinds.has(kind), `${exp.path}: stream has no ${kind} record`);
  }
  check(kinds.get("MessageIndex") >= reader.chunkIndexes.length, `${exp.path}: MessageIndex records`);
  const key = (m) => `${m.channelId}/${m.sequence}/${m.logTime}`;
  const streamedKeys = new Set(streamed.map(key));
  check(indexed.every((m) => streamedKeys.has(key(m))), `${exp.path}: indexed and streamed messages differ`);
  console.log(`${exp.path}: ${indexed.length} messages, ${reader.chunkIndexes.length} chunks (${exp.compression || "none"}): checked`);
}

if (failures > 0) {
  console.error(`${failures} check(s) failed`);
  process.exit(1);
}
console.log("mcap_check: all files open, validate and decode in @mcap/core + rosmsg2-serialization");
