// Paint a colour through the coverage buffer (premultiplied output).
#version 330 core

uniform sampler2D u_coverage;
uniform vec4 u_color; // straight RGBA

out vec4 o_color;

void main()
{
    float cov = texelFetch(u_coverage, ivec2(gl_FragCoord.xy), 0).r;
    float a = u_color.a * cov;
    o_color = vec4(u_color.rgb * a, a);
}
