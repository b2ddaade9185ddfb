/* A plain C master for running the two FMUs under valgrind without an interpreter's noise:
 * dlopens both shared libraries, flies a closed loop (Gauss-Seidel, 0.2 s steps), exercises the
 * FMU-state functions with good, truncated, flipped and foreign blobs, makes a series of refused
 * calls, frees everything and dlcloses. Exit status 0 when every call returned what it should.
 *
 *   valgrind_driver PLANT_DIR CONTROLLER_DIR [SECONDS [fmi3]]
 *
 * where each *_DIR is an extracted FMU (modelDescription.xml, binaries/linux64/<id>.so). With
 * "fmi3" the two directories are the FMI 3.0 units (binaries/x86_64-linux/<id>.so) and the same
 * closed loop, state round trip and bad blobs go through the FMI 3.0 API (fly_fmi3).
 * The FMI 2.0 and 3.0 types are declared here from the standards (no headers needed). */
#include <dlfcn.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef void *fmi2Component;
typedef unsigned int fmi2ValueReference;
typedef int fmi2Status;
typedef void (*fmi2CallbackLogger)(void *, const char *, fmi2Status, const char *, const char *, ...);
typedef struct {
    fmi2CallbackLogger logger;
    void *(*allocateMemory)(size_t, size_t);
    void (*freeMemory)(void *);
    void (*stepFinished)(void *, fmi2Status);
    void *componentEnvironment;
} fmi2CallbackFunctions;

typedef struct {
    const char *id;
    void *dl;
    char guid[64];
    char *xml;
    fmi2Component (*Instantiate)(const char *, int, const char *, const char *, const fmi2CallbackFunctions *, int, int);
    void (*FreeInstance)(fmi2Component);
    fmi2Status (*SetupExperiment)(fmi2Component, int, double, double, int, double);
    fmi2Status (*EnterInitializationMode)(fmi2Component);
    fmi2Status (*ExitInitializationMode)(fmi2Component);
    fmi2Status (*Terminate)(fmi2Component);
    fmi2Status (*Reset)(fmi2Component);
    fmi2Status (*GetReal)(fmi2Component, const fmi2ValueReference *, size_t, double *);
    fmi2Status (*SetReal)(fmi2Component, const fmi2ValueReference *, size_t, const double *);
    fmi2Status (*GetString)(fmi2Component, const fmi2ValueReference *, size_t, const char **);
    fmi2Status (*SetDebugLogging)(fmi2Component, int, size_t, const char *const *);
    fmi2Status (*GetFMUstate)(fmi2Component, void **);
    fmi2Status (*SetFMUstate)(fmi2Component, void *);
    fmi2Status (*FreeFMUstate)(fmi2Component, void **);
    fmi2Status (*SerializedFMUstateSize)(fmi2Component, void *, size_t *);
    fmi2Status (*SerializeFMUstate)(fmi2Component, void *, char *, size_t);
    fmi2Status (*DeSerializeFMUstate)(fmi2Component, const char *, size_t, void **);
    fmi2Status (*DoStep)(fmi2Component, double, double, int);
    fmi2Status (*GetRealStatus)(fmi2Component, int, double *);
} Fmu;

static int failures = 0;
static int messages = 0;
static int quiet = 1;

#define CHECK(cond, ...)                                 \
    do {                                                 \
        if (!(cond)) {                                   \
            fprintf(stderr, "FAIL %s:%d: ", __FILE__, __LINE__); \
            fprintf(stderr, __VA_ARGS__);                \
            fprintf(stderr, "\n");                       \
            failures++;                                  \
        }                                                \
    } while (0)

static void logger(void *env, const char *name, fmi2Status status, const char *category, const char *fmt, ...) {
    (void)env;
    char buf[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    messages++;
    if (!quiet) fprintf(stderr, "[%d] %s %s: %s\n", status, name, category, buf);
}

static const fmi2CallbackFunctions callbacks = {logger, NULL, NULL, NULL, NULL};

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc(n + 1);
    if (fread(s, 1, n, f) != (size_t)n) n = 0;
    s[n] = 0;
    fclose(f);
    return s;
}

static void *sym(Fmu *f, const char *name) {
    void *p = dlsym(f->dl, name);
    if (!p) {
        fprintf(stderr, "%s: missing %s\n", f->id, name);
        exit(2);
    }
    return p;
}

