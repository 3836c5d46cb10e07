/* The least a program that draws with OSMesa does, for bench/run.sh (k):
 * open libOSMesa (and the libLLVM it links), make a 1600x1000 RGBA
 * context current, clear it and wait for the clear. No shader, no font,
 * no file: whatever a fresh apogee process takes beyond this process's
 * wall time is apogee's own.
 *
 *   cc -O2 bench/osmesa_floor.c -ldl -o osmesa_floor && ./osmesa_floor
 *
 * Prints the three steps' milliseconds; exits 1 when OSMesa is missing.
 */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define OSMESA_RGBA 0x1908
#define GL_UNSIGNED_BYTE 0x1401
#define GL_COLOR_BUFFER_BIT 0x4000

typedef void *(*create_fn)(unsigned format, int depth, int stencil, int accum, void *share);
typedef int (*make_current_fn)(void *ctx, void *buf, unsigned type, int w, int h);
typedef void *(*proc_fn)(const char *name);

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

int main(void)
{
    enum { W = 1600, H = 1000 };
    double t0 = now_ms();
    void *lib = dlopen("libOSMesa.so.8", RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "osmesa_floor: %s\n", dlerror());
        return 1;
    }
    double t1 = now_ms();
    create_fn create = (create_fn)dlsym(lib, "OSMesaCreateContextExt");
    make_current_fn make_current = (make_current_fn)dlsym(lib, "OSMesaMakeCurrent");
    proc_fn proc = (proc_fn)dlsym(lib, "OSMesaGetProcAddress");
    unsigned char *buf = malloc((size_t)W * H * 4);
    void *ctx = create && make_current && proc ? create(OSMESA_RGBA, 0, 0, 0, NULL) : NULL;
    if (!ctx || !buf || !make_current(ctx, buf, GL_UNSIGNED_BYTE, W, H)) {
        fprintf(stderr, "osmesa_floor: no context\n");
        return 1;
    }
    double t2 = now_ms();
    void (*clear_color)(float, float, float, float) =
        (void (*)(float, float, float, float))proc("glClearColor");
    void (*clear)(unsigned) = (void (*)(unsigned))proc("glClear");
    void (*finish)(void) = (void (*)(void))proc("glFinish");
    clear_color(1, 1, 1, 1);
    clear(GL_COLOR_BUFFER_BIT);
    finish();
    double t3 = now_ms();
    printf("dlopen %.1f ms, context %.1f ms, first clear %.1f ms, total %.1f ms\n", t1 - t0,
           t2 - t1, t3 - t2, t3 - t0);
    return 0;
}
