import { describe, expect, it } from 'vitest';
import { OnScreen } from '../src/ui/visible';

/** A stand-in IntersectionObserver the test drives by hand. */
class FakeIO {
  static last: FakeIO | null = null;
  observed: unknown[] = [];
  constructor(
    public cb: (entries: { isIntersecting: boolean }[]) => void,
    public opts: { rootMargin?: string },
  ) {
    FakeIO.last = this;
  }
  observe(el: unknown): void {
    this.observed.push(el);
  }
  disconnect(): void {
    this.observed = [];
  }
  report(...states: boolean[]): void {
    this.cb(states.map((isIntersecting) => ({ isIntersecting })));
  }
}

describe('OnScreen', () => {
  it('is visible until told otherwise, and calls onShow only on the way in', () => {
    (globalThis as { IntersectionObserver?: unknown }).IntersectionObserver = FakeIO;
    let shown = 0;
    const el = {} as Element;
    const s = new OnScreen(el, () => (shown += 1), '100px');
    const io = FakeIO.last!;
    expect(io.observed).toEqual([el]);
    expect(io.opts.rootMargin).toBe('100px');
    expect(s.visible).toBe(true);
    io.report(true); // initial report: already visible, no show
    expect(shown).toBe(0);
    io.report(false);
    expect(s.visible).toBe(false);
    expect(shown).toBe(0);
    io.report(false, true); // the last entry wins
    expect(s.visible).toBe(true);
    expect(shown).toBe(1);
    io.report(true);
    expect(shown).toBe(1);
    s.disconnect();
    expect(io.observed).toEqual([]);
    delete (globalThis as { IntersectionObserver?: unknown }).IntersectionObserver;
  });

  it('counts as always visible where IntersectionObserver does not exist', () => {
    const s = new OnScreen({} as Element, () => {});
    expect(s.visible).toBe(true);
    s.disconnect();
  });
});
