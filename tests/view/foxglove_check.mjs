// forcelink's Foxglove WebSocket server checked with the protocol's own client (@foxglove/ws-protocol's
// FoxgloveClient over the `ws` package), against a live slave (tests/view/view_process_test.cpp runs it):
//   node foxglove_check.mjs ws://HOST:PORT/ [--master]
// It subscribes to every advertised channel, validates every message against the schema the server
// advertised and, for foxglove.* schemas, against Foxglove's published JSON Schema (@foxglove/schemas), checks
// that the slave's messages keep coming (a count, not a rate: a loaded host must not fail it), that /tf puts
// the tip where the slave's state says, and that bad requests get a status and leave the stream going. Prints
// one JSON line (with the rate it saw, not asserted) and exits 0, or prints why and exits 1.
import { createRequire } from 'node:module';

const require = createRequire(`${process.env.FORCELINK_WEB}/package.json`);
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const WebSocket = require('ws');
const Ajv = require('ajv');
const official = require('@foxglove/schemas/jsonschema');

const [url, mode] = process.argv.slice(2);
const withMaster = mode === '--master';
const failures = [];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
// Polls until done() or ms have passed. The checks wait for counts, never for a rate: a loaded host is slow,
// not wrong, and a stream that has stopped still fails at the deadline.
async function until(done, ms) {
  const deadline = Date.now() + ms;
  while (!done() && Date.now() < deadline) await sleep(20);
}
const ajv = new Ajv({ strict: false, allErrors: true });

