import { describe, expect, it } from 'vitest';
import { ConfigStore } from '../src/state/store';
import { applyMergePatch, buildMergePatch, containsNull, getPath, jsonEqual, parsePath, setPath } from '../src/state/patch';
import { diffConfigs, flatten, fmtNum, showValue } from '../src/state/diff';
import { parseRoute, permalink, routePath } from '../src/state/codec';
import { nextMessage } from '../src/api/live';
import type { Json, RunConfig } from '../src/api/types';

const base: RunConfig = {
  schema_version: 2,
  vehicle: 'crazyflie2',
  maneuver: { name: 'flip', segments: [{ axis: [1, 0, 0], theta_g_rad: [2, 2.28, 2], omega_max_rad_s: 25 }] },
  controller: { kind: 'linear', k_p: [0.003, 0.003, 0.005], k_i: [1e-5, 1e-5, 2e-5], lambda_per_s: 120 },
  flight: { start_altitude_m: 2 },
};

describe('merge patch (RFC 7386)', () => {
  it('is undefined for equal documents', () => {
    expect(buildMergePatch(base as unknown as Json, structuredClone(base) as unknown as Json)).toBeUndefined();
  });
  it('replaces arrays whole and nests objects', () => {
    const next = structuredClone(base);
    next.controller!.k_p = [0.004, 0.004, 0.005];
    const p = buildMergePatch(base, next);
    expect(p).toEqual({ controller: { k_p: [0.004, 0.004, 0.005] } });
  });
  it('deletes removed keys with null', () => {
    const next = structuredClone(base);
    delete next.flight;
    expect(buildMergePatch(base as unknown as Json, next as unknown as Json)).toEqual({ flight: null });
  });
  it('round-trips: apply(from, build(from, to)) == to', () => {
    const next = structuredClone(base);
    next.maneuver.segments.push({ axis: [0, 1, 0], theta_g_rad: [1, 0, 1], omega_max_rad_s: 10 });
    next.seed = 7;
    delete next.controller;
    const p = buildMergePatch(base, next)!;
    expect(jsonEqual(applyMergePatch(base as unknown as Json, p), next)).toBe(true);
  });
  it('applies the RFC 7386 appendix examples', () => {
    expect(applyMergePatch({ a: 'b' }, { a: 'c' })).toEqual({ a: 'c' });
    expect(applyMergePatch({ a: 'b' }, { b: 'c' })).toEqual({ a: 'b', b: 'c' });
    expect(applyMergePatch({ a: 'b' }, { a: null })).toEqual({});
    expect(applyMergePatch({ a: [{ b: 'c' }] }, { a: [1] })).toEqual({ a: [1] });
    expect(applyMergePatch({ a: { b: 'c' } }, { a: { b: 'd', c: null } })).toEqual({ a: { b: 'd' } });
    expect(applyMergePatch(['a', 'b'], ['c', 'd'])).toEqual(['c', 'd']);
  });
  it('detects nulls that a patch cannot carry', () => {
    expect(containsNull({ a: { b: null } })).toBe(true);
    expect(containsNull({ a: [null] })).toBe(false);
  });
});

describe('paths', () => {
  it('parses field syntax of server errors', () => {
    expect(parsePath('maneuver.segments[0].theta_g_rad[2]')).toEqual(['maneuver', 'segments', 0, 'theta_g_rad', 2]);
  });
  it('sets and gets without mutating', () => {
    const next = setPath(base, 'maneuver.segments[0].omega_max_rad_s', 30);
    expect(getPath(next, 'maneuver.segments[0].omega_max_rad_s')).toBe(30);
    expect(base.maneuver.segments[0]!.omega_max_rad_s).toBe(25);
  });
});

describe('live messages', () => {
  it('sends the whole config first, then patches', () => {
    const first = nextMessage(1, null, base, 2000);
    expect(first.kind).toBe('config');
    expect(first.msg).toMatchObject({ v: 1, type: 'config', id: 1, max_points: 2000 });
    const next = setPath(base, 'controller.lambda_per_s', 200);
    const second = nextMessage(2, base, next, 2000);
    expect(second.kind).toBe('patch');
    expect(second.msg).toEqual({ v: 1, type: 'patch', id: 2, patch: { controller: { lambda_per_s: 200 } } });
    expect(nextMessage(3, next, next, 2000).kind).toBe('none');
  });
});

