// The live re-simulation socket (docs/API.md `GET /api/live`). One request in
// flight at a time; edits made meanwhile collapse into the latest one (latest
// wins), sent as a merge patch against the configuration the server holds.
// A lost socket reconnects with backoff and re-sends the whole configuration.

import type { ApiErrorBody, CompactRun, LiveReply, LiveRequest, RunConfig } from './types';
import { buildMergePatch, clone, containsNull } from '../state/patch';
import { decodeBinaryResult, type BinaryResult } from './binary';

/** A server message as the client reads it: a result's columns decoded. */
type Reply = Exclude<LiveReply, { type: 'result' }> | BinaryResult;

export type LiveStatus = 'connecting' | 'open' | 'reconnecting' | 'closed';

export interface LiveEvents {
  result(run: CompactRun, info: { id: number; elapsedMs: number; roundTripMs: number; config: RunConfig }): void;
  error(err: ApiErrorBody, id: number): void;
  status(s: LiveStatus, detail: string): void;
  busy(inFlight: boolean): void;
}

/** Builds the next message for the socket: a patch when a base exists, else the whole config. */
export function nextMessage(
  id: number,
  base: RunConfig | null,
  next: RunConfig,
  maxPoints: number,
  baseMaxPoints: number | null = maxPoints,
): { msg: LiveRequest | null; kind: 'config' | 'patch' | 'none' } {
  // The server writes out every default of `controller` and `regular`, which
  // the client's base does not hold: a patch that changes their kind could
  // not remove the old kind's fields, so such a change sends the whole config.
  const kindChanged = (k: 'controller' | 'regular') => base !== null && (base[k]?.kind ?? null) !== (next[k]?.kind ?? null);
  if (base && !kindChanged('controller') && !kindChanged('regular')) {
    const samePoints = baseMaxPoints === maxPoints;
    const patch = buildMergePatch(base, next) ?? (samePoints ? undefined : {});
    if (patch === undefined) return { msg: null, kind: 'none' };
    if (!containsNull(next) && typeof patch === 'object' && patch !== null && !Array.isArray(patch)) {
      // The server takes max_points on patches too; sent only when it changes.
      const msg: LiveRequest = { v: 1, type: 'patch', id, patch, ...(samePoints ? {} : { max_points: maxPoints }) };
      return { msg, kind: 'patch' };
    }
  }
  // Results as binary frames (typed-array columns, no number text to parse);
  // the format sticks to the connection, and every connection starts with a config.
  return {
    // The editor's sections are JSON objects (api/types.ts): the wire type's are typed.
    msg: { v: 1, type: 'config', id, config: next as unknown as Extract<LiveRequest, { type: 'config' }>['config'], max_points: maxPoints, format: 'binary' },
    kind: 'config',
  };
}

export class LiveClient {
  private ws: WebSocket | null = null;
  private url: string;
  private ev: LiveEvents;
  private nextId = 1;
  /** The configuration the server holds (after its last answered request). */
  private base: RunConfig | null = null;
  private inFlight: { id: number; config: RunConfig; sentAt: number; prevBase: RunConfig | null } | null = null;
  private pending: RunConfig | null = null;
  private pendingPoints = 0;
  /** max_points the server holds for this connection. */
  private basePoints: number | null = null;
  /** Results received since the start (cumulative). */
  received = 0;
  private retry = 0;
  private retryTimer: number | undefined;
  private lastSend = -Infinity;
  private sendTimer: number | undefined;
  private stopped = false;
  /** Never more than this many messages a second (the server allows 60). */
  readonly maxRate = 50;
  readonly maxPoints: number;
  /** Results received (for the updates/s readout). */
  results: number[] = [];

  constructor(url: string, ev: LiveEvents, maxPoints = 2000) {
    this.url = url;
    this.ev = ev;
    this.maxPoints = maxPoints;
    this.connect();
  }

  /** Asks for a run of `config` (replaces any edit not yet sent); `maxPoints` defaults to the client's. */
  request(config: RunConfig, maxPoints = this.maxPoints): void {
    this.pending = clone(config);
    this.pendingPoints = maxPoints;
    this.pump();
  }