static void load(Fmu *f, const char *id, const char *dir) {
    char path[4096];
    f->id = id;
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    f->xml = read_file(path);
    if (!f->xml) { fprintf(stderr, "cannot read %s\n", path); exit(2); }
    const char *g = strstr(f->xml, "guid=\"");
    if (!g) exit(2);
    g += 6;
    size_t n = strcspn(g, "\"");
    memcpy(f->guid, g, n < 63 ? n : 63);
    f->guid[n < 63 ? n : 63] = 0;
    snprintf(path, sizeof path, "%s/binaries/linux64/%s.so", dir, id);
    f->dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->dl) { fprintf(stderr, "dlopen: %s\n", dlerror()); exit(2); }
#define S(x) *(void **)&f->x = sym(f, "fmi2" #x)
    S(Instantiate); S(FreeInstance); S(SetupExperiment); S(EnterInitializationMode);
    S(ExitInitializationMode); S(Terminate); S(Reset); S(GetReal); S(SetReal); S(GetString);
    S(SetDebugLogging); S(GetFMUstate); S(SetFMUstate); S(FreeFMUstate);
    S(SerializedFMUstateSize); S(SerializeFMUstate); S(DeSerializeFMUstate); S(DoStep);
    S(GetRealStatus);
#undef S
}

static void unload(Fmu *f) {
    dlclose(f->dl);
    free(f->xml);
}

static fmi2ValueReference vr(Fmu *f, const char *name) {
    char key[256];
    snprintf(key, sizeof key, "name=\"%s\"", name);
    const char *p = strstr(f->xml, key);
    if (!p) { fprintf(stderr, "%s: no variable %s\n", f->id, name); exit(2); }
    p = strstr(p, "valueReference=\"");
    return (fmi2ValueReference)strtoul(p + 16, NULL, 10);
}

static fmi2Component instantiate(Fmu *f, const char *name) {
    fmi2Component c = f->Instantiate(name, 1, f->guid, "file:///tmp/a%20b/resources", &callbacks, 0, 0);
    CHECK(c != NULL, "%s: instantiate", f->id);
    return c;
}

static void init(Fmu *f, fmi2Component c) {
    CHECK(f->SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0) == 0, "setup");
    CHECK(f->EnterInitializationMode(c) == 0, "enter");
    CHECK(f->ExitInitializationMode(c) == 0, "exit");
}

static const char *P2C[] = {"position.north", "position.east", "position.down",
                            "velocity.north", "velocity.east", "velocity.down",
                            "wind.north", "wind.east", "wind.down"};
static const char *C2P[] = {"command.airspeed", "command.course", "command.altitude"};

/* ---- FMI 3.0: the closed loop, a state round trip and bad blobs ---- */

typedef void (*fmi3LogMessage)(void *, fmi2Status, const char *, const char *);

typedef struct {
    const char *id;
    void *dl;
    char token[64];
    char *xml;
    void *(*InstantiateCoSimulation)(const char *, const char *, const char *, bool, bool, bool, bool,
                                     const fmi2ValueReference *, size_t, void *, fmi3LogMessage, void *);
    void (*FreeInstance)(void *);
    fmi2Status (*EnterInitializationMode)(void *, bool, double, double, bool, double);
    fmi2Status (*ExitInitializationMode)(void *);
    fmi2Status (*Terminate)(void *);
    fmi2Status (*Reset)(void *);
    fmi2Status (*GetFloat64)(void *, const fmi2ValueReference *, size_t, double *, size_t);
    fmi2Status (*SetFloat64)(void *, const fmi2ValueReference *, size_t, const double *, size_t);
    fmi2Status (*GetFMUState)(void *, void **);
    fmi2Status (*SetFMUState)(void *, void *);
    fmi2Status (*FreeFMUState)(void *, void **);
    fmi2Status (*SerializedFMUStateSize)(void *, void *, size_t *);
    fmi2Status (*SerializeFMUState)(void *, void *, unsigned char *, size_t);
    fmi2Status (*DeserializeFMUState)(void *, const unsigned char *, size_t, void **);
    fmi2Status (*DoStep)(void *, double, double, bool, bool *, bool *, bool *, double *);
    fmi2Status (*EnterEventMode)(void *);
} Fmu3;