describe('ConfigStore undo/redo', () => {
  it('undoes and redoes every edit', () => {
    const s = new ConfigStore(base);
    s.update((c) => (c.seed = 1));
    s.update((c) => (c.seed = 2));
    expect(s.config.seed).toBe(2);
    expect(s.undo()).toBe(true);
    expect(s.config.seed).toBe(1);
    expect(s.undo()).toBe(true);
    expect(s.config.seed).toBeUndefined();
    expect(s.undo()).toBe(false);
    expect(s.redo()).toBe(true);
    expect(s.config.seed).toBe(1);
  });
  it('coalesces one gesture into one step and clears redo on a new edit', () => {
    const s = new ConfigStore(base);
    for (let i = 1; i <= 10; i++) s.update((c) => (c.seed = i), { coalesce: 'seed' });
    s.endGesture();
    s.update((c) => (c.seed = 99), { coalesce: 'seed' });
    s.undo();
    expect(s.config.seed).toBe(10);
    s.undo();
    expect(s.config.seed).toBeUndefined();
    s.redo();
    s.update((c) => (c.title = 'x'));
    expect(s.canRedo).toBe(false);
  });
  it('ignores no-op edits and notifies listeners with the source', () => {
    const s = new ConfigStore(base);
    const seen: string[] = [];
    s.subscribe((_c, src) => seen.push(src));
    expect(s.set(structuredClone(base))).toBe(false);
    s.update((c) => (c.seed = 3));
    s.undo();
    s.redo();
    expect(seen).toEqual(['edit', 'undo', 'redo']);
  });
  it('keeps the store isolated from callers’ objects', () => {
    const cfg = structuredClone(base);
    const s = new ConfigStore(cfg);
    cfg.seed = 42;
    expect(s.config.seed).toBeUndefined();
  });
  it('bounds the history', () => {
    const s = new ConfigStore(base, 3);
    for (let i = 0; i < 10; i++) s.update((c) => (c.seed = i));
    let n = 0;
    while (s.undo()) n++;
    expect(n).toBe(3);
  });
});

describe('diff', () => {
  it('lists changed leaves with server field paths', () => {
    const next = setPath(setPath(base, 'maneuver.segments[0].omega_max_rad_s', 33), 'controller.k_p', [0.01, 0.01, 0.005]);
    const d = diffConfigs(base, next);
    expect(d.map((e) => e.path)).toEqual(['controller.k_p', 'maneuver.segments[0].omega_max_rad_s']);
    expect(d[1]).toMatchObject({ before: 25, after: 33 });
  });
  it('reports added and removed fields', () => {
    const next = structuredClone(base);
    delete next.flight;
    next.seed = 4;
    const d = diffConfigs(base, next);
    expect(d).toEqual([
      { path: 'flight.start_altitude_m', before: 2, after: undefined },
      { path: 'seed', before: undefined, after: 4 },
    ]);
  });
  it('flattens arrays of objects but keeps number vectors whole', () => {
    const f = flatten(base);
    expect(f.get('maneuver.segments[0].axis')).toEqual([1, 0, 0]);
  });
  it('formats values', () => {
    expect(showValue(undefined)).toBe('(default)');
    expect(fmtNum(0.0001234)).toBe('1.234e-4');
    expect(fmtNum(1234.5678)).toBe('1235');
    expect(showValue([1, 2])).toBe('[1, 2]');
  });
});

describe('routes and permalinks', () => {
  it('parses and prints every route', () => {
    for (const r of [
      { kind: 'home' as const },
      { kind: 'preset' as const, id: 'k3J9xq2bT1' },
      { kind: 'library' as const, id: 'triple-flip' },
      { kind: 'compare' as const, ids: ['a1', 'b2_c-3'] },
    ]) {
      expect(parseRoute(routePath(r))).toEqual(r);
    }
  });
  it('falls back to home on junk', () => {
    expect(parseRoute('/p/')).toEqual({ kind: 'home' });
    expect(parseRoute('/p/<script>')).toEqual({ kind: 'home' });
    expect(parseRoute('/compare/,,')).toEqual({ kind: 'home' });
  });
  it('builds absolute links', () => {
    expect(permalink('http://127.0.0.1:8080/', { kind: 'preset', id: 'abc' })).toBe('http://127.0.0.1:8080/p/abc');
  });
});
