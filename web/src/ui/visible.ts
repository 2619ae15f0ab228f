// Whether an element is on screen (or within `margin` of it), from an
// IntersectionObserver. Views use it to skip work nobody can see: an
// off-screen plot or table marks itself stale and is drawn when it scrolls
// into view (or when something asks for its content).

export class OnScreen {
  /** True until the observer first reports otherwise, so that the first render builds everything. */
  visible = true;
  private io: IntersectionObserver | null = null;

  /** `onShow` runs each time the element comes into view. */
  constructor(el: Element, onShow: () => void, margin = '200px') {
    if (typeof IntersectionObserver === 'undefined') return; // always visible
    this.io = new IntersectionObserver(
      (entries) => {
        const last = entries[entries.length - 1];
        if (!last) return;
        const was = this.visible;
        this.visible = last.isIntersecting;
        if (this.visible && !was) onShow();
      },
      { rootMargin: margin },
    );
    this.io.observe(el);
  }

  disconnect(): void {
    this.io?.disconnect();
    this.io = null;
  }
}