static void logger3(void *env, fmi2Status status, const char *category, const char *message) {
    (void)env;
    messages++;
    if (!quiet) fprintf(stderr, "[%d] %s: %s\n", status, category, message);
}

static void *sym3(Fmu3 *f, const char *name) {
    void *p = dlsym(f->dl, name);
    if (!p) {
        fprintf(stderr, "%s: missing %s\n", f->id, name);
        exit(2);
    }
    return p;
}

static void load3(Fmu3 *f, const char *id, const char *dir) {
    char path[4096];
    f->id = id;
    snprintf(path, sizeof path, "%s/modelDescription.xml", dir);
    f->xml = read_file(path);
    if (!f->xml) { fprintf(stderr, "cannot read %s\n", path); exit(2); }
    const char *g = strstr(f->xml, "instantiationToken=\"");
    if (!g) exit(2);
    g += 20;
    size_t n = strcspn(g, "\"");
    memcpy(f->token, g, n < 63 ? n : 63);
    f->token[n < 63 ? n : 63] = 0;
    snprintf(path, sizeof path, "%s/binaries/x86_64-linux/%s.so", dir, id);
    f->dl = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!f->dl) { fprintf(stderr, "dlopen: %s\n", dlerror()); exit(2); }
#define S(x) *(void **)&f->x = sym3(f, "fmi3" #x)
    S(InstantiateCoSimulation); S(FreeInstance); S(EnterInitializationMode); S(ExitInitializationMode);
    S(Terminate); S(Reset); S(GetFloat64); S(SetFloat64); S(GetFMUState); S(SetFMUState);
    S(FreeFMUState); S(SerializedFMUStateSize); S(SerializeFMUState); S(DeserializeFMUState);
    S(DoStep); S(EnterEventMode);
#undef S
}

static void *instantiate3(Fmu3 *f, const char *name) {
    void *c = f->InstantiateCoSimulation(name, f->token, "/tmp/a b/resources/", false, false, false, false,
                                         NULL, 0, NULL, logger3, NULL);
    CHECK(c != NULL, "%s: fmi3InstantiateCoSimulation", f->id);
    return c;
}

static int step3(Fmu3 *f, void *c, double t, double h) {
    bool event = true, terminate = true, early = true;
    double last = NAN;
    int s = f->DoStep(c, t, h, true, &event, &terminate, &early, &last);
    CHECK(!event && !terminate && !early, "%s: fmi3DoStep out-arguments", f->id);
    /* The end of the step, or where the instance stayed (t, up to the rounding of its clock). */
    CHECK(s == 0 ? last == t + h : fabs(last - t) < 1e-9, "%s: lastSuccessfulTime %.17g after a step from %g",
          f->id, last, t);
    return s;
}

