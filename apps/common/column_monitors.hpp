#pragma once
// Monitors that a case defines column by column (monitors.csv's `t`, then the columns in the order
// added), for what the scene's point, reaction and profile monitors cannot say: a state relative
// to an earlier stage, a force summed over contacts, the energy ledger over time.
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdem/fem/monitors.hpp"

namespace cdem {

class ColumnMonitors final : public Monitors {
 public:
  ColumnMonitors() : Monitors(ProfileSpec{}) {}
  // Columns `names`, whose values one function gives at each sample (in the same order).
  void add(const std::vector<std::string>& names, std::function<std::vector<double>()> values) {
    columns_.insert(columns_.end(), names.begin(), names.end());
    groups_.push_back({names.size(), std::move(values)});
  }
  std::vector<ProfileRow> profile() const override { return {}; }

 private:
  std::vector<double> values() const override {
    std::vector<double> row;
    for (const auto& [count, values] : groups_) {
      const std::vector<double> v = values();
      if (v.size() != count) throw std::logic_error("ColumnMonitors: a function gave the wrong number of columns");
      row.insert(row.end(), v.begin(), v.end());
    }
    return row;
  }
  std::vector<std::pair<std::size_t, std::function<std::vector<double>()>>> groups_;
};

}  // namespace cdem
