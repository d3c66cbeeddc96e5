// tt_export_mcap (issue 14): the recorded rally (tests/viewer/data/rally)
// as one MCAP file, read back with the MCAP library (@mcap/core): the
// channels and their schemas (tt.v1 from the FileDescriptorSet in the file,
// decoded with protobufjs; Foxglove's as JSON Schema), message counts against
// the logs' rows, values against the CSV, the arm's racket frame against the
// robot's plan, and time order in the file. Missing and torn inputs give
// errors naming the file.
import assert from 'node:assert/strict';
import {spawnSync} from 'node:child_process';
import fs from 'node:fs';
import {createRequire} from 'node:module';
import os from 'node:os';
import path from 'node:path';
import {after, before, test} from 'node:test';

const env = (name) => {
  const v = process.env[name];
  if (!v) throw new Error(`${name} is not set (tests/export_mcap/CMakeLists.txt sets it)`);
  return v;
};
const exporter = env('TT_EXPORT_MCAP');
const fixture = env('TT_RALLY_FIXTURE');
const configDir = env('TT_CONFIG_DIR');
const require = createRequire(path.join(path.resolve(env('TT_MCAP_NODE_MODULES')), 'noop.js'));
const {McapIndexedReader, McapStreamReader} = require('@mcap/core');
const protobuf = require('protobufjs');
require('protobufjs/ext/descriptor');

const work = fs.mkdtempSync(path.join(os.tmpdir(), 'tt-mcap-test-'));
const file = path.join(work, 'rally.mcap');
const exportRally = (dir, out) => spawnSync(exporter, [
  '--rally', dir, '--config', path.join(configDir, 'world.yaml'), '--out', out,
], {encoding: 'utf8'});

function csv(name) {
  const lines = fs.readFileSync(path.join(fixture, name), 'utf8').split('\n').filter((l) => l);
  const header = lines[0].split(',');
  return lines.slice(1).map((l) => Object.fromEntries(l.split(',').map((v, i) => [header[i], v])));
}

let reader;
const messages = {};  // topic -> [{logTime, data}]
let streamOrder = [];
before(async () => {
  const run = exportRally(fixture, file);
  assert.equal(run.status, 0, `tt_export_mcap failed:\n${run.stderr}`);
  const bytes = fs.readFileSync(file);
  reader = await McapIndexedReader.Initialize({readable: {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => bytes.subarray(Number(offset), Number(offset + length)),
  }});
  for (const ch of reader.channelsById.values()) messages[ch.topic] = [];
  for await (const m of reader.readMessages()) {
    messages[reader.channelsById.get(m.channelId).topic].push(m);
  }
  // The file's own order, record by record.
  const stream = new McapStreamReader();
  stream.append(bytes);
  for (let r; (r = stream.nextRecord());) if (r.type === 'Message') streamOrder.push(r.logTime);
});
after(() => fs.rmSync(work, {recursive: true, force: true}));

const expected = {
  '/tt/observations': ['tt.v1.TrackEntry', 'protobuf'],
  '/tt/predictions': ['tt.v1.StrokePrediction', 'protobuf'],
  '/tt/plans': ['tt.v1.PlannedStroke', 'protobuf'],
  '/tt/pipeline_state': ['tt.v1.PipelineState', 'protobuf'],
  '/tt/joint_states': ['tt.v1.JointState', 'protobuf'],
  '/tf': ['foxglove.FrameTransforms', 'json'],
  '/scene': ['foxglove.SceneUpdate', 'json'],
};

const types = {};
function decode(topic, m) {
  const ch = [...reader.channelsById.values()].find((c) => c.topic === topic);
  const schema = reader.schemasById.get(ch.schemaId);
  if (schema.encoding === 'jsonschema') return JSON.parse(new TextDecoder().decode(m.data));
  if (!types[topic]) {
    const set = protobuf.descriptor.FileDescriptorSet.decode(schema.data);
    types[topic] = protobuf.Root.fromDescriptor(set).lookupType(schema.name);
  }
  // protobufjs names the fields of a descriptor-built type in camelCase.
  return types[topic].toObject(types[topic].decode(m.data), {longs: String});
}

test('channels and schemas: tt.v1 as protobuf with its descriptors, Foxglove as JSON Schema', () => {
  const channels = [...reader.channelsById.values()];
  assert.deepEqual(channels.map((c) => c.topic).sort(), Object.keys(expected).sort());
  for (const c of channels) {
    const schema = reader.schemasById.get(c.schemaId);
    const [name, encoding] = expected[c.topic];
    assert.equal(schema.name, name);
    assert.equal(c.messageEncoding, encoding);
    assert.equal(schema.encoding, encoding === 'json' ? 'jsonschema' : 'protobuf');
    if (encoding === 'json') assert.equal(JSON.parse(new TextDecoder().decode(schema.data)).title, name);
  }
});

