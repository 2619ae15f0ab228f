// Compare: pin runs, overlay them on every plot (results.ts draws them), a
// side-by-side metrics table, and one shareable link for all pins.

import type { App } from '../app';
import { api, toApiError } from '../api/http';
import { fromFullRun } from '../plots/data';
import { palette } from '../plots/defs';
import { diffConfigs, showValue } from '../state/diff';
import { clone } from '../state/patch';
import { permalink } from '../state/codec';
import { h } from '../ui/dom';
import { METRIC_ROWS, showMetric } from './results';

export class ComparePanel {
  readonly el: HTMLElement;
  private app: App;
  private msg: HTMLElement;

  constructor(app: App) {
    this.app = app;
    this.msg = h('div.notice', { id: 'compare-msg', role: 'status' });
    this.el = h('section.compare', { 'aria-label': 'Compare pinned runs', id: 'compare-panel' });
    app.ev.on('pins', () => this.render());
    app.ev.on('run', () => this.render());
  }

  render(): void {
    const app = this.app;
    const pal = palette(app.dark);
    const head = h(
      'tr',
      {},
      h('th', { scope: 'col' }, 'metric (simulation)'),
      h('th', { scope: 'col' }, 'current'),
      app.pins.map((p, i) =>
        h(
          'th',
          { scope: 'col' },
          h('span.swatch', { style: `background:${pal.pins[i % pal.pins.length]}`, 'aria-hidden': 'true' }),
          ` ${p.label} `,
          h('button.small', { type: 'button', 'aria-label': `Unpin ${p.label}`, onclick: () => app.unpin(p.key) }, '×'),
        ),
      ),
    );
    const cur = app.run?.metrics;
    const rows = METRIC_ROWS.map((r) =>
      h(
        'tr',
        { 'data-metric': r.key },
        h('th', { scope: 'row' }, `${r.label}${r.unit ? ` (${r.unit})` : ''}`),
        h('td.num', {}, cur ? showMetric(r.get(cur)) : '–'),
        app.pins.map((p) => h('td.num', {}, showMetric(r.get(p.run.metrics)))),
      ),
    );
    const diffs = app.pins.map((p) => {
      const d = diffConfigs(app.store.config, p.config);
      return h(
        'details',
        {},
        h('summary', {}, `${p.label}: ${d.length} setting${d.length === 1 ? '' : 's'} differ from the current run`),
        h('ul', {}, d.slice(0, 40).map((e) => h('li', {}, h('code', {}, e.path), `: ${showValue(e.after)} (current ${showValue(e.before)})`))),
      );
    });
    this.el.replaceChildren(
      h('h2', {}, 'Compare'),
      h(
        'div.row',
        {},
        h('button', { type: 'button', id: 'pin-run', disabled: !app.run, onclick: () => this.pinCurrent() }, 'Pin current run'),
        h('button', { type: 'button', id: 'share-compare', disabled: app.pins.length === 0, onclick: () => void this.share() }, 'Share comparison link'),
        h('button', { type: 'button', disabled: app.pins.length === 0, onclick: () => this.clear() }, 'Unpin all'),
      ),
      this.msg,
      app.pins.length ? h('table.compare-table', { id: 'compare-table' }, h('thead', {}, head), h('tbody', {}, rows)) : h('p.hint', {}, 'Pin runs (different gains, controllers or plants) to overlay them on every plot.'),
      ...diffs,
    );
  }

  private pinCurrent(): void {
    const app = this.app;
    if (!app.run || !app.runConfig) return;
    const n = app.pins.length + 1;
    const label = `run ${n}`;
    app.pin(app.run, clone(app.runConfig), label);
  }

  private clear(): void {
    for (const p of [...this.app.pins]) this.app.unpin(p.key);
  }

  private async share(): Promise<void> {
    this.msg.textContent = 'Saving pinned runs…';
    try {
      for (const p of this.app.pins) {
        if (!p.presetId) {
          const saved = await api.savePreset(`compare: ${p.label}`, `pinned run (${p.config.maneuver.name})`, p.config);
          p.presetId = saved.id;
          if (saved.owner_token) localStorage.setItem(`aerobat-token-${saved.id}`, saved.owner_token);
        }
      }
      const link = permalink(location.origin, { kind: 'compare', ids: this.app.pins.map((p) => p.presetId!) });
      this.msg.replaceChildren('Comparison link: ', h('a', { href: link, id: 'compare-link' }, link));
    } catch (e) {
      this.msg.textContent = `Could not share: ${toApiError(e).message}`;
    }
  }

  /** Opens a shared comparison: simulates every preset and pins it. */
  async open(ids: string[]): Promise<void> {
    this.msg.textContent = `Loading ${ids.length} pinned runs…`;
    for (const id of ids) {
      try {
        const p = await api.getPreset(id);
        const run = fromFullRun(await api.simulate(p.config, 2000));
        this.app.pin(run, p.config, p.title.replace(/^compare: /, '') || id, id);
      } catch (e) {
        this.msg.textContent = `Could not load ${id}: ${toApiError(e).message}`;
        return;
      }
    }
    this.msg.textContent = '';
  }
}
