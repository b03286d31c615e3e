/* Hand-written floors for benchmarks/codegen_bench.py, in CasADi's external-function ABI.
 *
 * hand_coriolis_p: C_RB(nu) nu about the CO for a general body, p = [m, xg, yg, zg, Ix, Iy,
 * Iz, Ixy, Ixz, Iyz] (inertia about the CG), nu = [u, v, w, p, q, r]: the chapter's
 * C_RB = H^T C_RB^CG H (Section 3.2) applied to nu without forming a matrix:
 *     v_g = nu1 + nu2 x r_bg,  f_g = m nu2 x v_g,  C_RB(nu) nu = [f_g; nu2 x (I_g nu2) + r_bg x f_g]
 * in 60 operations (24 for f_g, 15 for I_g nu2, 9 + 9 + 3 for the moment). As the ABI asks, a
 * null input is zeros and a null output is not written, as in the emitted wrappers.
 */

static const double zero[10];

int hand_coriolis_p(const double **arg, double **res, long long *iw, double *w, int mem) {
    const double *p = arg[0] ? arg[0] : zero, *nu = arg[1] ? arg[1] : zero;
    double o[6], *t = res[0] ? res[0] : o;
    const double m = p[0], xg = p[1], yg = p[2], zg = p[3];
    const double u = nu[0], v = nu[1], ww = nu[2], wp = nu[3], wq = nu[4], wr = nu[5];
    /* v_g = nu1 + nu2 x r_bg */
    const double ug = u + (wq * zg - wr * yg);
    const double vg = v + (wr * xg - wp * zg);
    const double wg = ww + (wp * yg - wq * xg);
    /* f_g = m nu2 x v_g */
    const double f1 = m * (wq * wg - wr * vg);
    const double f2 = m * (wr * ug - wp * wg);
    const double f3 = m * (wp * vg - wq * ug);
    /* h = I_g nu2, I_g = [[Ix, -Ixy, -Ixz], [-Ixy, Iy, -Iyz], [-Ixz, -Iyz, Iz]] */
    const double h1 = p[4] * wp - p[7] * wq - p[8] * wr;
    const double h2 = p[5] * wq - p[7] * wp - p[9] * wr;
    const double h3 = p[6] * wr - p[8] * wp - p[9] * wq;
    (void)iw;
    (void)w;
    (void)mem;
    t[0] = f1;
    t[1] = f2;
    t[2] = f3;
    /* nu2 x h + r_bg x f_g */
    t[3] = (wq * h3 - wr * h2) + (yg * f3 - zg * f2);
    t[4] = (wr * h1 - wp * h3) + (zg * f1 - xg * f3);
    t[5] = (wp * h2 - wq * h1) + (xg * f2 - yg * f1);
    return 0;
}

/* The chapter's example (m = 1000 kg, r_bg = [10, 0, 1] m, I_g = diag(1e5, 4e5, 2.5e4) kg m^2),
 * its constants folded by hand: nu_dot = M_RB^-1 (tau - C_RB(nu) nu) in 60 operations, the
 * quadratic terms grouped where they share a factor. */
int hand_nudot_v(const double **arg, double **res, long long *iw, double *w, int mem) {
    const double *nu = arg[0] ? arg[0] : zero, *tau = arg[1] ? arg[1] : zero;
    double o[6], *d = res[0] ? res[0] : o;
    const double u = nu[0], v = nu[1], ww = nu[2], p = nu[3], q = nu[4], r = nu[5];
    const double qq = q * q, pr = p * r, qr = q * r, pq = p * q;
    const double a = -2.5e-5 * tau[2] - 2.5e-6 * tau[4], b = 1.0e-5 * tau[3];
    (void)iw;
    (void)w;
    (void)mem;
    d[0] = v * r - ww * q + 10 * (r * r + qq) - 0.8125 * pr + a + 0.0010025 * tau[0];
    d[1] = ww * p - u * r + b + 2.75 * qr + 110 * pq + 0.00501 * tau[1] - 0.0004 * tau[5];
    d[2] = u * q - v * p + p * p + qq - 11.875 * pr + 2.5e-5 * (tau[4] - tau[0]) + 0.00125 * tau[2];
    d[3] = b + 3.75 * qr + 1.0e-5 * tau[1];
    d[4] = -0.1875 * pr - a - 2.5e-6 * tau[0];
    d[5] = 4.0e-5 * tau[5] - 12 * pq - 0.0004 * tau[1];
    return 0;
}

/* Its Jacobians d nu_dot / d nu (30 operations) and d nu_dot / d tau = M_RB^-1 (constant),
 * 6 x 6 each, column-major. */
int hand_nudot_jac_v(const double **arg, double **res, long long *iw, double *w, int mem) {
    static const double Minv[36] = {0.0010025, 0, -2.5e-5, 0, -2.5e-6, 0,
                                    0, 0.00501, 0, 1.0e-5, 0, -0.0004,
                                    -2.5e-5, 0, 0.00125, 0, 2.5e-5, 0,
                                    0, 1.0e-5, 0, 1.0e-5, 0, 0,
                                    -2.5e-6, 0, 2.5e-5, 0, 2.5e-6, 0,
                                    0, -0.0004, 0, 0, 0, 4.0e-5};
    const double *nu = arg[0] ? arg[0] : zero;
    double o[36], o2[36], *J = res[0] ? res[0] : o, *Jt = res[1] ? res[1] : o2;
    const double u = nu[0], v = nu[1], ww = nu[2], p = nu[3], q = nu[4], r = nu[5];
    int i;
    (void)iw;
    (void)w;
    (void)mem;
    J[0] = 0, J[1] = -r, J[2] = q, J[3] = 0, J[4] = 0, J[5] = 0;
    J[6] = r, J[7] = 0, J[8] = -p, J[9] = 0, J[10] = 0, J[11] = 0;
    J[12] = -q, J[13] = p, J[14] = 0, J[15] = 0, J[16] = 0, J[17] = 0;
    J[18] = -0.8125 * r, J[19] = ww + 110 * q, J[20] = 2 * p - v - 11.875 * r, J[21] = 0;
    J[22] = -0.1875 * r, J[23] = -12 * q;
    J[24] = 20 * q - ww, J[25] = 110 * p + 2.75 * r, J[26] = u + 2 * q, J[27] = 3.75 * r;
    J[28] = 0, J[29] = -12 * p;
    J[30] = v - 0.8125 * p + 20 * r, J[31] = 2.75 * q - u, J[32] = -11.875 * p, J[33] = 3.75 * q;
    J[34] = -0.1875 * p, J[35] = 0;
    for (i = 0; i < 36; i++) Jt[i] = Minv[i];
    return 0;
}
