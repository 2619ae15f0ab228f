// Wire types and calls of the flapping-wing robots (docs/API.md, Chapter 6):
// GET /api/flapping (the catalogue: robots with every quantity's unit, value
// and source, their controllers, plant / motion-capture / loop-rate settings,
// plan segments, presets, the certificate sentence) and POST
// /api/flapping/simulate. Aliases of the generated schemas, narrowed where the
// editor holds JSON objects (as `RunConfig` does in types.ts).

import type { components } from './generated/openapi';
import type { ControllerInfo, Json, JsonObject, Setting } from './types';
import { request } from './http';

type Schemas = components['schemas'];

/** One quantity of a robot's vehicle file: a setting with its value as `default` and its source. */
export type FlapperQuantity = Omit<Schemas['QuantityInfo'], 'default'> & { default: Json };
export type FlapperVehicleInfo = Omit<Schemas['FlapperVehicleInfo'], 'controllers' | 'quantities'> & {
  controllers: ControllerInfo[];
  quantities: FlapperQuantity[];
};
/** A section of the catalogue; `key` is the configuration path of its settings (`plant`, `plant.tether`, `sensors`, `sim`). */
export type FlapperSection = Omit<Schemas['Section'], 'settings'> & { settings: Setting[] };
export type FlapperSegmentInfo = Omit<Schemas['FlapperSegmentInfo'], 'settings'> & { settings: Setting[] };
export type FlapperPhase = Schemas['FlapperPhase'];

/** The members of a `FlapperConfig` the forms edit by setting name, held as JSON objects (the server checks them). */
type Edited = 'plant' | 'sensors' | 'sim' | 'controller' | 'plan';
/** A flapping-wing run configuration (server/sim/src/flapping/config.rs `FlapperConfig`). */
export type FlapperConfig = Omit<Schemas['FlapperConfig'], Edited> & {
  plant?: JsonObject;
  sensors?: JsonObject;
  sim?: JsonObject;
  controller?: JsonObject;
  plan: JsonObject & { segments: JsonObject[] };
};
export type FlapperPreset = Omit<Schemas['FlapperPreset'], 'config'> & { config: FlapperConfig };
export type FlappingCatalogue = Omit<Schemas['FlappingCatalogue'], 'vehicles' | 'sections' | 'segments' | 'rotation' | 'presets'> & {
  vehicles: FlapperVehicleInfo[];
  sections: FlapperSection[];
  segments: FlapperSegmentInfo[];
  rotation: Setting[];
  presets: FlapperPreset[];
};
/** POST /api/flapping/simulate's answer (a simulation; `feasibility` is a closed-form estimate). */
export type FlapperRun = Schemas['FlapperSimulateResponse'];
export type FlapperTelemetry = Schemas['FlapperTelemetry'];
export type FlapperMetrics = Schemas['FlapperMetrics'];

export const flappingApi = {
  catalogue: () => request<FlappingCatalogue>('GET', '/api/flapping'),
  simulate: (config: FlapperConfig, maxPoints: number) => request<FlapperRun>('POST', '/api/flapping/simulate', { config, max_points: maxPoints }),
};
