// Base of the editor panels: re-render when the configuration changed from
// elsewhere (undo, load, another panel), not while this panel is editing it.

import type { App } from '../app';
import type { RunConfig } from '../api/types';
import type { EditOptions } from '../state/store';

export abstract class Panel {
  readonly el: HTMLElement;
  protected app: App;
  private editing = false;

  constructor(app: App, el: HTMLElement) {
    this.app = app;
    this.el = el;
    app.store.subscribe(() => {
      if (this.editing) return;
      // A hidden tab re-renders when it is shown again (show()).
      if (this.el.hidden) this.stale = true;
      else this.rerender();
    });
  }

  private stale = false;

  protected markStale(): void {
    this.stale = true;
  }

  /** Called when the panel's tab is shown. */
  show(): void {
    if (this.stale) {
      this.stale = false;
      this.rerender();
    }
  }

  protected edit(fn: (c: RunConfig) => void, opts: EditOptions): void {
    this.editing = true;
    try {
      this.app.store.update(fn, opts);
    } finally {
      this.editing = false;
    }
  }

  /** Re-renders keeping focus on the same field. */
  rerender(): void {
    const active = document.activeElement as HTMLElement | null;
    const key = active && this.el.contains(active) ? (active.dataset.field ?? active.dataset.fieldSlider ?? active.id) : null;
    const isSlider = Boolean(active?.dataset.fieldSlider);
    this.render();
    if (key) {
      const sel = isSlider ? `[data-field-slider="${CSS.escape(key)}"]` : `[data-field="${CSS.escape(key)}"], #${CSS.escape(key)}`;
      this.el.querySelector<HTMLElement>(sel)?.focus();
    }
  }

  abstract render(): void;
}
