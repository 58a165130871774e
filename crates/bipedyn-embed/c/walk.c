/*
 * The embedding proof in C: links the bipedyn static library (a no_std Rust library over a fixed static heap),
 * builds the servo robot, plans a walk and its walking controller once, then runs the controller at 200 Hz for
 * 10 s with the measured positions equal to the previous tick's commands (what ideal servos report), turning the
 * commands into servo pulses. It checks
 *   1. the outputs of every tick bit for bit against the reference written by the Rust run of the same loop
 *      (crates/bipedyn-embed/src/tests.rs, test `reference_walk`), or within stated tolerances when the
 *      library is a single-precision build (bipedyn_real_bytes() == 4) and the reference a double one;
 *   2. zero allocations over 1,000,000 further ticks (the library's heap counters);
 *   3. bad input from C: NULL pointers, wrong lengths, NaN and infinite values, handles of another kind, each a
 *      status code, never a crash.
 * Usage: walk REFERENCE_FILE [OUTPUT_FILE]: OUTPUT_FILE receives this run's rows (the reference's layout).
 * Exit status 0 when every check passes, 1 otherwise.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bipedyn.h"

#define RATE_HZ 200.0
#define WALK_TICKS 2000           /* 10 s at 200 Hz */
#define COUNT_TICKS 1000000       /* the allocation count */
#define STOP_AT_TICK 1800         /* a stop request at 9 s: the run ends stopping/standing */
#define ROW (5 + 5 * BIPEDYN_NQ)  /* doubles recorded per tick, see record() */

/* Tolerances of a single-precision library against the double reference (see README "Single precision"). */
#define F32_ANGLE_TOL 1e-4        /* rad: position targets (measured 1.1e-5) */
#define F32_VELOCITY_TOL 2e-3     /* rad/s (measured 6.6e-4) */
#define F32_TORQUE_TOL 1e-2       /* N·m at |τ| ≪ 1 N·m, growing by F32_TORQUE_REL·|τ| (measured 3e-3) */
#define F32_TORQUE_REL 1e-2
#define F32_PULSE_TOL 0.1         /* µs (the pulse of 1e-4 rad is 0.064 µs) */
#define F32_TRACKING_TOL 1e-4     /* rad: measured − reference (servo models simulated in float; measured 1.2e-5) */

static int failures = 0;

static void fail(const char *what) {
    fprintf(stderr, "FAIL: %s\n", what);
    failures++;
}

static void expect(bipedyn_status got, bipedyn_status want, const char *what) {
    if (got != want) {
        fprintf(stderr, "FAIL: %s: status %d (%s), expected %d (%s)\n", what, (int)got,
                bipedyn_status_message(got), (int)want, bipedyn_status_message(want));
        failures++;
    }
}

/* Builds the robot, the walk (14 steps: longer than 10 s), the controller and the servo calibrations. */
static unsigned long long heap_in_use(void) {
    bipedyn_heap_counters h;
    expect(bipedyn_heap_stats(&h), BIPEDYN_STATUS_OK, "heap counters");
    return (unsigned long long)h.bytes_in_use;
}

static void build(bipedyn_biped **biped, bipedyn_walk **walk, bipedyn_controller **ctrl, bipedyn_servos **servos) {
    bipedyn_walk_params wp;
    bipedyn_controller_options co;
    bipedyn_heap_counters h;
    unsigned long long h0 = heap_in_use(), h1, h2, h3;
    size_t n = 0;
    expect(bipedyn_biped_servo_robot(biped), BIPEDYN_STATUS_OK, "servo robot");
    h1 = heap_in_use();
    expect(bipedyn_walk_params_default(*biped, &wp), BIPEDYN_STATUS_OK, "default walk parameters");
    wp.steps = 14;
    expect(bipedyn_walk_plan(*biped, &wp, walk), BIPEDYN_STATUS_OK, "plan the walk");
    h2 = heap_in_use();
    expect(bipedyn_controller_options_default(&co), BIPEDYN_STATUS_OK, "default controller options");
    expect(bipedyn_controller_new(*biped, *walk, &co, ctrl), BIPEDYN_STATUS_OK, "controller");
    h3 = heap_in_use();
    expect(bipedyn_servos_for_biped(*biped, servos), BIPEDYN_STATUS_OK, "servo calibrations");
    expect(bipedyn_walk_len(*walk, &n), BIPEDYN_STATUS_OK, "walk length");
    expect(bipedyn_heap_stats(&h), BIPEDYN_STATUS_OK, "heap counters");
    printf("heap (bytes): biped %llu, walk of %zu samples %llu, controller %llu, servos %llu; peak %llu\n", h1 - h0,
           n, h2 - h1, h3 - h2, (unsigned long long)h.bytes_in_use - h3, (unsigned long long)h.peak_bytes);
    if (!*biped || !*walk || !*ctrl || !*servos) {
        fprintf(stderr, "cannot go on without the handles\n");
        exit(1);
    }
}

