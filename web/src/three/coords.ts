// Frames: world N (n3 up) maps to three.js as (x, y, z) = (n1, n3, −n2), a
// proper rotation, so quaternions map by the same rule on their vector part.

/** N → three.js position. */
export function toThree(n1: number, n2: number, n3: number): [number, number, number] {
  return [n1, n3, -n2];
}

/** q_world_from_body (scalar first, in N) → three.js quaternion (x, y, z, w). */
export function quatToThree(q0: number, q1: number, q2: number, q3: number): [number, number, number, number] {
  return [q1, q3, -q2, q0];
}
