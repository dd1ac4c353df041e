// Scene shader: one pass writes lit colour, linear depth along the optical axis (m) and the instance mask.

struct Frame {
    // Unit vector towards the light, world frame (w unused).
    light_dir_world: vec4<f32>,
    // x: ambient, y: diffuse weight.
    lighting: vec4<f32>,
};

struct Instance {
    clip_from_mesh: mat4x4<f32>,
    // Mesh to the OpenCV camera frame: z is the distance along the optical axis.
    camera_from_mesh: mat4x4<f32>,
    // Rotation part of world_from_mesh (rigid poses), for normals.
    world_rotation_from_mesh: mat4x4<f32>,
    color: vec4<f32>,
    // x: mask id, y: 1 when the texture is used.
    ids: vec4<u32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;
@group(1) @binding(0) var<uniform> instance: Instance;
@group(2) @binding(0) var base_texture: texture_2d<f32>;
@group(2) @binding(1) var base_sampler: sampler;

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) uv: vec2<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal_world: vec3<f32>,
    @location(1) uv: vec2<f32>,
    @location(2) depth_m: f32,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    let p = vec4<f32>(v.position, 1.0);
    out.clip = instance.clip_from_mesh * p;
    out.normal_world = (instance.world_rotation_from_mesh * vec4<f32>(v.normal, 0.0)).xyz;
    out.uv = v.uv;
    out.depth_m = (instance.camera_from_mesh * p).z;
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
    var albedo = instance.color;
    if (instance.ids.y == 1u) {
        albedo = albedo * textureSample(base_texture, base_sampler, in.uv);
    }
    let diffuse = max(dot(n, frame.light_dir_world.xyz), 0.0);
    let light = frame.lighting.x + frame.lighting.y * diffuse;
    var out: FragmentOut;
    out.color = vec4<f32>(clamp(albedo.rgb * light, vec3<f32>(0.0), vec3<f32>(1.0)), 1.0);
    out.depth_m = in.depth_m;
    out.mask = instance.ids.x;
    return out;
}
