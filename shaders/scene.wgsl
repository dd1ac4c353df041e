// Scene shader: one pass writes lit colour, linear depth along the optical axis (m) and the instance mask.
// Vertices arrive already in the world frame (the renderer batches every item into one buffer), so a
// frame is a handful of draws: one for untextured geometry and one per texture.

struct Frame {
    clip_from_world: mat4x4<f32>,
    // World to the OpenCV camera frame: z is the distance along the optical axis.
    camera_from_world: mat4x4<f32>,
    // Unit vector towards the light, world frame (w unused).
    light_dir_world: vec4<f32>,
    // x: ambient, y: diffuse weight.
    lighting: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var base_texture: texture_2d<f32>;
@group(1) @binding(1) var base_sampler: sampler;

struct VertexIn {
    @location(0) position_world: vec3<f32>,
    @location(1) normal_world: vec3<f32>,
    @location(2) uv: vec2<f32>,
    @location(3) color: vec4<f32>,
    // x: mask id, y: 1 when the texture is used.
    @location(4) ids: vec2<u32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_world: vec3<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) depth_m: f32,
    @location(3) color: vec4<f32>,
    @location(4) @interpolate(flat) ids: vec2<u32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let p = vec4<f32>(v.position_world, 1.0);
    out.clip = frame.clip_from_world * p;
    out.normal_world = v.normal_world;
    out.uv = v.uv;
    out.depth_m = (frame.camera_from_world * p).z;
    out.color = v.color;
    out.ids = v.ids;
    return out;
}

struct FragmentOut {
    @location(0) color: vec4<f32>,
    @location(1) depth_m: f32,
    @location(2) mask: u32,
};

@fragment
fn fs_main(in: VertexOut, @builtin(front_facing) front: bool) -> FragmentOut {
    var n = normalize(in.normal_world);
    if (!front) {
        n = -n;
    }
    var albedo = in.color;
    if (in.ids.y == 1u) {
        albedo = albedo * textureSample(base_texture, base_sampler, in.uv);
    }
    let diffuse = max(dot(n, frame.light_dir_world.xyz), 0.0);
    let light = frame.lighting.x + frame.lighting.y * diffuse;
    var out: FragmentOut;
    out.color = vec4<f32>(clamp(albedo.rgb * light, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
    out.depth_m = in.depth_m;
    out.mask = in.ids.x;
    return out;
}