/* One tick's record: time, walk time, state, support, clamp mask of the pulses, position, velocity, torque,
 * pulses, tracking error (all as doubles; the codes are small integers, exact in a double). */
static void record(double *row, const bipedyn_tick_output *o, const double *pulses, uint32_t clamped) {
    row[0] = o->time;
    row[1] = o->walk_time;
    row[2] = (double)o->state;
    row[3] = (double)o->support;
    row[4] = (double)clamped;
    memcpy(row + 5, o->position, sizeof o->position);
    memcpy(row + 5 + BIPEDYN_NQ, o->velocity, sizeof o->velocity);
    memcpy(row + 5 + 2 * BIPEDYN_NQ, o->torque, sizeof o->torque);
    memcpy(row + 5 + 3 * BIPEDYN_NQ, pulses, BIPEDYN_NQ * sizeof(double));
    memcpy(row + 5 + 4 * BIPEDYN_NQ, o->tracking_error, sizeof o->tracking_error);
}

/* The 10 s walk; the rows into `rows` (WALK_TICKS × ROW). The same loop as the Rust reference. The measured
 * positions are the previous tick's commands (ideal servos), or with `with_models` what the hobby-servo models
 * read after being driven 5 ms by them. */
static void run_walk(bipedyn_controller *ctrl, bipedyn_servos *servos, double *rows, int with_models) {
    bipedyn_tick_output out;
    bipedyn_servo_models *models = NULL;
    double q[BIPEDYN_NQ], pulses[BIPEDYN_NQ];
    uint32_t range_clamped = 0, pulse_clamped = 0;
    int k;
    /* Before the first tick the robot stands at the walk's first posture: the controller's initial output. */
    expect(bipedyn_controller_output(ctrl, &out), BIPEDYN_STATUS_OK, "initial output");
    memcpy(q, out.position, sizeof q);
    expect(bipedyn_servo_models_new(q, BIPEDYN_NQ, &models), BIPEDYN_STATUS_OK, "servo models");
    expect(bipedyn_controller_request_start(ctrl), BIPEDYN_STATUS_OK, "start");
    for (k = 0; k < WALK_TICKS; k++) {
        double t = k / RATE_HZ;
        if (k == STOP_AT_TICK) {
            expect(bipedyn_controller_request_stop(ctrl), BIPEDYN_STATUS_OK, "stop");
        }
        expect(bipedyn_controller_tick(ctrl, t, q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out), BIPEDYN_STATUS_OK, "tick");
        expect(bipedyn_servos_to_pulses(servos, out.position, BIPEDYN_NQ, pulses, BIPEDYN_NQ, &range_clamped,
                                        &pulse_clamped),
               BIPEDYN_STATUS_OK, "pulses");
        record(rows + (size_t)k * ROW, &out, pulses, range_clamped | (pulse_clamped << 16));
        if (with_models) {
            expect(bipedyn_servo_models_step(models, out.position, BIPEDYN_NQ, 1.0 / RATE_HZ, NULL, 0, q, BIPEDYN_NQ),
                   BIPEDYN_STATUS_OK, "servo models step");
        } else {
            memcpy(q, out.position, sizeof q); /* ideal servos: the measurement is the previous command */
        }
    }
    bipedyn_servo_models_free(models);
}

static double *read_reference(const char *path, size_t *n) {
    FILE *f = fopen(path, "rb");
    double *data;
    long bytes;
    if (!f) {
        perror(path);
        return NULL;
    }
    fseek(f, 0, SEEK_END);
    bytes = ftell(f);
    fseek(f, 0, SEEK_SET);
    if (bytes <= 0 || bytes % (long)sizeof(double) != 0) {
        fclose(f);
        fprintf(stderr, "%s: not a file of doubles\n", path);
        return NULL;
    }
    *n = (size_t)bytes / sizeof(double);
    data = malloc((size_t)bytes);
    if (!data || fread(data, sizeof(double), *n, f) != *n) {
        fclose(f);
        free(data);
        fprintf(stderr, "%s: cannot read\n", path);
        return NULL;
    }
    fclose(f);
    return data;
}

