// Derivative conversions against the Appendix D program's printed dimensional and primed
// derivatives (reference mc135-airframe.md section 5; legible prints within 0.3 %).
#include <catch2/catch.hpp>

#include "fqcheck/model/derivatives.hpp"

using namespace fqcheck;
using V = DerivativeVariable;

TEST_CASE("stability-axis inertias reproduce the printed IX - IZ - IXZ", "[model]") {
  struct Row {
    double ixb, izb, alpha_deg, ix, iz, ixz;
  };
  // mc135-airframe.md section 3 (printed 4-digit values).
  const Row rows[] = {{3.50e6, 8.75e6, 8.0, 0.3602e7, 0.8648e7, -0.7235e6},
                      {4.00e6, 8.75e6, 3.0, 0.4013e7, 0.8737e7, -0.2483e6},
                      {2.80e6, 7.70e6, 3.0, 0.2813e7, 0.7687e7, -0.2561e6}};
  for (const auto& r : rows) {
    const auto s =
        stability_axis_inertias({r.ixb, r.izb, 0.0}, r.alpha_deg * 3.14159265358979 / 180);
    CHECK(s.ix_slug_ft2 == Approx(r.ix).epsilon(2e-4));
    CHECK(s.iz_slug_ft2 == Approx(r.iz).epsilon(2e-4));
    CHECK(s.ixz_slug_ft2 == Approx(r.ixz).epsilon(3e-4));
    // IXB + IZB is invariant under the rotation.
    CHECK(s.ix_slug_ft2 + s.iz_slug_ft2 == Approx(r.ixb + r.izb).epsilon(1e-12));
  }
}

TEST_CASE("Power Approach: dimensional and primed derivatives match the printed program output",
          "[model]") {
  // Run 1PA inputs (mc135-airframe.md sections 3-4), per degree -> per rad.
  const double k = 180.0 / 3.14159265358979323846;
  NonDimensionalDerivatives c;
  c.y(V::beta) = -0.0140 * k;
  c.y(V::p) = -0.00384 * k;
  c.y(V::r) = 0.00716 * k;
  c.y(V::dr) = 0.0042 * k;
  c.l(V::beta) = -0.0028 * k;
  c.l(V::p) = -0.00655 * k;
  c.l(V::r) = 0.00429 * k;
  c.l(V::da) = 0.00246 * k;
  c.l(V::dr) = 0.00021 * k;
  c.n(V::beta) = 0.0011 * k;
  c.n(V::betadot) = 0.00032 * k;
  c.n(V::p) = -0.00255 * k;
  c.n(V::r) = -0.002965 * k;
  c.n(V::da) = 0.000189 * k;
  c.n(V::dr) = -0.00155 * k;
  MassProperties m{2.377e-3, 2433.0, 130.8, 160500.0, {2.80e6, 7.70e6, 0.0}};
  const auto in = stability_axis_inertias(m.body_axes, 3.0 / k);
  const auto d = dimensionalise(c, m, in, 275.0, 32.17);
  // Printed, legible (section 5.2).
  CHECK(d.y(V::beta) == Approx(-35.16).epsilon(3e-3));
  CHECK(d.y(V::p) == Approx(-2.294).epsilon(3e-3));
  CHECK(d.y(V::r) == Approx(4.277).epsilon(3e-3));
  CHECK(d.y(V::dr) == Approx(10.53).epsilon(3e-3));
  CHECK(d.l(V::beta) == Approx(-1.631).epsilon(3e-3));
  CHECK(d.l(V::r) == Approx(0.5943).epsilon(3e-3));
  CHECK(d.l(V::da) == Approx(1.433).epsilon(3e-3));
  CHECK(d.l(V::dr) == Approx(0.1223).epsilon(3e-3));
  CHECK(d.n(V::beta) == Approx(0.2345).epsilon(3e-3));
  CHECK(d.n(V::betadot) == Approx(0.01623).epsilon(3e-3));
  CHECK(d.n(V::p) == Approx(-0.1293).epsilon(3e-3));
  CHECK(d.n(V::r) == Approx(-0.1503).epsilon(3e-3));
  CHECK(d.n(V::da) == Approx(0.0403).epsilon(3e-3));
  CHECK(d.n(V::dr) == Approx(-0.3305).epsilon(3e-3));
  const auto p = prime(d, in);
  CHECK(p.l(V::p) == Approx(-0.8983).epsilon(3e-3));
  CHECK(p.l(V::r) == Approx(0.6098).epsilon(3e-3));
  CHECK(p.l(V::da) == Approx(1.434).epsilon(3e-3));
  CHECK(p.n(V::betadot) == Approx(0.01627).epsilon(3e-3));
  CHECK(p.n(V::r) == Approx(-0.1707).epsilon(3e-3));
  CHECK(p.n(V::da) == Approx(-0.007469).epsilon(3e-3));
  CHECK(p.n(V::dr) == Approx(-0.3356).epsilon(3e-3));
  // Y terms are not primed.
  CHECK(p.y(V::beta) == d.y(V::beta));
}

TEST_CASE("priming with zero product of inertia changes nothing", "[model]") {
  DimensionalDerivatives d;
  d.l(V::p) = -1.0;
  d.n(V::r) = -0.2;
  d.n(V::p) = 0.05;
  const auto p = prime(d, {1.0e6, 2.0e6, 0.0});
  CHECK(p.l(V::p) == -1.0);
  CHECK(p.n(V::r) == -0.2);
  CHECK(p.n(V::p) == 0.05);
}
