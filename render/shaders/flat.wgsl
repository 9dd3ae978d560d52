// Unlit geometry with a colour per vertex: the floor grid, R0's axes, thin lines, the trace,
// translucent plane patches.

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    right: vec4<f32>,
    up: vec4<f32>,
    // x: 1 when the shader encodes sRGB
    output: vec4<f32>,
};

@group(0) @binding(0) var<uniform> globals: Globals;

// The target's colour encoding: a non-sRGB target (the egui view texture, WebGL2 canvases) gets
// sRGB-encoded values from the shader, since the hardware will not encode them.
fn encode(c: vec4<f32>) -> vec4<f32> {
    if (globals.output.x < 0.5) {
        return c;
    }
    let rgb = max(c.rgb, vec3<f32>(0.0));
    let low = rgb * 12.92;
    let high = 1.055 * pow(rgb, vec3<f32>(1.0 / 2.4)) - 0.055;
    return vec4<f32>(select(high, low, rgb <= vec3<f32>(0.0031308)), c.a);
}

struct VertexIn {
    @location(0) position: vec3<f32>,
    @location(1) colour: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) colour: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    var out: VertexOut;
    out.clip = globals.view_proj * vec4<f32>(v.position, 1.0);
    out.colour = v.colour;
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    return encode(in.colour);
}
