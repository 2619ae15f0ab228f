// The page exposes `window.aerobat` (web/src/main.ts) for these tests.
export {};
declare global {
  interface Window {
    aerobat?: any;
    /** The flapping-wing view (web/src/views/flapping.ts). */
    aerobatFlapping?: any;
    /** Set by web/src/views/certbadge.ts on every badge update. */
    __aerobatCert?: { seq: number; shownAt: number; state: string };
  }
}
