// tests/consumer: uses an installed fqcheck through its public headers only. Finds the
// installed case and criteria by name, builds the MC-135 basic airframe in Cruise 1 and prints
// its Dutch-roll root (compare tests/golden/test_mc135_airframe.cpp, Appendix D).
//   fqcheck_consumer [CASE [CRITERIA]]     defaults: mc135, mil-f-8785c
#include <cstdio>
#include <exception>

#include "fqcheck/criteria/loader.hpp"
#include "fqcheck/criteria/locate.hpp"
#include "fqcheck/io/case_file.hpp"
#include "fqcheck/modal/modal_analysis.hpp"

int main(int argc, char** argv) {
  try {
    const auto case_path = fqcheck::criteria::locate_case(argc > 1 ? argv[1] : "mc135");
    const auto criteria_path =
        fqcheck::criteria::locate_criteria(argc > 2 ? argv[2] : "mil-f-8785c");
    const auto criteria = fqcheck::criteria::load_criteria(criteria_path);
    const auto c = fqcheck::load_case(case_path);
    const auto modes =
        fqcheck::modal::analyze_modes(fqcheck::build_system(c, "cruise1", "basic").linear());
    std::printf("case: %s\n", case_path.c_str());
    std::printf("criteria: %s (%s)\n", criteria_path.c_str(), criteria.spec.c_str());
    if (!modes.dutch_roll) {
      std::fprintf(stderr, "fqcheck_consumer: no Dutch-roll mode identified\n");
      return 1;
    }
    const auto& dr = modes.modes[*modes.dutch_roll];
    std::printf("dutch_roll: sigma %.7f omega_d %.7f omega_n %.7f zeta %.7f\n", dr.real_part_per_s,
                dr.imaginary_part_rad_s, dr.natural_frequency_rad_s,
                dr.damping_ratio.value_or(-99.0));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fqcheck_consumer: %s\n", e.what());
    return 2;
  }
}
