/* A point or direction in 3D (m, or unitless), for the planet and its view,
 * and the few operations on them. */
#ifndef AP_VEC3_H
#define AP_VEC3_H

#include <math.h>

struct vec3 {
    double x, y, z;
};

static inline struct vec3 vec3_add(struct vec3 a, struct vec3 b)
{
    return (struct vec3){a.x + b.x, a.y + b.y, a.z + b.z};
}

static inline struct vec3 vec3_scale(struct vec3 a, double s)
{
    return (struct vec3){a.x * s, a.y * s, a.z * s};
}

static inline double vec3_dot(struct vec3 a, struct vec3 b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static inline double vec3_norm(struct vec3 a)
{
    return sqrt(vec3_dot(a, a));
}

static inline struct vec3 vec3_unit(struct vec3 a)
{
    return vec3_scale(a, 1 / vec3_norm(a));
}

static inline struct vec3 vec3_cross(struct vec3 a, struct vec3 b)
{
    return (struct vec3){a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

/* The angle between a and b, accurate near 0 and pi. */
static inline double vec3_angle(struct vec3 a, struct vec3 b)
{
    return atan2(vec3_norm(vec3_cross(a, b)), vec3_dot(a, b));
}

/* v turned by angle (rad) about +z, counter-clockwise seen from +z. */
static inline struct vec3 vec3_rot_z(struct vec3 v, double angle)
{
    double c = cos(angle), s = sin(angle);
    return (struct vec3){c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

/* Latitude and longitude (rad) of the direction of p, z the polar axis. */
static inline double vec3_lat(struct vec3 p)
{
    return asin(fmax(-1, fmin(1, p.z / vec3_norm(p))));
}

static inline double vec3_lon(struct vec3 p)
{
    return atan2(p.y, p.x);
}

#endif
