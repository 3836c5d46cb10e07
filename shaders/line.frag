// Coverage of one segment of a thick polyline, from the distance to it.
// Written into a one-channel coverage buffer with MAX blending: the union
// of the segments' capsules gives round joins and caps, and no pixel is
// counted twice where segments overlap.
//
// v_data0 = segment (a.x, a.y, b.x, b.y); v_data1 = (half width, arc length
// at a, dash on, dash off), px. u_mode 1 draws a polygon's antialiased edge
// instead: coverage of the half-plane outside the edge. u_mode 2 paints a
// lone segment straight into the image: colour times coverage, premultiplied
// (a single segment has no joins, so nothing can be blended twice).
#version 330 core

in vec2 v_pos;
in vec4 v_data0;
in vec4 v_data1;

uniform int u_mode;
uniform vec4 u_color; // straight RGBA, for u_mode 2

out vec4 o_color;

void main()
{
    vec2 a = v_data0.xy, b = v_data0.zw;
    vec2 ba = b - a, pa = v_pos - a;
    float len = length(ba);
    float t = len > 0.0 ? clamp(dot(pa, ba) / (len * len), 0.0, 1.0) : 0.0;
    float d = length(pa - ba * t);

    if (u_mode == 1) {
        o_color = vec4(clamp(0.5 - d, 0.0, 1.0));
        return;
    }

    float on = v_data1.z, off = v_data1.w;
    if (off > 0.0) {
        // Distance along the path to the nearest "on" stretch: round dashes.
        float s = v_data1.y + t * len;
        float period = on + off;
        float ph = s - period * floor(s / period);
        float along = ph < on ? 0.0 : min(ph - on, period - ph);
        d = length(vec2(d, along));
    }
    // Exact box-filter coverage of a band of half width hw at distance d.
    float hw = v_data1.x;
    float cov = clamp(min(hw, d + 0.5) - max(-hw, d - 0.5), 0.0, 1.0);
    if (u_mode == 2) {
        float a = u_color.a * cov;
        o_color = vec4(u_color.rgb * a, a);
        return;
    }
    o_color = vec4(cov);
}
