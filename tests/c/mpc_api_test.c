/* The C API of a controller generated with the prefix rbk_mpc (rbk-sym mpc-c, any --qp and
 * --real): every error code, NaN and 1e300 inputs, recovery. Prints "ok" and exits 0, or names
 * the first check that failed and exits 1. */
#include "rbk_mpc.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NX RBK_MPC_NX
#define NU RBK_MPC_NU
#define N RBK_MPC_N

static int failures = 0;
#define EXPECT(cond)                                                 \
    do {                                                             \
        if (!(cond)) {                                               \
            fprintf(stderr, "mpc_api_test:%d: %s\n", __LINE__, #cond); \
            failures++;                                              \
        }                                                            \
    } while (0)

static union { double align; unsigned char bytes[RBK_MPC_WORK_SIZE]; } work;

typedef rbk_mpc_real real; /* float or double: rbk-sym mpc-c --real */

static int finite_within(const real *u, const real *lo, const real *hi) {
    int i;
    for (i = 0; i < NU; i++)
        if (!isfinite(u[i]) || u[i] < lo[i] || u[i] > hi[i]) return 0;
    return 1;
}

int main(void) {
    rbk_mpc_solver s, fresh;
    rbk_mpc_info info;
    real x0[NX] = {0}, r[NX] = {0}, u[NU], u_lo[NU], u_hi[NU], X[NX * (N + 1)], U[NU * N];
    real refs[NX * (N + 1)];
    volatile double huge = 1e300; /* in float: infinite */
    int i, rc;
    for (i = 0; i < NU; i++) {
        u_lo[i] = -1e30;
        u_hi[i] = 1e30;
    }
    memset(&fresh, 0, sizeof fresh);
    /* before init */
    EXPECT(rbk_mpc_step(&fresh) == RBK_MPC_ERR_NOT_INIT);
    EXPECT(rbk_mpc_set_x0(&fresh, x0, NX) == RBK_MPC_ERR_NOT_INIT);
    EXPECT(rbk_mpc_get_u0(&fresh, u, NU) == RBK_MPC_ERR_NOT_INIT);
    EXPECT(rbk_mpc_reset(&fresh) == RBK_MPC_ERR_NOT_INIT);
    /* init */
    EXPECT(rbk_mpc_work_size() > 0 && rbk_mpc_work_size() <= RBK_MPC_WORK_SIZE);
    EXPECT(rbk_mpc_init(NULL, work.bytes, sizeof work.bytes) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_init(&s, NULL, sizeof work.bytes) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_init(&s, work.bytes, rbk_mpc_work_size() - 1) == RBK_MPC_ERR_MEMORY);
    EXPECT(rbk_mpc_init(&s, work.bytes + 1, rbk_mpc_work_size()) == RBK_MPC_OK); /* any alignment */
    EXPECT(rbk_mpc_init(&s, work.bytes, sizeof work.bytes) == RBK_MPC_OK);
    /* null pointers and sizes */
    EXPECT(rbk_mpc_set_x0(NULL, x0, NX) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_set_x0(&s, NULL, NX) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_set_x0(&s, x0, NX - 1) == RBK_MPC_ERR_SIZE);
    EXPECT(rbk_mpc_set_u_prev(&s, u, NU + 1) == RBK_MPC_ERR_SIZE);
    EXPECT(rbk_mpc_set_u_ref(&s, NULL, NU) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_set_params(&s, x0, RBK_MPC_NP + 1) == RBK_MPC_ERR_SIZE);
    EXPECT(rbk_mpc_set_reference(&s, -1, r, NX) == RBK_MPC_ERR_STAGE);
    EXPECT(rbk_mpc_set_reference(&s, N + 1, r, NX) == RBK_MPC_ERR_STAGE);
    EXPECT(rbk_mpc_set_reference(&s, N, r, NX + 1) == RBK_MPC_ERR_SIZE);
    EXPECT(rbk_mpc_set_reference(&s, 0, NULL, NX) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_set_reference_all(&s, r, NX + 1) == RBK_MPC_ERR_SIZE);
    EXPECT(rbk_mpc_step(NULL) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_get_u0(&s, NULL, NU) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_get_u0(&s, u, NU - 1) == RBK_MPC_ERR_SIZE);
    EXPECT(rbk_mpc_get_plan(&s, X, NX * (N + 1), NULL, NU * N) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_get_plan(&s, X, NX * N, U, NU * N) == RBK_MPC_ERR_SIZE);
    EXPECT(rbk_mpc_get_info(&s, NULL) == RBK_MPC_ERR_NULL);
    EXPECT(rbk_mpc_reset(NULL) == RBK_MPC_ERR_NULL);
    /* a step that works: a reference 1 m ahead in the first state */
    r[0] = 1.0;
    EXPECT(rbk_mpc_set_reference_all(&s, r, NX) == RBK_MPC_OK);
    EXPECT(rbk_mpc_set_reference(&s, N, r, NX) == RBK_MPC_OK);
    rc = rbk_mpc_step(&s);
    EXPECT(rc == RBK_MPC_OK || rc == RBK_MPC_QP_MAX_ITER);
    EXPECT(rbk_mpc_get_u0(&s, u, NU) == RBK_MPC_OK && finite_within(u, u_lo, u_hi));
    EXPECT(rbk_mpc_get_info(&s, &info) == RBK_MPC_OK && info.n_qp >= 1 && info.qp_iter >= 1);
    EXPECT(info.total_us >= info.lin_us + info.prep_us + info.qp_us - 1.0);
    EXPECT(rbk_mpc_get_plan(&s, X, NX * (N + 1), U, NU * N) == RBK_MPC_OK && fabs((double)X[0]) < 1e-6);
    rc = rbk_mpc_step(&s); /* warm: one QP */
    EXPECT(rbk_mpc_get_info(&s, &info) == RBK_MPC_OK && info.n_qp == 1 && rc == info.status);
    /* a non-finite state: a status and a finite command, then a cold restart */
    x0[0] = NAN;
    EXPECT(rbk_mpc_set_x0(&s, x0, NX) == RBK_MPC_OK);
    EXPECT(rbk_mpc_step(&s) == RBK_MPC_NONFINITE_INPUT);
    EXPECT(rbk_mpc_get_u0(&s, u, NU) == RBK_MPC_OK && finite_within(u, u_lo, u_hi));
    x0[0] = 0.0;
    rbk_mpc_set_x0(&s, x0, NX);
    rc = rbk_mpc_step(&s);
    EXPECT(rc == RBK_MPC_OK || rc == RBK_MPC_QP_MAX_ITER);
    EXPECT(rbk_mpc_get_info(&s, &info) == RBK_MPC_OK && info.n_qp > 1); /* cold again */
    /* a reference of 1e300: an error status and a finite command */
    for (i = 0; i < NX * (N + 1); i++) refs[i] = (real)huge;
    rbk_mpc_set_reference_all(&s, refs, NX * (N + 1));
    EXPECT(rbk_mpc_step(&s) == RBK_MPC_NONFINITE_INPUT); /* beyond 1e15 */
    EXPECT(rbk_mpc_get_u0(&s, u, NU) == RBK_MPC_OK && finite_within(u, u_lo, u_hi));
    /* a reference of 1e14 no QP can follow: whatever the status, never a NaN command */
    for (i = 0; i < NX * (N + 1); i++) refs[i] = (real)1e14;
    rbk_mpc_set_reference_all(&s, refs, NX * (N + 1));
    rc = rbk_mpc_step(&s);
    EXPECT(rc >= RBK_MPC_OK && rc <= RBK_MPC_NONFINITE_PLAN);
    EXPECT(rbk_mpc_get_u0(&s, u, NU) == RBK_MPC_OK && finite_within(u, u_lo, u_hi));
    rbk_mpc_set_reference_all(&s, r, NX);
    /* a state of 1e300: the same */
    x0[0] = (real)huge;
    rbk_mpc_set_x0(&s, x0, NX);
    EXPECT(rbk_mpc_step(&s) == RBK_MPC_NONFINITE_INPUT);
    EXPECT(rbk_mpc_get_u0(&s, u, NU) == RBK_MPC_OK && finite_within(u, u_lo, u_hi));
    x0[0] = 0.0;
    rbk_mpc_set_x0(&s, x0, NX);
    EXPECT(rbk_mpc_reset(&s) == RBK_MPC_OK);
    rc = rbk_mpc_step(&s);
    EXPECT(rc == RBK_MPC_OK || rc == RBK_MPC_QP_MAX_ITER);
    EXPECT(rbk_mpc_get_u0(&s, u, NU) == RBK_MPC_OK && finite_within(u, u_lo, u_hi));
    if (failures) return 1;
    printf("ok\n");
    return 0;
}