  /** Forces the next request to carry the whole configuration. */
  resync(): void {
    this.base = null;
  }

  close(): void {
    this.stopped = true;
    window.clearTimeout(this.retryTimer);
    window.clearTimeout(this.sendTimer);
    this.ws?.close();
    this.ev.status('closed', 'closed');
  }

  /** Results per second over the last second. */
  rate(now = performance.now()): number {
    this.results = this.results.filter((t) => now - t < 1000);
    return this.results.length;
  }

  private connect(): void {
    if (this.stopped) return;
    this.ev.status(this.retry === 0 ? 'connecting' : 'reconnecting', this.retry === 0 ? 'connecting…' : `reconnecting (try ${this.retry})…`);
    let ws: WebSocket;
    try {
      ws = new WebSocket(this.url);
    } catch {
      this.scheduleReconnect();
      return;
    }
    this.ws = ws;
    ws.binaryType = 'arraybuffer';
    ws.onopen = () => {
      this.retry = 0;
      this.base = null;
      this.basePoints = null;
      this.ev.status('open', 'live');
      // Whatever was in flight on the old socket is lost: ask again.
      if (this.inFlight && !this.pending) this.pending = this.inFlight.config;
      this.inFlight = null;
      this.ev.busy(false);
      this.pump();
    };
    ws.onmessage = (e: MessageEvent<string | ArrayBuffer>) => this.onMessage(e.data);
    ws.onclose = () => {
      if (this.ws !== ws) return;
      this.ws = null;
      if (this.inFlight) {
        this.pending ??= this.inFlight.config;
        this.inFlight = null;
        this.ev.busy(false);
      }
      this.scheduleReconnect();
    };
    ws.onerror = () => {
      /* onclose follows and reconnects */
    };
  }

  private scheduleReconnect(): void {
    if (this.stopped) return;
    this.retry += 1;
    const delay = Math.min(5000, 250 * 2 ** Math.min(this.retry - 1, 5));
    this.ev.status('reconnecting', `connection lost; reconnecting in ${(delay / 1000).toFixed(1)} s (try ${this.retry})`);
    this.retryTimer = window.setTimeout(() => this.connect(), delay);
  }

  private pump(): void {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN || this.inFlight || !this.pending) return;
    const wait = this.lastSend + 1000 / this.maxRate - performance.now();
    if (wait > 0) {
      window.clearTimeout(this.sendTimer);
      this.sendTimer = window.setTimeout(() => this.pump(), wait);
      return;
    }
    const config = this.pending;
    const points = this.pendingPoints || this.maxPoints;
    this.pending = null;
    const id = this.nextId++;
    const { msg, kind } = nextMessage(id, this.base, config, points, this.base ? this.basePoints : null);
    if (kind === 'none' || !msg) return;
    this.inFlight = { id, config, sentAt: performance.now(), prevBase: this.base };
    this.lastSend = performance.now();
    // Assume the server takes it; on error we fall back to the previous base.
    this.base = config;
    this.basePoints = points;
    this.ev.busy(true);
    this.ws.send(JSON.stringify(msg));
  }

  private onMessage(data: string | ArrayBuffer): void {
    let m: Reply;
    try {
      // A text frame's columns are number arrays, already the decoded form.
      m = typeof data === 'string' ? (JSON.parse(data) as Reply) : decodeBinaryResult(data);
    } catch {
      return;
    }
    const f = this.inFlight;
    if (!f || m.id !== f.id) return;
    this.inFlight = null;
    this.ev.busy(false);
    if (m.type === 'result') {
      const now = performance.now();
      this.results.push(now);
      this.received += 1;
      // Send the edit made meanwhile first, so the server simulates it while
      // this result is drawn.
      this.pump();
      this.ev.result(m.run, { id: f.id, elapsedMs: m.elapsed_ms, roundTripMs: now - f.sentAt, config: f.config });
      return;
    } else if (m.type === 'error') {
      // The server kept the configuration it had before the bad request.
      this.base = f.prevBase;
      this.ev.error(m.error, f.id);
    } else if (m.type === 'superseded') {
      this.base = null;
    }
    this.pump();
  }
}
