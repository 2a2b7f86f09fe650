#pragma once
// Shared helpers for fqcheck's tests: paths of the shipped data, CSV of the published traces.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fqcheck::testing {

inline std::string source_path(const std::string& rel) {
  return std::string(FQCHECK_SOURCE_DIR) + "/" + rel;
}
inline std::string data_path(const std::string& rel) {
  return std::string(FQCHECK_TEST_DATA_DIR) + "/" + rel;
}

// One column of a published Appendix D trace, keeping the OCR flag.
struct PublishedSample {
  double time_s;
  double value;
  bool usable;  // not flagged as OCR-damaged and not empty
};

// Reads column `name` of tests/data/published/<file> (header time_s,p_deg_s,phi_deg,beta_deg,
// p_ocr_damaged,phi_ocr_damaged,beta_ocr_damaged).
inline std::vector<PublishedSample> read_published_column(const std::string& file,
                                                          const std::string& name) {
  std::ifstream in(data_path("published/" + file));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string h;
    while (std::getline(ss, h, ',')) header.push_back(h);
  }
  std::size_t col = 0, flag = 0;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) col = i;
    if (header[i] == name.substr(0, name.find('_')) + "_ocr_damaged") flag = i;
  }
  std::vector<PublishedSample> out;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    while (f.size() < header.size()) f.emplace_back();
    PublishedSample s{std::stod(f[0]), 0.0, false};
    if (!f[col].empty() && f[flag] == "0") {
      s.value = std::stod(f[col]);
      s.usable = true;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace fqcheck::testing
