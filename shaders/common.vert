// Shared vertex shader: every primitive arrives as triangles in image
// pixels (origin top-left, y down) with two vec4s of per-kind data that the
// fragment shaders read. v_pos interpolates to the exact pixel centre.
#version 330 core

layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec4 a_data0;
layout(location = 2) in vec4 a_data1;

uniform vec2 u_size; // image size, px

out vec2 v_pos;
out vec4 v_data0;
out vec4 v_data1;

void main()
{
    v_pos = a_pos;
    v_data0 = a_data0;
    v_data1 = a_data1;
    gl_Position = vec4(a_pos.x / u_size.x * 2.0 - 1.0, 1.0 - a_pos.y / u_size.y * 2.0, 0.0, 1.0);
}
