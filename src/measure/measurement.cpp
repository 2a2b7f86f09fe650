#include "fqcheck/measure/measurement.hpp"

namespace fqcheck::measure {

std::string_view status_name(Status s) {
  return s == Status::measured ? "measured" : "indeterminate";
}

Measurement Measurement::measured(std::string metric, double value, std::string unit,
                                  Provenance provenance) {
  Measurement m;
  m.metric = std::move(metric);
  m.status = Status::measured;
  m.value = value;
  m.unit = std::move(unit);
  m.provenance = std::move(provenance);
  return m;
}

Measurement Measurement::indeterminate(std::string metric, std::string unit, std::string reason,
                                       Provenance provenance) {
  Measurement m;
  m.metric = std::move(metric);
  m.status = Status::indeterminate;
  m.unit = std::move(unit);
  m.reason = std::move(reason);
  m.provenance = std::move(provenance);
  return m;
}

}  // namespace fqcheck::measure
