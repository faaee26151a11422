// Shared by the behaviour learners' training.csv writers (synil_d4rl, synil_d4rl_sac).
#pragma once

#include <string>

namespace synil {

// v with `digits` decimals ("%.*f").
std::string fixedDecimals(double v, int digits = 1);

}  // namespace synil