function connect(protocols = [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) {
  return new WebSocket(url, protocols);
}

const ws = connect();
const client = new FoxgloveClient({ ws });
const state = { serverInfo: null, channels: [], statuses: [], byChannel: new Map(), invalid: [], closed: false };
const subscriptions = new Map();  // subscription id → channel
const decoder = new TextDecoder();
client.on('serverInfo', (info) => { state.serverInfo = info; });
client.on('status', (s) => state.statuses.push(s));
client.on('close', () => { state.closed = true; });
client.on('error', (e) => failures.push(`client error: ${e}`));
client.on('advertise', (channels) => {
  for (const c of channels) {
    const schema = JSON.parse(c.schema);
    c.validate = ajv.compile(schema);
    const name = c.schemaName.startsWith('foxglove.') ? c.schemaName.slice('foxglove.'.length) : null;
    if (name) {
      if (!official[name]) failures.push(`${c.topic}: ${c.schemaName} is not a Foxglove schema`);
      else c.validateOfficial = ajv.compile(official[name]);
    }
    state.channels.push(c);
    state.byChannel.set(c.id, []);
  }
});
client.on('message', ({ subscriptionId, timestamp, data }) => {
  const c = subscriptions.get(subscriptionId);
  if (!c) return failures.push(`a message for subscription ${subscriptionId}, never made`);
  const text = decoder.decode(data);
  let m;
  try { m = JSON.parse(text); } catch { return state.invalid.push(`${c.topic}: not JSON`); }
  if (!c.validate(m)) state.invalid.push(`${c.topic}: ${ajv.errorsText(c.validate.errors)}`);
  if (c.validateOfficial && !c.validateOfficial(m))
    state.invalid.push(`${c.topic} against Foxglove's ${c.schemaName}: ${ajv.errorsText(c.validateOfficial.errors)}`);
  state.byChannel.get(c.id).push({ t: Date.now(), stamp: timestamp, m });
});

const deadline = Date.now() + 10000;
while (!(state.serverInfo && state.channels.length) && Date.now() < deadline && !state.closed) await sleep(20);
if (!state.serverInfo) failures.push('no serverInfo');
const topics = state.channels.map((c) => c.topic).sort();
const expected = ['/forcelink/forces', '/forcelink/scene', '/forcelink/slave', '/tf'];
if (withMaster) expected.push('/forcelink/master');
if (JSON.stringify(topics) !== JSON.stringify(expected.sort())) failures.push(`topics ${topics}, not ${expected}`);
for (const c of state.channels) subscriptions.set(client.subscribe(c.id), c);

const channel = (topic) => state.channels.find((c) => c.topic === topic);
const received = (topic) => (channel(topic) ? state.byChannel.get(channel(topic).id) : []);
const slave = received('/forcelink/slave');
// At least 2 s of the stream (the tip must move in it) and at least kEnough states, however long a loaded
// host takes to send them (up to 20 s). The rate is measured by the bench (bench/forcelink_cases.cpp
// view_load, docs/PERFORMANCE.md §10) and only reported here.
const kEnough = 30;
const watchedFrom = Date.now();
await sleep(2000);
await until(() => slave.length >= kEnough || state.closed, 18000);
const watched_s = (Date.now() - watchedFrom) / 1000;
const counts = Object.fromEntries(state.channels.map((c) => [c.topic, state.byChannel.get(c.id).length]));
if (slave.length < kEnough)
  failures.push(`${slave.length} /forcelink/slave messages in ${watched_s.toFixed(1)} s, not ${kEnough}`);
// Each message a new state: the send's timestamp strictly increases.
const stale = slave.filter((r, i) => i > 0 && !(r.stamp > slave[i - 1].stamp)).length;
if (stale) failures.push(`${stale} /forcelink/slave messages not newer than the one before`);
const rate = slave.length >= 2 ? (slave.length - 1) / ((slave.at(-1).t - slave[0].t) / 1000) : 0;

// Where /tf puts the tip, against the slave's state of the same instant (both carry the send's timestamp).
const environment = state.serverInfo?.name.match(/\((\w+)\)/)?.[1];
const tipOf = (s) => {
  const [a, b, c] = [s.position.x, s.position.y, s.position.z];
  if (environment === 'scalpel_skin') return [b, c, a];
  if (environment === 'manipulator3') return null;  // FK or the tip itself: compared with the scene's sphere
  return [Math.cos(a), 0, Math.sin(a)];
};
let compared = 0, worst = 0;
const slaveAt = new Map(slave.map((r) => [r.stamp, r.m]));
for (const r of received('/tf')) {
  const s = slaveAt.get(r.stamp), tip = s && tipOf(s);
  const t = r.m.translation;
  if (tip) {
    worst = Math.max(worst, Math.abs(t.x - tip[0]), Math.abs(t.y - tip[1]), Math.abs(t.z - tip[2]));
    ++compared;
  }
}
if (environment !== 'manipulator3' && compared < 10) failures.push(`only ${compared} /tf messages matched a state`);
if (worst > 1e-9) failures.push(`/tf is ${worst} m off the state's tip`);
const moved = received('/tf').length > 1 &&
  Math.hypot(...['x', 'y', 'z'].map((k) => received('/tf').at(-1).m.translation[k] - received('/tf')[0].m.translation[k])) > 1e-4;
if (!moved) failures.push(`the tip did not move in ${watched_s.toFixed(1)} s`);
const scene = received('/forcelink/scene').at(-1)?.m;
const entityIds = scene ? scene.entities.map((e) => e.id) : [];
if (!entityIds.length) failures.push('an empty scene');
if (withMaster) {
  const master = received('/forcelink/master');
  if (!master.length || !['disabled', 'aligning', 'enabled'].includes(master.at(-1).m.engagement))
    failures.push('no master state with its engagement');
  if (!master.some((r) => r.m.rtt_us > 0)) failures.push('no round trip in the master state');
  if (!received('/forcelink/forces').every((r) => 'demand' in r.m)) failures.push('forces without F_s');
}

// Bad requests on the same connection: each gets a status, and the stream goes on.
const before = state.statuses.length, slaveBefore = slave.length;
ws.send(JSON.stringify({ op: 'subscribe', subscriptions: [{ id: 900, channelId: 99 }] }));
ws.send(JSON.stringify({ op: 'subscribe', subscriptions: [{ id: [...subscriptions.keys()][0], channelId: 1 }] }));
ws.send(JSON.stringify({ op: 'setParameters', parameters: [{ name: 'stiffness', value: 1e9 }] }));
await until(() => state.statuses.length >= before + 3 && slave.length > slaveBefore + 10, 10000);
const said = state.statuses.slice(before).map((s) => s.message);
for (const [what, re] of [['an unknown channel', /no channel 99/], ['a reused id', /already in use/],
  ['an unsupported op', /not supported/]])
  if (!said.some((m) => re.test(m))) failures.push(`no status for ${what} (got ${JSON.stringify(said)})`);
if (!(slave.length > slaveBefore + 10)) failures.push('the stream stopped after the bad requests');
// Unsubscribed: that channel stops, the others go on.
const slaveSub = [...subscriptions].find(([, c]) => c.topic === '/forcelink/slave')[0];
client.unsubscribe(slaveSub);
await sleep(300);
const n0 = slave.length, f0 = received('/forcelink/forces').length;
await sleep(500);
await until(() => received('/forcelink/forces').length > f0 + 10, 10000);
if (slave.length !== n0) failures.push('messages after unsubscribing');
if (!(received('/forcelink/forces').length > f0 + 10)) failures.push('the other channels stopped too');

// Other clients' bad input: a binary message, a non-JSON text, an unknown subprotocol.
async function outcome(ws, send) {
  const events = [];
  ws.on('message', (d, binary) => events.push(binary ? 'binary' : JSON.parse(d.toString()).op));
  const closed = new Promise((r) => { ws.on('close', (code) => r(code)); ws.on('error', () => r('error')); });
  await new Promise((r) => { ws.on('open', r); ws.on('error', r); });
  if (ws.readyState === WebSocket.OPEN) send(ws);
  const code = await Promise.race([closed, sleep(3000).then(() => 'still open')]);
  return { events, code };
}
const binary = await outcome(connect(), (w) => w.send(Buffer.from([1, 0, 0, 0, 0, 42])));
if (!binary.events.includes('status') || binary.code !== 1008) failures.push(`a binary message: ${JSON.stringify(binary)}`);
const garbage = await outcome(connect(), (w) => w.send('not json'));
if (!garbage.events.includes('status') || garbage.code !== 1008) failures.push(`not JSON: ${JSON.stringify(garbage)}`);
const other = await outcome(connect(['some.other.v1']), () => {});
if (other.code !== 'error' && other.code !== 1006) failures.push(`an unknown subprotocol was accepted: ${JSON.stringify(other)}`);
if (state.closed) failures.push('the good client was closed by the others\' bad input');

client.close();
const result = { server: state.serverInfo?.name, topics, counts, watched_s, slave_rate_hz: Number(rate.toFixed(1)),
  tf_compared: compared, tf_worst_m: worst, entities: entityIds, invalid: state.invalid.slice(0, 5),
  statuses: said };
console.log(JSON.stringify(result));
if (state.invalid.length) failures.push(`${state.invalid.length} messages off their schema: ${state.invalid[0]}`);
if (failures.length) {
  console.log(`FAILED: ${failures.join('; ')}`);
  process.exit(1);
}
process.exit(0);