test('message counts follow the logs', () => {
  const ball = csv('ball_log.csv');
  const feedback = csv('feedback.csv');
  assert.equal(messages['/tt/observations'].length, ball.filter((r) => r.kind === 'obs' && r.x !== '').length);
  assert.equal(messages['/tt/predictions'].length, ball.filter((r) => r.kind === 'obs' && r.prediction !== '').length);
  assert.equal(messages['/tt/plans'].length, ball.filter((r) => r.kind === 'plan').length);
  assert.equal(messages['/tt/pipeline_state'].length, ball.filter((r) => r.kind === 'state').length);
  assert.equal(messages['/tt/joint_states'].length, feedback.length);
  // One transform set and one racket per 10 ms of feedback.
  let next = null;
  let scenes = 0;
  for (const r of feedback) {
    const t = BigInt(r.t_ns);
    if (next !== null && t < next) continue;
    next = t + 10000000n;
    ++scenes;
  }
  assert.equal(messages['/tf'].length, scenes);
  const ids = messages['/scene'].map((m) => decode('/scene', m).entities.map((e) => e.id).join());
  assert.equal(ids.filter((id) => id === 'racket').length, scenes);
  assert.equal(ids.filter((id) => id === 'table').length, 1);
  assert.ok(ids.filter((id) => id === 'ball').length >= csv('serves.csv').length * 50, 'the ball every 10 ms');
});

test('values: joint states and observations are the logged ones', () => {
  const feedback = csv('feedback.csv');
  for (const k of [0, Math.floor(feedback.length / 2), feedback.length - 1]) {
    const js = decode('/tt/joint_states', messages['/tt/joint_states'][k]);
    assert.equal(js.timeNs, feedback[k].t_ns);
    assert.equal(messages['/tt/joint_states'][k].logTime, BigInt(feedback[k].t_ns));
    assert.deepEqual(js.positionRad, [1, 2, 3, 4, 5, 6, 7].map((i) => Number(feedback[k][`q${i}`])));
    assert.equal(js.name.length, 7);
  }
  const obs = csv('ball_log.csv').filter((r) => r.kind === 'obs' && r.x !== '');
  const first = decode('/tt/observations', messages['/tt/observations'][0]);
  assert.equal(first.captureTimeMotionNs, obs[0].t_ns);
  assert.deepEqual([first.observation.xM, first.observation.yM, first.observation.zM],
                   [Number(obs[0].x), Number(obs[0].y), Number(obs[0].z)]);
});

test('the racket frame from our FK is at the planned racket position at the strike time', () => {
  const plans = csv('ball_log.csv').filter((r) => r.kind === 'plan');
  const plan = plans[plans.length - 1];
  const strike = BigInt(plan.stroke_t_ns);
  let best = null;
  for (const m of messages['/tf']) {
    if (best === null || (m.logTime - strike) ** 2n < (best.logTime - strike) ** 2n) best = m;
  }
  const racket = decode('/tf', best).transforms.find((t) => t.child_frame_id === 'racket');
  const d = Math.hypot(racket.translation.x - Number(plan.x), racket.translation.y - Number(plan.y),
                       racket.translation.z - Number(plan.z));
  assert.ok(d < 0.05, `racket ${JSON.stringify(racket.translation)} is ${d} m from the plan`);
  assert.equal(decode('/tf', best).transforms.length, 9);  // DH frames 0..7 and the racket
});

test('messages are in log-time order in the file', () => {
  assert.ok(streamOrder.length > 0);
  for (let i = 1; i < streamOrder.length; ++i) assert.ok(streamOrder[i] >= streamOrder[i - 1], `record ${i}`);
  const total = Object.values(messages).reduce((n, list) => n + list.length, 0);
  assert.equal(streamOrder.length, total);
});

test('a missing log: the error names the file', () => {
  const dir = path.join(work, 'missing');
  fs.cpSync(fixture, dir, {recursive: true});
  fs.rmSync(path.join(dir, 'ball_log.csv'));
  const run = exportRally(dir, path.join(work, 'missing.mcap'));
  assert.notEqual(run.status, 0);
  assert.match(run.stderr + run.stdout, new RegExp(`${dir}/ball_log\\.csv is missing`));
  assert.equal(fs.existsSync(path.join(work, 'missing.mcap')), false);
});

test('a torn log: the error names the file', () => {
  const dir = path.join(work, 'torn');
  fs.cpSync(fixture, dir, {recursive: true});
  const text = fs.readFileSync(path.join(dir, 'feedback.csv'), 'utf8');
  let cut = Math.floor(text.length / 2);
  if (text[cut - 1] === '\n') cut -= 3;
  fs.writeFileSync(path.join(dir, 'feedback.csv'), text.slice(0, cut));
  const run = exportRally(dir, path.join(work, 'torn.mcap'));
  assert.notEqual(run.status, 0);
  assert.match(run.stderr + run.stdout, new RegExp(`${dir}/feedback\\.csv: the last line is cut off`));
});
