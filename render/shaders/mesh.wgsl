// Lit, instanced meshes: the arm's links, point spheres, trihedron arrows, tubes.
// Two directional lights and an ambient term; highlighted instances get a rim of light.

// Globals and encode() come from globals.wgsl, put before this file.

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
};

struct InstanceIn {
    @location(2) m0: vec4<f32>,
    @location(3) m1: vec4<f32>,
    @location(4) m2: vec4<f32>,
    @location(5) m3: vec4<f32>,
    @location(6) colour: vec4<f32>,
    // x: rim strength (0 normal, > 0 highlighted)
    @location(7) extra: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) world: vec3<f32>,
    @location(2) colour: vec4<f32>,
    @location(3) rim: f32,
};

@vertex
fn vs_main(v: VertexIn, i: InstanceIn) -> VertexOut {
    let model = mat4x4<f32>(i.m0, i.m1, i.m2, i.m3);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: VertexOut;
    out.clip = globals.view_proj * world;
    out.world = world.xyz;
    out.normal = normalize((model * vec4<f32>(v.normal, 0.0)).xyz);
    out.colour = i.colour;
    out.rim = i.extra.x;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let to_eye = normalize(globals.eye.xyz - in.world);
    let key = normalize(vec3<f32>(0.4, -0.6, 0.9));
    let fill = normalize(vec3<f32>(-0.7, 0.5, 0.3));
    let diffuse = max(dot(n, key), 0.0) * 0.75 + max(dot(n, fill), 0.0) * 0.25;
    let half_v = normalize(key + to_eye);
    let specular = pow(max(dot(n, half_v), 0.0), 40.0) * 0.25;
    let rim = pow(1.0 - max(dot(n, to_eye), 0.0), 2.0) * in.rim;
    let lit = in.colour.rgb * (0.28 + diffuse) + vec3<f32>(specular) + vec3<f32>(1.0, 0.95, 0.6) * rim;
    return encode(vec4<f32>(lit, in.colour.a));
}
