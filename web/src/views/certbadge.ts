// The live certificate badge beside the gains: certified or not, the decay
// rate and ρ_bound, or the failing block and its margin, from POST
// /api/certify on every edit (state/certify.ts). Labelled as a bound.

import type { App } from '../app';
import { badgeModel, type BadgeModel, type BoundsFrom } from '../state/certify';
import { h, nextId } from '../ui/dom';
import { delayedBusy } from '../ui/busy';

declare global {
  interface Window {
    /** Last badge update, for the e2e timing: request number, performance.now() when shown. */
    __aerobatCert?: { seq: number; shownAt: number; state: string };
  }
}

export class CertBadge {
  readonly el: HTMLElement;
  private head: HTMLElement;
  private list: HTMLElement;
  private busy: HTMLElement;
  private fromRow: HTMLElement;

  constructor(app: App) {
    this.head = h('strong.cert-head', {}, 'certificate…');
    this.list = h('ul.cert-details');
    this.busy = h('span.cert-busy', { hidden: true }, ' updating…');
    // Where the envelope (2.63) and attitude bound (2.72) drawn on the plots start.
    const fromId = nextId('bounds-from');
    const from = h(
      'select',
      { id: fromId },
      h('option', { value: 'peak', selected: app.boundsFrom.mode === 'peak' }, 'largest |e_ω| in a maneuver'),
      h('option', { value: 'start', selected: app.boundsFrom.mode === 'start' }, 'maneuver start (t0 of the seed)'),
      h('option', { value: 'cursor', selected: app.boundsFrom.mode === 'cursor' }, 'plot cursor (click a plot)'),
    );
    from.addEventListener('change', () => {
      const mode = from.value;
      const f: BoundsFrom = mode === 'cursor' ? { mode, t_s: app.group.scrub } : mode === 'start' ? { mode } : { mode: 'peak' };
      app.setBoundsFrom(f);
    });
    this.fromRow = h('div.cert-from', { hidden: true }, h('label', { for: fromId }, 'curves on the plots start at '), from);
    this.el = h(
      'div.cert-badge',
      { id: 'cert-badge', 'data-state': 'pending' },
      h(
        'div',
        { role: 'status', 'aria-live': 'polite' },
        h('div.cert-title', {}, this.head, this.busy, ' ', h('small.bound-label', {}, 'bound — a computed guarantee, not a simulation')),
        this.list,
      ),
      this.fromRow,
    );
    app.ev.on('cert', (r) => this.show(badgeModel(r), app.certSeq));
    app.ev.on('certError', (e) =>
      this.show({ state: 'error', title: 'no certificate: the server refused the configuration', details: [e ? `${e.field ? `${e.field}: ` : ''}${e.message}` : ''] }, app.certSeq),
    );
    // Shown only for an answer slower than BUSY_DELAY_MS (ui/busy.ts), like the run's indicator.
    app.ev.on('certBusy', delayedBusy(this.el, (on) => (this.busy.hidden = !on)));
  }

  private show(m: BadgeModel, seq: number): void {
    this.el.dataset.state = m.state;
    this.head.textContent = `${m.state === 'certified' ? '✓' : m.state === 'not-certified' ? '✗' : '–'} ${m.title}`;
    this.list.replaceChildren(...m.details.map((d) => h('li', {}, d)));
    this.fromRow.hidden = !m.curves;
    window.__aerobatCert = { seq, shownAt: performance.now(), state: m.state };
  }
}
