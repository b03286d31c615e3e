/* The QP choice of rbk-sym mpc-c, measured (benchmarks/qp_choice_bench.py builds this with the
 * generated controller and closed_loop.c -DCLOSED_LOOP_HOOK, and DAQP's sources).
 *
 * After each step of the closed loop, the step's last QP (HPIPM's OCP-QP, as the controller
 * solved it) is solved again four ways, each timed:
 *   ocp_ipm     HPIPM's OCP-QP interior point (the controller's choice), the same options;
 *   condense    HPIPM's full condensing to a dense QP in the inputs (and x_0, fixed);
 *   dense_ipm   HPIPM's dense interior point on it;
 *   daqp_cold   DAQP (dual active set) on it from an empty working set;
 *   daqp_warm   DAQP from the previous step's working set.
 * DAQP must factor the condensed Hessian every step (it changes with A_k, B_k). At the end
 * one JSON line on stderr: the median microseconds of each, the largest difference of the
 * dense solution's first input from the OCP one, and of DAQP's solution from the dense IPM's. */
#include "rbk_mpc.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "api.h"
#include "hpipm_d_cond.h"
#include "hpipm_d_dense_qp.h"
#include "hpipm_d_dense_qp_dim.h"
#include "hpipm_d_dense_qp_ipm.h"
#include "hpipm_d_dense_qp_sol.h"
#include "hpipm_d_ocp_qp.h"
#include "hpipm_d_ocp_qp_dim.h"
#include "hpipm_d_ocp_qp_ipm.h"
#include "hpipm_d_ocp_qp_sol.h"

#define MAX_STEPS 1000

static double t_ocp[MAX_STEPS], t_cond[MAX_STEPS], t_dipm[MAX_STEPS], t_cold[MAX_STEPS], t_warm[MAX_STEPS];
static int n_steps = 0;
static double max_du = 0.0;

static struct d_dense_qp_dim ddim;
static struct d_dense_qp dqp;
static struct d_dense_qp_sol dsol;
static struct d_dense_qp_ipm_arg darg;
static struct d_dense_qp_ipm_ws dws;
static struct d_cond_qp_arg carg;
static struct d_cond_qp_ws cws;
static struct d_ocp_qp_sol osol, osol_dense;
static struct d_ocp_qp_ipm_arg oarg;
static struct d_ocp_qp_ipm_ws ows;
static int nv, nb;
static double *H, *g, *lb, *ub, *blo, *bup, *x_dense, *v_dense, *u_ocp, *u_dense;
static double max_dv = 0.0;
static int *idxb, *sense_prev;

static double now_us(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e6 * (double)t.tv_sec + 1e-3 * (double)t.tv_nsec;
}

static void *mem(size_t n) {
    void *p = calloc(1, n + 64);
    if (p == NULL) exit(3);
    return p;
}

static void setup(struct d_ocp_qp_dim *odim) {
    int iter_max = 50, mode = 0;
    double tol = 1e-10;
    d_dense_qp_dim_create(&ddim, mem(d_dense_qp_dim_memsize()));
    d_cond_qp_compute_dim(odim, &ddim);
    d_dense_qp_create(&ddim, &dqp, mem(d_dense_qp_memsize(&ddim)));
    d_dense_qp_sol_create(&ddim, &dsol, mem(d_dense_qp_sol_memsize(&ddim)));
    d_cond_qp_arg_create(&carg, mem(d_cond_qp_arg_memsize()));
    d_cond_qp_arg_set_default(&carg);
    d_cond_qp_ws_create(odim, &carg, &cws, mem(d_cond_qp_ws_memsize(odim, &carg)));
    d_dense_qp_ipm_arg_create(&ddim, &darg, mem(d_dense_qp_ipm_arg_memsize(&ddim)));
    d_dense_qp_ipm_arg_set_default((enum hpipm_mode)mode, &darg);
    d_dense_qp_ipm_arg_set_iter_max(&iter_max, &darg);
    d_dense_qp_ipm_arg_set_tol_stat(&tol, &darg);
    d_dense_qp_ipm_arg_set_tol_eq(&tol, &darg);
    d_dense_qp_ipm_arg_set_tol_ineq(&tol, &darg);
    d_dense_qp_ipm_arg_set_tol_comp(&tol, &darg);
    d_dense_qp_ipm_ws_create(&ddim, &darg, &dws, mem(d_dense_qp_ipm_ws_memsize(&ddim, &darg)));
    d_ocp_qp_sol_create(odim, &osol, mem(d_ocp_qp_sol_memsize(odim)));
    d_ocp_qp_sol_create(odim, &osol_dense, mem(d_ocp_qp_sol_memsize(odim)));
    d_ocp_qp_ipm_arg_create(odim, &oarg, mem(d_ocp_qp_ipm_arg_memsize(odim)));
    d_ocp_qp_ipm_arg_set_default((enum hpipm_mode)mode, &oarg);
    d_ocp_qp_ipm_arg_set_iter_max(&iter_max, &oarg);
    d_ocp_qp_ipm_arg_set_tol_stat(&tol, &oarg);
    d_ocp_qp_ipm_arg_set_tol_eq(&tol, &oarg);
    d_ocp_qp_ipm_arg_set_tol_ineq(&tol, &oarg);
    d_ocp_qp_ipm_arg_set_tol_comp(&tol, &oarg);
    d_ocp_qp_ipm_ws_create(odim, &oarg, &ows, mem(d_ocp_qp_ipm_ws_memsize(odim, &oarg)));
    nv = ddim.nv;
    nb = ddim.nb;
    if (ddim.ne != 0 || ddim.ng != 0 || ddim.ns != 0) {
        fprintf(stderr, "qp_choice: the condensed QP has equalities or general rows: not this benchmark\n");
        exit(3);
    }
    H = mem(sizeof(double) * (size_t)(nv * nv));
    g = mem(sizeof(double) * (size_t)nv);
    lb = mem(sizeof(double) * (size_t)nb);
    ub = mem(sizeof(double) * (size_t)nb);
    blo = mem(sizeof(double) * (size_t)nv);
    bup = mem(sizeof(double) * (size_t)nv);
    x_dense = mem(sizeof(double) * (size_t)nv);
    u_ocp = mem(sizeof(double) * (size_t)nv);
    u_dense = mem(sizeof(double) * (size_t)nv);
    v_dense = mem(sizeof(double) * (size_t)nv);
    idxb = mem(sizeof(int) * (size_t)nb);
    sense_prev = mem(sizeof(int) * (size_t)nv);
}

