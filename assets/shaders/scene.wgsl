// Aerobat headless renderer: all three pipelines (mesh, ground, overlay).
// Colours in and out are *linear*; the render target is Rgba8UnormSrgb, so
// the hardware encodes to sRGB on write and MSAA resolves in linear space.
// World frame N: n1 = x, n2 = y, n3 = z up; metres.

struct Globals {
    view_proj: mat4x4<f32>,
    // xyz: camera position in N, m.
    eye_world: vec4<f32>,
    // xyz: unit direction towards the key light, in N.
    light_dir: vec4<f32>,
    // x: grid spacing (m), y: line width (px), z: axis line width (px), w: unused.
    grid: vec4<f32>,
    // Ground rectangle in N: (n1_min, n2_min, n1_max, n2_max), m.
    grid_rect: vec4<f32>,
    // (width, height, 1/width, 1/height), px.
    viewport: vec4<f32>,
    // Ground base colour (rgb, linear) and grid-line colour.
    ground_color: vec4<f32>,
    line_color: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// ---------------------------------------------------------------- mesh ----

struct MeshIn {
    @location(0) pos_world: vec3<f32>,
    @location(1) normal_world: vec3<f32>,
    @location(2) color: vec4<f32>,
};

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) pos_world: vec3<f32>,
    @location(1) normal_world: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_mesh(v: MeshIn) -> MeshOut {
    var out: MeshOut;
    out.clip = globals.view_proj * vec4<f32>(v.pos_world, 1.0);
    out.pos_world = v.pos_world;
    out.normal_world = v.normal_world;
    out.color = v.color;
    return out;
}

@fragment
fn fs_mesh(f: MeshOut) -> @location(0) vec4<f32> {
    var n = normalize(f.normal_world);
    let to_eye = normalize(globals.eye_world.xyz - f.pos_world);
    // Two-sided lighting: meshes are not required to be consistently wound.
    if (dot(n, to_eye) < 0.0) {
        n = -n;
    }
    let l = globals.light_dir.xyz;
    let diffuse = max(dot(n, l), 0.0);
    let sky = vec3<f32>(0.60, 0.64, 0.70);
    let ground = vec3<f32>(0.30, 0.28, 0.26);
    let ambient = mix(ground, sky, 0.5 + 0.5 * n.z);
    let h = normalize(l + to_eye);
    let spec = pow(max(dot(n, h), 0.0), 32.0) * 0.15;
    let rgb = f.color.rgb * (0.75 * diffuse + 0.55 * ambient) + vec3<f32>(spec);
    return vec4<f32>(rgb, 1.0);
}

// -------------------------------------------------------------- ground ----

struct GroundOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) pos_world: vec2<f32>,
};

@vertex
fn vs_ground(@builtin(vertex_index) i: u32) -> GroundOut {
    // Two triangles covering grid_rect at n3 = 0.
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 0.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(0.0, 0.0), vec2<f32>(1.0, 1.0), vec2<f32>(0.0, 1.0),
    );
    let r = globals.grid_rect;
    let c = corners[i];
    let xy = vec2<f32>(mix(r.x, r.z, c.x), mix(r.y, r.w, c.y));
    var out: GroundOut;
    out.clip = globals.view_proj * vec4<f32>(xy, 0.0, 1.0);
    out.pos_world = xy;
    return out;
}

// Ground colour at a point of the ground, with `fw` its screen-space
// derivative (m per pixel).
fn ground_rgb(pos: vec2<f32>, fw: vec2<f32>) -> vec3<f32> {
    // Distances in pixels to the nearest grid line and to the axes, from one
    // screen-space derivative (cheap on software rasterizers).
    let spacing = globals.grid.x;
    let c = pos / spacing;
    let line_px = abs(fract(c - 0.5) - 0.5) * spacing / fw;
    let d = min(line_px.x, line_px.y);
    // Fade the grid where lines would be closer than ~4 px (grazing views).
    let fade = clamp(spacing / max(fw.x, fw.y) * 0.25 - 1.0, 0.0, 1.0);
    let grid = (1.0 - clamp(d - 0.5 * globals.grid.y + 0.5, 0.0, 1.0)) * fade;
    var rgb = mix(globals.ground_color.rgb, globals.line_color.rgb, grid);
    // n1 axis (the line n2 = 0) in red, n2 axis (n1 = 0) in green.
    let axis_px = abs(pos) / fw - 0.5 * globals.grid.z + 0.5;
    rgb = mix(rgb, vec3<f32>(0.60, 0.06, 0.05), 1.0 - clamp(axis_px.y, 0.0, 1.0));
    rgb = mix(rgb, vec3<f32>(0.05, 0.40, 0.08), 1.0 - clamp(axis_px.x, 0.0, 1.0));
    return rgb;
}

@fragment
fn fs_ground(f: GroundOut) -> @location(0) vec4<f32> {
    let fw = max(fwidthFine(f.pos_world), vec2<f32>(1e-6));
    return vec4<f32>(ground_rgb(f.pos_world, fw), 1.0);
}