/* Largest deviation of the rows from the reference over ticks [0, ticks) in columns [from, from + count),
 * relative to 1 + rel·|reference|, and its tick. */
static double worst(const double *rows, const double *ref, int ticks, int from, int count, double rel, int *at) {
    double w = 0.0;
    int k, j;
    for (k = 0; k < ticks; k++) {
        for (j = from; j < from + count; j++) {
            double a = rows[(size_t)k * ROW + j], b = ref[(size_t)k * ROW + j];
            double d = fabs(a - b) / (1.0 + rel * fabs(b));
            if (!(d <= w)) { /* NaN counts as worst */
                w = d;
                *at = k;
            }
        }
    }
    return w;
}

#define AT(r, k, j) ((r)[(size_t)(k) * ROW + (j)])

/* Single precision against the double reference. While walking (the ticks before the stop request): every
 * command within the tolerances above; the state and support equal except where the double run changes
 * support, which the single run may do one tick earlier or later (a sample time rounded to float). The stop:
 * both come to rest standing, at walk times at most one plan sample (5 ms) apart — where the slow-down ends is
 * a discrete decision on rounded times, so the resting postures differ by that sample's motion. */
static void compare_f32(const double *rows, const double *ref) {
    int at_q = 0, at_v = 0, at_t = 0, at_p = 0, k, shifted = 0;
    double wq = worst(rows, ref, STOP_AT_TICK, 5, BIPEDYN_NQ, 0.0, &at_q);
    double wv = worst(rows, ref, STOP_AT_TICK, 5 + BIPEDYN_NQ, BIPEDYN_NQ, 0.0, &at_v);
    double wt = worst(rows, ref, STOP_AT_TICK, 5 + 2 * BIPEDYN_NQ, BIPEDYN_NQ, F32_TORQUE_REL / F32_TORQUE_TOL,
                      &at_t);
    double wp = worst(rows, ref, STOP_AT_TICK, 5 + 3 * BIPEDYN_NQ, BIPEDYN_NQ, 0.0, &at_p);
    int at_e = 0;
    double we = worst(rows, ref, STOP_AT_TICK, 5 + 4 * BIPEDYN_NQ, BIPEDYN_NQ, 0.0, &at_e);
    double rest_gap = fabs(AT(rows, WALK_TICKS - 1, 1) - AT(ref, WALK_TICKS - 1, 1));
    for (k = 0; k < STOP_AT_TICK; k++) {
        if (AT(rows, k, 2) != AT(ref, k, 2) || AT(rows, k, 4) != AT(ref, k, 4)) {
            fprintf(stderr, "tick %d: state or clamps differ\n", k);
            fail("f32: a state or a clamp differs from the f64 run while walking");
        }
        if (AT(rows, k, 3) != AT(ref, k, 3)) {
            int near = (k > 0 && AT(ref, k - 1, 3) == AT(rows, k, 3)) ||
                       (k + 1 < WALK_TICKS && AT(ref, k + 1, 3) == AT(rows, k, 3));
            shifted++;
            if (!near) {
                fprintf(stderr, "tick %d: support %g (f32) vs %g (f64)\n", k, AT(rows, k, 3), AT(ref, k, 3));
                fail("f32: a support differs from the f64 run away from a support change");
            }
        }
    }
    printf("single precision against double while walking (9 s): positions %.2g rad (tick %d), velocities %.2g "
           "rad/s (tick %d), torques %.2g N·m (relative to 1 + |τ|/N·m, tick %d), pulses %.2g µs (tick %d); %d "
           "support changes a tick apart; tracking errors %.2g rad (tick %d); at rest after the stop: walk times %.3g s "
           "apart\n",
           wq, at_q, wv, at_v, wt, at_t, wp, at_p, shifted, we, at_e, rest_gap);
    if (!(we <= F32_TRACKING_TOL)) fail("f32: tracking errors beyond the tolerance");
    if (!(wq <= F32_ANGLE_TOL)) fail("f32: positions beyond the tolerance");
    if (!(wv <= F32_VELOCITY_TOL)) fail("f32: velocities beyond the tolerance");
    if (!(wt <= F32_TORQUE_TOL)) fail("f32: torques beyond the tolerance");
    if (!(wp <= F32_PULSE_TOL)) fail("f32: pulses beyond the tolerance");
    if (shifted > 20) fail("f32: too many support changes shifted");
    if (AT(rows, WALK_TICKS - 1, 2) != BIPEDYN_STATE_STANDING || AT(ref, WALK_TICKS - 1, 2) != BIPEDYN_STATE_STANDING)
        fail("f32: both runs stand at the end");
    if (!(rest_gap <= 1.0 / RATE_HZ + 1e-5)) fail("f32: the stops come to rest more than one sample apart");
}

