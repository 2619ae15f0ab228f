#!/usr/bin/env python3
"""The tuning method of docs/adaptive.md §8 for one design, driving the `sim-tune` tool.

    cargo build --workspace --release --bins
    python3 tools/tune_method.py KIND [start.json] > log

KIND: backstepping, adaptive, lyapunov, modular, linear or geometric (the
observer stage 0 of the torque-feedback designs is a separate 9-point list, see
§8). Stage A: the loop grid, 3 values of each loop gain — 81 points for the
model-based designs (K1, K2, Q2^-1 in units of J and K3/K4 on b1, b2), 27 for
the linear controller (K_P, K_I in units of J on every axis, lambda) and 9 for
the geometric controller (k_R, k_Omega in units of J on every axis); stage B:
3x3x3 over the design's own parameters (none for backstepping, linear,
geometric). For the two baselines a grid without any admissible point moves
the rate gain's window (K_P, k_Omega) one step up its ladder. After each grid, a parameter
chosen at an end of its 3-value window shifts the window one step along its
ladder and the grid is flown again, until every choice is interior (or at the
ladder's end). A and B alternate, each from its initial windows, until the loop
gains repeat. Admissible: no crash on the three rotor maneuvers (seed 1) and the
LTV-4/LTV-5 screen (rho < 0.5 rad). The default is the best admissible point
flown in the whole procedure (for modular among the points with q3 <= 3, §8);
it is written to /tmp/tune_method_<kind>.json. TUNE overrides the path of the
sim-tune binary (default: $CARGO_TARGET_DIR or target, release/sim-tune).
"""
import itertools
import json
import os
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))
TARGET = os.environ.get('CARGO_TARGET_DIR', os.path.join(ROOT, 'target'))
TUNE = os.environ.get('TUNE', os.path.join(TARGET, 'release', 'sim-tune'))
J = [1.657e-5, 1.666e-5, 2.926e-5]  # Crazyflie 2.0 principal inertia, kg m^2
S = [1, 1 / 400, 1 / 250000]

kind = sys.argv[1]
if len(sys.argv) > 2:
    base = json.load(open(sys.argv[2]))
else:
    base = json.load(open(os.path.join(ROOT, 'assets', 'presets', 'gains', f'{kind}.json')))['controller']
k3n = 'k4' if kind == 'modular' else 'k3'
# The loop gains of the stage-A key (what "the loop gains repeat" compares).
LOOP_KEYS = {'linear': ('k_p', 'k_i', 'lambda_per_s'),
             'geometric': ('k_r', 'k_omega')}.get(kind, ('k1', 'k2', 'q2_inv', k3n))


def setj(f):
    return lambda c, v: c.__setitem__(f, [v * j for j in J])


def set12(f):
    return lambda c, v: c.__setitem__(f, [v, v, c[f][2]])


def setvec(f, s):
    return lambda c, v: c.__setitem__(f, [v * x for x in s])


def setk(f):
    return lambda c, v: c.__setitem__(f, v)


# (name, ladder, setter); the initial window starts at the given index.
LOOP = [('k1', [50, 80, 125, 200, 320, 500, 800], setj('k1')),
        ('k2', [450, 900, 1800, 3600, 7200, 14400, 30000, 60000], setj('k2')),
        ('q2_inv', [320, 1000, 3200, 10000, 30000, 100000, 300000, 1000000], setj('q2_inv')),
        (k3n, [10, 20, 40, 80, 200, 400, 800], set12(k3n))]
INIT_LOOP = [3, 4, 1, 3]
# The index in LOOP of the rate (e_omega) gain whose window steps up when a
# grid has no admissible point (the baselines; None: report and stop).
RATE = None
if kind == 'linear':
    # K_P, K_I per axis in units of that axis' J (the seed-style baseline is
    # K_P = 200 J, K_I = 1 J, lambda = 120 1/s: the initial windows' middles).
    LOOP = [('k_p', [50, 80, 125, 200, 320, 500, 800, 1250, 2000, 3200, 5000, 8000], setj('k_p')),
            ('k_i', [0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50], setj('k_i')),
            ('lambda_per_s', [15, 30, 60, 120, 250, 500, 1000, 2000], setk('lambda_per_s'))]
    INIT_LOOP = [2, 3, 2]
    RATE = 0
