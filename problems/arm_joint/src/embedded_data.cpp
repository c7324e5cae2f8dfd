// The built-in copies of problems/arm_joint/data/*.toml, so that the default data sets work
// without the source tree. They must stay byte-identical to the files; arm_joint_data_test
// checks that. After editing a data file, paste its text here between the delimiters.
#include <string_view>

#include "problems/arm_joint/dc_motor_joint.hpp"
#include "problems/arm_joint/table_tennis_arm.hpp"

namespace delaylmi::problems::arm_joint {

std::string_view embedded_arm_toml() {
  static constexpr std::string_view kText = R"toml(# Table-tennis arm: a cart (base) carrying a planar double pendulum (two links), inputs
# F (cart force), T1, T2 (joint torques), output x (cart position).
# Model and reference numbers: docs/statespace.md §3 (the model, the published numbers and
# where they are not reached), rebuilt from the report's code listing and eqs. (4.11)-(4.18).
# Published values are strings with the digits printed in the report; the [spec] values are an
# independent recomputation (4 significant digits unless more are printed there).
# Complex poles are listed once as [re, im] with im >= 0 (the conjugate is implied).

[source]
title = "Table-tennis robot arm report (cart + double pendulum), state-space design chapter"
spec = "docs/statespace.md §3"

[parameters]
Mbase = 6.0       # kg, cart ("Mbase" in the code listing)
m = 2.0           # kg, each link
L = 0.5           # m, each link
b = 7.12e-3       # N·s/m, cart friction (enters A as -b·L, as in the code)
c = 8.5e-5        # N·m·s/rad, joint friction; entry (6,6) of Atil is +c (docs/statespace.md §3)
g_code = 9.81     # m/s², the code listing: Phi_open, ctrb, obsv, TFs, Phi_LQ, observers
g_design = 9.8    # m/s², the run behind the printed K_ap, Phi_alocacao, K_LQ, LQ poles
                  # (docs/statespace.md §3, "Two values of g")

[design]
place_poles = [[-2.0, 6.0], [-2.0, -6.0], [-3.0, 4.0], [-3.0, -4.0], [-8.0, 0.0], [-10.0, 0.0]]
lqr_Q_scale = 15.0       # Q = 15 I
lqr_R = 1.0
observer_ob1_poles = [[-21.0, 0.0], [-26.0, 0.0], [-31.0, 0.0], [-36.0, 0.0], [-41.0, 0.0], [-46.0, 0.0]]
observer_ob2_code_poles = [[-6.0, 4.0], [-6.0, -4.0], [-8.0, 8.0], [-8.0, -8.0], [-10.0, 2.0], [-10.0, -2.0]]
observer_ob2_text_poles = [[-6.0, 4.0], [-6.0, -4.0], [-8.0, 1.0], [-8.0, -1.0], [-10.0, 2.0], [-10.0, -2.0]]
observer_lq_Q_scale = 5.0  # Qo = 5 I
observer_lq_R = 1.0
sample_time = 0.01         # s, Phi = expm(0.01 A)

[published]
# Table 1, g = 9.81, sorted as the report lists them.
open_loop_poles = [["0", "0"], ["-7.12e-4", "0"], ["-5.82e-5", "5.53"], ["-9.42e-5", "6.18"]]
open_loop_damping = ["-1", "1", "1.05e-5", "1.52e-5"]
open_loop_time_constant = ["Inf", "1.40e3", "1.72e4", "1.06e4"]
# eq. (6.1): den(s), s^6 .. s^0.
denominator = ["1", "0.001017", "68.78", "0.05918", "1168", "0.8315", "0"]
# eq. (6.1) / App. B numerators, s^4 .. s^0; "0" marks a coefficient that is exactly zero
# (the report prints round-off such as 1e-13 there).
num_F_x = ["0.1573", "-3.438e-5", "9.259", "-6.746e-4", "116.8"]
num_F_theta1 = ["-0.2697", "2.751e-4", "-11.9", "0", "0"]
num_F_theta2 = ["-0.3371", "-3.438e-4", "-11.9", "0", "0"]
num_T1_x = ["-0.3371", "1.375e-4", "-11.9", "0", "0"]
num_T1_theta1 = ["2.292", "5.447e-4", "79.36", "0.05651", "0"]
num_T1_theta2 = ["-0.1348", "4.153e-4", "9.792e-7", "0", "0"]
num_T2_x = ["0.2022", "-6.876e-5", "0", "0", "0"]
num_T2_theta1 = ["-3.775", "-3.84e-3", "-79.36", "-0.05651", "0"]
num_T2_theta2 = ["7.281", "0.01002", "238.1", "0.1695", "0"]
# Table 5: zeros of G_Fx.
zeros_F_x = [["1.028e-4", "6.368"], ["6.452e-6", "4.279"]]
# Table 2: Routh array rows s^3 .. s^0 of den(s)/s, computed in the report from the 4-digit
# rounded coefficients above.
routh_rounded = ["10.58924", "350.3992", "0.025527", "0.8315", "5.476896", "0.8315"]
# eq. (6.2): ranks (the condition numbers are in [spec]; the report prints none).
ctrb_rank = "6"
obsv_rank = "6"
# K_ap for the poles above, g = 9.8.
K_place = ["686.4", "387.8", "-270.0", "-134.2", "-295.5", "205.3"]
# K_LQ (Q = 15 I, R = 1) and the LQ closed-loop poles, g = 9.8.
K_lqr = ["3.873", "9.845", "15.268", "-0.567", "-21.104", "-4.506"]
lqr_poles = [["-0.4796", "0.3975"], ["-0.8737", "5.3823"], ["-0.2576", "6.2498"]]

[spec]
# The independent recomputation (docs/statespace.md §3), g = 9.81 unless the key ends in _g98.
open_loop_poles = [["0", "0"], ["-7.120e-4", "0"], ["-5.819e-5", "5.526"], ["-9.424e-5", "6.184"]]
open_loop_damping = ["-1", "1", "1.053e-5", "1.524e-5"]
open_loop_time_constant = ["Inf", "1404", "1.719e4", "1.061e4"]
routh_exact = ["10.58362", "0.02553951", "5.543599"]   # first column, rows s^3, s^2, s^1
ctrb_condition = "4161"
obsv_condition = "166.7"
K_place = ["685.0", "387.0", "-266.6", "-134.3", "-298.7", "205.0"]
K_lqr = ["3.873", "9.845", "15.276", "-0.5667", "-21.112", "-4.508"]
lqr_poles = [["-0.4796", "0.3975"], ["-0.8737", "5.3851"], ["-0.2577", "6.2529"]]
# Observer gains L = place(A', C', p)' and lqr(A', C', 5I, 1)', g = 9.81 (recomputed; the report prints none).
L_ob1 = ["200.99898", "16546.015", "-601900.52", "1173649.2", "5585468.5", "15829564"]
L_ob2_code = ["47.998983", "967.17097", "1934.2907", "10069.592", "-265.29578", "-37697.788"]
L_ob2_text = ["47.998983", "904.17097", "1805.4900", "4159.0444", "-2347.5505", "-24541.073"]
L_lq = ["3.7247628", "4.4369291", "-3.7498222", "-16.255978", "-0.19791976", "5.2532474"]
L_lq_poles = [["-1.9323", "0"], ["-1.16768", "0"], ["-0.19135", "5.51418"], ["-0.12154", "6.20275"]]
)toml";
  return kText;
}

