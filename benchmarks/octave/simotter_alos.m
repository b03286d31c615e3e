function simotter_alos(mss, out, T_final, ControlFlag)
% MSS's CRAFT/USV/SIMotter.m with its method chosen (2: ALOS, 3: ILOS, 4: ALOS on Hermite
% splines) and without its plots or noise: its waypoints (addIntermediateWaypoints(wpt, 2)), its
% current (0.3 m/s, 30 deg), its Otter (otter.m, 25 kg payload), propeller dynamics, PID heading
% autopilot and LOS observer, at h = 0.05 s for T_final s. Writes t, the state x (12) and the
% propeller speeds n at each step to OUT (MAT v7).
addpath(genpath(fullfile(mss, 'GNC'))); addpath(genpath(fullfile(mss, 'LIBRARY')));
addpath(genpath(fullfile(mss, 'CRAFT'))); addpath(fullfile(mss, 'HYDRO'));
if ~exist('makima'), addpath(fullfile(fileparts(mfilename('fullpath')), '..', '..', 'tests', 'fixtures', 'mss', 'octave_shims')); end
clear ALOSpsi ILOSpsi ALOSpsiHermite
h = 0.05; mp = 25; rp = [0.05 0 -0.35]'; V_c = 0.3; beta_c = deg2rad(30);
wpt.pos.x = [0 0   150 150 -100 -100 200];
wpt.pos.y = [0 200 200 -50  -50  250 250];
wpt = addIntermediateWaypoints(wpt, 2);
Delta_h = 10; gamma_h = 0.001; kappa_int = 0.001; R_switch = 5; K_f = 0.3;
psi0 = atan2(wpt.pos.y(2) - wpt.pos.y(1), wpt.pos.x(2) - wpt.pos.x(1));
Umax = 2; idx_start = 1;
[w_path, x_path, y_path, dx, dy, pi_h, pp_x, pp_y, N_horizon, ~] = hermiteSpline(wpt, Umax, h);
[~,~,M,B_prop,n_min,n_max] = otter();
Binv = invQR(B_prop);
T = 1; K = T / M(6,6); wn = 1.5; zeta = 1.0;
Kp = M(6,6) * wn^2; Kd = M(6,6) * (2 * zeta * wn - 1/T); Td = Kd / Kp; Ti = 10 / wn;
T_n = 0.1; n = [0 0]'; x = zeros(12,1); x(12) = psi0; z_psi = 0; psi_d = psi0; r_d = 0; a_d = 0;
t = 0:h:T_final; N = numel(t); X = zeros(N, 12); Nn = zeros(N, 2);
for i = 1:N
    r = x(6); xn = x(7); yn = x(8); psi = x(12);
    switch ControlFlag
        case 2, psi_ref = ALOSpsi(xn, yn, Delta_h, gamma_h, h, R_switch, wpt);
        case 3, psi_ref = ILOSpsi(xn, yn, Delta_h, kappa_int, h, R_switch, wpt);
        case 4, [psi_ref, idx_start] = ALOSpsiHermite(w_path, x_path, y_path, dx, dy, pi_h, ...
                    xn, yn, h, Delta_h, pp_x, pp_y, idx_start, N_horizon, gamma_h);
    end
    [psi_d, r_d] = LOSobserver(psi_d, r_d, psi_ref, h, K_f);
    tau_X = 100;
    tau_N = (T/K) * a_d + (1/K) * r_d - Kp * (ssa(psi - psi_d) + Td * (r - r_d) + (1/Ti) * z_psi);
    u = Binv * [tau_X; tau_N];
    n_c = sign(u) .* sqrt(abs(u));
    n_c = satlim(n_c, n_min, n_max);
    X(i, :) = x'; Nn(i, :) = n';
    x = rk4(@otter, h, x, n, mp, rp, V_c, beta_c);
    n = n + h/T_n * (n_c - n);
    n = satlim(n, n_min, n_max);
    z_psi = z_psi + h * ssa(psi - psi_d);
end
save('-v7', out, 't', 'X', 'Nn');
end
