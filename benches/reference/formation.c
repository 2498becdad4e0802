/* A straightforward scalar C implementation of one evaluation of the
 * formation problem (the reference scenario's point-mass aircraft, eqs.
 * 29-34; RK4 over piecewise-constant controls; envelope and pair distances
 * at every sub-step node; the penalised violation of eq. 22 with the
 * crate's default weights), as an outside yardstick for the crate's speed.
 *
 *   cargo run --release --example formation_throughput -- --dump /tmp/flights.txt
 *   cc -O3 -march=native -o /tmp/formation benches/reference/formation.c -lm
 *   /tmp/formation /tmp/flights.txt
 *
 * It reads the scenario and the decisions the example writes, checks that
 * it gives each decision the crate's objective and violation (to 1e-9
 * relative: libm's sine differs from the crate's in the last bits), and
 * prints its microseconds per evaluation, median of 15 rounds.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define MAXV 64
#define S 6

static int n, K, substeps, centre;
static double d_safe, d_comm, tol;
static double g, mass, wing, rho, cd0, k_ind, v_lo, v_hi, gamma_max, weight;
static double x0[MAXV][S], slot[MAXV][3];

static void rhs(const double *s, const double *u, double *d) {
    double v = s[0], sg = sin(s[1]), cg = cos(s[1]), sc = sin(s[2]), cc = cos(s[2]);
    double qs = 0.5 * rho * v * v * wing, lift = u[1] * weight;
    double drag = qs * cd0 + k_ind * lift * lift / qs;
    d[0] = g * ((u[0] - drag) / weight - sg);
    d[1] = g / v * (u[1] * cos(u[2]) - cg);
    d[2] = g * u[1] * sin(u[2]) / (v * cg);
    d[3] = v * cg * cc;
    d[4] = v * cg * sc;
    d[5] = -v * sg;
}

static double envelope(const double *s) {
    double v = s[0], ga = fabs(s[1]);
    return fmax(v_lo - v, 0) / v_lo + fmax(v - v_hi, 0) / v_hi + fmax(ga - gamma_max, 0) / gamma_max;
}

static int integrable(const double *s) {
    for (int j = 0; j < S; j++)
        if (!isfinite(s[j])) return 0;
    return s[0] > 1.0 && fabs(s[1]) < 1.5;
}

/* Objective (T) and violation of one decision x (n * K * 3 controls, then dt). */
static void evaluate(const double *x, double *objective, double *violation) {
    double st[MAXV][S], env[MAXV] = {0}, pmin[MAXV * MAXV], pmax[MAXV * MAXV];
    double dt = x[n * K * 3], h = dt / substeps, T = K * dt, aborted = -1;
    int pairs = n * (n - 1) / 2;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < S; j++) st[i][j] = x0[i][j];
    for (int p = 0; p < pairs; p++) pmin[p] = INFINITY, pmax[p] = 0;
    double pos[MAXV][3];