static void compare(const double *rows, const double *ref, const char *label) {
    int k, j;
    printf("%s: ", label);
    if (bipedyn_real_bytes() != 8) {
        compare_f32(rows, ref);
        return;
    }
    if (memcmp(rows, ref, (size_t)WALK_TICKS * ROW * sizeof(double)) != 0) {
        for (k = 0; k < WALK_TICKS; k++) {
            for (j = 0; j < ROW; j++) {
                const double a = AT(rows, k, j), b = AT(ref, k, j);
                if (memcmp(&a, &b, sizeof a) != 0) {
                    fprintf(stderr, "first difference: tick %d, column %d: %.17g (C) vs %.17g (Rust)\n", k, j, a, b);
                    k = WALK_TICKS;
                    break;
                }
            }
        }
        fail("the C run is not bit for bit the Rust run");
    } else {
        double e = 0.0;
        for (k = 0; k < WALK_TICKS; k++)
            for (j = 5 + 4 * BIPEDYN_NQ; j < ROW; j++)
                if (fabs(AT(rows, k, j)) > e) e = fabs(AT(rows, k, j));
        printf("C run = Rust run, bit for bit: %d ticks × %d doubles (largest tracking error %.3g rad)\n",
               WALK_TICKS, ROW, e);
    }
}

/* 1,000,000 more ticks (walking again whenever it stands) without a single allocation. */
static void count_allocations(bipedyn_controller *ctrl, bipedyn_servos *servos, bipedyn_walk *walk) {
    bipedyn_heap_counters before, after;
    bipedyn_tick_output out;
    bipedyn_gait_sample first;
    double q[BIPEDYN_NQ], start[BIPEDYN_NQ], pulses[BIPEDYN_NQ];
    uint32_t rc, pc;
    long k, walking = 0;
    bipedyn_status s;
    clock_t cpu;
    expect(bipedyn_walk_sample(walk, 0, &first), BIPEDYN_STATUS_OK, "first sample");
    memcpy(start, first.q, sizeof start);
    expect(bipedyn_controller_output(ctrl, &out), BIPEDYN_STATUS_OK, "output");
    memcpy(q, out.position, sizeof q);
    expect(bipedyn_heap_stats(&before), BIPEDYN_STATUS_OK, "heap counters");
    cpu = clock();
    for (k = 0; k < COUNT_TICKS; k++) {
        if (out.state == BIPEDYN_STATE_STANDING) {
            s = bipedyn_controller_request_start(ctrl);
            if (s == BIPEDYN_STATUS_REFUSED_CANNOT_RESTART) {
                /* The walk's end posture is not its start (single precision: by more than the controller's
                 * 1e-6 rad): back to the start, as an operator would bring the robot there, and walk again. */
                expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset to the start");
                memcpy(q, start, sizeof q);
                s = bipedyn_controller_request_start(ctrl);
            }
            if (s != BIPEDYN_STATUS_OK) expect(s, BIPEDYN_STATUS_OK, "restart");
        }
        s = bipedyn_controller_tick(ctrl, (WALK_TICKS + k) / RATE_HZ, q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out);
        if (s != BIPEDYN_STATUS_OK) {
            expect(s, BIPEDYN_STATUS_OK, "tick (allocation count)");
            break;
        }
        walking += out.state == BIPEDYN_STATE_WALKING;
        s = bipedyn_servos_to_pulses(servos, out.position, BIPEDYN_NQ, pulses, BIPEDYN_NQ, &rc, &pc);
        if (s != BIPEDYN_STATUS_OK) {
            expect(s, BIPEDYN_STATUS_OK, "pulses (allocation count)");
            break;
        }
        memcpy(q, out.position, sizeof q);
    }
    cpu = clock() - cpu;
    expect(bipedyn_heap_stats(&after), BIPEDYN_STATUS_OK, "heap counters");
    printf("%.2f µs of CPU per tick and pulse conversion (this machine)\n", 1e6 * (double)cpu / CLOCKS_PER_SEC / COUNT_TICKS);
    printf("%ld ticks (%ld walking): %llu allocations, %llu frees; heap: %llu bytes in use, peak %llu of %llu\n",
           k, walking, (unsigned long long)(after.allocations - before.allocations),
           (unsigned long long)(after.deallocations - before.deallocations), (unsigned long long)after.bytes_in_use,
           (unsigned long long)after.peak_bytes, (unsigned long long)after.capacity);
    if (k != COUNT_TICKS) fail("the allocation count did not run all its ticks");
    if (walking < COUNT_TICKS / 2) fail("the allocation count did not walk most of the time");
    if (after.allocations != before.allocations || after.deallocations != before.deallocations)
        fail("ticks allocated");
    if (after.failures != 0) fail("an allocation failed");
}

