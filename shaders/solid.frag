// A flat colour (premultiplied output): rectangles, and the cover pass of
// a stencil-filled polygon.
#version 330 core

uniform vec4 u_color; // straight RGBA

out vec4 o_color;

void main()
{
    o_color = vec4(u_color.rgb * u_color.a, u_color.a);
}
