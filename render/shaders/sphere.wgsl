// Point markers as sphere impostors: one camera-facing triangle per point, shaded as a true sphere in
// the fragment shader, which also writes the sphere's own depth (so markers meet the arm and each
// other correctly). One triangle a marker instead of a tessellated sphere: 10 000 markers stay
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
    // From the centre to the eye, and halfway between it and the key light: the same over the
    // whole marker, so worked out once for its three corners rather than at every pixel.
    @location(5) @interpolate(flat) forward: vec3<f32>,
    @location(6) @interpolate(flat) half_v: vec3<f32>,
};

const KEY: vec3<f32> = vec3<f32>(0.346844, -0.520266, 0.780399);
const FILL: vec3<f32> = vec3<f32>(-0.7683498, 0.5488213, 0.3292928);

@vertex
fn vs_main(@builtin(vertex_index) index: u32, i: InstanceIn) -> VertexOut {
    // One triangle whose inscribed circle is the marker's disc (a little larger than the
    // sphere: perspective shows slightly more than its silhouette): half the triangles of a
    // quad for the same pixels, and a software rasteriser pays by the triangle.
    var corners = array<vec2<f32>, 3>(
        vec2<f32>(-1.7320508, -1.0), vec2<f32>(1.7320508, -1.0), vec2<f32>(0.0, 2.0),
    );
    let c = corners[index] * 1.15;
    let centre = i.centre_radius.xyz;
    let radius = i.centre_radius.w;
    // A little larger than the sphere: perspective shows slightly more than its silhouette.
    let world = centre + (globals.right.xyz * c.x + globals.up.xyz * c.y) * radius;
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(world, 1.0);
    out.uv = c;
    out.centre = centre;
    out.radius = radius;
    out.colour = i.colour;
    out.rim = i.extra.x;
    out.forward = normalize(globals.eye.xyz - centre);
    out.half_v = normalize(KEY + out.forward);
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
    let forward = in.forward;
    // forward points at the eye from the marker, not along the view: off the view's axis the three
    // are not orthonormal, so the normal is made unit again.
    let n = normalize(globals.right.xyz * in.uv.x + globals.up.xyz * in.uv.y + forward * sqrt(1.0 - d2));
    let hit = in.centre + n * in.radius;
    let clip = globals.view_proj * vec4<f32>(hit, 1.0);
    let diffuse = max(dot(n, KEY), 0.0) * 0.75 + max(dot(n, FILL), 0.0) * 0.25;
    // The 40th power of the highlight by squaring (x^32 · x^8), cheaper than pow.
    let h = max(dot(n, in.half_v), 0.0);
    let h2 = h * h;
    let h8 = h2 * h2 * h2 * h2;
    let h32 = h8 * h8 * h8 * h8;
    let specular = h32 * h8 * 0.3;
    let edge = 1.0 - max(dot(n, forward), 0.0);
    let rim = edge * edge * in.rim;
    let lit = in.colour.rgb * (0.28 + diffuse) + vec3<f32>(specular) + vec3<f32>(1.0, 0.95, 0.6) * rim;
    var out: FragmentOut;
    out.colour = encode(vec4<f32>(lit, in.colour.a));
    out.depth = clip.z / clip.w;
    return out;
}
