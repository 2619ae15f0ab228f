// Reproduction: the table of `aerobat reproduce` (GET /api/reproduce) — every
// seed figure of MODEL.md §6 next to ours, computed by the server when asked.

import type { App } from '../app';
import { api, toApiError } from '../api/http';
import type { Reproduction } from '../api/types';
import { orderingSummary, reproductionCells } from '../state/reproduction';
import { fill, h } from '../ui/dom';

const COLUMNS = ['figure', 'MODEL.md', 'quantity', 'ours', 'ours is', "seed's", "seed's is", 'ratio', 'ordering', 'conditions'];

export class ReproducePanel {
  readonly el: HTMLElement;
  private app: App;
  private out: HTMLElement;
  /** Seeds per figure; the server's default until the user picks (GET /api/settings `reproduce`). */
  private runs: number | null = null;

  constructor(app: App) {
    this.app = app;
    this.out = h('div.reproduce-out', { id: 'reproduce-out', 'aria-live': 'polite' });
    this.el = h('section.panel', { 'aria-label': 'Reproduction of the seed', id: 'reproduce-panel' });
    app.ev.on('catalog', () => this.render());
  }

  render(): void {
    const limits = this.app.settings?.reproduce;
    if (!limits) {
      fill(this.el, h('h2', {}, 'Reproduction of the seed'), h('p.hint', {}, 'Loading the report limits…'), this.out);
      return;
    }
    this.runs ??= limits.default_runs;
    const runs = h('input', { type: 'number', id: 'reproduce-runs', min: '1', max: String(limits.max_runs), step: '1', value: String(this.runs) });
    runs.addEventListener('change', () => (this.runs = Number(runs.value)));
    fill(
      this.el,
      h('h2', {}, 'Reproduction of the seed'),
      h('p.hint', {}, "Every figure of MODEL.md §6 next to ours, computed by the server now. The seed's column says whether its figure is a flight experiment, a simulation or vehicle data; ours are simulations. The ordering column is the test; the ratio is for scale."),
      h('div.row', {}, h('label', { for: 'reproduce-runs' }, `seeds per figure (1–${limits.max_runs}) `, runs), h('button', { type: 'button', id: 'run-reproduce', onclick: () => void this.load() }, 'Compute the report')),
      this.out,
    );
  }

  async load(): Promise<void> {
    fill(this.out, h('p.notice', { role: 'status', id: 'reproduce-progress' }, h('progress', { 'aria-label': 'report running' }), ' computing on the server…'));
    try {
      const t = await api.reproduce(this.runs ?? this.app.settings?.reproduce.default_runs ?? 1);
      this.show(t);
    } catch (e) {
      const err = toApiError(e);
      fill(this.out, h('p.err', { id: 'reproduce-error', role: 'alert' }, err.body.field ? h('code', {}, err.body.field) : null, err.body.field ? ': ' : '', err.message));
    }
  }

  private show(t: Reproduction): void {
    fill(
      this.out,
      h('p', { id: 'reproduce-summary' }, `${orderingSummary(t)}; seeds 1–${t.runs} per stochastic figure.`),
      h('ul', {}, t.definitions.map((d) => h('li', {}, d))),
      h(
        'table.compare-table.reproduce-table',
        { id: 'reproduce-table' },
        h('caption', {}, 'Seed (MODEL.md §6) vs ours'),
        h('thead', {}, h('tr', {}, COLUMNS.map((c) => h('th', { scope: 'col' }, c)))),
        h(
          'tbody',
          {},
          t.rows.map((row) => {
            const c = reproductionCells(row);
            return h(
              'tr',
              { 'data-figure': c.id, 'data-ordering': c.ordering },
              h('th', { scope: 'row' }, h('code', {}, c.id)),
              h('td', {}, c.modelRef),
              h('td', {}, c.quantity),
              h('td.num', {}, c.ours),
              h('td', {}, c.oursKind),
              h('td.num', {}, c.seed),
              h('td', {}, c.seedKind),
              h('td.num', {}, c.ratio),
              h('td', { title: c.basis }, c.ordering),
              h('td', {}, c.conditions),
            );
          }),
        ),
      ),
    );
  }
}