static double daqp(int warm) {
    DAQPProblem p;
    DAQPWorkspace work = {0};
    DAQPResult res;
    double t0, lam[4096], setup_time = 0.0;
    int i;
    memset(&p, 0, sizeof p);
    p.n = nv;
    p.m = nv;
    p.ms = nv;
    p.H = H;
    p.f = g;
    p.blower = blo;
    p.bupper = bup;
    p.sense = warm ? sense_prev : calloc((size_t)nv, sizeof(int));
    res.x = x_dense;
    res.lam = lam;
    t0 = now_us();
    if (setup_daqp(&p, &work, &setup_time) < 0) {
        fprintf(stderr, "qp_choice: DAQP setup failed\n");
        exit(3);
    }
    daqp_solve(&res, &work);
    t0 = now_us() - t0;
    if (res.exitflag < 0) fprintf(stderr, "qp_choice: DAQP exitflag %d\n", res.exitflag);
    for (i = 0; i < nv; i++) sense_prev[i] = work.sense[i] & (DAQP_ACTIVE | DAQP_LOWER);
    free_daqp_ldp(&work);
    free_daqp_workspace(&work);
    if (!warm) free(p.sense);
    return t0;
}

void closed_loop_hook(const rbk_mpc_solver *s, int step) {
    struct d_ocp_qp_dim *odim = s->work[1];
    struct d_ocp_qp *qp = s->work[2];
    double t0, t1, t2, t3;
    int i, k;
    (void)step;
    if (n_steps == 0) setup(odim);
    if (n_steps >= MAX_STEPS) return;
    t0 = now_us();
    d_ocp_qp_ipm_solve(qp, &osol, &oarg, &ows);
    t1 = now_us();
    d_cond_qp_cond(qp, &dqp, &carg, &cws);
    t2 = now_us();
    d_dense_qp_ipm_solve(&dqp, &dsol, &darg, &dws);
    t3 = now_us();
    t_ocp[n_steps] = t1 - t0;
    t_cond[n_steps] = t2 - t1;
    t_dipm[n_steps] = t3 - t2;
    d_dense_qp_get_H(&dqp, H);
    for (k = 0; k < nv; k++) /* HPIPM keeps the lower triangle: mirror it */
        for (i = k + 1; i < nv; i++) H[k + nv * i] = H[i + nv * k];
    d_dense_qp_get_g(&dqp, g);
    d_dense_qp_get_idxb(&dqp, idxb);
    d_dense_qp_get_lb(&dqp, lb);
    d_dense_qp_get_ub(&dqp, ub);
    for (i = 0; i < nv; i++) {
        blo[i] = -DAQP_INF;
        bup[i] = DAQP_INF;
    }
    for (i = 0; i < nb; i++) {
        blo[idxb[i]] = lb[i];
        bup[idxb[i]] = ub[i];
    }
    t_cold[n_steps] = daqp(0);
    t_warm[n_steps] = n_steps == 0 ? t_cold[n_steps] : daqp(1);
    d_dense_qp_sol_get_v(&dsol, v_dense);
    for (i = 0; i < nv; i++) max_dv = fmax(max_dv, fabs(x_dense[i] - v_dense[i]) / fmax(1.0, fabs(v_dense[i])));
    d_cond_qp_expand_sol(qp, &dsol, &osol_dense, &carg, &cws);
    k = 0;
    d_ocp_qp_sol_get_u(k, &osol, u_ocp);
    d_ocp_qp_sol_get_u(k, &osol_dense, u_dense);
    for (i = 0; i < RBK_MPC_NU; i++) max_du = fmax(max_du, fabs(u_dense[i] - u_ocp[i]) / fmax(1.0, fabs(u_ocp[i])));
    n_steps++;
}

static int by_value(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v) {
    qsort(v, (size_t)n_steps, sizeof(double), by_value);
    return v[n_steps / 2];
}

__attribute__((destructor)) static void report(void) {
    if (n_steps == 0) return;
    fprintf(stderr, "{\"qp_choice\": {\"steps\": %d, \"variables\": %d, \"ocp_ipm\": %.1f, \"condense\": %.1f, "
            "\"dense_ipm\": %.1f, \"daqp_cold\": %.1f, \"daqp_warm\": %.1f, \"u0_dense_vs_ocp\": %.2e, "
            "\"daqp_vs_dense_ipm\": %.2e}}\n",
            n_steps, nv, median(t_ocp), median(t_cond), median(t_dipm), median(t_cold), median(t_warm), max_du, max_dv);
}
