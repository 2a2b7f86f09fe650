#pragma once
// The linear lateral-directional airframe (thesis eqs 2-1...2-7, Appendix A; reference
// mc135-airframe.md section 2), as a StateSpace:
//   states  x = [beta, p, r, phi, psi]   (rad, rad/s)
//   inputs  u = [delta_a, delta_r]       (rad, surface deflections, thesis signs)
//   outputs y = [beta, p, r, phi, psi, ay]
// Stability axes (theta0 = gamma0):
//   beta' = (Y_beta beta + Y_p p + Y_r r + Y_da da + Y_dr dr)/U - r
//           + (g/U)(cos theta0 phi + sin theta0 psi)          [divided by 1 - Y_betadot/U]
//   p'    = L_beta' beta + L_betadot' beta' + L_p' p + L_r' r + L_da' da + L_dr' dr
//   r'    = N_beta' beta + N_betadot' beta' + N_p' p + N_r' r + N_da' da + N_dr' dr
//   phi'  = p,  psi' = r
// with beta' substituted into p' and r' (a 5x5 state matrix). Body axes: see DerivativeAxes.
// Lateral acceleration at an accelerometer l_x ahead of the c.g. (eq 2-19, A-5/A-6, ft/s^2):
//   ay = Y_beta beta + Y_p p + Y_r r + Y_da da + Y_dr dr + l_x r'
#include "fqcheck/model/aircraft.hpp"
#include "fqcheck/model/state_space.hpp"

namespace fqcheck {

// Options of the lateral-acceleration output.
struct AccelerometerOptions {
  double station_ft = 0.0;       // l_x, forward of the c.g. positive
  bool side_force_only = false;  // true: ay = Y_beta beta + Y_dr dr (the form the thesis's
                                 // Cruise 1 root loci used, mc135-control.md section 6)
};

// Throws std::invalid_argument for a non-positive or non-finite airspeed.
StateSpace airframe_state_space(const FlightCondition& fc, const AccelerometerOptions& ay = {});

}  // namespace fqcheck
