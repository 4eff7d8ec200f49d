// TaskMan Studio scene shader: instanced unit primitives and mesh parts, simple lighting.

struct Uniforms {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,
    light_dir: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct VertexIn {
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) rot0: vec4<f32>,
    @location(3) rot1: vec4<f32>,
    @location(4) rot2: vec4<f32>,
    @location(5) translation: vec4<f32>,
    @location(6) scale: vec4<f32>,
    @location(7) color: vec4<f32>,
};

struct VertexOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

fn linear_to_srgb(c: vec3<f32>) -> vec3<f32> {
    let lo = c * 12.92;
    let hi = 1.055 * pow(c, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(hi, lo, c <= vec3<f32>(0.0031308));
}

fn srgb_to_linear(c: vec3<f32>) -> vec3<f32> {
    let lo = c / 12.92;
    let hi = pow((c + 0.055) / 1.055, vec3<f32>(2.4));
    return select(hi, lo, c <= vec3<f32>(0.04045));
}

@vertex
fn vs_main(v: VertexIn) -> VertexOut {
    let r = mat3x3<f32>(v.rot0.xyz, v.rot1.xyz, v.rot2.xyz);
    let s = max(abs(v.scale.xyz), vec3<f32>(1e-9));
    let world = r * (v.pos * v.scale.xyz) + v.translation.xyz;
    var out: VertexOut;
    out.clip = u.view_proj * vec4<f32>(world, 1.0);
    out.world = world;
    // Inverse-transpose of rotation * scale applied to the normal.
    out.normal = r * (v.normal / s);
    out.color = vec4<f32>(srgb_to_linear(clamp(v.color.rgb, vec3<f32>(0.0), vec3<f32>(1.0))), v.color.a);
    return out;
}

@fragment
fn fs_main(in: VertexOut) -> @location(0) vec4<f32> {
    var n = in.normal;
    if (dot(n, n) < 1e-12) {
        // Meshes without normals: the face normal from screen-space derivatives.
        n = cross(dpdx(in.world), dpdy(in.world));
    }
    n = normalize(n);
    let view = normalize(u.eye.xyz - in.world);
    // Two-sided: loaded meshes do not always wind consistently.
    if (dot(n, view) < 0.0) {
        n = -n;
    }
    let l = normalize(u.light_dir.xyz);
    let key = max(dot(n, l), 0.0);
    let head = max(dot(n, view), 0.0);
    let sky = 0.5 + 0.5 * n.z;
    let h = normalize(l + view);
    let spec = pow(max(dot(n, h), 0.0), 48.0) * 0.25;
    // Dark materials (black anodised hands such as the Allegro) keep a floor of albedo, so
    // their shading reads, and get a colourless rim where they turn away from the eye, so
    // their outline stands out against the dark background; bright ones are unchanged.
    let albedo = max(in.color.rgb, vec3<f32>(0.03));
    let darkness = 1.0 - clamp(dot(in.color.rgb, vec3<f32>(0.2126, 0.7152, 0.0722)) * 12.0, 0.0, 1.0);
    let rim = pow(1.0 - head, 2.0) * 0.3 * darkness;
    // A faint colourless head-light term keeps black materials' shapes readable.
    let lit = albedo * (0.12 + 0.10 * sky + 0.55 * key + 0.30 * head)
        + vec3<f32>(spec + (0.035 + 0.03 * darkness) * head + rim);
    // The target is plain Rgba8Unorm holding sRGB-encoded values (no sRGB view formats
    // needed, which GL-class adapters lack).
    return vec4<f32>(linear_to_srgb(clamp(lit, vec3<f32>(0.0), vec3<f32>(1.0))), in.color.a);
}