// The ground drawn single-sampled under the multisampled meshes (the MSAA
// path), as a 3x3 grid of cells: the centre cell (vertices 0..6) opaque,
// the eight cells of a ring straddling the rectangle's edge (vertices
// 6..54) blended, antialiased analytically (coverage from the distance to
// the edge in pixels), as 4x MSAA would. The ring reaches 2 % of the
// rectangle's size beyond its edge so the pixels just outside get fragments;
// cells share their corners exactly, so the grid is watertight.
@vertex
fn vs_ground_flat(@builtin(vertex_index) i: u32) -> GroundOut {
    var corners = array<vec2<u32>, 6>(
        vec2<u32>(0u, 0u), vec2<u32>(1u, 0u), vec2<u32>(1u, 1u),
        vec2<u32>(0u, 0u), vec2<u32>(1u, 1u), vec2<u32>(0u, 1u),
    );
    // Cell 0 is the centre (1, 1), then the ring.
    var cells = array<vec2<u32>, 9>(
        vec2<u32>(1u, 1u), vec2<u32>(0u, 0u), vec2<u32>(1u, 0u), vec2<u32>(2u, 0u),
        vec2<u32>(0u, 1u), vec2<u32>(2u, 1u), vec2<u32>(0u, 2u), vec2<u32>(1u, 2u),
        vec2<u32>(2u, 2u),
    );
    let r = globals.grid_rect;
    let size = r.zw - r.xy;
    let pad = min(0.02 * max(size.x, size.y), 0.25 * min(size.x, size.y));
    let xs = array<f32, 4>(r.x - pad, r.x + pad, r.z - pad, r.z + pad);
    let ys = array<f32, 4>(r.y - pad, r.y + pad, r.w - pad, r.w + pad);
    let k = cells[min(i / 6u, 8u)] + corners[i % 6u];
    let xy = vec2<f32>(xs[k.x], ys[k.y]);
    var out: GroundOut;
    out.clip = globals.view_proj * vec4<f32>(xy, 0.0, 1.0);
    out.pos_world = xy;
    return out;
}

@fragment
fn fs_ground_flat(f: GroundOut) -> @location(0) vec4<f32> {
    let fw = max(fwidthFine(f.pos_world), vec2<f32>(1e-6));
    let r = globals.grid_rect;
    let inside_px = min(f.pos_world - r.xy, r.zw - f.pos_world) / fw;
    let cover = clamp(min(inside_px.x, inside_px.y) + 0.5, 0.0, 1.0);
    return vec4<f32>(ground_rgb(f.pos_world, fw), cover);
}

// Depth only (the ground occluding meshes below it or seen from below).
@fragment
fn fs_depth_only(f: GroundOut) -> @location(0) vec4<f32> {
    return vec4<f32>(0.0);
}

// ------------------------------------------------------------- resolve ----

// The multisampled mesh layer (cleared transparent), linear colour: the
// sRGB view decodes each sample. Averaging the four samples gives colour
// premultiplied by coverage, blended over the single-sampled ground — the
// same result as resolving the meshes and the ground together.
@group(1) @binding(0) var mesh_layer: texture_multisampled_2d<f32>;

struct TileOut {
    @builtin(position) clip: vec4<f32>,
};

@vertex
fn vs_tile(@location(0) pos_px: vec2<f32>) -> TileOut {
    var out: TileOut;
    out.clip = vec4<f32>(
        pos_px.x * globals.viewport.z * 2.0 - 1.0,
        1.0 - pos_px.y * globals.viewport.w * 2.0,
        0.0,
        1.0,
    );
    return out;
}

// Clears the mesh layer (transparent, depth 1) over the tiles only: the rest
// of the multisampled targets is never read.
@vertex
fn vs_tile_clear(@location(0) pos_px: vec2<f32>) -> TileOut {
    var out: TileOut;
    out.clip = vec4<f32>(
        pos_px.x * globals.viewport.z * 2.0 - 1.0,
        1.0 - pos_px.y * globals.viewport.w * 2.0,
        1.0,
        1.0,
    );
    return out;
}

@fragment
fn fs_clear(f: TileOut) -> @location(0) vec4<f32> {
    return vec4<f32>(0.0);
}

@fragment
fn fs_resolve(f: TileOut) -> @location(0) vec4<f32> {
    let p = vec2<i32>(f.clip.xy);
    let s = textureLoad(mesh_layer, p, 0) + textureLoad(mesh_layer, p, 1)
        + textureLoad(mesh_layer, p, 2) + textureLoad(mesh_layer, p, 3);
    return s * 0.25;
}

// ------------------------------------------------------------- overlay ----

struct OverlayIn {
    // Pixel coordinates, origin top-left, y down.
    @location(0) pos_px: vec2<f32>,
    @location(1) color: vec4<f32>,
};

struct OverlayOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_overlay(v: OverlayIn) -> OverlayOut {
    var out: OverlayOut;
    let ndc = vec2<f32>(
        v.pos_px.x * globals.viewport.z * 2.0 - 1.0,
        1.0 - v.pos_px.y * globals.viewport.w * 2.0,
    );
    out.clip = vec4<f32>(ndc, 0.0, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_overlay(f: OverlayOut) -> @location(0) vec4<f32> {
    return f.color;
}
