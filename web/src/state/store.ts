// The editor's state: the current run configuration with undo/redo of every
// edit. Edits of one gesture (a slider drag, a handle drag) share a
// `coalesce` key and become one undo step.

import type { RunConfig } from '../api/types';
import { clone, jsonEqual } from './patch';

export interface EditOptions {
  /** Consecutive edits with the same key merge into one undo step. */
  coalesce?: string;
  /** Shown in the undo button's title. */
  label?: string;
}

type Listener = (config: RunConfig, source: string) => void;

export class ConfigStore {
  private cur: RunConfig;
  private undoStack: { config: RunConfig; label: string }[] = [];
  private redoStack: { config: RunConfig; label: string }[] = [];
  private lastKey: string | undefined;
  private listeners = new Set<Listener>();
  private gestureListeners = new Set<() => void>();
  /** Largest number of undo steps kept. */
  readonly limit: number;

  constructor(initial: RunConfig, limit = 500) {
    this.cur = clone(initial);
    this.limit = limit;
  }

  get config(): RunConfig {
    return this.cur;
  }

  get canUndo(): boolean {
    return this.undoStack.length > 0;
  }

  get canRedo(): boolean {
    return this.redoStack.length > 0;
  }

  get undoLabel(): string | undefined {
    return this.undoStack.at(-1)?.label;
  }

  get redoLabel(): string | undefined {
    return this.redoStack.at(-1)?.label;
  }

  subscribe(fn: Listener): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  /** Replaces the configuration; a no-op when nothing changed. */
  set(next: RunConfig, opts: EditOptions = {}): boolean {
    if (jsonEqual(next, this.cur)) return false;
    const label = opts.label ?? 'edit';
    if (!(opts.coalesce !== undefined && opts.coalesce === this.lastKey && this.undoStack.length > 0)) {
      this.undoStack.push({ config: this.cur, label });
      if (this.undoStack.length > this.limit) this.undoStack.shift();
    }
    this.redoStack = [];
    this.lastKey = opts.coalesce;
    this.cur = clone(next);
    this.emit('edit');
    return true;
  }

  /** Applies a function to a copy of the configuration. */
  update(fn: (draft: RunConfig) => void, opts: EditOptions = {}): boolean {
    const draft = clone(this.cur);
    fn(draft);
    return this.set(draft, opts);
  }

  /** True between the edits of one gesture (a drag) and its endGesture(). */
  get inGesture(): boolean {
    return this.lastKey !== undefined;
  }

  /** Called when a gesture ends (e.g. to ask for a full-resolution run). */
  onGestureEnd(fn: () => void): () => void {
    this.gestureListeners.add(fn);
    return () => this.gestureListeners.delete(fn);
  }

  /** Ends a gesture: the next edit starts a new undo step. */
  endGesture(): void {
    const was = this.lastKey !== undefined;
    this.lastKey = undefined;
    if (was) for (const fn of this.gestureListeners) fn();
  }

  undo(): boolean {
    const prev = this.undoStack.pop();
    if (!prev) return false;
    this.redoStack.push({ config: this.cur, label: prev.label });
    this.cur = prev.config;
    this.lastKey = undefined;
    this.emit('undo');
    return true;
  }

  redo(): boolean {
    const next = this.redoStack.pop();
    if (!next) return false;
    this.undoStack.push({ config: this.cur, label: next.label });
    this.cur = next.config;
    this.lastKey = undefined;
    this.emit('redo');
    return true;
  }

  private emit(source: string): void {
    for (const fn of this.listeners) fn(this.cur, source);
  }
}
