/* A point or direction in 3D (m, or unitless), for the planet and its view. */
#ifndef AP_VEC3_H
#define AP_VEC3_H

struct vec3 {
    double x, y, z;
};

#endif
