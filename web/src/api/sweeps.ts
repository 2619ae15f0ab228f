// Client of /api/sweeps (docs/API.md): create, status, cancel, points, and
// the progress WebSocket. Failures are ApiErrors with the server's body.

import { ApiError, toApiError } from './http';
import type { ApiErrorBody, RunConfig } from './types';
import type { components } from './generated/openapi';
import { parseEvent, type SweepEvent, type SweepJob, type SweepPoints } from '../state/sweep';

type Schemas = components['schemas'];

export type GridInfo = Schemas['GridInfo'];
/** POST /api/sweeps's body; a named maneuver or the editor's `RunConfig` (see api/types.ts). */
export type SweepRequest = Omit<Schemas['SweepRequest'], 'maneuver'> & { maneuver?: string | RunConfig | null };

async function req<T>(method: string, path: string, body?: unknown): Promise<T> {
  let res: Response;
  try {
    res = await fetch(path, {
      method,
      headers: body === undefined ? {} : { 'content-type': 'application/json' },
      body: body === undefined ? null : JSON.stringify(body),
    });
  } catch (e) {
    throw toApiError(e);
  }
  const text = await res.text();
  let parsed: unknown;
  try {
    parsed = text ? JSON.parse(text) : undefined;
  } catch {
    parsed = undefined;
  }
  if (!res.ok) {
    const err = (parsed as { error?: ApiErrorBody } | undefined)?.error;
    throw new ApiError(err ?? { status: res.status, code: 'http', message: `${res.status} ${res.statusText}` });
  }
  return parsed as T;
}

export const sweepsApi = {
  grids: () => req<GridInfo[]>('GET', '/api/sweeps/grids'),
  create: (r: SweepRequest) => req<SweepJob>('POST', '/api/sweeps', r),
  get: (id: string) => req<SweepJob>('GET', `/api/sweeps/${encodeURIComponent(id)}`),
  cancel: (id: string) => req<SweepJob>('DELETE', `/api/sweeps/${encodeURIComponent(id)}`),
  points: (id: string, maxPoints = 4000) =>
    req<SweepPoints>('GET', `/api/sweeps/${encodeURIComponent(id)}/points?max_points=${maxPoints}`),
  csvUrl: (id: string) => `/api/sweeps/${encodeURIComponent(id)}/results.csv`,
  parquetUrl: (id: string) => `/api/sweeps/${encodeURIComponent(id)}/results.parquet`,
};

/** Follows a job's events until it ends (or `close()`); calls `onEvent` for each, `onEnd` once. */
export function followSweep(id: string, onEvent: (e: SweepEvent) => void, onEnd: (reason: string) => void): { close: () => void } {
  const proto = location.protocol === 'https:' ? 'wss:' : 'ws:';
  const ws = new WebSocket(`${proto}//${location.host}/api/sweeps/${encodeURIComponent(id)}/events`);
  let ended = false;
  const end = (r: string) => {
    if (!ended) {
      ended = true;
      onEnd(r);
    }
  };
  ws.addEventListener('message', (m) => {
    const ev = typeof m.data === 'string' ? parseEvent(m.data) : null;
    if (ev) onEvent(ev);
  });
  ws.addEventListener('close', (c) => end(c.reason || `closed (${c.code})`));
  ws.addEventListener('error', () => end('connection error'));
  return {
    close: () => {
      ended = true;
      ws.close();
    },
  };
}
