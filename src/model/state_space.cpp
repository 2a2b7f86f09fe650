#include "fqcheck/model/state_space.hpp"

namespace fqcheck {
namespace {
std::optional<Eigen::Index> index_of(const std::vector<SignalInfo>& v, std::string_view name) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (v[i].name == name) return static_cast<Eigen::Index>(i);
  }
  return std::nullopt;
}
}  // namespace

std::optional<Eigen::Index> StateSpace::state_index(std::string_view name) const {
  return index_of(states, name);
}
std::optional<Eigen::Index> StateSpace::input_index(std::string_view name) const {
  return index_of(inputs, name);
}
std::optional<Eigen::Index> StateSpace::output_index(std::string_view name) const {
  return index_of(outputs, name);
}

}  // namespace fqcheck
