#pragma once
// The energy ledger (DESIGN.md "Numbers we hold ourselves to").
//
// Works are accumulated each step as F(n) . (v(n-1/2) + v(n+1/2))/2 * dt, the pairing under which
// the central difference scheme conserves kinetic energy exactly; stress work is accumulated per
// element as S * mid-step stress : deps. The balance
//   kinetic + strain + plastic + damping + boundary + contact - external_work - initial
// therefore measures the time-integration error of the whole step, and plastic dissipation is the
// stress work not stored as elastic strain energy.
#include <string>

namespace cdem {

struct EnergyLedger {
  double kinetic = 0;        // 1/2 m v(n+1/2)^2
  double strain = 0;         // elastic strain energy of the current stresses
  double stress_work = 0;    // accumulated S sigma : deps (elastic + plastic)
  double plastic = 0;        // stress_work - (strain - initial strain): dissipated by plasticity
  double damping = 0;        // dissipated by local damping
  double boundary = 0;       // absorbed by viscous (non-reflecting) boundaries
  double contact = 0;        // stored or dissipated in contact springs (later solvers)
  double external_work = 0;  // by gravity, prescribed velocities and applied loads
  double balance_error = 0;  // |balance| / scale, see above
};

}  // namespace cdem