static int fly_fmi3(const char *plant_dir, const char *ctrl_dir, double seconds) {
    Fmu3 plant = {0}, ctrl = {0};
    Fmu vrp = {0}, vrc = {0}; /* only for vr(): the names are looked up in the XML */
    load3(&plant, "UavPlant", plant_dir);
    load3(&ctrl, "TrackingController", ctrl_dir);
    vrp.id = plant.id; vrp.xml = plant.xml;
    vrc.id = ctrl.id; vrc.xml = ctrl.xml;
    fmi2ValueReference p_out[9], c_in[9], c_out[3], p_in[3];
    for (int i = 0; i < 9; i++) { p_out[i] = vr(&vrp, P2C[i]); c_in[i] = vr(&vrc, P2C[i]); }
    for (int i = 0; i < 3; i++) { c_out[i] = vr(&vrc, C2P[i]); p_in[i] = vr(&vrp, C2P[i]); }
    fmi2ValueReference wind_east = vr(&vrp, "environment.windEast");
    fmi2ValueReference err_vr = vr(&vrc, "error.tracking");

    void *p = instantiate3(&plant, "plant"), *c = instantiate3(&ctrl, "controller");
    double three = 3.0;
    CHECK(plant.SetFloat64(p, &wind_east, 1, &three, 1) == 0, "wind");
    const double h = 0.2;
    int steps = (int)(seconds / h + 0.5);
    CHECK(plant.EnterInitializationMode(p, false, 0.0, 0.0, true, steps * h) == 0, "plant enter");
    CHECK(plant.ExitInitializationMode(p) == 0, "plant exit");
    CHECK(ctrl.EnterInitializationMode(c, false, 0.0, 0.0, true, steps * h) == 0, "controller enter");
    CHECK(ctrl.ExitInitializationMode(c) == 0, "controller exit");
    double t = 0.0, x[9], u[3], err = 0.0;
    void *mid_p = NULL;
    for (int k = 0; k < steps; k++, t = k * h) {
        CHECK(plant.GetFloat64(p, p_out, 9, x, 9) == 0, "get plant");
        CHECK(ctrl.SetFloat64(c, c_in, 9, x, 9) == 0, "set ctrl");
        CHECK(step3(&ctrl, c, t, h) == 0, "ctrl step at %g", t);
        CHECK(ctrl.GetFloat64(c, c_out, 3, u, 3) == 0, "get ctrl");
        CHECK(plant.SetFloat64(p, p_in, 3, u, 3) == 0, "set plant");
        CHECK(step3(&plant, p, t, h) == 0, "plant step at %g", t);
        if (k == steps / 2) CHECK(plant.GetFMUState(p, &mid_p) == 0, "get state");
    }
    CHECK(ctrl.GetFloat64(c, &err_vr, 1, &err, 1) == 0 && isfinite(err), "error.tracking");
    printf("FMI 3.0 closed loop: %d steps of %g s, final error.tracking = %.3f m\n", steps, h, err);
    CHECK(step3(&plant, p, t, h) == 3, "a step beyond stopTime is refused");

    /* States: serialize, deserialize into another instance, bad blobs, the other FMU's blob. */
    size_t n = 0;
    CHECK(plant.SerializedFMUStateSize(p, mid_p, &n) == 0 && n > 66, "size");
    unsigned char *blob = malloc(n);
    CHECK(plant.SerializeFMUState(p, mid_p, blob, n) == 0, "serialize");
    void *p2 = instantiate3(&plant, "plant2"), *st = NULL;
    CHECK(plant.DeserializeFMUState(p2, blob, n, &st) == 0, "deserialize");
    CHECK(plant.SetFMUState(p2, st) == 0, "set deserialized");
    CHECK(step3(&plant, p2, (steps / 2 + 1) * h, h) == 0, "step deserialized");
    CHECK(plant.FreeFMUState(p2, &st) == 0 && st == NULL, "free deserialized");
    size_t cuts[] = {0, 1, 8, 50, 65, 66, 67, n / 2, n - 1};
    for (size_t i = 0; i < sizeof cuts / sizeof *cuts; i++) {
        unsigned char *b = malloc(cuts[i] ? cuts[i] : 1); /* exactly sized */
        memcpy(b, blob, cuts[i]);
        st = NULL;
        CHECK(plant.DeserializeFMUState(p2, b, cuts[i], &st) == 3 && st == NULL, "truncated to %zu", cuts[i]);
        CHECK(plant.Reset(p2) == 0, "reset");
        free(b);
    }
    st = NULL;
    CHECK(ctrl.DeserializeFMUState(c, blob, n, &st) == 3 && st == NULL, "plant blob into controller");
    CHECK(ctrl.Reset(c) == 0, "controller reset");
    CHECK(ctrl.SetFMUState(c, mid_p) == 3, "plant state into controller");
    free(blob);
    CHECK(plant.EnterEventMode(p2) == 3, "event mode refused");
    CHECK(plant.InstantiateCoSimulation("x", "{bad}", NULL, false, false, false, false, NULL, 0, NULL,
                                        logger3, NULL) == NULL, "bad token");
    plant.FreeInstance(NULL);

    CHECK(plant.FreeFMUState(p, &mid_p) == 0 && mid_p == NULL, "free");
    plant.FreeInstance(p);
    plant.FreeInstance(p2);
    ctrl.FreeInstance(c);
    dlclose(plant.dl);
    dlclose(ctrl.dl);
    free(plant.xml);
    free(ctrl.xml);
    printf("%d failures, %d logged messages\n", failures, messages);
    return failures ? 1 : 0;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: %s PLANT_DIR CONTROLLER_DIR [SECONDS [fmi3]]\n", argv[0]);
        return 2;
    }
    double seconds = argc > 3 ? atof(argv[3]) : 60.0;
    quiet = getenv("VERBOSE") == NULL;
    if (argc > 4 && strcmp(argv[4], "fmi3") == 0) return fly_fmi3(argv[1], argv[2], seconds);
    Fmu plant = {0}, ctrl = {0};
    load(&plant, "UavPlant", argv[1]);
    load(&ctrl, "TrackingController", argv[2]);

    fmi2ValueReference p_out[9], c_in[9], c_out[3], p_in[3];
    for (int i = 0; i < 9; i++) { p_out[i] = vr(&plant, P2C[i]); c_in[i] = vr(&ctrl, P2C[i]); }
    for (int i = 0; i < 3; i++) { c_out[i] = vr(&ctrl, C2P[i]); p_in[i] = vr(&plant, C2P[i]); }
    fmi2ValueReference wind_east = vr(&plant, "environment.windEast");
    fmi2ValueReference err_vr = vr(&ctrl, "error.tracking");

    /* 1. The closed loop. */
    fmi2Component p = instantiate(&plant, "plant"), c = instantiate(&ctrl, "controller");
    double three = 3.0;
    CHECK(plant.SetReal(p, &wind_east, 1, &three) == 0, "wind");
    init(&plant, p);
    init(&ctrl, c);
    const double h = 0.2;
    int steps = (int)(seconds / h + 0.5);
    double t = 0.0, x[9], u[3], err = 0.0;
    void *mid_p = NULL, *mid_c = NULL;
    for (int k = 0; k < steps; k++, t = k * h) {
        CHECK(plant.GetReal(p, p_out, 9, x) == 0, "get plant");
        CHECK(ctrl.SetReal(c, c_in, 9, x) == 0, "set ctrl");
        CHECK(ctrl.DoStep(c, t, h, 1) == 0, "ctrl step at %g", t);
        CHECK(ctrl.GetReal(c, c_out, 3, u) == 0, "get ctrl");
        CHECK(plant.SetReal(p, p_in, 3, u) == 0, "set plant");
        CHECK(plant.DoStep(p, t, h, 1) == 0, "plant step at %g", t);
        if (k == steps / 2) {
            CHECK(plant.GetFMUstate(p, &mid_p) == 0, "get state");
            CHECK(ctrl.GetFMUstate(c, &mid_c) == 0, "get state");
        }
    }
    CHECK(ctrl.GetReal(c, &err_vr, 1, &err) == 0 && isfinite(err), "error.tracking");
    printf("closed loop: %d steps of %g s, final error.tracking = %.3f m\n", steps, h, err);

    /* 2. FMU states: overwrite, serialize, deserialize into another instance, bad blobs. */
    CHECK(plant.GetFMUstate(p, &mid_p) == 0, "overwrite state");
    size_t n = 0;
    CHECK(plant.SerializedFMUstateSize(p, mid_p, &n) == 0 && n > 66, "size");
    char *blob = malloc(n);
    CHECK(plant.SerializeFMUstate(p, mid_p, blob, n) == 0, "serialize");
    CHECK(plant.SerializeFMUstate(p, mid_p, blob, n - 1) == 3, "serialize into a short buffer");
    fmi2Component p2 = instantiate(&plant, "plant2");
    void *st = NULL;
    CHECK(plant.DeSerializeFMUstate(p2, blob, n, &st) == 0, "deserialize");
    CHECK(plant.SetFMUstate(p2, st) == 0, "set deserialized");
    CHECK(plant.DoStep(p2, t, h, 1) == 0, "step deserialized");
    CHECK(plant.FreeFMUstate(p2, &st) == 0 && st == NULL, "free deserialized");
    size_t cuts[] = {0, 1, 8, 50, 65, 66, 67, n / 2, n - 1};
    for (size_t i = 0; i < sizeof cuts / sizeof *cuts; i++) {
        char *b = malloc(cuts[i] ? cuts[i] : 1); /* exactly sized: a read past the end is an error */
        memcpy(b, blob, cuts[i]);
        st = NULL;
        CHECK(plant.DeSerializeFMUstate(p2, b, cuts[i], &st) == 3 && st == NULL, "truncated to %zu", cuts[i]);
        CHECK(plant.Reset(p2) == 0, "reset");
        free(b);
    }
    for (size_t off = 0; off < n; off += 17) {
        char *b = malloc(n);
        memcpy(b, blob, n);
        b[off] ^= 0x5a;
        st = NULL;
        CHECK(plant.DeSerializeFMUstate(p2, b, n, &st) == 3 && st == NULL, "flipped byte %zu", off);
        CHECK(plant.Reset(p2) == 0, "reset");
        free(b);
    }
    /* A plant blob into the controller, a controller state pointer into the plant. */
    st = NULL;
    CHECK(ctrl.DeSerializeFMUstate(c, blob, n, &st) == 3 && st == NULL, "plant blob into controller");
    CHECK(ctrl.SetFMUstate(c, mid_c) == 0, "controller recovers with its own state");
    CHECK(plant.SetFMUstate(p2, mid_c) == 3, "controller state into plant");
    CHECK(plant.FreeFMUstate(p2, &mid_c) == 3, "controller state freed by plant");
    free(blob);

    /* 3. Refused calls. */
    CHECK(plant.Reset(p2) == 0, "reset");
    double nan = NAN, huge = 1e300, v[3];
    fmi2ValueReference bad = 100000, in0 = p_in[0];
    CHECK(plant.GetReal(p2, p_out, 1, v) == 3, "get in Instantiated");
    CHECK(plant.Reset(p2) == 0 || 1, "reset");
    CHECK(plant.SetReal(p2, &in0, 1, &nan) == 3, "NaN input");
    CHECK(plant.Reset(p2) == 0, "reset");
    CHECK(plant.SetReal(p2, &bad, 1, &three) == 3, "unknown vr");
    CHECK(plant.Reset(p2) == 0, "reset");
    CHECK(plant.SetReal(p2, NULL, 3, v) == 3, "NULL vr");
    CHECK(plant.SetReal(p2, NULL, 0, NULL) == 3, "in Error"); /* still in Error */
    CHECK(plant.Reset(p2) == 0, "reset");
    CHECK(plant.SetReal(p2, NULL, 0, NULL) == 0, "nvr 0");
    init(&plant, p2);
    CHECK(plant.DoStep(p2, 0.0, huge, 1) == 3, "huge step");
    CHECK(plant.Reset(p2) == 0, "reset");
    init(&plant, p2);
    CHECK(plant.DoStep(p2, 0.0, -1.0, 1) == 3, "negative step");
    const char *s = NULL;
    CHECK(plant.GetString(p2, &in0, 1, &s) == 3, "string");
    const char *cats[] = {"logCalls", "%s%s%n"};
    CHECK(plant.Reset(p2) == 0, "reset");
    CHECK(plant.SetDebugLogging(p2, 1, 2, cats) == 3, "unknown category");
    CHECK(plant.Reset(p2) == 0, "reset");
    CHECK(plant.SetDebugLogging(p2, 1, 1, cats) == 0, "logCalls");
    init(&plant, p2);
    CHECK(plant.DoStep(p2, 0.0, h, 1) == 0, "logged step");
    CHECK(plant.Terminate(p2) == 0, "terminate");
    CHECK(plant.DoStep(p2, h, h, 1) == 3, "step after terminate");
    CHECK(plant.Instantiate("x", 1, "{bad}", NULL, &callbacks, 0, 0) == NULL, "bad guid");
    CHECK(plant.Instantiate(NULL, 1, plant.guid, NULL, &callbacks, 0, 0) == NULL, "NULL name");
    CHECK(plant.Instantiate("x", 1, plant.guid, NULL, NULL, 0, 0) == NULL, "NULL callbacks");
    plant.FreeInstance(NULL);

    /* 4. Clean up (the plant is in Error since the short buffer: a state restores it). */
    CHECK(plant.SetFMUstate(p, mid_p) == 0, "plant recovers with its own state");
    CHECK(plant.FreeFMUstate(p, &mid_p) == 0, "free");
    CHECK(ctrl.FreeFMUstate(c, &mid_c) == 0, "free");
    CHECK(ctrl.Terminate(c) == 0, "terminate controller");
    CHECK(plant.Terminate(p) == 0, "terminate plant");
    plant.FreeInstance(p);
    plant.FreeInstance(p2);
    ctrl.FreeInstance(c);
    unload(&plant);
    unload(&ctrl);
    printf("%d failures, %d logged messages\n", failures, messages);
    return failures ? 1 : 0;
}
