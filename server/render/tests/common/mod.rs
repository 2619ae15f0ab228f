//! Synthetic runs for the renderer's tests, benchmarks and the `render-*`
//! tools (tools/src/bin/): kinematics computed here (not by the simulator),
//! so the pictures do not change when the simulator does. Every number is
//! made up for drawing, not a result.
#![allow(dead_code)]

use aerobat_render::{FigureAxis, HeatmapFigure, ImageSize};
use aerobat_sim::{Crash, ExitStatus, Metrics, Phase, Run, Telemetry};

const G: f64 = 9.81;

fn empty_run(n: usize) -> Run {
    let mut tel = Telemetry::default();
    let col = || Vec::with_capacity(n);
    tel.t_s = col();
    tel.pos_world_m = [col(), col(), col()];
    tel.vel_world_m_s = [col(), col(), col()];
    tel.q_world_from_body = [col(), col(), col(), col()];
    Run {
        schema_version: aerobat_sim::RUN_SCHEMA_VERSION,
        kind: "simulation".into(),
        exit: ExitStatus::Completed,
        crash: None,
        telemetry_rate_hz: 0.0,
        telemetry: tel,
        phases: Vec::new(),
        metrics: Metrics {
            kind: "simulation".into(),
            rho_window: aerobat_sim::RhoWindow::Maneuver,
            maneuvers: Vec::new(),
            rho_rad: 0.0,
            rho_rms: 0.0,
            rho_discrete_rad: 0.0,
            theta_max_rad: 0.0,
            e_omega_max_rad_s: 0.0,
            altitude_lost_m: 0.0,
            min_altitude_m: 0.0,
            crashed: false,
            motor_saturated_s: [0.0; 4],
            axis_saturated_s: [0.0; 4],
            duration_s: 0.0,
        },
        warnings: Vec::new(),
        truth: Vec::new(),
        internals: None,
    }
}

struct Sample {
    t: f64,
    p: [f64; 3],
    v: [f64; 3],
    q: [f64; 4],
    w: [f64; 3],
    wd: [f64; 3],
    e_omega: f64,
    thrust: [f64; 4],
    sat: [u8; 4],
    phase: u8,
}

fn push(run: &mut Run, s: Sample) {
    let t = &mut run.telemetry;
    t.t_s.push(s.t);
    for k in 0..3 {
        t.pos_world_m[k].push(s.p[k]);
        t.vel_world_m_s[k].push(s.v[k]);
        t.omega_body_rad_s[k].push(s.w[k]);
        t.gyro_body_rad_s[k].push(s.w[k]);
        t.omega_d_body_rad_s[k].push(s.wd[k]);
        t.torque_cmd_body_nm[k].push(0.0);
        t.torque_applied_body_nm[k].push(0.0);
    }
    for k in 0..4 {
        t.q_world_from_body[k].push(s.q[k]);
        t.rotor_thrust_n[k].push(s.thrust[k]);
        t.rotor_saturated[k].push(s.sat[k]);
    }
    let total: f64 = s.thrust.iter().sum();
    t.e_omega_norm_rad_s.push(s.e_omega);
    t.flip_angle_rad.push(0.0);
    t.attitude_error_rad.push(0.0);
    t.thrust_cmd_n.push(total);
    t.thrust_applied_n.push(total);
    t.phase.push(s.phase);
}

