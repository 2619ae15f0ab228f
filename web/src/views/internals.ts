// Controller internals (the seed's Figs. 4.7, 4.10, 4.11): filtered true vs
// estimated torque, â(t), b̂(t), θ̂(t) and the estimation error of the
// current run, with phase bands, in the same chart group as the telemetry
// plots (cursor, zoom and scrub time linked); and the run's
// persistent-excitation figures (4.50)–(4.52). Everything is a simulation.

import type { App } from '../app';
import type { AxisExcitation, CompactRun } from '../api/types';
import { Chart, type ChartSpec } from '../plots/chart';
import { alignTables, phaseBands } from '../plots/data';
import { palette } from '../plots/defs';
import { flipAxis, internalPlots, internalTable, type InternalPlot } from '../plots/internals';
import { fmtNum } from '../state/diff';
import { fill, h } from '../ui/dom';

export class InternalsView {
  readonly el: HTMLElement;
  private grid: HTMLElement;
  private pe: HTMLElement;
  private caption: HTMLElement;
  private charts = new Map<string, Chart>();
  private signature = '';
  private app: App;

  constructor(app: App) {
    this.app = app;
    this.grid = h('div.plots', { id: 'internals-plots' });
    this.pe = h('div.pe', { id: 'pe-figures' });
    this.caption = h('p.hint', {});
    this.el = h(
      'section.plots-section.internals',
      { 'aria-label': 'Controller internals', id: 'internals-panel', hidden: true },
      h('h2', {}, 'Controller internals ', h('small.sim-label', {}, 'simulation — estimates and filtered signals of the controller')),
      this.caption,
      this.grid,
      this.pe,
    );
    app.ev.on('run', () => this.render());
    app.ev.on('theme', () => {
      this.clear();
      this.render();
    });
  }

  private clear(): void {
    for (const c of this.charts.values()) c.destroy();
    this.charts.clear();
    this.grid.replaceChildren();
    this.signature = '';
  }

  render(): void {
    const run = this.app.run;
    const int = run?.internals;
    const axis = run ? flipAxis(run.columns) : 'b1';
    const plots: InternalPlot[] = int ? internalPlots(int.names, axis) : [];
    if (!run || !int || plots.length === 0) {
      this.el.hidden = true;
      this.clear();
      return;
    }
    this.el.hidden = false;
    const sig = `${int.controller}|${plots.map((p) => p.id + p.title).join(',')}|${this.app.dark}`;
    if (sig !== this.signature) {
      this.clear();
      this.signature = sig;
    }
    this.caption.textContent = `${int.controller} controller, aerobatic phases only (flip axis ${axis}); ${int.t_s.length} samples.`;
    const pal = palette(this.app.dark);
    const bands = phaseBands(run.phases);
    for (const p of plots) {
      const spec: ChartSpec = {
        title: p.title,
        unit: p.unit,
        series: p.series.map((s) => ({ label: s.label, stroke: pal[s.color], ...(s.dash ? { dash: s.dash } : {}) })),
        text: pal.text,
        grid: pal.grid,
      };
      let chart = this.charts.get(p.id);
      if (!chart) {
        chart = new Chart(this.grid, spec, this.app.group);
        chart.el.dataset.plot = p.id;
        this.charts.set(p.id, chart);
      } else chart.setSpec(spec);
      chart.setDecor({ bands, bandColors: pal.phase });
      chart.setData(alignTables([internalTable(int, p)]));
    }
    this.renderPe(run);
  }

  private renderPe(run: CompactRun): void {
    const ex: AxisExcitation[] = run.excitation ?? [];
    if (!ex.length) {
      fill(this.pe);
      return;
    }
    fill(
      this.pe,
      h(
        'table.metrics-table.pe-table',
        { id: 'pe-table' },
        h('caption', {}, 'Persistent excitation of ζ/m_s over the maneuver, (4.50)–(4.52) (simulation; cf. Table 4.1)'),
        h(
          'thead',
          {},
          h('tr', {}, h('th', { scope: 'col' }, 'axis'), h('th', { scope: 'col' }, 'T0 (s)'), h('th', { scope: 'col' }, 'ϱ1'), h('th', { scope: 'col' }, 'ϱ2'), h('th', { scope: 'col' }, 'windows')),
        ),
        h(
          'tbody',
          {},
          ex.map((e) =>
            h('tr', { 'data-axis': e.axis }, h('th', { scope: 'row' }, e.axis), h('td.num', {}, fmtNum(e.t0_s, 3)), h('td.num', {}, e.rho1.toExponential(2)), h('td.num', {}, e.rho2.toExponential(2)), h('td.num', {}, String(e.windows))),
          ),
        ),
      ),
    );
  }

  /** The chart for an internals plot id (tests). */
  chart(id: string): Chart | undefined {
    return this.charts.get(id);
  }
}
