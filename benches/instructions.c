/* A minimal FMI 2.0 master for benches/instructions.sh: loads TrackingController and a plant
 * (UavPlant or UavPlant6Dof) through dlopen, flies the paper's closed loop (or, for the 6-DOF
 * plant alone, a course ramp of 1/16 rad/s), and calls the measured FMU's fmi2DoStep through
 * measured_do_step() only after the transient, so that callgrind --toggle-collect=measured_do_step
 * counts exactly the instructions of N fmi2DoStep calls. Only the C ABI is used, so the same
 * driver measures any commit of the project.
 *
 * usage: instructions MEASURED PLANT_LIB PLANT_GUID CONTROLLER_LIB CONTROLLER_GUID H LATENCY
 *                     TRANSIENT_STEPS MEASURED_STEPS WIND_EAST_VR PLANT_LATENCY_VR
 *                     CONTROLLER_LATENCY_VR
 * MEASURED: plant, controller or plant6dof (plant6dof: the controller arguments are ignored). */
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *Component;
typedef unsigned int ValueReference;
typedef int Status;
typedef struct {
    void (*logger)(void *, const char *, Status, const char *, const char *, ...);
    void *(*allocate)(size_t, size_t);
    void (*free_memory)(void *);
    void (*step_finished)(void *, Status);
    void *environment;
} Callbacks;

typedef Component (*InstantiateFn)(const char *, int, const char *, const char *, const Callbacks *, int, int);
typedef Status (*SetupFn)(Component, int, double, double, int, double);
typedef Status (*ModeFn)(Component);
typedef Status (*RealFn)(Component, const ValueReference *, size_t, double *);
typedef Status (*SetRealFn)(Component, const ValueReference *, size_t, const double *);
typedef Status (*DoStepFn)(Component, double, double, int);
typedef void (*FreeFn)(Component);

typedef struct {
    Component c;
    SetRealFn set_real;
    RealFn get_real;
    DoStepFn do_step;
    ModeFn terminate;
    FreeFn free_instance;
} Fmu;

static void logger(void *env, const char *name, Status status, const char *category, const char *message, ...) {
    (void)env;
    if (status == 0) return;
    va_list args;
    va_start(args, message);
    fprintf(stderr, "%s [%s] status %d: ", name, category, status);
    vfprintf(stderr, message, args);
    fputc('\n', stderr);
    va_end(args);
}

static void *symbol(void *lib, const char *name) {
    void *f = dlsym(lib, name);
    if (!f) {
        fprintf(stderr, "instructions: %s not found: %s\n", name, dlerror());
        exit(2);
    }
    return f;
}

static void check(Status s, const char *what) {
    if (s != 0) {
        fprintf(stderr, "instructions: %s returned status %d\n", what, s);
        exit(3);
    }
}

static Fmu load(const char *path, const char *guid, ValueReference latency_vr, double latency,
                ValueReference wind_vr, double wind_east) {
    static const Callbacks callbacks = {logger, calloc, free, NULL, NULL};
    void *lib = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!lib) {
        fprintf(stderr, "instructions: cannot load %s: %s\n", path, dlerror());
        exit(2);
    }
    Fmu f;
    InstantiateFn instantiate = (InstantiateFn)symbol(lib, "fmi2Instantiate");
    f.set_real = (SetRealFn)symbol(lib, "fmi2SetReal");
    f.get_real = (RealFn)symbol(lib, "fmi2GetReal");
    f.do_step = (DoStepFn)symbol(lib, "fmi2DoStep");
    f.terminate = (ModeFn)symbol(lib, "fmi2Terminate");
    f.free_instance = (FreeFn)symbol(lib, "fmi2FreeInstance");
    f.c = instantiate("bench", 1 /* fmi2CoSimulation */, guid, "file:///tmp/", &callbacks, 0, 0);
    if (!f.c) {
        fprintf(stderr, "instructions: fmi2Instantiate of %s failed\n", path);
        exit(3);
    }
    check(((SetupFn)symbol(lib, "fmi2SetupExperiment"))(f.c, 0, 0.0, 0.0, 0, 0.0), "fmi2SetupExperiment");
    check(((ModeFn)symbol(lib, "fmi2EnterInitializationMode"))(f.c), "fmi2EnterInitializationMode");
    if (wind_vr != (ValueReference)-1) check(f.set_real(f.c, &wind_vr, 1, &wind_east), "fmi2SetReal wind");
    if (latency_vr != (ValueReference)-1) check(f.set_real(f.c, &latency_vr, 1, &latency), "fmi2SetReal latency");
    check(((ModeFn)symbol(lib, "fmi2ExitInitializationMode"))(f.c), "fmi2ExitInitializationMode");
    return f;
}