elif kind == 'geometric':
    # k_R, k_Omega per axis in units of that axis' J (the formula gains are
    # k_R = 2500 J, k_Omega = 200 J: the initial windows' middles).
    LOOP = [('k_r', [160, 320, 630, 1250, 2500, 5000, 10000, 20000, 40000, 80000], setj('k_r')),
            ('k_omega', [20, 50, 80, 125, 200, 320, 500, 800, 1250, 2000, 3200, 5000, 8000], setj('k_omega'))]
    INIT_LOOP = [3, 3]
    RATE = 1
OWN = {
    'adaptive': [('p0', [1e3, 1e4, 1e5, 1e6, 1e7, 1e8], setk('p0')),
                 ('eta', [10, 20, 40, 80, 160, 320, 640], setk('eta')),
                 ('beta', [0.02, 0.1, 0.5, 2, 10], setk('beta'))],
    'lyapunov': [('gamma_a', [2e3, 6e3, 2e4, 6e4, 2e5, 6e5, 2e6], setvec('gamma_a', S)),
                 ('gamma_b', [2e4, 6e4, 2e5, 6e5, 2e6, 6e6, 2e7], setvec('gamma_b', S)),
                 ('observer_param', [125, 250, 500, 1000], setk('observer_param'))],
    'modular': [('gamma0', [1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9], setk('gamma0')),
                ('q3', [0.03, 0.1, 0.3, 1, 3, 10, 30, 100], setk('q3')),
                ('c0', [7.5, 15, 30, 60, 120, 240, 480, 960], setk('c0'))],
}.get(kind, [])
INIT_OWN = {'adaptive': [2, 1, 1], 'lyapunov': [2, 2, 1], 'modular': [1, 2, 2]}.get(kind, [])
# The pick of the default only (the ladders still walk past it), §8.
PICK_OK = {'modular': lambda c: c['q3'] <= 3}.get(kind, lambda c: True)
best = [float('inf'), None]


def fly(cfgs):
    path = f'/tmp/tune_method_{kind}_in.jsonl'
    with open(path, 'w') as f:
        f.write(''.join(json.dumps(c) + '\n' for c in cfgs))
    out = subprocess.run(['nice', '-n', '5', TUNE, path, '1', '2'],
                         capture_output=True, text=True, check=True).stdout
    return [json.loads(line) for line in out.splitlines()]


def stage(c0, params, init, label):
    win = list(init)
    while True:
        grids = [lad[s:s + 3] for (_, lad, _), s in zip(params, win)]
        cfgs = []
        for combo in itertools.product(*grids):
            c = json.loads(json.dumps(c0))
            for (_, _, f), v in zip(params, combo):
                f(c, v)
            cfgs.append((combo, c))
        res = fly([c for _, c in cfgs])
        adm = [(r['mean'], i) for i, r in enumerate(res) if r['admissible']]
        for m, i in adm:
            if m <= best[0] and PICK_OK(cfgs[i][1]):
                best[0], best[1] = m, cfgs[i][1]
        if not adm:
            # Baselines only: from a start with no admissible point (the
            # geometric formula gains crash), the rate gain's window steps up
            # its ladder (a stiffer rate loop) and the grid is flown again.
            if RATE is not None and win[RATE] + 3 < len(params[RATE][1]):
                win[RATE] += 1
                print(label, 'no admissible point -> rate gain window up', flush=True)
                continue
            print(label, 'no admissible point', flush=True)
            return c0
        m, i = min(adm)
        combo, c = cfgs[i]
        moved = False
        for k, ((_, lad, _), v) in enumerate(zip(params, combo)):
            j = lad.index(v)
            if j == win[k] and win[k] > 0:
                win[k] -= 1
                moved = True
            elif j == win[k] + 2 and win[k] + 3 < len(lad):
                win[k] += 1
                moved = True
        print(f'{label}: {len(adm)}/{len(cfgs)} admissible; best {combo} rho {res[i]["rho"]} '
              f'mean {m:.5f} ltv {res[i]["ltv"]}', '-> shift' if moved else '', flush=True)
        if not moved:
            return c


c, prev = base, None
for rnd in range(4):
    c = stage(c, LOOP, INIT_LOOP, f'{kind} A{rnd}')
    if OWN:
        c = stage(c, OWN, INIT_OWN, f'{kind} B{rnd}')
    loop = tuple(json.dumps(c[f]) for f in LOOP_KEYS)
    # Without a stage B a second round would fly stage A again at the same point.
    if loop == prev or not OWN:
        break
    prev = loop
with open(f'/tmp/tune_method_{kind}.json', 'w') as f:
    json.dump(best[1], f)
print(f'default {kind} (mean {best[0]:.5f}):', json.dumps(best[1]))
