// GENERATED FILE, do not edit. `npm run gen:api` writes it with openapi-typescript
// from the OpenAPI document of `aerobat openapi` (server/app); `npm run check:api`
// (part of ./dev test) fails when it is stale.
export interface paths {
    "/api/certify": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Certificates of a configuration's controller over its maneuver (bounds, not simulations). */
        post: operations["certify"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/compare": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Runs the bake-off; answers the table (simulation). */
        post: operations["compare"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/controllers": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** Every controller with its gains: unit, range, default for the vehicle. */
        get: operations["controllers"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/flapping": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** The flapping-wing catalogue and presets. */
        get: operations["flapping_catalogue"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/flapping/simulate": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Simulates a flapping-wing configuration. */
        post: operations["flapping_simulate"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/live": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** Opens a live re-simulation WebSocket (text frames, JSON, `"v": 1`). */
        get: operations["live"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/maneuvers/check": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Feasibility of a maneuver and its reference profile. */
        post: operations["check"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/openapi.json": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** This OpenAPI 3 document. */
        get: operations["openapi_json"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** Searches presets (newest first). */
        get: operations["list_presets"];
        put?: never;
        /** Creates a preset; answers it with its owner token (shown once). */
        post: operations["create_preset"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/{id}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** A preset at its current revision (`ETag` is the revision). */
        get: operations["get_preset"];
        /** Writes a new revision (owner token; optional `If-Match: <revision>`). */
        put: operations["update_preset"];
        post?: never;
        /** Deletes a preset and its history (owner token). */
        delete: operations["delete_preset"];
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/{id}/export": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** Exports a preset (current revision) as a file to import elsewhere. */
        get: operations["export_preset"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/{id}/fork": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Forks a preset: a new preset (with its own token) whose `forked_from`
         *     names the original and the revision forked.
         */
        post: operations["fork_preset"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/{id}/revisions": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** The history of a preset, oldest first. */
        get: operations["list_revisions"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/{id}/revisions/{n}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** A preset at one revision. */
        get: operations["get_revision"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/{id}/thumbnail.png": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * A PNG thumbnail of the preset's run (shipped or stored, current revision):
         *     320x180, oblique camera, unless `size`/`camera` say otherwise.
         */
        get: operations["preset_thumbnail"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/import": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Imports an exported preset file as a new preset. */
        post: operations["import_preset"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/presets/library": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** The shipped seed maneuvers (`assets/presets/*.json`, id = file stem). */
        get: operations["library"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/region": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** A certified-region map over two fields of a configuration (bounds, not simulations). */
        post: operations["region"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/region/fields": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** The fields a region map of a configuration can vary, with units and ranges. */
        post: operations["fields"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/region/ws": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * Streams certified-region maps over a WebSocket: send a `RegionRequest`
         *     (JSON text, with an optional `id`); the server answers `start`, `cells`
         *     batches, a `level` after each refinement level and `done`, each with the
         *     request's `id`. A new request cancels the running map; closing cancels it too.
         */
        get: operations["region_ws"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/render": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /**
         * Renders a run (a configuration, or a preset's) as a PNG: one frame at
         *     `t_s`, or a time-lapse of `timelapse` poses.
         */
        post: operations["render"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/reproduce": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** The reproduction report, computed now. */
        get: operations["get_reproduction"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/settings": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * Every plant, actuator, sensor, flight-plan and loop-rate setting with its
         *     unit, allowed range (or options) and default; the bake-off's limits. The
         *     simulator validates with exactly these ranges.
         */
        get: operations["settings"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/simulate": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Simulates a configuration; answers the `Run` (gzip when accepted). */
        post: operations["simulate"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/sweeps": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        get?: never;
        put?: never;
        /** Starts a sweep job. */
        post: operations["create_sweep"];
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/sweeps/{id}": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** A sweep job: status, progress, and the summary with the best point once ended. */
        get: operations["get_sweep"];
        put?: never;
        post?: never;
        /**
         * Cancels a queued or running job (the rows done are kept); a job that has
         *     ended is left as it is.
         */
        delete: operations["cancel_sweep"];
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/sweeps/{id}/events": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** Progress of a job over a WebSocket (text frames, JSON, `"v": 1`). */
        get: operations["sweep_events"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/sweeps/{id}/points": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * The optimal points, downsampled, for plotting ρ_bound and ρ_sim against
         *     ρ3/ρ2 and ρ1/ρ2 (also while the job runs: the rows written so far).
         */
        get: operations["sweep_points"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/sweeps/{id}/results.csv": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /**
         * The results as CSV (the sweep's own file: a comment line, the header, one
         *     row per point; partial for a cancelled job).
         */
        get: operations["results_csv"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/sweeps/{id}/results.parquet": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** The results as Parquet (the same rows and columns as the CSV). */
        get: operations["results_parquet"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/sweeps/grids": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** The shipped grids. */
        get: operations["list_grids"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/api/vehicles": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** The shipped vehicles. */
        get: operations["vehicles"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
    "/healthz": {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        /** Liveness and the database in use. */
        get: operations["healthz"];
        put?: never;
        post?: never;
        delete?: never;
        options?: never;
        head?: never;
        patch?: never;
        trace?: never;
    };
}
export type webhooks = Record<string, never>;
export interface components {
    schemas: {
        /** @description Which actuator model is the truth. */
        ActuatorConfig: {
            /** @enum {string} */
            kind: "ideal";
        } | {
            a_per_s: [
                number,
                number,
                number
            ];
            b_per_s: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "lti";
        } | {
            /** Format: double */
            a_min_per_s: number;
            /** Format: double */
            b_min_per_s: number;
            /** @enum {string} */
            kind: "ltv4";
            theta: number[][];
        } | {
            /** Format: double */
            a_min_per_s: number;
            /** Format: double */
            b_min_per_s: number;
            /** Format: double */
            eps1: number;
            /** Format: double */
            eps2: number;
            /** @enum {string} */
            kind: "ltv5";
            theta: number[];
        } | {
            /** @enum {string} */
            kind: "rotor";
        };
        /**
         * @description One actuator truth model with its parameters and their defaults for the
         *     vehicle asked about.
         */
        ActuatorInfo: {
            doc: string;
            kind: string;
            label: string;
            settings: components["schemas"]["SettingInfo"][];
        };
        /** @description Gains of (4.28) and the estimator (4.41)–(4.45). */
        AdaptiveGains: {
            /** Format: double */
            a_initial: number;
            /** Format: double */
            a_min: number;
            /**
             * Format: double
             * @description α of m_s² = 1 + α ζᵀζ.
             */
            alpha: number;
            axes?: components["schemas"]["Axes"];
            /** Format: double */
            b_initial: number;
            /** Format: double */
            b_min: number;
            /**
             * Format: double
             * @description Forgetting β, 1/s.
             */
            beta: number;
            /**
             * Format: double
             * @description η, 1/s: pole of the torque filters (4.34)–(4.36).
             */
            eta: number;
            k1: [
                number,
                number,
                number
            ];
            k2: [
                number,
                number,
                number
            ];
            k3: [
                number,
                number,
                number
            ];
            /** Format: double */
            lambda_per_s: number;
            /**
             * Format: double
             * @description Initial P = p0 I (scaled parameters).
             */
            p0: number;
            /** @description Q2⁻¹, N·m/rad (> 0). */
            q2_inv: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Covariance bound R0 on tr P.
             */
            r0: number;
            theta_a_max: [
                number,
                number,
                number
            ];
            /** @description Box of [θ1, θ2, θ3] (1/s, 1/rad, s/rad) and [θ4, θ5, θ6]. */
            theta_a_min: [
                number,
                number,
                number
            ];
            theta_b_max: [
                number,
                number,
                number
            ];
            theta_b_min: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description τ_s / J_ii, rad/s².
             */
            torque_scale: number;
        };
        /** @description Gains of the altitude-and-attitude controller (6.15)–(6.16) with (6.8). */
        AltitudeGains: {
            k1_nm: [
                number,
                number,
                number
            ];
            k2_nm_s: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description k_d of (6.16), N·s/m.
             */
            kd_n_s_m: number;
            /**
             * Format: double
             * @description k_i of (6.16), N/(m·s).
             */
            ki_n_m_s: number;
            /**
             * Format: double
             * @description k_p of (6.16), N/m.
             */
            kp_n_m: number;
        };
        /** @description Change the altitude by `delta_m` over `ramp_s`, then hold for `hold_s`. */
        AltitudeStep: {
            /** Format: double */
            delta_m: number;
            /** Format: double */
            hold_s: number;
            /** Format: double */
            ramp_s?: number;
        };
        /**
         * @description One constant (or modelling choice) of the optimisation that the seed does
         *     not give, with where its value comes from.
         */
        Assumption: {
            /** @description Grid-file key, e.g. `subproblem.gamma0_s`. */
            field: string;
            /** @description Source or reasoning; quantities derived from other values say so. */
            source: string;
            /** @description The seed's symbol, e.g. `γ0`. */
            symbol: string;
            /** @description Unit of `value` (empty for ratios and choices). */
            unit: string;
            /** @description The value in this grid (numbers as written, components joined by `, `). */
            value: string;
        };
        /**
         * @description Where a backstepping or adaptive design runs.
         * @enum {string}
         */
        Axes: "flip" | "all";
        /**
         * @description An evenly spaced range `start, start + step, …, stop` (inclusive), or an
         *     explicit list of values.
         */
        Axis: {
            /**
             * Format: double
             * @description First value.
             */
            start: number;
            /**
             * Format: double
             * @description Spacing.
             */
            step: number;
            /**
             * Format: double
             * @description Last value (inclusive).
             */
            stop: number;
        } | {
            /** @description The values. */
            values: number[];
        };
        /** @description The PE figures (4.50)–(4.52) of one body axis of a run. */
        AxisExcitation: {
            /** @description `"b1"`, `"b2"` or `"b3"`. */
            axis: string;
            /**
             * Format: double
             * @description ϱ1 of (4.51): the least eigenvalue over the windows.
             */
            rho1: number;
            /**
             * Format: double
             * @description ϱ2 of (4.52): the largest eigenvalue over the windows.
             */
            rho2: number;
            /** @description Samples of ζ/m_s used (maneuver phases only). */
            samples: number;
            /** Format: double */
            t0_s: number;
            windows: number;
        };
        /** @description One axis the grid should grow along. */
        AxisExtension: {
            /** @description Grid-file key of the axis: `grid.k_i`, `grid.lambda_per_s` or `grid.gamma_per_s`. */
            axis: string;
            /** @description First and last value of the axis now. */
            current: number[];
            /** @description `down` (below the first value) or `up` (above the last). */
            direction: string;
            suggested?: null | components["schemas"]["Axis"];
            /** @description `suggested` as a grid-file line, e.g. `k_i = { start = 4e-6, … }`. */
            suggested_text: string;
        };
        /**
         * @description Spacing of an axis's nodes.
         * @enum {string}
         */
        AxisScale: "linear" | "log";
        /** @description One axis of a map as requested. */
        AxisSpec: {
            /** @description A field of [`region_fields`], e.g. `controller.lambda_per_s`. */
            field: string;
            /**
             * Format: double
             * @description Last node, in the field's unit (greater than `lo`).
             */
            hi: number;
            /**
             * Format: double
             * @description First node, in the field's unit.
             */
            lo: number;
            scale?: components["schemas"]["AxisScale"];
        };
        /** @description Gains and nominal actuator parameters of (4.28). */
        BacksteppingGains: {
            /** @description Nominal (identified) lag A = diag(a), 1/s. */
            a_nominal: [
                number,
                number,
                number
            ];
            /**
             * @description Only the flip axis (the catalogue default, as for the adaptive designs),
             *     with the linear controller (2.12) — τ = τ_a, the same K1, K2, λ — on the
             *     others, or all three axes (what a configuration without the field gets).
             */
            axes?: components["schemas"]["Axes"];
            /** @description Nominal input gain B = diag(b), 1/s. */
            b_nominal: [
                number,
                number,
                number
            ];
            /** @description K1, N·m·s/rad. */
            k1: [
                number,
                number,
                number
            ];
            /** @description K2, N·m/rad. */
            k2: [
                number,
                number,
                number
            ];
            /** @description K3, 1/s (torque-error gain). */
            k3: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description λ, 1/s.
             */
            lambda_per_s: number;
            /** @description Q2⁻¹, N·m/rad (coupling of e_ω into the torque loop). */
            q2_inv: [
                number,
                number,
                number
            ];
        };
        /** @description The whole table. */
        BakeOff: {
            /** @description Always `"simulation"`. */
            kind: string;
            maneuver: string;
            plant: string;
            results: components["schemas"]["ControllerResult"][];
            /** @description The window ρ and RMS ρ integrate over (`metrics.rho_window`). */
            rho_window: components["schemas"]["RhoWindow"];
            seeds: number[];
        };
        /** @description The best point of a sweep (smallest `f0`, ties to the smallest index). */
        BestPoint: {
            /**
             * @description Axes on which it sits at the first or last grid value and `f0` still
             *     falls towards that edge (the inward neighbour is worse by more than
             *     1e-9 relative), e.g. `["lambda_per_s=max"]`: the optimum may lie
             *     outside the grid. A plateau along an axis is not an edge.
             */
            on_edge: string[];
            /** @description Its row. */
            row: components["schemas"]["SweepRow"];
        };
        /** @description The smallest and largest eigenvalue of one block, SI units. */
        BlockEig: {
            /**
             * Format: double
             * @description Largest eigenvalue.
             */
            max_eig: number;
            /**
             * Format: double
             * @description Smallest eigenvalue.
             */
            min_eig: number;
            /** @description One of [`BLOCK_NAMES`]. */
            name: string;
        };
        /** @description One block at the max-margin point. */
        BlockMargin: {
            /**
             * Format: double
             * @description Share of the dual weight (0…1).
             */
            dual_share: number;
            /**
             * Format: double
             * @description Smallest eigenvalue at the max-margin point, SI (kg·m² for `P_z`,
             *     kg·m²/s otherwise).
             */
            min_eig: number;
            /** @description One of [`BLOCK_NAMES`]. */
            name: string;
            /**
             * Format: double
             * @description `min_eig` divided by its scale (dimensionless, comparable to `margin`).
             */
            relative: number;
        };
        /** @description Settings for the bounds written per point. */
        BoundsSettings: {
            /**
             * Format: double
             * @description `|e_ω(t0)|` used for `ρ_bound` (3.2), rad/s.
             */
            e_omega0_rad_s: number;
            /**
             * Format: double
             * @description `t_f − t0` of the maneuver, s.
             */
            horizon_s: number;
        };
        /**
         * @description Named camera placements, framed automatically on the run's bounds.
         * @enum {string}
         */
        CameraPreset: "side" | "oblique" | "top" | "follow";
        /**
         * @description A preset or an explicit camera. JSON: `"oblique"` or
         *     `{"eye_world_m": [..], "target_world_m": [..], "up_world": [..], "vfov_deg": 35}`.
         */
        CameraSpec: components["schemas"]["CameraPreset"] | components["schemas"]["ExplicitCamera"];
        /** @description A certificate of Proposition 2.5, or the reason there is none. */
        Certificate: {
            /** @description `B_e`, kg·m²/s. */
            b_e?: number[][] | null;
            /** @description `B_z`, kg·m²/s. */
            b_z?: number[][] | null;
            /** @description The SDP found a candidate *and* it passed the independent check. */
            certified: boolean;
            /**
             * Format: double
             * @description `ρ3/(2ρ2)`, 1/s.
             */
            decay_rate_per_s?: number | null;
            diagnosis?: null | components["schemas"]["Diagnosis"];
            /**
             * Format: int32
             * @description Solver iterations.
             */
            iterations: number;
            /**
             * Format: double
             * @description `√(ρ2/ρ1)`.
             */
            overshoot?: number | null;
            /** @description `P_z`, kg·m². */
            p_z?: number[][] | null;
            rhos?: null | components["schemas"]["Rhos"];
            /** @description Solver status of the certificate SDP (`Solved`, `PrimalInfeasible`, …). */
            solver_status: string;
            verification?: null | components["schemas"]["Verification"];
        };
        /** @description The certificates of a configuration. */
        CertifyReport: {
            /**
             * Format: double
             * @description (2.72) at the end of the window, chained, rad (linear, certified).
             */
            attitude_bound_rad?: number | null;
            /** @description The failing block of the worst sub-rotation (or its binding hull vertex). */
            binding_block?: string | null;
            /** @description Every sub-rotation certified; null when the controller has no certificate. */
            certified?: boolean | null;
            /** @description `controller.kind` of the configuration. */
            controller: string;
            /**
             * Format: double
             * @description Smallest guaranteed decay rate `ρ3/(2ρ2)` over the sub-rotations, 1/s (linear, certified).
             */
            decay_rate_per_s?: number | null;
            /** Format: double */
            e_omega0_rad_s: number;
            envelope?: null | components["schemas"]["Envelope"];
            /**
             * Format: double
             * @description Window of the bounds from t0, s.
             */
            horizon_s: number;
            /** @description Always `"bound"`. */
            kind: string;
            /** @description Which maneuver of the series (0-based) the bounds cover. */
            maneuver_index: number;
            /**
             * Format: double
             * @description Start of the maneuver whose window holds `t0`, from the run start, s.
             */
            maneuver_start_s: number;
            /**
             * Format: double
             * @description Its margin (see `SegmentCertificate.margin`).
             */
            margin?: number | null;
            /** @description `proposition_2_5`, `hull_4_26_4_27`, `hull_5_40`, or null (no certificate). */
            method?: string | null;
            /**
             * Format: double
             * @description Largest overshoot `√(ρ2/ρ1)`, (linear, certified).
             */
            overshoot?: number | null;
            /** @description Why there is no certificate (`certified: null`). */
            reason?: string | null;
            /**
             * Format: double
             * @description (3.2) over the window, chained, rad (linear, certified).
             */
            rho_bound_rad?: number | null;
            segments: components["schemas"]["SegmentCertificate"][];
            /**
             * Format: double
             * @description Start of the bounds (`t0`), from the run start, s.
             */
            t0_s: number;
            /** Format: double */
            theta0_rad: number;
            /** @description The sub-rotation that decides the answer (smallest decay or margin, or the first failure). */
            worst_segment?: number | null;
        };
        /** @description Body of `POST /api/certify`. */
        CertifyRequest: {
            /** @description A `RunConfig`, as for `POST /api/simulate` (older schema versions are migrated). */
            config: components["schemas"]["RunConfig"];
            /**
             * Format: double
             * @description `|e_ω(t0)|` for the bounds, rad/s (0 to 100, default 1).
             */
            e0_rad_s?: number | null;
            /**
             * Format: double
             * @description Certify at this γ only, 1/s (greater than 0, at most 1e5); default the
             *     best certificate over the Table 3.1 values 110 to 230.
             */
            gamma_per_s?: number | null;
            /**
             * Format: double
             * @description Window of the bounds from t0, s (default and most: to the end of that maneuver's DR-1).
             */
            horizon_s?: number | null;
            /** @description Samples of the envelope curves (2 to 5000, default 200). */
            samples?: number | null;
            /**
             * Format: double
             * @description Start of the bounds `t0` from the run start, s: inside a maneuver window
             *     (maneuver and DR-1) of the series; default the first maneuver's start.
             */
            t0_s?: number | null;
            /**
             * Format: double
             * @description `Θ(t0)`, rad (0 to π, default 0).
             */
            theta0_rad?: number | null;
        };
        /** @description The Chapter 3 part of a sweep summary. */
        Chapter3: {
            /** @description Constants and choices the seed does not give ([`assumptions`]). */
            assumptions: components["schemas"]["Assumption"][];
            edge?: null | components["schemas"]["EdgeAdvice"];
            extension?: null | components["schemas"]["ExtensionReport"];
            plant_check?: null | components["schemas"]["PlantCheck"];
            /** @description ρ_bound vs ρ_sim, per flown plant (empty without ρ_sim columns). */
            rank_correlations?: components["schemas"]["RankCorrelation"][];
        };
        /** @description Body of `POST /api/maneuvers/check`. */
        CheckRequest: {
            flight?: null | components["schemas"]["FlightPlan"];
            /**
             * Format: double
             * @description g, m/s² (default 9.8).
             */
            gravity_m_s2?: number | null;
            /** @description A `Maneuver`: `{"name", "segments": [{"axis", "theta_g_rad", "omega_max_rad_s"}]}`. */
            maneuver: components["schemas"]["Maneuver"];
            /** @description Profile samples, 2 to 10000 (default 400). */
            samples?: number | null;
            /** @description A shipped vehicle id or a whole vehicle file. */
            vehicle: components["schemas"]["VehicleSpec"];
        };
        /** @description The answer: the report and the sampled profile. */
        CheckResponse: {
            profile: components["schemas"]["Profile"];
            report: components["schemas"]["FeasibilityReport"];
        };
        /** @description One option of a [`SettingKind::Choice`]. */
        Choice: {
            doc: string;
            label: string;
            /** @description The value as written in the JSON. */
            value: string;
        };
        /** @description A column's place in a binary frame (docs/API.md, "Binary results"). */
        ColumnLayout: {
            /** @description Number of values. */
            len: number;
            /** @description Byte offset from the start of the data section (a multiple of 8). */
            offset: number;
            /** @description The values' type (little-endian). */
            type: components["schemas"]["ColumnTypeName"];
        };
        /**
         * @description The element types of a binary column.
         * @enum {string}
         */
        ColumnTypeName: "f64" | "f32" | "u8";
        /**
         * @description One column as [`Columns`] serialises it (the schema of the wire form;
         *     the columns themselves are never built from it).
         */
        ColumnWire: number[] | components["schemas"]["ColumnLayout"];
        /** @description `Run.internals` with its series rounded to `f32` (`t_s` at full precision). */
        CompactInternals: {
            controller: string;
            names: string[];
            t_s: number[];
            values: number[][];
        };
        /**
         * @description A run with downsampled columns: the `run` of the live protocol's
         *     `result` message (docs/API.md).
         */
        CompactRun: {
            /**
             * @description Every telemetry column by name: its values in a JSON text frame, its
             *     place in the data section in a binary frame.
             */
            columns: {
                [key: string]: components["schemas"]["ColumnWire"];
            };
            crash?: null | components["schemas"]["Crash"];
            /** @description PE figures (4.50)–(4.52) per body axis (controllers with a regressor only). */
            excitation?: components["schemas"]["AxisExcitation"][];
            exit: components["schemas"]["ExitStatus"];
            internals?: null | components["schemas"]["CompactInternals"];
            kind: string;
            metrics: components["schemas"]["Metrics"];
            phases: components["schemas"]["PhaseSpan"][];
            /** @description Samples in each column here. */
            samples: number;
            /** @description Samples of the full run (before downsampling). */
            samples_full: number;
            /** Format: double */
            telemetry_rate_hz: number;
            /** @description The truth's deviations from the nominal vehicle (absent: none). */
            truth?: components["schemas"]["TruthDeviation"][];
            warnings: string[];
        };
        /**
         * @description The answer of `POST /api/compare`: the bake-off table, or the Monte
         *     Carlo table when `randomize` was given. Both are simulations.
         */
        CompareAnswer: components["schemas"]["BakeOff"] | components["schemas"]["MonteCarlo"];
        /** @description The bake-off's request limits (`POST /api/compare`). */
        CompareLimits: {
            /** @description Most controllers in one request. */
            max_controllers: number;
            /**
             * Format: int64
             * @description Most flights (`randomize` × controllers) in one Monte Carlo bake-off.
             */
            max_flights: number;
            /**
             * Format: int32
             * @description Most truth vehicles (`randomize`) in one Monte Carlo bake-off.
             */
            max_randomize: number;
            /**
             * Format: int32
             * @description Most runs (seeds) per controller.
             */
            max_runs: number;
            /**
             * Format: double
             * @description Most simulated seconds in one bake-off (runs × controllers × run length), s.
             */
            max_simulated_s: number;
            /** @description The actuator truth models a bake-off may fly. */
            plants: string[];
            /** @description The sensor modes. */
            sensors: string[];
            /** @description The shipped uncertainty sets `uncertainty` may name (the first is the default). */
            uncertainty_sets: string[];
        };
        /** @description Body of `POST /api/compare`. */
        CompareRequest: {
            /** @description A `RunConfig`: the maneuver, flight plan, vehicle (its controller is ignored). */
            config: components["schemas"]["RunConfig"];
            /**
             * @description 1 to 6 controllers: a kind (`"linear"`, `"adaptive"`, … with the
             *     vehicle's default gains), `kind:set` for a named gain set
             *     (`"linear:seed-style"`, `"geometric:formula"`; `GET /api/controllers`
             *     lists them) or a whole controller configuration
             *     (`{"kind": "linear", "k_p": [...], ...}`). The first is the reference of `rho_change_pct`.
             */
            controllers: components["schemas"]["ControllerChoice"][];
            /** @description Actuator truth model: `ideal`, `lti`, `ltv4`, `ltv5` or `rotor` (default: the configuration's). */
            plant?: string | null;
            /**
             * Format: int32
             * @description Monte Carlo: the number of truth vehicles drawn from `uncertainty`,
             *     1 to 200 (and at most 1200 simulated seconds in all); replaces `runs`.
             *     Absent: the seeded bake-off on the configuration's own truth.
             */
            randomize?: number | null;
            /**
             * Format: int32
             * @description Runs per controller, 1 to 20 (default 10).
             */
            runs?: number | null;
            /**
             * Format: int64
             * @description First seed (default: the configuration's seed).
             */
            seed?: number | null;
            /** @description `ideal` or `real` sensors (default: the configuration's). */
            sensors?: string | null;
            /**
             * @description The uncertainty set of `randomize`: a shipped id (default
             *     `"crazyflie-typical"`) or a whole set (the JSON form of an
             *     `assets/uncertainty/*.toml` file).
             */
            uncertainty?: unknown;
        };
        /**
         * @description A controller of the bake-off: a kind (`"linear"`, `"adaptive"`, … with
         *     the vehicle's default gains) or a whole controller configuration.
         */
        ControllerChoice: string | components["schemas"]["ControllerConfig"];
        /** @description A serialisable choice of aerobatic controller with its gains. */
        ControllerConfig: {
            /** @description K_I = diag(k_I), N·m·s²/rad = kg·m² (torque per angular-acceleration error). */
            k_i: [
                number,
                number,
                number
            ];
            /** @description K_P = diag(k_P), N·m·s/rad (torque per angular-velocity error). */
            k_p: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "linear";
            /**
             * Format: double
             * @description Filter pole λ, 1/s.
             */
            lambda_per_s: number;
        } | {
            /** @description Nominal (identified) lag A = diag(a), 1/s. */
            a_nominal: [
                number,
                number,
                number
            ];
            /**
             * @description Only the flip axis (the catalogue default, as for the adaptive designs),
             *     with the linear controller (2.12) — τ = τ_a, the same K1, K2, λ — on the
             *     others, or all three axes (what a configuration without the field gets).
             */
            axes?: components["schemas"]["Axes"];
            /** @description Nominal input gain B = diag(b), 1/s. */
            b_nominal: [
                number,
                number,
                number
            ];
            /** @description K1, N·m·s/rad. */
            k1: [
                number,
                number,
                number
            ];
            /** @description K2, N·m/rad. */
            k2: [
                number,
                number,
                number
            ];
            /** @description K3, 1/s (torque-error gain). */
            k3: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "backstepping";
            /**
             * Format: double
             * @description λ, 1/s.
             */
            lambda_per_s: number;
            /** @description Q2⁻¹, N·m/rad (coupling of e_ω into the torque loop). */
            q2_inv: [
                number,
                number,
                number
            ];
        } | {
            /** @description k_Ω, N·m·s/rad (per axis). */
            k_omega: [
                number,
                number,
                number
            ];
            /** @description k_R, N·m/rad (per axis). */
            k_r: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "geometric";
        } | {
            /** Format: double */
            a_initial: number;
            /** Format: double */
            a_min: number;
            /**
             * Format: double
             * @description α of m_s² = 1 + α ζᵀζ.
             */
            alpha: number;
            axes?: components["schemas"]["Axes"];
            /** Format: double */
            b_initial: number;
            /** Format: double */
            b_min: number;
            /**
             * Format: double
             * @description Forgetting β, 1/s.
             */
            beta: number;
            /**
             * Format: double
             * @description η, 1/s: pole of the torque filters (4.34)–(4.36).
             */
            eta: number;
            k1: [
                number,
                number,
                number
            ];
            k2: [
                number,
                number,
                number
            ];
            k3: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "adaptive";
            /** Format: double */
            lambda_per_s: number;
            /**
             * Format: double
             * @description Initial P = p0 I (scaled parameters).
             */
            p0: number;
            /** @description Q2⁻¹, N·m/rad (> 0). */
            q2_inv: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Covariance bound R0 on tr P.
             */
            r0: number;
            theta_a_max: [
                number,
                number,
                number
            ];
            /** @description Box of [θ1, θ2, θ3] (1/s, 1/rad, s/rad) and [θ4, θ5, θ6]. */
            theta_a_min: [
                number,
                number,
                number
            ];
            theta_b_max: [
                number,
                number,
                number
            ];
            theta_b_min: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description τ_s / J_ii, rad/s².
             */
            torque_scale: number;
        } | {
            /**
             * Format: double
             * @description Initial â = θ̂_a1 and b̂ = θ̂_b1 (θ̂_a2,3 = θ̂_b2,3 = 0), 1/s.
             */
            a_initial: number;
            /**
             * Format: double
             * @description â ≥ a_min, b̂ ≥ b_min, 1/s.
             */
            a_min: number;
            axes?: components["schemas"]["Axes"];
            /** Format: double */
            b_initial: number;
            /** Format: double */
            b_min: number;
            /**
             * @description ω̇ estimator of the torque observer; without the field the filtered
             *     derivative (the §8 default, which is what `observer_param` of the
             *     catalogue is for).
             */
            differentiator?: components["schemas"]["Differentiator"];
            /**
             * Format: double
             * @description ε1 of ψ1, s/rad; ε2 of ψ2, s²/rad.
             */
            eps1: number;
            /** Format: double */
            eps2: number;
            /** @description Γ_a = diag(γ_a) for the components [1, ψ1, ψ2] of φ. */
            gamma_a: [
                number,
                number,
                number
            ];
            /** @description Γ_b = diag(γ_b). */
            gamma_b: [
                number,
                number,
                number
            ];
            /** @description K1, N·m·s/rad. */
            k1: [
                number,
                number,
                number
            ];
            /** @description K2, N·m/rad. */
            k2: [
                number,
                number,
                number
            ];
            /** @description K3, 1/s. */
            k3: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "lyapunov";
            /**
             * Format: double
             * @description λ, 1/s.
             */
            lambda_per_s: number;
            /**
             * Format: double
             * @description Levant's L (rad/s³), the second-order Levant's L (rad/s⁴) or the
             *     filtered derivative's η (1/s, at most 10⁴).
             */
            observer_param: number;
            /** @description Box clipping (default) or the sets S1, S2 of (5.24)–(5.25). */
            projection?: components["schemas"]["Projection"];
            /**
             * Format: int32
             * @description Exponent n of (5.24)–(5.25) (g uses the power 2n).
             */
            projection_n?: number;
            /** @description Q2⁻¹, N·m/rad (> 0: Q2 weights z in V1). */
            q2_inv: [
                number,
                number,
                number
            ];
            theta_a_max: [
                number,
                number,
                number
            ];
            /** @description Box of θ_a = [θ1, θ2, θ3] and θ_b = [θ4, θ5, θ6]. */
            theta_a_min: [
                number,
                number,
                number
            ];
            theta_b_max: [
                number,
                number,
                number
            ];
            theta_b_min: [
                number,
                number,
                number
            ];
        } | {
            /** Format: double */
            a_initial: number;
            /** Format: double */
            a_min: number;
            axes?: components["schemas"]["Axes"];
            /** Format: double */
            b_initial: number;
            /** Format: double */
            b_min: number;
            /**
             * Format: double
             * @description Forgetting β, 1/s, and bound R0 on tr Γ.
             */
            beta: number;
            /**
             * Format: double
             * @description c0, 1/s: pole of the x-swapping filters.
             */
            c0: number;
            /** @description ω̇ estimator of the torque observer (filtered derivative without the field). */
            differentiator?: components["schemas"]["Differentiator"];
            /** Format: double */
            eps1: number;
            /** Format: double */
            eps2: number;
            /**
             * Format: double
             * @description Initial Γ = γ0 I (scaled parameters).
             */
            gamma0: number;
            k1: [
                number,
                number,
                number
            ];
            k2: [
                number,
                number,
                number
            ];
            /** @description K4, 1/s (torque-error gain of ξ). */
            k4: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "modular";
            /** Format: double */
            lambda_per_s: number;
            /**
             * Format: double
             * @description ν of the RLS normalisation.
             */
            nu: number;
            /**
             * Format: double
             * @description L (rad/s³ or rad/s⁴) or η (1/s, at most 10⁴), as for [`super::LyapunovGains`].
             */
            observer_param: number;
            /** @description Q2⁻¹, N·m/rad (> 0). */
            q2_inv: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description q3, 1/s: nonlinear-damping gain.
             */
            q3: number;
            /** Format: double */
            r0: number;
            theta_a_max: [
                number,
                number,
                number
            ];
            theta_a_min: [
                number,
                number,
                number
            ];
            theta_b_max: [
                number,
                number,
                number
            ];
            theta_b_min: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Torque scale τ_s / J_ii, rad/s².
             */
            torque_scale: number;
        };
        /** @description One controller of the catalogue. */
        ControllerInfo: {
            equation: string;
            /**
             * @description The named gain sets of this kind, the default first, each with how
             *     its numbers were found (empty for the regular-flight PIDs).
             */
            gain_sets: components["schemas"]["GainSet"][];
            /** @description The numeric gains (sliders). */
            gains: components["schemas"]["GainSpec"][];
            kind: string;
            label: string;
            /**
             * @description The other settings (choices such as the torque observer or the axes
             *     a design flies), with their options and defaults.
             */
            options: components["schemas"]["SettingInfo"][];
            /** @description "aerobatic" or "regular". */
            role: string;
        };
        /** @description One controller's results over all seeds. */
        ControllerResult: {
            altitude_lost_m: components["schemas"]["Stats"];
            controller: string;
            /**
             * Format: int32
             * @description Runs that ended on the ground.
             */
            crashes: number;
            /**
             * @description The gain set flown: `"default"`, a named set (`"seed-style"`,
             *     `"formula"`) or `"custom"` (control/gain_sets.rs).
             */
            gains: string;
            /** @description Where those gains come from (tuned by which method, seed-style, formula). */
            gains_source: string;
            /**
             * Format: double
             * @description Change of mean ρ against the first controller of the list, %.
             */
            rho_change_pct: number;
            /** @description ρ (2.75) over the table's window, averaged over the maneuvers of each run, rad. */
            rho_rad: components["schemas"]["Stats"];
            /** @description RMS form (4.49). */
            rho_rms: components["schemas"]["Stats"];
            /** Format: int32 */
            runs: number;
            theta_max_deg: components["schemas"]["Stats"];
        };
        /** @description Where and when the vehicle hit the ground. */
        Crash: {
            /** Format: int32 */
            maneuver_index: number;
            phase: components["schemas"]["Phase"];
            pos_world_m: number[];
            /** Format: double */
            t_s: number;
            /**
             * Format: double
             * @description Vertical speed at impact (negative: downwards), m/s.
             */
            vertical_speed_m_s: number;
        };
        /** @description Result of [`diagnose`]. */
        Diagnosis: {
            /** @description The block that binds (largest dual share). */
            binding_block: string;
            /** @description Every block at the max-margin point. */
            blocks: components["schemas"]["BlockMargin"][];
            /**
             * Format: double
             * @description `s_J`, kg·m².
             */
            inertia_scale_kg_m2: number;
            /**
             * Format: double
             * @description Largest dimensionless margin `t`; negative when not certifiable.
             */
            margin: number;
            /**
             * Format: double
             * @description `s_r`, kg·m²/s.
             */
            rate_scale_kg_m2_s: number;
            /** @description Solver status of the margin SDP. */
            solver_status: string;
        };
        /**
         * @description The ω̇ estimator of the torque observer. The default (also for a
         *     configuration without the field) is the filtered derivative, the choice
         *     of docs/adaptive.md §8.
         * @enum {string}
         */
        Differentiator: "levant" | "filtered" | "levant2";
        /** @description The best point sits on a grid edge: the optimum may lie outside the grid. */
        EdgeAdvice: {
            /** @description The axes to extend. */
            extensions: components["schemas"]["AxisExtension"][];
            /** @description One sentence for a reader. */
            message: string;
            /** @description The edges, as [`BestPoint::on_edge`]. */
            on_edge: string[];
        };
        /** @description Sampled bounds over the maneuver window, on the run's time axis. */
        Envelope: {
            /** @description (2.72), chained across sub-rotations, rad. */
            attitude_bound_rad: number[];
            /** @description (2.63), chained across sub-rotations, rad/s. */
            e_omega_bound_rad_s: number[];
            /** @description `"bound (Prop. 2.5)"`. */
            label: string;
            /** @description Time from the run start, s (from `t0`). */
            t_s: number[];
        };
        /** @description The JSON error body: `{"error": {...}}`. */
        ErrorBody: {
            error: components["schemas"]["ErrorDetail"];
        };
        /** @description One error, with the field at fault when there is one. */
        ErrorDetail: {
            allowed?: string | null;
            /** @description Machine-readable code, e.g. `invalid_field`, `malformed_json`. */
            code: string;
            field?: string | null;
            /** @description Human-readable message. */
            message: string;
            /**
             * Format: int32
             * @description The HTTP status code (repeated so WebSocket errors carry it too).
             */
            status: number;
            value?: string | null;
        };
        /**
         * @description Why the run ended.
         * @enum {string}
         */
        ExitStatus: "completed" | "crashed" | "diverged";
        /** @description An explicit pinhole camera in the inertial frame N (n3 up), metres. */
        ExplicitCamera: {
            eye_world_m: number[];
            target_world_m: number[];
            /** @description Up direction in N; need not be unit, must not be parallel to the view direction. */
            up_world?: number[];
            /**
             * Format: double
             * @description Vertical field of view, degrees (1..=120).
             */
            vfov_deg?: number;
        };
        /** @description An exported preset file. */
        ExportFile: {
            /**
             * Format: int64
             * @description File format version: 1.
             */
            aerobat_preset: number;
            /** @description A `RunConfig` (older schema versions load). */
            config: components["schemas"]["RunConfig"];
            description?: string;
            forked_from?: null | components["schemas"]["ForkRef"];
            title: string;
        };
        /** @description What `--extend-until-interior` did. */
        ExtensionReport: {
            /** @description The last grid's best point is interior. */
            interior: boolean;
            /**
             * Format: int32
             * @description Most extensions allowed in this run.
             */
            max_extensions: number;
            /**
             * Format: int64
             * @description Most points an extended grid may have.
             */
            max_points: number;
            /** @description Every grid swept, the given one first. */
            steps: components["schemas"]["ExtensionStep"][];
            /** @description Why it stopped. */
            stopped: string;
        };
        /** @description One grid of an `--extend-until-interior` run. */
        ExtensionStep: {
            /** @description The axes of this grid that differ from the file's, as grid-file lines. */
            axes: string[];
            /**
             * Format: double
             * @description Its `f0` (3.4).
             */
            best_f0?: number | null;
            /**
             * Format: int64
             * @description The best point's `(k_I, λ, γ)` and `f0` (none when nothing is optimal).
             */
            best_index?: number | null;
            /**
             * Format: int64
             * @description Points solved in this step (the others were carried over).
             */
            computed: number;
            /** @description The CSV of this grid (file name). */
            file: string;
            /** @description Its edges. */
            on_edge: string[];
            /**
             * Format: int64
             * @description Points of this grid.
             */
            points: number;
            /**
             * Format: int32
             * @description 0 for the grid as given, then 1, 2, ….
             */
            step: number;
        };
        /** @description One check. */
        FeasibilityCheck: {
            /** @description `angular_acceleration`, `gyro_range`, `ends_upright` or `altitude`. */
            check: string;
            /**
             * Format: double
             * @description The limit it is compared with.
             */
            limit: number;
            message: string;
            ok: boolean;
            /** @description Sub-rotation the check is about, if any. */
            segment?: number | null;
            unit: string;
            /**
             * Format: double
             * @description The demanded value.
             */
            value: number;
        };
        /** @description All checks of one maneuver. */
        FeasibilityReport: {
            checks: components["schemas"]["FeasibilityCheck"][];
            /**
             * Format: double
             * @description Maneuver duration, s.
             */
            duration_s: number;
            feasible: boolean;
            /** @description Always `"estimate"`: closed-form models, not a simulation. */
            kind: string;
            /**
             * Format: double
             * @description Estimated lowest altitude of the process, m.
             */
            min_altitude_estimate_m: number;
            /**
             * Format: double
             * @description Total rotation, rad.
             */
            total_angle_rad: number;
        };
        /** @description The parameters a map of the configuration can vary. */
        FieldsReply: {
            /**
             * Format: double
             * @description `|e_ω(t0)|` of the bounds by default, rad/s.
             */
            e0_rad_s_default: number;
            /**
             * @description The controller's certificate gains (one per component), each
             *     sub-rotation's `ω_max`, the inertia scale; empty for a controller
             *     without a certificate.
             */
            fields: components["schemas"]["RegionField"][];
            /** @description `gamma` by default. */
            gamma_default: components["schemas"]["GammaMode"];
            /** @description Every `gamma` mode, with its label and what it costs. */
            gamma_modes: components["schemas"]["GammaChoice"][];
            /**
             * Format: double
             * @description Largest `gamma_per_s` of a `fixed` γ, 1/s (above 0).
             */
            gamma_per_s_max: number;
            /** @description Nodes per axis: `{min, max, default}`. */
            n: components["schemas"]["NodeRange"];
        };
        /** @description Body of `POST /api/region/fields`. */
        FieldsRequest: {
            /** @description A `RunConfig`, as for `POST /api/simulate`. */
            config: components["schemas"]["RunConfig"];
        };
        /** @description Validated flapping-wing vehicle, SI units. */
        Flapper: {
            /**
             * @description Lever arms d1, d2, d3 of (6.4), m. For the two-winged robot d2 is the
             *     largest fore-aft shift of the centre of lift (at the offset limit).
             */
            arms_m: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Drive amplitude limit of each wing's actuator, V.
             */
            drive_amplitude_max_v: number;
            /** Format: double */
            flapping_frequency_hz: number;
            id: string;
            /** @description Principal moments of inertia, kg·m². */
            inertia_kg_m2: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description k_f = max lift / (wings × drive limit): f_i = k_f v_i (6.4), N/V.
             */
            k_f_n_per_v: number;
            /**
             * Format: double
             * @description k_s = k_f tan(stroke-plane inclination): f_s,i = k_s v_i (6.4), N/V.
             */
            k_s_n_per_v: number;
            /** Format: double */
            mass_kg: number;
            /**
             * Format: double
             * @description Total mean lift at the drive amplitude limit, N.
             */
            max_lift_n: number;
            name: string;
            /**
             * Format: double
             * @description Stroke-offset (DC bias) limit of the two-winged robot's drive, V.
             */
            stroke_offset_max_v: number;
            /**
             * Format: double
             * @description Lumped wing drag b_w, N·s/m.
             */
            wing_drag_n_s_per_m: number;
            /**
             * Format: double
             * @description Height of the wing forces above the centre of mass, m.
             */
            wing_height_m: number;
            /** Format: int32 */
            wings: number;
            /** Format: double */
            wingspan_m: number;
            /**
             * Format: double
             * @description Yaw damping (flapping counter-torque), N·m·s/rad.
             */
            yaw_damping_nm_s: number;
        };
        /** @description Everything a flapping-wing run can set. */
        FlapperCatalog: {
            /** @description The flip segment's rotation (a sub-rotation of (2.6)–(2.9)). */
            rotation: components["schemas"]["SettingInfo"][];
            /** @description `plant`, `plant.tether`, `sensors`, `sim`. */
            sections: components["schemas"]["Section"][];
            segments: components["schemas"]["FlapperSegmentInfo"][];
            vehicles: components["schemas"]["FlapperVehicleInfo"][];
        };
        /** @description A complete, reproducible flapping-wing run configuration. */
        FlapperConfig: {
            controller?: null | components["schemas"]["FlapperControllerConfig"];
            description?: string;
            plan: components["schemas"]["FlapperPlan"];
            plant?: components["schemas"]["FlapperPlantConfig"];
            /** Format: int32 */
            schema_version?: number;
            /**
             * Format: int64
             * @description Seed of every random number in the run.
             */
            seed?: number;
            sensors?: components["schemas"]["MocapConfig"];
            sim?: components["schemas"]["FlapperSimSettings"];
            title?: string;
            vehicle: components["schemas"]["FlapperSpec"];
        };
        /** @description A flapping-wing controller as written in a configuration. */
        FlapperControllerConfig: {
            /** @description K1 of (6.8), N·m (per axis). */
            k1_nm: [
                number,
                number,
                number
            ];
            /** @description K2 of (6.8), N·m·s/rad. */
            k2_nm_s: [
                number,
                number,
                number
            ];
            /** @description K_d of (6.9), N·s/m. */
            kd_n_s_m: [
                number,
                number,
                number
            ];
            /** @description K_i of (6.9), N/(m·s). */
            ki_n_m_s: [
                number,
                number,
                number
            ];
            /** @enum {string} */
            kind: "position";
            /** @description K_p of (6.9), N/m. */
            kp_n_m: [
                number,
                number,
                number
            ];
            yaw?: components["schemas"]["YawMode"];
        } | {
            k1_nm: [
                number,
                number,
                number
            ];
            k2_nm_s: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description k_d of (6.16), N·s/m.
             */
            kd_n_s_m: number;
            /**
             * Format: double
             * @description k_i of (6.16), N/(m·s).
             */
            ki_n_m_s: number;
            /** @enum {string} */
            kind: "altitude";
            /**
             * Format: double
             * @description k_p of (6.16), N/m.
             */
            kp_n_m: number;
        };
        /** @description How the run ended. */
        FlapperExit: {
            reason: string;
            /** @description `completed`, `landed`, `crashed` or `diverged`. */
            status: string;
            /** Format: double */
            t_s: number;
        };
        /** @description All checks of one plan. */
        FlapperFeasibility: {
            checks: components["schemas"]["FeasibilityCheck"][];
            feasible: boolean;
            /** @description The message of the first failing check, in flight order. */
            first_failure?: string | null;
            /** @description Always `"estimate"`: closed-form models, not a simulation. */
            kind: string;
        };
        /** @description A flapping-wing vehicle file as written (TOML or JSON). */
        FlapperFile: {
            actuator_mass: components["schemas"]["Quantity"];
            drive_amplitude_max: components["schemas"]["Quantity"];
            flapping_frequency: components["schemas"]["Quantity"];
            id: string;
            inertia_diag: components["schemas"]["Quantity3"];
            mass: components["schemas"]["Quantity"];
            max_lift: components["schemas"]["Quantity"];
            name: string;
            pitch_arm: components["schemas"]["Quantity"];
            roll_arm: components["schemas"]["Quantity"];
            stroke_offset_max: components["schemas"]["Quantity"];
            stroke_plane_inclination: components["schemas"]["Quantity"];
            wing_area: components["schemas"]["Quantity"];
            wing_drag: components["schemas"]["Quantity"];
            wing_height: components["schemas"]["Quantity"];
            /**
             * Format: int32
             * @description 2 (RoboBee: left and right wing) or 4 (Bee+: X layout).
             */
            wings: number;
            wingspan: components["schemas"]["Quantity"];
            yaw_arm: components["schemas"]["Quantity"];
            yaw_damping: components["schemas"]["Quantity"];
        };
        /** @description Metrics of a flapping-wing run (simulation results). */
        FlapperMetrics: {
            /** Format: double */
            airborne_s: number;
            /**
             * Format: double
             * @description Time any channel was clipped, s.
             */
            any_saturation_s: number;
            /**
             * Format: double
             * @description Amplitude of the pitch component at the flapping frequency over the
             *     hold window (sampled at the control rate), deg.
             */
            flapping_pitch_amplitude_deg: number;
            flips: components["schemas"]["FlipOutcome"][];
            /**
             * Format: double
             * @description Airborne time in hold phases (hover and steps), the window of the
             *     error and attitude figures below, s.
             */
            hold_s: number;
            landed: boolean;
            /** Format: double */
            max_altitude_m: number;
            /** Format: double */
            pitch_peak_deg: number;
            /** @description Largest |r_i − r_d,i| over the hold window, m. */
            position_max_error_m: number[];
            /** @description RMS of r − r_d per axis over the hold window (true position), m. */
            position_rms_m: number[];
            /**
             * Format: double
             * @description RMS of |r − r_d| over the hold window, m.
             */
            position_rms_norm_m: number;
            /**
             * Format: double
             * @description Largest |roll| and |pitch| over the hold window, deg.
             */
            roll_peak_deg: number;
            /** @description Time each drive channel spent clipped, s. */
            saturation_s: [
                number,
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description RMS tilt of b3 from n3 over the hold window, deg.
             */
            tilt_rms_deg: number;
            /**
             * Format: double
             * @description Downward speed at the last touchdown, m/s.
             */
            touchdown_speed_m_s?: number | null;
            /**
             * Format: double
             * @description Yaw change while airborne (unwrapped), deg.
             */
            yaw_drift_deg: number;
        };
        /**
         * @description Flight-phase codes of the telemetry.
         * @enum {string}
         */
        FlapperPhase: "takeoff" | "hover" | "altitude_step" | "position_step" | "land" | "climb" | "flip" | "recover" | "landed";
        /** @description A flight plan. */
        FlapperPlan: {
            segments: components["schemas"]["PlanSegment"][];
            /** @description Where the robot starts (n3 = 0: on the ground), m. */
            start_m?: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description The plan's yaw ψ_d (used by the `hold` yaw mode and flips), rad.
             */
            yaw_rad?: number;
        };
        /** @description The flapping-wing plant's settings. */
        FlapperPlantConfig: {
            /** @description Wing drag and yaw damping on (the seed's model (6.1)–(6.3) has none). */
            aero_damping?: boolean;
            /**
             * Format: double
             * @description Pitch oscillation amplitude of a free body at the flapping frequency, deg.
             */
            body_oscillation_deg?: number;
            /** Format: double */
            gravity_m_s2?: number;
            /** @description Drive limits on (v_i in [0, v_max], the offset in ±v_o,max). */
            saturate?: boolean;
            tether?: components["schemas"]["TetherConfig"];
            /** @description Constant body torque (manufacturing mis-trim), N·m. */
            torque_bias_nm?: [
                number,
                number,
                number
            ];
        };
        /** @description One shipped flapping-wing preset. */
        FlapperPreset: {
            config: components["schemas"]["FlapperConfig"];
            description: string;
            id: string;
            title: string;
        };
        /** @description The output of one flapping-wing simulation. */
        FlapperRun: {
            /** @description Names of the drive channels in use. */
            channels: string[];
            config: components["schemas"]["FlapperConfig"];
            controller: string;
            exit: components["schemas"]["FlapperExit"];
            feasibility: components["schemas"]["FlapperFeasibility"];
            /** @description Always `"simulation"`. */
            kind: string;
            metrics: components["schemas"]["FlapperMetrics"];
            phases: components["schemas"]["FlapperSpan"][];
            /**
             * Format: double
             * @description The physics (RK4) rate the run used, Hz.
             */
            physics_rate_hz: number;
            /** Format: int32 */
            schema_version: number;
            telemetry: components["schemas"]["FlapperTelemetry"];
            vehicle: components["schemas"]["Flapper"];
        };
        /** @description One kind of flight-plan segment. */
        FlapperSegmentInfo: {
            kind: string;
            label: string;
            settings: components["schemas"]["SettingInfo"][];
        };
        /** @description Loop rates of a flapping-wing run. */
        FlapperSimSettings: {
            /**
             * Format: double
             * @description Controller rate, Hz (the seed: 2 kHz); divides the physics rate.
             */
            control_rate_hz?: number;
            /**
             * Format: double
             * @description RK4 rate, Hz: at least 20 steps per flapping cycle; 0 picks the
             *     smallest multiple of the control rate that gives 20 (Bee+ at 100 Hz
             *     and 2 kHz control: 2 kHz; RoboBee at 120 Hz: 4 kHz).
             */
            physics_rate_hz?: number;
            /**
             * Format: double
             * @description Telemetry rate, Hz; divides the physics rate.
             */
            telemetry_rate_hz?: number;
        };
        /** @description Body of `POST /api/flapping/simulate`. */
        FlapperSimulateRequest: {
            /** @description A `FlapperConfig`. */
            config: components["schemas"]["FlapperConfig"];
            /**
             * @description Downsample the telemetry to at most this many samples (2 to the
             *     server's limit); the metrics come from the full-rate run.
             */
            max_points?: number | null;
        };
        /** @description The answer: the run, with the full telemetry's length when downsampled. */
        FlapperSimulateResponse: components["schemas"]["FlapperRun"] & {
            /**
             * @description Samples of the full-rate telemetry (more than `telemetry.t_s` when
             *     `max_points` downsampled it).
             */
            telemetry_samples: number;
        };
        /** @description A phase span. */
        FlapperSpan: {
            /** Format: double */
            end_s: number;
            label: string;
            phase: components["schemas"]["FlapperPhase"];
            /** Format: double */
            start_s: number;
        };
        /** @description A flapping-wing robot by shipped id or written out in full. */
        FlapperSpec: string | components["schemas"]["FlapperFile"];
        /**
         * @description Time series at the telemetry rate, column-oriented (all of one length).
         *     Zero-order hold: the state at t_s, the inputs held over the next step.
         */
        FlapperTelemetry: {
            /** @description 1 where the drive limit clipped the channel. */
            drive_clipped: number[][];
            /** @description Drive of each channel ([`FlapperRun::channels`]), V. */
            drive_v: number[][];
            /** @description Z-Y-X Euler angles of the desired attitude q_d, rad. */
            euler_d_rad: number[][];
            /** @description Z-Y-X Euler angles [roll, pitch, yaw] of the true attitude, rad. */
            euler_rad: number[][];
            /** @description True ω in B, rad/s. */
            omega_body_rad_s: number[][];
            /** @description ω̂ from the filter (6.14), rad/s. */
            omega_est_rad_s: number[][];
            /** @description [`FlapperPhase::code`]. */
            phase: number[];
            /** @description Position as the motion capture gave it to the controller, m. */
            pos_measured_m: number[][];
            /** @description Reference r_d of (6.9), m. */
            pos_ref_m: number[][];
            /** @description True position in N, m. */
            pos_world_m: number[][];
            /** @description Attitude quaternion (body to world), scalar first. */
            q_world_from_body: number[][];
            t_s: number[];
            thrust_applied_n: number[];
            thrust_cmd_n: number[];
            torque_applied_nm: number[][];
            torque_cmd_nm: number[][];
            vel_world_m_s: number[][];
        };
        /** @description One shipped robot. */
        FlapperVehicleInfo: {
            /** @description Names of the drive channels (telemetry `drive_v` order). */
            channels: string[];
            /** @description The controllers with their defaults for this robot. */
            controllers: components["schemas"]["ControllerInfo"][];
            id: string;
            /**
             * Format: double
             * @description Derived constants: k_f and k_s of (6.4), N/V; weight, N; most lift
             *     over weight; physics rate the defaults use, Hz.
             */
            k_f_n_per_v: number;
            /** Format: double */
            k_s_n_per_v: number;
            /** Format: double */
            lift_to_weight: number;
            name: string;
            quantities: components["schemas"]["QuantityInfo"][];
            /** Format: double */
            weight_n: number;
            /** Format: int32 */
            wings: number;
        };
        /** @description The answer of `GET /api/flapping`. */
        FlappingCatalogue: components["schemas"]["FlapperCatalog"] & {
            /** @description Why no certificate is offered for these controllers. */
            certificate: string;
            presets: components["schemas"]["FlapperPreset"][];
        };
        /** @description The phase schedule (MODEL.md §2.4). */
        FlightPlan: {
            /**
             * Format: double
             * @description Climb duration, s.
             */
            climb_s?: number;
            /**
             * Format: double
             * @description Collective thrust during the climb as a fraction of the maximum.
             */
            climb_thrust_fraction?: number;
            /**
             * Format: int32
             * @description Number of maneuvers flown in a row.
             */
            consecutive?: number;
            /**
             * Format: double
             * @description DR-1 duration (aerobatic controller with ω_d = 0), s.
             */
            dr1_s?: number;
            /**
             * Format: double
             * @description Hover before the first climb, s.
             */
            hover_s?: number;
            /**
             * Format: double
             * @description DR-2 duration before the next climb (or the end of the run), s.
             */
            settle_s?: number;
            /**
             * Format: double
             * @description Hover altitude at the start, and the altitude DR-2 returns to, m.
             */
            start_altitude_m?: number;
        };
        /**
         * @description A flip attempt: climb with a set thrust (level attitude), rotate by the
         *     speed profile with a set thrust, then recover to the point held before.
         */
        Flip: {
            /** Format: double */
            climb_s: number;
            /** Format: double */
            climb_thrust_fraction: number;
            /** Format: double */
            flip_thrust_fraction: number;
            /** Format: double */
            recover_s: number;
            rotation: components["schemas"]["SubRotation"];
        };
        /** @description One flip attempt's outcome. */
        FlipOutcome: {
            /**
             * Format: double
             * @description ∫ ω·a_f dt over the rotation, rad.
             */
            achieved_angle_rad: number;
            /**
             * Format: double
             * @description Lowest altitude from the climb to the end of the recovery, m.
             */
            lowest_altitude_m: number;
            /**
             * @description Airborne at the end of the recovery, within 5 cm of the held point and
             *     tilted less than 15°.
             */
            recovered: boolean;
            /** @description Plan segment of the flip. */
            segment: number;
            /**
             * Format: double
             * @description The profile's total angle, rad.
             */
            target_angle_rad: number;
        };
        /** @description Body of `POST /api/presets/{id}/fork`. */
        ForkBody: {
            /**
             * Format: int64
             * @description Revision forked (default: the current one).
             */
            revision?: number | null;
            /** @description Title of the fork (default: the original's title with " (fork)"). */
            title?: string | null;
        };
        /** @description Where a fork came from. */
        ForkRef: {
            id: string;
            /** Format: int64 */
            revision: number;
        };
        /**
         * @description How results travel: JSON text frames, or binary frames
         *     ([`super::binary`]) with the columns as little-endian typed arrays.
         * @enum {string}
         */
        Format: "json" | "binary";
        /** @description The fixed parameters `(k_I, λ, γ)` of one sub-problem (one grid point). */
        GainPoint: {
            /**
             * Format: double
             * @description `γ`, 1/s.
             */
            gamma_per_s: number;
            /** @description Diagonal of `K_I`, N·m·s²/rad. */
            k_i: number[];
            /**
             * Format: double
             * @description `λ`, 1/s.
             */
            lambda_per_s: number;
        };
        /** @description One named set of gains of one controller kind. */
        GainSet: {
            /** @description The whole controller configuration for the vehicle asked about. */
            config: components["schemas"]["ControllerConfig"];
            /** @description The controller kind. */
            kind: string;
            /** @description `"default"` or the set's own name (`"seed-style"`, `"formula"`). */
            name: string;
            /** @description How the numbers were found, one sentence. */
            source: string;
        };
        /** @description One numeric gain (scalar or per-axis vector) with its unit and allowed range. */
        GainSpec: {
            /** @description Default for the vehicle asked about. */
            default: number[];
            doc: string;
            equation: string;
            /** @description True for a whole number. */
            integer: boolean;
            label: string;
            /** @description 1 for a scalar, 3 for a per-axis diagonal. */
            len: number;
            /** @description True when the gain spans decades and wants a logarithmic slider. */
            log_scale: boolean;
            /** Format: double */
            max: number;
            /** Format: double */
            min: number;
            /** @description True when `min` itself is not allowed. */
            min_exclusive: boolean;
            /** @description Field name in the controller's JSON. */
            name: string;
            unit: string;
        };
        /** @description One `gamma` mode of a map. */
        GammaChoice: {
            doc: string;
            label: string;
            value: components["schemas"]["GammaMode"];
        };
        /**
         * @description How a map treats γ, the rescaling of the filter state in Proposition 2.5
         *     (an analysis freedom, not a gain; the hull checks have none).
         * @enum {string}
         */
        GammaMode: "configured" | "best" | "fixed";
        /** @description Gains of the attitude controller (diagonal, per axis). */
        GeometricGains: {
            /** @description k_Ω, N·m·s/rad (per axis). */
            k_omega: [
                number,
                number,
                number
            ];
            /** @description k_R, N·m/rad (per axis). */
            k_r: [
                number,
                number,
                number
            ];
        };
        /**
         * @description The swept axes: `k_I` (each of the three components over the same axis),
         *     `λ`, `γ`.
         */
        GridAxes: {
            /** @description `γ`, 1/s. */
            gamma_per_s: components["schemas"]["Axis"];
            /** @description `k_I,i`, N·m·s²/rad (kg·m²), each component. */
            k_i: components["schemas"]["Axis"];
            /** @description `λ`, 1/s. */
            lambda_per_s: components["schemas"]["Axis"];
        };
        /**
         * @description A sweep grid: a shipped grid name (`table-3-1`), grid TOML text, or the
         *     grid as a JSON object with the TOML schema of docs/lmi.md.
         */
        GridChoice: string | components["schemas"]["GridFile"];
        /** @description A grid file, as written. */
        GridFile: {
            /** @description Bound settings. */
            bounds: components["schemas"]["BoundsSettings"];
            /** @description Free text: where the numbers come from. */
            description?: string;
            /** @description The swept axes. */
            grid: components["schemas"]["GridAxes"];
            /** @description Short name. */
            name: string;
            /** @description Vehicle inertia and maneuver axis. */
            plant: components["schemas"]["Plant"];
            /** @description Constants of (3.8). */
            subproblem: components["schemas"]["SubproblemSettings"];
            vehicle?: null | components["schemas"]["VehicleInfo"];
        };
        /** @description One shipped grid. */
        GridInfo: {
            description: string;
            name: string;
            /**
             * Format: int64
             * @description Grid points (sub-problems (3.8)).
             */
            points: number;
            /** @description The grid file, TOML. */
            toml: string;
        };
        /** @description `GET /healthz`. */
        Health: {
            /** @description `sqlite` or `postgres`. */
            database: string;
            /** @description `ok`, or `degraded` when the database does not answer. */
            status: string;
            version: string;
        };
        /** @description Hold the current point. */
        Hover: {
            /** Format: double */
            duration_s: number;
        };
        /** @description Result of a hull check. */
        HullCheck: {
            /**
             * @description Both vertices are positive definite with margin
             *     `λ_min > rel_margin · λ_max`, and `Q1 ≻ 0` (and `q3, K4 ≻ 0`).
             */
            certified: boolean;
            /** @description Which precondition failed, if any. */
            detail?: string | null;
            /** @description The two vertices, `ω_min` first. */
            vertices: components["schemas"]["VertexEig"][];
        };
        /** @description Output size in pixels, from [`MIN_SIZE`] to [`MAX_SIZE`] per axis. */
        ImageSize: {
            /** Format: int32 */
            height: number;
            /** Format: int32 */
            width: number;
        };
        /**
         * @description Internal signals of the aerobatic controller, column-oriented: `values[k]`
         *     is the series of `names[k]` sampled at `t_s`. Units are in the names.
         */
        Internals: {
            /** @description Controller name (`Controller::name`). */
            controller: string;
            /** @description Signal names, as `Controller::internal_names`. */
            names: string[];
            /** @description Sample times, s from the run start. */
            t_s: number[];
            /** @description One series per name, each `t_s.len()` long. */
            values: number[][];
        };
        /** @description Progress of a job (from `aerobat_lmi::Progress`). */
        JobProgress: {
            /**
             * Format: int64
             * @description Points of the shard with a row.
             */
            done: number;
            /**
             * Format: double
             * @description Estimated seconds left (`null` while unknown).
             */
            eta_s?: number | null;
            /**
             * Format: double
             * @description Points per second in this run.
             */
            rate_per_s: number;
            /**
             * Format: int64
             * @description Points found done in the existing CSV (a resume after a restart).
             */
            resumed: number;
            /**
             * Format: int64
             * @description Points in the shard.
             */
            total: number;
        };
        /**
         * @description Where a job is.
         * @enum {string}
         */
        JobStatus: "queued" | "running" | "done" | "cancelled" | "failed";
        /** @description Descend to the ground over `duration_s`; the wings stop at touchdown. */
        Land: {
            /** Format: double */
            duration_s: number;
            /**
             * Format: double
             * @description Time after the descent for the robot to settle, s.
             */
            idle_s?: number;
        };
        /** @description Which parts of the scene to draw. All on by default. */
        Layers: {
            /**
             * @description Body axes b1 (red), b2 (green), b3 (blue).
             * @default true
             */
            body_axes: boolean;
            /**
             * @description Ground grid at n3 = 0 with scale numbers in metres.
             * @default true
             */
            grid: boolean;
            /**
             * @description Colour legend, grid spacing and vehicle scale note.
             * @default true
             */
            legend: boolean;
            /**
             * @description Per-rotor thrust arrows along b3, length ∝ thrust.
             * @default true
             */
            thrust: boolean;
            /**
             * @description Trajectory tube (and its shadow on the ground).
             * @default true
             */
            trajectory: boolean;
            /**
             * @description Vehicle mesh at the pose time(s).
             * @default true
             */
            vehicle: boolean;
        };
        /** @description One shipped preset of `assets/presets/`. */
        LibraryPreset: {
            /** @description A `RunConfig`. */
            config: components["schemas"]["RunConfig"];
            description: string;
            /** @description The file stem, e.g. `triple-flip`. */
            id: string;
            title: string;
        };
        /** @description Gains of (2.12), diagonal matrices as vectors. */
        LinearGains: {
            /** @description K_I = diag(k_I), N·m·s²/rad = kg·m² (torque per angular-acceleration error). */
            k_i: [
                number,
                number,
                number
            ];
            /** @description K_P = diag(k_P), N·m·s/rad (torque per angular-velocity error). */
            k_p: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Filter pole λ, 1/s.
             */
            lambda_per_s: number;
        };
        /** @description A message from the server. */
        LiveReply: {
            /**
             * Format: double
             * @description Server time from receiving the request to the result, ms.
             */
            elapsed_ms: number;
            /** Format: int64 */
            id: number;
            run: components["schemas"]["CompactRun"];
            /** @enum {string} */
            type: "result";
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        } | {
            error: components["schemas"]["ErrorDetail"];
            /** Format: int64 */
            id?: number | null;
            /** @enum {string} */
            type: "error";
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        } | {
            /** Format: int64 */
            id: number;
            /** @enum {string} */
            type: "pong";
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        } | {
            /** Format: int64 */
            id: number;
            /** @enum {string} */
            type: "superseded";
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        };
        /**
         * @description A message from the client. Every accepted `config` or `patch` asks for a
         *     run; a newer one supersedes every older one not yet answered.
         */
        LiveRequest: {
            /** @description A `RunConfig`. */
            config: components["schemas"]["RunConfig"];
            format?: null | components["schemas"]["Format"];
            /**
             * Format: int64
             * @description The client's number for the request, echoed in its answer.
             */
            id: number;
            /**
             * @description Most samples per column (2 to the server's limit; kept for the
             *     connection; default 2000).
             */
            max_points?: number | null;
            /** @enum {string} */
            type: "config";
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        } | {
            format?: null | components["schemas"]["Format"];
            /**
             * Format: int64
             * @description The client's number for the request, echoed in its answer.
             */
            id: number;
            /** @description As in `config`. */
            max_points?: number | null;
            /** @description The merge patch (an object; `null` removes a member). */
            patch: {
                [key: string]: unknown;
            };
            /** @enum {string} */
            type: "patch";
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        } | {
            /**
             * Format: int64
             * @description Echoed in the `pong`.
             */
            id: number;
            /** @enum {string} */
            type: "ping";
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        };
        /** @description Gains of (5.18) and its update laws. */
        LyapunovGains: {
            /**
             * Format: double
             * @description Initial â = θ̂_a1 and b̂ = θ̂_b1 (θ̂_a2,3 = θ̂_b2,3 = 0), 1/s.
             */
            a_initial: number;
            /**
             * Format: double
             * @description â ≥ a_min, b̂ ≥ b_min, 1/s.
             */
            a_min: number;
            axes?: components["schemas"]["Axes"];
            /** Format: double */
            b_initial: number;
            /** Format: double */
            b_min: number;
            /**
             * @description ω̇ estimator of the torque observer; without the field the filtered
             *     derivative (the §8 default, which is what `observer_param` of the
             *     catalogue is for).
             */
            differentiator?: components["schemas"]["Differentiator"];
            /**
             * Format: double
             * @description ε1 of ψ1, s/rad; ε2 of ψ2, s²/rad.
             */
            eps1: number;
            /** Format: double */
            eps2: number;
            /** @description Γ_a = diag(γ_a) for the components [1, ψ1, ψ2] of φ. */
            gamma_a: [
                number,
                number,
                number
            ];
            /** @description Γ_b = diag(γ_b). */
            gamma_b: [
                number,
                number,
                number
            ];
            /** @description K1, N·m·s/rad. */
            k1: [
                number,
                number,
                number
            ];
            /** @description K2, N·m/rad. */
            k2: [
                number,
                number,
                number
            ];
            /** @description K3, 1/s. */
            k3: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description λ, 1/s.
             */
            lambda_per_s: number;
            /**
             * Format: double
             * @description Levant's L (rad/s³), the second-order Levant's L (rad/s⁴) or the
             *     filtered derivative's η (1/s, at most 10⁴).
             */
            observer_param: number;
            /** @description Box clipping (default) or the sets S1, S2 of (5.24)–(5.25). */
            projection?: components["schemas"]["Projection"];
            /**
             * Format: int32
             * @description Exponent n of (5.24)–(5.25) (g uses the power 2n).
             */
            projection_n?: number;
            /** @description Q2⁻¹, N·m/rad (> 0: Q2 weights z in V1). */
            q2_inv: [
                number,
                number,
                number
            ];
            theta_a_max: [
                number,
                number,
                number
            ];
            /** @description Box of θ_a = [θ1, θ2, θ3] and θ_b = [θ4, θ5, θ6]. */
            theta_a_min: [
                number,
                number,
                number
            ];
            theta_b_max: [
                number,
                number,
                number
            ];
            theta_b_min: [
                number,
                number,
                number
            ];
        };
        /** @description A maneuver as written in a preset. */
        Maneuver: {
            name: string;
            segments: components["schemas"]["SubRotation"][];
        };
        /**
         * @description Figures of one maneuver of a run. ρ and its forms integrate over the
         *     window `[t0_s, tf_s]` ([`RhoWindow`]: the maneuver by default, or the
         *     maneuver and DR-1); the peaks |e_ω| and Θ are taken over the aerobatic
         *     phases (maneuver and DR-1) whatever the window.
         */
        ManeuverMetrics: {
            /**
             * Format: double
             * @description Altitude at the start of the maneuver minus the lowest altitude before
             *     the vehicle climbs again in DR-2, m.
             */
            altitude_lost_m: number;
            /**
             * Format: double
             * @description max |e_ω|₂ over the maneuver and DR-1, rad/s.
             */
            e_omega_max_rad_s: number;
            /** Format: int32 */
            index: number;
            /**
             * Format: double
             * @description Lowest altitude from the maneuver start to the end of DR-2, m.
             */
            min_altitude_m: number;
            /**
             * Format: double
             * @description Discrete form (4.48): Σ_k |e_ω(k)|₂ T_c over the control samples, using the
             *     gyro-independent true ω, rad.
             */
            rho_discrete_rad: number;
            /**
             * Format: double
             * @description ρ = ∫|e_ω|₂ dt over the window (2.75), rad — integrated at the physics step.
             */
            rho_rad: number;
            /**
             * Format: double
             * @description RMS form (4.49): (∫|e_ω|₂² dt)^{1/2}, rad·s^{-1/2}.
             */
            rho_rms: number;
            /**
             * Format: double
             * @description Time from the start of DR-2 until the vehicle is back in hover
             *     (see [`SETTLE_DEFINITION`]), s; `None` if it never settled.
             */
            settle_time_s?: number | null;
            /**
             * Format: double
             * @description Start of the maneuver phase, s: the start of the ρ window.
             */
            t0_s: number;
            /**
             * Format: double
             * @description End of the ρ window, s: the end of the maneuver, or of DR-1 with
             *     `rho_window: "maneuver_dr1"`.
             */
            tf_s: number;
            /**
             * Format: double
             * @description max Θ over the maneuver and DR-1 (2.70), rad.
             */
            theta_max_rad: number;
        };
        /** @description Strictness margins of the re-verification, SI units. */
        Margins: {
            /**
             * Format: double
             * @description `λ_min(P_z)` must exceed this, kg·m². Default 1e-12 (1e-7 of a
             *     Crazyflie's inertia).
             */
            inertia_kg_m2: number;
            /**
             * Format: double
             * @description `λ_min` of (2.41)–(2.43) must exceed this, kg·m²/s. Default 1e-10.
             */
            rate_kg_m2_s: number;
        };
        /** @description Figures of a whole run. */
        Metrics: {
            /**
             * Format: double
             * @description Largest altitude lost in any maneuver, m.
             */
            altitude_lost_m: number;
            /**
             * @description Time each axis [f, τ1, τ2, τ3] of the wrench acting on the body
             *     missed the command because of the rotor limits, s: the control
             *     ticks on which the clipped allocation's wrench differs from the
             *     command on that axis ([`AXIS_SATURATION_DEFINITION`]). All zero
             *     with `plant.saturate: false`. A run written before the field existed
             *     reads zeros.
             */
            axis_saturated_s?: number[];
            crashed: boolean;
            /**
             * Format: double
             * @description Simulated time, s.
             */
            duration_s: number;
            /**
             * Format: double
             * @description Largest |e_ω| of any maneuver, rad/s.
             */
            e_omega_max_rad_s: number;
            /** @description Always `"simulation"`. */
            kind: string;
            maneuvers: components["schemas"]["ManeuverMetrics"][];
            /**
             * Format: double
             * @description Lowest altitude of the whole run, m.
             */
            min_altitude_m: number;
            /** @description Time each rotor's command was clipped by the allocator, s. */
            motor_saturated_s: number[];
            /**
             * Format: double
             * @description Mean of the discrete form (4.48), rad.
             */
            rho_discrete_rad: number;
            /**
             * Format: double
             * @description Mean over the maneuvers flown of ρ (2.75), rad.
             */
            rho_rad: number;
            /**
             * Format: double
             * @description Mean over the maneuvers flown of the RMS form (4.49).
             */
            rho_rms: number;
            /**
             * @description The window ρ and its forms integrate over (`metrics.rho_window` of
             *     the configuration). A run written before the field existed was
             *     integrated over the maneuver and DR-1, and reads so.
             */
            rho_window?: components["schemas"]["RhoWindow"];
            /**
             * Format: double
             * @description Largest Θ of any maneuver, rad.
             */
            theta_max_rad: number;
        };
        /** @description How the figures of merit are defined (`metrics` of a run configuration). */
        MetricsSettings: {
            /**
             * @description The window of ρ (2.75), (4.48) and (4.49), per maneuver; default the
             *     maneuver itself.
             */
            rho_window?: components["schemas"]["RhoWindow"];
        };
        /** @description Motion-capture and estimation settings. */
        MocapConfig: {
            /**
             * Format: double
             * @description Attitude noise per sample and axis (small rotation), rad.
             */
            attitude_noise_rad?: number;
            /** @description Perfect sensing: the true pose and rates, no latency (analysis runs). */
            ideal?: boolean;
            /**
             * Format: double
             * @description From the pose to the controller's sample, s.
             */
            latency_s?: number;
            /**
             * Format: double
             * @description μ of the angular-velocity filter (6.14), rad/s.
             */
            mu_rad_s?: number;
            /**
             * Format: double
             * @description μ of the velocity filter (the same form on the position), rad/s.
             */
            mu_velocity_rad_s?: number;
            /**
             * Format: double
             * @description Position noise per sample and axis, m.
             */
            position_noise_m?: number;
            /**
             * Format: double
             * @description Sample rate of the motion capture, Hz.
             */
            rate_hz?: number;
        };
        /** @description Gains of (5.36), the filters and the RLS. */
        ModularGains: {
            /** Format: double */
            a_initial: number;
            /** Format: double */
            a_min: number;
            axes?: components["schemas"]["Axes"];
            /** Format: double */
            b_initial: number;
            /** Format: double */
            b_min: number;
            /**
             * Format: double
             * @description Forgetting β, 1/s, and bound R0 on tr Γ.
             */
            beta: number;
            /**
             * Format: double
             * @description c0, 1/s: pole of the x-swapping filters.
             */
            c0: number;
            /** @description ω̇ estimator of the torque observer (filtered derivative without the field). */
            differentiator?: components["schemas"]["Differentiator"];
            /** Format: double */
            eps1: number;
            /** Format: double */
            eps2: number;
            /**
             * Format: double
             * @description Initial Γ = γ0 I (scaled parameters).
             */
            gamma0: number;
            k1: [
                number,
                number,
                number
            ];
            k2: [
                number,
                number,
                number
            ];
            /** @description K4, 1/s (torque-error gain of ξ). */
            k4: [
                number,
                number,
                number
            ];
            /** Format: double */
            lambda_per_s: number;
            /**
             * Format: double
             * @description ν of the RLS normalisation.
             */
            nu: number;
            /**
             * Format: double
             * @description L (rad/s³ or rad/s⁴) or η (1/s, at most 10⁴), as for [`super::LyapunovGains`].
             */
            observer_param: number;
            /** @description Q2⁻¹, N·m/rad (> 0). */
            q2_inv: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description q3, 1/s: nonlinear-damping gain.
             */
            q3: number;
            /** Format: double */
            r0: number;
            theta_a_max: [
                number,
                number,
                number
            ];
            theta_a_min: [
                number,
                number,
                number
            ];
            theta_b_max: [
                number,
                number,
                number
            ];
            theta_b_min: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Torque scale τ_s / J_ii, rad/s².
             */
            torque_scale: number;
        };
        /** @description The Monte Carlo table. */
        MonteCarlo: {
            /** Format: int32 */
            draws: number;
            /** @description Always `"simulation"`: model truths drawn from an uncertainty set. */
            kind: string;
            maneuver: string;
            plant: string;
            results: components["schemas"]["MonteCarloResult"][];
            /** @description The window ρ integrates over (`metrics.rho_window`). */
            rho_window: components["schemas"]["RhoWindow"];
            /**
             * Format: int64
             * @description Seed of the truth draws; draw k flies with sensor seed `seed + k`.
             */
            seed: number;
            /** @description The truths drawn, in order. */
            truths: components["schemas"]["TruthConfig"][];
            /** @description Title of the uncertainty set drawn from. */
            uncertainty: string;
        };
        /** @description One controller over the N truths. */
        MonteCarloResult: {
            controller: string;
            /**
             * Format: double
             * @description crashes / flights.
             */
            crash_rate: number;
            /**
             * Format: int32
             * @description Flights that ended on the ground.
             */
            crashes: number;
            /** Format: int32 */
            flights: number;
            /** @description The gain set flown, as the bake-off's `gains` (control/gain_sets.rs). */
            gains: string;
            /** @description Where those gains come from, as the bake-off's `gains_source`. */
            gains_source: string;
            rho_rad?: null | components["schemas"]["Quantiles"];
            /**
             * @description ρ of every flight in draw order, rad (`null` for a crashed one): the
             *     distribution the plots show.
             */
            rho_samples_rad: (number | null)[];
        };
        /** @description The allowed and default number of nodes per axis. */
        NodeRange: {
            default: number;
            max: number;
            min: number;
        };
        /**
         * @description Whether the seed's ordering holds in ours.
         * @enum {string}
         */
        Ordering: "holds" | "fails" | "reference" | "undecided";
        /**
         * @description One flight phase.
         * @enum {string}
         */
        Phase: "hover" | "climb" | "maneuver" | "dr1" | "dr2";
        /** @description A contiguous stretch of one flight phase. */
        PhaseSpan: {
            /** Format: double */
            end_s: number;
            /**
             * Format: int32
             * @description Index of the maneuver in a consecutive series (0-based).
             */
            maneuver_index: number;
            phase: components["schemas"]["Phase"];
            /** Format: double */
            start_s: number;
        };
        /** @description One segment of a plan. */
        PlanSegment: {
            /** Format: double */
            altitude_m: number;
            /** Format: double */
            duration_s: number;
            /** @enum {string} */
            kind: "takeoff";
        } | {
            /** Format: double */
            duration_s: number;
            /** @enum {string} */
            kind: "hover";
        } | {
            /** Format: double */
            delta_m: number;
            /** Format: double */
            hold_s: number;
            /** @enum {string} */
            kind: "altitude_step";
            /** Format: double */
            ramp_s?: number;
        } | {
            delta_m: [
                number,
                number
            ];
            /** Format: double */
            hold_s: number;
            /** @enum {string} */
            kind: "position_step";
            /** Format: double */
            ramp_s?: number;
        } | {
            /** Format: double */
            duration_s: number;
            /**
             * Format: double
             * @description Time after the descent for the robot to settle, s.
             */
            idle_s?: number;
            /** @enum {string} */
            kind: "land";
        } | {
            /** Format: double */
            climb_s: number;
            /** Format: double */
            climb_thrust_fraction: number;
            /** Format: double */
            flip_thrust_fraction: number;
            /** @enum {string} */
            kind: "flip";
            /** Format: double */
            recover_s: number;
            rotation: components["schemas"]["SubRotation"];
        };
        /** @description The vehicle and maneuver a sweep is for. */
        Plant: {
            /** @description Body-fixed flip axis (normalised here). */
            flip_axis: number[];
            /** @description Diagonal of `J`, kg·m². */
            inertia_kg_m2: number[];
            /**
             * Format: double
             * @description Smallest reference speed of the maneuver, rad/s (0 for a flip).
             */
            omega_min_rad_s?: number;
        };
        /** @description Whether the maneuver flown for ρ_sim is the one the grid certifies. */
        PlantCheck: {
            /** @description The run went ahead although they differ (`--force-plant-mismatch`). */
            forced: boolean;
            /** @description The maneuver checked (file or preset name). */
            maneuver: string;
            /** @description One sentence for a reader. */
            message: string;
            /** @description Fields that differ (empty: it matches). */
            mismatches: components["schemas"]["PlantMismatch"][];
        };
        /** @description Physical settings of the truth plant. */
        PlantConfig: {
            actuator?: components["schemas"]["ActuatorConfig"];
            /** Format: double */
            air_density_kg_m3?: number;
            /**
             * Format: double
             * @description g, m/s² (the seed uses 9.8).
             */
            gravity_m_s2?: number;
            /**
             * Format: double
             * @description RK4 step, s (default 0.5 ms).
             */
            physics_dt_s?: number;
            /**
             * @description The wrench acting on the body is what the four rotors can deliver:
             *     the ideal and lag truths are driven by the wrench of the allocation
             *     clipped to [0, T_max] (MODEL.md §1, "Mixing"). `false` lets them
             *     apply the command unsaturated (theory demos); the rotor-level truth
             *     always saturates and refuses `false`.
             */
            saturate?: boolean;
            /**
             * Format: double
             * @description Touching the ground faster than this is a crash, m/s.
             */
            touchdown_speed_m_s?: number;
        };
        /**
         * @description One field of the grid's `[plant]` (or bound settings) that the flown
         *     maneuver does not match.
         */
        PlantMismatch: {
            /** @description Grid-file key, e.g. `plant.flip_axis`. */
            field: string;
            /** @description The grid's value. */
            grid: string;
            /** @description The maneuver's value. */
            maneuver: string;
        };
        /** @description The gains of a plotted sweep point. */
        PlotGains: {
            /**
             * Format: double
             * @description `γ`, 1/s.
             */
            gamma_per_s: number;
            /** @description Diagonal of `K_I`, N·m·s²/rad. */
            k_i: [
                number,
                number,
                number
            ];
            /** @description Diagonal of `K_P`, N·m·s/rad. */
            k_p?: [
                number,
                number,
                number
            ] | null;
            /**
             * Format: double
             * @description `λ`, 1/s.
             */
            lambda_per_s: number;
            /**
             * Format: double
             * @description `ω_max`, rad/s.
             */
            omega_max_rad_s?: number | null;
        };
        /** @description One plotted point (an optimal grid point). */
        PlotPoint: {
            /** @description The simulated flight crashed (null without `simulate`). */
            crashed?: boolean | null;
            /** Format: double */
            f0?: number | null;
            /** @description `{k_p, k_i, lambda_per_s, gamma_per_s, omega_max_rad_s}`. */
            gains: components["schemas"]["PlotGains"];
            /** Format: int64 */
            index: number;
            /**
             * Format: double
             * @description ρ_bound (3.2), rad per rad/s of initial error: a bound.
             */
            rho_bound_rad?: number | null;
            /**
             * Format: double
             * @description ρ_sim (2.75), rad: a simulation (null without `simulate`).
             */
            rho_sim_rad?: number | null;
            /**
             * Format: double
             * @description ρ1/ρ2 (1/overshoot²).
             */
            rho1_over_rho2: number;
            /**
             * Format: double
             * @description ρ3/ρ2, 1/s (twice the guaranteed decay rate of (2.63)).
             */
            rho3_over_rho2_per_s: number;
        };
        /** @description The downsampled point cloud. */
        PointsAnswer: {
            /**
             * Format: int64
             * @description Grid index of the best point (smallest f0), if any.
             */
            best_index?: number | null;
            /** @description `sweep_points`. */
            kind: string;
            /** @description Optimal points in the results so far. */
            optimal: number;
            points: components["schemas"]["PlotPoint"][];
            /** @description Points returned. */
            returned: number;
            /** @description Whether `rho_sim_rad` is present (the job flew the points). */
            simulated: boolean;
            status: components["schemas"]["JobStatus"];
        };
        /**
         * @description Outcome class of one sub-problem.
         * @enum {string}
         */
        PointStatus: "optimal" | "screened" | "infeasible" | "not_verified" | "solver_failed";
        /** @description Gains of the attitude law (6.8) shared by both controllers. */
        PositionGains: {
            /** @description K1 of (6.8), N·m (per axis). */
            k1_nm: [
                number,
                number,
                number
            ];
            /** @description K2 of (6.8), N·m·s/rad. */
            k2_nm_s: [
                number,
                number,
                number
            ];
            /** @description K_d of (6.9), N·s/m. */
            kd_n_s_m: [
                number,
                number,
                number
            ];
            /** @description K_i of (6.9), N/(m·s). */
            ki_n_m_s: [
                number,
                number,
                number
            ];
            /** @description K_p of (6.9), N/m. */
            kp_n_m: [
                number,
                number,
                number
            ];
            yaw?: components["schemas"]["YawMode"];
        };
        /** @description Move in the n1–n2 plane by `delta_m` over `ramp_s`, then hold for `hold_s`. */
        PositionStep: {
            delta_m: [
                number,
                number
            ];
            /** Format: double */
            hold_s: number;
            /** Format: double */
            ramp_s?: number;
        };
        /** @description A preset at one revision. */
        Preset: {
            /** @description The `RunConfig`, migrated to the current schema. */
            config: components["schemas"]["RunConfig"];
            created_at: string;
            /**
             * Format: int64
             * @description The latest revision.
             */
            current_revision: number;
            description: string;
            forked_from?: null | components["schemas"]["ForkRef"];
            id: string;
            /**
             * Format: int64
             * @description The revision shown.
             */
            revision: number;
            title: string;
            /** @description When this revision was written. */
            updated_at: string;
        };
        /** @description Body of `POST /api/presets` and `PUT /api/presets/{id}`. */
        PresetBody: {
            /** @description A `RunConfig`. */
            config: components["schemas"]["RunConfig"];
            /** @description At most 10000 characters. */
            description?: string;
            /** @description 1 to 200 characters. */
            title: string;
        };
        /** @description A shipped preset id or a whole `RunConfig`. */
        PresetChoice: string | components["schemas"]["RunConfig"];
        /** @description A preset just created: the owner token is shown once. */
        PresetCreated: components["schemas"]["Preset"] & {
            owner_token: string;
        };
        /** @description A page of search results. */
        PresetList: {
            items: components["schemas"]["PresetSummary"][];
            /** Format: int64 */
            limit: number;
            /** Format: int64 */
            offset: number;
            /** Format: int64 */
            total: number;
        };
        /** @description A preset without its configuration (search results). */
        PresetSummary: {
            created_at: string;
            description: string;
            forked_from?: null | components["schemas"]["ForkRef"];
            id: string;
            /** Format: int64 */
            revision: number;
            title: string;
            updated_at: string;
        };
        /** @description The body-frame reference sampled over the maneuver. */
        Profile: {
            /** @description ω̇_d per body axis, rad/s². */
            omega_d_dot_rad_s2: number[][];
            /** @description ω_d per body axis `[b1[], b2[], b3[]]`, rad/s. */
            omega_d_rad_s: number[][];
            segments: components["schemas"]["SegmentInfo"][];
            t_s: number[];
        };
        /**
         * @description Which parameter set the Lyapunov design projects onto.
         * @enum {string}
         */
        Projection: "box" | "superellipsoid";
        /** @description Mean and percentiles of one figure over a sample. */
        Quantiles: {
            /** Format: double */
            mean: number;
            /** Format: double */
            p5: number;
            /** Format: double */
            p50: number;
            /** Format: double */
            p95: number;
        };
        /** @description A scalar with its unit and where it comes from. */
        Quantity: {
            source: string;
            unit: string;
            /** Format: double */
            value: number;
        };
        /** @description A 3-vector with its unit and where it comes from. */
        Quantity3: {
            source: string;
            unit: string;
            value: [
                number,
                number,
                number
            ];
        };
        /** @description One quantity of a vehicle file, with its value and source. */
        QuantityInfo: components["schemas"]["SettingInfo"] & {
            /**
             * @description Where the value comes from (the seed, a cited paper, "estimate",
             *     "assumed").
             */
            source: string;
        };
        /**
         * @description Spearman's rank correlation between `rho_bound_rad` and one ρ_sim column
         *     over the optimal rows with a finite value in both.
         */
        RankCorrelation: {
            /** @description The ρ_sim column (a simulation), e.g. `rho_sim_rad`. */
            column: string;
            /**
             * Format: int64
             * @description Of those, flights that crashed (`crashed` column `true`).
             */
            crashed?: number;
            /**
             * Format: int64
             * @description Rows used.
             */
            n: number;
            /** @description The plant that column was flown on (set by the caller that flew it). */
            plant?: string | null;
            /**
             * Format: double
             * @description Spearman's ρ (ties get average ranks); `None` with fewer than two
             *     rows or a constant column.
             */
            spearman?: number | null;
        };
        /** @description One axis of a computed map. */
        RegionAxis: {
            field: string;
            /** Format: double */
            hi: number;
            label: string;
            /** Format: double */
            lo: number;
            scale: components["schemas"]["AxisScale"];
            unit: string;
            /** @description The `n` node values, `lo` first and `hi` last. */
            values: number[];
        };
        /**
         * @description One node of a map: what [`certify_run`] answers for the configuration
         *     with the two fields set to `(x, y)`.
         */
        RegionCell: {
            /** @description The block (or hull vertex) that binds, where not certified. */
            binding_block?: string | null;
            /** @description Every sub-rotation certified (Proposition 2.5) or its hull check holds. */
            certified: boolean;
            /**
             * Format: double
             * @description Guaranteed decay rate `ρ3/(2ρ2)` of (2.63) of the worst sub-rotation,
             *     1/s (certified linear nodes).
             */
            decay_rate_per_s?: number | null;
            /**
             * @description Why this node has no answer (a configuration the setting ranges allow
             *     but the maneuver or certificate refuses).
             */
            error?: string | null;
            ix: number;
            iy: number;
            /** @description Refinement level the node was computed in (0 = coarsest). */
            level: number;
            /**
             * Format: double
             * @description Diagnosis margin `t` (uncertified linear nodes) or the hull check's
             *     relative margin (hull designs).
             */
            margin?: number | null;
            /**
             * Format: double
             * @description `ρ_bound` (3.2), rad (certified linear nodes).
             */
            rho_bound_rad?: number | null;
            /** Format: double */
            x: number;
            /** Format: double */
            y: number;
        };
        /** @description A batch of computed nodes. */
        RegionCells: {
            cells: components["schemas"]["RegionCell"][];
            done_cells: number;
            level: number;
            stride: number;
            total_cells: number;
        };
        /** @description Node counts of a map. */
        RegionCounts: {
            cells: number;
            certified: number;
            errors: number;
        };
        /** @description The configured values of the two fields, and their certificate. */
        RegionCurrent: {
            certified: boolean;
            /** Format: double */
            decay_rate_per_s?: number | null;
            /** Format: double */
            x: number;
            /** Format: double */
            y: number;
        };
        /** @description The error reply of the region socket. */
        RegionError: {
            error: components["schemas"]["ErrorDetail"];
            /** @description Always `error`. */
            type: string;
        };
        /**
         * @description The progress of a map, in order: `start`, then `cells` batches and a
         *     `level` after each level, then `done` with the whole map.
         */
        RegionEvent: (components["schemas"]["RegionStart"] & {
            /** @enum {string} */
            type: "start";
        }) | (components["schemas"]["RegionCells"] & {
            /** @enum {string} */
            type: "cells";
        }) | (components["schemas"]["RegionLevel"] & {
            /** @enum {string} */
            type: "level";
        }) | (components["schemas"]["RegionMap"] & {
            /** @enum {string} */
            type: "done";
        });
        /** @description One parameter a map can vary, as the configuration holds it. */
        RegionField: {
            /** @description Field path, e.g. `controller.k_i[0]`. */
            field: string;
            label: string;
            /** @description A logarithmic axis suits it. */
            log: boolean;
            /** Format: double */
            max: number;
            /**
             * Format: double
             * @description Allowed range (the setting's own).
             */
            min: number;
            /** @description `min` itself excluded. */
            min_exclusive: boolean;
            /** @description Unit ("" for dimensionless). */
            unit: string;
            /**
             * Format: double
             * @description The configured value (defaults filled in).
             */
            value: number;
            /**
             * @description The value is a number of the configuration document at `field` (a
             *     front end can write a node's value there); `false` for
             *     [`INERTIA_SCALE`], which scales the resolved vehicle.
             */
            writable: boolean;
        };
        /** @description The γ of a map's certificates. */
        RegionGamma: {
            /**
             * Format: double
             * @description The γ of every node, 1/s (`None`: each node's best, or no γ for a hull check).
             */
            gamma_per_s?: number | null;
            mode: components["schemas"]["GammaMode"];
        };
        /** @description A refinement level is complete: the boundary on its subgrid. */
        RegionLevel: {
            contour: number[][][];
            level: number;
            stride: number;
        };
        /** @description A finished map. */
        RegionMap: {
            /** @description `n × n` nodes, row-major: index `iy · n + ix`. */
            cells: components["schemas"]["RegionCell"][];
            /** @description The certified boundary ([`contour`]). */
            contour: number[][][];
            controller: string;
            counts: components["schemas"]["RegionCounts"];
            current: components["schemas"]["RegionCurrent"];
            /**
             * Format: double
             * @description `|e_ω(t0)|` of the bounds, rad/s.
             */
            e0_rad_s: number;
            /**
             * Format: double
             * @description Wall time of the computation, ms.
             */
            elapsed_ms: number;
            gamma: components["schemas"]["RegionGamma"];
            /** @description Always [`KIND`]: bounds, not simulations. */
            kind: string;
            /** @description `proposition_2_5`, `hull_4_26_4_27` or `hull_5_40`. */
            method: string;
            n: number;
            x: components["schemas"]["RegionAxis"];
            y: components["schemas"]["RegionAxis"];
        };
        /** @description What the socket sends: an event of the map `id`, or an error. */
        RegionReply: components["schemas"]["RegionReplyBody"] & {
            /**
             * Format: int64
             * @description The request's `id` (null when it gave none or was unreadable).
             */
            id?: number | null;
        };
        /** @description The `type`-tagged body of a [`RegionReply`]. */
        RegionReplyBody: components["schemas"]["RegionEvent"] | components["schemas"]["RegionError"];
        /** @description Body of `POST /api/region` (and each message of `GET /api/region/ws`). */
        RegionRequest: {
            /** @description A `RunConfig`, as for `POST /api/simulate`. */
            config: components["schemas"]["RunConfig"];
            /**
             * Format: double
             * @description `|e_ω(t0)|` of the bounds, rad/s (0 to 100, default 1).
             */
            e0_rad_s?: number | null;
            gamma?: null | components["schemas"]["GammaMode"];
            /**
             * Format: double
             * @description γ when `gamma` is `fixed`, 1/s.
             */
            gamma_per_s?: number | null;
            /**
             * Format: int64
             * @description WebSocket only: echoed in every reply to this request.
             */
            id?: number | null;
            /** @description Nodes per axis, 2 to 100 (default 50). */
            n?: number | null;
            x: components["schemas"]["AxisSpec"];
            y: components["schemas"]["AxisSpec"];
        };
        /** @description What a map announces before its first node. */
        RegionStart: {
            controller: string;
            current: components["schemas"]["RegionCurrent"];
            gamma: components["schemas"]["RegionGamma"];
            kind: string;
            /** @description Strides of the refinement levels, coarsest first ([`levels`]). */
            levels: number[];
            method: string;
            n: number;
            total_cells: number;
            x: components["schemas"]["RegionAxis"];
            y: components["schemas"]["RegionAxis"];
        };
        /** @description Gains of the six PIDs. */
        RegularGains: {
            /** @description Attitude derivative gains on the body rates, N·m·s/rad. */
            att_kd: [
                number,
                number,
                number
            ];
            /** @description Attitude integral gains, N·m/(rad·s). */
            att_ki: [
                number,
                number,
                number
            ];
            /** @description Attitude proportional gains (roll, pitch, yaw), N·m/rad. */
            att_kp: [
                number,
                number,
                number
            ];
            /** Format: double */
            xy_kd: number;
            /** Format: double */
            xy_ki: number;
            /**
             * Format: double
             * @description Horizontal gains (position error → tilt): rad/m, rad·s/m, rad/(m·s).
             */
            xy_kp: number;
            /** Format: double */
            z_kd: number;
            /** Format: double */
            z_ki: number;
            /**
             * Format: double
             * @description Altitude gains: N/m, N·s/m, N/(m·s).
             */
            z_kp: number;
        };
        /** @description Body of `POST /api/render`: what to fly (`config` or `preset`) and how to draw it. */
        RenderBody: {
            camera?: null | components["schemas"]["CameraSpec"];
            /** @description time | e_omega | phase (default time). */
            color_by?: string | null;
            config?: null | components["schemas"]["RunConfig"];
            /**
             * Format: double
             * @description Last time-lapse pose, s (default: end of the run).
             */
            end_s?: number | null;
            layers?: null | components["schemas"]["Layers"];
            /** @description A stored preset's id or a shipped preset's id (e.g. `triple-flip`). */
            preset?: string | null;
            /**
             * Format: int64
             * @description Revision of the stored preset (default: the current one).
             */
            revision?: number | null;
            size?: null | components["schemas"]["SizeChoice"];
            /**
             * Format: double
             * @description First time-lapse pose, s (default: start of the run).
             */
            start_s?: number | null;
            /**
             * Format: double
             * @description A single frame with the vehicle at this time, s (default: the last sample).
             */
            t_s?: number | null;
            /**
             * Format: int32
             * @description A time-lapse of this many evenly spaced poses (1 to 64) instead of one frame.
             */
            timelapse?: number | null;
            /**
             * Format: double
             * @description Vehicle drawn this many times its size (1 to 200; default: chosen to be visible).
             */
            vehicle_scale?: number | null;
        };
        /** @description The reproduction report's request limits (`GET /api/reproduce`). */
        ReproduceLimits: {
            /**
             * Format: int32
             * @description Seeds per stochastic figure when the request names none.
             */
            default_runs: number;
            /**
             * Format: int32
             * @description Most seeds per stochastic figure.
             */
            max_runs: number;
        };
        /** @description The whole report. */
        Reproduction: {
            /** @description The definitions ours uses (ρ window, plants), one sentence each. */
            definitions: string[];
            rows: components["schemas"]["ReproductionRow"][];
            /**
             * Format: int32
             * @description Seeds per stochastic figure (1..=runs).
             */
            runs: number;
        };
        /** @description One row of the report. */
        ReproductionRow: {
            /** @description How ours was computed (maneuver, vehicle, plant, sensors, gains, seeds). */
            conditions: string;
            id: string;
            model_ref: string;
            ordering: components["schemas"]["Ordering"];
            /** @description What was ordered against what (the reference figure, the sign, the claim). */
            ordering_basis: string;
            /** Format: double */
            ours?: number | null;
            /** @description `"simulation"` or `"model input"`. */
            ours_kind: string;
            quantity: string;
            /**
             * Format: double
             * @description ours / seed's.
             */
            ratio?: number | null;
            /** Format: double */
            seed?: number | null;
            /** @description `"flight experiment"`, `"simulation"` or `"vehicle data"`. */
            seed_kind: string;
            unit: string;
        };
        /** @description One entry of a preset's history. */
        RevisionEntry: {
            created_at: string;
            /** Format: int64 */
            revision: number;
            title: string;
        };
        /** @description `ρ1, ρ2, ρ3` of (2.59)–(2.61), SI (kg·m², kg·m², kg·m²/s). */
        Rhos: {
            /**
             * Format: double
             * @description `½ min(λ_min J, λ_min P_z)`, kg·m².
             */
            rho1: number;
            /**
             * Format: double
             * @description `½ max(λ_max J, λ_max P_z)`, kg·m².
             */
            rho2: number;
            /**
             * Format: double
             * @description `min` of the smallest eigenvalues of (2.41)–(2.43), kg·m²/s.
             */
            rho3: number;
        };
        /**
         * @description The window ρ (2.75), its discrete form (4.48) and RMS form (4.49)
         *     integrate over, per maneuver.
         * @enum {string}
         */
        RhoWindow: "maneuver" | "maneuver_dr1";
        /** @description The result of one simulation run. */
        Run: {
            crash?: null | components["schemas"]["Crash"];
            exit: components["schemas"]["ExitStatus"];
            internals?: null | components["schemas"]["Internals"];
            /** @description Always `"simulation"`: these numbers are computed, not measured. */
            kind: string;
            metrics: components["schemas"]["Metrics"];
            phases: components["schemas"]["PhaseSpan"][];
            /** Format: int32 */
            schema_version: number;
            telemetry: components["schemas"]["Telemetry"];
            /** Format: double */
            telemetry_rate_hz: number;
            /**
             * @description How the truth flown differs from the nominal vehicle the controllers
             *     were built from, setting by setting (absent: no model error).
             */
            truth?: components["schemas"]["TruthDeviation"][];
            /** @description Non-fatal findings (feasibility warnings, saturation, estimator resets). */
            warnings: string[];
        };
        /** @description A complete, reproducible run configuration. */
        RunConfig: {
            controller?: null | components["schemas"]["ControllerConfig"];
            description?: string;
            flight?: components["schemas"]["FlightPlan"];
            maneuver: components["schemas"]["Maneuver"];
            /** @description How the figures of merit are defined (the ρ window). */
            metrics?: components["schemas"]["MetricsSettings"];
            plant?: components["schemas"]["PlantConfig"];
            regular?: null | components["schemas"]["RegularGains"];
            /** Format: int32 */
            schema_version?: number;
            /**
             * Format: int64
             * @description Seed of every random number in the run.
             */
            seed?: number;
            sensors?: components["schemas"]["SensorConfig"];
            sim?: components["schemas"]["SimSettings"];
            /** @description Title shown in the library. */
            title?: string;
            /**
             * @description How the truth the plant flies differs from the nominal vehicle (model
             *     error); absent: the truth is the nominal vehicle.
             */
            truth?: components["schemas"]["TruthConfig"];
            vehicle: components["schemas"]["VehicleSpec"];
        };
        /** @description The settings of one part of a run configuration (`plant`, `sensors`…). */
        Section: {
            /** @description The member of the run configuration these settings live in. */
            key: string;
            label: string;
            settings: components["schemas"]["SettingInfo"][];
        };
        /** @description The certificate (or check) of one sub-rotation. */
        SegmentCertificate: {
            /**
             * Format: double
             * @description (2.72) at the end of this sub-rotation from `Θ = theta0_rad`, rad (linear, certified).
             */
            attitude_bound_rad?: number | null;
            /** @description Unit flip axis in B. */
            axis: number[];
            /** @description The failing (linear: binding) block, or the hull vertex with the smaller margin. */
            binding_block?: string | null;
            certificate?: null | components["schemas"]["Certificate"];
            certified: boolean;
            /**
             * Format: double
             * @description γ of the best certificate, 1/s (linear).
             */
            gamma_per_s?: number | null;
            /**
             * Format: double
             * @description Duration covered by this sub-rotation's bounds (the last one includes DR-1), s.
             */
            horizon_s: number;
            hull?: null | components["schemas"]["HullCheck"];
            /**
             * Format: double
             * @description Linear, not certified: the diagnosis margin `t` (dimensionless, > 0 iff feasible).
             *     Hull checks: `λ_min/|λ_max|` at the worse vertex (> 0 iff positive definite).
             */
            margin?: number | null;
            /** Format: double */
            omega_max_rad_s: number;
            /** @description The diagonal `Q1` used by the hull check. */
            q1?: number[] | null;
            /**
             * Format: double
             * @description (3.2) over this sub-rotation from `|e_ω| = e0_rad_s`, rad (linear, certified).
             */
            rho_bound_rad?: number | null;
            segment: number;
            /**
             * Format: double
             * @description Start relative to the maneuver start, s.
             */
            start_s: number;
        };
        /** @description One sub-rotation: its handles (section joints) and accelerations. */
        SegmentInfo: {
            /** @description Unit axis in B. */
            axis: number[];
            /** @description Ends of the acceleration, plateau and deceleration sections, s. */
            joints_s: number[];
            /**
             * Format: double
             * @description Largest angular acceleration the vehicle reaches about this axis, rad/s².
             */
            max_accel_rad_s2: number;
            /** Format: double */
            omega_max_rad_s: number;
            /** @description Peak angular acceleration of the first and last sections, rad/s². */
            peak_accel_rad_s2: number[];
            /** Format: double */
            start_s: number;
            theta_g_rad: number[];
        };
        /**
         * @description Sensor settings. Noise figures are standard deviations per sample at the
         *     control rate.
         */
        SensorConfig: {
            /**
             * Format: double
             * @description Accelerometer white noise per sample, m/s².
             */
            accel_noise_m_s2?: number;
            /**
             * Format: double
             * @description Barometer white noise per sample, m.
             */
            baro_noise_m?: number;
            /**
             * Format: double
             * @description Standard deviation of the initial gyro bias, rad/s.
             */
            gyro_bias_init_rad_s?: number;
            /**
             * Format: double
             * @description Gyro bias random walk, rad/s/√s.
             */
            gyro_bias_walk_rad_s_sqrt_s?: number;
            /**
             * Format: double
             * @description Gyro white noise per sample, rad/s (includes frame vibration).
             */
            gyro_noise_rad_s?: number;
            /**
             * Format: double
             * @description Delay from the physical quantity to the controller's sample, s
             *     (rounded to whole physics steps).
             */
            latency_s?: number;
            mode?: components["schemas"]["SensorMode"];
            /**
             * @description A horizontal position fix (n1, n2) each control period. It stands in
             *     for the pilot of the seed's experiments, who held position in the
             *     n1–n2 plane by hand (Chapter 2.3.1): without it, horizontal drift is
             *     unobservable from the IMU and barometer.
             */
            position_fix?: boolean;
            /**
             * Format: double
             * @description White noise of the position fix per sample, m.
             */
            position_noise_m?: number;
        };
        /**
         * @description Ideal or realistic sensors.
         * @enum {string}
         */
        SensorMode: "ideal" | "real";
        /** @description The description of one setting. */
        Setting: components["schemas"]["SettingKind"] & {
            doc: string;
            /** @description The equation (or source) the setting enters, e.g. "(2.12)". */
            equation: string;
            label: string;
            /** @description Field name in the JSON. */
            name: string;
            /** @description Unit of every component ("" for dimensionless). */
            unit: string;
        };
        /** @description A setting with its default value, as the catalogue serves it. */
        SettingInfo: components["schemas"]["Setting"] & {
            /** @description The default, as written in the JSON. */
            default: unknown;
            /** @description Number of real components (1 for scalars, flags and choices). */
            len: number;
        };
        /** @description What values a setting takes. */
        SettingKind: {
            log_scale: boolean;
            /** Format: double */
            max: number;
            /** Format: double */
            min: number;
            min_exclusive: boolean;
            shape: number[];
            /** @enum {string} */
            type: "real";
        } | {
            /** Format: int64 */
            max: number;
            /** Format: int64 */
            min: number;
            /** @enum {string} */
            type: "integer";
        } | {
            /** @enum {string} */
            type: "flag";
        } | {
            options: components["schemas"]["Choice"][];
            /** @enum {string} */
            type: "choice";
        };
        /** @description `GET /api/settings`: every run setting outside the controllers' gains. */
        SettingsBody: components["schemas"]["SettingsCatalog"] & {
            compare: components["schemas"]["CompareLimits"];
            reproduce: components["schemas"]["ReproduceLimits"];
        };
        /** @description Every run setting outside the controllers. */
        SettingsCatalog: {
            /** @description The kinds `plant.actuator` takes. */
            actuators: components["schemas"]["ActuatorInfo"][];
            /** @description The run configuration's own settings outside its sections (`seed`). */
            run: components["schemas"]["SettingInfo"][];
            sections: components["schemas"]["Section"][];
            /**
             * @description The settings of one sub-rotation (`maneuver.segments[k]`); the
             *     defaults are the sub-rotation an editor adds.
             */
            sub_rotation: components["schemas"]["SettingInfo"][];
            /**
             * @description The quantities of an inline vehicle file (`vehicle` of a run
             *     configuration), each written `{"value", "unit", "source"}` with
             *     exactly the stated unit; defaults are the vehicle asked about.
             */
            vehicle: components["schemas"]["SettingInfo"][];
        };
        /** @description Loop rates. */
        SimSettings: {
            /**
             * Format: double
             * @description Controller and sensor sampling rate, Hz (must divide the physics rate).
             */
            control_rate_hz?: number;
            /**
             * Format: double
             * @description Telemetry sampling rate, Hz (must divide the physics rate).
             */
            telemetry_rate_hz?: number;
        };
        /** @description Body of `POST /api/simulate`. */
        SimulateRequest: {
            /** @description A `RunConfig` (older schema versions are migrated). */
            config: components["schemas"]["RunConfig"];
            /** @description Downsample the telemetry to at most this many samples (2 to 20000). */
            max_points?: number | null;
            /**
             * Format: double
             * @description Window T0 of the PE figures, s (0.01 to 10; default 0.35, Table 4.1).
             */
            pe_t0_s?: number | null;
            /**
             * Format: double
             * @description Telemetry rate, Hz (overrides `config.sim.telemetry_rate_hz`; must divide the physics rate).
             */
            telemetry_rate_hz?: number | null;
        };
        /** @description The answer: the `Run` with the PE figures of its regressor. */
        SimulateResponse: components["schemas"]["Run"] & {
            excitation?: components["schemas"]["AxisExcitation"][];
        };
        /** @description `"1280x720"` or `{"width": 1280, "height": 720}`. */
        SizeChoice: string | components["schemas"]["ImageSize"];
        /** @description mean, sample standard deviation, min and max of one figure. */
        Stats: {
            /** Format: double */
            max: number;
            /** Format: double */
            mean: number;
            /** Format: double */
            min: number;
            /** Format: double */
            std: number;
        };
        /** @description Counts of rows by status. */
        StatusCounts: {
            /**
             * Format: int64
             * @description `infeasible`.
             */
            infeasible: number;
            /**
             * Format: int64
             * @description `not_verified`.
             */
            not_verified: number;
            /**
             * Format: int64
             * @description `optimal`.
             */
            optimal: number;
            /**
             * Format: int64
             * @description `screened`.
             */
            screened: number;
            /**
             * Format: int64
             * @description `solver_failed`.
             */
            solver_failed: number;
        };
        /** @description Constants of sub-problem (3.8). */
        SubproblemSettings: {
            /**
             * Format: double
             * @description Upper bound `b_s` on `ρ2/ρ1` (3.8).
             */
            b_s: number;
            /**
             * Format: double
             * @description `ē_α,max`, rad/s².
             */
            e_alpha_max_rad_s2: number;
            /**
             * Format: double
             * @description `ē_ω,max`, rad/s.
             */
            e_omega_max_rad_s: number;
            /**
             * Format: double
             * @description Weight `γ0` of (3.4), seconds (ρ1 is kg·m², ρ3 kg·m²/s).
             */
            gamma0_s: number;
            /** @description Keep `k_P` a decision variable instead of fixing it at its cap. */
            k_p_free?: boolean;
            /** @description Upper bounds `u_kP`, N·m·s/rad. */
            k_p_max: number[];
            /** @description Lower bounds `l_kP`, N·m·s/rad. */
            k_p_min: number[];
            /** @description Strictness margins of the re-verification. */
            margins?: components["schemas"]["Margins"];
            /**
             * @description Skip the pre-screen and send every point to the SDP (to test the
             *     screen; results are the same, only slower).
             */
            no_prescreen?: boolean;
            /** @description Let `ω_max` float in `[l_ω, u_ω]` instead of fixing it at `u_ω`. */
            omega_free?: boolean;
            /**
             * Format: double
             * @description `u_ω`, rad/s (the maneuver's `ω_max`).
             */
            omega_max_hi_rad_s: number;
            /**
             * Format: double
             * @description `l_ω`, rad/s.
             */
            omega_max_lo_rad_s: number;
            /**
             * Format: double
             * @description Floor on the guaranteed decay term `ρ3`, kg·m²/s (keeps the optimum
             *     off `ρ3 = 0` for small `γ0`).
             */
            rho3_min_kg_m2_s: number;
            /** @description `τ_max`, N·m, per axis. */
            tau_max_n_m: number[];
        };
        /** @description One sub-rotation as written in a preset. */
        SubRotation: {
            /**
             * @description Body-fixed rotation axis a_f (normalised on validation). Reverse the
             *     axis to rotate the other way.
             */
            axis: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Plateau speed ω_max, rad/s.
             */
            omega_max_rad_s: number;
            /**
             * @description Angle accumulated in the acceleration, plateau and deceleration
             *     sections [θ_g1, θ_g2, θ_g3], rad. θ_g1, θ_g3 > 0, θ_g2 ≥ 0.
             */
            theta_g_rad: [
                number,
                number,
                number
            ];
        };
        /**
         * @description A message of `/api/sweeps/{id}/events` (protocol v1, docs/API.md): the
         *     job's state, sent on connecting and on every change; the server closes
         *     the socket after the final one.
         */
        SweepEvent: {
            error?: string | null;
            /** @description The job's id. */
            id: string;
            progress: components["schemas"]["JobProgress"];
            status: components["schemas"]["JobStatus"];
            summary?: null | components["schemas"]["SweepSummary"];
            type: components["schemas"]["SweepEventKind"];
            /**
             * Format: int64
             * @description Protocol version (1).
             */
            v: number;
        };
        /**
         * @description What a sweep event says happened.
         * @enum {string}
         */
        SweepEventKind: "progress" | "done" | "cancelled" | "failed";
        /** @description Body of `POST /api/sweeps`. */
        SweepRequest: {
            /**
             * @description With `simulate`: fly every point on the nominal plant (the ideal
             *     actuator) too, for the ρ_bound–ρ_sim rank correlation on both plants
             *     (default false).
             */
            also_nominal?: boolean | null;
            /**
             * Format: int32
             * @description While the best point sits on a grid edge, grow the grid along that
             *     axis and sweep again, at most this many times (1 to 8; grids up to
             *     3,000,000 points; whole grids only, in-process backend only).
             */
            extend_until_interior?: number | null;
            /**
             * @description Run although the maneuver does not match the grid's `[plant]`
             *     (vehicle, flip axis, ω_max, horizon); the summary says so (default false).
             */
            force_plant_mismatch?: boolean | null;
            /**
             * @description A shipped grid name (`table-3-1`), grid TOML text, or the grid as a
             *     JSON object with the TOML schema of docs/lmi.md.
             */
            grid: components["schemas"]["GridChoice"];
            maneuver?: null | components["schemas"]["PresetChoice"];
            /** @description Plant flown by `simulate`: `ideal`, `lti`, `ltv4`, `ltv5` or `rotor` (default). */
            plant?: string | null;
            /** @description Part of the grid, `i/n` (1-based, interleaved; default `1/1`). */
            shard?: string | null;
            /** @description Fly every solved point and record ρ_sim (default false). */
            simulate?: boolean | null;
        };
        /** @description One row of a sweep file. */
        SweepRow: {
            /**
             * Format: double
             * @description `ρ3/(2ρ2)`, 1/s.
             */
            decay_rate_per_s?: number | null;
            /** @description Reason, when not optimal (may be empty). */
            detail: string;
            /** @description Hook columns. */
            extra: string[];
            /**
             * Format: double
             * @description `f0` (3.4).
             */
            f0?: number | null;
            /**
             * Format: int64
             * @description Grid index.
             */
            index: number;
            /** @description Optimal `K_P`, N·m·s/rad. */
            k_p?: number[] | null;
            /**
             * Format: double
             * @description `ω_max`, rad/s.
             */
            omega_max_rad_s?: number | null;
            /**
             * Format: double
             * @description `√(ρ2/ρ1)`.
             */
            overshoot?: number | null;
            /** @description The grid point. */
            point: components["schemas"]["GainPoint"];
            /**
             * Format: double
             * @description `ρ_bound` (3.2), rad.
             */
            rho_bound_rad?: number | null;
            /**
             * Format: double
             * @description `ρ1`, kg·m².
             */
            rho1?: number | null;
            /**
             * Format: double
             * @description `ρ2`, kg·m².
             */
            rho2?: number | null;
            /**
             * Format: double
             * @description `ρ3`, kg·m²/s.
             */
            rho3?: number | null;
            /** @description Outcome. */
            status: components["schemas"]["PointStatus"];
        };
        /** @description What [`run_sweep`] did. */
        SweepSummary: {
            best?: null | components["schemas"]["BestPoint"];
            /**
             * @description What the result rests on and how far to trust it: assumptions, grid
             *     edge, ρ_bound–ρ_sim rank correlation, plant check, extensions.
             */
            chapter3?: components["schemas"]["Chapter3"];
            /** @description All points of the shard have a row (and the file is sorted). */
            complete: boolean;
            /**
             * Format: int64
             * @description Rows written in this run.
             */
            computed: number;
            /** @description Rows by status. */
            counts: components["schemas"]["StatusCounts"];
            /**
             * Format: double
             * @description Wall time of this run, s.
             */
            elapsed_s: number;
            /** @description The Parquet copy ([`parquet_path`]), written when `complete`. */
            parquet_path?: string | null;
            /**
             * @description The output file (left out where no file is named, as in the server's
             *     job summaries, whose files are the job's downloads).
             */
            path?: string;
            /**
             * Format: double
             * @description Fraction of rows that passed the pre-screen.
             */
            prescreen_pass_rate: number;
            /**
             * Format: int64
             * @description Rows that were already there.
             */
            resumed: number;
            /**
             * Format: int64
             * @description Rows in the file now.
             */
            rows: number;
            /**
             * Format: int64
             * @description Points in the shard.
             */
            total: number;
        };
        /** @description A sweep job as the API shows it. */
        SweepView: {
            created_at: string;
            error?: string | null;
            finished_at?: string | null;
            /** @description The grid's name. */
            grid: string;
            id: string;
            /**
             * Format: int64
             * @description Points in the job (the shard).
             */
            points: number;
            progress: components["schemas"]["JobProgress"];
            shard: string;
            simulate: boolean;
            started_at?: string | null;
            /** @description `queued`, `running`, `done`, `cancelled` or `failed`. */
            status: components["schemas"]["JobStatus"];
            summary?: null | components["schemas"]["SweepSummary"];
        };
        /** @description Rise from the ground (or the current point) to an altitude. */
        Takeoff: {
            /** Format: double */
            altitude_m: number;
            /** Format: double */
            duration_s: number;
        };
        /**
         * @description Time series sampled at the telemetry rate, column-oriented: every vector
         *     has the same length (`t_s.len()`). Frames: `_world` is the inertial frame
         *     N (n3 up), `_body` the body frame B. Zero-order hold ([`HOLD_CONVENTION`]):
         *     the sample at t_k holds the state at t_k and the inputs (commanded and
         *     applied thrust and torque, rotor thrusts and clipping) held over
         *     [t_k, t_k+1).
         */
        Telemetry: {
            /** @description Attitude error angle Θ to the ideal frame (2.64)–(2.70), rad (zero outside maneuvers). */
            attitude_error_rad: number[];
            /** @description |e_ω| = |ω − ω_d|₂ from the true ω, rad/s. */
            e_omega_norm_rad_s: number[];
            /** @description Generalized flipping angle θ_g (2.73)–(2.74) of the current sub-rotation, unwrapped, rad. */
            flip_angle_rad: number[];
            /** @description Gyro reading as the controller saw it (after clipping and noise), rad/s. */
            gyro_body_rad_s: number[][];
            /** @description True angular velocity in B, rad/s. */
            omega_body_rad_s: number[][];
            /** @description Reference angular velocity ω_d in B, rad/s (zero outside the maneuver). */
            omega_d_body_rad_s: number[][];
            /** @description Flight phase code at each sample ([`Phase::code`]). */
            phase: number[];
            /** @description Position of the centre of mass in N, m (`[n1, n2, n3]`, n3 = altitude). */
            pos_world_m: number[][];
            /** @description Attitude quaternion rotating body to world, scalar first `[q0, q1, q2, q3]`. */
            q_world_from_body: number[][];
            /** @description 1 where rotor i's command was clipped by the allocator at this sample, else 0. */
            rotor_saturated: number[][];
            /**
             * @description Per-rotor thrust, N (rotor-level model: aerodynamic thrust; other models:
             *     the allocation of the applied wrench).
             */
            rotor_thrust_n: number[][];
            /** @description Time since the start of the run, s. */
            t_s: number[];
            /** @description Collective thrust applied, N. */
            thrust_applied_n: number[];
            /** @description Collective thrust commanded, N. */
            thrust_cmd_n: number[];
            /** @description Torque applied to the rigid body by the actuator truth model, N·m. */
            torque_applied_body_nm: number[][];
            /** @description Torque commanded by the controller, body frame, N·m. */
            torque_cmd_body_nm: number[][];
            /** @description Velocity of the centre of mass in N, m/s. */
            vel_world_m_s: number[][];
        };
        /**
         * @description The optional tether of the seed's experiments (Fig. 6.8: "the cable
         *     tethered to the robot provides the power and control signals").
         */
        TetherConfig: {
            enabled?: boolean;
            /**
             * Format: double
             * @description Lateral stiffness towards the anchor, N/m.
             */
            lateral_stiffness_n_m?: number;
            /**
             * Format: double
             * @description Mass per length of the cable, kg/m.
             */
            mass_per_length_kg_m?: number;
        };
        /** @description How the truth differs from the nominal vehicle. */
        TruthConfig: {
            /**
             * Format: double
             * @description Fraction of the battery voltage lost from the hover draw to full
             *     collective thrust.
             */
            battery_sag_fraction?: number;
            /**
             * Format: double
             * @description Body drag area C_D·A: F = −½ ρ C_D A |v| v, m².
             */
            body_drag_area_m2?: number;
            /** @description Centre of mass relative to the rotor plane's centre, body frame, m. */
            com_offset_m?: [
                number,
                number,
                number
            ];
            /** @description The edgewise (V cos α)² term of the induced-velocity relation (4.7)–(4.10). */
            edgewise_inflow?: boolean;
            /**
             * @description Off-diagonal entries [J12, J13, J23] of the truth inertia tensor,
             *     kg·m² (the nominal vehicle is principal-axis).
             */
            inertia_products_kg_m2?: [
                number,
                number,
                number
            ];
            /** @description Truth principal moments as multiples of the nominal J (per axis). */
            inertia_scale?: [
                number,
                number,
                number
            ];
            /**
             * Format: double
             * @description Truth mass as a multiple of the nominal mass.
             */
            mass_scale?: number;
            /** @description Per-motor time constant as a multiple of the vehicle's. */
            motor_time_constant_scale?: number[];
            /**
             * Format: double
             * @description Rotor drag (H-force) coefficient k_h: F_i = −k_h Ω_i v_edge,i, kg/rad.
             */
            rotor_drag_kg_per_rad?: number;
            /** @description The rotors' gyroscopic torque −ω × Σ h_i on the body. */
            rotor_gyroscopic?: boolean;
            /** @description Per-rotor thrust (and drag-moment) coefficient as a multiple of k_f. */
            thrust_coefficient_scale?: number[];
        };
        /**
         * @description One truth setting that differs from the nominal vehicle, as a run
         *     reports it.
         */
        TruthDeviation: {
            /** @description False for a rotor-level setting on a truth without rotors (ignored). */
            applied: boolean;
            label: string;
            /** @description The value with no model error. */
            nominal: unknown;
            /** @description The setting's name in the `truth` section. */
            setting: string;
            unit: string;
            /** @description The truth's value. */
            value: unknown;
        };
        /** @description Figures derived at the default gravity (9.8 m/s²). */
        VehicleDerived: {
            /** Format: double */
            gravity_m_s2: number;
            /** Format: double */
            hover_thrust_n: number;
            /** Format: double */
            max_rotor_speed_rad_s: number;
            /** Format: double */
            max_rotor_thrust_n: number;
            /** Format: double */
            max_thrust_n: number;
            /** Format: double */
            moment_arm_m: number;
        };
        /** @description One shipped vehicle with figures derived from its file. */
        VehicleEntry: {
            derived: components["schemas"]["VehicleDerived"];
            /** @description The vehicle file (values with units and sources). */
            file: components["schemas"]["VehicleFile"];
            id: string;
            name: string;
        };
        /** @description A vehicle file as written (TOML or JSON). */
        VehicleFile: {
            arm_length: components["schemas"]["Quantity"];
            blade_lift_slope: components["schemas"]["Quantity"];
            control_rate: components["schemas"]["Quantity"];
            drag_torque_ratio: components["schemas"]["Quantity"];
            gyro_range: components["schemas"]["Quantity"];
            id: string;
            inertia_diag: components["schemas"]["Quantity3"];
            inertia_products?: null | components["schemas"]["Quantity3"];
            mass: components["schemas"]["Quantity"];
            motor_time_constant: components["schemas"]["Quantity"];
            name: string;
            rotor_inertia: components["schemas"]["Quantity"];
            rotor_radius: components["schemas"]["Quantity"];
            rotor_solidity: components["schemas"]["Quantity"];
            thrust_coefficient: components["schemas"]["Quantity"];
            thrust_to_weight: components["schemas"]["Quantity"];
            tip_to_tip: components["schemas"]["Quantity"];
        };
        /**
         * @description Vehicle data the constants of (3.8) were derived from (informational;
         *     [`VehicleInfo::roll_pitch_torque_max_n_m`] recomputes `τ_max`).
         */
        VehicleInfo: {
            /**
             * Format: double
             * @description Moment arm of each rotor about the roll and pitch axes, m.
             */
            arm_moment_m: number;
            /**
             * Format: double
             * @description Gravity, m/s².
             */
            gravity_m_s2: number;
            /**
             * Format: double
             * @description Collective thrust during the maneuver as a fraction of the maximum.
             */
            maneuver_thrust_fraction: number;
            /**
             * Format: double
             * @description Mass, kg.
             */
            mass_kg: number;
            /**
             * Format: double
             * @description Maximum thrust over weight.
             */
            thrust_to_weight: number;
        };
        /** @description A vehicle by shipped id or written out in full. */
        VehicleSpec: string | components["schemas"]["VehicleFile"];
        /** @description Outcome of the independent check. */
        Verification: {
            /** @description Eigenvalue ranges after the repair. */
            blocks: components["schemas"]["BlockEig"][];
            /**
             * Format: double
             * @description `δ` added to `B_z` and `B_e` to make the coupling block PSD, kg·m²/s.
             */
            coupling_repair_kg_m2_s: number;
            /** @description The block that failed, when one did. */
            failed_block?: string | null;
            /** @description Every block passed with its margin. */
            passed: boolean;
        };
        /** @description The smallest eigenvalue at one hull vertex. */
        VertexEig: {
            /**
             * Format: double
             * @description Largest eigenvalue of the vertex matrix.
             */
            max_eig: number;
            /**
             * Format: double
             * @description Smallest eigenvalue of the vertex matrix.
             */
            min_eig: number;
            /**
             * Format: double
             * @description `ω_d` at this vertex, rad/s.
             */
            omega_rad_s: number;
        };
        /**
         * @description How the desired yaw ψ_d is chosen.
         * @enum {string}
         */
        YawMode: "measured" | "hold";
    };
    responses: never;
    parameters: never;
    requestBodies: never;
    headers: never;
    pathItems: never;
}
export type $defs = Record<string, never>;
export interface operations {
    certify: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["CertifyRequest"];
            };
        };
        responses: {
            /** @description The certificates and bounds (`kind: "bound"`); `certified: null` when the controller has none */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["CertifyReport"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    compare: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["CompareRequest"];
            };
        };
        responses: {
            /** @description The bake-off table `BakeOff` (each row names its gain set and where it comes from), or `MonteCarlo` with `randomize` (kind "simulation") */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["CompareAnswer"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    controllers: {
        parameters: {
            query?: {
                /** @description Gravity for the defaults, m/s² (default 9.8). */
                gravity_m_s2?: number;
                /** @description A shipped vehicle id (default `crazyflie2`). */
                vehicle?: string;
            };
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ControllerInfo"][];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    flapping_catalogue: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Robots, settings, controllers, plan segments and presets */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["FlappingCatalogue"];
                };
            };
        };
    };
    flapping_simulate: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["FlapperSimulateRequest"];
            };
        };
        responses: {
            /** @description The `FlapperRun` */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["FlapperSimulateResponse"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    live: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Switching to the WebSocket protocol of docs/API.md */
            101: {
                headers: {
                    [name: string]: unknown;
                };
                content?: never;
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    check: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["CheckRequest"];
            };
        };
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["CheckResponse"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    openapi_json: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description The OpenAPI 3 document */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": Record<string, never>;
                };
            };
        };
    };
    list_presets: {
        parameters: {
            query?: {
                /** @description 1 to 100 (default 20). */
                limit?: number;
                /** @description 0 to 1000000 (default 0). */
                offset?: number;
                /** @description Text searched in titles and descriptions (case-insensitive, at most 200 characters). */
                q?: string;
            };
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["PresetList"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    create_preset: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["PresetBody"];
            };
        };
        responses: {
            201: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["PresetCreated"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    get_preset: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Share id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["Preset"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    update_preset: {
        parameters: {
            query?: never;
            header?: {
                /** @description Expected current revision */
                "If-Match"?: string | null;
            };
            path: {
                /** @description Share id */
                id: string;
            };
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["PresetBody"];
            };
        };
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["Preset"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            401: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            403: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    delete_preset: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Share id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Deleted */
            204: {
                headers: {
                    [name: string]: unknown;
                };
                content?: never;
            };
            401: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            403: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    export_preset: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Share id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ExportFile"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    fork_preset: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Share id */
                id: string;
            };
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["ForkBody"];
            };
        };
        responses: {
            201: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["PresetCreated"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    list_revisions: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Share id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["RevisionEntry"][];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    get_revision: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Share id */
                id: string;
                /** @description Revision */
                n: number;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["Preset"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    preset_thumbnail: {
        parameters: {
            query?: {
                /** @description side | oblique | top | follow (default oblique). */
                camera?: string;
                /** @description time | e_omega | phase (default time). */
                color_by?: string;
                /** @description `WIDTHxHEIGHT`, 320x180 to 3840x2160 (default 320x180). */
                size?: string;
            };
            header?: {
                /** @description ETag of a copy held */
                "If-None-Match"?: string | null;
            };
            path: {
                /** @description Share id or shipped preset id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description PNG (`ETag`, `X-Aerobat-Cache: hit|miss`) */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "image/png": number[];
                };
            };
            /** @description Not modified (the ETag matches) */
            304: {
                headers: {
                    [name: string]: unknown;
                };
                content?: never;
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description No GPU adapter (the message names the driver packages) or the renderer is busy */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    import_preset: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["ExportFile"];
            };
        };
        responses: {
            201: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["PresetCreated"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    library: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["LibraryPreset"][];
                };
            };
        };
    };
    region: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["RegionRequest"];
            };
        };
        responses: {
            /** @description The whole map (`kind: "bound"`) */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["RegionMap"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    fields: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["FieldsRequest"];
            };
        };
        responses: {
            /** @description The mappable fields */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["FieldsReply"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    region_ws: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Switching to the WebSocket protocol of docs/API.md; replies are RegionReply */
            101: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["RegionReply"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    render: {
        parameters: {
            query?: never;
            header?: {
                /** @description ETag of a copy held */
                "If-None-Match"?: string | null;
            };
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["RenderBody"];
            };
        };
        responses: {
            /** @description PNG (`ETag`, `X-Aerobat-Cache: hit|miss`) */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "image/png": number[];
                };
            };
            /** @description Not modified (the ETag matches) */
            304: {
                headers: {
                    [name: string]: unknown;
                };
                content?: never;
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            /** @description No GPU adapter (the message names the driver packages) or the renderer is busy */
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    get_reproduction: {
        parameters: {
            query?: {
                /** @description Seeds (1..=runs) per stochastic figure, 1 to 20 (default 3). */
                runs?: number;
            };
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Every MODEL.md §6 figure next to ours (simulations) with the ratio and whether the ordering holds */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["Reproduction"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    settings: {
        parameters: {
            query?: {
                /** @description A shipped vehicle id for the defaults that depend on it (default `crazyflie2`). */
                vehicle?: string;
            };
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SettingsBody"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    simulate: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["SimulateRequest"];
            };
        };
        responses: {
            /** @description The `Run` */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SimulateResponse"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            413: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    create_sweep: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody: {
            content: {
                "application/json": components["schemas"]["SweepRequest"];
            };
        };
        responses: {
            /** @description Queued; `Location` is the job */
            202: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SweepView"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    get_sweep: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Job id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SweepView"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    cancel_sweep: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Job id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description The job (status `cancelled`, or still `running` for the moment it takes the workers to stop) */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["SweepView"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    sweep_events: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Job id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Switching to the WebSocket protocol of docs/API.md */
            101: {
                headers: {
                    [name: string]: unknown;
                };
                content?: never;
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            429: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    sweep_points: {
        parameters: {
            query?: {
                /** @description Most points returned, 2 to 20000 (default 4000). The best point is always included. */
                max_points?: number;
            };
            header?: never;
            path: {
                /** @description Job id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["PointsAnswer"];
                };
            };
            400: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            422: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    results_csv: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Job id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description text/csv */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "text/csv": unknown;
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    results_parquet: {
        parameters: {
            query?: never;
            header?: never;
            path: {
                /** @description Job id */
                id: string;
            };
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            /** @description Parquet */
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/vnd.apache.parquet": unknown;
                };
            };
            404: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
            409: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
    list_grids: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["GridInfo"][];
                };
            };
        };
    };
    vehicles: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["VehicleEntry"][];
                };
            };
        };
    };
    healthz: {
        parameters: {
            query?: never;
            header?: never;
            path?: never;
            cookie?: never;
        };
        requestBody?: never;
        responses: {
            200: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["Health"];
                };
            };
            503: {
                headers: {
                    [name: string]: unknown;
                };
                content: {
                    "application/json": components["schemas"]["ErrorBody"];
                };
            };
        };
    };
}
