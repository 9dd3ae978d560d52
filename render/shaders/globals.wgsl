// What every shader shares, put before each of them (WGSL has no includes): the frame's
// globals and the target's colour encoding.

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
