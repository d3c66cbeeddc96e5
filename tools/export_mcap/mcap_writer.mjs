// The MCAP back end of tt_export_mcap (docs/viewer.md): reads the rally's
// messages as JSON lines on stdin and writes them with @mcap/core, the
// maintained MCAP library: tt.v1 messages encoded by protobufjs with the
// FileDescriptorSet of proto/ (protoc --descriptor_set_out
// --include_imports) as their schema, Foxglove's scene schemas as JSON with
// @foxglove/schemas' JSON Schemas.
//
//   node mcap_writer.mjs --out FILE --descriptors tt_v1.desc --proto-dir proto
//                        --node-modules DIR < messages.jsonl
//
// stdin: one line {"channels": [{"topic", "schema", "encoding"}...]}, then
// one line per message {"c": channel index, "t": "log time ns", "m": {...}}
// in log-time order.
import fs from 'node:fs';
import {createRequire} from 'node:module';
import path from 'node:path';
import readline from 'node:readline';

function args() {
  const out = {};
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i += 2) {
    if (!argv[i].startsWith('--') || argv[i + 1] === undefined) throw new Error(`bad argument '${argv[i]}'`);
    out[argv[i].slice(2)] = argv[i + 1];
  }
  for (const key of ['out', 'descriptors', 'proto-dir', 'node-modules']) {
    if (!out[key]) throw new Error(`--${key} is required`);
  }
  return out;
}

// A field name the .proto does not have would be dropped silently by
// fromObject: refuse it instead.
function checkFields(type, object, where) {
  for (const [key, value] of Object.entries(object)) {
    const field = type.fields[key];
    if (!field) throw new Error(`${where}: ${type.fullName} has no field '${key}'`);
    if (field.resolvedType && field.resolvedType.fields && value && typeof value === 'object') {
      checkFields(field.resolvedType, value, `${where}.${key}`);
    }
  }
}

class FileWritable {
  constructor(file) {
    this.fd = fs.openSync(file, 'w');
    this.offset = 0n;
  }
  async write(buffer) {
    fs.writeSync(this.fd, buffer);
    this.offset += BigInt(buffer.byteLength);
  }
  position() { return this.offset; }
  close() { fs.closeSync(this.fd); }
}

async function main() {
  const a = args();
  const require = createRequire(path.join(path.resolve(a['node-modules']), 'noop.js'));
  const {McapWriter} = require('@mcap/core');
  const protobuf = require('protobufjs');
  const jsonSchemas = require('@foxglove/schemas/jsonschema');

  const root = new protobuf.Root();
  root.resolvePath = (origin, target) => path.join(a['proto-dir'], target);
  root.loadSync(['tt/v1/link.proto', 'tt/v1/rally_log.proto'], {keepCase: true});
  root.resolveAll();
  const descriptors = fs.readFileSync(a.descriptors);

  const temporary = `${a.out}.tmp`;
  const file = new FileWritable(temporary);
  const writer = new McapWriter({writable: file});
  await writer.start({profile: '', library: 'tt_export_mcap (@mcap/core)'});

  const lines = readline.createInterface({input: process.stdin, crlfDelay: Infinity});
  let channels = null;
  let count = 0;
  const sequence = [];
  for await (const line of lines) {
    if (line.length === 0) continue;
    const record = JSON.parse(line);
    if (channels === null) {
      if (!Array.isArray(record.channels)) throw new Error('the first line must list the channels');
      channels = [];
      for (const c of record.channels) {
        let schema;
        if (c.encoding === 'protobuf') {
          const type = root.lookupType(c.schema);
          schema = {name: c.schema, encoding: 'protobuf', data: descriptors};
          channels.push({type, encode: (m, where) => {
            checkFields(type, m, where);
            return type.encode(type.fromObject(m)).finish();
          }});
        } else if (c.encoding === 'json') {
          const short = c.schema.replace(/^foxglove\./, '');
          const json = jsonSchemas[short];
          if (!json) throw new Error(`@foxglove/schemas has no JSON Schema ${c.schema}`);
          schema = {name: c.schema, encoding: 'jsonschema', data: new TextEncoder().encode(JSON.stringify(json))};
          const encoder = new TextEncoder();
          channels.push({encode: (m) => encoder.encode(JSON.stringify(m))});
        } else {
          throw new Error(`channel ${c.topic}: unknown encoding '${c.encoding}'`);
        }
        const schemaId = await writer.registerSchema(schema);
        channels[channels.length - 1].id = await writer.registerChannel({
          topic: c.topic, messageEncoding: c.encoding, schemaId, metadata: new Map(),
        });
        sequence.push(0);
      }
      continue;
    }
    const channel = channels[record.c];
    if (!channel) throw new Error(`message ${count + 1}: no channel ${record.c}`);
    const time = BigInt(record.t);
    await writer.addMessage({
      channelId: channel.id, sequence: ++sequence[record.c], logTime: time, publishTime: time,
      data: channel.encode(record.m, `message ${count + 1}`),
    });
    ++count;
  }
  if (channels === null) throw new Error('no input (expected the channel list and the messages)');
  await writer.end();
  file.close();
  fs.renameSync(temporary, a.out);
  process.stderr.write(`mcap_writer: ${count} messages on ${channels.length} channels to ${a.out}\n`);
}

main().catch((e) => {
  process.stderr.write(`mcap_writer: ${e.message}\n`);
  process.exit(1);
});