/* The one function callgrind counts (--toggle-collect). */
__attribute__((noinline)) Status measured_do_step(const Fmu *f, double t, double h) {
    return f->do_step(f->c, t, h, 1);
}

int main(int argc, char **argv) {
    if (argc != 13) {
        fprintf(stderr, "usage: %s plant|controller|plant6dof PLANT_LIB PLANT_GUID CONTROLLER_LIB CONTROLLER_GUID H LATENCY TRANSIENT MEASURED WIND_EAST_VR PLANT_LATENCY_VR CONTROLLER_LATENCY_VR\n", argv[0]);
        return 2;
    }
    const char *measured = argv[1];
    double h = atof(argv[6]), latency = atof(argv[7]);
    long transient = atol(argv[8]), steps = atol(argv[9]);
    ValueReference wind_vr = (ValueReference)atol(argv[10]);
    ValueReference plant_latency_vr = (ValueReference)atol(argv[11]);
    ValueReference controller_latency_vr = (ValueReference)atol(argv[12]);
    int six_dof = strcmp(measured, "plant6dof") == 0;
    int time_controller = strcmp(measured, "controller") == 0;

    Fmu plant = load(argv[2], argv[3], latency > 0 ? plant_latency_vr : (ValueReference)-1, latency, wind_vr, 3.0);
    Fmu controller = {0};
    if (!six_dof)
        controller = load(argv[4], argv[5], latency > 0 ? controller_latency_vr : (ValueReference)-1, latency,
                          (ValueReference)-1, 0.0);

    /* Both plants: commands at 0-2, position/velocity/wind at 3-11; the controller: its
     * measurements at 0-8, its commands at 9-11 (the model descriptions). */
    ValueReference plant_out[9], ctrl_in[9], ctrl_cmd[3], plant_cmd[3];
    for (int k = 0; k < 9; ++k) plant_out[k] = 3 + k, ctrl_in[k] = k;
    for (int k = 0; k < 3; ++k) ctrl_cmd[k] = 9 + k, plant_cmd[k] = k;
    double measured_values[9], command[3] = {20.0, 0.0, 100.0};
    ValueReference course_vr = 1;

    double t = 0.0;
    for (long k = 0; k < transient + steps; ++k) {
        int count = k >= transient;
        if (six_dof) {
            double course = t / 16.0;
            check(plant.set_real(plant.c, &course_vr, 1, &course), "fmi2SetReal course");
            check(count ? measured_do_step(&plant, t, h) : plant.do_step(plant.c, t, h, 1), "plant fmi2DoStep");
        } else {
            check(plant.get_real(plant.c, plant_out, 9, measured_values), "plant fmi2GetReal");
            check(controller.set_real(controller.c, ctrl_in, 9, measured_values), "controller fmi2SetReal");
            check(count && time_controller ? measured_do_step(&controller, t, h)
                                           : controller.do_step(controller.c, t, h, 1),
                  "controller fmi2DoStep");
            check(controller.get_real(controller.c, ctrl_cmd, 3, command), "controller fmi2GetReal");
            check(plant.set_real(plant.c, plant_cmd, 3, command), "plant fmi2SetReal");
            check(count && !time_controller ? measured_do_step(&plant, t, h) : plant.do_step(plant.c, t, h, 1),
                  "plant fmi2DoStep");
        }
        t += h;
    }
    plant.terminate(plant.c);
    plant.free_instance(plant.c);
    if (!six_dof) {
        controller.terminate(controller.c);
        controller.free_instance(controller.c);
    }
    return 0;
}
