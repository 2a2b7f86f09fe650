#pragma once
// Modal summaries of a case: eigenvalues, identified modes and transfer-function numerators
// per flight condition and configuration, as a readable table and as JSON
// (schema fqcheck-modal/1, docs/results-format.md).
#include <complex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fqcheck/io/case_file.hpp"
#include "fqcheck/modal/modal_analysis.hpp"
#include "fqcheck/modal/transfer_function.hpp"

namespace fqcheck::report {

struct ConfigurationModal {
  std::string condition, configuration;
  std::vector<std::complex<double>> eigenvalues;  // all, conjugates included
  modal::ModalAnalysis analysis;
  // beta, phi, r, ay over delta_a and delta_r (pilot inputs; the common root at s = 0
  // cancelled as in Appendix D).
  std::vector<modal::TransferFunction> numerators;
};

ConfigurationModal analyze_configuration(const CaseFile& c, std::string_view condition,
                                         std::string_view configuration,
                                         const ParameterSet& overrides = {});

std::string format_modal_table(const std::vector<ConfigurationModal>& results);
nlohmann::json modal_to_json(const CaseFile& c, const std::vector<ConfigurationModal>& results);

}  // namespace fqcheck::report