std::string_view embedded_joint_toml() {
  static constexpr std::string_view kText = R"toml(# Single robot joint driven by an armature-controlled DC motor through a gear (seed 003).
# Reference numbers: docs/statespace.md §4. The exercise's units are kept: KT,
# J and f carry the same (kgf·m based) torque unit, so the data are not energy-consistent
# (KT(SI) = 9.8e-4 N·m/A != Ka); the exercise is computed as given.
# The equivalent values Je = Jm + n²Jl and fe = fm + n²fl are stored (the model needs only
# those); Ra = 0.2 follows from Ra·Je = 1.8e-5 and Ra·fe = 1.334e-4.

[source]
title = "Robot joint control exercise notes (seed 003): DC-motor joint, PD, computed torque, RLS"
spec = "docs/statespace.md §4"

[parameters]
KT = 1.0e-4       # torque constant, 10 x 10^-5 "kg·m/A"
Ka = 0.06         # back-emf constant, V·s/rad
Ra = 0.2          # armature resistance, ohm
Je = 9.0e-5       # Jm + n^2 Jl
fe = 6.67e-4      # fm + n^2 fl
n = 0.1           # gear ratio theta_load / theta_motor

[design]
pd_omega_n = [10.0, 20.0, 30.0, 50.0]   # rad/s; the primary design is 30 (omega_r >= 60 assumed)
pd_omega_r = 60.0
step_t_final = 2.0                      # s, horizon for the step metrics
rls_sample_time = 0.01                  # s, ZOH
rls_steps = 400
rls_p0 = 1.0e6
rls_rho = [1.0, 0.98]
osa_Q = [100.0, 1.0]                    # diagonal
osa_R = 1.0e-3
ct_masses = [1.0, 1.0]                  # 2R arm, point masses
ct_lengths = [1.0, 1.0]
ct_model_mass_factor = 0.8
ct_Kp = 100.0
ct_Kd = 20.0
ct_e0 = [-0.1, 0.1]
ct_edot0 = [1.0, 0.0]
ct_t_final = 5.0
ct_g = 9.81                             # m/s², along -y; the notes do not state g, but only
                                        # gravity reproduces e(5) (g = 0 gives 2.149e-3, 4.296e-4)

[published]
motor_gain = "0.71736"            # K, rad/(V·s)
time_constant = "0.129125"        # Tm, s
Gp_numerator = ["0.5556"]         # Gp(s) = 0.5556 / (s (s + 7.744))
Gp_denominator = ["1", "7.744", "0"]
Gv_final_value = "0.07174"        # rad/s for 1 V
Gv_tau = "0.1291"
Gv_rise_time = "0.2837"
Gv_settling_2 = "0.5051"
Gv_settling_5 = "0.3868"
pd_min_omega_n = "3.872"
pd_zero = "-17.22"                # omega_n = 30
pd_T_numerator = ["52.26", "900"] # T(s) = (52.26 s + 900) / (s + 30)^2
# PD table, one row per omega_n above: Kp, Kd, then PD on error Mp %, tp, tr, ts2%, ts5%,
# then D on output only tr, ts2%, ts5%.
pd_Kp = ["18", "72", "162", "450"]
pd_Kd = ["2.206", "5.806", "9.406", "16.61"]
pd_overshoot = ["0.099", "4.408", "7.089", "9.522"]
pd_peak_time = ["0.5433", "0.1316", "0.0783", "0.0437"]
pd_rise_time = ["0.1701", "0.0531", "0.0309", "0.0168"]
pd_settling_2 = ["0.2870", "0.2231", "0.1624", "0.1022"]
pd_settling_5 = ["0.2276", "0.0662", "0.1144", "0.0757"]
pd_output_rise_time = ["0.3358", "0.1679", "0.1119", "0.0672"]
pd_output_settling_2 = ["0.5834", "0.2917", "0.1945", "0.1167"]
pd_output_settling_5 = ["0.4744", "0.2372", "0.1581", "0.0949"]
# Computed torque, 0.8x masses in the model: e(5).
ct_error = ["1.324e-2", "-6.519e-3"]
# RLS on the ZOH plant (T = 0.01): F row-major, G.
rls_F = ["1", "0.0096225833", "0", "0.9254784384"]
rls_G = ["2.7074371e-5", "5.3458796e-3"]
rls_max_error = ["9.5e-6", "3.3e-8"]      # after 400 steps, rho = 1 and 0.98
# One-step-ahead control.
osa_K = ["2.632025", "4.835017"]
osa_poles = ["0.90098", "0.99858"]
)toml";
  return kText;
}

}  // namespace delaylmi::problems::arm_joint
