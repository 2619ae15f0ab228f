// LiveClient against a fake WebSocket: latest wins, one request in flight,
// patches against the server's config, rollback after an error, reconnect.
import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { LiveClient, type LiveStatus } from '../src/api/live';
import type { CompactRun, RunConfig } from '../src/api/types';

class FakeWS {
  static OPEN = 1;
  static all: FakeWS[] = [];
  readyState = 0;
  sent: Record<string, unknown>[] = [];
  onopen: (() => void) | null = null;
  onclose: (() => void) | null = null;
  onerror: (() => void) | null = null;
  onmessage: ((e: { data: string }) => void) | null = null;
  constructor(public url: string) {
    FakeWS.all.push(this);
  }
  send(s: string) {
    this.sent.push(JSON.parse(s) as Record<string, unknown>);
  }
  close() {
    this.readyState = 3;
    this.onclose?.();
  }
  open() {
    this.readyState = 1;
    this.onopen?.();
  }
  reply(m: Record<string, unknown>) {
    this.onmessage?.({ data: JSON.stringify({ v: 1, ...m }) });
  }
}

const cfg = (seed: number): RunConfig => ({
  schema_version: 2,
  vehicle: 'crazyflie2',
  seed,
  maneuver: { name: 'f', segments: [{ axis: [1, 0, 0], theta_g_rad: [2, 2, 2], omega_max_rad_s: 20 }] },
});
const run = { metrics: {}, columns: {}, phases: [] } as unknown as CompactRun;

describe('LiveClient', () => {
  let statuses: LiveStatus[];
  let results: number[];
  let errors: number[];
  let client: LiveClient;
  beforeEach(() => {
    vi.useFakeTimers();
    FakeWS.all = [];
    (globalThis as unknown as { WebSocket: unknown }).WebSocket = FakeWS;
    (globalThis as unknown as { window: unknown }).window = globalThis;
    statuses = [];
    results = [];
    errors = [];
    client = new LiveClient('ws://x/api/live', {
      result: (_r, info) => results.push(info.config.seed ?? -1),
      error: (_e, id) => errors.push(id),
      status: (s) => statuses.push(s),
      busy: () => {},
    });
  });
  afterEach(() => {
    client.close();
    vi.useRealTimers();
  });

  it('sends the config first, keeps one request in flight and only the latest edit', () => {
    const ws = FakeWS.all[0]!;
    client.request(cfg(1));
    ws.open();
    expect(ws.sent).toHaveLength(1);
    expect(ws.sent[0]).toMatchObject({ type: 'config', id: 1 });
    client.request(cfg(2));
    client.request(cfg(3));
    client.request(cfg(4));
    expect(ws.sent).toHaveLength(1);
    ws.reply({ type: 'result', id: 1, run, elapsed_ms: 2 });
    vi.advanceTimersByTime(50);
    expect(ws.sent).toHaveLength(2);
    expect(ws.sent[1]).toEqual({ v: 1, type: 'patch', id: 2, patch: { seed: 4 } });
    ws.reply({ type: 'result', id: 2, run });
    expect(results).toEqual([1, 4]);
    expect(statuses).toContain('open');
  });

  it('rolls the patch base back after an error', () => {
    const ws = FakeWS.all[0]!;
    ws.open();
    client.request(cfg(1));
    ws.reply({ type: 'result', id: 1, run });
    vi.advanceTimersByTime(50);
    client.request(cfg(-5));
    ws.reply({ type: 'error', id: 2, error: { status: 422, code: 'invalid_field', message: 'seed', field: 'seed' } });
    expect(errors).toEqual([2]);
    vi.advanceTimersByTime(50);
    client.request(cfg(7));
    vi.advanceTimersByTime(50);
    // Patch against seed 1 (what the server kept), not against the refused -5.
    expect(ws.sent.at(-1)).toEqual({ v: 1, type: 'patch', id: 3, patch: { seed: 7 } });
  });

  it('ignores answers to other ids and stays under the rate limit', () => {
    const ws = FakeWS.all[0]!;
    ws.open();
    client.request(cfg(1));
    ws.reply({ type: 'result', id: 99, run });
    expect(results).toEqual([]);
    ws.reply({ type: 'result', id: 1, run });
    client.request(cfg(2));
    expect(ws.sent).toHaveLength(1); // within 1/50 s of the last send
    vi.advanceTimersByTime(25);
    expect(ws.sent).toHaveLength(2);
  });

  it('asks again at full resolution after a drag, with an empty patch', () => {
    const ws = FakeWS.all[0]!;
    ws.open();
    client.request(cfg(1), 600);
    expect(ws.sent[0]).toMatchObject({ type: 'config', max_points: 600 });
    ws.reply({ type: 'result', id: 1, run });
    vi.advanceTimersByTime(50);
    client.request(cfg(1), 2000);
    expect(ws.sent[1]).toEqual({ v: 1, type: 'patch', id: 2, patch: {}, max_points: 2000 });
    ws.reply({ type: 'result', id: 2, run });
    vi.advanceTimersByTime(50);
    client.request(cfg(1), 2000);
    expect(ws.sent).toHaveLength(2);
    expect(client.received).toBe(2);
  });

  it('reconnects after a lost socket, says so, and re-sends the whole config', () => {
    const ws = FakeWS.all[0]!;
    ws.open();
    client.request(cfg(1));
    ws.reply({ type: 'result', id: 1, run });
    vi.advanceTimersByTime(50);
    client.request(cfg(2));
    ws.close();
    expect(statuses.at(-1)).toBe('reconnecting');
    vi.advanceTimersByTime(300);
    const ws2 = FakeWS.all[1]!;
    expect(ws2).toBeDefined();
    ws2.open();
    expect(ws2.sent[0]).toMatchObject({ type: 'config', config: { seed: 2 } });
    expect(statuses.at(-1)).toBe('open');
  });
});
