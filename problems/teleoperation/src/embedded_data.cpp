// The built-in copy of problems/teleoperation/data/paper.toml, so that the paper case works
// without the source tree. It must stay byte-identical to the file; teleoperation_test checks
// that. After editing the data file, paste its text here between the delimiters.
#include <string_view>

#include "problems/teleoperation/teleoperation_problem.hpp"

namespace delaylmi::problems::teleoperation {

std::string_view embedded_paper_toml() {
  static constexpr std::string_view kText =
      R"toml(# Bilateral teleoperation under saturated P+d control and time-varying delays: the paper case
# of de Lima & Souza (UFMG), Theorem 1 / Observation 2, baseline Hua, Yang, Yan, Guan (IEEE TAC
# 62(6), 2017). Model, gains and delay bounds: docs/teleoperation.md §1 and §7;
# simulation: §5. Both arms are the planar 2R arm of eq. (16) with point masses at the link
# ends, moving in the vertical X-Y plane, gravity along -Y (compensated by the controller).
# Inertia bounds delaylmi computes (rho1 / rho2): master 0.0530499063 / 0.9668906137,
# slave 0.0323364150 / 0.6656065450 (both extremes at q2 = 0).

[source]
title = "de Lima & Souza, bilateral teleoperation with saturated P+d control (paper case)"
spec = "docs/teleoperation.md"

[master]
m1 = 3.9473  # kg
m2 = 0.6232  # kg
l1 = 0.38    # m
l2 = 0.38    # m

[slave]
m1 = 3.2409
m2 = 0.3185
l1 = 0.38
l2 = 0.38

[controller]
alpha_m = 3.0     # alpha = 3 I
alpha_s = 3.0
K_m = 0.3         # K = 0.3 I
K_s = 0.3
saturation = 3.0  # S = 3 N m on every joint

[delay]
mu = [0.01, 0.99]     # bounds on the rate of the round-trip delay d = dm + ds
convention = "total"  # a reported max delay is d2 = dm2 + ds2 (dm2 = ds2 = d2/2)

[simulation]
# docs/teleoperation.md §5: RK4, h = 2e-4 s, sawtooth delay d(t) = Dmax (t mod 2)/2 in both
# channels, Dmax = 1.469 s per channel, wall y = 0.5 m with stiffness 20000 N/m on the slave.
duration = 40.0         # s
step = 2e-4             # s
sample_interval = 0.01  # s between stored samples (CSV rows)
Dmax = 1.469            # s, per channel
delay_period = 2.0      # s
gravity = 9.81          # m/s^2 along -Y
wall_y = 0.5            # m
wall_stiffness = 20000.0  # N/m
# RECONSTRUCTED (the paper gives them only in outline): a constant human force of 1 N along +Y
# on the master tip from 0 s to 25 s (the error starts to decay at 25 s), zero afterwards; both
# arms at rest, the slave with its elbow at 90 degrees (tip (0.38, 0.38), below the wall), the
# master's shoulder 0.88 rad further, so that |qm - qs| = 0.88 at t = 0.
force = [0.0, 1.0]      # N, (x, y)
force_start = 0.0       # s
force_end = 25.0        # s
qm0 = [0.88, 1.5707963267948966]  # rad
qs0 = [0.0, 1.5707963267948966]   # rad
dqm0 = [0.0, 0.0]       # rad/s
dqs0 = [0.0, 0.0]       # rad/s
)toml";
  return kText;
}

}  // namespace delaylmi::problems::teleoperation
