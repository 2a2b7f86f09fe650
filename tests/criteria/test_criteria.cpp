// Types and selection: names, comparators and margins, row matching, most-demanding rule.
#include <catch2/catch.hpp>
#include <cmath>

#include "fqcheck/criteria/criteria.hpp"

using namespace fqcheck::criteria;

TEST_CASE("criteria: names round-trip", "[criteria]") {
  for (auto c : kAllClasses) {
    AircraftClass back;
    REQUIRE(parse_aircraft_class(aircraft_class_name(c), back));
    CHECK(back == c);
  }
  for (auto c : kAllCategories) {
    Category back;
    REQUIRE(parse_category(category_name(c), back));
    CHECK(back == c);
  }
  AircraftClass cls;
  CHECK_FALSE(parse_aircraft_class("II", cls));  // only the loader expands "II"
  CHECK_FALSE(parse_aircraft_class("V", cls));
  Category cat;
  CHECK_FALSE(parse_category("D", cat));
  CHECK(is_flight_phase_code("CO"));
  CHECK(is_flight_phase_code("PA"));
  CHECK_FALSE(is_flight_phase_code("XX"));
}

TEST_CASE("criteria: comparators at - above and below the limit", "[criteria]") {
  struct Row {
    const char* symbol;
    double value, limit;
    bool ok;
    double margin;
  };
  const Row rows[] = {
      {">=", 1.4, 1.4, true, 0.0},   {">=", 1.39, 1.4, false, -0.01}, {">=", 1.5, 1.4, true, 0.1},
      {"<=", 1.4, 1.4, true, 0.0},   {"<=", 1.41, 1.4, false, -0.01}, {"<=", 1.1, 1.4, true, 0.3},
      {">", 20.0, 20.0, false, 0.0}, {">", 20.1, 20.0, true, 0.1},    {"<", 10.0, 10.0, false, 0.0},
      {"<", 9.9, 10.0, true, 0.1},
  };
  for (const auto& r : rows) {
    CAPTURE(r.symbol, r.value, r.limit);
    Comparator c;
    REQUIRE(parse_comparator(r.symbol, c));
    CHECK(comparator_symbol(c) == r.symbol);
    CHECK(satisfies(r.value, c, r.limit) == r.ok);
    CHECK(signed_margin(r.value, c, r.limit) == Approx(r.margin).margin(1e-12));
  }
  CHECK_FALSE(satisfies(std::nan(""), Comparator::at_most, 1.0));
  CHECK(satisfies(INFINITY, Comparator::greater_than, 20.0));  // convergent spiral
  Comparator c;
  CHECK_FALSE(parse_comparator("=>", c));
  CHECK(more_demanding(Comparator::at_least, 0.19, 0.4) == 0.4);
  CHECK(more_demanding(Comparator::at_most, 1.0, 1.4) == 1.0);
}

TEST_CASE("criteria: selector matching and the most demanding row", "[criteria]") {
  // 8785C Table VII, Level 1 (criteria.md B.3)
  std::vector<ScalarLimitRow> rows = {
      {{{1}, {AircraftClass::I, AircraftClass::IV}, {Category::A}, {}, {}, {}}, 1.0, ""},
      {{{1},
        {AircraftClass::II_L, AircraftClass::II_C, AircraftClass::III},
        {Category::A},
        {},
        {},
        {}},
       1.4,
       ""},
      {{{1}, {}, {Category::B}, {}, {}, {}}, 1.4, ""},
      {{{3}, {}, {}, {}, {}, {}}, 10.0, ""},
  };
  auto at = [](int level, AircraftClass c, Category k) {
    return Conditions{level, c, k, std::nullopt, std::nullopt, std::nullopt};
  };
  CHECK(*select_limit(rows, Comparator::at_most, at(1, AircraftClass::IV, Category::A)) == 1.0);
  CHECK(*select_limit(rows, Comparator::at_most, at(1, AircraftClass::III, Category::A)) == 1.4);
  CHECK(*select_limit(rows, Comparator::at_most, at(1, AircraftClass::I, Category::B)) == 1.4);
  CHECK(*select_limit(rows, Comparator::at_most, at(3, AircraftClass::I, Category::C)) == 10.0);
  CHECK_FALSE(select_limit(rows, Comparator::at_most, at(2, AircraftClass::I, Category::B)));
  CHECK_FALSE(select_limit(rows, Comparator::at_most, at(1, AircraftClass::III, Category::C)));
  // two matching rows: the most demanding wins
  rows.push_back({{{1}, {}, {Category::B}, {"CR"}, {}, {}}, 1.2, ""});
  auto cr = at(1, AircraftClass::III, Category::B);
  CHECK(*select_limit(rows, Comparator::at_most, cr) == 1.4);  // no flight phase given
  cr.flight_phase = "CR";
  CHECK(*select_limit(rows, Comparator::at_most, cr) == 1.2);
  // speed ranges and directions only match contexts that name them
  Selector s;
  s.speed_ranges = {SpeedRange::M};
  auto c = at(1, AircraftClass::III, Category::B);
  CHECK_FALSE(matches(s, c));
  CHECK(matches_ignoring_speed_range(s, c));
  c.speed_range = SpeedRange::M;
  CHECK(matches(s, c));
  Selector d;
  d.direction = SideslipDirection::proverse;
  CHECK_FALSE(matches(d, c));
  c.direction = SideslipDirection::adverse;
  CHECK_FALSE(matches(d, c));
  c.direction = SideslipDirection::proverse;
  CHECK(matches(d, c));
}

TEST_CASE("criteria: Dutch-roll rows combine column-wise", "[criteria]") {
  // 8785C Table VI: Class IV CO/GA row (no zeta omega) and the general Category A I,IV row
  std::vector<DutchRollLimitRow> rows = {
      {{{1}, {AircraftClass::IV}, {Category::A}, {"CO", "GA"}, {}, {}},
       0.4,
       std::nullopt,
       1.0,
       "a"},
      {{{1}, {AircraftClass::I, AircraftClass::IV}, {Category::A}, {}, {}, {}},
       0.19,
       0.35,
       1.0,
       "b"},
  };
  Conditions c{1, AircraftClass::IV, Category::A, std::string("CO"), std::nullopt, std::nullopt};
  auto l = select_dutch_roll_limits(rows, c);
  REQUIRE(l);
  CHECK(l->min_damping_ratio == 0.4);
  CHECK(*l->min_damping_frequency_product_rad_s == 0.35);
  CHECK(l->min_natural_frequency_rad_s == 1.0);
  c.flight_phase = "RC";
  l = select_dutch_roll_limits(rows, c);
  REQUIRE(l);
  CHECK(l->min_damping_ratio == 0.19);
  c.aircraft_class = AircraftClass::III;
  CHECK_FALSE(select_dutch_roll_limits(rows, c));
}