#define CHECK()                                                                 \
    for (int i = 0; i < n; i++) {                                               \
        pos[i][0] = st[i][3], pos[i][1] = st[i][4], pos[i][2] = st[i][5];       \
        double e = envelope(st[i]);                                             \
        if (e > env[i]) env[i] = e;                                             \
    }                                                                           \
    for (int i = 0, p = 0; i < n; i++)                                          \
        for (int j = i + 1; j < n; j++, p++) {                                  \
            double dx = pos[i][0] - pos[j][0], dy = pos[i][1] - pos[j][1],      \
                   dz = pos[i][2] - pos[j][2], d2 = dx * dx + dy * dy + dz * dz; \
            if (d2 < pmin[p]) pmin[p] = d2;                                     \
            if (d2 > pmax[p]) pmax[p] = d2;                                     \
        }
    CHECK();
    for (int k = 0; k < K && aborted < 0; k++) {
        for (int sub = 0; sub < substeps && aborted < 0; sub++) {
            for (int i = 0; i < n; i++) {
                const double *u = &x[(i * K + k) * 3];
                double k1[S], k2[S], k3[S], k4[S], t[S];
                rhs(st[i], u, k1);
                for (int j = 0; j < S; j++) t[j] = st[i][j] + 0.5 * h * k1[j];
                rhs(t, u, k2);
                for (int j = 0; j < S; j++) t[j] = st[i][j] + 0.5 * h * k2[j];
                rhs(t, u, k3);
                for (int j = 0; j < S; j++) t[j] = st[i][j] + h * k3[j];
                rhs(t, u, k4);
                for (int j = 0; j < S; j++)
                    st[i][j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
                if (!integrable(st[i])) {
                    aborted = (k * substeps + sub) * h;
                    break;
                }
            }
            if (aborted < 0) { CHECK(); }
        }
    }
    double safety = 0, comm = 0, env_sum = 0, g1 = 0;
    for (int p = 0; p < pairs; p++) {
        safety += fmax(d_safe - sqrt(pmin[p]), 0);
        comm += fmax(sqrt(pmax[p]) - d_comm, 0);
    }
    for (int i = 0; i < n; i++) env_sum += env[i];
    for (int i = 0; i < n; i++)
        for (int a = 0; a < 3; a++) {
            double e = (pos[i][a] - pos[centre][a]) - slot[i][a];
            g1 += e * e;
        }
    double v = 1e-3 * fmax(g1 - n * tol * tol, 0) + safety + comm + 1e4 * env_sum;
    if (aborted >= 0) v += 1e9 * (1 + (1 - fmin(fmax(aborted / T, 0), 1)));
    *objective = T;
    *violation = v;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    if (argc != 2) { fprintf(stderr, "usage: %s FLIGHTS\n", argv[0]); return 2; }
    FILE *f = fopen(argv[1], "r");
    if (!f) { perror(argv[1]); return 1; }
    if (fscanf(f, "%d %d %d %d %lf %lf %lf", &n, &K, &substeps, &centre, &d_safe, &d_comm, &tol) != 7 ||
        fscanf(f, "%lf %lf %lf %lf %lf %lf %lf %lf %lf", &g, &mass, &wing, &rho, &cd0, &k_ind, &v_lo, &v_hi,
               &gamma_max) != 9 || n < 2 || n > MAXV) {
        fprintf(stderr, "%s: not a flights file\n", argv[1]);
        return 1;
    }
    weight = mass * g;
    for (int i = 0; i < n; i++)
        for (int j = 0; j < S + 3; j++)
            if (fscanf(f, "%lf", j < S ? &x0[i][j] : &slot[i][j - S]) != 1) return 1;
    int rows, dim = n * K * 3 + 1;
    if (fscanf(f, "%d", &rows) != 1 || rows < 1) return 1;
    double *xs = malloc(sizeof(double) * rows * dim), *want = malloc(sizeof(double) * rows * 2);
    for (int r = 0; r < rows; r++) {
        for (int j = 0; j < dim; j++)
            if (fscanf(f, "%lf", &xs[r * dim + j]) != 1) return 1;
        if (fscanf(f, "%lf %lf", &want[2 * r], &want[2 * r + 1]) != 2) return 1;
    }
    double worst = 0;
    for (int r = 0; r < rows; r++) {
        double o, v;
        evaluate(&xs[r * dim], &o, &v);
        double e = fmax(fabs(o - want[2 * r]) / fabs(want[2 * r]),
                        fabs(v - want[2 * r + 1]) / fmax(fabs(want[2 * r + 1]), 1e-300));
        if (e > worst) worst = e;
    }
    printf("largest relative difference from the crate: %.2e\n", worst);
    if (worst > 1e-9) { fprintf(stderr, "the evaluations differ\n"); return 1; }
    double per[15], sink = 0;
    for (int round = 0; round < 15; round++) {
        struct timespec a, b;
        clock_gettime(CLOCK_MONOTONIC, &a);
        int count = 0;
        do {
            for (int r = 0; r < rows; r++, count++) {
                double o, v;
                evaluate(&xs[r * dim], &o, &v);
                sink += v;
            }
            clock_gettime(CLOCK_MONOTONIC, &b);
        } while ((b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec) < 0.2);
        per[round] = ((b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec)) / count * 1e6;
    }
    qsort(per, 15, sizeof(double), cmp);
    printf("c-scalar | %.2f (%.2f-%.2f) us per evaluation (median, interquartile range) %s\n", per[7], per[4],
           per[11], sink > 0 ? "" : " ");
    return 0;
}
