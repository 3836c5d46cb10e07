// Markers as signed distance fields: circle, square, diamond, triangle,
// star. Coverage comes from the signed distance, so every shape has an
// exact antialiased outline at any size, plus an outline ring of its own.
//
// v_data0 = (centre x, centre y, circumradius, shape); v_data1.x = edge
// width, px. Shapes: 0 circle, 1 square, 2 diamond, 3 triangle, 4 star.
#version 330 core

in vec2 v_pos;
in vec4 v_data0;
in vec4 v_data1;

uniform vec4 u_color; // fill, straight RGBA
uniform vec4 u_edge;  // outline, straight RGBA

out vec4 o_color;

float sd_box(vec2 p, float h)
{
    vec2 q = abs(p) - vec2(h);
    return length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
}

// Signed distance to a star polygon with `points` outer vertices at radius r
// and as many inner ones at radius r * inner (inner = cos(pi/points) gives a
// regular polygon), first point straight up. Distance is to the nearest
// edge; the sign comes from the even-odd crossing test.
float sd_star(vec2 p, int points, float r, float inner)
{
    const float PI = 3.14159265358979;
    int n = 2 * points;
    float d = 1e9;
    bool inside = false;
    vec2 prev = vec2(0.0, -r);
    for (int i = 1; i <= n; i++) {
        float ang = PI * float(i) / float(points) - 0.5 * PI;
        float rad = (i % 2 == 0) ? r : r * inner;
        vec2 v = rad * vec2(cos(ang), sin(ang));
        vec2 e = v - prev, w = p - prev;
        float t = clamp(dot(w, e) / dot(e, e), 0.0, 1.0);
        d = min(d, length(w - e * t));
        if ((prev.y > p.y) != (v.y > p.y) &&
            p.x < prev.x + (p.y - prev.y) * e.x / e.y)
            inside = !inside;
        prev = v;
    }
    return inside ? -d : d;
}

void main()
{
    vec2 p = v_pos - v_data0.xy;
    float r = v_data0.z;
    int shape = int(v_data0.w + 0.5);
    float d;
    if (shape == 1)
        d = sd_box(p, r * 0.80);
    else if (shape == 2)
        d = (abs(p.x) + abs(p.y) - r) * 0.70710678;
    else if (shape == 3)
        d = sd_star(p, 3, r * 1.2, 0.5); // inner = cos(60 deg): a triangle
    else if (shape == 4)
        d = sd_star(p, 5, r * 1.25, 0.42);
    else
        d = length(p) - r;

    float ew = v_data1.x;
    float outer = clamp(0.5 - (d - ew), 0.0, 1.0); // shape plus outline ring
    float inner = clamp(0.5 - d, 0.0, 1.0);        // shape alone
    float fa = u_color.a * inner;
    float ea = u_edge.a * max(outer - inner, 0.0);
    o_color = vec4(u_color.rgb * fa + u_edge.rgb * ea, fa + ea);
}