/* Bad input: each a status; the out-parameters untouched (handles: NULL). */
static void bad_input(bipedyn_biped *biped, bipedyn_walk *walk, bipedyn_controller *ctrl, bipedyn_servos *servos) {
    double q[BIPEDYN_NQ] = {0}, nan_q[BIPEDYN_NQ] = {0}, out16[16], tau[BIPEDYN_NQ], pulses[BIPEDYN_NQ];
    double imu[4] = {0.0, 0.0, 0.0, 1.0};
    bipedyn_biped *b = (bipedyn_biped *)1;
    bipedyn_walk *w = (bipedyn_walk *)1;
    bipedyn_controller *c = (bipedyn_controller *)1;
    bipedyn_walk_params wp;
    bipedyn_controller_options co;
    bipedyn_tick_output out;
    bipedyn_gait_sample sample;
    size_t n = 0;
    uint32_t rc, pc;
    int code;
    nan_q[3] = NAN;

    /* Every status has a message; an unknown code too. */
    for (code = 0; code <= BIPEDYN_STATUS_PLAN_EXCEEDS_SERVOS; code++) {
        if (!bipedyn_status_message(code) || !*bipedyn_status_message(code)) fail("a status without a message");
    }
    if (strcmp(bipedyn_status_message(-1), "unknown status") != 0) fail("the message of an unknown code");

    /* NULL pointers. */
    expect(bipedyn_biped_servo_robot(NULL), BIPEDYN_STATUS_NULL_POINTER, "servo robot into NULL");
    expect(bipedyn_biped_sole_pose(NULL, BIPEDYN_LEFT, q, BIPEDYN_NQ, out16, 16), BIPEDYN_STATUS_NULL_POINTER,
           "sole pose of a NULL biped");
    expect(bipedyn_biped_sole_pose(biped, BIPEDYN_LEFT, NULL, BIPEDYN_NQ, out16, 16), BIPEDYN_STATUS_NULL_POINTER,
           "sole pose of NULL angles");
    expect(bipedyn_biped_sole_pose(biped, BIPEDYN_LEFT, q, BIPEDYN_NQ, NULL, 16), BIPEDYN_STATUS_NULL_POINTER,
           "sole pose into NULL");
    expect(bipedyn_walk_plan(biped, NULL, &w), BIPEDYN_STATUS_NULL_POINTER, "plan with NULL parameters");
    if (w != NULL) fail("a failed constructor leaves its handle NULL");
    expect(bipedyn_walk_len(walk, NULL), BIPEDYN_STATUS_NULL_POINTER, "walk length into NULL");
    expect(bipedyn_controller_tick(NULL, 0.0, q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out), BIPEDYN_STATUS_NULL_POINTER,
           "tick of a NULL controller");
    expect(bipedyn_controller_tick(ctrl, 0.0, q, BIPEDYN_NQ, NULL, 0, NULL, 0, NULL), BIPEDYN_STATUS_NULL_POINTER,
           "tick into NULL");
    expect(bipedyn_controller_tick(ctrl, 0.0, NULL, BIPEDYN_NQ, NULL, 0, NULL, 0, &out),
           BIPEDYN_STATUS_NULL_POINTER, "tick: NULL positions with a length");
    expect(bipedyn_controller_request_start(NULL), BIPEDYN_STATUS_NULL_POINTER, "start a NULL controller");
    expect(bipedyn_servos_to_pulses(servos, q, BIPEDYN_NQ, pulses, BIPEDYN_NQ, NULL, &pc),
           BIPEDYN_STATUS_NULL_POINTER, "pulses: NULL clamp mask");
    expect(bipedyn_heap_stats(NULL), BIPEDYN_STATUS_NULL_POINTER, "heap counters into NULL");
    bipedyn_biped_free(NULL);
    bipedyn_walk_free(NULL);
    bipedyn_controller_free(NULL);
    bipedyn_servos_free(NULL);

    /* Wrong lengths. */
    expect(bipedyn_biped_sole_pose(biped, BIPEDYN_LEFT, q, BIPEDYN_NQ - 1, out16, 16), BIPEDYN_STATUS_WRONG_LENGTH,
           "sole pose of 10 angles");
    expect(bipedyn_biped_sole_pose(biped, BIPEDYN_LEFT, q, BIPEDYN_NQ, out16, 12), BIPEDYN_STATUS_WRONG_LENGTH,
           "sole pose into 12 doubles");
    expect(bipedyn_biped_rnea(biped, q, BIPEDYN_NQ, q, BIPEDYN_NQ, q, 0, tau, BIPEDYN_NQ),
           BIPEDYN_STATUS_WRONG_LENGTH, "rnea of no accelerations");
    expect(bipedyn_controller_tick(ctrl, 0.0, q, BIPEDYN_NQ + 1, NULL, 0, NULL, 0, &out),
           BIPEDYN_STATUS_WRONG_LENGTH, "tick of 12 positions");
    expect(bipedyn_controller_tick(ctrl, 0.0, q, BIPEDYN_NQ, q, 3, NULL, 0, &out), BIPEDYN_STATUS_WRONG_LENGTH,
           "tick of 3 velocities");
    expect(bipedyn_controller_tick(ctrl, 0.0, q, BIPEDYN_NQ, NULL, 0, imu, 3, &out), BIPEDYN_STATUS_WRONG_LENGTH,
           "tick of a 3-entry quaternion");
    expect(bipedyn_servos_to_pulses(servos, q, BIPEDYN_NQ, pulses, 5, &rc, &pc), BIPEDYN_STATUS_WRONG_LENGTH,
           "pulses into 5 doubles");

    /* NaN and infinity. */
    expect(bipedyn_biped_sole_pose(biped, BIPEDYN_LEFT, nan_q, BIPEDYN_NQ, out16, 16), BIPEDYN_STATUS_NOT_FINITE,
           "sole pose of a NaN angle");
    expect(bipedyn_biped_rnea(biped, q, BIPEDYN_NQ, nan_q, BIPEDYN_NQ, q, BIPEDYN_NQ, tau, BIPEDYN_NQ),
           BIPEDYN_STATUS_NOT_FINITE, "rnea of a NaN velocity");
    expect(bipedyn_servos_to_pulses(servos, nan_q, BIPEDYN_NQ, pulses, BIPEDYN_NQ, &rc, &pc),
           BIPEDYN_STATUS_NOT_FINITE, "pulses of a NaN angle");
    expect(bipedyn_biped_human(NAN, 70.0, &b), BIPEDYN_STATUS_INVALID_PARAMETER, "a human of NaN height");
    if (b != NULL) fail("a failed constructor leaves its handle NULL");
    expect(bipedyn_biped_human(1.75, INFINITY, &b), BIPEDYN_STATUS_INVALID_PARAMETER, "a human of infinite mass");
    expect(bipedyn_walk_params_default(biped, &wp), BIPEDYN_STATUS_OK, "default walk parameters");
    wp.step_period = NAN;
    expect(bipedyn_walk_plan(biped, &wp, &w), BIPEDYN_STATUS_INVALID_PARAMETER, "plan of a NaN step period");
    expect(bipedyn_walk_params_default(biped, &wp), BIPEDYN_STATUS_OK, "default walk parameters");
    wp.steps = 0;
    expect(bipedyn_walk_plan(biped, &wp, &w), BIPEDYN_STATUS_INVALID_PARAMETER, "plan of 0 steps");
    /* A walk too large for the static heap (2000 steps: 220,000 samples, 300 MB) is a status, not an abort. */
    expect(bipedyn_walk_params_default(biped, &wp), BIPEDYN_STATUS_OK, "default walk parameters");
    wp.steps = 2000;
    expect(bipedyn_walk_plan(biped, &wp, &w), BIPEDYN_STATUS_OUT_OF_MEMORY, "a walk larger than the heap");
    expect(bipedyn_controller_options_default(&co), BIPEDYN_STATUS_OK, "default options");
    co.stop_ramp = NAN;
    expect(bipedyn_controller_new(biped, walk, &co, &c), BIPEDYN_STATUS_INVALID_PARAMETER, "a NaN stop ramp");
    if (c != NULL) fail("a failed constructor leaves its handle NULL");
    co.stop_ramp = 0.2;
    co.limit_policy = 7;
    expect(bipedyn_controller_new(biped, walk, &co, &c), BIPEDYN_STATUS_INVALID_PARAMETER, "an unknown policy");

    /* The servo models: NaN commands, a step ≤ 0, a wrong length; nothing moves on an error. */
    {
        bipedyn_servo_models *m = (bipedyn_servo_models *)1;
        double y[BIPEDYN_NQ], y2[BIPEDYN_NQ];
        expect(bipedyn_servo_models_new(nan_q, BIPEDYN_NQ, &m), BIPEDYN_STATUS_NOT_FINITE, "servos at a NaN angle");
        if (m != NULL) fail("a failed constructor leaves its handle NULL");
        expect(bipedyn_servo_models_new(q, BIPEDYN_NQ, &m), BIPEDYN_STATUS_OK, "servo models");
        expect(bipedyn_servo_models_step(m, nan_q, BIPEDYN_NQ, 0.005, NULL, 0, y, BIPEDYN_NQ),
               BIPEDYN_STATUS_NOT_FINITE, "servo models: a NaN command");
        expect(bipedyn_servo_models_step(m, q, BIPEDYN_NQ, 0.0, NULL, 0, y, BIPEDYN_NQ),
               BIPEDYN_STATUS_INVALID_PARAMETER, "servo models: dt = 0");
        expect(bipedyn_servo_models_step(m, q, BIPEDYN_NQ, NAN, NULL, 0, y, BIPEDYN_NQ),
               BIPEDYN_STATUS_INVALID_PARAMETER, "servo models: dt NaN");
        expect(bipedyn_servo_models_step(m, q, BIPEDYN_NQ, 0.005, nan_q, BIPEDYN_NQ, y, BIPEDYN_NQ),
               BIPEDYN_STATUS_NOT_FINITE, "servo models: a NaN load");
        expect(bipedyn_servo_models_step(m, q, BIPEDYN_NQ, 0.005, NULL, 0, y, 4), BIPEDYN_STATUS_WRONG_LENGTH,
               "servo models: 4 outputs");
        expect(bipedyn_servo_models_step(m, q, BIPEDYN_NQ, 0.005, NULL, 0, y, BIPEDYN_NQ), BIPEDYN_STATUS_OK,
               "servo models: holding 0");
        expect(bipedyn_servo_models_step(m, q, BIPEDYN_NQ, 0.005, NULL, 0, y2, BIPEDYN_NQ), BIPEDYN_STATUS_OK,
               "servo models: holding 0");
        if (memcmp(y, q, sizeof y) != 0 || memcmp(y2, q, sizeof y2) != 0)
            fail("servo models at rest at 0, commanded 0, unloaded: they stay at 0 (the errors moved nothing)");
        bipedyn_servo_models_free(m);
    }

    /* Out of range, another kind of handle. */
    expect(bipedyn_walk_len(walk, &n), BIPEDYN_STATUS_OK, "walk length");
    expect(bipedyn_walk_sample(walk, n, &sample), BIPEDYN_STATUS_INDEX_OUT_OF_RANGE, "the sample past the end");
    expect(bipedyn_walk_sample(walk, n - 1, &sample), BIPEDYN_STATUS_OK, "the last sample");
    expect(bipedyn_biped_sole_pose(biped, 2, q, BIPEDYN_NQ, out16, 16), BIPEDYN_STATUS_INVALID_PARAMETER,
           "sole pose of side 2");
    expect(bipedyn_walk_len((bipedyn_walk *)biped, &n), BIPEDYN_STATUS_INVALID_HANDLE, "a biped as a walk");
    expect(bipedyn_controller_request_hold((bipedyn_controller *)servos), BIPEDYN_STATUS_INVALID_HANDLE,
           "servos as a controller");

    /* The controller: NaN measurements and time going backwards are faults (a status, and hold commands);
     * reset leaves the fault (and restarts the tick clock: the allocation count left it at 5010 s). */
    expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset");
    expect(bipedyn_controller_output(ctrl, &out), BIPEDYN_STATUS_OK, "output");
    memcpy(q, out.position, sizeof q);
    expect(bipedyn_controller_tick(ctrl, 1.0, nan_q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out),
           BIPEDYN_STATUS_CONTROLLER_FAULT, "tick of a NaN position");
    if (out.state != BIPEDYN_STATE_FAULT || out.fault != BIPEDYN_FAULT_NON_FINITE || out.fault_index != 3 ||
        out.fault_measurement != BIPEDYN_MEASUREMENT_POSITION)
        fail("a NaN position: fault non-finite, position 3");
    expect(bipedyn_controller_request_start(ctrl), BIPEDYN_STATUS_REFUSED_HOLDING, "start while in fault");
    expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset");
    expect(bipedyn_controller_tick(ctrl, 2.0, q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out), BIPEDYN_STATUS_OK,
           "tick after reset");
    expect(bipedyn_controller_tick(ctrl, 1.5, q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out),
           BIPEDYN_STATUS_CONTROLLER_FAULT, "time going backwards");
    if (out.fault != BIPEDYN_FAULT_TIME_BACKWARDS) fail("time going backwards: its fault");
    expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset");
    expect(bipedyn_controller_tick(ctrl, NAN, q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out),
           BIPEDYN_STATUS_CONTROLLER_FAULT, "a NaN time");
    expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset");
    imu[3] = INFINITY;
    expect(bipedyn_controller_tick(ctrl, 3.0, q, BIPEDYN_NQ, NULL, 0, imu, 4, &out),
           BIPEDYN_STATUS_CONTROLLER_FAULT, "an infinite quaternion");
    expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset");
    /* Positions missing (NULL, 0): tolerated for max_missing_ticks (2) ticks, then a fault. */
    expect(bipedyn_controller_tick(ctrl, 3.0, NULL, 0, NULL, 0, NULL, 0, &out), BIPEDYN_STATUS_OK, "missing 1");
    expect(bipedyn_controller_tick(ctrl, 3.005, NULL, 0, NULL, 0, NULL, 0, &out), BIPEDYN_STATUS_OK, "missing 2");
    if (out.missing_ticks != 2) fail("two ticks without positions counted");
    expect(bipedyn_controller_tick(ctrl, 3.01, NULL, 0, NULL, 0, NULL, 0, &out), BIPEDYN_STATUS_CONTROLLER_FAULT,
           "missing 3");
    if (out.fault != BIPEDYN_FAULT_MISSING_MEASUREMENT) fail("three ticks without positions: its fault");
    expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset");
    expect(bipedyn_controller_request_stop(ctrl), BIPEDYN_STATUS_REFUSED_NOT_WALKING, "stop while standing");
    expect(bipedyn_controller_request_hold(ctrl), BIPEDYN_STATUS_OK, "hold");
    expect(bipedyn_controller_tick(ctrl, 4.0, q, BIPEDYN_NQ, NULL, 0, NULL, 0, &out), BIPEDYN_STATUS_OK,
           "tick in hold");
    if (out.state != BIPEDYN_STATE_HOLD) fail("hold requested: state hold");
    expect(bipedyn_controller_reset(ctrl), BIPEDYN_STATUS_OK, "reset");
}