/// A single flip about b1 (roll), Crazyflie-sized: hover, climb, 0.4 s flip
/// under half thrust, DR-1, DR-2 braking; drifting along +n1 at 1 m/s so
/// side views spread the poses out. 200 Hz, 2.2 s.
pub fn flip_run() -> Run {
    let rate = 200.0;
    let n = 441;
    let mut run = empty_run(n);
    run.telemetry_rate_hz = rate;
    let m = 0.028;
    let t_hover = m * G / 4.0;
    let t_max = 1.9 * t_hover;
    let (t_climb, t_flip, t_dr1, t_dr2) = (0.3, 0.6, 1.0, 1.15);
    let flip_t = t_dr1 - t_flip;
    let mut p = [-1.1, 0.0, 1.0];
    let mut v = [1.0, 0.0, 0.0];
    let dt = 1.0 / rate;
    for i in 0..n {
        let t = i as f64 * dt;
        let (phase, theta, w, a_t) = if t < t_climb {
            (0u8, 0.0, 0.0, G)
        } else if t < t_flip {
            (1, 0.0, 0.0, 1.9 * G)
        } else if t < t_dr1 {
            let s = (t - t_flip) / flip_t;
            let theta = std::f64::consts::TAU
                * (s - (std::f64::consts::TAU * s).sin() / std::f64::consts::TAU);
            let w = std::f64::consts::TAU / flip_t * (1.0 - (std::f64::consts::TAU * s).cos());
            (2, theta, w, 0.95 * G)
        } else if t < t_dr2 {
            (3, 0.0, 0.0, 0.95 * G)
        } else {
            (
                4,
                0.0,
                0.0,
                (G - 3.0 * v[2] - 2.0 * (p[2] - 1.6)).clamp(0.0, 1.9 * G),
            )
        };
        // Roll about b1 = n1: b3 = (0, -sin θ, cos θ).
        let (sn, cs) = theta.sin_cos();
        let acc = [
            if t >= t_dr2 { -0.6 * v[0] + 0.6 } else { 0.0 },
            -a_t * sn - if t >= t_dr2 { 2.0 * v[1] } else { 0.0 },
            a_t * cs - G,
        ];
        let half = 0.5 * theta;
        let q = [half.cos(), half.sin(), 0.0, 0.0];
        // Differential thrust during the flip: left rotors (M3, M4) push harder.
        let collective = (m * a_t / 4.0).min(t_max);
        let d = if phase == 2 {
            0.3 * t_hover * (std::f64::consts::TAU * (t - t_flip) / flip_t).sin()
        } else {
            0.0
        };
        let thrust = [
            (collective - d).clamp(0.0, t_max),
            (collective - d).clamp(0.0, t_max),
            (collective + d).clamp(0.0, t_max),
            (collective + d).clamp(0.0, t_max),
        ];
        let sat = thrust.map(|x| u8::from(x >= t_max - 1e-12));
        let e_omega = if phase == 2 || phase == 3 {
            let s = ((t - t_flip) / (t_dr2 - t_flip)).clamp(0.0, 1.0);
            4.0 * (std::f64::consts::PI * s).sin().powi(2) + 0.3
        } else {
            0.05
        };
        push(
            &mut run,
            Sample {
                t,
                p,
                v,
                q,
                w: [w, 0.0, 0.0],
                wd: [w, 0.0, 0.0],
                e_omega,
                thrust,
                sat,
                phase,
            },
        );
        for k in 0..3 {
            v[k] += acc[k] * dt;
            p[k] += v[k] * dt;
        }
    }
    run.metrics.duration_s = (n - 1) as f64 * dt;
    run
}

/// A helix of 1 m radius climbing 0.25 m/s for 6 s, nose along the path,
/// banked into the turn; phases cycle every 1.2 s. 100 Hz.
pub fn helix_run() -> Run {
    let rate = 100.0;
    let n = 601;
    let mut run = empty_run(n);
    run.telemetry_rate_hz = rate;
    let m = 0.028;
    let t_hover = m * G / 4.0;
    let omega = std::f64::consts::TAU / 3.0;
    for i in 0..n {
        let t = i as f64 / rate;
        let a = omega * t;
        let p = [a.cos(), a.sin(), 0.3 + 0.25 * t];
        let v = [-omega * a.sin(), omega * a.cos(), 0.25];
        // Yaw along the velocity, bank ~ atan(v²/(r g)) towards the centre.
        let yaw = a + std::f64::consts::FRAC_PI_2;
        let bank = (omega * omega / G).atan();
        let (cy, sy) = ((0.5 * yaw).cos(), (0.5 * yaw).sin());
        let (cr, sr) = ((-0.5 * bank).cos(), (-0.5 * bank).sin());
        // q = q_yaw(z) * q_roll(x).
        let q = [cy * cr, cy * sr, sy * sr, sy * cr];
        let phase = ((t / 1.2) as u8).min(4);
        let thrust = [
            t_hover * 1.05,
            t_hover * 0.95,
            t_hover * 1.05,
            t_hover * 0.95,
        ];
        push(
            &mut run,
            Sample {
                t,
                p,
                v,
                q,
                w: [0.0, 0.0, omega],
                wd: [0.0, 0.0, omega],
                e_omega: 0.2 + 0.15 * (3.0 * a).sin().abs(),
                thrust,
                sat: [0; 4],
                phase,
            },
        );
    }
    run.metrics.duration_s = (n - 1) as f64 / rate;
    run
}

