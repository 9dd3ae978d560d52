// Point markers as sphere impostors: one camera-facing quad per point, shaded as a true sphere in
// the fragment shader, which also writes the sphere's own depth (so markers meet the arm and each
// other correctly). Two triangles a marker instead of a tessellated sphere: 10 000 markers stay
// cheap even on a software rasteriser.

// Globals and encode() come from globals.wgsl, put before this file.

struct InstanceIn {
    @location(0) centre_radius: vec4<f32>,
    @location(1) colour: vec4<f32>,
    // x: rim strength (0 normal, > 0 highlighted)
    @location(2) extra: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) uv: vec2<f32>,
    @location(1) centre: vec3<f32>,
    @location(2) radius: f32,
    @location(3) colour: vec4<f32>,
    @location(4) rim: f32,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32, i: InstanceIn) -> VertexOut {
    var corners = array<vec2<f32>, 6>(
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, -1.0), vec2<f32>(1.0, 1.0),
        vec2<f32>(-1.0, -1.0), vec2<f32>(1.0, 1.0), vec2<f32>(-1.0, 1.0),
    );
    let c = corners[index];
    let centre = i.centre_radius.xyz;
    let radius = i.centre_radius.w;
    // A little larger than the sphere: perspective shows slightly more than its silhouette.
    let world = centre + (globals.right.xyz * c.x + globals.up.xyz * c.y) * radius * 1.15;
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    out.uv = c * 1.15;
    out.centre = centre;
    out.radius = radius;
    out.colour = i.colour;
    out.rim = i.extra.x;
    return out;
}

struct FragmentOut {
    @location(0) colour: vec4<f32>,
    @builtin(frag_depth) depth: f32,
};

@fragment
fn fs_main(in: VertexOut) -> FragmentOut {
    let d2 = dot(in.uv, in.uv);
    if (d2 > 1.0) {
        discard;
    }
    let forward = normalize(globals.eye.xyz - in.centre);
    let n = normalize(globals.right.xyz * in.uv.x + globals.up.xyz * in.uv.y + forward * sqrt(1.0 - d2));
    let hit = in.centre + n * in.radius;
    let clip = globals.view_proj * vec4<f32>(hit, 1.0);
    let key = normalize(vec3<f32>(0.4, -0.6, 0.9));
    let fill = normalize(vec3<f32>(-0.7, 0.5, 0.3));
    let diffuse = max(dot(n, key), 0.0) * 0.75 + max(dot(n, fill), 0.0) * 0.25;
    let half_v = normalize(key + forward);
    let specular = pow(max(dot(n, half_v), 0.0), 40.0) * 0.3;
    let rim = pow(1.0 - max(dot(n, forward), 0.0), 2.0) * in.rim;
    let lit = in.colour.rgb * (0.28 + diffuse) + vec3<f32>(specular) + vec3<f32>(1.0, 0.95, 0.6) * rim;
    var out: FragmentOut;
    out.colour = encode(vec4<f32>(lit, in.colour.a));
    out.depth = clip.z / clip.w;
    return out;
}
