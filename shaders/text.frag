// Glyphs from the atlas. Glyph quads sit on whole pixels, so the
// interpolated texel coordinate floors to exactly one atlas texel: the
// FreeType coverage is reproduced as rasterised, with no resampling blur.
#version 330 core

in vec2 v_pos;
in vec4 v_data0; // (atlas x, atlas y) in texels

uniform sampler2D u_atlas;
uniform vec4 u_color; // straight RGBA

out vec4 o_color;

void main()
{
    float cov = texelFetch(u_atlas, ivec2(floor(v_data0.xy)), 0).r;
    float a = u_color.a * cov;
    o_color = vec4(u_color.rgb * a, a);
}
