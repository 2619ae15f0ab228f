// RFC 7386 JSON merge patches: build the patch that turns `from` into `to`,
// and apply one. Arrays are atomic (replaced whole), as the live socket wants.

import type { Json, JsonObject } from '../api/types';

export function isObject(v: unknown): v is JsonObject {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

/** Structural equality of two JSON values. */
export function jsonEqual(a: unknown, b: unknown): boolean {
  if (a === b) return true;
  if (Array.isArray(a)) {
    if (!Array.isArray(b) || a.length !== b.length) return false;
    return a.every((x, i) => jsonEqual(x, b[i]));
  }
  if (isObject(a)) {
    if (!isObject(b)) return false;
    const ka = Object.keys(a).filter((k) => a[k] !== undefined);
    const kb = Object.keys(b).filter((k) => b[k] !== undefined);
    if (ka.length !== kb.length) return false;
    return ka.every((k) => k in b && jsonEqual(a[k], b[k]));
  }
  return false;
}

/**
 * The merge patch from `from` to `to`, or `undefined` when they are equal.
 * Keys missing in `to` become `null` (delete). A `null` value inside `to`
 * cannot be expressed by a merge patch; the caller sends the whole
 * configuration instead (`needsFullConfig`).
 */
export function buildMergePatch(from: Json, to: Json): Json | undefined {
  if (jsonEqual(from, to)) return undefined;
  if (!isObject(from) || !isObject(to)) return to;
  const patch: JsonObject = {};
  for (const k of Object.keys(from)) {
    if (from[k] !== undefined && (!(k in to) || to[k] === undefined)) patch[k] = null;
  }
  for (const k of Object.keys(to)) {
    const v = to[k];
    if (v === undefined) continue;
    const p = k in from && from[k] !== undefined ? buildMergePatch(from[k], v) : v;
    if (p !== undefined) patch[k] = p;
  }
  return patch;
}

/** Applies a merge patch (RFC 7386 §2) and returns a new value. */
export function applyMergePatch(target: Json | undefined, patch: Json): Json {
  if (!isObject(patch)) return patch;
  const out: JsonObject = isObject(target) ? { ...target } : {};
  for (const [k, v] of Object.entries(patch)) {
    if (v === null) delete out[k];
    else out[k] = applyMergePatch(out[k], v);
  }
  return out;
}

/** True when `v` holds a null anywhere, which a merge patch cannot carry. */
export function containsNull(v: Json): boolean {
  if (v === null) return true;
  if (Array.isArray(v)) return false; // arrays travel whole
  if (isObject(v)) return Object.values(v).some((x) => containsNull(x));
  return false;
}

/** Deep copy of a JSON value. */
export function clone<T>(v: T): T {
  return structuredClone(v);
}

/** Sets `value` at a dotted/indexed path such as `maneuver.segments[0].axis`, returning a new root. */
export function setPath<T>(root: T, path: string, value: unknown): T {
  const keys = parsePath(path);
  const copy = clone(root) as unknown as Record<string | number, unknown>;
  let cur: Record<string | number, unknown> = copy;
  keys.forEach((k, i) => {
    if (i === keys.length - 1) {
      cur[k] = value;
      return;
    }
    const next = cur[k];
    if (typeof next !== 'object' || next === null) cur[k] = typeof keys[i + 1] === 'number' ? [] : {};
    cur = cur[k] as Record<string | number, unknown>;
  });
  return copy as unknown as T;
}

/** Reads the value at a path, or undefined. */
export function getPath(root: unknown, path: string): unknown {
  let cur: unknown = root;
  for (const k of parsePath(path)) {
    if (typeof cur !== 'object' || cur === null) return undefined;
    cur = (cur as Record<string | number, unknown>)[k];
  }
  return cur;
}

/** `a.b[2].c` → ['a', 'b', 2, 'c']. */
export function parsePath(path: string): (string | number)[] {
  const out: (string | number)[] = [];
  for (const part of path.split('.')) {
    const m = /^([^[]*)((?:\[\d+\])*)$/.exec(part);
    if (!m) {
      out.push(part);
      continue;
    }
    if (m[1]) out.push(m[1]);
    for (const idx of (m[2] ?? '').matchAll(/\[(\d+)\]/g)) out.push(Number(idx[1]));
  }
  return out;
}