int main(int argc, char **argv) {
    bipedyn_biped *biped = NULL;
    bipedyn_walk *walk = NULL;
    bipedyn_controller *ctrl = NULL, *ctrl2 = NULL;
    bipedyn_controller_options co;
    bipedyn_servos *servos = NULL;
    double *rows, *ref;
    size_t n = 0;
    const size_t block = (size_t)WALK_TICKS * ROW;
    if (argc != 2 && argc != 3) {
        fprintf(stderr, "usage: %s REFERENCE_FILE [OUTPUT_FILE]\n", argv[0]);
        return 2;
    }
    printf("bipedyn static library: %u-byte reals\n", bipedyn_real_bytes());
    build(&biped, &walk, &ctrl, &servos);
    expect(bipedyn_controller_options_default(&co), BIPEDYN_STATUS_OK, "default controller options");
    expect(bipedyn_controller_new(biped, walk, &co, &ctrl2), BIPEDYN_STATUS_OK, "second controller");
    rows = malloc(2 * block * sizeof(double));
    if (!rows || !ctrl2) return 1;
    run_walk(ctrl, servos, rows, 0);
    run_walk(ctrl2, servos, rows + block, 1);
    bipedyn_controller_free(ctrl2);
    if (argc == 3) {
        FILE *f = fopen(argv[2], "wb");
        if (!f || fwrite(rows, sizeof(double), 2 * block, f) != 2 * block) fail("cannot write the output file");
        if (f) fclose(f);
    }
    ref = read_reference(argv[1], &n);
    if (!ref) {
        fail("no reference");
    } else if (n != 2 * block) {
        fprintf(stderr, "reference: %zu doubles, expected %zu\n", n, 2 * block);
        fail("reference of another size");
    } else {
        compare(rows, ref, "measurements = previous commands");
        compare(rows + block, ref + block, "measurements = hobby-servo models");
    }
    count_allocations(ctrl, servos, walk);
    bad_input(biped, walk, ctrl, servos);
    bipedyn_servos_free(servos);
    bipedyn_controller_free(ctrl);
    bipedyn_walk_free(walk);
    bipedyn_biped_free(biped);
    free(rows);
    free(ref);
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("all checks passed\n");
    return 0;
}
