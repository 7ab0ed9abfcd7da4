/* The reference loop of deasim's benchmarks: the paper's baseline run (VHB4910,
 * lambda_p = 1.6, L0 = 40 mm, H0 = 1 mm, 10 kV 10 Hz sine, dead load) integrated
 * by classical RK4 at dt = 1e-5 s over 5 s: 500,000 steps, 2,000,000 evaluations
 * of Eq. (19), each with one log and one exp per Ogden term, as a hand-written C
 * program would do it.  Benchmarks report their time as a ratio to this loop
 * measured in the same run, since machines are noisy.
 *
 * Build: cc -O3 -o rk4 rk4.c -lm.  Usage: rk4 [repeats]; prints the seconds of
 * the fastest repeat, the total seconds of all repeats and the final state (a
 * check that the loop ran: deasim's RK4 at dt = 1e-5 ends at the same state). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static const double MU[2] = {3.0e4, -1.5e4}, ALPHA[2] = {5.3, -3.8};
static double A, B, Q, FIELD, OMEGA;

static double accel(double t, double l, double v) {
    double half_ln = 0.5 * log(l), force = 0.0;
    for (int i = 0; i < 2; i++) {
        double s = exp(ALPHA[i] * half_ln);
        force += MU[i] * (s * s - 1.0 / s);
    }
    double w = sin(OMEGA * t);
    double l2 = l * l;
    double inertia = 1.5 * v * v / l;
    double load = Q * l * sqrt(l);
    return (inertia - B * (l2 * force + FIELD * w * w + load)) / (1.0 + 2.0 * A * l2 * l);
}

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv) {
    int repeats = argc > 1 ? atoi(argv[1]) : 3;
    const double rho = 960.0, eps = 4.7 * 8.85e-12, l0 = 0.04, h0 = 0.001, lp = 1.6;
    const double v0 = 10.0e3, f = 10.0, dt = 1e-5;
    const long steps = 500000;
    A = h0 * h0 / (l0 * l0);
    B = 6.0 / (rho * l0 * l0);
    Q = 0.0;
    for (int i = 0; i < 2; i++) Q += MU[i] * (pow(lp, ALPHA[i] - 1.0) - pow(lp, -2.0 * ALPHA[i] - 1.0));
    FIELD = eps * (v0 / h0) * (v0 / h0);
    OMEGA = 2.0 * M_PI * f;
    double best = 1e300, total = 0.0, l = 0.0, v = 0.0;
    for (int r = 0; r < repeats; r++) {
        double start = now();
        l = 1.0 / (lp * lp);
        v = 0.0;
        for (long n = 0; n < steps; n++) {
            double t = n * dt;
            double k1l = v, k1v = accel(t, l, v);
            double k2l = v + 0.5 * dt * k1v, k2v = accel(t + 0.5 * dt, l + 0.5 * dt * k1l, k2l);
            double k3l = v + 0.5 * dt * k2v, k3v = accel(t + 0.5 * dt, l + 0.5 * dt * k2l, k3l);
            double k4l = v + dt * k3v, k4v = accel(t + dt, l + dt * k3l, k4l);
            l += dt / 6.0 * (k1l + 2.0 * k2l + 2.0 * k3l + k4l);
            v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        double el = now() - start;
        total += el;
        if (el < best) best = el;
    }
    printf("%.9f %.9f %.17g %.17g\n", best, total, l, v);
    return 0;
}
