// A sphere seen through a pinhole camera, lit by a fixed sun: each pixel's
// ray is intersected with the sphere exactly, and the diffuse light of the
// normal there shades the fill colour. The silhouette's coverage comes from
// the pixel's distance to the limb circle, so the edge is antialiased.
//
// v_data0 = (centre x, centre y, px per view unit, D / R);
// v_data1.x = scale (tan of half the field of view). View units: the view's
// -1..1 square, y up; camera space in units of R, the sphere's centre at
// (0, 0, -D/R).
#version 330 core

in vec2 v_pos;
in vec4 v_data0;
in vec4 v_data1;

uniform vec4 u_color; // straight RGBA

out vec4 o_color;

void main()
{
    vec2 uv = vec2(v_pos.x - v_data0.x, v_data0.y - v_pos.y) / v_data0.z;
    float d = v_data0.w, s = v_data1.x;
    float limb = 1.0 / (sqrt(d * d - 1.0) * s);
    float cover = clamp((limb - length(uv)) * v_data0.z + 0.5, 0.0, 1.0);
    if (cover <= 0.0)
        discard;
    // Inside, or within half a pixel of the limb: the ray's nearest approach
    // (clamped to the surface there), then the normal.
    vec3 ray = normalize(vec3(uv * s, -1.0));
    float b = -ray.z * d, disc = max(b * b - (d * d - 1.0), 0.0);
    vec3 n = normalize(ray * (b - sqrt(disc)) - vec3(0.0, 0.0, -d));
    const vec3 sun = normalize(vec3(-0.45, 0.55, 0.70));
    float light = 0.6 + 0.4 * max(dot(n, sun), 0.0);
    float a = u_color.a * cover;
    o_color = vec4(u_color.rgb * light * a, a);
}