/// Turns `run` into a crash at `t_s`: from then on the vehicle falls
/// straight down to the ground (n3 = 0), where the run ends.
pub fn crash_at(run: &mut Run, t_s: f64) {
    let tel = &mut run.telemetry;
    let k0 = tel.t_s.partition_point(|&t| t < t_s).min(tel.len() - 1);
    let z0 = tel.pos_world_m[2][k0];
    let mut end = tel.len();
    for k in k0..tel.len() {
        let dt = tel.t_s[k] - tel.t_s[k0];
        let z = z0 - 0.5 * G * dt * dt;
        if z <= 0.0 {
            tel.pos_world_m[2][k] = 0.0;
            end = k + 1;
            break;
        }
        tel.pos_world_m[2][k] = z;
        tel.pos_world_m[0][k] = tel.pos_world_m[0][k0];
        tel.pos_world_m[1][k] = tel.pos_world_m[1][k0];
    }
    let last = end - 1;
    let (x, y) = (tel.pos_world_m[0][k0], tel.pos_world_m[1][k0]);
    tel.pos_world_m[0][last] = x;
    tel.pos_world_m[1][last] = y;
    let truncate = |t: &mut Telemetry| {
        t.t_s.truncate(end);
        t.pos_world_m.iter_mut().for_each(|c| c.truncate(end));
        t.vel_world_m_s.iter_mut().for_each(|c| c.truncate(end));
        t.q_world_from_body.iter_mut().for_each(|c| c.truncate(end));
        t.omega_body_rad_s.iter_mut().for_each(|c| c.truncate(end));
        t.gyro_body_rad_s.iter_mut().for_each(|c| c.truncate(end));
        t.omega_d_body_rad_s
            .iter_mut()
            .for_each(|c| c.truncate(end));
        t.e_omega_norm_rad_s.truncate(end);
        t.flip_angle_rad.truncate(end);
        t.attitude_error_rad.truncate(end);
        t.torque_cmd_body_nm
            .iter_mut()
            .for_each(|c| c.truncate(end));
        t.torque_applied_body_nm
            .iter_mut()
            .for_each(|c| c.truncate(end));
        t.thrust_cmd_n.truncate(end);
        t.thrust_applied_n.truncate(end);
        t.rotor_thrust_n.iter_mut().for_each(|c| c.truncate(end));
        t.rotor_saturated.iter_mut().for_each(|c| c.truncate(end));
        t.phase.truncate(end);
    };
    truncate(tel);
    run.exit = ExitStatus::Crashed;
    run.crash = Some(Crash {
        t_s: tel.t_s[last],
        pos_world_m: [x, y, 0.0],
        vertical_speed_m_s: -G * (tel.t_s[last] - tel.t_s[k0]),
        phase: Phase::Dr2,
        maneuver_index: 0,
    });
    run.metrics.crashed = true;
}

/// Columns of [`heatmap_figure`]; the left half (`ix < HEATMAP_NX / 2`)
/// is in the mask.
pub const HEATMAP_NX: usize = 40;
/// Rows of [`heatmap_figure`].
pub const HEATMAP_NY: usize = 30;
/// Grid node of [`heatmap_figure`]'s marker (ix, iy).
pub const HEATMAP_MARKER_CELL: (usize, usize) = (6, 20);

/// A synthetic heat map figure of `size`: x linear 1..20, y log 1e-4..1,
/// the left half of the columns in the mask with a value rising to the
/// right and falling upwards, the other half out of it (some with values,
/// which must not be drawn), the boundary between them as a vertical
/// contour of one segment per row, and a marker on the node
/// [`HEATMAP_MARKER_CELL`]. Made up for drawing.
pub fn heatmap_figure(size: ImageSize) -> HeatmapFigure {
    let x = FigureAxis {
        label: "λ, 1/s".into(),
        lo: 1.0,
        hi: 20.0,
        log: false,
    };
    let y = FigureAxis {
        label: "K_I, N·m·s/rad".into(),
        lo: 1e-4,
        hi: 1.0,
        log: true,
    };
    let (nx, ny) = (HEATMAP_NX, HEATMAP_NY);
    let mut values = Vec::with_capacity(nx * ny);
    let mut mask = Vec::with_capacity(nx * ny);
    for iy in 0..ny {
        for ix in 0..nx {
            let (xv, yv) = (x.node(ix, nx), y.node(iy, ny));
            values.push(Some(
                0.4 * xv / (1.0 + 2.0 * yv.log10().abs().recip().min(4.0)),
            ));
            mask.push(ix < nx / 2);
        }
    }
    // The boundary between columns nx/2 - 1 and nx/2, midway between their nodes.
    let xb = 0.5 * (x.node(nx / 2 - 1, nx) + x.node(nx / 2, nx));
    let contour = (0..ny)
        .map(|iy| {
            let edge = |k: usize| {
                let s = ((k as f64 - 0.5) / (ny - 1) as f64).clamp(0.0, 1.0);
                10f64.powf(y.lo.log10() + s * (y.hi.log10() - y.lo.log10()))
            };
            [[xb, edge(iy)], [xb, edge(iy + 1)]]
        })
        .collect();
    let (mx, my) = HEATMAP_MARKER_CELL;
    HeatmapFigure {
        title: "Certified region (bound), synthetic".into(),
        marker: Some(([x.node(mx, nx), y.node(my, ny)], "current gains".into())),
        x,
        y,
        nx,
        ny,
        values,
        mask,
        color_label: "guaranteed decay ρ3/(2ρ2), 1/s".into(),
        contour,
        legend: vec![
            "grey: not certified".into(),
            "— certified boundary".into(),
            "+ current gains".into(),
        ],
        size,
    }
}
