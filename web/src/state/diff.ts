// Field-by-field difference of two configurations, for "diff before load"
// and the compare view. Paths use the server's error `field` syntax.

import { isObject, jsonEqual } from './patch';

export interface DiffEntry {
  path: string;
  before: unknown;
  after: unknown;
}

/** Flattens to leaf paths; arrays of numbers are leaves, arrays of objects are walked. */
export function flatten(v: unknown, prefix = '', out: Map<string, unknown> = new Map()): Map<string, unknown> {
  if (isObject(v)) {
    for (const [k, x] of Object.entries(v)) {
      if (x === undefined) continue;
      flatten(x, prefix ? `${prefix}.${k}` : k, out);
    }
  } else if (Array.isArray(v) && v.some((x) => isObject(x) || Array.isArray(x))) {
    v.forEach((x, i) => flatten(x, `${prefix}[${i}]`, out));
    if (v.length === 0) out.set(prefix, []);
  } else {
    out.set(prefix, v);
  }
  return out;
}

export function diffConfigs(before: unknown, after: unknown): DiffEntry[] {
  const a = flatten(before);
  const b = flatten(after);
  const keys = [...new Set([...a.keys(), ...b.keys()])].sort();
  const out: DiffEntry[] = [];
  for (const k of keys) {
    if (!jsonEqual(a.get(k), b.get(k))) out.push({ path: k, before: a.get(k), after: b.get(k) });
  }
  return out;
}

/** Short human form of a leaf value. */
export function showValue(v: unknown): string {
  if (v === undefined) return '(default)';
  if (typeof v === 'number') return fmtNum(v);
  if (Array.isArray(v)) return `[${v.map(showValue).join(', ')}]`;
  return JSON.stringify(v);
}

export function fmtNum(x: number, digits = 4): string {
  if (!Number.isFinite(x)) return String(x);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e5 || a < 1e-3) return x.toExponential(digits - 1);
  return Number(x.toPrecision(digits)).toString();
}
